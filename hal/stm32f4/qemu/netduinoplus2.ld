/* SPDX-License-Identifier: Apache-2.0 */
/* netduinoplus2.ld — linker script of the semihosted test programs on the STM32F4 image's
 * memory map and start-up (cabsusp-ctl-stm32f4.elf, qemu-hello-stm32f4.elf), run under
 * qemu-system-arm -M netduinoplus2 (an STM32F405) by tools/qemu-m4-run --machine
 * netduinoplus2.
 *
 * Memory: the MEMORY block of the flashable image's script (cabsusp_stm32f4.ld), written
 * beside it by hal/stm32f4/CMakeLists.txt as cabsusp_stm32f4_memory.ld: 1 MiB flash at
 * 0x08000000 (aliased at 0x0, where the core reads its vector table), 128 KiB SRAM at
 * 0x20000000. Code and constants execute in place from flash; .data is stored in flash
 * and copied to SRAM at reset, as on the board.
 *
 * Start-up: the image's own, f4_startup.c: its vector table first in flash, its reset
 * handler copies .data and zeroes .bss from the two word tables below (the layout of
 * cabsusp_m4.ld, names f4_), then calls f4_main, which here is newlib's rdimon start-up
 * (_mainCRTStartup, rdimon-crt0.o of --specs=rdimon.specs): it asks the host for heap and
 * stack (SYS_HEAPINFO) and moves the stack pointer there, zeroes .bss again
 * (__bss_start__ .. __bss_end__), opens the
 * semihosting stdin/stdout/stderr, takes the command line (SYS_GET_CMDLINE), runs the
 * constructors, calls main(argc, argv) and exit() reports the status to qemu.
 * The image's main.c is not linked (these programs have their own main()); SysTick is
 * never started, so its vector goes to abort() (reported over semihosting: qemu exits 1).
 * Faults go to f4_startup.c's handler (drivers off, spin for the watchdog, which nothing
 * starts here): a fault hangs until tools/qemu-m4-run's timeout (QEMU_M4_TIMEOUT).
 *
 * Not for hardware: the flashable image is cabsusp_stm32f4.ld (hal/stm32f4/CMakeLists.txt).
 */
INCLUDE cabsusp_stm32f4_memory.ld

/* Where main() runs: qemu answers SYS_HEAPINFO with the end of its STM32F405 SRAM model,
 * which is 192 KiB (0x20000000..0x2002FFFF, not the chip's 128 KiB), as both stack base
 * and heap limit: under qemu the stack, argv and the top of the heap lie in 0x2002xxxx,
 * above this map's SRAM (only f4_reset_handler runs on f4_stack_top). Where a host answers
 * zero, rdimon falls back to __stack below, this map's top; for that case the link keeps a
 * stack reserve there (it fails if .data + .bss do not leave it) and the heap (newlib's
 * _sbrk: from end up to the stack pointer) takes what is between. */
QEMU_STACK_SIZE = 0x4000;

ENTRY(f4_reset_handler)
f4_main = _mainCRTStartup;
f4_systick_handler = abort;

SECTIONS
{
    .isr_vector ORIGIN(FLASH) :
    {
        KEEP(*(.isr_vector))
    } > FLASH

    .text : ALIGN(4)
    {
        KEEP(*(.init))
        KEEP(*(.fini))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
        __preinit_array_start = .;
        KEEP(*(.preinit_array))
        __preinit_array_end = .;
        __init_array_start = .;
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        __init_array_end = .;
        __fini_array_start = .;
        KEEP(*(SORT(.fini_array.*)))
        KEEP(*(.fini_array))
        __fini_array_end = .;
        . = ALIGN(4);
        /* f4_reset_handler's work list (f4_startup.c: f4_copy_table_t, f4_zero_table_t). */
        f4_data_table = .;
        LONG(LOADADDR(.data))
        LONG(ADDR(.data))
        LONG(SIZEOF(.data) / 4)
        f4_bss_table = .;
        LONG(ADDR(.bss))
        LONG(SIZEOF(.bss) / 4)
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : ALIGN(4) { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    .data : ALIGN(4)
    {
        *(.data .data.*)
        . = ALIGN(4);
    } > SRAM AT > FLASH

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start__ = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > SRAM

    . = ALIGN(8);
    __end__ = .;
    end = .;
    f4_stack_top = ORIGIN(SRAM) + LENGTH(SRAM);
    __stack = f4_stack_top;     /* rdimon's stack when SYS_HEAPINFO gives none (not qemu) */
    ASSERT(__end__ + QEMU_STACK_SIZE <= f4_stack_top,
           "netduinoplus2.ld: .data + .bss + stack exceed the 128 KiB SRAM")
}
