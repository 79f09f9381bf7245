/* SPDX-License-Identifier: Apache-2.0 */
/* test_config.c — run-time configuration: defaults, every range edge, refusal leaves
 * the running set unchanged. The limits are docs/design.md §5.6's, restated here. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>
#include "config.h"

static void test_defaults_match_design(void **state)
{
    (void)state;
    cs_config_t c;
    config_defaults(&c);
    assert_int_equal(c.mode, CS_MODE_HSAC);
    assert_int_equal(c.bsky_nspm, 50000);     /* Marcu 2009 §8.4.3 nominal */
    assert_int_equal(c.vo_mmps, 100);         /* Marcu 2009 ch. 8: V_o = 100 */
    assert_int_equal(c.on_current_ma, 1000);  /* "on" = 1 A */
    assert_int_equal(c.fallback_ma, 1000);    /* fail-safe 1 A */
    assert_int_equal(c.k_f_n_per_a, 1200);    /* K_F assumed 1200 N/A */
    assert_int_equal(config_validate(&c), CS_OK);
    config_defaults(NULL);                       /* no crash */
}

/* Each field at both edges of its range and one step outside. */
static void test_range_edges(void **state)
{
    (void)state;
    struct { const char *what; size_t off; size_t size; uint32_t lo; uint32_t hi;
             cs_status_t err; } f[] = {
        { "bsky", offsetof(cs_config_t, bsky_nspm), 4, 1000, 1000000, CS_E_BSKY },
        { "vo", offsetof(cs_config_t, vo_mmps), 2, 1, 10000, CS_E_VO },
        { "on", offsetof(cs_config_t, on_current_ma), 2, 0, 2000, CS_E_CURRENT },
        { "fallback", offsetof(cs_config_t, fallback_ma), 2, 0, 2000, CS_E_CURRENT },
        { "kf", offsetof(cs_config_t, k_f_n_per_a), 2, 100, 20000, CS_E_KF },
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        uint32_t probes[4] = { f[i].lo, f[i].hi, f[i].lo - 1U, f[i].hi + 1U };
        for (int p = 0; p < 4; p++) {
            if (f[i].lo == 0U && p == 2) {
                continue;   /* 0 - 1 is not representable in the field */
            }
            cs_config_t c;
            config_defaults(&c);
            if (f[i].size == 4) {
                uint32_t v = probes[p];
                memcpy((char *)&c + f[i].off, &v, 4);
            } else {
                uint16_t v = (uint16_t)probes[p];
                memcpy((char *)&c + f[i].off, &v, 2);
            }
            cs_status_t want = (p < 2) ? CS_OK : f[i].err;
            print_message("%s probe %u\n", f[i].what, probes[p]);
            assert_int_equal(config_validate(&c), want);
        }
    }
}

static void test_mode_range(void **state)
{
    (void)state;
    cs_config_t c;
    config_defaults(&c);
    for (int m = 0; m < 5; m++) {
        c.mode = (cs_mode_t)m;
        assert_int_equal(config_validate(&c), CS_OK);
    }
    c.mode = (cs_mode_t)5;
    assert_int_equal(config_validate(&c), CS_E_MODE);
    assert_int_equal(config_validate(NULL), CS_E_NULL);
}

static void test_refused_request_leaves_running_set(void **state)
{
    (void)state;
    cs_config_t running;
    cs_config_t before;
    cs_config_t req;
    config_defaults(&running);
    running.mode = CS_MODE_NJ;
    running.bsky_nspm = 90000U;
    before = running;

    config_defaults(&req);
    req.mode = CS_MODE_SA;
    req.vo_mmps = 0U;                               /* bad */
    assert_int_equal(config_apply(&running, &req), CS_E_VO);
    assert_memory_equal(&running, &before, sizeof running);

    assert_int_equal(config_apply(&running, NULL), CS_E_NULL);
    assert_memory_equal(&running, &before, sizeof running);
    assert_int_equal(config_apply(NULL, &req), CS_E_NULL);

    req.vo_mmps = 10U;                              /* now good */
    assert_int_equal(config_apply(&running, &req), CS_OK);
    assert_int_equal(running.mode, CS_MODE_SA);
    assert_int_equal(running.vo_mmps, 10);
}

static void test_first_bad_field_named(void **state)
{
    (void)state;
    cs_config_t c;
    config_defaults(&c);
    c.bsky_nspm = 0U;
    c.k_f_n_per_a = 0U;
    assert_int_equal(config_validate(&c), CS_E_BSKY);  /* struct order: bsky first */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_match_design),
        cmocka_unit_test(test_range_edges),
        cmocka_unit_test(test_mode_range),
        cmocka_unit_test(test_refused_request_leaves_running_set),
        cmocka_unit_test(test_first_bad_field_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
