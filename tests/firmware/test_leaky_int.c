/* SPDX-License-Identifier: Apache-2.0 */
/* test_leaky_int.c — leaky_int.c against a double-precision reference of the exact
 * zero-order-hold discretisation of 1/(s + w_c), w_c = 2 pi * 0.2 rad/s, T = 1 ms:
 *     v[n+1] = p v[n] + (1 - p)/w_c a[n],  p = exp(-w_c T),
 * with the real coefficients computed here from LEAKY_INT_FC_MHZ and LEAKY_INT_FS_HZ,
 * and against the continuous-time step response a/w_c (1 - exp(-w_c t)) (which the ZOH
 * recursion reproduces exactly at the sample instants for a constant input).
 * Error bound: 1 um/s sample by sample (see leaky_int.h). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include "leaky_int.h"

/* C99 has no M_PI. */
#define PI 3.14159265358979323846
#define EULER_E 2.71828182845904523536

#define TOL_UMPS 1.0
#define ONE_G_UMPS2 9806650          /* 10 V * 0.1 g/V: the accelerometer's full scale */

static double wc(void) { return 2.0 * PI * (double)LEAKY_INT_FC_MHZ * 1e-3; }
static double ts(void) { return 1.0 / (double)LEAKY_INT_FS_HZ; }

typedef struct { double p, g, v; } ref_li_t;

static void ref_init(ref_li_t *r)
{
    r->p = exp(-wc() * ts());
    r->g = (1.0 - r->p) / wc();
    r->v = 0.0;
}

static double ref_process(ref_li_t *r, double a)
{
    r->v = r->p * r->v + r->g * a;
    return r->v;
}

static uint64_t lcg_state = 0xD1B54A32D192ED03ULL;
static int32_t lcg_range(int32_t lo, int32_t hi)
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    uint64_t span = (uint64_t)((int64_t)hi - (int64_t)lo) + 1U;
    return (int32_t)((int64_t)lo + (int64_t)((lcg_state >> 11) % span));
}

/* The state invariant of leaky_int.h: the stored word in the int39 range. */
static void assert_state_in_format(const leaky_int_t *li)
{
    assert_true((li->v_q14 >= -((int64_t)1 << 38)) && (li->v_q14 <= ((int64_t)1 << 38) - 1));
}

typedef __int128 i128;

/* floor(x / 2^s), exactly, on 128 bits (C rounds the quotient toward zero). */
static i128 floor_pow2(i128 x, unsigned s)
{
    const i128 d = (i128)1 << s;
    i128 q = x / d;
    if ((x % d) != 0 && x < 0) {
        q -= 1;
    }
    return q;
}

/* The recurrence documented in leaky_int.h, in exact 128-bit arithmetic from the stored
 * word read modulo 2^39 and the saturated input, each rounding half up:
 *     u = round(a KINV / 2^17), v1 = v0 + round((u - v0) EPS / 2^33), v = round(v1 / 2^14).
 * *tie_mask gets bit 0/1/2 when u, the step or v is an exact tie. */
static void ref_exact_step(int64_t word, int32_t a_in, int64_t *v1_out, int32_t *v_out,
                           unsigned *tie_mask)
{
    const i128 m = (i128)1 << 39;
    i128 v0 = (i128)word % m;
    i128 a = a_in;
    if (v0 < 0) {
        v0 += m;
    }
    if (v0 >= m / 2) {
        v0 -= m;
    }
    a = (a < LEAKY_INT_IN_MIN) ? LEAKY_INT_IN_MIN : (a > LEAKY_INT_IN_MAX) ? LEAKY_INT_IN_MAX : a;
    const i128 ak = a * LEAKY_INT_KINV_Q31;
    const i128 u = floor_pow2(ak + ((i128)1 << 16), 17);
    const i128 de = (u - v0) * LEAKY_INT_EPS_Q33;
    const i128 v1 = v0 + floor_pow2(de + ((i128)1 << 32), 33);
    const i128 v = floor_pow2(v1 + ((i128)1 << 13), 14);
    const i128 r17 = ak - floor_pow2(ak, 17) * ((i128)1 << 17);
    const i128 r33 = de - floor_pow2(de, 33) * ((i128)1 << 33);
    const i128 r14 = v1 - floor_pow2(v1, 14) * ((i128)1 << 14);
    *tie_mask = ((r17 == ((i128)1 << 16)) ? 1U : 0U) | ((r33 == ((i128)1 << 32)) ? 2U : 0U)
                | ((r14 == ((i128)1 << 13)) ? 4U : 0U);
    *v1_out = (int64_t)v1;
    *v_out = (int32_t)v;
}

/* One step from a given word and input: output and new state equal the exact recurrence.
 * Returns the tie mask of that step. */
