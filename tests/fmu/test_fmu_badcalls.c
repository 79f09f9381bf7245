/* SPDX-License-Identifier: Apache-2.0 */
/* test_fmu_badcalls.c — the controller FMU's FMI 2.0 and 3.0 functions called the wrong
 * way: each bad call returns the FMI error status, logs a message that names the
 * function and the reason, and never crashes (this test also runs under ASan/UBSan in
 * the sanitizer build); reset and re-initialization bring back exactly the behaviour of
 * a fresh instance.
 *
 *   fmu_badcalls RESOURCES_DIR     (a folder holding the FMU's resources/ files)
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "fmi2Functions.h"
#include "fmi3Functions.h"
#include "fmu_model.h"

static const char *resources_dir;       /* argv[1] */
static char resources_uri[4200];        /* file:// + resources_dir */
static char last_msg[1024];
static int last_status;
static int n_errors;                    /* error-status messages logged */

static void reset_log(void)
{
    last_msg[0] = '\0';
    last_status = -1;
    n_errors = 0;
}

static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                    fmi2String category, fmi2String message, ...)
{
    va_list ap;
    (void)env;
    (void)name;
    (void)category;
    va_start(ap, message);
    (void)vsnprintf(last_msg, sizeof last_msg, message, ap);
    va_end(ap);
    last_status = (int)status;
    if (status == fmi2Error) {
        n_errors++;
    }
}

static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                    fmi3String message)
{
    (void)env;
    (void)category;
    (void)snprintf(last_msg, sizeof last_msg, "%s", message);
    last_status = (int)status;
    if (status == fmi3Error) {
        n_errors++;
    }
}

static const fmi2CallbackFunctions callbacks2 = { logger2, calloc, free, NULL, NULL };

/* The refused call was logged as an error whose text holds each of the given words. */
static void assert_logged(const char *fn, const char *why)
{
    assert_true(n_errors >= 1);
    if ((strstr(last_msg, fn) == NULL) || (strstr(last_msg, why) == NULL)) {
        print_error("logged: \"%s\", expected \"%s\" and \"%s\"\n", last_msg, fn, why);
        fail();
    }
    reset_log();
}

static uint32_t vr_of(const char *name)
{
    uint32_t vr;
    for (vr = 0U; vr < fmu_var_count(); vr++) {
        if (strcmp(fmu_var(vr)->name, name) == 0) {
            return vr;
        }
    }
    fail_msg("no variable %s", name);
    return 0U;
}

static fmi2Component new2(void)
{
    char guid[FMU_TOKEN_LEN];
    fmi2Component c;
    fmu_token(guid);
    reset_log();
    c = fmi2Instantiate("ecu", fmi2CoSimulation, guid, resources_uri, &callbacks2, fmi2False,
                        fmi2False);
    assert_non_null(c);
    return c;
}

static void init2(fmi2Component c)
{
    assert_int_equal(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    assert_int_equal(fmi2EnterInitializationMode(c), fmi2OK);
    assert_int_equal(fmi2ExitInitializationMode(c), fmi2OK);
}

static void test_fmi2_instantiate_refusals(void **state)
{
    char guid[FMU_TOKEN_LEN];
    char empty_uri[4300];
    (void)state;
    fmu_token(guid);
    reset_log();
    assert_null(fmi2Instantiate("ecu", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}",
                                resources_uri, &callbacks2, fmi2False, fmi2False));
    assert_logged("fmi2Instantiate", "does not match");
    assert_null(fmi2Instantiate("ecu", fmi2ModelExchange, guid, resources_uri, &callbacks2,
                                fmi2False, fmi2False));
    assert_logged("fmi2Instantiate", "co-simulation only");
    assert_null(fmi2Instantiate("ecu", fmi2CoSimulation, guid, NULL, &callbacks2, fmi2False,
                                fmi2False));
    assert_logged("fmi2Instantiate", "no resource location");
    /* a resources folder without the FMU's file: the build directory of this test */
    (void)snprintf(empty_uri, sizeof empty_uri, "%s/no-such-dir/", resources_uri);
    assert_null(fmi2Instantiate("ecu", fmi2CoSimulation, guid, empty_uri, &callbacks2,
                                fmi2False, fmi2False));
    assert_logged("fmi2Instantiate", "missing resource");
    assert_null(fmi2Instantiate("ecu", fmi2CoSimulation, guid, "http://example.org/r/",
                                &callbacks2, fmi2False, fmi2False));
    assert_logged("fmi2Instantiate", "not a file URI");
    assert_null(fmi2Instantiate("", fmi2CoSimulation, guid, resources_uri, &callbacks2,
                                fmi2False, fmi2False));
    assert_logged("fmi2Instantiate", "instanceName");
    assert_null(fmi2Instantiate("ecu", fmi2CoSimulation, guid, resources_uri, NULL, fmi2False,
                                fmi2False));
}

