/* Arm MPS2 + AN500 (Cortex-M7) as qemu-system-arm -M mps2-an500 models it (hw/arm/mps2.c; the
 * AN500 application note, "Memory map"):
 *   0x00000000  ZBT SSRAM1, 4 MiB: code and read-only data, the vector table at 0x0
 *   0x20000000  ZBT SSRAM2&3, 4 MiB: data, bss, stack
 * qemu loads the ELF's segments (-kernel app.elf) and starts from the vector table at 0x0. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

__stack_size__ = 32K;

ENTRY(Reset_Handler)

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > CODE

  .text : {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > CODE

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

  .init_array : {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE

  .data : {
    . = ALIGN(4);
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > DATA AT > CODE
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : {
    . = ALIGN(4);
    __bss_start__ = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > DATA

  .stack (NOLOAD) : {
    . = ALIGN(8);
    __stack_bottom__ = .;
    . += __stack_size__;
    __stack_top__ = .;
  } > DATA
}

INCLUDE heap_forbidden.ld
