/* SPDX-License-Identifier: Apache-2.0 */
/* freq_gain.h — the frequency factor of the skyhook level, run at 200 Hz, one instance
 * per side (a departure from Marcu 2009 §8.5's fixed b_sky; why: docs/CONTROLLER.md).
 *
 * b_sky = 50 000 N*s/m and V_o are Marcu's values for the cab at its resonance (3.5 Hz
 * in the lab, ch. 6). On the road the cab moves mostly at 1.2-1.7 Hz, where that b_sky,
 * switched by the no-jerk law, pumps the damper between 0 and 2 A and transmits the
 * frame's 7 Hz beaming into the cab. The factor measures the cab's dominant angular
 * frequency above the damper from its absolute velocity v (vabs_est.h) and its measured
 * acceleration a (the accelerometer through the signal conditioning, AC coupled at
 * 0.5 Hz: the slow motion below 0.5 Hz weighs less in <a^2> than in <v^2>, which the
 * estimator restores, so f reads the part of the motion the driver feels):
 *     w_eff = sqrt(<a^2> / <v^2>),   f = clip(w_eff / w_ref, FREQ_GAIN_F_MIN, 1),
 * with <.> an exponential mean of time constant 2^10 steps (5.12 s, the 5 s of the gain
 * schedule's window) and w_ref = 2 pi * FREQ_GAIN_REF_MHZ (3.5 Hz). hsac uses
 * b_sky * f and V_o / max(f, FREQ_GAIN_VO_F_MIN): full gain at the resonance, where the
 * lab's 37 % cut needs it; lower gain and a softer switch on the road.
 *
 * Formats:
 *   v     input, um/s, int32, clipped to +-FREQ_GAIN_V_MAX_UMPS (2^22 um/s = 4.2 m/s).
 *   a     input, um/s^2, int32, clipped to +-FREQ_GAIN_A_MAX_UMPS2 (2^24, 1.7 g).
 *   <v^2> um^2/s^2 in [0, 2^44], <a^2> um^2/s^4 in [0, 2^48]: int64 (a corrupted
 *         state is clipped to these first); update m += (x^2 - m) / 2^10 rounded half
 *         away from zero.
 *   f     Q16 (65536 = 1.0), FREQ_GAIN_F_MIN_Q16 .. 65536.
 * Evaluation of f without a 64-bit division: with W = w_ref^2 in Q8 (FREQ_GAIN_W2_Q8),
 * f = 1 if 256 <a^2> >= W <v^2> (this includes <v^2> = 0, e.g. right after init: no
 * evidence, full gain), f = F_MIN if 256 <a^2> <= F_MIN^2 W <v^2>; otherwise both are
 * shifted right until W <v^2> < 2^16 (>= 2^15 if it was larger), the ratio is a 32-bit
 * division in Q16 and f = isqrt(ratio * 2^16), truncated. Error of f (the ratio is at
 * least F_MIN^2 = 0.04, so the shifted <a^2> is at least 1310): relative 2^-15 from the
 * shifted denominator, 1/1310 from the numerator, 1/2621 from the ratio's truncation,
 * halved by the square root, plus the root's floor: within 7e-4 relative + 1 Q16 LSB.
 * Cost: 2 squares and 2 multiplies 64 x 32 bit, one 32-bit division, an integer square
 * root (fx_isqrt_u32: two 32-bit divisions, no loop); no 64-bit division. The step is inline
 * here (hsac calls it once per side and control step).
 */
#ifndef FREQ_GAIN_H
#define FREQ_GAIN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "fx.h"

#define FREQ_GAIN_TAU_SHIFT        10U          /* mean over 2^10 steps = 5.12 s       */
#define FREQ_GAIN_REF_MHZ          3500U        /* w_ref = 2 pi * 3.5 Hz               */
#define FREQ_GAIN_W2_Q8            123804U      /* (2 pi * 3.5)^2 * 2^8 = 483.61 1/s^2 */
#define FREQ_GAIN_F_MIN_Q16        13107        /* 0.2                                 */
#define FREQ_GAIN_VO_F_MIN_Q16     16384        /* V_o grows at most 4x                */
#define FREQ_GAIN_V_MAX_UMPS       4194304      /* 2^22 um/s                           */
#define FREQ_GAIN_A_MAX_UMPS2      16777216     /* 2^24 um/s^2 (1.7 g)                 */
#define FREQ_GAIN_ONE_Q16          65536
#define FREQ_GAIN_MS_V_MAX         17592186044416LL   /* 2^44 = (2^22)^2 */
#define FREQ_GAIN_MS_A_MAX         281474976710656LL  /* 2^48 = (2^24)^2 */
/* <v^2> of (5 mm/s)^2: below it the means hold no motion to read a frequency from. */
#define FREQ_GAIN_EVIDENCE_MS_V    25000000LL

typedef struct {
    int64_t ms_v;          /* <v^2>, um^2/s^2                               */
    int64_t ms_a;          /* <a^2>, um^2/s^4                               */
} freq_gain_t;