static void test_fmi2_step_refusals(void **state)
{
    fmi2Component c = new2();
    (void)state;
    /* before initialization */
    assert_int_equal(fmi2DoStep(c, 0.0, 0.001, fmi2True), fmi2Error);
    assert_logged("fmi2DoStep", "not allowed in instantiated");
    /* in the error state only reset and free help */
    assert_int_equal(fmi2EnterInitializationMode(c), fmi2Error);
    assert_logged("fmi2EnterInitializationMode", "error state");
    assert_int_equal(fmi2Reset(c), fmi2OK);

    init2(c);
    assert_int_equal(fmi2DoStep(c, 0.0, 0.002, fmi2True), fmi2Error);
    assert_logged("fmi2DoStep", "communication step 0.002 s");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    init2(c);
    assert_int_equal(fmi2DoStep(c, 0.0, -0.001, fmi2True), fmi2Error);
    assert_logged("fmi2DoStep", "negative");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    init2(c);
    assert_int_equal(fmi2DoStep(c, 0.0, 0.0, fmi2True), fmi2Error);
    assert_logged("fmi2DoStep", "zero");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    init2(c);
    assert_int_equal(fmi2DoStep(c, 0.0, 0.001, fmi2True), fmi2OK);
    assert_int_equal(fmi2DoStep(c, 0.0, 0.001, fmi2True), fmi2Error);   /* repeated */
    assert_logged("fmi2DoStep", "skipped or repeated");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    init2(c);
    assert_int_equal(fmi2DoStep(c, 0.002, 0.001, fmi2True), fmi2Error);  /* skipped */
    assert_logged("fmi2DoStep", "skipped or repeated");
    assert_int_equal(fmi2Reset(c), fmi2OK);

    /* life-cycle order */
    assert_int_equal(fmi2ExitInitializationMode(c), fmi2Error);
    assert_logged("fmi2ExitInitializationMode", "not allowed");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    assert_int_equal(fmi2EnterInitializationMode(c), fmi2OK);
    assert_int_equal(fmi2EnterInitializationMode(c), fmi2Error);
    assert_logged("fmi2EnterInitializationMode", "not allowed");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    init2(c);
    assert_int_equal(fmi2Terminate(c), fmi2OK);
    assert_int_equal(fmi2DoStep(c, 0.0, 0.001, fmi2True), fmi2Error);
    assert_logged("fmi2DoStep", "terminated");
    fmi2FreeInstance(c);
}

