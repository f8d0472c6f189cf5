/* Memory map of QEMU's mps2-an500 (ARM MPS2 FPGA image AN500, Cortex-M7),
 * as `info mtree` shows it:
 *   0x00000000  4 MiB  ZBT SSRAM1     code, constants, .data's load image;
 *                                     the vector table at 0 (VTOR reset value)
 *   0x20000000  4 MiB  ZBT SSRAM2/3   stack, .data, .bss
 * The stack comes first in RAM, so an overflow runs off the bottom of the
 * SSRAM (0x1fffffff is unmapped) and faults instead of corrupting .data.
 * The whole stack is painted at reset (startup.S) for the high-water mark. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)
__stack_size = 32K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > CODE

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . += __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > CODE
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  end = .;
}
