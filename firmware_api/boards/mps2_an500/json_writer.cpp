#include "json_writer.hpp"

#include "decimal.hpp"

namespace handplan::board {

void JsonWriter::flush() noexcept {
  if (len_ == 0) return;
  buf_[len_] = '\0';
  if (sink_.write != nullptr) sink_.write(buf_, sink_.ctx);
  len_ = 0;
}

void JsonWriter::put_char(char c) noexcept {
  if (len_ == kJsonChunk) flush();
  buf_[len_++] = c;
}

void JsonWriter::put(const char* text) noexcept {
  while (*text != '\0') put_char(*text++);
}

void JsonWriter::separator() noexcept {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (depth_ > 0) {
    if (!first_[depth_ - 1]) put_char(',');
    first_[depth_ - 1] = false;
  }
}

void JsonWriter::raw(const char* text, bool is_value) noexcept {
  if (is_value) separator();
  put(text);
}

void JsonWriter::open(char c) noexcept {
  separator();
  if (depth_ == kMaxDepth) {
    failed_ = true;
    return;
  }
  put_char(c);
  first_[depth_++] = true;
}

void JsonWriter::close(char c) noexcept {
  if (depth_ == 0) {
    failed_ = true;
    return;
  }
  --depth_;
  put_char(c);
}

void JsonWriter::key(const char* name) noexcept {
  value(name);
  put_char(':');
  after_key_ = true;
}

void JsonWriter::value(double v) noexcept {
  char text[kDecimalBufferSize];
  format_double(v, text);
  raw(text, true);
}

void JsonWriter::value(long long v) noexcept {
  char text[kDecimalBufferSize];
  format_int(v, text);
  raw(text, true);
}

void JsonWriter::value(unsigned long long v) noexcept {
  // Seeds and counters stay far below 2^63 in practice; print exactly anyway.
  char text[kDecimalBufferSize];
  char* p = text + sizeof text - 1;
  *p = '\0';
  do {
    *--p = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  raw(p, true);
}

void JsonWriter::value(const char* s) noexcept {
  separator();
  put_char('"');
  static const char kHex[] = "0123456789abcdef";
  for (; s != nullptr && *s != '\0'; ++s) {
    const auto c = static_cast<unsigned char>(*s);
    if (c == '"' || c == '\\') {
      put_char('\\');
      put_char(static_cast<char>(c));
    } else if (c < 0x20) {
      put("\\u00");
      put_char(kHex[c >> 4]);
      put_char(kHex[c & 0xF]);
    } else {
      put_char(static_cast<char>(c));
    }
  }
  put_char('"');
}

}  // namespace handplan::board
