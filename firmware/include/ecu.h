/* SPDX-License-Identifier: Apache-2.0 */
/* ecu.h — the ECU task: the whole controller behind hal.h.
 *
 * Timing: ecu_sample_step() at 1 kHz (SysTick), ecu_control_step() at 200 Hz, on every
 * fifth sample, when ecu_sample_step() returns true; ecu_tick() does both in one call.
 * Both must run in the same context (e.g. both in the tick interrupt, as hal/target
 * does): the sample step accumulates the rail and stale masks that the control step
 * consumes and clears, with no locking between them. One ecu_t holds every state of the
 * firmware (no globals).
 *
 * Cost, measured on the Cortex-M4 image (arm-none-eabi-gcc -O2; tools/bench/run --only m4
 * --runs 1: ecu-cycles.elf under qemu -icount, tests/vectors/adc_road.csv, default
 * configuration, hsac on both sides, the scripted HAL port; to 40 instructions): sample
 * step median 480, worst 560 (mean 500); control step (both sides) median 1760, worst 1960
 * (mean 1702; the mean moves by some 10 instructions with the code's layout alone, the
 * median by a count where it sits on a count's edge); one 1 kHz tick worst 2520
 * instructions. adc_road.csv never reaches the bump stops: there hsac adds the stop's need
 * (endstop.h, about 180 instructions a side). The per-step work of the modules is inline where a call cost a fair part
 * of it (fx.h, biquad.h, leaky_int.h, vabs_est.h, ceiling.h, endstop.h, bump_event.h,
 * failsafe.h, freq_gain.h, schedule.h, skyhook.h); no path from ecu_tick calls a 64-bit
 * division helper (gate_no_ldiv) or clears the 5 s window (an ECU-driven reset,
 * hsac_reset, is O(1)).
 */
#ifndef ECU_H
#define ECU_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "cs_types.h"
#include "config.h"
#include "sigcond.h"
#include "hsac.h"
#include "failsafe.h"

typedef struct {
    const hal_port_t *port;                 /* the board, never NULL after init      */
    cs_config_t config;                     /* the running configuration             */
    sigcond_t sig;                          /* sensor chain, six channels            */
    sigcond_out_t sig_out;                  /* latest 200 Hz output of the chain     */
    hsac_side_t ctrl[CS_NUM_SIDES];         /* controller per side                   */
    failsafe_t failsafe[CS_NUM_SIDES];      /* fail-safe supervisor per side         */
    uint16_t counts[HAL_ADC_CHANNELS];      /* latest counts (held when not fresh)   */
    uint16_t stale_ms[HAL_ADC_CHANNELS];    /* consecutive samples without new data  */
    uint8_t rail_mask;                      /* rail faults since the last control    */
    uint8_t stale_mask;                     /* stale channels since the last control */
    uint8_t overrange_sides;                /* bit per side: over range at the last
                                               control step (for the event count)     */
    hal_diag_t diag;                        /* last published diagnostics            */
} ecu_t;

/**
 * @brief  Initialise every state, load the default configuration, command 0 mA on both sides
 *         until the first control step.
 * @param[out] ecu   ECU state; NULL: nothing.
 * @param[in]  port  HAL port; kept (must stay valid); NULL: nothing.
 */
void ecu_init(ecu_t *ecu, const hal_port_t *port);

/**
 * @brief  One 1 kHz sample: read the ADC, track stale channels, run the sensor chain.
 * @param[in,out] ecu  ECU state (ecu_init); NULL or without a port: nothing, false.
 * @return true when a 200 Hz control step is due (every fifth sample), else false.
 */
bool ecu_sample_step(ecu_t *ecu);

/**
 * @brief  One 200 Hz control step: controller per side, fail-safe, driver writes,
 *         diagnostics.
 * @param[in,out] ecu  ECU state (ecu_init); NULL or without a port: nothing.
 */
void ecu_control_step(ecu_t *ecu);

/**
 * @brief  ecu_sample_step() and, when it says a control step is due, ecu_control_step().
 * @param[in,out] ecu  ECU state (ecu_init); NULL: nothing.
 */
void ecu_tick(ecu_t *ecu);

/**
 * @brief  Apply a run-time configuration request (config.h rules), used from the next
 *         control step on.
 * @param[in,out] ecu      ECU state.
 * @param[in]     request  the configuration asked for.
 * @return CS_E_NULL if ecu is NULL; else config_apply()'s result: CS_OK with the new set in
 *         force, or the reason (config_validate) with the running set unchanged.
 */
cs_status_t ecu_configure(ecu_t *ecu, const cs_config_t *request);

/**
 * @brief  Serve the port's configuration channel: take one request (hal_config_request()),
 *         apply it as ecu_configure() does, with K_F kept from the running set, and answer
 *         it (hal_config_ack(): the result and the set running afterwards). Call it in the
 *         context that runs ecu_tick(), between ticks (the HIL node: when the port reports
 *         a request; a target: after ecu_tick() in the tick handler); a request applies
 *         from the next control step on.
 * @param[in,out] ecu     ECU state (ecu_init); NULL or without a port: nothing, false.
 * @param[out]    result  the result sent, when true is returned; NULL allowed.
 * @return true if a request was taken and answered, false if none was pending (or the
 *         port has no configuration channel). The result is CS_OK (the request is in force),
 *         or the reason it was refused, the running set unchanged: CS_E_MODE for a mode
 *         outside cs_mode_t, else config_validate()'s reason; a malformed request
 *         (hal_config_req_t.malformed) is never applied: config_validate()'s reason, or
 *         CS_E_MODE when its values are valid.
 */
bool ecu_config_poll(ecu_t *ecu, cs_status_t *result);

#endif /* ECU_H */
