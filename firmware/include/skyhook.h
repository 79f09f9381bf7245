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
 * tanh and force-to-current helpers are inline in skyhook.c. No state, no RAM.
 * Flash: one 449-entry uint32 table (1796 bytes) for tanh.
 */
#ifndef SKYHOOK_H
#define SKYHOOK_H

#include <stdint.h>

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
uint16_t skyhook_nj_current_ma(uint32_t bsky_nspm, uint16_t vo_mmps, uint16_t k_f_n_per_a,
                               int32_t vabs_umps, int32_t vrel_umps);

#endif /* SKYHOOK_H */
