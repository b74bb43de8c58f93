// A small streaming JSON writer for the firmware: no heap, no stdio. Text goes
// out in NUL-terminated pieces (semihosting's SYS_WRITE0 on the board, a
// string on the host tests) through a buffer of kJsonChunk characters.
#pragma once

#include <cstddef>
#include <cstdint>

namespace handplan::board {

struct TextSink {
  void (*write)(const char* text, void* ctx) = nullptr;
  void* ctx = nullptr;
};

class JsonWriter {
 public:
  static constexpr std::size_t kJsonChunk = 256;
  static constexpr int kMaxDepth = 8;

  explicit JsonWriter(TextSink sink) noexcept : sink_(sink) {}
  ~JsonWriter() { flush(); }
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  // Containers. Inside an object, name the member with key() first.
  void begin_object() noexcept { open('{'); }
  void end_object() noexcept { close('}'); }
  void begin_array() noexcept { open('['); }
  void end_array() noexcept { close(']'); }
  void key(const char* name) noexcept;

  // Values.
  void value(double v) noexcept;            // 17 significant digits (decimal.hpp); NaN/inf as null
  // Every integer type (int32_t is long on arm-none-eabi, int64_t long on LP64).
  void value(long long v) noexcept;
  void value(unsigned long long v) noexcept;
  void value(int v) noexcept { value(static_cast<long long>(v)); }
  void value(long v) noexcept { value(static_cast<long long>(v)); }
  void value(unsigned v) noexcept { value(static_cast<unsigned long long>(v)); }
  void value(unsigned long v) noexcept { value(static_cast<unsigned long long>(v)); }
  void value(bool v) noexcept { raw(v ? "true" : "false", true); }
  void value(const char* s) noexcept;      // escaped string
  void null() noexcept { raw("null", true); }
  // An object's member: key(name), then value(v).
  template <class T>
  void member(const char* name, T v) noexcept {
    key(name);
    value(v);
  }

  // A line break between top-level members / waypoints, for readable logs.
  void newline() noexcept { put("\n"); }
  void flush() noexcept;
  // True when the nesting went wrong (too deep, a close without an open).
  bool failed() const noexcept { return failed_; }

 private:
  void open(char c) noexcept;
  void close(char c) noexcept;
  void separator() noexcept;       // the comma before a value, when one is due
  void raw(const char* text, bool is_value) noexcept;
  void put(const char* text) noexcept;
  void put_char(char c) noexcept;

  TextSink sink_;
  char buf_[kJsonChunk + 1] = {};
  std::size_t len_ = 0;
  bool first_[kMaxDepth] = {};
  int depth_ = 0;
  bool after_key_ = false;
  bool failed_ = false;
};

}  // namespace handplan::board
