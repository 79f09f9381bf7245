/* SPDX-License-Identifier: Apache-2.0 */
/* leaky_int.h — leaky integrator 1/(s + w_c), w_c = 2 pi * 0.2 rad/s, run at 1 kHz: the
 * building block of the absolute-velocity estimator (vabs_est.h cascades two of them).
 * One instance per side, CMSIS-DSP style (caller-owned instance; init, reset, process).
 *
 * Discretisation: exact zero-order hold of 1/(s + w_c) at T = 1 ms (the input is held
 * constant over each sample period):
 *     v[n+1] = p v[n] + (1 - p) / w_c * a[n],  p = exp(-w_c T)
 * computed as v[n+1] = v[n] + eps * (a[n] / w_c - v[n]) with eps = 1 - p, which is the
 * same recursion and makes the DC gain exactly the stored 1/w_c.
 *   LEAKY_INT_EPS_Q33  = eps * 2^33, rounded = 10787651  (eps = 0.00125584782371)
 *   LEAKY_INT_KINV_Q31 = (1/w_c in s) * 2^31, rounded = 1708913189  (0.795774715459 s)
 * Time constant 1/w_c = 0.7958 s (795.8 samples); DC gain 0.7958 s (output unit per
 * input unit per second: um/s per um/s^2, or um per um/s).
 *
 * Formats:
 *   a   input, um/s^2 (or um/s), int32; saturated to [-LEAKY_INT_IN_MAX, +LEAKY_INT_IN_MAX].
 *   v   output, um/s (or um), int32 in [-2^24, +2^24]: v[n+1], the value at the end of the
 *       sample period over which a[n] was held.
 *   state v in Q14 (LEAKY_INT_STATE_FRAC_BITS), int64, saturated to +-LEAKY_INT_STATE_MAX.
 * Rounding: a / w_c rounded half away from zero to Q14, the update rounded half away from
 * zero to Q14, the output rounded half away from zero to 1 um/s. All products < 2^63.
 * Error vs the real-valued recursion on the same input: within 1 um/s (0.5 output
 * rounding, < 0.02 state rounding through the gain 1/eps = 796, < 0.2 from the
 * quantisation of eps at full scale, 4e-10 relative from that of 1/w_c).
 * Cost: 2 multiplies 64x32 bit, no division, O(1).
 */
#ifndef LEAKY_INT_H
#define LEAKY_INT_H

#include <stdint.h>

/* Design values, as integers: corner 0.2 Hz (w_c = 2 pi * 0.2 rad/s) at 1 kHz. */
#define LEAKY_INT_FC_MHZ           200U
#define LEAKY_INT_FS_HZ            1000U

/* Coefficients (see above; checked against the formula by tests/firmware/test_leaky_int.c). */
#define LEAKY_INT_EPS_FRAC_BITS    33U
#define LEAKY_INT_EPS_Q33          10787651
#define LEAKY_INT_KINV_FRAC_BITS   31U
#define LEAKY_INT_KINV_Q31         1708913189

/* Input saturation, um/s^2 (2^24 - 1, 1.7 g; the sensor reads at most 1 g). */
#define LEAKY_INT_IN_MAX           16777215

/* State: Q14, saturated to 2^38 - 1 (just under 2^24 um/s). */
#define LEAKY_INT_STATE_FRAC_BITS  14U
#define LEAKY_INT_STATE_MAX        274877906943LL

typedef struct {
    int64_t v_q14;     /* v[n], um/s, Q14 */
} leaky_int_t;

/* Clear the state (v = 0). NULL: nothing. */
void leaky_int_init(leaky_int_t *s);

/* Clear the state (v = 0). NULL: nothing. */
void leaky_int_reset(leaky_int_t *s);

/* One sample: a in um/s^2 (held over the coming 1 ms), returns v[n+1] in um/s, rounded
 * half away from zero. NULL s: returns 0. */
int32_t leaky_int_process(leaky_int_t *s, int32_t acc_umps2);

#endif /* LEAKY_INT_H */
