/* SPDX-License-Identifier: Apache-2.0 */
/* schedule.c — b_sky gain schedule: 5 s moving means, 1 s peak counter, Tables 8.3/8.4
 * (see schedule.h for formats and rounding). */
#include "schedule.h"

#include <stddef.h>

#include "fx.h"

#define SCHED_Q16_ONE        65536
#define SCHED_MEAN_N         6U
#define SCHED_PEAK_N         5U
#define SCHED_PEAK_LAST      10U    /* last breakpoint of Table 8.4, peaks */
#define SCHED_SUM_PER_UM     1000   /* window sum (um) per um of mean: the window length */
#define SCHED_BITS_PER_BYTE  8U

static int32_t sched_pos_part(int32_t x)
{
    return (x > 0) ? x : 0;
}

static int32_t sched_neg_part(int32_t x)
{
    return (x < 0) ? x : 0;
}

/* Window sum (um) -> mean in um: sum / 1000, rounded half away from zero. */
static int32_t sched_mean_um(int32_t sum_um)
{
    return fx_sat_s32(fx_div_round_s64((int64_t)sum_um, (int64_t)SCHED_WINDOW_STEPS));
}

/* Empty window, peak memory and previous |d|. s is not NULL. */
static void sched_clear(sched_state_t *s)
{
    uint32_t i;
    for (i = 0U; i < SCHED_WINDOW_STEPS; i++) {
        s->ring_um[i] = 0;
    }
    for (i = 0U; i < SCHED_PEAK_BITMAP_BYTES; i++) {
        s->edge_bits[i] = 0U;
    }
    s->sum_pos_um = 0;
    s->sum_neg_um = 0;
    s->head = 0U;
    s->edge_pos = 0U;
    s->edge_count = 0U;
    s->prev_above = 0U;
}

void sched_init(sched_state_t *s)
{
    if (s != NULL) {
        sched_clear(s);
    }
}

void sched_reset(sched_state_t *s)
{
    if (s != NULL) {
        sched_clear(s);
    }
}

/* Table 8.3 with the mean given as the window sum (um): mean_um = sum / 1000, so the
 * breakpoints are the table's (um) times 1000. Interpolating on the exact sum keeps the
 * multiplier exact to its Q16 rounding (a mean rounded to 1 um first would cost up to
 * 1e-3 of the multiplier on the table's steepest segment). |sum| <= 1e9 < 2^31. */
static int32_t sched_mean_lookup_q16(int32_t sum_um)
{
    /* Table 8.3 (Marcu 2009): mean relative displacement [um] * 1000 -> b_sky mean multiplier. */
    static const int32_t mean_x_sum[SCHED_MEAN_N] = {
        -13000 * SCHED_SUM_PER_UM, -6500 * SCHED_SUM_PER_UM, -1300 * SCHED_SUM_PER_UM,
        1300 * SCHED_SUM_PER_UM, 6500 * SCHED_SUM_PER_UM, 13000 * SCHED_SUM_PER_UM
    };
    static const int32_t mean_y_q16[SCHED_MEAN_N] = {
        20 * SCHED_Q16_ONE, 5 * SCHED_Q16_ONE, SCHED_Q16_ONE,
        SCHED_Q16_ONE, 5 * SCHED_Q16_ONE, 20 * SCHED_Q16_ONE
    };
    return fx_interp_q16(mean_x_sum, mean_y_q16, SCHED_MEAN_N, sum_um);
}

int32_t sched_mean_multiplier_q16(int32_t mean_um)
{
    /* Beyond +-13 mm the table is flat, so clamping before the scaling changes nothing;
     * +-1e6 um * 1000 fits int32. */
    int32_t mean_clip_um = fx_clamp_s32(mean_um, -SCHED_D_LIMIT_UM, SCHED_D_LIMIT_UM);
    return sched_mean_lookup_q16(mean_clip_um * SCHED_SUM_PER_UM);
}

/* Table 8.4 look-up, shared by sched_step and sched_peak_multiplier_q16. */
static int32_t sched_peak_lookup_q16(uint32_t peaks)
{
    /* Table 8.4 (Marcu 2009): number of peaks -> b_sky peak multiplier (Q16).
     * 1.5 = 98304; 2.3 = 150732.8, stored rounded as 150733. */
    static const int32_t peak_x[SCHED_PEAK_N] = { 0, 1, 2, 3, (int32_t)SCHED_PEAK_LAST };
    static const int32_t peak_y_q16[SCHED_PEAK_N] = {
        SCHED_Q16_ONE, 98304, 2 * SCHED_Q16_ONE, 150733, 3 * SCHED_Q16_ONE
    };
    /* Clamp first (the table is flat beyond its last breakpoint), so the int32 cast is exact. */
    uint32_t p = (peaks > SCHED_PEAK_LAST) ? SCHED_PEAK_LAST : peaks;
    return fx_interp_q16(peak_x, peak_y_q16, SCHED_PEAK_N, (int32_t)p);
}

