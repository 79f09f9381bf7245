/* SPDX-License-Identifier: Apache-2.0 */
/* skyhook.h — skyhook ("sa") and no-jerk skyhook ("nj") force laws with force-to-current
 * conversion (docs/design.md §5.2-5.3; Marcu 2009 §2.4, ch. 5). Stateless: every call
 * depends on its arguments only.
 *
 * Sign convention: z up; vrel = cab velocity minus frame velocity (positive = extension);
 * vabs = absolute cab velocity above the damper. A semiactive damper can only dissipate, so
 * both laws command a force only when vabs * vrel > 0 (strictly: 0 when either is 0).
 *
 * Cost: constant time, no loops. sa: one division of a 64-bit value by a 32-bit one; nj:
 * at most three (tanh argument, first-chord remainder, force to current), each by
 * fx_divmod_u64_u32 (32-bit divisions only, no 64-bit division helper; one 32-bit division
 * for a dividend below 2^32), except the tanh argument for V_o below 16.8 m/s (every V_o
 * hsac passes): five 32-bit divisions inline, an exact long division in base 2^8 (no
 * call). The force-to-current division is skipped where the force is
 * at least (CS_I_MAX_MA + 1) * 1000 K_F: the current saturates whatever the rounding. The
 * no-jerk law and its helpers are inline here (hsac calls it once per side and control
 * step); the table is in skyhook.c. No state, no RAM.
 * Flash: one 449-entry uint32 table (1796 bytes) for tanh.
 */
#ifndef SKYHOOK_H
#define SKYHOOK_H

#include <stdint.h>
#include <stdbool.h>
#include <stddef.h>
#include "cs_types.h"
#include "fx.h"

#define SKYHOOK_TANH_N         449U
#define SKYHOOK_TANH_Q30_ONE   1073741824U          /* 1.0 in Q30 */
#define SKYHOOK_Q30_SHIFT      30U
#define SKYHOOK_SEG_B_BASE     256U                 /* first index of segment B */
#define SKYHOOK_SEG_C_BASE     384U                 /* first index of segment C */
#define SKYHOOK_SEG_A_SHIFT    25U                  /* step 1/128 = 2^25 in Q32 */
#define SKYHOOK_SEG_B_SHIFT    26U                  /* step 1/64  = 2^26 in Q32 */
#define SKYHOOK_SEG_C_SHIFT    28U                  /* step 1/16  = 2^28 in Q32 */
#define SKYHOOK_SEG_B_Q32      ((uint64_t)2U << 32U) /* x = 2 in Q32 */
#define SKYHOOK_SEG_C_Q32      ((uint64_t)4U << 32U) /* x = 4 in Q32 */
#define SKYHOOK_X_END          8U                   /* tanh = 1 from x = 8 on */
#define SKYHOOK_X_END_Q32      ((uint64_t)SKYHOOK_X_END << 32U)
#define SKYHOOK_SEG_A_PER_UNIT 128U                 /* segment A breakpoints per unit x */
/* First chord of segment A: tanh(x) ~ skyhook_tanh_q30_table[1] * x / 2^23 for x < 1/128. */
#define SKYHOOK_CHORD_SHIFT    23U
/* Any force at or above this (uN) gives at least 2000.5 mA for every K_F <= 65535:
 * 2^38 / (1000 * 65535) = 4194 mA. Used only to cut products short that must saturate. */
#define SKYHOOK_CHORD_Q_LIMIT  ((uint64_t)1U << 40U)
/* Unit bridge: b_sky [N*s/m] * v [um/s] = F [uN]; I [mA] = F [uN] / (1000 * K_F [N/A]). */
#define SKYHOOK_UN_PER_MA_PER_KF 1000U
/* V_o [mm/s] -> um/s. */
#define SKYHOOK_UMPS_PER_MMPS  1000U

