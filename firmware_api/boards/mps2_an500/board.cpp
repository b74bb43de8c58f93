#include "board.hpp"

extern "C" {
// From the linker script.
extern std::uint32_t __stack_limit[];
extern std::uint32_t __stack_top[];
void SysTick_Handler();
}

namespace handplan::board {
namespace {

// System control space registers (Armv7-M architecture reference manual).
struct SysTickRegs {
  volatile std::uint32_t ctrl;   // 0xE000E010 SYST_CSR
  volatile std::uint32_t load;   // 0xE000E014 SYST_RVR
  volatile std::uint32_t val;    // 0xE000E018 SYST_CVR
  volatile std::uint32_t calib;  // 0xE000E01C SYST_CALIB
};
SysTickRegs& systick() noexcept { return *reinterpret_cast<SysTickRegs*>(0xE000E010u); }
volatile std::uint32_t& icsr() noexcept { return *reinterpret_cast<volatile std::uint32_t*>(0xE000ED04u); }

constexpr std::uint32_t kCsrEnable = 1u << 0;
constexpr std::uint32_t kCsrTickInt = 1u << 1;
constexpr std::uint32_t kCsrProcessorClock = 1u << 2;
constexpr std::uint32_t kIcsrPendStSet = 1u << 26;
constexpr std::uint32_t kReload = 0x00FFFFFFu;  // the full 24 bits

volatile std::uint32_t g_wraps = 0;

}  // namespace

void systick_start() noexcept {
  SysTickRegs& st = systick();
  st.ctrl = 0;
  st.load = kReload;
  st.val = 0;  // any write clears the counter; it reloads on the next tick
  g_wraps = 0;
  st.ctrl = kCsrEnable | kCsrTickInt | kCsrProcessorClock;
}

std::uint64_t systick_ticks() noexcept {
  // With interrupts masked, a wrap that happened since the last handler run
  // shows as a pending SysTick exception: count it, and re-read the counter
  // after it (the first read may predate the reload).
  asm volatile("cpsid i" ::: "memory");
  std::uint32_t val = systick().val;
  std::uint32_t wraps = g_wraps;
  if ((icsr() & kIcsrPendStSet) != 0) {
    val = systick().val;
    ++wraps;
  }
  asm volatile("cpsie i" ::: "memory");
  return static_cast<std::uint64_t>(wraps) * (std::uint64_t{kReload} + 1) + (kReload - val);
}

std::size_t stack_size() noexcept {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(__stack_limit));
}

std::size_t stack_peak_use() noexcept {
  const std::uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == kStackPaint) ++p;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top) - reinterpret_cast<std::uintptr_t>(p));
}

bool stack_exhausted() noexcept { return __stack_limit[0] != kStackPaint; }

}  // namespace handplan::board

extern "C" void SysTick_Handler() { handplan::board::g_wraps = handplan::board::g_wraps + 1; }
