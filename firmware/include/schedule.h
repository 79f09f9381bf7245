/* SPDX-License-Identifier: Apache-2.0 */
/* schedule.h — the b_sky gain schedule of HSAC (docs/design.md §5.4, Marcu 2009 §8.4),
 * one per side.
 *
 * At control step k (200 Hz), with d the relative displacement across the damper:
 *   MA+ = sum(max(d_j, 0)) / 1000 and MA- = sum(min(d_j, 0)) / 1000, j = k-999 .. k
 *         (5 s window; the window starts filled with zeros);
 *   m_mean = max(T8.3(MA+), T8.3(MA-));
 *   rising edge at k: |d_k| > 10000 um and |d_{k-1}| <= 10000 um (|d_{-1}| = 0);
 *   an edge at step e counts at steps e .. e+199 (1 s); m_peak = T8.4(count);
 *   b_sky = b_sky,nominal * m_mean * m_peak.
 *
 * Memory (per side): the window keeps d exactly, as int32_t um (saturated to +-1 m, far
 * beyond the +-50 mm LVDT, so that 1000 samples sum without overflow), SCHED_WINDOW_STEPS
 * * 4 = 4000 bytes; the peak memory is a 200-bit bitmap (25 bytes). No other copy of the
 * window. (A 16-bit ring would halve that but cost either the um resolution or the range
 * beyond the bump stops, and so the exact definition above.)
 * Cost: O(1) per step: running sums of the positive and the negative parts (exact
 * integers: the outgoing sample's part is subtracted, the incoming one's added), a
 * running edge count, two table look-ups: Table 8.3 on its positive half by the two
 * segments' slopes in lowest terms (two 32-bit divisions by a constant, no table walk,
 * no 64-bit division), Table 8.4 indexed by the count.
 */
#ifndef SCHEDULE_H
#define SCHEDULE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "fx.h"

#define SCHED_WINDOW_STEPS       1000U   /* 5 s at 200 Hz */
#define SCHED_PEAK_MEMORY_STEPS  200U    /* 1 s at 200 Hz */
#define SCHED_PEAK_THRESHOLD_UM  10000   /* |d| above 10 mm is a peak (Marcu §8.4.2) */
#define SCHED_D_LIMIT_UM         1000000 /* window samples saturate to +-this (1 m) */
#define SCHED_PEAK_BITMAP_BYTES  ((SCHED_PEAK_MEMORY_STEPS + 7U) / 8U)

/* Caller-owned state; initialise with schedule_init. Fields are private to schedule.c. */
typedef struct {
    int32_t ring_um[SCHED_WINDOW_STEPS];    /* d_j, um (saturated to +-SCHED_D_LIMIT_UM) */
    uint32_t pos_sum_um;                    /* sum of max(ring, 0), modulo 2^32: exact,
                                               <= 1000 * 1e6, for a window in its format */
    uint32_t neg_sum_mag_um;                /* sum of -min(ring, 0), the same          */
    uint16_t head;                          /* ring slot of the next (oldest) sample   */
    uint16_t fill;                          /* steps since init/reset, at most the window:
                                               a slot not written since then reads 0 */
    uint8_t edge_bits[SCHED_PEAK_BITMAP_BYTES]; /* bit p: edge at the step stored at p */
    uint8_t edge_pos;                       /* bitmap slot of the next step            */
    uint8_t edge_count;                     /* set bits in edge_bits, 0..200           */
    uint8_t prev_above;                     /* 1 if |d_{k-1}| > threshold              */
} schedule_state_t;

/* Result of one step (hsac reports the multipliers and the count on ECU_STATUS). */
typedef struct {
    int32_t ma_pos_um;      /* MA+, um, 0 .. 1e6 (a corrupted sum: up to 4294967)      */
    int32_t ma_neg_um;      /* MA-, um, -1e6 .. 0 (a corrupted sum: down to -4294967)  */
    uint8_t peak_count;     /* edges in the last 200 steps, this one included         */
    int32_t m_mean_q16;     /* mean multiplier, Q16 (65536 = 1.0), 1.0 .. 20.0       */
    int32_t m_peak_q16;     /* peak multiplier, Q16, 1.0 .. 3.0                      */
    uint32_t bsky_nspm;     /* scheduled b_sky, N*s/m                                 */
} schedule_out_t;

