/* SPDX-License-Identifier: Apache-2.0 */
/* hal_host.h — the host HAL port: the ECU task behind CAN frames (the HIL,
 * hil/transport/README.md).
 *
 * ADC samples come from SENSOR_A / SENSOR_B frames (can/cabsusp.dbc), current-driver
 * writes and diagnostics go out as DAMPER_CMD and ECU_STATUS, an ECU_CONFIG request is
 * handed to the ECU by the config_request op (the ECU polls it: ecu_config_poll()) and the
 * ECU's answer (config_ack) goes out as ECU_CONFIG_ACK. Like every port, it never sees the
 * ECU's state (hal.h); the frames' meaning to the ECU is hal/can/hal_can.h. Every received frame
 * goes through a cs_rx_t (CS_RX_SUB_ECU), so each rejection is counted under one reason.
 * The port sends through a callback given at init (the bus belongs to the caller).
 * The STM32F4's MCU-in-the-loop image runs this port on the board (hal/stm32f4/f4_mil.h:
 * HAL_HOST_LOCKSTEP, no frame times, sending through bxCAN1's mailboxes).
 *
 * Channels per frame: SENSOR_A = LLV, RLV, VREL_L (HAL_CH 0..2, mask 0x07);
 *                     SENSOR_B = VREL_R, ACC_L, ACC_R (HAL_CH 3..5, mask 0x38).
 *
 * Two clocks (hal_host_mode_t):
 *  LOCKSTEP  the ECU clock is the sample sequence SEQ. The port assembles one sample at a
 *            time (the "open" SEQ). A sample is ready when both frames of its SEQ
 *            arrived, or, with one frame only, when a frame of a newer SEQ arrives
 *            (the missing half is then stale for that tick, counted in `incomplete`).
 *            hal_host_ticks_due() then says how many ecu_tick() calls are due: one per
 *            SEQ from the one after the last ticked up to the ready one. The ticks for
 *            SEQs that never arrived (a SEQ gap of n) read no fresh channel, so the
 *            firmware's stale counters advance exactly as on a target whose frames were
 *            lost; the last tick reads the ready sample. A half arriving for a SEQ that
 *            is already closed is counted in `late_halves` and not used.
 *  REALTIME  the caller ticks on its own 1 kHz clock. Every accepted SENSOR frame
 *            updates its three channels at once and marks them fresh; adc_read returns
 *            the channels fresh since the previous adc_read and clears the mask.
 * DAMPER_CMD carries the SEQ of the sample whose tick ran the control step (LOCKSTEP),
 * or the newest SENSOR SEQ accepted (REALTIME).
 *
 * Frame times (hal_host_on_frame_at): the 8-bit SEQ wraps, so by itself it cannot tell a
 * gap of 256 samples from none, nor one of 127..255 from a late frame. Given each frame's
 * time (a log's timestamp in a replay, the receive time on a live bus), the receiver
 * resyncs a SENSOR stream after a silence longer than its window (cs_rx_frame_at), and
 * the LOCKSTEP clock measures a silence of 64 ms or more by the time: the number of
 * samples missed is the one congruent to the SEQ jump nearest to the time elapsed. A gap
 * too long for the SEQ (128 samples or more) restarts the clock on the new sample, after
 * that many ticks that read nothing fresh (at most HAL_HOST_GAP_TICKS_MAX, in the same
 * phase modulo the 5-tick control period as the whole gap): whatever its length, a gap of
 * FAILSAFE_STALE_SAMPLES or more makes the channels stale and the next control step puts
 * the side on its fallback current. Without times (hal_host_on_frame) the SEQ alone
 * numbers the samples.
 * C99, integers only, no dynamic memory, no globals.
 */
#ifndef HAL_HOST_H
#define HAL_HOST_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "cs_frames.h"

#define HAL_HOST_MASK_A 0x07U    /* channels carried by SENSOR_A */
#define HAL_HOST_MASK_B 0x38U    /* channels carried by SENSOR_B */
#define HAL_HOST_NO_TIME CS_RX_NO_TIME   /* no time known for a frame              */
#define HAL_HOST_SAMPLE_US 1000          /* the sample period the times count in   */
#define HAL_HOST_GAP_TICKS_MAX 1000U     /* ticks run for a gap the SEQ cannot tell */

typedef enum {
    HAL_HOST_LOCKSTEP = 0,
    HAL_HOST_REALTIME = 1
} hal_host_mode_t;

/* What a received frame was (hal_host_on_frame). */
typedef enum {
    HAL_HOST_EV_HALF = 0,        /* a SENSOR frame accepted; its sample is not ready yet  */
    HAL_HOST_EV_SAMPLE = 1,      /* LOCKSTEP: a sample is ready, ticks are due            */
    HAL_HOST_EV_CONFIG = 2,      /* an ECU_CONFIG request accepted: ecu_config_poll()     */
    HAL_HOST_EV_CONFIG_BAD = 3,  /* an ECU_CONFIG out of range: ecu_config_poll() answers
                                  * with the reason (a malformed request), nothing changes */
    HAL_HOST_EV_LATE_HALF = 4,   /* LOCKSTEP: SENSOR frame of a SEQ already closed        */
    HAL_HOST_EV_IGNORED = 5,     /* a contract frame not for the ECU (cs_rx IGNORED)      */
    HAL_HOST_EV_REJECTED = 6     /* refused by the receiver; counted in rx                */
} hal_host_event_t;

/* Sends one frame on the bus. */
typedef void (*hal_host_send_fn)(void *send_ctx, const cs_can_frame_t *frame);

