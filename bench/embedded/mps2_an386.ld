/* Memory of QEMU's mps2-an386 board (Cortex-M4F): 4 MB of SSRAM at 0 holds the image and
 * the vector table, 4 MB at 0x20000000 the data, bss and stack. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(reset_handler)

SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  __data_load = LOADADDR(.data);
  .data : {
    __data_start = .;
    *(.data .data.*)
    __data_end = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    __bss_end = .;
  } > RAM
  end = .;  /* newlib's sbrk grows the heap from here (only a planner's std::vector uses it) */
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