static unsigned check_exact_step(int64_t word, int32_t a)
{
    leaky_int_t li;
    int64_t v1;
    int32_t v;
    unsigned ties;
    ref_exact_step(word, a, &v1, &v, &ties);
    li.v_q14 = word;
    assert_int_equal(leaky_int_process(&li, a), v);
    assert_true(li.v_q14 == v1);
    assert_state_in_format(&li);
    return ties;
}

static int64_t random_state_word(void);

/* u of the recurrence for an input inside the limits. */
static int64_t ref_u(int32_t a)
{
    return (int64_t)floor_pow2(((i128)a * LEAKY_INT_KINV_Q31) + ((i128)1 << 16), 17);
}

/* The half-up roundings of leaky_int.h, exact ties included: u ties when a * KINV = 2^16
 * mod 2^17 (KINV odd: a an odd multiple of 2^16), the step when (u - v0) EPS = 2^32 mod
 * 2^33 (EPS odd: u - v0 an odd multiple of 2^32), the output when v1 = 2^13 mod 2^14. */
static void test_recurrence_is_exact(void **state)
{
    (void)state;
    unsigned seen = 0U;
    int u_ties = 0;
    assert_true((LEAKY_INT_KINV_Q31 % 2) == 1);
    assert_true((LEAKY_INT_EPS_Q33 % 2) == 1);
    for (int k = 0; k < 200000; k++) {
        const int32_t a = (k % 3 == 0) ? lcg_range(INT32_MIN, INT32_MAX)
                                       : lcg_range(LEAKY_INT_IN_MIN, LEAKY_INT_IN_MAX);
        seen |= check_exact_step(random_state_word(), a);
    }
    for (int32_t j = -128; j < 128; j++) {
        const int32_t a = (2 * j + 1) * 65536;   /* odd multiples of 2^16: u is a tie */
        const unsigned t = check_exact_step(random_state_word(), a);
        u_ties += (int)(t & 1U);
    }
    assert_int_equal(u_ties, 256);
    /* u - v0 = +-2^32 (both inside the int39 range): the step is a tie. */
    for (int k = 0; k < 1000; k++) {
        const int32_t a = lcg_range(-(1 << 23), 1 << 23);
        const int64_t u = ref_u(a);
        assert_true((check_exact_step(u - ((int64_t)1 << 32), a) & 2U) != 0U);
        assert_true((check_exact_step(u + ((int64_t)1 << 32), a) & 2U) != 0U);
    }
    /* v0 = u gives a zero step, v1 = u: scan a for u = 2^13 mod 2^14 (an output tie). */
    {
        int out_ties = 0;
        for (int32_t a = -400000; (a < 400000) && (out_ties < 20); a++) {
            const int64_t u = ref_u(a);
            if ((u & 16383) == 8192) {
                assert_true((check_exact_step(u, a) & 4U) != 0U);
                out_ties++;
            }
        }
        assert_int_equal(out_ties, 20);
    }
    print_message("  random steps hit ties: u %s, step %s, output %s\n",
                  (seen & 1U) ? "yes" : "no", (seen & 2U) ? "yes" : "no",
                  (seen & 4U) ? "yes" : "no");
}

static void test_coefficients_are_the_formula(void **state)
{
    (void)state;
    double eps = 1.0 - exp(-wc() * ts());
    assert_true(LEAKY_INT_EPS_Q33 == llround(ldexp(eps, (int)LEAKY_INT_EPS_FRAC_BITS)));
    assert_true(LEAKY_INT_KINV_Q31 == llround(ldexp(1.0 / wc(), (int)LEAKY_INT_KINV_FRAC_BITS)));
}

static void check_step(int32_t a)
{
    leaky_int_t li;
    ref_li_t ref;
    leaky_int_init(&li);
    ref_init(&ref);
    double worst = 0.0, worst_ct = 0.0;
    for (int n = 0; n < 6000; n++) {          /* 11 time constants */
        int32_t v = leaky_int_process(&li, a);
        double r = ref_process(&ref, (double)a);
        double ct = (double)a / wc() * (1.0 - exp(-wc() * (double)(n + 1) * ts()));
        worst = fmax(worst, fabs((double)v - r));
        worst_ct = fmax(worst_ct, fabs((double)v - ct));
    }
    print_message("  step %9d um/s^2: max |fixed - ZOH| %.3f, |fixed - continuous| %.3f um/s\n",
                  (int)a, worst, worst_ct);
    assert_true(worst <= TOL_UMPS);
    assert_true(worst_ct <= TOL_UMPS);
}

static void test_step_response(void **state)
{
    (void)state;
    check_step(ONE_G_UMPS2);
    check_step(-ONE_G_UMPS2);
    check_step(1000);
    check_step(-1);
    check_step(LEAKY_INT_IN_MAX);
}

