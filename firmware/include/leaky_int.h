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
 *   a   input, um/s^2 (or um/s), int32; saturated to [LEAKY_INT_IN_MIN, LEAKY_INT_IN_MAX]
 *       = [-2^24, 2^24 - 1].
 *   v   output, um/s (or um), int32 in [-2^24, +2^24]: v[n+1], the value at the end of the
 *       sample period over which a[n] was held.
 *   state v in Q14 (LEAKY_INT_STATE_FRAC_BITS), int64 in the int39 range
 *       [-2^38, 2^38 - 1] (LEAKY_INT_STATE_BITS, just under +-2^24 um/s). A stored word is
 *       read modulo 2^39 into that range: every word this module writes is in range and
 *       reads back unchanged; a corrupted one is brought into the format, so no stored
 *       value can overflow the arithmetic.
 * Arithmetic, one sample (each rounding half up, floor(x + 1/2), fx_floor_shift_s64):
 *     u  = a * KINV / 2^17, rounded      Q14, |a * KINV| <= 2^24 * 2^31 = 2^55, |u| < 2^37.7
 *     v1 = v0 + eps * (u - v0), rounded  |u - v0| < 2^38.9, times EPS < 2^62.3: exact
 *     v  = v1 / 2^14, rounded            |v| <= 2^24
 * v0 + eps (u - v0) lies between the integers v0 and u (0 < eps < 1), so its nearest
 * integer v1 does too: the state stays in the int39 range without a clamp. The proof needs
 * 0 < LEAKY_INT_EPS_Q33 < 2^24, 0 < LEAKY_INT_KINV_Q31 < 2^31 and the input limits
 * within [-2^24, 2^24 - 1]; the build fails otherwise (at 1 kHz that is LEAKY_INT_FC_MHZ
 * in 160..311).
 * Error vs the real-valued recursion on the same input: within 1 um/s (0.5 output
 * rounding, < 0.025 state rounding through the gain 1/eps = 796, < 0.2 from the
 * quantisation of eps at full scale, 4e-10 relative from that of 1/w_c).
 * Cost: one 32x32 and one 64x32 -> 64-bit multiply, no division, no branch, O(1); about
 * 30 Cortex-M4 instructions (counted in the arm-none-eabi-gcc -O2 -mcpu=cortex-m4 listing
 * of one call: 28 besides the NULL test, the register saves and the return).
 */
#ifndef LEAKY_INT_H
#define LEAKY_INT_H

#include <stddef.h>
#include <stdint.h>
#include "fx.h"

/* Design values, as integers: corner 0.2 Hz (w_c = 2 pi * 0.2 rad/s) at 1 kHz. */
#define LEAKY_INT_FC_MHZ           200U
#define LEAKY_INT_FS_HZ            1000U

/* Coefficients (see above; checked against the formula by tests/firmware/test_leaky_int.c). */
#define LEAKY_INT_EPS_FRAC_BITS    33U
#define LEAKY_INT_EPS_Q33          10787651
#define LEAKY_INT_KINV_FRAC_BITS   31U
#define LEAKY_INT_KINV_Q31         1708913189

/* Input saturation, um/s^2 (+-2^24, 1.7 g; the sensor reads at most 1 g). */
#define LEAKY_INT_IN_MIN           (-16777216)
#define LEAKY_INT_IN_MAX           16777215

/* State: Q14 in the int39 range, [-2^38, 2^38 - 1] (just under +-2^24 um/s). */
#define LEAKY_INT_STATE_FRAC_BITS  14U
#define LEAKY_INT_STATE_BITS       39U

/* The int39 state proof above: a changed corner, rate or limit must keep these. */
#if (LEAKY_INT_EPS_Q33 <= 0) || (LEAKY_INT_EPS_Q33 >= 16777216)
#error "leaky_int.h: LEAKY_INT_EPS_Q33 must lie in 1..2^24 - 1 (int39 state proof)"
#endif
#if (LEAKY_INT_KINV_Q31 <= 0) || (LEAKY_INT_KINV_Q31 > 2147483647)
#error "leaky_int.h: LEAKY_INT_KINV_Q31 must lie in 1..2^31 - 1 (1/w_c below 1 s)"
#endif
#if (LEAKY_INT_IN_MIN < -16777216) || (LEAKY_INT_IN_MAX > 16777215) || \
    (LEAKY_INT_IN_MIN > LEAKY_INT_IN_MAX)
