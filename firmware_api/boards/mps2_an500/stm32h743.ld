/* The mock-free size check: the planner image linked for a real part,
 * ST's STM32H743 (Cortex-M7 with the double-precision FPU, 480 MHz), from its
 * reference manual RM0433's memory map:
 *   0x00000000  ITCM, 64 KiB          unused by this image
 *   0x08000000  flash, 2 MiB           the vector table (the default boot
 *                                      address), code, read-only data, .data's
 *                                      load image
 *   0x20000000  DTCM, 128 KiB          unused by this image (left for the
 *                                      drivers' fast buffers)
 *   0x24000000  AXI SRAM, 512 KiB      stack, .data, .bss: all of the image's RAM
 *   0x30000000  SRAM1-3 (D2), 288 KiB  unused (DMA buffers of the drivers)
 *   0x38000000  SRAM4 (D3), 64 KiB     unused
 * The link fails when the image does not fit: its RAM in the 512 KiB of AXI
 * SRAM, its code in the flash, and no SIL mock. It is linked, not run (QEMU
 * has no STM32H7 machine); the board stub (stub_devices.cpp) stands for the
 * drivers. */
MEMORY
{
  CODE  (rx)  : ORIGIN = 0x08000000, LENGTH = 2M
  RAM   (rwx) : ORIGIN = 0x24000000, LENGTH = 512K
  DTCM  (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* The measured peak of a plan, 14,080 B with FIND PATH (docs/FIRMWARE.md), with headroom. */
__stack_size = 24K;

INCLUDE image_sections.ld

ASSERT(SIZEOF(.bss.sil_mock) == 0, "stm32h743.ld: the SIL mock must not be in the mock-free image")
