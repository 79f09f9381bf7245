/* SPDX-License-Identifier: Apache-2.0 */
/* main.c — the STM32F405/F407 image: one ECU on the board of README.md.
 *
 * Owns the one ecu_t and the port's board state (statics, as in hal/target/main.c, whose
 * scheduling this image keeps: the whole ECU task in the 1 kHz SysTick handler; the
 * background loop sleeps, and after each wake-up takes the CAN receive FIFO).
 *
 * Built with CABSUSP_F4_MIL (the cabsusp-stm32f4-mil image, f4_mil.h): the ECU takes its
 * samples from SENSOR frames and ticks on their arrival, in the background loop, which
 * does not sleep; the SysTick handler keeps the millisecond count and the watchdog.
 */
#include <stdint.h>
#include "hal.h"
#include "ecu.h"
#include "f4_hal.h"
#include "f4_regs.h"
#include "f4_startup.h"
#ifdef CABSUSP_F4_MIL
#include "f4_mil.h"
#endif

static f4_hal_board_t s_f4_board;

#ifndef CABSUSP_F4_MIL

static ecu_t s_f4_ecu;

void f4_main(void)
{
    static hal_port_t port;     /* must outlive ecu_init(): the ECU keeps a pointer */

    f4_hal_board_init(&s_f4_board);
    f4_hal_port_make(&port, &s_f4_board);
    ecu_init(&s_f4_ecu, &port);
    f4_hal_ticks_start(&s_f4_board);
    for (;;) {
        f4_wait_for_interrupt();
        f4_hal_background(&s_f4_board);   /* CAN receive, outside the tick (f4_can.h) */
    }
}

void f4_systick_handler(void)
{
    f4_hal_tick_begin(&s_f4_board);
    ecu_tick(&s_f4_ecu);
    (void)ecu_config_poll(&s_f4_ecu, NULL);   /* at most one ECU_CONFIG answered a tick */
    f4_hal_tick_end(&s_f4_board);
}

#else /* CABSUSP_F4_MIL */

static f4_mil_t s_f4_mil;

void f4_main(void)
{
    static hal_port_t port;     /* must outlive ecu_init(): the ECU keeps a pointer */
    static ecu_t ecu;           /* only this loop runs the ECU in this build */

    f4_hal_board_init(&s_f4_board);
    f4_mil_init(&s_f4_mil, &port, &s_f4_board);
    ecu_init(&ecu, &port);
    f4_hal_ticks_start(&s_f4_board);
    for (;;) {
        /* No sleep: FIFO0 must be emptied within 333 us of back-to-back frames. */
        const uint32_t what = f4_mil_poll(&s_f4_mil);

        if (what == F4_MIL_TICK) {
            ecu_tick(&ecu);
        } else if (what == F4_MIL_CONFIG) {
            (void)ecu_config_poll(&ecu, NULL);
        } else {
            /* nothing due */
        }
    }
}

/* ms and the watchdog only; the watchdog waits for the loop's next pass. */
void f4_systick_handler(void)
{
    f4_hal_tick_begin(&s_f4_board);
    if (f4_mil_alive(&s_f4_mil)) {
        f4_hal_tick_end(&s_f4_board);
    }
}

#endif /* CABSUSP_F4_MIL */
