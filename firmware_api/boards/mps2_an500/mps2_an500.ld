/* Linker script for QEMU's mps2-an500 (Cortex-M7). Memory map, from QEMU's
 * hw/arm/mps2.c (checked against QEMU 7.2):
 *   0x00000000  ZBT SSRAM1, 4 MiB    code and read-only data; the vector table
 *                                     sits at 0, where the core fetches SP and
 *                                     PC at reset; .data's load image
 *   0x20000000  ZBT SSRAM2&3, 4 MiB  stack (lowest, so an overflow runs off
 *                                     the bottom of RAM instead of into .data),
 *                                     .data, .bss
 *   0x60000000  PSRAM, 16 MiB         unused by this image
 * QEMU loads the ELF's segments at their load addresses; the reset handler
 * copies .data into RAM as it would from flash. */
MEMORY
{
  CODE  (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
  PSRAM (rwx) : ORIGIN = 0x60000000, LENGTH = 16M
}

/* The measured peak of a plan is 14,080 B with FIND PATH, 9,912 B with PMD-Connect
 * (docs/FIRMWARE.md); this leaves headroom. */
__stack_size = 24K;

/* The output sections, shared with the mock-free size check (stm32h743.ld). */
INCLUDE image_sections.ld
