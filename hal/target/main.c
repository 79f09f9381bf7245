/* SPDX-License-Identifier: Apache-2.0 */
/* main.c — the Cortex-M4 reference image: one ECU on the example MCU.
 *
 * This file owns the one ecu_t of the firmware and the port's board state (statics: the
 * only place outside a caller-owned struct where state lives, docs/design.md §2.1).
 *
 * Scheduling: the whole ECU task runs in the SysTick handler at 1 kHz — ecu_tick() does
 * the sample step every tick and the 200 Hz control step on every fifth. Why not split
 * (sample step in the handler, control step in the background loop on a flag): the two
 * steps share the ECU's state (the sensor-chain output, the stale and rail masks that the
 * control step consumes), so splitting them across two contexts would need critical
 * sections inside the firmware, which knows nothing of interrupts. One context gives no
 * data races by construction and a fixed sample-to-command latency. The price is that the
 * longest tick (a control step) must finish within 1 ms; docs/design.md §9 budgets a small
 * fraction of that, and hal_target_tick_end() counts any tick that overran into the next.
 * The background loop only sleeps (WFI).
 */
#include <stdint.h>
#include "hal.h"
#include "ecu.h"
#include "hal_target.h"
#include "cm4_regs.h"
#include "cm4_startup.h"

static ecu_t s_ecu;
static hal_target_board_t s_board;

int main(void)
{
    static hal_port_t port;     /* must outlive ecu_init(): the ECU keeps a pointer */

    hal_target_board_init(&s_board);
    hal_target_port_make(&port, &s_board);
    ecu_init(&s_ecu, &port);
    hal_target_systick_start();
    for (;;) {
        cm4_wait_for_interrupt();
    }
}

void SysTick_Handler(void)
{
    hal_target_tick_begin(&s_board);
    ecu_tick(&s_ecu);
    hal_target_tick_end(&s_board);
}