/* The multipliers of one step alone (schedule_step_mult): the fields of schedule_out_t
 * that hsac uses, which computes its own b_sky. */
typedef struct {
    int32_t m_mean_q16;     /* as schedule_out_t                                      */
    int32_t m_peak_q16;     /* as schedule_out_t                                      */
    uint8_t peak_count;     /* as schedule_out_t                                      */
} schedule_mult_t;

/**
 * @brief  Empty the window (all zeros), the peak memory and the previous |d| (0).
 * @param[out] s  state; NULL is ignored.
 */
void schedule_init(schedule_state_t *s);

/**
 * @brief  Same effect as schedule_init (CMSIS-style reset), in O(1): the window and the
 *         peak memory are not cleared but marked empty (the fill count), so a slot not
 *         written since the reset counts as 0.
 * @param[out] s  state; NULL is ignored.
 */
void schedule_reset(schedule_state_t *s);

/**
 * @brief  One 200 Hz step of the schedule.
 * @param[in,out] s                  state; NULL: *out gets the neutral result (MA 0,
 *                                   no peaks, multipliers 1.0, b_sky = nominal). A
 *                                   ring or bitmap index out of range (a corrupted
 *                                   state) resets it (as schedule_reset) before the step.
 * @param[in]     d_um               relative displacement, um, any int32. The window
 *                                   stores clip(d, +-SCHED_D_LIMIT_UM) exactly; the
 *                                   edge test uses d_um itself.
 * @param[in]     bsky_nominal_nspm  nominal b_sky, N*s/m (Marcu 2009: 50000), any uint32.
 * @param[out]    out                results; NULL: the state still advances.
 * Formats and rounding:
 *   ma_pos_um / ma_neg_um = (window sum, um) / 1000, rounded half away from zero: within
 *   0.5 um of the mean of the stored samples (of d itself for |d| <= SCHED_D_LIMIT_UM).
 *   A corrupted state (a sum or a slot not written by the window): the magnitude sum
 *   modulo 2^32 / 1000, the same rounding, |MA| <= 4294967; never undefined.
 *   m_mean_q16 = max(T8.3(MA+), T8.3(MA-)) evaluated on the exact window sums (not on
 *   the rounded ma_*_um), so it is within 0.5 Q16 LSB of the table at the exact mean of
 *   the stored samples.
 *   m_peak_q16 = schedule_peak_multiplier_q16(peak_count).
 *   bsky_nspm = round(nominal * m_mean_q16 * m_peak_q16 / 2^32), half up, saturated to
 *   UINT32_MAX (the product is exact in 64 bits or saturated, never wrapped). Against the
 *   exact multipliers of the tables: relative error <= 1.1e-5 + 0.5 N*s/m.
 */
void schedule_step(schedule_state_t *s, int32_t d_um, uint32_t bsky_nominal_nspm, schedule_out_t *out);

/**
 * @brief  Table 8.3: b_sky multiplier from a moving mean.
 * @param[in] mean_um  moving mean of d, um, any int32.
 * @return multiplier, Q16: breakpoints (-13, -6.5, -1.3, 1.3, 6.5, 13) mm ->
 *         (20, 5, 1, 1, 5, 20), linear between them, clamped beyond the ends (20.0).
 *         The table values are exact in Q16; interpolation rounds to the nearest LSB
 *         (ties away from zero), so the error is <= 0.5 LSB (2^-17).
 */
int32_t schedule_mean_multiplier_q16(int32_t mean_um);

/**
 * @brief  Table 8.4: b_sky multiplier from the number of peaks in the last second.
 * @param[in] peaks  peak count, any uint32.
 * @return multiplier, Q16: breakpoints (0, 1, 2, 3, 10) -> (1, 1.5, 2, 2.3, 3), linear
 *         between them, clamped at 3.0 from 10 peaks on. 2.3 is not exact in Q16: it is
 *         stored as 150733 (2.3 * 65536 = 150732.8, rounded), so the error is <= 0.2 LSB
 *         at 3 peaks and <= 0.7 LSB (0.2 LSB of the stored value plus 0.5 LSB of
 *         interpolation rounding) between 3 and 10.
 */