/**
 * @brief  Means 0 (so f = 1 until the cab moves).
 * @param[out] s  state; NULL is ignored.
 */
void freq_gain_init(freq_gain_t *s);

/**
 * @brief  One step of an exponential mean of x^2: m + (x^2 - m) / 2^FREQ_GAIN_TAU_SHIFT,
 *         the quotient rounded half away from zero (fx_rshift_round_s64).
 * @param[in] m  the mean, 0..2^48 (no overflow for |x| <= 2^24).
 * @param[in] x  the sample, |x| <= 2^24.
 * @return the new mean, between m and x^2.
 */
static inline int64_t freq_gain_mean(int64_t m, int32_t x)
{
    const int64_t sq = (int64_t)x * (int64_t)x;
    return m + fx_rshift_round_s64(sq - m, FREQ_GAIN_TAU_SHIFT);
}

/**
 * @brief  Position of the highest set bit plus one: a CLZ of the non-zero word.
 * @param[in] x  any uint64.
 * @return 0..64; 0 for x == 0.
 */
static inline uint32_t freq_gain_bits(uint64_t x)
{
    const uint32_t hi = (uint32_t)(x >> 32U);
    const uint32_t lo = (uint32_t)x;
    uint32_t n = 0U;
    if (hi != 0U) {
        n = 64U - fx_clz_u32(hi);
    } else if (lo != 0U) {
        n = 32U - fx_clz_u32(lo);
    } else {
        /* 0: no bit set */
    }
    return n;
}

/**
 * @brief  One 200 Hz step: update the means with v and a and return f.
 * @param[in,out] s         state; NULL returns FREQ_GAIN_ONE_Q16 (full gain).
 * @param[in]     vabs_umps absolute velocity above the damper, um/s, any int32.
 * @param[in]     acc_umps2 measured acceleration there, um/s^2, any int32.
 * @return f, Q16, FREQ_GAIN_F_MIN_Q16 .. FREQ_GAIN_ONE_Q16.
 */
static inline int32_t freq_gain_step(freq_gain_t *s, int32_t vabs_umps, int32_t acc_umps2)
{
    int32_t f = FREQ_GAIN_ONE_Q16;
    if (s != NULL) {
        const int32_t v = fx_clamp_s32(vabs_umps, -FREQ_GAIN_V_MAX_UMPS, FREQ_GAIN_V_MAX_UMPS);
        const int32_t a = fx_clamp_s32(acc_umps2, -FREQ_GAIN_A_MAX_UMPS2, FREQ_GAIN_A_MAX_UMPS2);
        /* num = 256 <a^2> < 2^56; den = W <v^2> < 2^17 * 2^44 = 2^61. */
        uint64_t num;
        uint64_t den;
        /* A corrupted state is clipped first to the range the means can reach. */
        s->ms_v = freq_gain_mean(fx_clamp_s64(s->ms_v, 0, FREQ_GAIN_MS_V_MAX), v);
        s->ms_a = freq_gain_mean(fx_clamp_s64(s->ms_a, 0, FREQ_GAIN_MS_A_MAX), a);
        num = (uint64_t)s->ms_a << 8U;
        den = (uint64_t)s->ms_v * (uint64_t)FREQ_GAIN_W2_Q8;
        if (num >= den) {
            f = FREQ_GAIN_ONE_Q16;
        } else if ((num * 25U) <= den) {    /* f^2 <= 0.04 = F_MIN^2: num * 25 < 2^61 */
            f = FREQ_GAIN_F_MIN_Q16;
        } else {
            const uint32_t bits = freq_gain_bits(den);
            uint32_t shift = 0U;
            uint32_t den16;
            uint32_t num16;
            uint32_t ratio_q16;
            if (bits > 16U) {
                shift = bits - 16U;
            }
            den16 = (uint32_t)(den >> shift);     /* < 2^16, > 0 (den > num >= 0) */
            num16 = (uint32_t)(num >> shift);     /* <= den16                      */
            ratio_q16 = (num16 << 16U) / den16;   /* <= 2^16                       */
            if (ratio_q16 > 0xFFFFU) {
                ratio_q16 = 0xFFFFU;              /* equal after the shift: f < 1  */
            }
            f = (int32_t)fx_isqrt_u32(ratio_q16 << 16U);
            f = fx_clamp_s32(f, FREQ_GAIN_F_MIN_Q16, FREQ_GAIN_ONE_Q16);
        }
    }
    return f;
}

/**
 * @brief  Whether the means hold motion: <v^2> >= FREQ_GAIN_EVIDENCE_MS_V.
 * @param[in] s  state; NULL gives false.
 * @return false right after init (f = 1 there only because nothing is known).
 */
static inline bool freq_gain_evident(const freq_gain_t *s)
{
    return (s != NULL) && (s->ms_v >= FREQ_GAIN_EVIDENCE_MS_V);
}

#endif /* FREQ_GAIN_H */
