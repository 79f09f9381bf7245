/* SPDX-License-Identifier: Apache-2.0 */
/* fmu_model.c — the controller FMU's model (see fmu_model.h). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "fmu_model.h"
#include "fmu_diag_fields.h"

#if defined(__GNUC__)
#define FMU_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define FMU_PRINTF(f, a)
#endif

#define FMU_MSG_MAX 512U

#define FMU_MODE_NAME(value, enumerator, suffix, name) name,
const char *const fmu_mode_names[CS_NUM_MODES] = { CS_MODE_LIST(FMU_MODE_NAME) };

/* A field the generator read with the wrong type fails the build here. */
#define FMU_DIAG_SIZE_CHECK(name, member, ctype, desc) \
    typedef char fmu_diag_size_##name[(sizeof(((hal_diag_t *)NULL)->member) == sizeof(ctype)) ? 1 : -1];
FMU_DIAG_FIELDS(FMU_DIAG_SIZE_CHECK)

#define FMU_DIAG_VAR(name, member, ctype, desc)                                        \
    { "diag_" #name, desc, FMU_CTYPE_##ctype, FMU_CAUSALITY_OUTPUT, FMU_SRC_DIAG,      \
      (uint32_t)offsetof(hal_diag_t, member), 0, 0, 0, "" },

#define FMU_ADC(name, ch, what)                                                        \
    { name, what ", ADC counts (left-justified, 0..65535 = 0..5 V)", FMU_T_U16,           \
      FMU_CAUSALITY_INPUT, FMU_SRC_ADC, ch, 0, 65535, 32768, "counts" }

static const fmu_var_t fmu_vars[] = {
    FMU_ADC("llv_counts", HAL_CH_LLV, "left relative displacement (LVDT)"),
    FMU_ADC("rlv_counts", HAL_CH_RLV, "right relative displacement (LVDT)"),
    FMU_ADC("vrel_l_counts", HAL_CH_VREL_L, "left relative velocity"),
    FMU_ADC("vrel_r_counts", HAL_CH_VREL_R, "right relative velocity"),
    FMU_ADC("acc_l_counts", HAL_CH_ACC_L, "left cab vertical acceleration"),
    FMU_ADC("acc_r_counts", HAL_CH_ACC_R, "right cab vertical acceleration"),
    { "mode", "controller mode, both sides", FMU_T_MODE, FMU_CAUSALITY_PARAMETER,
      FMU_SRC_CONFIG, FMU_CFG_MODE, 0, (int64_t)CS_NUM_MODES - 1, 0, "" },
    { "bsky_nspm", "nominal skyhook gain b_sky, N*s/m", FMU_T_U32, FMU_CAUSALITY_PARAMETER,
      FMU_SRC_CONFIG, FMU_CFG_BSKY, CFG_BSKY_MIN_NSPM, CFG_BSKY_MAX_NSPM, 0,
      "N*s/m" },
    { "vo_mmps", "no-jerk shaping velocity V_o, mm/s", FMU_T_U16, FMU_CAUSALITY_PARAMETER,
      FMU_SRC_CONFIG, FMU_CFG_VO, CFG_VO_MIN_MMPS, CFG_VO_MAX_MMPS, 0, "mm/s" },
    { "on_current_ma", "current of mode on, mA", FMU_T_U16, FMU_CAUSALITY_PARAMETER,
      FMU_SRC_CONFIG, FMU_CFG_ON_CURRENT, 0, CS_I_MAX_MA, 0, "mA" },
    { "fallback_ma", "fail-safe (fallback) current, mA", FMU_T_U16, FMU_CAUSALITY_PARAMETER,
      FMU_SRC_CONFIG, FMU_CFG_FALLBACK, 0, CS_I_MAX_MA, 0, "mA" },
    { "k_f_n_per_a", "damper force per ampere K_F, N/A", FMU_T_U16, FMU_CAUSALITY_PARAMETER,
      FMU_SRC_CONFIG, FMU_CFG_KF, CFG_KF_MIN_N_PER_A, CFG_KF_MAX_N_PER_A, 0,
      "N/A" },
    { "current_L_ma", "current-driver setpoint, left damper, mA (new every fifth step)",
      FMU_T_U16, FMU_CAUSALITY_OUTPUT, FMU_SRC_DRIVER, CS_SIDE_L, 0, 0, 0, "mA" },
    { "current_R_ma", "current-driver setpoint, right damper, mA (new every fifth step)",
      FMU_T_U16, FMU_CAUSALITY_OUTPUT, FMU_SRC_DRIVER, CS_SIDE_R, 0, 0, 0, "mA" },
    FMU_DIAG_FIELDS(FMU_DIAG_VAR)
};