int32_t schedule_peak_multiplier_q16(uint32_t peaks);

/* Slew limits of the applied multiplier (hsac): it may rise by 1/2^SCHED_RISE_SHIFT_INV
 * of itself per step and fall by 1/2^SCHED_FALL_SHIFT_INV: e-folding in about 0.64 s
 * up and 5.1 s down, so b_sky follows a turn or a load within a second but does not
 * pump with each stroke of an ordinary road (docs/CONTROLLER.md). */
#define SCHED_RISE_SHIFT_INV   7U      /* 1/128 per step */
#define SCHED_FALL_SHIFT_INV   10U     /* 1/1024 per step */
#define SCHED_Q16_ONE          65536          /* 1.0 */
#define SCHED_M_MAX_Q16        (60 * SCHED_Q16_ONE)   /* 20 * 3, the tables' largest product */

/**
 * @brief  Move the applied multiplier toward the tables' product m_mean * m_peak,
 *         within the slew limits above.
 * @param[in,out] m_q16       applied multiplier, Q16; NULL returns 1.0. A value out of
 *                            [1.0, SCHED_M_MAX_Q16] (a corrupted state) is clipped first.
 * @param[in]     target_q16  m_mean * m_peak, Q16, in [1.0, SCHED_M_MAX_Q16] (not checked:
 *                            the product of two multipliers as schedule_step_mult gives
 *                            them, 1.0..20.0 and 1.0..3.0, always is).
 * @return the new *m_q16: m + min(target - m, floor(m / 128)) when rising, m -
 *         min(m - target, floor(m / 1024)) when falling (exact integers).
 */
static inline int32_t schedule_slew_q16(int32_t *m_q16, int32_t target_q16)
{
    int32_t r = SCHED_Q16_ONE;
    if (m_q16 != NULL) {
        const int32_t m = fx_clamp_s32(*m_q16, SCHED_Q16_ONE, SCHED_M_MAX_Q16);
        const int32_t t = target_q16;   /* in [1.0, SCHED_M_MAX_Q16]: the contract */
        /* m >= 65536: both steps are at least 64; m + rise <= 2^22 and |t - m| < 2^22: no
         * overflow. */
        const uint32_t m_u = (uint32_t)m;
        const uint32_t rise_u = m_u >> SCHED_RISE_SHIFT_INV;
        const uint32_t fall_u = m_u >> SCHED_FALL_SHIFT_INV;
        const int32_t rise = (int32_t)rise_u;
        const int32_t fall = (int32_t)fall_u;
        if (t > m) {
            r = m + fx_min_s32(t - m, rise);
        } else {
            r = m - fx_min_s32(m - t, fall);
        }
        *m_q16 = r;
    }
    return r;
}


/* The per-step work of schedule_step_mult, inline here (hsac calls it once per side and
 * control step); schedule.c holds init, reset, the table accessors and schedule_step. */
#define SCHED_PEAK_LAST      10U    /* last breakpoint of Table 8.4, peaks */
#define SCHED_BITS_PER_BYTE  8U

/* Marcu (2009), Table 8.3 on the window sum (um): |mean| [um] * 1000 -> multiplier, Q16:
 * (1.3, 6.5, 13) mm -> (1, 5, 20). The slopes of its two segments in lowest terms, Q16 LSB
 * per um of sum: dy / span = 4 * 2^16 / 5.2e6 = 2048 / 40625 and 15 * 2^16 / 6.5e6 =
 * 6144 / 40625 (checked below). */
#define SCHED_MEAN_X0_SUM     1300000U
#define SCHED_MEAN_X1_SUM     6500000U
#define SCHED_MEAN_X2_SUM     13000000U
#define SCHED_MEAN_Y1_Q16     (5 * SCHED_Q16_ONE)
#define SCHED_MEAN_Y2_Q16     (20 * SCHED_Q16_ONE)
#define SCHED_MEAN_SLOPE1     2048U
#define SCHED_MEAN_SLOPE2     6144U
#define SCHED_MEAN_SLOPE_DEN  40625U
#if ((SCHED_MEAN_SLOPE1 * (SCHED_MEAN_X1_SUM - SCHED_MEAN_X0_SUM)) != \
     ((SCHED_MEAN_Y1_Q16 - SCHED_Q16_ONE) * SCHED_MEAN_SLOPE_DEN)) || \
    ((SCHED_MEAN_SLOPE2 * (SCHED_MEAN_X2_SUM - SCHED_MEAN_X1_SUM)) != \
     ((SCHED_MEAN_Y2_Q16 - SCHED_MEAN_Y1_Q16) * SCHED_MEAN_SLOPE_DEN))
