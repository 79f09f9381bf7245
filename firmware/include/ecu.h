/* SPDX-License-Identifier: Apache-2.0 */
/* ecu.h — the ECU task: the whole controller behind hal.h.
 *
 * Timing: ecu_sample_step() at 1 kHz (SysTick), ecu_control_step() at 200 Hz, on every
 * fifth sample, when ecu_sample_step() returns true; ecu_tick() does both in one call.
 * Both must run in the same context (e.g. both in the tick interrupt, as hal/target
 * does): the sample step accumulates the rail and stale masks that the control step
 * consumes and clears, with no locking between them. One ecu_t holds every state of the
 * firmware (no globals).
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

/* Initialise every state, load the default configuration, command 0 mA on both sides
 * until the first control step. port must stay valid; NULL ecu or port: nothing. */
void ecu_init(ecu_t *ecu, const hal_port_t *port);

/* One 1 kHz sample: read the ADC, track stale channels, run the sensor chain.
 * Returns true when a 200 Hz control step is due (every fifth sample). */
bool ecu_sample_step(ecu_t *ecu);

/* One 200 Hz control step: controller per side, fail-safe, driver writes, diagnostics. */
void ecu_control_step(ecu_t *ecu);

/* ecu_sample_step() and, when due, ecu_control_step(). */
void ecu_tick(ecu_t *ecu);

/* Apply a run-time configuration request (config.h rules): CS_OK and the new set from
 * the next control step, or the reason and the running set unchanged. */
cs_status_t ecu_configure(ecu_t *ecu, const cs_config_t *request);

#endif /* ECU_H */
