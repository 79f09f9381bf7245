/* SPDX-License-Identifier: Apache-2.0 */
/* sigcond.h — the ECU's signal-conditioning chain for the six ADC channels
 * (docs/design.md §4), run at 1 kHz, output at 200 Hz.
 *
 * Per channel, per 1 kHz sample:
 *   1. rail check (adc_cal_is_rail): on the displacement and relative-velocity channels a
 *      rail sample is a fault: it is replaced by the channel's last good value, so a fault
 *      never enters the filter, and reported in rail_fault_mask. On the two accelerometers
 *      (+-1 g) a rail sample is first a physical over-range: the cab really accelerates
 *      beyond full scale (a bump-stop impact clips them for 20-40 ms), so the sample is
 *      used as read (full scale, the best reading the sensor gives) and reported in
 *      overrange_mask, not as a fault. Only a run of more than
 *      SIGCOND_OVERRANGE_MAX_SAMPLES consecutive rail samples (a stuck or shorted sensor,
 *      not an impact) is a fault: from then on the channel holds its last non-rail value
 *      and reports rail_fault_mask until a sample leaves the rail;
 *   2. counts -> engineering units (adc_cal: um, um/s, um/s^2; exact, rounded);
 *   3. 2nd-order Butterworth low-pass (biquad, error < 1 LSB): 15 Hz on the two
 *      relative displacements, 40 Hz on the relative velocities and accelerations (a
 *      departure from Marcu's 15 Hz everywhere, docs/design.md §10.1: 15 Hz is 16 ms
 *      of delay at 7 Hz, 40 Hz is 5.7 ms, and the skyhook switching needs the velocities on time; 40 Hz is
 *      still -16.5 dB at the 100 Hz Nyquist frequency of the 200 Hz control rate and
 *      -30 dB at 193 Hz, which folds onto 7 Hz);
 *   4. on the acceleration channels: the absolute velocity above each damper from the
 *      filtered acceleration (vabs_est: (s + w_a)/(s + w_c)^2, which undoes the sensor's
 *      0.5 Hz AC coupling; 1 kHz).
 * Every fifth sample (samples 5, 10, 15, ... counted from 1 after init/reset) the chain
 * is decimated to 200 Hz: the outputs of that sample are published (no averaging: the
 * low-passes are the anti-alias filters).
 *
 * After init/reset every filter and integrator is at rest and every channel's last good
 * value is 0 (mid-scale, 0 V from the sensor): the first outputs carry the low-pass's
 * start-up transient (time constant 1/(zeta w_n) = 15 ms at 15 Hz, 5.6 ms at 40 Hz:
 * about 70 ms and 26 ms to settle to 1 %).
 * Cost: O(1) per sample: 6 biquads and 2 velocity estimators (4 leaky integrators), all
 * inline, 6 count conversions (one multiply-accumulate each, inline with the channel's
 * constant sensitivity: one call per channel, no channel loop), no division. Measured: the
 * 1 kHz sample step (ecu_sample_step, the scripted HAL port's read included) takes median
 * 480, worst 560 (mean 499) Cortex-M4 instructions on tests/vectors/adc_road.csv, to 40
 * instructions (tools/bench/run --only m4 --runs 1, which prints the sample step).
 */
#ifndef SIGCOND_H
#define SIGCOND_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "cs_types.h"
#include "biquad.h"
#include "vabs_est.h"

/* Samples per control step: 1 kHz -> 200 Hz. */
#define SIGCOND_DECIMATION  5U

/* Longest run of rail samples on an accelerometer that is still an over-range, not a
 * fault: 50 ms (ten control steps). A bump-stop impact keeps the cab beyond 1 g for
 * 20-40 ms (26 ms measured in the closed loop at the 55 mph bump); a sensor stuck at a
 * rail stays there. */
#define SIGCOND_OVERRANGE_MAX_SAMPLES  50U

/* One 200 Hz output, per side (index CS_SIDE_L, CS_SIDE_R). */
typedef struct {
    int32_t d_um[2];           /* relative displacement, um, filtered                 */
    int32_t vrel_umps[2];      /* relative velocity across the damper, um/s, filtered */
    int32_t vabs_umps[2];      /* absolute velocity of the cab above the damper, um/s */
    int32_t acc_umps2[2];      /* cab acceleration above the damper, um/s^2, filtered
                                  (AC coupled by the sensor)                         */
    uint8_t rail_fault_mask;   /* bit HAL_CH_x set if that channel had a rail fault
                                  in the last SIGCOND_DECIMATION samples              */
    uint8_t overrange_mask;    /* bit HAL_CH_ACC_x set if that accelerometer was over
                                  range (a rail sample that is not yet a fault) in the
                                  last SIGCOND_DECIMATION samples                     */
} sigcond_out_t;

/* Instance: the whole chain's state. */
typedef struct {
    biquad_t lp[HAL_ADC_CHANNELS];          /* low-pass per channel, index HAL_CH_x    */
    vabs_est_t vabs[CS_NUM_SIDES];          /* velocity estimator per side             */
    int32_t last_good[HAL_ADC_CHANNELS];    /* last non-rail sample, engineering units */
    uint8_t rail_run[CS_NUM_SIDES];         /* consecutive rail samples per accelerometer,
                                               saturating at 255                       */
    uint8_t fault_mask;                     /* rail faults since the last output       */
    uint8_t overrange_mask;                 /* over-range samples since the last output */
    uint8_t phase;                          /* samples since the last output, 0..4     */
} sigcond_t;

/**
 * @brief  Load the filter coefficients and reset.
 * @param[out] s  the chain's state; NULL: nothing.
 */
void sigcond_init(sigcond_t *s);

/**
 * @brief  Back to the state right after init (filters at rest, last good = 0, phase 0, no
 *         faults, no over-range run).
 * @param[in,out] s  the chain's state; NULL: nothing.
 */
void sigcond_reset(sigcond_t *s);

/**
 * @brief  Restart one side's absolute-velocity integrator from rest (v_abs = 0), e.g. when
 *         that side's inputs come back after a fault: what it integrated from held samples
 *         is not a velocity. Filters and the other side untouched.
 * @param[in,out] s     the chain's state; NULL: nothing.
 * @param[in]     side  CS_SIDE_L or CS_SIDE_R; >= CS_NUM_SIDES: nothing.
 */
void sigcond_reset_side_velocity(sigcond_t *s, uint32_t side);

/**
 * @brief  One 1 kHz sample through the chain: rail check, calibration, low-pass, absolute
 *         velocity (steps 1-4 above; formats and rounding of each in adc_cal.h, biquad.h,
 *         vabs_est.h).
 * @param[in,out] s       the chain's state.
 * @param[in]     counts  the six left-justified ADC words, 0..65535, index HAL_CH_x.
 * @param[out]    out     the 200 Hz output (units in sigcond_out_t), written only when true
 *                        is returned.
 * @return true on every SIGCOND_DECIMATION-th sample (then *out is written); otherwise
 *         false and *out untouched. NULL s, counts or out: false, nothing changes.
 */
bool sigcond_sample(sigcond_t *s, const uint16_t counts[HAL_ADC_CHANNELS], sigcond_out_t *out);

#endif /* SIGCOND_H */