#error "schedule.h: the Table 8.3 slopes do not match its breakpoints"
#endif

/**
 * @brief  The positive part of a window sample: max(x, 0).
 * @param[in] x  any int32.
 * @return max(x, 0), exact (0 .. 2^31 - 1).
 */
static inline uint32_t schedule_pos_part_u32(int32_t x)
{
    return (x > 0) ? (uint32_t)x : 0U;
}

/**
 * @brief  The magnitude of a window sample's negative part: -min(x, 0).
 * @param[in] x  any int32.
 * @return -min(x, 0), exact (0 .. 2^31, as uint32: INT32_MIN's too).
 */
static inline uint32_t schedule_neg_part_mag_u32(int32_t x)
{
    return (x < 0) ? (0U - (uint32_t)x) : 0U;
}

/**
 * @brief  Empty window and peak memory (fill 0: no slot holds a sample), previous |d| 0.
 * @param[out] s  state, not NULL (not checked).
 */
static inline void schedule_clear(schedule_state_t *s)
{
    s->pos_sum_um = 0U;
    s->neg_sum_mag_um = 0U;
    s->head = 0U;
    s->fill = 0U;
    s->edge_pos = 0U;
    s->edge_count = 0U;
    s->prev_above = 0U;
}

/**
 * @brief  Table 8.3 with the mean given as the window sum (um): mean_um = sum / 1000, so
 *         the breakpoints are the table's (um) times 1000. Interpolating on the exact sum
 *         keeps the multiplier exact to its Q16 rounding (a mean rounded to 1 um first would
 *         cost up to 1e-3 of the multiplier on the table's steepest segment). The sum's
 *         magnitude is <= 1e9 for a window in its format, any uint32 for a corrupted one.
 *         The table is symmetric, so it is looked up at |sum| in its positive half:
 *         the same value at every negative sum, as no interpolated step is a rounding tie
 *         there (the slopes are 6144/40625 and 2048/40625 Q16 LSB per um: a tie at dx would
 *         need the even 2 * 6144 * dx or 2 * 2048 * dx to be an odd multiple of the odd
 *         40625).
 * @param[in] sum_mag_um  |window sum|, um, any uint32.
 * @return multiplier, Q16, 1.0 .. 20.0 (schedule_mean_multiplier_q16's rounding).
 */
static inline int32_t schedule_mean_lookup_q16(uint32_t sum_mag_um)
{
    int32_t r;
    if (sum_mag_um <= SCHED_MEAN_X0_SUM) {
        r = SCHED_Q16_ONE;
    } else if (sum_mag_um >= SCHED_MEAN_X2_SUM) {
        /* Flat beyond 13 mm (any magnitude up to UINT32_MAX, a corrupted sum's, included). */
        r = SCHED_MEAN_Y2_Q16;
    } else {
        /* y0 + round(dx * slope / SCHED_MEAN_SLOPE_DEN): the rising step dy * dx / span
         * rounded to the nearest LSB (the same rational value; the odd denominator leaves
         * no tie, so adding DEN / 2 rounds it): dx = q * DEN + rem (one 32-bit division by
         * a constant), dx * slope / DEN = q * slope + rem * slope / DEN, with rem * slope
         * < 6144 * 40625 < 2^28 and q * slope < 2^20: 32-bit arithmetic, exact. */
        const bool first = (sum_mag_um < SCHED_MEAN_X1_SUM);
        const uint32_t x0 = first ? SCHED_MEAN_X0_SUM : SCHED_MEAN_X1_SUM;
        const uint32_t slope = first ? (uint32_t)SCHED_MEAN_SLOPE1 : (uint32_t)SCHED_MEAN_SLOPE2;
        const int32_t y0 = first ? SCHED_Q16_ONE : SCHED_MEAN_Y1_Q16;
        const uint32_t dx = sum_mag_um - x0;
        const uint32_t q = dx / SCHED_MEAN_SLOPE_DEN;
        const uint32_t rem = dx - (q * SCHED_MEAN_SLOPE_DEN);
        const uint32_t step = (q * slope)
                              + (((rem * slope) + (SCHED_MEAN_SLOPE_DEN / 2U))
                                 / SCHED_MEAN_SLOPE_DEN);
        r = y0 + (int32_t)step;
    }
    return r;
}

