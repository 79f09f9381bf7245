/* SPDX-License-Identifier: Apache-2.0 */
/* startup_cm4.c — vector table and reset code of the Cortex-M4 reference image.
 *
 * No assembly and no pointer arithmetic between linker symbols: cabsusp_m4.ld emits two
 * small tables in flash (what to copy for .data, what to zero for .bss) as words, and the
 * reset handler walks them with array indices. Static constructors are not run (the
 * linker script asserts there are none). Interrupts stay enabled from reset (PRIMASK 0);
 * only SysTick is enabled as an exception source, by main().
 */
#include <stdint.h>
#include "cm4_startup.h"
#include "hal_target.h"

#define CM4_NUM_EXCEPTIONS 15U   /* Reset .. SysTick: vector entries 1..15          */
#define CM4_NUM_IRQS       32U   /* device interrupts of the example MCU (all unused) */

typedef void (*cm4_handler_t)(void);

typedef struct {
    uint32_t *initial_sp;                      /* entry 0: main stack pointer at reset */
    cm4_handler_t exceptions[CM4_NUM_EXCEPTIONS];
    cm4_handler_t irqs[CM4_NUM_IRQS];
} cm4_vector_table_t;

typedef struct {
    const uint32_t *src;     /* load address of .data in flash  */
    uint32_t *dst;           /* run address of .data in SRAM    */
    uint32_t words;          /* size of .data in 32-bit words   */
} cm4_copy_table_t;

typedef struct {
    uint32_t *dst;           /* start of .bss                    */
    uint32_t words;          /* size of .bss in 32-bit words     */
} cm4_zero_table_t;

/* NMI, faults and every unused interrupt: drivers to 0 mA, then wait for the watchdog. */
static void cm4_fault_handler(void);

/* Defined by cabsusp_m4.ld. */
extern uint32_t cm4_stack_top;
extern const cm4_copy_table_t cm4_data_table;
extern const cm4_zero_table_t cm4_bss_table;

/* Placed at the start of flash (0x08000000) by the linker script; the core fetches the
 * initial SP and the reset vector from there (boot alias / VTOR reset value). */
__attribute__((section(".isr_vector"), used))
static const cm4_vector_table_t cm4_vectors = {
    &cm4_stack_top,
    {
        &cm4_reset_handler,     /*  1 Reset          */
        &cm4_fault_handler,     /*  2 NMI            */
        &cm4_fault_handler,     /*  3 HardFault      */
        &cm4_fault_handler,     /*  4 MemManage      */
        &cm4_fault_handler,     /*  5 BusFault       */
        &cm4_fault_handler,     /*  6 UsageFault     */
        &cm4_fault_handler,     /*  7 reserved       */
        &cm4_fault_handler,     /*  8 reserved       */
        &cm4_fault_handler,     /*  9 reserved       */
        &cm4_fault_handler,     /* 10 reserved       */
        &cm4_fault_handler,     /* 11 SVCall         */
        &cm4_fault_handler,     /* 12 DebugMonitor   */
        &cm4_fault_handler,     /* 13 reserved       */
        &cm4_fault_handler,     /* 14 PendSV         */
        &SysTick_Handler        /* 15 SysTick        */
    },
    {
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler,
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler,
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler,
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler,
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler,
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler,
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler,
        &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler, &cm4_fault_handler
    }
};

void cm4_reset_handler(void)
{
    uint32_t i;

    for (i = 0U; i < cm4_data_table.words; i++) {
        cm4_data_table.dst[i] = cm4_data_table.src[i];
    }
    for (i = 0U; i < cm4_bss_table.words; i++) {
        cm4_bss_table.dst[i] = 0U;
    }
    (void)main();
    cm4_fault_handler();       /* main() does not return; if it did: safe state */
}

static void cm4_fault_handler(void)
{
    hal_target_drivers_off();
    for (;;) {
        /* A watchdog, when the real MCU's port enables one, resets from here. */
    }
}