static void test_fmi2_value_refusals(void **state)
{
    fmi2Component c = new2();
    const fmi2ValueReference llv = vr_of("llv_counts");
    const fmi2ValueReference bsky = vr_of("bsky_nspm");
    const fmi2ValueReference mode = vr_of("mode");
    const fmi2ValueReference cur = vr_of("current_L_ma");
    const fmi2ValueReference flag = vr_of("diag_L_failsafe_active");
    const fmi2ValueReference nowhere = (fmi2ValueReference)fmu_var_count();
    fmi2Integer iv;
    fmi2Boolean bv;
    fmi2Real rv = 0.0;
    (void)state;

    iv = 65536;
    assert_int_equal(fmi2SetInteger(c, &llv, 1U, &iv), fmi2Error);
    assert_logged("fmi2SetInteger", "llv_counts = 65536 is outside [0, 65535]");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    iv = -1;
    assert_int_equal(fmi2SetInteger(c, &llv, 1U, &iv), fmi2Error);
    assert_logged("fmi2SetInteger", "outside");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    iv = 999;
    assert_int_equal(fmi2SetInteger(c, &bsky, 1U, &iv), fmi2Error);
    assert_logged("fmi2SetInteger", "bsky_nspm = 999");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    iv = 5;
    assert_int_equal(fmi2SetInteger(c, &mode, 1U, &iv), fmi2Error);
    assert_logged("fmi2SetInteger", "mode = 5");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    iv = 10;
    assert_int_equal(fmi2SetInteger(c, &cur, 1U, &iv), fmi2Error);
    assert_logged("fmi2SetInteger", "is an output");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    assert_int_equal(fmi2SetInteger(c, &nowhere, 1U, &iv), fmi2Error);
    assert_logged("fmi2SetInteger", "does not exist");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    assert_int_equal(fmi2SetInteger(c, &llv, 1U, NULL), fmi2Error);
    assert_logged("fmi2SetInteger", "NULL");
    assert_int_equal(fmi2Reset(c), fmi2OK);

    init2(c);
    assert_int_equal(fmi2GetBoolean(c, &cur, 1U, &bv), fmi2Error);   /* wrong type */
    assert_logged("fmi2GetBoolean", "current_L_ma");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    init2(c);
    assert_int_equal(fmi2GetInteger(c, &flag, 1U, &iv), fmi2Error);
    assert_logged("fmi2GetInteger", "Boolean");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    init2(c);
    assert_int_equal(fmi2GetReal(c, &cur, 1U, &rv), fmi2Error);
    assert_logged("fmi2GetReal", "no Real");
    assert_int_equal(fmi2Reset(c), fmi2OK);
    {
        const char *const cats[] = { "logNoSuchThing" };
        assert_int_equal(fmi2SetDebugLogging(c, fmi2True, 1U, cats), fmi2Error);
        assert_logged("fmi2SetDebugLogging", "unknown log category");
    }
    fmi2FreeInstance(c);

    /* NULL instance: an error, never a crash */
    assert_int_equal(fmi2DoStep(NULL, 0.0, 0.001, fmi2True), fmi2Error);
    assert_int_equal(fmi2GetInteger(NULL, &cur, 1U, &iv), fmi2Error);
    assert_int_equal(fmi2Reset(NULL), fmi2Error);
    fmi2FreeInstance(NULL);
}

/* A deterministic input: every channel a triangle wave around 0 V (32768 counts) of its
 * own period (300..550 ms) and amplitude 6000 counts, so velocities and accelerations
 * change sign and the controller moves the current. */
static fmi2Integer sweep_counts(uint32_t k, uint32_t ch)
{
    const uint32_t period = 300U + (50U * ch);
    const uint32_t phase = (k + (97U * ch)) % period;
    const uint32_t half = period / 2U;
    const uint32_t tri = (phase < half) ? phase : (period - phase);   /* 0..half */
    return (fmi2Integer)(26768U + ((12000U * tri) / half));
}

/* Runs n steps from time 0; out[k] = left current after step k. */
static void run2(fmi2Component c, uint32_t n, fmi2Integer out[])
{
    const fmi2ValueReference cur = vr_of("current_L_ma");
    uint32_t k;
    uint32_t ch;
    init2(c);
    for (k = 0U; k < n; k++) {
        for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
            const fmi2ValueReference vr = ch;   /* the counts are value references 0..5 */
            const fmi2Integer v = sweep_counts(k, ch);
            assert_int_equal(fmi2SetInteger(c, &vr, 1U, &v), fmi2OK);
        }
        assert_int_equal(fmi2DoStep(c, (double)k * 0.001, 0.001, fmi2True), fmi2OK);
        assert_int_equal(fmi2GetInteger(c, &cur, 1U, &out[k]), fmi2OK);
    }
}

static void test_fmi2_reset_reinit_is_fresh(void **state)
{
    enum { N = 3000 };
    static fmi2Integer fresh[N];
    static fmi2Integer again[N];
    fmi2Component a = new2();
    fmi2Component b = new2();
    const fmi2ValueReference mode = vr_of("mode");
    const fmi2Integer sa = 2;
    uint32_t k;
    bool moved = false;
    (void)state;
    assert_int_equal(fmi2SetInteger(a, &mode, 1U, &sa), fmi2OK);
    run2(a, N, fresh);
    for (k = 1U; k < N; k++) {
        moved = moved || (fresh[k] != fresh[0]);
    }
    assert_true(moved);   /* the sweep drives the current: the comparison below can fail */
    /* b: a bad call, reset, a run, reset again, then the same run as a */
    assert_int_equal(fmi2DoStep(b, 0.0, 0.001, fmi2True), fmi2Error);
    reset_log();
    assert_int_equal(fmi2Reset(b), fmi2OK);
    run2(b, N / 3U, again);
    assert_int_equal(fmi2Terminate(b), fmi2OK);
    assert_int_equal(fmi2Reset(b), fmi2OK);
    assert_int_equal(fmi2SetInteger(b, &mode, 1U, &sa), fmi2OK);
    run2(b, N, again);
    assert_memory_equal(fresh, again, sizeof fresh);
    fmi2FreeInstance(a);
    fmi2FreeInstance(b);
}