/* The tanh table (skyhook.c; generated values, see there): round(tanh(x_i) * 2^30) at the
 * breakpoints x_i of segments A [0, 2) step 1/128, B [2, 4) step 1/64, C [4, 8] step 1/16.
 * Read by the inline no-jerk law below. */
extern const uint32_t skyhook_tanh_q30_table[SKYHOOK_TANH_N];

/**
 * @brief  Hyperbolic tangent of a non-negative Q16 argument.
 * @param[in] x_q16  x * 2^16, any uint32 (x from 0 to 65535.99998).
 * @return tanh(x) * 2^15, rounded half up, saturated to 0..32767 (32768 = 1.0 is not
 *         representable in the unsigned Q15 range and is returned as 32767).
 *
 * Method: a const table of tanh in Q30 at breakpoints spaced 1/128 on [0, 2), 1/64 on
 * [2, 4) and 1/16 on [4, 8], linear interpolation between them (64-bit intermediate,
 * rounded half up), tanh = 1 for x >= 8 (tanh(8) = 1 - 2.3e-7).
 * Error bound (against the exact tanh, proved by a dense sweep in test_skyhook.c):
 *   |skyhook_tanh_q15(x) - 32768 * tanh(x / 2^16)| <= 1 LSB (2^-15) for every input;
 *   <= 0.7 LSB wherever 32768 * tanh(x) <= 32767 (the interpolation error of the table is
 *   at most 0.2 LSB, the final rounding 0.5 LSB; the last LSB is the 32767 ceiling).
 * Relative error of the internal Q30 value used by the nj law: <= 2.1e-5 of tanh(x).
 */
uint16_t skyhook_tanh_q15(uint32_t x_q16);

/**
 * @brief  Skyhook ("sa") damper current.
 * @param[in] bsky_nspm     skyhook gain b_sky, N*s/m, any uint32.
 * @param[in] k_f_n_per_a   damper force-to-current gain K_F, N/A (docs/design.md §5.3: 1200).
 * @param[in] vabs_umps     absolute cab velocity, um/s, any int32 (INT32_MIN included).
 * @param[in] vrel_umps     relative velocity across the damper, um/s, any int32.
 * @return current I in mA: F = b_sky * |vabs| when vabs * vrel > 0 (strictly), else 0;
 *         I = F / K_F, rounded half up to the mA, saturated to [0, CS_I_MAX_MA].
 *         k_f_n_per_a == 0 returns CS_I_MAX_MA when F > 0 and 0 when F == 0.
 * Arithmetic: b_sky * |vabs| is exact in 64 bits (< 2^63); one rounded division by
 * 1000 K_F (< 2^32).
 * Error: the result is the exact F / K_F rounded half up (0.5 mA at most), then clipped.
 */
uint16_t skyhook_sa_current_ma(uint32_t bsky_nspm, uint16_t k_f_n_per_a, int32_t vabs_umps,
                               int32_t vrel_umps);

/**
 * @brief  vabs * vrel > 0, strictly, without the (overflowing) product.
 * @param[in] a  any int32.
 * @param[in] b  any int32.
 * @return true when both are positive or both negative (false when either is 0).
 */
static inline bool skyhook_same_sign(int32_t a, int32_t b)
{
    return ((a > 0) && (b > 0)) || ((a < 0) && (b < 0));
}

/**
 * @brief  One segment of the table: tanh at off (Q32) past the segment's start, whose
 *         breakpoints are 2^shift apart from index base on. Inline with a constant shift in
 *         each segment of skyhook_tanh_q30, so that every shift and mask is a constant.
 * @param[in] off    offset into the segment, Q32, below 2^shift times its breakpoints (so
 *                   idx <= SKYHOOK_TANH_N - 2).
 * @param[in] base   the segment's first table index.
 * @param[in] shift  log2 of the breakpoint spacing in Q32 (25, 26 or 28).
 * @return tanh, Q30, linear between the breakpoints, rounded half up.
 */
