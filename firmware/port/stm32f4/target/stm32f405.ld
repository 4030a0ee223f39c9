/* STM32F405RG/VG/ZG: 1 MB flash, 128 KB SRAM (112 + 16 KB, contiguous), 64 KB CCM (core only, no DMA).
 * The vector table starts the flash; the stack is the top of SRAM, growing down: QEMU 7.2's
 * netduinoplus2 has no CCM, and the same image must run there. */
ENTRY(ks_reset_handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    SRAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
    CCM   (rw)  : ORIGIN = 0x10000000, LENGTH = 64K  /* core-coupled: no DMA; nothing placed here yet */
}

_stack_top = ORIGIN(SRAM) + LENGTH(SRAM);

SECTIONS
{
    .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
    .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
    .ARM.exidx : { *(.ARM.exidx*) } > FLASH
    _data_load = LOADADDR(.data);
    .data : { _data_start = .; *(.data*) . = ALIGN(4); _data_end = .; } > SRAM AT > FLASH
    .bss (NOLOAD) : { _bss_start = .; *(.bss*) *(COMMON) . = ALIGN(4); _bss_end = .; } > SRAM
    .noinit (NOLOAD) : { *(.noinit*) } > SRAM  /* survives a reset: the fault record */
    _stack_bottom = ALIGN(4);                   /* the stack may grow down to here */
}
