/* SPDX-License-Identifier: Apache-2.0 */
/* hal_target.h — the bare-metal Cortex-M4 reference port of hal.h.
 *
 * One hal_target_board_t holds the whole state of the port (the caller owns it: main.c). The
 * port fills a hal_port_t whose ctx is that board; the firmware only ever sees hal.h.
 *
 * Scheduling (main.c): SysTick at 1 kHz from the core clock; the handler advances the
 * millisecond counter and runs ecu_tick() (sample step, and the control step on every
 * fifth tick). The ADC scan started at tick k is read at tick k+1: a constant one-period
 * sampling delay, no waiting in the handler.
 */
#ifndef HAL_TARGET_H
#define HAL_TARGET_H

#include <stdint.h>
#include "hal.h"

/* Core clock feeding SysTick (CLKSOURCE = processor clock), Hz. The example MCU runs from
 * its 16 MHz internal oscillator after reset; a port that sets up a PLL overrides this
 * with -DCABSUSP_CORE_CLOCK_HZ=<Hz> (the reload must fit in 24 bits: up to 16.7 GHz). */
#ifndef CABSUSP_CORE_CLOCK_HZ
#define CABSUSP_CORE_CLOCK_HZ 16000000UL
#endif

#define TGT_TICK_HZ 1000UL                         /* ECU sample rate, docs/design.md §2.2 */
#define TGT_SYSTICK_RELOAD ((CABSUSP_CORE_CLOCK_HZ / TGT_TICK_HZ) - 1UL)

/* Full scale of the current driver: DAC code 4095 commands 2000 mA (assumed, linear
 * voltage-to-current driver). */
#define TGT_DRIVER_FULL_SCALE_MA 2000U

typedef struct {
    uint32_t ms;               /* milliseconds since SysTick start (wraps at 2^32)      */
    uint32_t overruns;         /* ticks whose handler ran past the next tick            */
    uint32_t adc_overflows;    /* scans that overwrote an unread conversion             */
    uint32_t diag_count;       /* diagnostics published (control steps)                 */
    uint16_t dac_code[2];      /* last DAC code written per side                        */
    hal_diag_t last_diag;      /* last diagnostics: a real port sends ECU_STATUS on CAN */
} hal_target_board_t;

/**
 * @brief  Clocks on, ADC (6 channels, left-justified) on with a first scan started, DAC on
 *         at 0 mA on both sides, SysTick priority set. SysTick is not started.
 * @param[out] board  the port's state, counters zeroed; NULL: the peripherals are still set
 *                    up, no state written.
 */
void hal_target_board_init(hal_target_board_t *board);

/**
 * @brief  Fill port with the ops of this port and ctx = board.
 * @param[out] port   the HAL port to fill; NULL: nothing.
 * @param[in]  board  the port's state, stored as ctx (not dereferenced here).
 */
void hal_target_port_make(hal_port_t *port, hal_target_board_t *board);

/**
 * @brief  Start SysTick: 1 kHz from CABSUSP_CORE_CLOCK_HZ (reload TGT_SYSTICK_RELOAD),
 *         exception enabled.
 */
void hal_target_systick_start(void);

/**
 * @brief  SysTick handler prologue: advance the millisecond counter (wraps at 2^32).
 * @param[in,out] board  the port's state; NULL: nothing.
 */
void hal_target_tick_begin(hal_target_board_t *board);

/**
 * @brief  SysTick handler epilogue: count an overrun if the next tick is already pending.
 * @param[in,out] board  the port's state; NULL: nothing.
 */
void hal_target_tick_end(hal_target_board_t *board);

/**
 * @brief  Both drivers to 0 mA (the MR damper's off state, as after a loss of power). Used
 *         by the fault handlers; touches no RAM.
 */
void hal_target_drivers_off(void);

#endif /* HAL_TARGET_H */