/* ---- FMI 3.0 ---- */

static fmi3Instance new3(void)
{
    char token[FMU_TOKEN_LEN];
    fmi3Instance c;
    fmu_token(token);
    reset_log();
    c = fmi3InstantiateCoSimulation("ecu", token, resources_dir, fmi3False, fmi3False,
                                    fmi3False, fmi3False, NULL, 0U, NULL, logger3, NULL);
    assert_non_null(c);
    return c;
}

static void init3(fmi3Instance c)
{
    assert_int_equal(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0),
                     fmi3OK);
    assert_int_equal(fmi3ExitInitializationMode(c), fmi3OK);
}

static fmi3Status step3(fmi3Instance c, double t, double h)
{
    fmi3Boolean event = fmi3True;
    fmi3Boolean terminate = fmi3True;
    fmi3Boolean early = fmi3True;
    fmi3Float64 last = -1.0;
    return fmi3DoStep(c, t, h, fmi3True, &event, &terminate, &early, &last);
}

static void test_fmi3_instantiate_refusals(void **state)
{
    char token[FMU_TOKEN_LEN];
    (void)state;
    fmu_token(token);
    reset_log();
    assert_null(fmi3InstantiateCoSimulation("ecu", "{bad}", resources_dir, fmi3False, fmi3False,
                                            fmi3False, fmi3False, NULL, 0U, NULL, logger3,
                                            NULL));
    assert_logged("fmi3InstantiateCoSimulation", "does not match");
    assert_null(fmi3InstantiateCoSimulation("ecu", token, "/no/such/dir/", fmi3False,
                                            fmi3False, fmi3False, fmi3False, NULL, 0U, NULL,
                                            logger3, NULL));
    assert_logged("fmi3InstantiateCoSimulation", "missing resource");
    assert_null(fmi3InstantiateCoSimulation("ecu", token, resources_dir, fmi3False, fmi3False,
                                            fmi3True, fmi3False, NULL, 0U, NULL, logger3,
                                            NULL));
    assert_logged("fmi3InstantiateCoSimulation", "event mode");
    assert_null(fmi3InstantiateModelExchange("ecu", token, resources_dir, fmi3False, fmi3False,
                                             NULL, logger3));
    assert_logged("fmi3InstantiateModelExchange", "co-simulation only");
}

