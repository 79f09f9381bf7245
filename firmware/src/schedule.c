/* SPDX-License-Identifier: Apache-2.0 */
/* schedule.c — b_sky gain schedule: 5 s moving means, 1 s peak counter, Tables 8.3/8.4
 * (see schedule.h for formats and rounding): init, reset, the table accessors and
 * schedule_step; the per-step work (schedule_step_mult) is inline in schedule.h. */
#include "schedule.h"

#include <stddef.h>

#include "fx.h"

#define SCHED_SUM_PER_UM     1000   /* window sum (um) per um of mean: the window length */

/* A window sum's magnitude (um) -> the mean's magnitude in um: sum / 1000, rounded half
 * up (half away from zero on the signed mean). Any uint32 (a corrupted sum): the quotient
 * and remainder do not overflow, and the result, at most 4294967, fits int32. */
static int32_t schedule_mean_mag_um(uint32_t sum_mag_um)
{
    uint32_t mag = sum_mag_um / SCHED_WINDOW_STEPS;
    if ((sum_mag_um % SCHED_WINDOW_STEPS) >= (SCHED_WINDOW_STEPS / 2U)) {
        mag += 1U;
    }
    return (int32_t)mag;
}

void schedule_init(schedule_state_t *s)
{
    if (s != NULL) {
        uint32_t i;
        /* Defined contents (the fill count already makes them unread until written). */
        for (i = 0U; i < SCHED_WINDOW_STEPS; i++) {
            s->ring_um[i] = 0;
        }
        for (i = 0U; i < SCHED_PEAK_BITMAP_BYTES; i++) {
            s->edge_bits[i] = 0U;
        }
        schedule_clear(s);
    }
}

void schedule_reset(schedule_state_t *s)
{
    if (s != NULL) {
        schedule_clear(s);
    }
}

int32_t schedule_mean_multiplier_q16(int32_t mean_um)
{
    /* Beyond +-13 mm the table is flat, so clamping before the scaling changes nothing;
     * +-1e6 um * 1000 fits int32. */
    int32_t mean_clip_um = fx_clamp_s32(mean_um, -SCHED_D_LIMIT_UM, SCHED_D_LIMIT_UM);
    return schedule_mean_lookup_q16(fx_abs_u32(mean_clip_um * SCHED_SUM_PER_UM));
}

int32_t schedule_peak_multiplier_q16(uint32_t peaks)
{
    return schedule_peak_lookup_q16(peaks);
}

void schedule_step(schedule_state_t *s, int32_t d_um, uint32_t bsky_nominal_nspm, schedule_out_t *out)
{
    schedule_mult_t m;
    schedule_step_mult(s, d_um, &m);
    if (out != NULL) {
        out->ma_pos_um = (s != NULL) ? schedule_mean_mag_um(s->pos_sum_um) : 0;
        out->ma_neg_um = (s != NULL) ? -schedule_mean_mag_um(s->neg_sum_mag_um) : 0;
        out->peak_count = m.peak_count;
        out->m_mean_q16 = m.m_mean_q16;
        out->m_peak_q16 = m.m_peak_q16;
        /* round(nominal * m_mean * m_peak / 2^32), half up, saturated to uint32. */
        out->bsky_nspm = fx_mul2_q16_sat_u32(bsky_nominal_nspm, m.m_mean_q16, m.m_peak_q16);
    }
}
