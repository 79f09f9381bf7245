/* SPDX-License-Identifier: Apache-2.0 */
/* f4_can.h — bxCAN1 of the STM32F405/F407 for the ECU (README.md "CAN"): 1 Mbit/s on
 * PD0 (RX) / PD1 (TX), one filter bank in identifier-list mode passing ECU_CONFIG to FIFO0
 * (a second bank with SENSOR_A/B is written but left inactive; the MCU-in-the-loop build,
 * f4_mil.h, activates it), transmit into the three mailboxes without waiting.
 * Receive is split in two contexts: the background loop (thread mode) takes frames from
 * FIFO0 and validates them (f4_can_receive()); the SysTick handler takes the one validated
 * request it left (f4_can_take_config()). So the contract receiver cs_rx_frame(), whose
 * frame-time path links a 64-bit division, is not on the tick path at all (gate_no_ldiv_
 * stm32f4). The handover is one slot: written by the background loop only while empty,
 * emptied by the tick only while full; the interrupt never runs the background's part.
 * Frames are the contract's (can/cs_frames.h); the encoders are cs_enc_*().
 * The whole state is one caller-owned f4_can_t (inside f4_hal_board_t).
 */
#ifndef F4_CAN_H
#define F4_CAN_H

#include <stdbool.h>
#include <stdint.h>
#include "cs_frames.h"

/* Bit timing at 1 Mbit/s (RM0090 32.7.7: bit = (1 + BS1 + BS2) tq, tq = BRP / PCLK1,
 * sample point after 1 + BS1 tq). With the PLL, PCLK1 = 42 MHz: BRP 3, 14 tq = 1 + 11 + 2,
 * sample point 12/14 = 85.7 %. On the 16 MHz HSI fallback (undivided APB1): BRP 1,
 * 16 tq = 1 + 13 + 2, sample point 87.5 %. SJW 1 tq in both. Only the HSE crystal is
 * inside CAN's clock tolerance at 1 Mbit/s (0.36 % / 0.31 %); the HSI is not (README.md,
 * CAN). */
#define F4_CAN_PLL_BRP  3U
#define F4_CAN_PLL_BS1  11U
#define F4_CAN_PLL_BS2  2U
#define F4_CAN_HSI_BRP  1U
#define F4_CAN_HSI_BS1  13U
#define F4_CAN_HSI_BS2  2U
#define F4_CAN_SJW      1U

/* f4_can_t.state */
#define F4_CAN_OFF          0U   /* not initialised                                    */
#define F4_CAN_RUNNING      1U   /* normal mode                                       */
#define F4_CAN_INIT_TIMEOUT 2U   /* no INAK after INRQ: not configured, never sends      */
#define F4_CAN_SYNC_TIMEOUT 3U   /* configured, but normal mode not acknowledged (no 11
                                  * recessive bits: no transceiver or bus stuck dominant);
                                  * the hardware joins by itself once the bus is idle,
                                  * and f4_can_status() then moves to F4_CAN_RUNNING  */

typedef struct {
    uint32_t state;            /* F4_CAN_*                                             */
    uint32_t timeouts;         /* mode handshakes that timed out                       */
    uint32_t rx_frames;        /* frames taken from FIFO0                              */
    uint32_t rx_overruns;      /* FIFO0 overruns (FOVR0): at least one frame lost each  */
    uint32_t tx_frames;        /* frames queued into a mailbox                         */
    uint32_t tx_full;          /* frames dropped: all three mailboxes busy             */
    uint32_t tx_not_running;   /* frames dropped: controller not configured            */
    uint32_t tx_encode_errors; /* frames the encoder refused (values out of range)     */
    uint32_t bus_off_events;   /* transitions into bus-off seen in ESR                 */
    uint32_t error_passive_events; /* transitions into error passive seen in ESR       */
    uint32_t esr;              /* ESR at the last status read                          */
    bool bus_off;              /* ESR.BOFF at the last status read                     */
    bool error_passive;        /* ESR.EPVF at the last status read                     */
    volatile bool cfg_pending; /* handover slot full: cfg_in waits for the tick        */
    volatile bool cfg_in_malformed; /* cfg_in was refused as out of range             */
    volatile cs_ecu_config_t cfg_in; /* the validated request (background -> tick)      */
    bool cfg_awaiting;         /* a request handed over, its ACK not yet sent (tick)    */
    uint8_t cfg_req_id;        /* REQ_ID of that request                               */
    cs_rx_t rx;                /* contract receiver: ECU_CONFIG subscribed             */
    cs_tx_t tx;                /* rolling counters of ECU_STATUS and ECU_CONFIG_ACK    */
} f4_can_t;

