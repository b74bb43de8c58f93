#include "decimal.hpp"

#include <cstdint>
#include <cstring>

namespace handplan::board {
namespace {

// An unsigned integer of up to kWords 32-bit words, least significant first:
// 1,280 bits hold both 2^1023 * (2^53 - 1) and a fraction of 1,074 bits times 10.
constexpr int kWords = 40;
struct Big {
  std::uint32_t w[kWords];
};

// Digits of an unsigned 64-bit value, most significant first; returns the count.
int u64_digits(std::uint64_t v, char* d) noexcept {
  char tmp[20];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>(v % 10);
    v /= 10;
  } while (v != 0);
  for (int i = 0; i < n; ++i) d[i] = tmp[n - 1 - i];
  return n;
}

// Decimal digits of m * 2^e (e >= 0), most significant first; returns the count.
int big_integer_digits(std::uint64_t m, int e, char* d) noexcept {
  Big b;
  std::memset(b.w, 0, sizeof b.w);
  const int word = e / 32;
  const int bit = e % 32;
  // m < 2^53 shifted by `bit` < 32 spans at most three words.
  const std::uint64_t lo = m << bit;
  const std::uint64_t hi = bit == 0 ? 0 : m >> (64 - bit);
  b.w[word] = static_cast<std::uint32_t>(lo);
  b.w[word + 1] = static_cast<std::uint32_t>(lo >> 32);
  b.w[word + 2] = static_cast<std::uint32_t>(hi);
  int top = word + 2;
  // Repeated division by 10^9: nine digits per chunk, least significant chunk first.
  std::uint32_t chunks[40];
  int nchunks = 0;
  for (;;) {
    while (top > 0 && b.w[top] == 0) --top;
    if (top == 0 && b.w[0] == 0) break;
    std::uint64_t rem = 0;
    for (int i = top; i >= 0; --i) {
      const std::uint64_t cur = (rem << 32) | b.w[i];
      b.w[i] = static_cast<std::uint32_t>(cur / 1000000000u);
      rem = cur % 1000000000u;
    }
    chunks[nchunks++] = static_cast<std::uint32_t>(rem);
  }
  int n = u64_digits(chunks[nchunks - 1], d);
  for (int c = nchunks - 2; c >= 0; --c) {
    std::uint32_t v = chunks[c];
    for (int k = 8; k >= 0; --k) {
      d[n + k] = static_cast<char>(v % 10);
      v /= 10;
    }
    n += 9;
  }
  return n;
}

void put(char*& p, const char* s) noexcept {
  while (*s != '\0') *p++ = *s++;
}

}  // namespace

