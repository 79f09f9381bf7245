/* SPDX-License-Identifier: Apache-2.0 */
/* f4_mil.h — MCU-in-the-loop: the STM32F4 image with its samples from SENSOR_A/B frames
 * over bxCAN1 instead of ADC1, and each control step's currents out as DAMPER_CMD, so the
 * board closes the loop with `cabsusp-plant hil --bus can0` on a PC (README.md,
 * "MCU-in-the-loop"). Build: the cabsusp-stm32f4-mil image (main.c with CABSUSP_F4_MIL).
 *
 * The frames' meaning is the host ECU node's: the frames go through the host port's own
 * code, hal/host/hal_host.h in HAL_HOST_LOCKSTEP without frame times, as cabsusp-ecu runs
 * it in a lockstep loop. So SENSOR frames carry raw left-justified ADC counts (0..65535 =
 * 0..5 V, what adc_read returns on the board), SENSOR_A fresh mask 0x07, SENSOR_B 0x38;
 * a sample is ticked when both halves of its SEQ are in, or with one half when a newer
 * SEQ arrives (the other half stale that tick); a SEQ that never arrives is a tick with
 * nothing fresh; a half of a SEQ already ticked is late and unused. DAMPER_CMD carries the
 * SEQ of the sample whose tick ran the control step; ECU_STATUS follows it; ECU_CONFIG is
 * answered with ECU_CONFIG_ACK. Every rejected frame is counted in host.rx by reason.
 *
 * Clock: the sample SEQ, not SysTick. The ECU ticks when a sample is complete (the frames'
 * arrival), one tick per SEQ. A lockstep plant sends a control period's ten frames back to
 * back (about 4 samples per ms at 1 Mbit/s) and waits for the answer to the fifth sample;
 * a real-time plant sends one pair per ms of its own clock. A board-clocked tick taking
 * the latest frame would drop three samples in four in lockstep and, in real time, slip a
 * sample every time the two crystals drift a period apart. SysTick stays at 1 kHz for the
 * millisecond count and the watchdog only: it reloads the IWDG only when the background
 * loop has made a pass since the previous tick, so a hung ECU tick still resets the MCU.
 * A silent bus runs no tick and sends nothing: the dampers are the plant's, which is what
 * went silent; the DACs stay at 0 mA in this build.
 *
 * Context: everything (FIFO0, validation, the ECU tick, its transmits) runs in the
 * background loop, which does not sleep; the SysTick handler touches only ms, overruns,
 * passes_seen, watchdog_held and the IWDG (passes, volatile, is the one word both see).
 * One loop pass (f4_mil_poll()) moves every frame pending in FIFO0 into a software ring,
 * then does one unit of work: one ECU tick due, or one frame from the ring through the
 * host port. FIFO0 holds three frames, the 4th overruns it: back-to-back 8-byte frames at
 * 1 Mbit/s come every 111 us at the least (135 us stuffed), so the FIFO must be emptied
 * within 333 us. Between two drains run at most a pass and a tick, less than a sample's
 * whole work: 5 160 instructions at worst (a control tick with its two transmits;
 * tools/bench/mil_cycles.c), 61 us at 168 MHz even at 2 cycles each, also within the
 * 222 us a sample's two frames take on the bus. The ring absorbs the frames that arrive
 * while ticks run in a row (a SEQ gap of g samples is g ticks); full, frames stay in
 * FIFO0 and an overrun there is counted (can.rx_overruns).
 *
 * C99, integers only, no dynamic memory, no globals: the state is one caller-owned
 * f4_mil_t (main.c).
 */
#ifndef F4_MIL_H
#define F4_MIL_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "hal_host.h"
#include "cs_frames.h"
#include "f4_hal.h"

#define F4_MIL_RING 32U          /* frames between FIFO0 and the host port (a power of 2) */

/* What the background loop must run after a pass (f4_mil_poll()). */
#define F4_MIL_IDLE   0U         /* nothing                                            */
#define F4_MIL_TICK   1U         /* one ecu_tick(): a sample (or a SEQ never received) is due */
#define F4_MIL_CONFIG 2U         /* ecu_config_poll(): an ECU_CONFIG was handed over     */

typedef struct {
    f4_hal_board_t *board;       /* the board: bxCAN1, ms, the watchdog                  */
    hal_host_t host;             /* SENSOR/ECU_CONFIG in, DAMPER_CMD/ECU_STATUS/ACK out   */
    hal_port_t host_port;        /* the host port's ops, called by this port's           */
    cs_can_frame_t ring[F4_MIL_RING]; /* frames taken from FIFO0, oldest at ring_head    */
    uint32_t ring_head;
    uint32_t ring_count;
    uint32_t ring_peak;          /* most frames held at once                             */
    uint32_t ring_full;          /* passes that left frames in FIFO0: ring full          */
    uint32_t ticks;              /* ecu_tick() calls (adc_read through this port)        */
    volatile uint32_t passes;    /* background passes: the watchdog's proof of life     */
    uint32_t passes_seen;        /* passes at the previous SysTick (SysTick only)        */
    uint32_t watchdog_held;      /* SysTicks that did not reload the IWDG: no pass       */
} f4_mil_t;

/**
 * @brief  Set up the MCU-in-the-loop port on a board after f4_hal_board_init(): the host
 *         port in HAL_HOST_LOCKSTEP sending through bxCAN1's mailboxes, filter bank 1
 *         (SENSOR_A/B) active, the ring empty, every counter 0; fill port with this
 *         port's ops (ctx = mil). Nothing is written to the DACs (they stay at 0 mA).
 * @param[out]    mil    the state; NULL: nothing.
 * @param[out]    port   the HAL port for ecu_init(); NULL: nothing.
 * @param[in,out] board  the board, kept as mil->board; NULL: nothing.
 */
void f4_mil_init(f4_mil_t *mil, hal_port_t *port, f4_hal_board_t *board);

/**
 * @brief  One background pass: count a FIFO0 overrun, move the pending frames of FIFO0
 *         into the ring (while it has room), then either report a tick due, or hand the
 *         oldest frame of the ring to the host port (hal_host_on_frame(), no time) and
 *         report what that made due. Call again after running what it returns.
 * @param[in,out] mil  the state; NULL: F4_MIL_IDLE.
 * @return F4_MIL_TICK (run ecu_tick() once), F4_MIL_CONFIG (run ecu_config_poll()) or
 *         F4_MIL_IDLE.
 */
uint32_t f4_mil_poll(f4_mil_t *mil);

/**
 * @brief  SysTick handler of this build (between f4_hal_tick_begin() and, when true,
 *         f4_hal_tick_end(), which reloads the watchdog): whether the background loop made
 *         a pass since the previous call; false is counted in watchdog_held, and the
 *         watchdog, not reloaded, resets the MCU if the loop stays stuck (50 ms).
 * @param[in,out] mil  the state; NULL: false.
 * @return true when f4_mil_poll() ran since the previous call.
 */
bool f4_mil_alive(f4_mil_t *mil);

#endif /* F4_MIL_H */
