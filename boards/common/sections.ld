/* Sections for every qsmf board; the board's memory.ld (INCLUDEd first) defines the FLASH and
   RAM regions and __stack_size. No heap: there is no `end` symbol and no _sbrk, so anything
   that pulls in malloc fails to link. */
ENTRY(qsmf_reset_handler)

__flash_origin = ORIGIN(FLASH);
__flash_length = LENGTH(FLASH);
__ram_origin = ORIGIN(RAM);
__ram_length = LENGTH(RAM);

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx :
  {
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
  } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . = . + __stack_size;
    __stack_top = .;
  } > RAM
}
