/* STM32H743 memory map (RM0433 section 2.3.2, figure 7 "Memory map"; DS12110 section 3.3):
 *   0x08000000  flash, 2 MiB (bank 1 + bank 2), AXI bus, behind the instruction cache. The image
 *               is linked into bank 1 only (1 MiB, sectors 0-7): erasing or programming a sector
 *               stalls reads of its own bank only (RM0433 chapter 4, read-while-write between the
 *               banks), so the parameter sectors' erase (~2 s) never stalls an instruction fetch
 *               or a constant read of the loop.
 *   0x081C0000  PARAMS: bank 2 sectors 6 and 7 (2 x 128 KiB), the parameter sector pair
 *               (drivers/flash_param_storage.hpp, docs/parameters.md "Storage"). No section may
 *               be placed there; bank 2 sectors 0-5 are unused.
 *   0x00000000  ITCM RAM, 64 KiB (not used yet: room for the hot loop, see README)
 *   0x20000000  DTCM RAM, 128 KiB, zero wait states, never cached: data, bss and the stack
 *   0x24000000  AXI SRAM (D1), 512 KiB: DMA-reachable buffers (.axi_bss, NOLOAD and not zeroed at
 *               start-up: the DShot burst table, drivers/dshot_output.hpp, cleared by its start())
 *   0x30000000  SRAM1-3 (D2), 0x38000000 SRAM4 (D3): unused
 * The vector table is the first thing in flash, where the boot address BOOT_ADD0 points. */
MEMORY
{
  FLASH (rx)   : ORIGIN = 0x08000000, LENGTH = 1024K
  PARAMS (r)   : ORIGIN = 0x081C0000, LENGTH = 256K
  ITCM (rwx)   : ORIGIN = 0x00000000, LENGTH = 64K
  DTCM (rw)    : ORIGIN = 0x20000000, LENGTH = 128K
  AXI_SRAM (rw): ORIGIN = 0x24000000, LENGTH = 512K
}

__stack_size__ = 8K;

ENTRY(Reset_Handler)

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH

  .text : {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .init_array : {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data : {
    . = ALIGN(4);
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > DTCM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : {
    . = ALIGN(4);
    __bss_start__ = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > DTCM

  .stack (NOLOAD) : {
    . = ALIGN(8);
    __stack_bottom__ = .;
    . += __stack_size__;
    __stack_top__ = .;
  } > DTCM

  .axi_bss (NOLOAD) : { *(.axi_bss .axi_bss.*) } > AXI_SRAM

  /* The parameter sectors: nothing is linked here; the symbols let the map show the reservation. */
  __param_flash_start__ = ORIGIN(PARAMS);
  __param_flash_end__ = ORIGIN(PARAMS) + LENGTH(PARAMS);
}

ASSERT(__param_flash_start__ == 0x081C0000 && __param_flash_end__ == 0x08200000,
       "the parameter sector pair must be bank 2 sectors 6 and 7 (drivers/flash_param_storage.hpp FlashPairLayout)")

INCLUDE heap_forbidden.ld
