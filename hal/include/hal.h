/* SPDX-License-Identifier: Apache-2.0 */
/* hal.h — the hardware boundary of the ECU task: everything the firmware needs from the
 * board, and nothing else. The firmware includes only this header; a port (hal/target/
 * for the bare-metal Cortex-M4, hal/scripted/ for unit tests and cabsusp-ctl, hal/host/ for the HIL over CAN)
 * fills a hal_port_t with its functions and a context pointer, in the style of the
 * CMSIS-Driver access structs. No port header is ever included by firmware/.
 */
#ifndef HAL_H
#define HAL_H

#include <stdint.h>
#include <stdbool.h>

/* ADC channels, in the order of the sample array and of the SENSOR frames. */
#define HAL_CH_LLV        0U   /* left relative displacement (LVDT)   */
#define HAL_CH_RLV        1U   /* right relative displacement (LVDT)  */
#define HAL_CH_VREL_L     2U   /* left relative velocity              */
#define HAL_CH_VREL_R     3U   /* right relative velocity             */
#define HAL_CH_ACC_L      4U   /* left cab vertical acceleration      */
#define HAL_CH_ACC_R      5U   /* right cab vertical acceleration     */
#define HAL_ADC_CHANNELS  6U

/* Mask of all channels, as returned by adc_read when every channel is fresh. */
#define HAL_ADC_ALL_FRESH 0x3FU

/* Diagnostics the ECU publishes once per control step (200 Hz). */
typedef struct {
    uint32_t control_step;                 /* index of this control step, 0 first   */
    uint16_t current_ma[2];                /* commanded current per side, mA        */
    uint32_t bsky_nspm[2];                 /* b_sky in use per side, N*s/m          */
    int32_t  m_mean_q16[2];                /* moving-mean multiplier, Q16           */
    int32_t  m_peak_q16[2];                /* peak-counter multiplier, Q16          */
    uint16_t diag_code[2];                 /* FAILSAFE_DIAG_* bits per side         */
    uint16_t overrange_events[2];          /* accelerometer over-range events per side
                                              since init (runs of over-range control
                                              steps), saturating at 65535           */
    uint8_t  peak_count[2];                /* peaks remembered in the last second   */
    uint8_t  mode;                         /* cs_mode_t value in use                */
    bool     endstop_active[2];            /* endstop level raised the current      */
    bool     failsafe_active[2];           /* side runs on the fallback current     */
} hal_diag_t;

typedef struct {
    /* Read the latest conversion of all channels: left-justified 16-bit counts,
     * 0..65535 = 0..5 V. Called once per 1 kHz tick. Returns the mask of channels
     * (bit HAL_CH_x) that hold a new conversion since the previous call; a channel
     * without one (not converted, converter error, frame lost) is left as it was. */
    uint8_t (*adc_read)(void *ctx, uint16_t counts[HAL_ADC_CHANNELS]);
    /* Set the current-driver setpoint of one side (0 = left, 1 = right), mA,
     * 0..2000. Called once per side per control step (200 Hz). */
    void (*driver_write_ma)(void *ctx, uint32_t side, uint16_t current_ma);
    /* Milliseconds since power-up (wraps at 2^32). */
    uint32_t (*tick_ms)(void *ctx);
    /* Publish one control step's diagnostics (CAN status frame, log, LED...). */
    void (*diag_publish)(void *ctx, const hal_diag_t *diag);
    void *ctx;           /* the port's own state, passed back on every call */
} hal_port_t;

#endif /* HAL_H */
