/* SPDX-License-Identifier: Apache-2.0 */
/* mps2_an386.ld — linker script of the semihosted qemu test images (cabsusp-ctl.elf, ...).
 *
 * Machine: qemu-system-arm -M mps2-an386 -cpu cortex-m4 (Arm MPS2 FPGA image AN386).
 * The program is a newlib program linked with --specs=rdimon.specs: newlib's rdimon
 * start-up (_start in rdimon-crt0.o) asks the host for heap and stack (SYS_HEAPINFO),
 * zeroes .bss (__bss_start__ .. __bss_end__), runs the constructors, calls main(argc, argv)
 * with the command line given by -semihosting-config ...,arg=..., and exit() reports the
 * status to qemu, which exits with it. stdin/stdout/stderr are the host's.
 *
 * rdimon's start-up does not copy .data, so everything (vectors, code, constants, .data,
 * .bss, heap, stack) lives in the 4 MiB ZBT SSRAM1 at 0x00000000, which qemu loads from
 * the ELF and which is writable. The vector table needs no code: the initial SP and
 * _start, and abort() for every fault (newlib's abort() reports a run-time error over
 * semihosting, so qemu exits with status 1 instead of hanging).
 *
 * Not for hardware: the flashable image is hal/target/cabsusp_m4.ld.
 */
MEMORY
{
    SSRAM1 (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
}

QEMU_STACK_SIZE = 0x10000;

ENTRY(_start)
EXTERN(abort)

SECTIONS
{
    /* ARMv7-M vector table at 0x0 (VTOR resets to 0): entries hold Thumb addresses. */
    .vectors ORIGIN(SSRAM1) :
    {
        LONG(qemu_stack_top)
        LONG(_start | 1)
        LONG(abort | 1)     /*  2 NMI        */
        LONG(abort | 1)     /*  3 HardFault  */
        LONG(abort | 1)     /*  4 MemManage  */
        LONG(abort | 1)     /*  5 BusFault   */
        LONG(abort | 1)     /*  6 UsageFault */
        LONG(0) LONG(0) LONG(0) LONG(0)
        LONG(abort | 1)     /* 11 SVCall     */
        LONG(abort | 1)     /* 12 DebugMon   */
        LONG(0)
        LONG(abort | 1)     /* 14 PendSV     */
        LONG(abort | 1)     /* 15 SysTick    */
    } > SSRAM1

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
    } > SSRAM1

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > SSRAM1
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > SSRAM1

    .data : ALIGN(4)
    {
        *(.data .data.*)
        . = ALIGN(4);
    } > SSRAM1

    .bss : ALIGN(4)
    {
        __bss_start__ = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end__ = .;
    } > SSRAM1

    /* Heap from here up to the stack reserve (newlib's _sbrk: end, __heap_limit). */
    . = ALIGN(8);
    __end__ = .;
    end = .;
    _end = .;
    qemu_stack_top = ORIGIN(SSRAM1) + LENGTH(SSRAM1);
    __stack = qemu_stack_top;
    __heap_limit = qemu_stack_top - QEMU_STACK_SIZE;
    ASSERT(__end__ <= __heap_limit, "mps2_an386.ld: the image does not fit in SSRAM1")
}
