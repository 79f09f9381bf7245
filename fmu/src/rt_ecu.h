/* SPDX-License-Identifier: Apache-2.0 */
/* rt_ecu.h — the controller as a step function for a model environment (an FMU, a Simulink
 * S-function or C-Caller block, a rapid-prototyping ECU's task): the unchanged firmware
 * (ecu.h) behind a hal_port_t whose ADC is the caller's input and whose current driver and
 * diagnostics are the caller's outputs. No hardware, no globals, no allocation: the caller
 * owns one rt_ecu_t per controller.
 *
 * Timing: one rt_ecu_step() is one 1 kHz tick of the ECU (ecu_tick): the sensor chain runs
 * on every call, the control law on every fifth (200 Hz), which is when the currents and
 * the diagnostics change. Every channel is a fresh conversion on every call (the model
 * environment delivers one per step), so the stale-channel supervision never trips here.
 * Formats: counts are left-justified 16-bit ADC words, 0..65535 = 0..5 V (hal.h); currents
 * mA 0..CS_I_MAX_MA; the diagnostics are hal_diag_t as published by the firmware.
 * Cost: one ecu_tick per call (O(1), see the firmware's cost table in README.md).
 * rt_ecu_t holds a pointer into itself (the firmware's port): it must not be copied or
 * moved after rt_ecu_init.
 */
#ifndef RT_ECU_H
#define RT_ECU_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "cs_types.h"
#include "config.h"
#include "ecu.h"

typedef struct {
    ecu_t ecu;                              /* the firmware's whole state              */
    hal_port_t port;                        /* the adapter port, ctx = this struct     */
    uint16_t counts[HAL_ADC_CHANNELS];      /* what adc_read returns on this tick      */
    uint32_t tick_ms;                       /* ticks since init, what tick_ms returns  */
    uint16_t current_ma[CS_NUM_SIDES];      /* last driver setpoint per side, mA       */
    hal_diag_t diag;                        /* last diagnostics published              */
    uint32_t diag_count;                    /* control steps run since init            */
} rt_ecu_t;

/* Initialise the firmware with its default configuration (config_defaults) behind the
 * adapter port: counts at mid-scale (0 V from every sensor), tick 0, currents 0 mA (the
 * firmware's ecu_init writes 0 mA to both sides), diagnostics all zero. NULL: nothing. */
void rt_ecu_init(rt_ecu_t *rt);

/* Apply a configuration through ecu_configure (config.h rules): CS_OK and the new set
 * from the next control step, or the reason of the first bad field and the running set
 * unchanged. NULL rt or cfg: CS_E_NULL. */
cs_status_t rt_ecu_configure(rt_ecu_t *rt, const cs_config_t *cfg);

/* One 1 kHz tick on these counts (index HAL_CH_x, any uint16). Returns true when a
 * control step ran on this tick (current_ma and diag are new), false otherwise or for
 * NULL arguments (then nothing changes). */
bool rt_ecu_step(rt_ecu_t *rt, const uint16_t counts[HAL_ADC_CHANNELS]);

#endif /* RT_ECU_H */