static void test_dc_gain(void **state)
{
    (void)state;
    /* After 40 time constants the output is a / w_c, rounded. */
    static const int32_t levels[] = { ONE_G_UMPS2, -ONE_G_UMPS2, 98067, 300, -300 };
    for (size_t i = 0; i < sizeof levels / sizeof levels[0]; i++) {
        leaky_int_t li;
        int32_t v = 0;
        leaky_int_init(&li);
        for (int n = 0; n < 21000; n++) {
            v = leaky_int_process(&li, levels[i]);
        }
        assert_true(fabs((double)v - (double)levels[i] / wc()) <= TOL_UMPS);
    }
}

static void test_decay_time_constant(void **state)
{
    (void)state;
    /* Charge to the 1 g steady state, then remove the input: v must fall to v0/e after
     * 1/w_c = 795.8 ms, i.e. between samples 795 and 796, and follow exp(-w_c t). */
    leaky_int_t li;
    ref_li_t ref;
    int32_t v0 = 0;
    int n_e = -1;
    leaky_int_init(&li);
    ref_init(&ref);
    for (int n = 0; n < 25000; n++) {
        v0 = leaky_int_process(&li, ONE_G_UMPS2);
        (void)ref_process(&ref, (double)ONE_G_UMPS2);
    }
    for (int n = 1; n <= 5000; n++) {
        int32_t v = leaky_int_process(&li, 0);
        double r = ref_process(&ref, 0.0);
        double ct = (double)v0 * exp(-wc() * (double)n * ts());
        assert_true(fabs((double)v - r) <= TOL_UMPS);
        assert_true(fabs((double)v - ct) <= TOL_UMPS + 0.5);   /* v0 itself is rounded */
        if ((n_e < 0) && ((double)v <= (double)v0 / EULER_E)) {
            n_e = n;
        }
    }
    print_message("  v0 = %d um/s, below v0/e after %d samples (1/w_c = %.1f ms)\n",
                  (int)v0, n_e, 1e3 / wc());
    assert_true((n_e == 795) || (n_e == 796));
}

static void test_vs_reference_signals(void **state)
{
    (void)state;
    for (int kind = 0; kind < 4; kind++) {
        leaky_int_t li;
        ref_li_t ref;
        double worst = 0.0;
        leaky_int_init(&li);
        ref_init(&ref);
        for (int n = 0; n < 20000; n++) {
            double t = (double)n * ts();
            int32_t a;
            switch (kind) {
            case 0: a = (int32_t)lround(ONE_G_UMPS2 * sin(2.0 * PI * 1.0 * t)); break;
            case 1: a = (int32_t)lround(ONE_G_UMPS2 * sin(2.0 * PI * 0.1 * t)); break;
            case 2: a = lcg_range(-ONE_G_UMPS2, ONE_G_UMPS2); break;
            default: a = ((n / 700) % 2) ? ONE_G_UMPS2 : -ONE_G_UMPS2; break;
            }
            worst = fmax(worst, fabs((double)leaky_int_process(&li, a) - ref_process(&ref, (double)a)));
        }
        print_message("  signal %d: max |fixed - ZOH| %.3f um/s\n", kind, worst);
        assert_true(worst <= TOL_UMPS);
    }
}