static inline uint32_t skyhook_tanh_seg(uint64_t off, uint32_t base, uint32_t shift)
{
    const uint32_t idx = base + (uint32_t)(off >> shift);
    const uint32_t frac = (uint32_t)(off & ((((uint64_t)1U) << shift) - 1U));
    const uint32_t lo = skyhook_tanh_q30_table[idx];
    const uint32_t hi = skyhook_tanh_q30_table[idx + 1U];
    /* The table increases: 0 < hi - lo < 2^24, and frac < 2^28: one 32 x 32 multiply, the
     * product below 2^52. The rounded increment is at most hi - lo, so r <= hi <= 2^30. */
    const uint32_t rise = hi - lo;
    return lo + (uint32_t)fx_rshift_round_u64((uint64_t)rise * (uint64_t)frac, shift);
}

/**
 * @brief  tanh(x) in Q30 from the table (skyhook_tanh_q15's method).
 * @param[in] x_q32  x, Q32, any value (x >= 8 gives 1.0).
 * @return tanh(x), Q30, 0..2^30, rounded half up.
 */
static inline uint32_t skyhook_tanh_q30(uint64_t x_q32)
{
    uint32_t r;
    if (x_q32 >= SKYHOOK_X_END_Q32) {
        r = SKYHOOK_TANH_Q30_ONE;
    } else if (x_q32 >= SKYHOOK_SEG_C_Q32) {
        r = skyhook_tanh_seg(x_q32 - SKYHOOK_SEG_C_Q32, SKYHOOK_SEG_C_BASE, SKYHOOK_SEG_C_SHIFT);
    } else if (x_q32 >= SKYHOOK_SEG_B_Q32) {
        r = skyhook_tanh_seg(x_q32 - SKYHOOK_SEG_B_Q32, SKYHOOK_SEG_B_BASE, SKYHOOK_SEG_B_SHIFT);
    } else {
        r = skyhook_tanh_seg(x_q32, 0U, SKYHOOK_SEG_A_SHIFT);
    }
    return r;
}

/**
 * @brief  Force to current: F / (1000 K_F), rounded half up, saturated.
 * @param[in] f_un         force, uN, any uint64.
 * @param[in] k_f_n_per_a  K_F, N/A; 0 gives CS_I_MAX_MA for F > 0, 0 for F = 0.
 * @return mA, 0..CS_I_MAX_MA.
 */
static inline uint16_t skyhook_force_to_ma(uint64_t f_un, uint16_t k_f_n_per_a)
{
    uint16_t r;
    if (k_f_n_per_a == 0U) {
        r = (f_un > 0U) ? (uint16_t)CS_I_MAX_MA : (uint16_t)0U;
    } else {
        /* <= 65535 * 1000 < 2^32. */
        uint32_t den = (uint32_t)k_f_n_per_a * SKYHOOK_UN_PER_MA_PER_KF;
        if (f_un >= ((uint64_t)den * ((uint64_t)CS_I_MAX_MA + 1U))) {
            /* F / den >= I_max + 1: saturated whatever the rounding, without the (then
             * usually wide) division. */
            r = (uint16_t)CS_I_MAX_MA;
        } else {
            uint64_t i_ma = fx_div_round_u64_u32(f_un, den);
            r = (i_ma > (uint64_t)CS_I_MAX_MA) ? (uint16_t)CS_I_MAX_MA : (uint16_t)i_ma;
        }
    }
    return r;
}

/* The tanh argument floor(a * 2^32 / den) for a < 8 den (the table's range), exact. A
 * divisor below 2^24 (V_o below 16.8 m/s: every V_o that hsac passes, at most
 * CFG_VO_MAX_MMPS) takes the integer part by one 32-bit division and the 32 fraction
 * bits by long division in four base-2^8 digits: each remainder is below den < 2^24, so
 * remainder * 2^8 fits 32 bits and each digit is below 2^8 (no wide division helper, no
 * call). A larger divisor takes fx_divmod_u64_u32 (a * 2^32 < 2^61 either way). */
