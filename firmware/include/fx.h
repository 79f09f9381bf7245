/* fx.h — saturating fixed-point helpers; the only place in firmware/ where arithmetic
 * that can overflow is done. Every other module calls these.
 *
 * Conventions: saturate, never wrap; 64-bit intermediates; rounding is half away from
 * zero (symmetric, so a negated input gives the negated result); right shifts of
 * negative values are done on magnitudes, never with >> on a signed operand.
 * Q-format names: _q15 = value * 2^15, _q16 = value * 2^16, _q30 = value * 2^30.
 */
#ifndef FX_H
#define FX_H

#include <stdint.h>

/* int64 -> int32, saturating to [INT32_MIN, INT32_MAX]. */
int32_t fx_sat_s32(int64_t x);

/* int64 -> [lo, hi]; requires lo <= hi (if not, returns lo). */
int64_t fx_clamp_s64(int64_t x, int64_t lo, int64_t hi);

/* int32 -> [lo, hi]; requires lo <= hi (if not, returns lo). */
int32_t fx_clamp_s32(int32_t x, int32_t lo, int32_t hi);

/* a + b and a - b, saturating to int32. */
int32_t fx_add_s32(int32_t a, int32_t b);
int32_t fx_sub_s32(int32_t a, int32_t b);

/* a + b, saturating to [INT64_MIN, INT64_MAX] (for 64-bit multiply-accumulate chains). */
int64_t fx_add_s64(int64_t a, int64_t b);

/* |x| as uint32 (exact: |INT32_MIN| = 2^31 fits). */
uint32_t fx_abs_u32(int32_t x);

/* |x| as int32, saturating: |INT32_MIN| -> INT32_MAX. */
int32_t fx_abs_s32(int32_t x);

/* Magnitude of an int64 as uint64 (exact for every input). */
uint64_t fx_abs_u64(int64_t x);

/* x / 2^shift rounded half away from zero; shift in 0..62 (larger: treated as 62).
 * Exact for every int64 input (no overflow: the rounding is done on the magnitude). */
int64_t fx_rshift_round_s64(int64_t x, uint32_t shift);

/* Unsigned counterpart: x / 2^shift rounded half up; shift in 0..63 (larger: 63). */
uint64_t fx_rshift_round_u64(uint64_t x, uint32_t shift);

/* num / den rounded half away from zero. den == 0 saturates toward the sign of num
 * (0 / 0 = 0). INT64_MIN / -1 saturates to INT64_MAX. */
int64_t fx_div_round_s64(int64_t num, int64_t den);

/* Unsigned division rounded half up; den == 0 gives UINT64_MAX (0 / 0 = 0). */
uint64_t fx_div_round_u64(uint64_t num, uint64_t den);

/* (a * b) / 2^shift rounded half away from zero, saturated to int32. The product is
 * exact in 64 bits for any int32 a, b. */
int32_t fx_mul_shift_s32(int32_t a, int32_t b, uint32_t shift);

/* a * b saturated to uint64 (for unsigned gain chains). */
uint64_t fx_mul_sat_u64(uint64_t a, uint64_t b);

/* Smaller / larger of two values. */
int32_t fx_min_s32(int32_t a, int32_t b);
int32_t fx_max_s32(int32_t a, int32_t b);
uint16_t fx_max_u16(uint16_t a, uint16_t b);

/* Linear interpolation in a breakpoint table, clamped beyond both ends.
 * x_bp: n strictly increasing breakpoints (any unit); y_q16: n values, Q16.
 * n == 0 gives 0. The interpolated step is rounded half away from zero to the nearest
 * Q16 LSB (exact 64-bit arithmetic for |y| < 2^31 and x spans < 2^31). */
int32_t fx_interp_q16(const int32_t x_bp[], const int32_t y_q16[], uint32_t n, int32_t x);

#endif /* FX_H */