/* Marcu (2009), Table 8.4: number of peaks -> b_sky peak multiplier (Q16), breakpoints 0, 1, 2,
 * 3, 10 (1.0, 1.5, 2.0, 2.3, 3.0). 1.5 = 98304; 2.3 = 150732.8, stored rounded as 150733. */
#define SCHED_PEAK_Y3_Q16    150733
#define SCHED_PEAK_Y10_Q16   (3 * SCHED_Q16_ONE)

/**
 * @brief  Table 8.4 look-up, shared by the steps and schedule_peak_multiplier_q16: the count
 *         is an integer, so the table holds the interpolated value of every count 0..10.
 * @param[in] peaks  peak count, any uint32 (flat from 10 on).
 * @return multiplier, Q16, 1.0 .. 3.0 (schedule_peak_multiplier_q16's rounding).
 */
static inline int32_t schedule_peak_lookup_q16(uint32_t peaks)
{
    static const int32_t peak_y_q16[SCHED_PEAK_LAST + 1U] = {
        SCHED_Q16_ONE, 98304, 2 * SCHED_Q16_ONE, SCHED_PEAK_Y3_Q16,
        /* 4..9 peaks on the segment from 3 to 10: 150733 + round((196608 - 150733)
         * * (k - 3) / 7), rounded half up. */
        157287, 163840, 170394, 176947, 183501, 190054,
        SCHED_PEAK_Y10_Q16
    };
    /* Flat beyond the last breakpoint. */
    return peak_y_q16[(peaks > SCHED_PEAK_LAST) ? SCHED_PEAK_LAST : peaks];
}

/**
 * @brief  A corrupted ring or bitmap index restarts the whole schedule (schedule_clear)
 *         rather than touch memory outside them: both indices walk from 0 in step with
 *         fill, and the sums then match the (empty) window again.
 * @param[in,out] s  state, not NULL (not checked).
 */
static inline void schedule_check_indices(schedule_state_t *s)
{
    if (((uint32_t)s->head >= SCHED_WINDOW_STEPS) ||
        ((uint32_t)s->edge_pos >= SCHED_PEAK_MEMORY_STEPS)) {
        schedule_clear(s);
    }
}

/**
 * @brief  Push clip(d, +-SCHED_D_LIMIT_UM) into the window and update the two running sums
 *         modulo 2^32 (exact: both stay within 1000 * 1e6 < 2^32 for a window in its
 *         format; a corrupted sum or slot wraps, defined, where int32 sums would overflow,
 *         undefined, and the look-ups are bounded for any sum).
 * @param[in,out] s     state, not NULL, indices checked (schedule_check_indices).
 * @param[in]     d_um  relative displacement, um, any int32.
 */
static inline void schedule_window_push(schedule_state_t *s, int32_t d_um)
{
    int32_t in_um = fx_clamp_s32(d_um, -SCHED_D_LIMIT_UM, SCHED_D_LIMIT_UM);
    /* schedule_step has checked the index (schedule_check_indices). */
    uint32_t head = (uint32_t)s->head;
    /* Slots not written since init/reset (head walks from 0 with fill) hold 0. */
    int32_t out_um = ((uint32_t)s->fill >= SCHED_WINDOW_STEPS) ? s->ring_um[head] : 0;
    uint32_t next = head + 1U;
    s->pos_sum_um = (s->pos_sum_um - schedule_pos_part_u32(out_um)) + schedule_pos_part_u32(in_um);
    s->neg_sum_mag_um = (s->neg_sum_mag_um - schedule_neg_part_mag_u32(out_um))
                        + schedule_neg_part_mag_u32(in_um);
    s->ring_um[head] = in_um;
    if (next >= SCHED_WINDOW_STEPS) {
        next = 0U;
    }
    s->head = (uint16_t)next;
    if ((uint32_t)s->fill < SCHED_WINDOW_STEPS) {
        s->fill = (uint16_t)((uint32_t)s->fill + 1U);
    }
}

