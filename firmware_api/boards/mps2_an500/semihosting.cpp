#include "semihosting.hpp"

#include <cstdint>

namespace handplan::board {
namespace {

// Operation numbers and the exit reason from Arm's semihosting specification.
constexpr std::uint32_t kSysWritec = 0x03;
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

// r0 = operation, r1 = parameter (a pointer for every call used here); the
// host returns in r0. "memory": the host reads what r1 points at.
std::uint32_t semihost_call(std::uint32_t op, const void* arg) noexcept {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void semihost_write0(const char* text) noexcept { semihost_call(kSysWrite0, text); }

void semihost_writec(char c) noexcept { semihost_call(kSysWritec, &c); }

void semihost_exit(int code) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  semihost_call(kSysExitExtended, block);
  for (;;) {
  }
}

}  // namespace handplan::board