static void test_extremes(void **state)
{
    (void)state;
    leaky_int_t li;
    int32_t v = 0;
    /* INT32_MAX / INT32_MIN inputs saturate to LEAKY_INT_IN_MAX / LEAKY_INT_IN_MIN: same as
     * that input. */
    leaky_int_init(&li);
    for (int n = 0; n < 21000; n++) {
        v = leaky_int_process(&li, INT32_MAX);
        assert_true(v >= 0);
    }
    assert_true(fabs((double)v - (double)LEAKY_INT_IN_MAX / wc()) <= TOL_UMPS);
    for (int n = 0; n < 21000; n++) {
        v = leaky_int_process(&li, INT32_MIN);
    }
    assert_true(fabs((double)v - (double)LEAKY_INT_IN_MIN / wc()) <= TOL_UMPS);
    /* Alternating extremes: never beyond one sample's worth, (1 - p)/w_c * 2^24 =
     * 16.8 mm/s, and the linear response to LEAKY_INT_IN_MAX / LEAKY_INT_IN_MIN; no wrap. */
    {
        ref_li_t ref;
        ref_init(&ref);
        leaky_int_reset(&li);
        for (int n = 0; n < 5000; n++) {
            double r = ref_process(&ref, (n % 2) ? (double)LEAKY_INT_IN_MAX : (double)LEAKY_INT_IN_MIN);
            v = leaky_int_process(&li, (n % 2) ? INT32_MAX : INT32_MIN);
            assert_true(fabs((double)v - r) <= TOL_UMPS);
            assert_true(fabs((double)v) <= ref.g * -(double)LEAKY_INT_IN_MIN + TOL_UMPS);
        }
    }
    /* A corrupted state word is read modulo 2^39 into the int39 state range: it gives
     * what that in-range state gives. The largest in-range state, just under 2^24 um/s,
     * decays from there. */
    {
        static const int64_t words[] = { INT64_MAX, INT64_MIN, ((int64_t)0x5A << 39) + (((int64_t)1 << 38) - 1),
                                         -((int64_t)3 << 39) - ((int64_t)1 << 38), ((int64_t)1 << 38) };
        for (size_t i = 0; i < sizeof words / sizeof words[0]; i++) {
            const uint64_t low = (uint64_t)words[i] & ((UINT64_C(1) << 39) - 1U);
            const int64_t in_range = (low >= (UINT64_C(1) << 38)) ? (int64_t)low - ((int64_t)1 << 39)
                                                                   : (int64_t)low;
            leaky_int_t bad, good;
            bad.v_q14 = words[i];
            good.v_q14 = in_range;
            assert_int_equal(leaky_int_process(&bad, 12345), leaky_int_process(&good, 12345));
            assert_true(bad.v_q14 == good.v_q14);
        }
        li.v_q14 = ((int64_t)1 << 38) - 1;
        v = leaky_int_process(&li, 0);
        assert_true((v <= (1 << 24)) && (v > (1 << 24) - 40000));
        li.v_q14 = -((int64_t)1 << 38);
        v = leaky_int_process(&li, INT32_MIN);
        assert_true((v >= -(1 << 24)) && (v < -(1 << 24) + 40000));
    }
    /* The corners of the int39 proof: the extreme state against the opposite extreme
     * input, for many steps; the state stays in the int39 range after every one. */
    {
        static const int64_t v0s[] = { -((int64_t)1 << 38), ((int64_t)1 << 38) - 1 };
        static const int32_t as[] = { LEAKY_INT_IN_MAX, LEAKY_INT_IN_MIN };
        for (size_t i = 0; i < 2; i++) {
            li.v_q14 = v0s[i];
            for (int n = 0; n < 3000; n++) {
                v = leaky_int_process(&li, as[i]);
                assert_true((v >= -(1 << 24)) && (v <= (1 << 24)));
                assert_state_in_format(&li);
            }
        }
    }
    /* Arbitrary states and inputs: bounded output, state in format after every step
     * (sanitiser build traps overflow). */
    for (int k = 0; k < 100000; k++) {
        li.v_q14 = (int64_t)(((uint64_t)(uint32_t)lcg_range(INT32_MIN, INT32_MAX) << 32)
                             | (uint32_t)lcg_range(INT32_MIN, INT32_MAX));
        for (int n = 0; n < 3; n++) {
            v = leaky_int_process(&li, lcg_range(INT32_MIN, INT32_MAX));
            assert_true((v >= -(1 << 24)) && (v <= (1 << 24)));
            assert_state_in_format(&li);
        }
    }
}

/* A state word anywhere in the int39 range (edges one time in eight). */
static int64_t random_state_word(void)
{
    const int32_t pick = lcg_range(0, 15);
    int64_t w;
    if (pick == 0) {
        w = -((int64_t)1 << 38);
    } else if (pick == 1) {
        w = ((int64_t)1 << 38) - 1;
    } else {
        w = ((int64_t)lcg_range(-(1 << 22), (1 << 22) - 1) * 65536) + lcg_range(0, 65535);
    }
    return w;
}

static void test_reset_and_null(void **state)
{
    (void)state;
    leaky_int_t a, b;
    leaky_int_init(&a);
    leaky_int_init(&b);
    for (int n = 0; n < 300; n++) {
        (void)leaky_int_process(&a, ONE_G_UMPS2);
    }
    assert_true(leaky_int_process(&a, 0) > 100000);
    leaky_int_reset(&a);
    for (int n = 0; n < 300; n++) {
        int32_t x = lcg_range(-ONE_G_UMPS2, ONE_G_UMPS2);
        assert_int_equal(leaky_int_process(&a, x), leaky_int_process(&b, x));
    }
    assert_int_equal(leaky_int_process(NULL, ONE_G_UMPS2), 0);
    leaky_int_init(NULL);
    leaky_int_reset(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_coefficients_are_the_formula),
        cmocka_unit_test(test_recurrence_is_exact),
        cmocka_unit_test(test_step_response),
        cmocka_unit_test(test_dc_gain),
        cmocka_unit_test(test_decay_time_constant),
        cmocka_unit_test(test_vs_reference_signals),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_reset_and_null),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
