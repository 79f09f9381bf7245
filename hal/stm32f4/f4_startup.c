/* SPDX-License-Identifier: Apache-2.0 */
/* f4_startup.c — vector table and reset code of the STM32F405/F407 image.
 *
 * The layout of hal/target/startup_cm4.c (no assembly; .data/.bss from the two word
 * tables of the linker script cabsusp_m4.ld, symbols renamed f4_) with the F405/F407's 82 device interrupts
 * (RM0090 table 61). Every fault and unused interrupt: both drivers to 0 mA, then spin
 * until the independent watchdog resets the MCU (50 ms nominal).
 */
#include <stdint.h>
#include "f4_startup.h"
#include "f4_hal.h"

#define F4_NUM_EXCEPTIONS 15U   /* Reset .. SysTick: vector entries 1..15 */
#define F4_NUM_IRQS       82U   /* WWDG (0) .. FPU (81)                   */

typedef void (*f4_handler_t)(void);

typedef struct {
    uint32_t *initial_sp;
    f4_handler_t exceptions[F4_NUM_EXCEPTIONS];
    f4_handler_t irqs[F4_NUM_IRQS];
} f4_vector_table_t;

typedef struct {
    const uint32_t *src;     /* load address of .data in flash */
    uint32_t *dst;           /* run address of .data in SRAM   */
    uint32_t words;
} f4_copy_table_t;

typedef struct {
    uint32_t *dst;           /* start of .bss */
    uint32_t words;
} f4_zero_table_t;

/* NMI, faults, unused interrupts: both drivers to 0 mA, spin until the watchdog resets. */
static void f4_fault_handler(void);

/* Defined by hal/target/cabsusp_m4.ld, its cm4_ symbols renamed f4_ (CMakeLists.txt). */
extern uint32_t f4_stack_top;
extern const f4_copy_table_t f4_data_table;
extern const f4_zero_table_t f4_bss_table;

__attribute__((section(".isr_vector"), used))
static const f4_vector_table_t f4_vectors = {
    &f4_stack_top,
    {
        &f4_reset_handler,      /*  1 Reset        */
        &f4_fault_handler,      /*  2 NMI          */
        &f4_fault_handler,      /*  3 HardFault    */
        &f4_fault_handler,      /*  4 MemManage    */
        &f4_fault_handler,      /*  5 BusFault     */
        &f4_fault_handler,      /*  6 UsageFault   */
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler,      /* 11 SVCall       */
        &f4_fault_handler,      /* 12 DebugMonitor */
        &f4_fault_handler,      /* 13 reserved     */
        &f4_fault_handler,      /* 14 PendSV       */
        &f4_systick_handler     /* 15 SysTick      */
    },
    {
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler, &f4_fault_handler, &f4_fault_handler,
        &f4_fault_handler, &f4_fault_handler
    }
};

void f4_reset_handler(void)
{
    uint32_t i;

    for (i = 0U; i < f4_data_table.words; i++) {
        f4_data_table.dst[i] = f4_data_table.src[i];
    }
    for (i = 0U; i < f4_bss_table.words; i++) {
        f4_bss_table.dst[i] = 0U;
    }
    f4_main();
    f4_fault_handler();        /* f4_main() does not return; if it did: safe state */
}

static void f4_fault_handler(void)
{
    f4_hal_drivers_off();
    for (;;) {
        /* the independent watchdog resets from here */
    }
}
