// Arm semihosting, called directly (bkpt 0xAB on M-profile): the image's only
// output and its exit. No stdio: newlib's printf allocates, and the image links
// no heap at all. QEMU serves the calls with -semihosting-config enable=on.
#pragma once

namespace handplan::board {

// SYS_WRITE0: a NUL-terminated string to the host's console.
void semihost_write0(const char* text) noexcept;
// SYS_WRITEC: one character.
void semihost_writec(char c) noexcept;
// SYS_EXIT_EXTENDED (ADP_Stopped_ApplicationExit with a status code): QEMU
// exits with `code`. Never returns.
[[noreturn]] void semihost_exit(int code) noexcept;

}  // namespace handplan::board
