// Reset and exception entry for the mps2-an500 image (Cortex-M7): the vector
// table, the reset handler (FPU on, .data copied from its load address in
// SSRAM1, .bss zeroed, stack painted, static constructors, the application, semihosting
// exit with its status) and the fault handlers (report and exit).
#include <cstdint>

#include "board.hpp"
#include "semihosting.hpp"

extern "C" {
// From the linker script (mps2_an500.ld).
extern std::uint32_t __data_load[];
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern std::uint32_t __sil_mock_start[];
extern std::uint32_t __sil_mock_end[];
extern std::uint32_t __stack_limit[];
using InitFunction = void (*)();
extern InitFunction __preinit_array_start[];
extern InitFunction __preinit_array_end[];
extern InitFunction __init_array_start[];
extern InitFunction __init_array_end[];

// The application (C++ forbids calling main(): the image's entry has its own name).
int handplan_firmware_main();
[[noreturn]] void handplan_reset_handler();
void handplan_fault_handler();
void handplan_unexpected_interrupt();
void SysTick_Handler();
}

namespace {

constexpr int kExitFault = 4;  // the CLI's exit codes end at 3

// Exceptions 1..15 (the initial stack pointer, word 0, comes from the linker
// script), then the board's 32 interrupts.
using Handler = void (*)();
constexpr int kInterrupts = 32;

__attribute__((section(".vectors"), used)) const Handler kVectorTable[15 + kInterrupts] = {
    handplan_reset_handler,         // 1 reset
    handplan_fault_handler,         // 2 NMI
    handplan_fault_handler,         // 3 HardFault
    handplan_fault_handler,         // 4 MemManage
    handplan_fault_handler,         // 5 BusFault
    handplan_fault_handler,         // 6 UsageFault
    nullptr, nullptr, nullptr, nullptr,
    handplan_unexpected_interrupt,  // 11 SVCall
    handplan_unexpected_interrupt,  // 12 DebugMonitor
    nullptr,
    handplan_unexpected_interrupt,  // 14 PendSV
    SysTick_Handler,                // 15 SysTick
    // 32 external interrupts: none is enabled; one arriving is a bug.
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt, handplan_unexpected_interrupt,
    handplan_unexpected_interrupt, handplan_unexpected_interrupt,
};

}  // namespace

extern "C" [[noreturn]] void handplan_reset_handler() {
  // The FPU first (CPACR: full access to CP10 and CP11), before any code that
  // might touch a floating-point register.
  volatile std::uint32_t& cpacr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  cpacr = cpacr | (0xFu << 20);
  asm volatile("dsb\n\tisb" ::: "memory");

  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* p = __bss_start; p < __bss_end; ++p) *p = 0;
  for (std::uint32_t* p = __sil_mock_start; p < __sil_mock_end; ++p) *p = 0;

  // Paint the stack below this frame (minus a margin for the calls still to come).
  std::uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = __stack_limit; p < sp - 64; ++p) *p = handplan::board::kStackPaint;

  for (InitFunction* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) (*f)();

  handplan::board::semihost_exit(handplan_firmware_main());
}

extern "C" void handplan_fault_handler() {
  handplan::board::semihost_write0("handplan-firmware: fault exception, stopping\n");
  handplan::board::semihost_exit(kExitFault);
}

extern "C" void handplan_unexpected_interrupt() {
  handplan::board::semihost_write0("handplan-firmware: unexpected interrupt, stopping\n");
  handplan::board::semihost_exit(kExitFault);
}
