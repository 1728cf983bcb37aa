/*
 * mps2.ld - linker script for QEMU mps2-an386 (Cortex-M4F) and mps2-an385
 * (Cortex-M3). Both map (QEMU 7.2 "info mtree", AN385/AN386 docs):
 *   0x00000000  SSRAM1, 4 MiB: code ("flash"; the vector table at 0)
 *   0x20000000  SSRAM2/3, 4 MiB: data, bss, stack
 * .data is loaded after the code and copied to RAM by Reset_Handler.
 */
ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

_stack_size = 0x8000; /* 32 KiB main stack (gear_discrete_init: ~10 KiB) */

SECTIONS
{
    .isr_vector : ALIGN(4)
    {
        KEEP(*(.isr_vector))
    } > FLASH

    .text : ALIGN(4)
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        *(.glue_7) *(.glue_7t) *(.eh_frame)
        . = ALIGN(4);
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    _sidata = LOADADDR(.data);
    .data : ALIGN(4)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) : ALIGN(4)
    {
        _sbss = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    /* The stack grows down from the top of RAM (not a section, so that
     * size(1) reports only real .bss). */
    _estack = ORIGIN(RAM) + LENGTH(RAM);

    ASSERT(_ebss + _stack_size <= _estack, "RAM overflow")
}
