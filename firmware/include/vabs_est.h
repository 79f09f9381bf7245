/* SPDX-License-Identifier: Apache-2.0 */
/* vabs_est.h — absolute velocity of the cab above a damper from its accelerometer, run at
 * 1 kHz, one instance per side.
 *
 * The accelerometer reaches the ECU AC coupled, H_a(s) = s / (s + w_a), w_a = 2 pi *
 * CS_CAL_ACC_HIGHPASS_MHZ (cs_sensor_cal.h: 0.5 Hz). The estimator is
 *     V(s) = A_m(s) * (s + w_a) / (s + w_c)^2,  w_c = 2 pi * LEAKY_INT_FC_MHZ (0.2 Hz),
 * so that from the true acceleration V = A * (1/s) * s^2 / (s + w_c)^2: an integrator
 * behind a second-order high-pass at 0.2 Hz. The zero cancels the sensor's pole; the
 * double pole keeps the DC gain finite (an accelerometer offset gives a bounded velocity
 * offset, not a ramp). Against the true cab velocity the estimate has gain 0.982 and 15
 * degrees of lead at 1.5 Hz (the cab's dominant frequency on the road), 0.997 and 6.5
 * degrees at 3.5 Hz. A single leaky integrator 1/(s + w) behind the 0.5 Hz AC coupling
 * reads about half the true velocity through a slow bump rebound (Marcu 2009 §8.5's
 * skyhook then commands almost nothing), which is why the zero is there.
 *
 * Realisation: partial fractions, two cascaded leaky integrators L(s) = 1/(s + w_c):
 *     y1 = L * a,  y2 = L * y1,  v = y1 + (w_a - w_c) * y2.
 *   VABS_EST_K_Q24 = (w_a - w_c) * 2^24, rounded = 31624307 (1.88495559 1/s).
 * Formats: a in um/s^2, int32 (saturated by leaky_int to [LEAKY_INT_IN_MIN,
 * LEAKY_INT_IN_MAX]); y1 in um/s, y2 in um (each the leaky integrator's rounded output,
 * |.| <= 2^24); v in um/s, int32: |y1| + |K y2| <= 2^24 + 2^25, no saturation needed.
 * Rounding: (w_a - w_c) * y2 rounded half up to 1 um/s (|y2 * K| < 2^49, exact).
 * Error vs the real-valued cascade on the same input: within 1 um/s from y1, plus
 * 1.885 * (error of y2 <= 0.8 um from y1's rounding through L's DC gain 0.796 s,
 * + 1 um of its own rounding) + 0.5: within 5 um/s.
 * Cost: two leaky_int steps, one 32x32 -> 64 bit multiply, no division.
 */
#ifndef VABS_EST_H
#define VABS_EST_H

#include <stddef.h>
#include <stdint.h>
#include "fx.h"
#include "leaky_int.h"

#define VABS_EST_K_FRAC_BITS  24U
#define VABS_EST_K_Q24        31624307   /* (w_a - w_c) * 2^24, checked by the test */

typedef struct {
    leaky_int_t li1;      /* 1/(s + w_c) of the acceleration: um/s */
    leaky_int_t li2;      /* 1/(s + w_c) of li1's output: um       */
} vabs_est_t;

/**
 * @brief  Both integrators at rest (v = 0).
 * @param[out] s  state; NULL is ignored.
 */
void vabs_est_init(vabs_est_t *s);

/**
 * @brief  Same as vabs_est_init (CMSIS-style reset).
 * @param[out] s  state; NULL is ignored.
 */
void vabs_est_reset(vabs_est_t *s);

/**
 * @brief  One 1 kHz sample.
 * @param[in,out] s         state; NULL returns 0.
 * @param[in]     acc_umps2 measured (AC-coupled, low-passed) acceleration, um/s^2, any
 *                          int32 (saturated to [LEAKY_INT_IN_MIN, LEAKY_INT_IN_MAX]).
 * @return absolute velocity estimate, um/s, |v| < 2^25.6 for any state (|y1| <= 2^24,
 *         |1.885 y2| < 2^24.92; about 2^25 from reset; no saturation needed).
 *         Inline: two run per 1 kHz sample (sigcond).
 */
static inline int32_t vabs_est_process(vabs_est_t *s, int32_t acc_umps2)
{
    int32_t v = 0;
    if (s != NULL) {
        const int32_t y1_umps = leaky_int_process(&s->li1, acc_umps2);
        const int32_t y2_um = leaky_int_process(&s->li2, y1_umps);
        /* |y2| <= 2^24, K < 2^25: the product < 2^49, exact in 64 bits; the sum < 2^26. */
        const uint64_t half_u = (uint64_t)1U << (VABS_EST_K_FRAC_BITS - 1U);
        const int64_t half = (int64_t)half_u;
        const int64_t y2_k = (int64_t)y2_um * VABS_EST_K_Q24;
        const int32_t zero_umps = (int32_t)fx_floor_shift_s64(y2_k + half, VABS_EST_K_FRAC_BITS);
        v = y1_umps + zero_umps;
    }
    return v;
}

#endif /* VABS_EST_H */
