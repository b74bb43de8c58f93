// The mps2-an500 board support the image needs: SysTick as a cycle counter
// (24-bit, extended in software), the painted stack, fault exits. See
// docs/CROSS.md for the clock facts these rely on.
#pragma once

#include <cstddef>
#include <cstdint>

namespace handplan::board {

// ---- time: SysTick on the processor clock -------------------------------
// QEMU's mps2 boards clock the CPU (and SysTick with CLKSOURCE = 1) at 25 MHz;
// with -icount shift=0 each instruction advances virtual time by 1 ns, so one
// tick is 40 instructions. The 24-bit counter wraps every 2^24 ticks (0.67 s
// of virtual time); an interrupt counts the wraps.
inline constexpr std::uint32_t kSysclkHz = 25000000;

void systick_start() noexcept;
// Ticks since systick_start(), consistent across a wrap.
std::uint64_t systick_ticks() noexcept;

// ---- stack ----------------------------------------------------------------
// The reset handler paints the stack with kStackPaint below its own frame;
// the deepest overwritten word gives the peak use.
inline constexpr std::uint32_t kStackPaint = 0xC0FFEE11u;
std::size_t stack_size() noexcept;
std::size_t stack_peak_use() noexcept;
// True if even the lowest word was overwritten (the stack may have overflowed).
bool stack_exhausted() noexcept;

}  // namespace handplan::board
