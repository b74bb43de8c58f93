/* The firmware images' output sections (included by mps2_an500.ld and
 * stm32h743.ld, which define the CODE and RAM regions and __stack_size):
 * code and read-only data in CODE, then the stack at the bottom of RAM (an
 * overflow runs off the bottom of RAM instead of into .data), .data, the SIL
 * mock's RAM and .bss. */
ENTRY(handplan_reset_handler)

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
