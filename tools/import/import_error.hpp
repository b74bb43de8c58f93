// The importers' one error: a message naming the file and the element, and
// the exit code it maps to (2 bad input, 3 a capacity of the core exceeded).
#pragma once

#include <stdexcept>
#include <string>

namespace handplan::import {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitCapacity = 3;

class ImportError : public std::runtime_error {
 public:
  ImportError(const std::string& what, int exit_code = kExitBadInput) : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const noexcept { return exit_code_; }

 private:
  int exit_code_;
};

}  // namespace handplan::import