/**
 * @brief  CAN1 and its pins from reset to normal mode: clocks (GPIOD, then CAN1), PD0/PD1
 *         to AF9, init request and acknowledge, bit timing for pclk1_hz, ABOM, the filter
 *         banks, leave init. Each handshake polls at most F4_CLOCK_TIMEOUT_POLLS times.
 * @param[out] can       the driver state (all counters cleared); must not be NULL.
 * @param[in]  pll       true: PCLK1 = 42 MHz (PLL); false: 16 MHz (HSI fallback).
 */
void f4_can_init(f4_can_t *can, bool pll);

/**
 * @brief  Queue one frame into the first empty transmit mailbox; never waits.
 * @param[in,out] can  the driver state; NULL: nothing.
 * @param[in]     f    the frame (11-bit data frame, len 0..8); NULL: nothing.
 * @return true when queued; false when dropped (tx_full or tx_not_running counted).
 */
bool f4_can_send(f4_can_t *can, const cs_can_frame_t *f);

/**
 * @brief  Background loop (thread mode, never the interrupt): when the handover slot is
 *         empty, count and clear a FIFO0 overrun, then take at most the three pending
 *         frames, each released at once and validated by cs_rx_frame() (rejections counted
 *         in rx), until an ECU_CONFIG is accepted or refused as out of range: it fills the
 *         slot (further frames stay in the FIFO). Slot full: nothing read.
 * @param[in,out] can  the driver state; NULL: nothing.
 */
void f4_can_receive(f4_can_t *can);

/**
 * @brief  Count and clear a FIFO0 overrun (FOVR0, rc_w1): at least one frame was lost.
 * @param[in,out] can  the driver state; NULL or not configured: nothing, false.
 * @return true when FOVR0 was set (rx_overruns counted).
 */
bool f4_can_rx_overrun(f4_can_t *can);

/**
 * @brief  Whether FIFO0 holds a frame (FMP0 != 0).
 * @param[in] can  the driver state; NULL or not configured: false.
 * @return true when at least one frame is pending.
 */
bool f4_can_pending(const f4_can_t *can);

/**
 * @brief  Take the oldest frame of FIFO0 as it came (11- or 29-bit, remote flag, DLC
 *         0..15, the eight data bytes), release its mailbox (RFOM0) and count it in
 *         rx_frames. Nothing is validated here (cs_rx_frame() does that).
 * @param[in,out] can  the driver state; NULL or not configured: false.
 * @param[out]    f    the frame; NULL: false, nothing read.
 * @return true when a frame was taken; false when FIFO0 is empty.
 */
bool f4_can_read(f4_can_t *can, cs_can_frame_t *f);

/**
 * @brief  MCU-in-the-loop build: activate filter bank 1 (SENSOR_A, SENSOR_B to FIFO0,
 *         written by f4_can_init()) next to bank 0, under FINIT.
 * @param[in,out] can  the driver state after f4_can_init(); NULL or not configured
 *                     (F4_CAN_OFF, F4_CAN_INIT_TIMEOUT): nothing.
 */
void f4_can_enable_sensors(f4_can_t *can);

/**
 * @brief  Tick (the context of ecu_config_poll()): empty the handover slot.
 * @param[in,out] can        the driver state; NULL: false.
 * @param[out]    cfg        the decoded request (accepted, or refused as out of range);
 *                           NULL: false, slot kept.
 * @param[out]    malformed  true when the receiver refused it as out of range; NULL: false.
 * @return true when a request was taken (each once); false when the slot was empty.
 */
bool f4_can_take_config(f4_can_t *can, cs_ecu_config_t *cfg, bool *malformed);

/**
 * @brief  Read ESR: bus-off and error-passive flags, their transitions counted; in
 *         F4_CAN_SYNC_TIMEOUT, MSR too: F4_CAN_RUNNING once INAK has cleared.
 * @param[in,out] can  the driver state; NULL: nothing.
 */
void f4_can_status(f4_can_t *can);

#endif /* F4_CAN_H */