#error "leaky_int.h: the input limits must lie in [-2^24, 2^24 - 1] (int39 state proof)"
#endif
#if (LEAKY_INT_EPS_FRAC_BITS != 33U) || (LEAKY_INT_KINV_FRAC_BITS != 31U) || \
    (LEAKY_INT_STATE_FRAC_BITS != 14U) || (LEAKY_INT_STATE_BITS != 39U)
#error "leaky_int.h: the range proof is written for EPS Q33, KINV Q31 and an int39 Q14 state"
#endif

typedef struct {
    int64_t v_q14;     /* v[n], um/s, Q14, int39 range */
} leaky_int_t;

/**
 * @brief  Clear the state (v = 0).
 * @param[out] s  state; NULL: nothing.
 */
void leaky_int_init(leaky_int_t *s);

/**
 * @brief  Clear the state (v = 0).
 * @param[out] s  state; NULL: nothing.
 */
void leaky_int_reset(leaky_int_t *s);

/**
 * @brief  One sample of the leaky integrator (arithmetic and error above). Inline: it runs
 *         four times per 1 kHz sample (vabs_est), where a call costs a fair part of its own
 *         arithmetic.
 * @param[in,out] s          state (Q14, int39; a corrupted word is read modulo 2^39).
 * @param[in]     acc_umps2  input a, um/s^2 (or um/s), held over the coming 1 ms, any int32;
 *                           saturated to [LEAKY_INT_IN_MIN, LEAKY_INT_IN_MAX] = [-2^24,
 *                           2^24 - 1].
 * @return v[n+1], um/s (or um), in [-2^24, +2^24], each of the three steps rounded half up
 *         (fx_floor_shift_s64); NULL s: 0.
 */
static inline int32_t leaky_int_process(leaky_int_t *s, int32_t acc_umps2)
{
    int32_t v = 0;
    if (s != NULL) {
        /* The rounding halves, 2^(shift - 1) of each shift below. */
        const uint32_t kinv_shift = LEAKY_INT_KINV_FRAC_BITS - LEAKY_INT_STATE_FRAC_BITS;
        const uint32_t half_kinv_bit = kinv_shift - 1U;
        const uint64_t half_kinv_u = (uint64_t)1U << half_kinv_bit;
        const uint64_t half_eps_u = (uint64_t)1U << (LEAKY_INT_EPS_FRAC_BITS - 1U);
        const uint64_t half_out_u = (uint64_t)1U << (LEAKY_INT_STATE_FRAC_BITS - 1U);
        const int64_t half_kinv = (int64_t)half_kinv_u;
        const int64_t half_eps = (int64_t)half_eps_u;
        const int64_t half_out = (int64_t)half_out_u;
        const int32_t a = fx_clamp_s32(acc_umps2, LEAKY_INT_IN_MIN, LEAKY_INT_IN_MAX);
        const int64_t v0 = fx_wrap_s64(s->v_q14, LEAKY_INT_STATE_BITS);
        /* u = a / w_c, Q14 (ranges above: no term can overflow). */
        const int64_t a_kinv = (int64_t)a * (int64_t)LEAKY_INT_KINV_Q31;
        const int64_t u = fx_floor_shift_s64(a_kinv + half_kinv, kinv_shift);
        const int64_t du_eps = (u - v0) * (int64_t)LEAKY_INT_EPS_Q33;
        const int64_t step = fx_floor_shift_s64(du_eps + half_eps, LEAKY_INT_EPS_FRAC_BITS);
        /* Between v0 and u: in the int39 range, and |v1 / 2^14| <= 2^24 fits an int32. */
        const int64_t v1 = v0 + step;
        s->v_q14 = v1;
        v = (int32_t)fx_floor_shift_s64(v1 + half_out, LEAKY_INT_STATE_FRAC_BITS);
    }
    return v;
}

#endif /* LEAKY_INT_H */
