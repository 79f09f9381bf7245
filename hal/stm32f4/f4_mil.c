/* SPDX-License-Identifier: Apache-2.0 */
/* f4_mil.c — the MCU-in-the-loop port (f4_mil.h). */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "hal.h"
#include "hal_host.h"
#include "cs_frames.h"
#include "f4_can.h"
#include "f4_hal.h"
#include "f4_mil.h"

static void f4_mil_send(void *send_ctx, const cs_can_frame_t *frame);
static uint8_t f4_mil_adc_read(void *ctx, uint16_t counts[HAL_ADC_CHANNELS]);
static void f4_mil_driver_write_ma(void *ctx, uint32_t side, uint16_t current_ma);
static uint32_t f4_mil_tick_ms(void *ctx);
static void f4_mil_diag_publish(void *ctx, const hal_diag_t *diag);
static bool f4_mil_config_request(void *ctx, hal_config_req_t *req);
static void f4_mil_config_ack(void *ctx, const hal_config_ack_t *ack);
static void f4_mil_fill_ring(f4_mil_t *mil);

#define F4_MIL_RING_MASK (F4_MIL_RING - 1U)

/* The host port's frames out through bxCAN1's mailboxes (dropped frames counted there). */
static void f4_mil_send(void *send_ctx, const cs_can_frame_t *frame)
{
    /* MISRA Ref 11.5.1 [HAL context pointer] */
    f4_mil_t *mil = (f4_mil_t *)send_ctx;

    if (mil != NULL) {
        (void)f4_can_send(&mil->board->can, frame);
    }
}

/* The sample the host port assembled for this tick (LOCKSTEP: one per SEQ). */
static uint8_t f4_mil_adc_read(void *ctx, uint16_t counts[HAL_ADC_CHANNELS])
{
    /* MISRA Ref 11.5.1 [HAL context pointer] */
    f4_mil_t *mil = (f4_mil_t *)ctx;

    mil->ticks++;
    return mil->host_port.adc_read(mil->host_port.ctx, counts);
}

/* Recorded by the host port for DAMPER_CMD; the DACs stay at 0 mA (the plant's dampers
 * take the command). */
static void f4_mil_driver_write_ma(void *ctx, uint32_t side, uint16_t current_ma)
{
    /* MISRA Ref 11.5.1 [HAL context pointer] */
    const f4_mil_t *mil = (const f4_mil_t *)ctx;

    mil->host_port.driver_write_ma(mil->host_port.ctx, side, current_ma);
}

/* The ECU's clock is the sample count (host port), as in the HIL's lockstep ECU node. */
static uint32_t f4_mil_tick_ms(void *ctx)
{
    /* MISRA Ref 11.5.1 [HAL context pointer] */
    const f4_mil_t *mil = (const f4_mil_t *)ctx;

    return mil->host_port.tick_ms(mil->host_port.ctx);
}

/* The board's diagnostics and CAN status, then DAMPER_CMD and ECU_STATUS (host port). */
static void f4_mil_diag_publish(void *ctx, const hal_diag_t *diag)
{
    /* MISRA Ref 11.5.1 [HAL context pointer] */
    f4_mil_t *mil = (f4_mil_t *)ctx;

    mil->board->last_diag = *diag;
    mil->board->diag_count++;
    f4_can_status(&mil->board->can);
    mil->host_port.diag_publish(mil->host_port.ctx, diag);
}

static bool f4_mil_config_request(void *ctx, hal_config_req_t *req)
{
    /* MISRA Ref 11.5.1 [HAL context pointer] */
    const f4_mil_t *mil = (const f4_mil_t *)ctx;

    return mil->host_port.config_request(mil->host_port.ctx, req);
}

static void f4_mil_config_ack(void *ctx, const hal_config_ack_t *ack)
{
    /* MISRA Ref 11.5.1 [HAL context pointer] */
    const f4_mil_t *mil = (const f4_mil_t *)ctx;

    mil->host_port.config_ack(mil->host_port.ctx, ack);
}

void f4_mil_init(f4_mil_t *mil, hal_port_t *port, f4_hal_board_t *board)
{
    if ((mil != NULL) && (port != NULL) && (board != NULL)) {
        mil->board = board;
        hal_host_init(&mil->host, &mil->host_port, HAL_HOST_LOCKSTEP, &f4_mil_send, mil);
        mil->ring_head = 0U;
        mil->ring_count = 0U;
        mil->ring_peak = 0U;
        mil->ring_full = 0U;
        mil->ticks = 0U;
        mil->passes = 0U;
        mil->passes_seen = 0U;
        mil->watchdog_held = 0U;
        f4_can_enable_sensors(&board->can);
        port->adc_read = &f4_mil_adc_read;
        port->driver_write_ma = &f4_mil_driver_write_ma;
        port->tick_ms = &f4_mil_tick_ms;
        port->diag_publish = &f4_mil_diag_publish;
        port->config_request = &f4_mil_config_request;
        port->config_ack = &f4_mil_config_ack;
        port->ctx = mil;
    }
}

/* FIFO0 into the ring, oldest first, while it has room (full: the rest stay in FIFO0). */
static void f4_mil_fill_ring(f4_mil_t *mil)
{
    f4_can_t *can = &mil->board->can;
    bool more = true;

    (void)f4_can_rx_overrun(can);
    while (more) {
        if (mil->ring_count == F4_MIL_RING) {
            if (f4_can_pending(can)) {
                mil->ring_full++;
            }
            more = false;
        } else {
            const uint32_t tail = (mil->ring_head + mil->ring_count) & F4_MIL_RING_MASK;

            more = f4_can_read(can, &mil->ring[tail]);
            if (more) {
                mil->ring_count++;
                if (mil->ring_count > mil->ring_peak) {
                    mil->ring_peak = mil->ring_count;
                }
            }
        }
    }
}

uint32_t f4_mil_poll(f4_mil_t *mil)
{
    uint32_t what = F4_MIL_IDLE;

    if (mil != NULL) {
        mil->passes++;
        f4_mil_fill_ring(mil);
        if (hal_host_ticks_due(&mil->host) > 0U) {
            what = F4_MIL_TICK;
        } else if (mil->ring_count > 0U) {
            const hal_host_event_t ev = hal_host_on_frame(&mil->host, &mil->ring[mil->ring_head]);

            mil->ring_head = (mil->ring_head + 1U) & F4_MIL_RING_MASK;
            mil->ring_count--;
            if ((ev == HAL_HOST_EV_CONFIG) || (ev == HAL_HOST_EV_CONFIG_BAD)) {
                what = F4_MIL_CONFIG;
            } else if (hal_host_ticks_due(&mil->host) > 0U) {
                what = F4_MIL_TICK;
            } else {
                /* a half, a late half, a rejected or ignored frame: nothing due */
            }
        } else {
            /* nothing received */
        }
    }
    return what;
}

bool f4_mil_alive(f4_mil_t *mil)
{
    bool alive = false;

    if (mil != NULL) {
        const uint32_t passes = mil->passes;

        alive = (passes != mil->passes_seen);
        if (alive) {
            mil->passes_seen = passes;
        } else {
            mil->watchdog_held++;
        }
    }
    return alive;
}
