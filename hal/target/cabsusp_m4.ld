/* SPDX-License-Identifier: Apache-2.0 */
/* cabsusp_m4.ld — linker script of the flashable Cortex-M4 reference image.
 *
 * Generic MCU (assumed, see README.md): 512 KiB flash at 0x08000000 (aliased at 0x0 at
 * boot, execute-in-place), 128 KiB SRAM at 0x20000000. The vector table is the first thing
 * in flash. .data is stored in flash and copied to SRAM by cm4_reset_handler(); .bss is
 * zeroed by it; both from two word tables at the end of .text. The main stack (the only stack:
 * thread code and handlers share it) sits at the top of SRAM, CM4_STACK_SIZE bytes, and
 * the link fails if .data + .bss + stack do not fit. There is no heap.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 512K
    SRAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* Stack reserve; override with -Wl,--defsym=CM4_STACK_SIZE=<bytes>. tools/size-report
 * compares it with the deepest call chain from -fcallgraph-info. */
CM4_STACK_SIZE = DEFINED(CM4_STACK_SIZE) ? CM4_STACK_SIZE : 0x1000;

ENTRY(cm4_reset_handler)

SECTIONS
{
    .isr_vector ORIGIN(FLASH) :
    {
        KEEP(*(.isr_vector))
    } > FLASH

    .text : ALIGN(4)
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
        /* The reset handler's work list (startup_cm4.c: cm4_copy_table_t,
         * cm4_zero_table_t), read-only, in words. */
        cm4_data_table = .;
        LONG(LOADADDR(.data))
        LONG(ADDR(.data))
        LONG(SIZEOF(.data) / 4)
        cm4_bss_table = .;
        LONG(ADDR(.bss))
        LONG(SIZEOF(.bss) / 4)
    } > FLASH

    .ARM.exidx : ALIGN(4)
    {
        *(.ARM.exidx .ARM.exidx.* .gnu.linkonce.armexidx.*)
    } > FLASH

    /* Constructors are not run by this start-up: there must be none. */
    .ctors_check (INFO) :
    {
        *(.preinit_array .preinit_array.* .init_array .init_array.* .ctors .ctors.*)
    }
    ASSERT(SIZEOF(.ctors_check) == 0, "cabsusp_m4.ld: static constructors are not supported")

    .data : ALIGN(4)
    {
        *(.data .data.*)
        . = ALIGN(4);
    } > SRAM AT > FLASH

    .bss (NOLOAD) : ALIGN(4)
    {
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
    } > SRAM

    cm4_stack_top = ORIGIN(SRAM) + LENGTH(SRAM);
    cm4_stack_limit = cm4_stack_top - CM4_STACK_SIZE;
    ASSERT(ADDR(.bss) + SIZEOF(.bss) <= cm4_stack_limit,
           "cabsusp_m4.ld: .data + .bss + stack exceed the 128 KiB SRAM")
    ASSERT((cm4_stack_top % 8) == 0, "cabsusp_m4.ld: AAPCS needs an 8-byte aligned stack")

    /* Keep the debugging sections; drop what a bare-metal C image never uses. */
    /DISCARD/ :
    {
        *(.note.GNU-stack) *(.gnu_debuglink) *(.comment.*)
    }
}