static void test_fmi3_refusals(void **state)
{
    fmi3Instance c = new3();
    const fmi3ValueReference llv = vr_of("llv_counts");
    const fmi3ValueReference bsky = vr_of("bsky_nspm");
    const fmi3ValueReference mode = vr_of("mode");
    const fmi3ValueReference cur = vr_of("current_L_ma");
    fmi3UInt32 u32 = 2000000U;
    fmi3Int64 i64 = 9;
    fmi3UInt16 u16[2] = { 0U, 0U };
    fmi3Float64 f64 = 0.0;
    (void)state;

    assert_int_equal(step3(c, 0.0, 0.001), fmi3Error);
    assert_logged("fmi3DoStep", "not allowed in instantiated");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    init3(c);
    assert_int_equal(step3(c, 0.0, 0.0005), fmi3Error);
    assert_logged("fmi3DoStep", "communication step 0.0005 s");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    init3(c);
    assert_int_equal(step3(c, 0.0, -1.0), fmi3Error);
    assert_logged("fmi3DoStep", "negative");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    init3(c);
    assert_int_equal(fmi3DoStep(c, 0.0, 0.001, fmi3True, NULL, NULL, NULL, NULL), fmi3Error);
    assert_logged("fmi3DoStep", "NULL");
    assert_int_equal(fmi3Reset(c), fmi3OK);

    assert_int_equal(fmi3SetUInt32(c, &bsky, 1U, &u32, 1U), fmi3Error);
    assert_logged("fmi3SetUInt32", "bsky_nspm = 2000000 is outside");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    assert_int_equal(fmi3SetInt64(c, &mode, 1U, &i64, 1U), fmi3Error);
    assert_logged("fmi3SetInt64", "mode = 9");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    assert_int_equal(fmi3SetUInt32(c, &llv, 1U, &u32, 1U), fmi3Error);   /* wrong type */
    assert_logged("fmi3SetUInt32", "UInt16");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    assert_int_equal(fmi3SetUInt16(c, &llv, 1U, u16, 2U), fmi3Error);
    assert_logged("fmi3SetUInt16", "nValues 2 != nValueReferences 1");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    assert_int_equal(fmi3SetFloat64(c, &cur, 1U, &f64, 1U), fmi3Error);
    assert_logged("fmi3SetFloat64", "no floating-point");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    assert_int_equal(fmi3EnterEventMode(c), fmi3Error);
    assert_logged("fmi3EnterEventMode", "no event mode");
    assert_int_equal(fmi3Reset(c), fmi3OK);
    {
        fmi3FMUState s = NULL;
        assert_int_equal(fmi3GetFMUState(c, &s), fmi3Error);
        assert_logged("fmi3GetFMUState", "does not support");
    }
    assert_int_equal(fmi3Reset(c), fmi3OK);
    init3(c);
    assert_int_equal(fmi3Terminate(c), fmi3OK);
    assert_int_equal(fmi3Terminate(c), fmi3Error);
    assert_logged("fmi3Terminate", "not allowed in terminated");
    fmi3FreeInstance(c);
    assert_int_equal(step3(NULL, 0.0, 0.001), fmi3Error);
    fmi3FreeInstance(NULL);
}

static void test_fmi3_reset_reinit_is_fresh(void **state)
{
    enum { N = 3000 };
    static fmi3UInt16 fresh[N];
    static fmi3UInt16 again[N];
    fmi3Instance c = new3();
    const fmi3ValueReference cur = vr_of("current_L_ma");
    uint32_t run;
    (void)state;
    for (run = 0U; run < 2U; run++) {
        fmi3UInt16 *out = (run == 0U) ? fresh : again;
        uint32_t k;
        if (run == 1U) {
            assert_int_equal(step3(c, 5.0, 0.001), fmi3Error);   /* a bad call first */
            reset_log();
            assert_int_equal(fmi3Reset(c), fmi3OK);
        }
        init3(c);
        for (k = 0U; k < N; k++) {
            fmi3ValueReference vr[HAL_ADC_CHANNELS];
            fmi3UInt16 v[HAL_ADC_CHANNELS];
            uint32_t ch;
            for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
                vr[ch] = ch;
                v[ch] = (fmi3UInt16)sweep_counts(k, ch);
            }
            assert_int_equal(fmi3SetUInt16(c, vr, HAL_ADC_CHANNELS, v, HAL_ADC_CHANNELS), fmi3OK);
            assert_int_equal(step3(c, (double)k * 0.001, 0.001), fmi3OK);
            assert_int_equal(fmi3GetUInt16(c, &cur, 1U, &out[k], 1U), fmi3OK);
        }
    }
    {
        uint32_t k;
        bool moved = false;
        for (k = 1U; k < N; k++) {
            moved = moved || (fresh[k] != fresh[0]);
        }
        assert_true(moved);   /* the comparison below can fail */
    }
    assert_memory_equal(fresh, again, sizeof fresh);
    fmi3FreeInstance(c);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fmi2_instantiate_refusals),
        cmocka_unit_test(test_fmi2_step_refusals),
        cmocka_unit_test(test_fmi2_value_refusals),
        cmocka_unit_test(test_fmi2_reset_reinit_is_fresh),
        cmocka_unit_test(test_fmi3_instantiate_refusals),
        cmocka_unit_test(test_fmi3_refusals),
        cmocka_unit_test(test_fmi3_reset_reinit_is_fresh),
    };
    if (argc != 2) {
        fprintf(stderr, "usage: fmu_badcalls RESOURCES_DIR\n");
        return 2;
    }
    resources_dir = argv[1];
    (void)snprintf(resources_uri, sizeof resources_uri, "file://%s", resources_dir);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