typedef struct {
    uint8_t seq;                         /* SEQ of the sample                        */
    uint8_t mask;                        /* HAL_HOST_MASK_A / _B: halves present     */
    uint16_t counts[HAL_ADC_CHANNELS];   /* counts of the halves present             */
    uint32_t gap_ticks;                  /* ticks for samples missed before it, when
                                          * the time measured a gap the SEQ cannot  */
} hal_host_sample_t;

typedef struct {
    hal_host_mode_t mode;
    cs_rx_t rx;                          /* receiver: counts by stream and reason    */
    cs_tx_t tx;                          /* transmit counters                        */
    hal_host_send_fn send;
    void *send_ctx;
    /* ADC side */
    uint16_t counts[HAL_ADC_CHANNELS];   /* latest counts (REALTIME: as they arrive) */
    uint8_t fresh;                       /* channels fresh since the last adc_read   */
    bool have_sensor;                    /* a SENSOR frame accepted since init       */
    uint8_t last_seq;                    /* newest SENSOR SEQ accepted               */
    int64_t last_sensor_us;              /* its time, HAL_HOST_NO_TIME if unknown    */
    /* LOCKSTEP sample assembly and ECU clock */
    bool open;                           /* a sample is being assembled              */
    hal_host_sample_t open_sample;
    bool ready;                          /* a closed sample waits for its tick       */
    hal_host_sample_t ready_sample;
    bool clock_started;                  /* next_seq is valid                        */
    uint8_t next_seq;                    /* SEQ the next tick stands for             */
    bool restart;                        /* a sample after a gap the SEQ cannot tell
                                          * is open or waits: lateness is judged
                                          * against restart_seq, not next_seq        */
    uint8_t restart_seq;
    uint8_t tick_seq;                    /* SEQ of the tick in progress / last tick  */
    uint32_t tick_ms;                    /* adc_read calls since init                */
    /* outputs */
    uint16_t current_ma[CS_FR_SIDES];    /* last driver write per side, mA           */
    uint32_t writes[CS_FR_SIDES];        /* driver writes per side                   */
    hal_diag_t diag;                     /* last diagnostics published               */
    uint32_t diag_count;                 /* control steps published                  */
    /* ECU_CONFIG */
    cs_ecu_config_t cfg_req;             /* last ECU_CONFIG decoded                  */
    bool cfg_pending;                    /* a request (good or bad) not handed over  */
    bool cfg_bad;                        /* it was out of range (CS_RX_E_RANGE)      */
    bool cfg_awaiting;                   /* handed over, its answer not yet sent     */
    uint8_t cfg_ack_req_id;              /* REQ_ID the answer echoes                 */
    /* statistics */
    uint32_t samples_complete;           /* LOCKSTEP: samples with both halves       */
    uint32_t incomplete;                 /* LOCKSTEP: samples closed with one half   */
    uint32_t late_halves;                /* LOCKSTEP: halves for a closed SEQ        */
    uint32_t missing_ticks;              /* LOCKSTEP: ticks for SEQs never received  */
    uint32_t time_gaps;                  /* LOCKSTEP: gaps measured by time beyond
                                          * the SEQ (clock restarts)                 */
    uint32_t tx_frames;                  /* frames handed to send                    */
    uint32_t tx_encode_errors;           /* frames the encoder refused (not sent)    */
} hal_host_t;

/**
 * @brief  Reset everything (counts mid-scale, nothing fresh, rx on CS_RX_SUB_ECU) and fill
 *         port with the port's functions, ctx = h.
 * @param[out] h         the port's state; NULL: nothing.
 * @param[out] port      the HAL port to fill; NULL: nothing.
 * @param[in]  mode      HAL_HOST_LOCKSTEP or HAL_HOST_REALTIME (the two clocks above).
 * @param[in]  send      how the port sends a frame (DAMPER_CMD, ECU_STATUS, the ACK); NULL:
 *                       nothing is sent.
 * @param[in]  send_ctx  handed to send unchanged.
 */
void hal_host_init(hal_host_t *h, hal_port_t *port, hal_host_mode_t mode,
                   hal_host_send_fn send, void *send_ctx);

/**
 * @brief  Hand one received frame to the port, with its time (see "Frame times" above).
 * @param[in,out] h      the port's state.
 * @param[in]     frame  the frame as received.
 * @param[in]     t_us   its time, us, any epoch (only differences count); HAL_HOST_NO_TIME:
 *                       none.
 * @return what the frame was (hal_host_event_t): HAL_HOST_EV_HALF, _SAMPLE, _CONFIG,
 *         _CONFIG_BAD, _LATE_HALF, _IGNORED, or HAL_HOST_EV_REJECTED (refused by the
 *         receiver and counted in rx; NULL h or frame: HAL_HOST_EV_REJECTED, nothing
 *         counted).
 */
hal_host_event_t hal_host_on_frame_at(hal_host_t *h, const cs_can_frame_t *frame, int64_t t_us);

/**
 * @brief  hal_host_on_frame_at() without a time (HAL_HOST_NO_TIME): the SEQ alone numbers
 *         the samples.
 * @param[in,out] h      the port's state.
 * @param[in]     frame  the frame as received.
 * @return as hal_host_on_frame_at().
 */
hal_host_event_t hal_host_on_frame(hal_host_t *h, const cs_can_frame_t *frame);

/**
 * @brief  LOCKSTEP: the ecu_tick() calls due now. Each ecu_tick() reads one tick's worth;
 *         call until 0 before the next hal_host_on_frame().
 * @param[in] h  the port's state.
 * @return ticks, 0 when no sample is ready (after a gap measured by time, its ticks and
 *         then the sample's); REALTIME or NULL h: 0.
 */
uint32_t hal_host_ticks_due(const hal_host_t *h);

#endif /* HAL_HOST_H */