/**
 * @brief  Record whether step k has a rising edge; drop the edge of step k-200 (the count
 *         stays in 0..SCHED_PEAK_MEMORY_STEPS).
 * @param[in,out] s     state, not NULL, indices checked (schedule_check_indices).
 * @param[in]     d_um  relative displacement, um, any int32 (the edge test uses it as is).
 */
static inline void schedule_peak_push(schedule_state_t *s, int32_t d_um)
{
    uint8_t above = (fx_abs_u32(d_um) > (uint32_t)SCHED_PEAK_THRESHOLD_UM) ? 1U : 0U;
    uint8_t edge = ((above != 0U) && (s->prev_above == 0U)) ? 1U : 0U;
    /* schedule_step has checked the index (schedule_check_indices). */
    uint32_t pos = (uint32_t)s->edge_pos;
    uint32_t byte = pos / SCHED_BITS_PER_BYTE;
    uint32_t bit = pos % SCHED_BITS_PER_BYTE;
    uint8_t mask = (uint8_t)(1U << bit);
    uint32_t next = pos + 1U;
    uint32_t count = (uint32_t)s->edge_count;
    /* The slot still holds the edge flag of step k - 200, which expires now (none in
     * the first 200 steps after init/reset: fill counts them, as edge_pos started at 0;
     * schedule_peak_push runs before schedule_window_push advances fill). */
    if (((uint32_t)s->fill >= SCHED_PEAK_MEMORY_STEPS) && ((s->edge_bits[byte] & mask) != 0U)
        && (count > 0U)) {
        count -= 1U;
    }
    if (edge != 0U) {
        s->edge_bits[byte] = (uint8_t)(s->edge_bits[byte] | mask);
        count += 1U;
    } else {
        s->edge_bits[byte] = (uint8_t)(s->edge_bits[byte] & (uint8_t)(~mask));
    }
    if (next >= SCHED_PEAK_MEMORY_STEPS) {
        next = 0U;
    }
    s->edge_pos = (uint8_t)next;
    s->edge_count = (uint8_t)((count > SCHED_PEAK_MEMORY_STEPS) ? SCHED_PEAK_MEMORY_STEPS : count);
    s->prev_above = above;
}

/**
 * @brief  One 200 Hz step of the schedule, the multipliers only: the same state update and
 *         the same m_mean_q16, m_peak_q16 and peak_count as schedule_step (formats and
 *         rounding there), without MA+, MA- and b_sky (two roundings and a product that
 *         hsac, which scales b_sky itself, does not use).
 * @param[in,out] s      state; NULL: *out gets the neutral result (multipliers 1.0, no
 *                       peaks). A corrupted ring or bitmap index resets it first, as in
 *                       schedule_step.
 * @param[in]     d_um   relative displacement, um, any int32 (as schedule_step).
 * @param[out]    out    the multipliers; NULL: the state still advances.
 */
static inline void schedule_step_mult(schedule_state_t *s, int32_t d_um, schedule_mult_t *out)
{
    int32_t m_mean = SCHED_Q16_ONE;   /* NULL state: neutral */
    uint8_t count = 0U;
    if (s != NULL) {
        /* The table grows with |MA|: the larger magnitude looks up the max. */
        uint32_t pos_mag;
        uint32_t neg_mag;
        schedule_check_indices(s);
        schedule_peak_push(s, d_um);
        schedule_window_push(s, d_um);
        count = s->edge_count;
        pos_mag = s->pos_sum_um;
        neg_mag = s->neg_sum_mag_um;
        m_mean = schedule_mean_lookup_q16((pos_mag > neg_mag) ? pos_mag : neg_mag);
    }
    if (out != NULL) {
        out->m_mean_q16 = m_mean;
        out->m_peak_q16 = schedule_peak_lookup_q16((uint32_t)count);
        out->peak_count = count;
    }
}

#endif /* SCHEDULE_H */