#define FMU_NUM_VARS ((uint32_t)(sizeof fmu_vars / sizeof fmu_vars[0]))

/* The log categories, in the order of the model descriptions. */
static const char *const fmu_cat_error = "logStatusError";
static const char *const fmu_cat_config = "logConfig";

static const char *const fmu_state_names[] = {
    "instantiated", "initialization mode", "step mode", "terminated", "error"
};

uint32_t fmu_var_count(void)
{
    return FMU_NUM_VARS;
}

const fmu_var_t *fmu_var(uint32_t vr)
{
    return (vr < FMU_NUM_VARS) ? &fmu_vars[vr] : NULL;
}

/* FNV-1a, 64 bit, over text. */
static uint64_t fmu_fnv1a(uint64_t h, const char *text)
{
    const unsigned char *p = (const unsigned char *)text;
    while (*p != 0U) {
        h ^= (uint64_t)*p;
        h *= 0x100000001b3ULL;
        p++;
    }
    return h;
}

void fmu_token(char token[FMU_TOKEN_LEN])
{
    /* Two FNV-1a hashes (different offset bases) of every variable's interface: name,
     * type, causality, range and start value. */
    uint64_t a = 0xcbf29ce484222325ULL;
    uint64_t b = 0x84222325cbf29ce4ULL;
    uint32_t vr;
    char item[160];
    for (vr = 0U; vr < FMU_NUM_VARS; vr++) {
        const fmu_var_t *v = &fmu_vars[vr];
        (void)snprintf(item, sizeof item, "%s|%d|%d|%lld|%lld|%lld;", v->name, (int)v->type,
                       (int)v->causality, (long long)v->min, (long long)v->max,
                       (long long)fmu_var_start(v));
        a = fmu_fnv1a(a, item);
        b = fmu_fnv1a(b, item);
    }
    (void)snprintf(token, FMU_TOKEN_LEN, "{%08lx-%04lx-%04lx-%04lx-%012llx}",
                   (unsigned long)(a >> 32), (unsigned long)((a >> 16) & 0xFFFFU),
                   (unsigned long)(a & 0xFFFFU), (unsigned long)(b >> 48),
                   (unsigned long long)(b & 0xFFFFFFFFFFFFULL));
}

/* Format a message, blank out '%' (an FMI 2 logger takes the message as a printf format)
 * and send it. */
static void fmu_vlog(fmu_log_fn log, void *env, bool error, const char *cat, const char *fmt,
                     va_list ap) FMU_PRINTF(5, 0);
static void fmu_vlog(fmu_log_fn log, void *env, bool error, const char *cat, const char *fmt,
                     va_list ap)
{
    if (log != NULL) {
        char msg[FMU_MSG_MAX];
        char *p;
        (void)vsnprintf(msg, sizeof msg, fmt, ap);
        for (p = msg; *p != '\0'; p++) {
            if (*p == '%') {
                *p = '?';
            }
        }
        log(env, error, cat, msg);
    }
}

/* Refuse a call: log "fn: why", enter the error state, FMU_ERROR. */
static fmu_status_t fmu_fail(fmu_inst_t *m, const char *fn, const char *fmt, ...)
    FMU_PRINTF(3, 4);
