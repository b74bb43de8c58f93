// Small fixed-capacity containers for the core: nothing here allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstring>

namespace handplan {

// A NUL-terminated name of at most N-1 characters; longer input is cut (the
// loaders reject over-long names before they get here).
template <std::size_t N>
struct FixedName {
  std::array<char, N> text{};

  FixedName() = default;
  explicit FixedName(const char* s) noexcept { assign(s); }

  void assign(const char* s) noexcept {
    std::size_t i = 0;
    if (s != nullptr) {
      for (; i + 1 < N && s[i] != '\0'; ++i) text[i] = s[i];
    }
    text[i] = '\0';
  }
  const char* c_str() const noexcept { return text.data(); }
  bool empty() const noexcept { return text[0] == '\0'; }
  bool operator==(const char* s) const noexcept { return s != nullptr && std::strcmp(text.data(), s) == 0; }
  static constexpr std::size_t capacity() noexcept { return N - 1; }
};

// A vector of at most N elements in place. push_back on a full vector returns
// false and changes nothing.
template <typename T, std::size_t N>
class FixedVector {
 public:
  using value_type = T;
  static constexpr std::size_t capacity() noexcept { return N; }

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == N; }
  void clear() noexcept { size_ = 0; }
  bool resize(std::size_t n) noexcept {
    if (n > N) return false;
    size_ = n;
    return true;
  }
  bool push_back(const T& v) noexcept {
    if (size_ == N) return false;
    data_[size_++] = v;
    return true;
  }
  void pop_back() noexcept {
    if (size_ > 0) --size_;
  }
  T& operator[](std::size_t i) noexcept { return data_[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_[i]; }
  T& back() noexcept { return data_[size_ - 1]; }
  const T& back() const noexcept { return data_[size_ - 1]; }
  T* begin() noexcept { return data_.data(); }
  T* end() noexcept { return data_.data() + size_; }
  const T* begin() const noexcept { return data_.data(); }
  const T* end() const noexcept { return data_.data() + size_; }
  T* data() noexcept { return data_.data(); }
  const T* data() const noexcept { return data_.data(); }

 private:
  std::array<T, N> data_{};
  std::size_t size_ = 0;
};

}  // namespace handplan