#define SKYHOOK_DIGIT_BITS     8U
#define SKYHOOK_DIGIT_DEN_MAX  ((uint32_t)1U << (32U - SKYHOOK_DIGIT_BITS))

/**
 * @brief  One base-2^8 digit of skyhook_arg_q32's long division.
 * @param[in,out] r         the remainder so far, below den_umps; on return the new one.
 * @param[in]     den_umps  the divisor, 1..2^24 - 1 (so r * 2^8 < 2^32).
 * @return floor(r * 2^8 / den), 0..255.
 */
static inline uint32_t skyhook_digit(uint32_t *r, uint32_t den_umps)
{
    const uint32_t num = *r << SKYHOOK_DIGIT_BITS;   /* r < den < 2^24: < 2^32 */
    const uint32_t digit = num / den_umps;           /* < 2^8 */
    *r = num - (digit * den_umps);
    return digit;
}

/**
 * @brief  The tanh argument of the no-jerk law (see above).
 * @param[in] a_umps    |v_rel|, um/s, below 8 den_umps.
 * @param[in] den_umps  V_o, um/s, > 0.
 * @return floor(a * 2^32 / den), exact.
 */
static inline uint64_t skyhook_arg_q32(uint32_t a_umps, uint32_t den_umps)
{
    uint64_t x_q32;
    if (den_umps < SKYHOOK_DIGIT_DEN_MAX) {
        const uint32_t q = a_umps / den_umps;           /* 0..7 */
        uint32_t r = a_umps - (q * den_umps);
        const uint32_t d3 = skyhook_digit(&r, den_umps);
        const uint32_t d2 = skyhook_digit(&r, den_umps);
        const uint32_t d1 = skyhook_digit(&r, den_umps);
        const uint32_t d0 = skyhook_digit(&r, den_umps);
        const uint32_t frac = (d3 << 24U) | (d2 << 16U) | (d1 << SKYHOOK_DIGIT_BITS) | d0;
        x_q32 = ((uint64_t)q << 32U) | (uint64_t)frac;
    } else {
        x_q32 = fx_divmod_u64_u32((uint64_t)a_umps << 32U, den_umps, NULL);
    }
    return x_q32;
}

/**
 * @brief  p_un * tanh(a / den) for a / den < 1/128 by the table's first chord:
 *         p * a * T[1] / (den * 2^23).
 * @param[in] p_un      b_sky |v_abs|, uN, below 2^63.
 * @param[in] a_umps    |v_rel|, um/s, a * 128 < den.
 * @param[in] den_umps  V_o, um/s, > 0.
 * @return the force, uN, rounded half up; UINT64_MAX where the current must saturate.
 */
static inline uint64_t skyhook_force_first_chord(uint64_t p_un, uint32_t a_umps,
                                                 uint32_t den_umps)
{
    uint64_t r;
    uint64_t y = fx_mul_sat_u64(p_un, (uint64_t)a_umps);
    uint32_t rem;
    uint64_t q = fx_divmod_u64_u32(y, den_umps, &rem);
    if ((y == UINT64_MAX) || (q >= SKYHOOK_CHORD_Q_LIMIT)) {
        /* p * a >= 2^64 - 1 gives F >= 2^38 uN; q >= 2^40 gives F >= 2^40 uN (T[1] ~ 2^23):
         * both saturate the current for every K_F. */
        r = UINT64_MAX;
    } else {
        uint64_t t1 = (uint64_t)skyhook_tanh_q30_table[1];
        /* q * t1 < 2^63; rem * t1 < 2^26 * 2^23; their sum cannot overflow. */
        uint64_t w = (q * t1) + fx_div_round_u64_u32((uint64_t)rem * t1, den_umps);
        r = fx_rshift_round_u64(w, SKYHOOK_CHORD_SHIFT);
    }
    return r;
}

