// Decimal text of a double without stdio and without the heap: 17 significant
// digits, correctly rounded from the exact binary value (round half to even),
// so reading the text back (strtod, nlohmann-json) gives the same bits. The
// digits are exact because the conversion is done in integer arithmetic on
// the double's whole binary expansion (at most 1,074 fraction bits).
// Portable C++17: the firmware uses it, the host tests check it against the C
// library.
#pragma once

#include <cstddef>

namespace handplan::board {

// Enough for every output: sign, 17 digits, point, up to 5 leading zeros or an
// exponent, NUL.
inline constexpr std::size_t kDecimalBufferSize = 32;

// Writes `v` into `out` as a JSON number ("-0.0", "12.5", "1.2345678901234567e-07",
// fixed notation for decimal exponents -5..16, trailing zeros dropped);
// non-finite values as "null" (JSON has no NaN). Returns the length; `out` is
// NUL-terminated.
std::size_t format_double(double v, char (&out)[kDecimalBufferSize]) noexcept;

// A signed integer in decimal. Returns the length; `out` is NUL-terminated.
std::size_t format_int(long long v, char (&out)[kDecimalBufferSize]) noexcept;

}  // namespace handplan::board
