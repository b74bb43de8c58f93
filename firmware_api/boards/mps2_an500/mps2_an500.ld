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

ENTRY(handplan_reset_handler)

/* Measured peak use of one plan is in docs/CROSS.md; this leaves headroom. */
__stack_size = 64K;

SECTIONS
{
  .vectors : ALIGN(128)
  {
    LONG(__stack_top)              /* word 0: the initial main stack pointer */
    KEEP(*(.vectors))
  } > CODE

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(8);
  } > CODE

  /* Unwind tables (none are needed with -fno-exceptions, but libgcc's objects carry them). */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > CODE

  .init_array :
  {
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . = . + __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  .data :
  {
    . = ALIGN(8);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > CODE
  __data_load = LOADADDR(.data);

  /* The software-in-the-loop mock devices (sim/) and the scene they sense,
   * apart from the firmware's own RAM: a board with real drivers has none of
   * it (HANDPLAN_SIL_MOCK_SECTION in image_app.cpp). Listed before .bss so
   * that .bss's *(.bss.*) does not take it; zeroed like .bss. */
  .bss.sil_mock (NOLOAD) :
  {
    . = ALIGN(8);
    __sil_mock_start = .;
    *(.bss.sil_mock)
    . = ALIGN(8);
    __sil_mock_end = .;
  } > RAM

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  /* Destructors never run (main's return ends the program through semihosting). */
  /DISCARD/ : { *(.fini_array*) *(.fini) }
}