/**
 * @brief  No-jerk skyhook ("nj") damper current.
 * @param[in] bsky_nspm     skyhook gain b_sky, N*s/m, any uint32.
 * @param[in] vo_mmps       shaping velocity V_o, mm/s (Marcu's values 10, 100, 1000);
 *                          0 means tanh(|vrel| / V_o) = 1 for every nonzero vrel.
 * @param[in] k_f_n_per_a   damper force-to-current gain K_F, N/A.
 * @param[in] vabs_umps     absolute cab velocity, um/s, any int32.
 * @param[in] vrel_umps     relative velocity across the damper, um/s, any int32.
 * @return current I in mA: F = b_sky * |vabs| * tanh(|vrel| / V_o) when vabs * vrel > 0
 *         (strictly), else 0; I = F / K_F rounded half up, saturated to [0, CS_I_MAX_MA].
 *         k_f_n_per_a == 0 returns CS_I_MAX_MA when F > 0.
 * Arithmetic: 64-bit intermediates throughout; products that could exceed 64 bits are
 * saturated, and only where the current is then certain to saturate. The tanh argument
 * is kept as an exact ratio below 1/128 (tanh by the table's first chord) and in Q32 above.
 * Error bound: |I - clip(F_exact / K_F)| <= 0.55 mA, hence within 1 mA of the rounded exact
 * law: 0.5 mA of final rounding, plus the tanh relative error (<= 2.1e-5) times at most
 * 2000.5 mA (the largest current that is not clipped) = 0.043 mA, plus 0.001 mA of
 * intermediate rounding. Continuous across both switching surfaces: tanh(0) = 0.
 */
static inline uint16_t skyhook_nj_current_ma(uint32_t bsky_nspm, uint16_t vo_mmps,
                                             uint16_t k_f_n_per_a, int32_t vabs_umps,
                                             int32_t vrel_umps)
{
    uint16_t r = 0U;
    if ((bsky_nspm != 0U) && skyhook_same_sign(vabs_umps, vrel_umps)) {
        /* Every factor is nonzero here, so F > 0: K_F == 0 saturates (in force_to_ma
         * only for f > 0, so it is decided here). */
        if (k_f_n_per_a == 0U) {
            r = (uint16_t)CS_I_MAX_MA;
        } else {
            uint64_t p_un = (uint64_t)bsky_nspm * (uint64_t)fx_abs_u32(vabs_umps);
            uint32_t a_umps = fx_abs_u32(vrel_umps);
            uint64_t f_un;
            if (vo_mmps == 0U) {
                f_un = p_un;
            } else {
                uint32_t den_umps = (uint32_t)vo_mmps * SKYHOOK_UMPS_PER_MMPS;
                if ((uint64_t)a_umps >= ((uint64_t)den_umps * (uint64_t)SKYHOOK_X_END)) {
                    f_un = p_un;
                } else if (((uint64_t)a_umps * (uint64_t)SKYHOOK_SEG_A_PER_UNIT)
                           < (uint64_t)den_umps) {
                    f_un = skyhook_force_first_chord(p_un, a_umps, den_umps);
                } else {
                    /* a < 8 * den < 2^29, so a * 2^32 < 2^61. */
                    uint64_t x_q32 = skyhook_arg_q32(a_umps, den_umps);
                    uint64_t t = (uint64_t)skyhook_tanh_q30(x_q32);
                    uint64_t mask = (((uint64_t)1U) << SKYHOOK_Q30_SHIFT) - 1U;
                    /* p < 2^63: (p >> 30) * t <= 2^63 and the low part adds <= 2^30. */
                    f_un = ((p_un >> SKYHOOK_Q30_SHIFT) * t)
                           + fx_rshift_round_u64((p_un & mask) * t, SKYHOOK_Q30_SHIFT);
                }
            }
            r = skyhook_force_to_ma(f_un, k_f_n_per_a);
        }
    }
    return r;
}

#endif /* SKYHOOK_H */