static fmu_status_t fmu_fail(fmu_inst_t *m, const char *fn, const char *fmt, ...)
{
    char why[FMU_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    m->state = FMU_STATE_ERROR;
    return fmu_log_error(m->log, m->log_env, fn, why);
}

static void fmu_debug(fmu_inst_t *m, const char *fmt, ...) FMU_PRINTF(2, 3);
static void fmu_debug(fmu_inst_t *m, const char *fmt, ...)
{
    if (m->log_config) {
        va_list ap;
        va_start(ap, fmt);
        fmu_vlog(m->log, m->log_env, false, fmu_cat_config, fmt, ap);
        va_end(ap);
    }
}

static fmu_status_t fmu_log_errorf(fmu_log_fn log, void *env, const char *fmt, ...)
    FMU_PRINTF(3, 4);
static fmu_status_t fmu_log_errorf(fmu_log_fn log, void *env, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fmu_vlog(log, env, true, fmu_cat_error, fmt, ap);
    va_end(ap);
    return FMU_ERROR;
}

fmu_status_t fmu_log_error(fmu_log_fn log, void *env, const char *fn, const char *why)
{
    return fmu_log_errorf(log, env, "%s: %s", fn, why);
}

fmu_status_t fmu_check_token(const char *fn, const char *token, fmu_log_fn log, void *env)
{
    char mine[FMU_TOKEN_LEN];
    fmu_status_t st = FMU_OK;
    fmu_token(mine);
    if (token == NULL) {
        st = fmu_log_errorf(log, env, "%s: no instantiation token (guid); expected %s", fn,
                            mine);
    } else if (strcmp(token, mine) != 0) {
        st = fmu_log_errorf(log, env,
                            "%s: instantiation token (guid) %.64s does not match this binary's "
                            "%s: modelDescription.xml and the binary are from different builds",
                            fn, token, mine);
    } else {
        /* match */
    }
    return st;
}

#if defined(FMU_NO_RESOURCE_CHECK)
/* A target without a file system (fmu/README.md): the instantiation token alone. */
fmu_status_t fmu_check_resources(const char *fn, const char *location, bool uri,
                                 fmu_log_fn log, void *env)
{
    (void)fn;
    (void)location;
    (void)uri;
    (void)log;
    (void)env;
    return FMU_OK;
}
#else
static int fmu_hex(char ch)
{
    int v = -1;
    if ((ch >= '0') && (ch <= '9')) {
        v = ch - '0';
    } else if ((ch >= 'a') && (ch <= 'f')) {
        v = ch - 'a' + 10;
    } else if ((ch >= 'A') && (ch <= 'F')) {
        v = ch - 'A' + 10;
    } else {
        /* not a hex digit */
    }
    return v;
}

#define FMU_PATH_MAX 4096U

/* location (URI or path) -> a path to the token file; false if it cannot be read. */
static bool fmu_resource_path(const char *location, bool uri, char path[FMU_PATH_MAX])
{
    const char *p = location;
    size_t n = 0U;
    bool ok = true;
    if (uri) {
        if (strncmp(p, "file://", 7U) == 0) {
            p += 7;                    /* file:///dir or file://localhost/dir */
            if (strncmp(p, "localhost/", 10U) == 0) {
                p += 9;
            }
        } else if (strncmp(p, "file:", 5U) == 0) {
            p += 5;                    /* file:/dir */
        } else {
            ok = false;
        }
    }
    while (ok && (*p != '\0') && (n < (FMU_PATH_MAX - 1U))) {
        if (uri && (*p == '%')) {
            const int hi = fmu_hex(p[1]);
            const int lo = (hi >= 0) ? fmu_hex(p[2]) : -1;
            if ((hi < 0) || (lo < 0)) {
                ok = false;
            } else {
                path[n] = (char)((hi * 16) + lo);
                p += 3;
            }
        } else {
            path[n] = *p;
            p++;
        }
        n++;
    }
    if (ok && (n > 0U) && (path[n - 1U] != '/')) {
        path[n] = '/';
        n++;
    }
    ok = ok && ((n + sizeof FMU_RESOURCE_FILE) <= FMU_PATH_MAX);
    if (ok) {
        memcpy(&path[n], FMU_RESOURCE_FILE, sizeof FMU_RESOURCE_FILE);
    }
    return ok;
}

fmu_status_t fmu_check_resources(const char *fn, const char *location, bool uri,
                                 fmu_log_fn log, void *env)
{
    char path[FMU_PATH_MAX];
    char mine[FMU_TOKEN_LEN];
    char found[FMU_TOKEN_LEN + 2U];
    fmu_status_t st = FMU_OK;
    FILE *f = NULL;
    fmu_token(mine);
    if (location == NULL) {
        st = fmu_log_errorf(log, env, "%s: no resource location: this FMU needs its "
                                      "resources folder (resources/%s)", fn, FMU_RESOURCE_FILE);
    } else if (!fmu_resource_path(location, uri, path)) {
        st = fmu_log_errorf(log, env, "%s: resource location \"%.200s\" is not a %s", fn,
                            location, uri ? "file URI (file:///dir/)" : "path");
    } else if ((f = fopen(path, "r")) == NULL) {
        st = fmu_log_errorf(log, env, "%s: missing resource %.300s: the FMU was unpacked "
                                      "incompletely or the resource location is wrong", fn, path);
    } else {
        size_t n = fread(found, 1U, sizeof found - 1U, f);
        found[n] = '\0';
        while ((n > 0U) && ((found[n - 1U] == '\n') || (found[n - 1U] == '\r'))) {
            n--;
            found[n] = '\0';
        }
        (void)fclose(f);
        if (strcmp(found, mine) != 0) {
            st = fmu_log_errorf(log, env, "%s: resource %.300s holds token %.40s, this binary "
                                          "is %s: resources and binary are from different builds",
                                fn, path, found, mine);
        }
    }
    return st;
}

#endif /* FMU_NO_RESOURCE_CHECK */

/* Refuse the call unless the instance is in one of the states of mask
 * (bit FMU_STATE_x); the message says what the call needs. */
static fmu_status_t fmu_need_state(fmu_inst_t *m, const char *fn, uint32_t mask,
                                   const char *needs)
{
    fmu_status_t st = FMU_OK;
    if ((mask & (1UL << (uint32_t)m->state)) == 0U) {
        if (m->state == FMU_STATE_ERROR) {
            st = fmu_fail(m, fn, "the instance is in the error state after a refused call "
                                 "(logged before); only reset and free are accepted now");
        } else {
            st = fmu_fail(m, fn, "not allowed in %s (%s)", fmu_state_names[m->state], needs);
        }
    }
    return st;
}

#define FMU_IN(s) (1UL << (uint32_t)(s))

/* The one place that reads and writes cs_config_t's fields by name: a field the firmware
 * adds later keeps its config_defaults value (the FMU has no variable for it) and passes
 * through every copy untouched. */
static int64_t fmu_cfg_read(const cs_config_t *c, fmu_cfg_field_t field)
{
    int64_t value = 0;
    switch (field) {
    case FMU_CFG_MODE:       value = (int64_t)c->mode; break;
    case FMU_CFG_BSKY:       value = (int64_t)c->bsky_nspm; break;
    case FMU_CFG_VO:         value = (int64_t)c->vo_mmps; break;
    case FMU_CFG_ON_CURRENT: value = (int64_t)c->on_current_ma; break;
    case FMU_CFG_FALLBACK:   value = (int64_t)c->fallback_ma; break;
    case FMU_CFG_KF:         value = (int64_t)c->k_f_n_per_a; break;
    default: break;
    }
    return value;
}

/* value is in the variable's [min, max] (fmu_set checks), so each cast is exact. */
static void fmu_cfg_write(cs_config_t *c, fmu_cfg_field_t field, int64_t value)
{
    switch (field) {
    case FMU_CFG_MODE:       c->mode = (cs_mode_t)value; break;
    case FMU_CFG_BSKY:       c->bsky_nspm = (uint32_t)value; break;
    case FMU_CFG_VO:         c->vo_mmps = (uint16_t)value; break;
    case FMU_CFG_ON_CURRENT: c->on_current_ma = (uint16_t)value; break;
    case FMU_CFG_FALLBACK:   c->fallback_ma = (uint16_t)value; break;
    case FMU_CFG_KF:         c->k_f_n_per_a = (uint16_t)value; break;
    default: break;
    }
}

int64_t fmu_var_start(const fmu_var_t *v)
{
    int64_t start = v->start;
    if (v->source == FMU_SRC_CONFIG) {
        cs_config_t defaults;
        config_defaults(&defaults);
        start = fmu_cfg_read(&defaults, (fmu_cfg_field_t)v->index);
    }
    return start;
}

static void fmu_start_values(fmu_inst_t *m)
{
    uint32_t ch;
    for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {   /* the table's first rows, HAL_CH_x order */
        m->counts[ch] = (uint16_t)fmu_vars[ch].start;
    }
    config_defaults(&m->config);
    m->config_pending = true;
}

void fmu_init(fmu_inst_t *m, fmu_log_fn log, void *env, bool logging_on)
{
    if (m != NULL) {
        m->log = log;
        m->log_env = env;
        m->log_config = logging_on;
        rt_ecu_init(&m->rt);
        fmu_start_values(m);
        m->state = FMU_STATE_INSTANTIATED;
        m->start_time_s = 0.0;
        m->steps = 0U;
    }
}

fmu_status_t fmu_set_debug_logging(fmu_inst_t *m, const char *fn, bool on, size_t n,
                                   const char *const categories[])
{
    fmu_status_t st = FMU_OK;
    size_t i;
    bool config = (n == 0U) ? on : m->log_config;   /* no categories: all of them */
    for (i = 0U; (i < n) && (st == FMU_OK); i++) {
        const char *c = (categories != NULL) ? categories[i] : NULL;
        if ((c != NULL) && (strcmp(c, fmu_cat_config) == 0)) {
            config = on;
        } else if ((c != NULL) && (strcmp(c, fmu_cat_error) == 0)) {
            /* refused calls are always logged */
        } else {
            st = fmu_fail(m, fn, "unknown log category \"%.64s\" (this FMU has %s and %s)",
                          (c != NULL) ? c : "(null)", fmu_cat_error, fmu_cat_config);
        }
    }
    if (st == FMU_OK) {
        m->log_config = config;
    }
    return st;
}

fmu_status_t fmu_setup_experiment(fmu_inst_t *m, const char *fn, double start_time_s)
{
    fmu_status_t st = fmu_need_state(m, fn, FMU_IN(FMU_STATE_INSTANTIATED),
                                     "only before initialization");
    if (st == FMU_OK) {
        if ((start_time_s - start_time_s) != 0.0) {   /* NaN or an infinity */
            st = fmu_fail(m, fn, "start time %g s is not a finite number", start_time_s);
        } else {
            m->start_time_s = start_time_s;
        }
    }
    return st;
}

fmu_status_t fmu_enter_init(fmu_inst_t *m, const char *fn)
{
    fmu_status_t st = fmu_need_state(m, fn, FMU_IN(FMU_STATE_INSTANTIATED),
                                     "once, after instantiate or reset");
    if (st == FMU_OK) {
        m->state = FMU_STATE_INIT;
    }
    return st;
}

/* Hand the parameters as set to the firmware (from its next control step). */
static fmu_status_t fmu_apply_config(fmu_inst_t *m, const char *fn)
{
    fmu_status_t st = FMU_OK;
    if (m->config_pending) {
        cs_status_t cs = rt_ecu_configure(&m->rt, &m->config);
        if (cs != CS_OK) {
            st = fmu_fail(m, fn, "the firmware refused the configuration (cs_status_t %d)",
                          (int)cs);
        } else {
            m->config_pending = false;
            uint32_t vr;
            char text[FMU_MSG_MAX];
            size_t used = 0U;
            text[0] = '\0';
            for (vr = 0U; (vr < FMU_NUM_VARS) && (used < sizeof text); vr++) {
                const fmu_var_t *v = &fmu_vars[vr];
                if (v->source == FMU_SRC_CONFIG) {
                    int n = snprintf(&text[used], sizeof text - used, " %s=%lld", v->name,
                                     (long long)fmu_cfg_read(&m->config,
                                                             (fmu_cfg_field_t)v->index));
                    used += (n > 0) ? (size_t)n : 0U;
                }
            }
            fmu_debug(m, "%s: configuration from step %llu:%s", fn,
                      (unsigned long long)m->steps, text);
        }
    }
    return st;
}

fmu_status_t fmu_exit_init(fmu_inst_t *m, const char *fn)
{
    fmu_status_t st = fmu_need_state(m, fn, FMU_IN(FMU_STATE_INIT),
                                     "only in initialization mode");
    if (st == FMU_OK) {
        st = fmu_apply_config(m, fn);
    }
    if (st == FMU_OK) {
        m->state = FMU_STATE_STEP;
    }
    return st;
}

static double fmu_abs(double x)
{
    return (x < 0.0) ? -x : x;
}

fmu_status_t fmu_do_step(fmu_inst_t *m, const char *fn, double t_s, double h_s)
{
    fmu_status_t st = fmu_need_state(m, fn, FMU_IN(FMU_STATE_STEP),
                                     "only after initialization, before terminate");
    if (st == FMU_OK) {
        const double expected_s = fmu_time_s(m);
        if (!(h_s > 0.0)) {
            st = fmu_fail(m, fn, "communication step %.9g s is negative, zero or not a "
                                 "number; this FMU takes one 1 kHz tick of the firmware, "
                                 "exactly 0.001 s, per step", h_s);
        } else if (fmu_abs(h_s - FMU_STEP_S) > FMU_STEP_TOL_S) {
            st = fmu_fail(m, fn, "communication step %.9g s; this FMU takes one 1 kHz tick "
                                 "of the firmware, exactly 0.001 s, per step (it cannot "
                                 "handle a variable communication step size)", h_s);
        } else if (!(fmu_abs(t_s - expected_s) <= FMU_TIME_TOL_S)) {
            st = fmu_fail(m, fn, "communication point %.9f s, but the last step ended at "
                                 "%.9f s (step %llu): a step was skipped or repeated",
                          t_s, expected_s, (unsigned long long)m->steps);
        } else {
            st = fmu_apply_config(m, fn);
        }
    }
    if (st == FMU_OK) {
        (void)rt_ecu_step(&m->rt, m->counts);
        m->steps++;
    }
    return st;
}

fmu_status_t fmu_terminate(fmu_inst_t *m, const char *fn)
{
    fmu_status_t st = fmu_need_state(m, fn, FMU_IN(FMU_STATE_STEP),
                                     "only after initialization");
    if (st == FMU_OK) {
        m->state = FMU_STATE_TERMINATED;
    }
    return st;
}

fmu_status_t fmu_reset(fmu_inst_t *m, const char *fn)
{
    (void)fn;
    fmu_init(m, m->log, m->log_env, m->log_config);
    return FMU_OK;
}

double fmu_time_s(const fmu_inst_t *m)
{
    return m->start_time_s + ((double)m->steps * FMU_STEP_S);
}

fmu_status_t fmu_refuse(fmu_inst_t *m, const char *fn, const char *why)
{
    return fmu_fail(m, fn, "%s", why);
}

static const char *const fmu_type_names[] = {
    "Boolean", "UInt8", "UInt16", "UInt32", "Int8", "Int16", "Int32", "Enumeration Mode"
};

/* The variable vr if fn may access it with these types, else refuse the call. */
static const fmu_var_t *fmu_lookup(fmu_inst_t *m, const char *fn, uint32_t vr,
                                   uint32_t types)
{
    const fmu_var_t *v = fmu_var(vr);
    if (v == NULL) {
        (void)fmu_fail(m, fn, "value reference %lu does not exist (0..%lu)",
                       (unsigned long)vr, (unsigned long)(FMU_NUM_VARS - 1U));
    } else if ((types & FMU_TYPE_BIT(v->type)) == 0U) {
        (void)fmu_fail(m, fn, "value reference %lu is %s, of type %s: use that type's "
                              "function", (unsigned long)vr, v->name, fmu_type_names[v->type]);
        v = NULL;
    } else {
        /* found */
    }
    return v;
}

static int64_t fmu_read_diag(const hal_diag_t *d, const fmu_var_t *v)
{
    const unsigned char *p = (const unsigned char *)d + v->index;
    int64_t value = 0;
    switch (v->type) {
    case FMU_T_BOOL: { bool x; memcpy(&x, p, sizeof x); value = x ? 1 : 0; break; }
    case FMU_T_U8:   { uint8_t x; memcpy(&x, p, sizeof x); value = (int64_t)x; break; }
    case FMU_T_U16:  { uint16_t x; memcpy(&x, p, sizeof x); value = (int64_t)x; break; }
    case FMU_T_U32:  { uint32_t x; memcpy(&x, p, sizeof x); value = (int64_t)x; break; }
    case FMU_T_I8:   { int8_t x; memcpy(&x, p, sizeof x); value = (int64_t)x; break; }
    case FMU_T_I16:  { int16_t x; memcpy(&x, p, sizeof x); value = (int64_t)x; break; }
    case FMU_T_I32:  { int32_t x; memcpy(&x, p, sizeof x); value = (int64_t)x; break; }
    default: break;
    }
    return value;
}

fmu_status_t fmu_get(fmu_inst_t *m, const char *fn, uint32_t vr, uint32_t types,
                     int64_t *value)
{
    fmu_status_t st = fmu_need_state(m, fn,
                                     FMU_IN(FMU_STATE_INIT) | FMU_IN(FMU_STATE_STEP) |
                                     FMU_IN(FMU_STATE_TERMINATED) | FMU_IN(FMU_STATE_ERROR),
                                     "from initialization mode on");
    const fmu_var_t *v = NULL;
    if (st == FMU_OK) {
        v = fmu_lookup(m, fn, vr, types);
        st = (v != NULL) ? FMU_OK : FMU_ERROR;
    }
    if (st == FMU_OK) {
        switch (v->source) {
        case FMU_SRC_ADC:    *value = (int64_t)m->counts[v->index]; break;
        case FMU_SRC_CONFIG: *value = fmu_cfg_read(&m->config, (fmu_cfg_field_t)v->index);
                             break;
        case FMU_SRC_DRIVER: *value = (int64_t)m->rt.current_ma[v->index]; break;
        default:             *value = fmu_read_diag(&m->rt.diag, v); break;
        }
    }
    return st;
}

fmu_status_t fmu_set(fmu_inst_t *m, const char *fn, uint32_t vr, uint32_t types,
                     int64_t value)
{
    fmu_status_t st = fmu_need_state(m, fn,
                                     FMU_IN(FMU_STATE_INSTANTIATED) | FMU_IN(FMU_STATE_INIT) |
                                     FMU_IN(FMU_STATE_STEP),
                                     "only before terminate");
    const fmu_var_t *v = NULL;
    if (st == FMU_OK) {
        v = fmu_lookup(m, fn, vr, types);
        st = (v != NULL) ? FMU_OK : FMU_ERROR;
    }
    if ((st == FMU_OK) && (v->causality == FMU_CAUSALITY_OUTPUT)) {
        st = fmu_fail(m, fn, "%s is an output; it cannot be set", v->name);
    }
    if ((st == FMU_OK) && ((value < v->min) || (value > v->max))) {
        st = fmu_fail(m, fn, "%s = %lld is outside [%lld, %lld]%s%s; the value is not taken",
                      v->name, (long long)value, (long long)v->min, (long long)v->max,
                      (v->unit[0] != '\0') ? " " : "", v->unit);
    }
    if ((st == FMU_OK) && (v->source == FMU_SRC_ADC)) {
        m->counts[v->index] = (uint16_t)value;
    } else if (st == FMU_OK) {
        /* A parameter: the firmware's own validation decides, on the whole set. */
        cs_config_t next = m->config;
        cs_status_t cs;
        fmu_cfg_write(&next, (fmu_cfg_field_t)v->index, value);
        cs = config_validate(&next);
        if (cs != CS_OK) {
            st = fmu_fail(m, fn, "%s = %lld: the firmware's config_validate refuses it "
                                 "(cs_status_t %d); the value is not taken",
                          v->name, (long long)value, (int)cs);
        } else {
            m->config = next;          /* ecu_configure takes it from the next step */
            m->config_pending = true;
        }
    } else {
        /* refused above */
    }
    return st;
}