int32_t sched_peak_multiplier_q16(uint32_t peaks)
{
    return sched_peak_lookup_q16(peaks);
}

/* Push d into the window and update the two running sums. */
static void sched_window_push(sched_state_t *s, int32_t d_um)
{
    int32_t in_um = fx_clamp_s32(d_um, -SCHED_D_LIMIT_UM, SCHED_D_LIMIT_UM);
    /* A corrupted index restarts the ring rather than write outside it. */
    uint32_t head = ((uint32_t)s->head < SCHED_WINDOW_STEPS) ? (uint32_t)s->head : 0U;
    int32_t out_um = s->ring_um[head];
    uint32_t next = head + 1U;
    /* Both sums stay within +-1000 * 1e6 < 2^31: no overflow. */
    s->sum_pos_um = (s->sum_pos_um - sched_pos_part(out_um)) + sched_pos_part(in_um);
    s->sum_neg_um = (s->sum_neg_um - sched_neg_part(out_um)) + sched_neg_part(in_um);
    s->ring_um[head] = in_um;
    if (next >= SCHED_WINDOW_STEPS) {
        next = 0U;
    }
    s->head = (uint16_t)next;
}

/* Record whether step k has a rising edge; drop the edge of step k-200. */
static void sched_peak_push(sched_state_t *s, int32_t d_um)
{
    uint8_t above = (fx_abs_u32(d_um) > (uint32_t)SCHED_PEAK_THRESHOLD_UM) ? 1U : 0U;
    uint8_t edge = ((above != 0U) && (s->prev_above == 0U)) ? 1U : 0U;
    /* A corrupted index restarts the bitmap position rather than touch outside it. */
    uint32_t pos = ((uint32_t)s->edge_pos < SCHED_PEAK_MEMORY_STEPS) ? (uint32_t)s->edge_pos : 0U;
    uint32_t byte = pos / SCHED_BITS_PER_BYTE;
    uint32_t bit = pos % SCHED_BITS_PER_BYTE;
    uint8_t mask = (uint8_t)(1U << bit);
    uint32_t next = pos + 1U;
    uint32_t count = (uint32_t)s->edge_count;
    /* The slot still holds the edge flag of step k - 200, which expires now. */
    if (((s->edge_bits[byte] & mask) != 0U) && (count > 0U)) {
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

/* round(nominal * a_q16 * b_q16 / 2^32), half up, saturated to uint32. */
void sched_step(sched_state_t *s, int32_t d_um, uint32_t bsky_nominal_nspm, sched_out_t *out)
{
    int32_t ma_pos = 0;
    int32_t ma_neg = 0;
    uint8_t count = 0U;
    if (s != NULL) {
        sched_window_push(s, d_um);
        sched_peak_push(s, d_um);
        ma_pos = sched_mean_um(s->sum_pos_um);
        ma_neg = sched_mean_um(s->sum_neg_um);
        count = s->edge_count;
    }
    if (out != NULL) {
        int32_t m_mean = SCHED_Q16_ONE;   /* NULL state: neutral */
        if (s != NULL) {
            m_mean = fx_max_s32(sched_mean_lookup_q16(s->sum_pos_um),
                                sched_mean_lookup_q16(s->sum_neg_um));
        }
        int32_t m_peak = sched_peak_lookup_q16((uint32_t)count);
        out->ma_pos_um = ma_pos;
        out->ma_neg_um = ma_neg;
        out->peak_count = count;
        out->m_mean_q16 = m_mean;
        out->m_peak_q16 = m_peak;
        out->bsky_nspm = fx_mul2_q16_sat_u32(bsky_nominal_nspm, m_mean, m_peak);
    }
}

int32_t sched_slew_q16(int32_t *m_q16, int32_t target_q16)
{
    int32_t r = SCHED_Q16_ONE;
    if (m_q16 != NULL) {
        const int32_t m = fx_clamp_s32(*m_q16, SCHED_Q16_ONE, SCHED_M_MAX_Q16);
        const int32_t t = fx_clamp_s32(target_q16, SCHED_Q16_ONE, SCHED_M_MAX_Q16);
        /* m >= 65536: both steps are at least 64; m + rise <= 2^22: no overflow. */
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