std::size_t format_double(double v, char (&out)[kDecimalBufferSize]) noexcept {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  const bool negative = (bits >> 63) != 0;
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
  char* p = out;
  if (biased == 0x7ff) {
    put(p, "null");
    *p = '\0';
    return static_cast<std::size_t>(p - out);
  }
  if (negative) *p++ = '-';
  if (biased == 0 && fraction == 0) {
    put(p, "0.0");
    *p = '\0';
    return static_cast<std::size_t>(p - out);
  }
  // v = m * 2^e exactly.
  const std::uint64_t m = biased == 0 ? fraction : (fraction | (std::uint64_t{1} << 52));
  const int e = biased == 0 ? -1074 : biased - 1075;

  // The exact decimal digits (as many as rounding needs): value = 0.d0 d1 d2 ... * 10^point.
  char d[340];
  int nd = 0;
  int point = 0;
  bool sticky = false;  // nonzero digits beyond the ones produced
  constexpr int kWanted = 17;
  if (e >= 0) {
    nd = big_integer_digits(m, e, d);
    point = nd;
  } else {
    const int s = -e;  // fraction bits
    const std::uint64_t int_part = s >= 64 ? 0 : (m >> s);
    if (int_part != 0) nd = u64_digits(int_part, d);
    point = nd;
    // The fraction F / 2^s, F < 2^s, as a Big; each step F *= 10 yields the next digit.
    Big f;
    std::memset(f.w, 0, sizeof f.w);
    const std::uint64_t fbits = s >= 64 ? m : (m & ((std::uint64_t{1} << s) - 1));
    f.w[0] = static_cast<std::uint32_t>(fbits);
    f.w[1] = static_cast<std::uint32_t>(fbits >> 32);
    const int top = (s + 4) / 32;  // F * 10 < 2^(s + 4)
    bool nonzero = fbits != 0;
    while (nonzero && nd < kWanted + 1) {
      std::uint64_t carry = 0;
      for (int i = 0; i <= top; ++i) {
        const std::uint64_t cur = static_cast<std::uint64_t>(f.w[i]) * 10u + carry;
        f.w[i] = static_cast<std::uint32_t>(cur);
        carry = cur >> 32;
      }
      // The digit is the integer part: bits s .. s+3.
      const int word = s / 32;
      const int bit = s % 32;
      std::uint64_t window = f.w[word];
      if (word + 1 <= top) window |= static_cast<std::uint64_t>(f.w[word + 1]) << 32;
      const char digit = static_cast<char>((window >> bit) & 0xF);
      // Clear the integer part again.
      f.w[word] &= bit == 0 ? 0u : ((std::uint32_t{1} << bit) - 1);
      for (int i = word + 1; i <= top; ++i) f.w[i] = 0;
      if (nd == 0 && digit == 0) {
        --point;  // a leading zero of the fraction: not significant
      } else {
        d[nd++] = digit;
      }
      nonzero = false;
      for (int i = 0; i <= word; ++i) nonzero = nonzero || f.w[i] != 0;
    }
    sticky = nonzero;
  }

  // Round to kWanted significant digits, half to even on the exact value.
  if (nd > kWanted) {
    const char guard = d[kWanted];
    bool rest = sticky;
    for (int i = kWanted + 1; i < nd && !rest; ++i) rest = d[i] != 0;
    nd = kWanted;
    const bool up = guard > 5 || (guard == 5 && (rest || (d[kWanted - 1] & 1) != 0));
    if (up) {
      int i = kWanted - 1;
      while (i >= 0 && d[i] == 9) d[i--] = 0;
      if (i >= 0) {
        ++d[i];
      } else {
        d[0] = 1;  // 99..9 rounded up: one more integer digit
        ++point;
      }
    }
  }
  while (nd > 1 && d[nd - 1] == 0) --nd;

  const int exponent = point - 1;  // value = d0.d1d2... * 10^exponent
  if (exponent < -5 || exponent >= kWanted) {
    *p++ = static_cast<char>('0' + d[0]);
    if (nd > 1) {
      *p++ = '.';
      for (int i = 1; i < nd; ++i) *p++ = static_cast<char>('0' + d[i]);
    }
    *p++ = 'e';
    *p++ = exponent < 0 ? '-' : '+';
    const int mag = exponent < 0 ? -exponent : exponent;
    if (mag >= 100) *p++ = static_cast<char>('0' + mag / 100);
    *p++ = static_cast<char>('0' + (mag / 10) % 10);
    *p++ = static_cast<char>('0' + mag % 10);
  } else if (point <= 0) {
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -point; ++i) *p++ = '0';
    for (int i = 0; i < nd; ++i) *p++ = static_cast<char>('0' + d[i]);
  } else {
    for (int i = 0; i < point; ++i) *p++ = static_cast<char>('0' + (i < nd ? d[i] : 0));
    *p++ = '.';
    if (point >= nd) {
      *p++ = '0';
    } else {
      for (int i = point; i < nd; ++i) *p++ = static_cast<char>('0' + d[i]);
    }
  }
  *p = '\0';
  return static_cast<std::size_t>(p - out);
}

std::size_t format_int(long long v, char (&out)[kDecimalBufferSize]) noexcept {
  char* p = out;
  // Magnitude as unsigned so that the most negative value works too.
  std::uint64_t mag = static_cast<std::uint64_t>(v);
  if (v < 0) {
    *p++ = '-';
    mag = ~mag + 1;
  }
  char d[20];
  const int n = u64_digits(mag, d);
  for (int i = 0; i < n; ++i) *p++ = static_cast<char>('0' + d[i]);
  *p = '\0';
  return static_cast<std::size_t>(p - out);
}

}  // namespace handplan::board
