/* SPDX-License-Identifier: Apache-2.0 */
/* fmu_model.h — the controller FMU's model, independent of the FMI version: the table of
 * its variables, one instance (rt_ecu_t, the inputs and parameters as set, the FMI state
 * machine) and the check of every call, with the message that says why a call is refused.
 * fmi2_api.c and fmi3_api.c map the FMI functions onto this; fmu_describe.c writes both
 * model descriptions from the same table, so the XML and the binary cannot disagree.
 *
 * Variables (value reference = index in the table, fmu/README.md lists them):
 *   inputs      the six ADC words, index HAL_CH_x, counts 0..65535, start 32768 (0 V)
 *   parameters  cs_config_t's fields (tunable: a change applies from the next step),
 *               ranges and start values from config.h / cs_types.h
 *   outputs     the two current-driver setpoints, then every scalar of hal_diag_t in the
 *               order of the struct (fmu_diag_fields.h, generated from hal.h at build time)
 * Time: one doStep is one 1 kHz tick (rt_ecu_step); the step must be FMU_STEP_S, and each
 * communication point the end of the previous step (within FMU_TIME_TOL_S).
 * Errors: a refused call logs why (category logStatusError, always sent), returns
 * FMU_ERROR and leaves the instance in the error state, where only get, reset and free are
 * accepted (the status fmiError of both standards: the simulation cannot go on with this
 * instance until it is reset).
 */
#ifndef FMU_MODEL_H
#define FMU_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "rt_ecu.h"

#define FMU_MODEL_IDENTIFIER  "cabsusp_ecu"
#define FMU_STEP_S            0.001    /* the firmware's 1 kHz tick                      */
#define FMU_STEP_TOL_S        1e-9     /* a master's computed step (t1 - t0) is exact to
                                          ~1e-16 s; anything further off is another step */
#define FMU_TIME_TOL_S        1e-6     /* a skipped or repeated step is 1 ms off          */
#define FMU_TOKEN_LEN         39U      /* "{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}" + NUL   */

/* Value types; each FMI version maps them onto its own (fmu/README.md). */
typedef enum {
    FMU_T_BOOL = 0,
    FMU_T_U8,
    FMU_T_U16,
    FMU_T_U32,
    FMU_T_I8,
    FMU_T_I16,
    FMU_T_I32,
    FMU_T_MODE          /* cs_mode_t, an enumeration (type "Mode")   */
} fmu_type_t;
#define FMU_TYPE_BIT(t)  (1UL << (uint32_t)(t))

/* The C types of hal.h's fields (fmu_diag_fields.h names them). */
#define FMU_CTYPE_bool      FMU_T_BOOL
#define FMU_CTYPE_uint8_t   FMU_T_U8
#define FMU_CTYPE_uint16_t  FMU_T_U16
#define FMU_CTYPE_uint32_t  FMU_T_U32
#define FMU_CTYPE_int8_t    FMU_T_I8
#define FMU_CTYPE_int16_t   FMU_T_I16
#define FMU_CTYPE_int32_t   FMU_T_I32

typedef enum {
    FMU_CAUSALITY_INPUT = 0,
    FMU_CAUSALITY_PARAMETER,     /* tunable */
    FMU_CAUSALITY_OUTPUT
} fmu_causality_t;

/* Where a variable's value lives. */
typedef enum {
    FMU_SRC_ADC = 0,     /* index: HAL_CH_x                         */
    FMU_SRC_CONFIG,      /* index: fmu_cfg_field_t                  */
    FMU_SRC_DRIVER,      /* index: side                             */
    FMU_SRC_DIAG         /* index: byte offset in hal_diag_t        */
} fmu_source_t;

typedef enum {
    FMU_CFG_MODE = 0,
    FMU_CFG_BSKY,
    FMU_CFG_VO,
    FMU_CFG_ON_CURRENT,
    FMU_CFG_FALLBACK,
    FMU_CFG_KF
} fmu_cfg_field_t;

typedef struct {
    const char *name;
    const char *description;
    fmu_type_t type;
    fmu_causality_t causality;
    fmu_source_t source;
    uint32_t index;
    int64_t min;           /* inputs and parameters: accepted range                 */
    int64_t max;
    int64_t start;         /* inputs only; fmu_var_start() for every variable       */
    const char *unit;      /* for messages and descriptions; "" if none */
} fmu_var_t;

/* The cs_mode_t names, index = value (the enumeration "Mode"). */
extern const char *const fmu_mode_names[CS_NUM_MODES];

/* Number of variables; the variable of value reference vr, NULL if vr >= fmu_var_count(). */
uint32_t fmu_var_count(void);
const fmu_var_t *fmu_var(uint32_t vr);

/* Start value: inputs from the table, parameters from the firmware's config_defaults (so a
 * changed default moves the model description with it), outputs 0. */
int64_t fmu_var_start(const fmu_var_t *v);

/* The instantiation token (FMI 2 guid): a hash of the variable table, so a model
 * description and a binary of another interface never pair up. */
void fmu_token(char token[FMU_TOKEN_LEN]);

typedef enum { FMU_OK = 0, FMU_ERROR = 1 } fmu_status_t;

/* Log sink of the FMI layer: error = a refused call (category logStatusError). */
typedef void (*fmu_log_fn)(void *env, bool error, const char *category, const char *message);

typedef enum {
    FMU_STATE_INSTANTIATED = 0,
    FMU_STATE_INIT,            /* initialization mode */
    FMU_STATE_STEP,            /* step mode (FMI 2: stepComplete) */
    FMU_STATE_TERMINATED,
    FMU_STATE_ERROR
} fmu_state_t;

typedef struct {
    rt_ecu_t rt;                            /* the controller                         */
    uint16_t counts[HAL_ADC_CHANNELS];      /* inputs as set                          */
    cs_config_t config;                     /* parameters as set (each one validated) */
    bool config_pending;                    /* set since last applied to the firmware */
    fmu_state_t state;
    double start_time_s;                    /* communication point of step 0          */
    uint64_t steps;                         /* steps done since initialization        */
    fmu_log_fn log;                         /* NULL: no messages                      */
    void *log_env;
    bool log_config;                        /* debug category logConfig on            */
} fmu_inst_t;

/* Check a token from the importer; on a mismatch log why (through log, env) and return
 * FMU_ERROR. fn names the FMI function in the message. */
fmu_status_t fmu_check_token(const char *fn, const char *token, fmu_log_fn log, void *env);

/* The resource the FMU ships (resources/FMU_RESOURCE_FILE): the instantiation token, so
 * an FMU unpacked incompletely or from another build is refused at instantiation. */
#define FMU_RESOURCE_FILE "cabsusp_ecu_token.txt"

/* Check the resources folder given by the importer: location is a file URI (FMI 2:
 * file:///dir/ or file:/dir/, %XX escapes) when uri, else a path (FMI 3); it must hold
 * FMU_RESOURCE_FILE with this binary's token. NULL, an unreadable or mismatching file:
 * log why, FMU_ERROR. Compiled with FMU_NO_RESOURCE_CHECK (a target without a file
 * system): always FMU_OK, the instantiation token is then the only check. */
fmu_status_t fmu_check_resources(const char *fn, const char *location, bool uri,
                                 fmu_log_fn log, void *env);

/* Log a refused call that has no instance yet (instantiate); FMU_ERROR. */
fmu_status_t fmu_log_error(fmu_log_fn log, void *env, const char *fn, const char *why);

/* A fresh instance: controller initialised, inputs and parameters at their start values,
 * state instantiated, the debug category logConfig on when logging_on. */
void fmu_init(fmu_inst_t *m, fmu_log_fn log, void *env, bool logging_on);

/* SetDebugLogging: categories (n of them; n == 0: all) on or off; an unknown one is an
 * error. Refused calls (logStatusError) are logged whatever the setting. */
fmu_status_t fmu_set_debug_logging(fmu_inst_t *m, const char *fn, bool on, size_t n,
                                   const char *const categories[]);

/* The FMI life cycle (each logs and refuses a call in a state that does not allow it). */
fmu_status_t fmu_setup_experiment(fmu_inst_t *m, const char *fn, double start_time_s);
fmu_status_t fmu_enter_init(fmu_inst_t *m, const char *fn);
fmu_status_t fmu_exit_init(fmu_inst_t *m, const char *fn);
fmu_status_t fmu_do_step(fmu_inst_t *m, const char *fn, double t_s, double h_s);
fmu_status_t fmu_terminate(fmu_inst_t *m, const char *fn);
fmu_status_t fmu_reset(fmu_inst_t *m, const char *fn);

/* The end of the last step done (the start time before the first), s. */
double fmu_time_s(const fmu_inst_t *m);

/* Get / set one variable; types: the FMU_TYPE_BIT set the FMI function may access (a
 * variable of another type is refused). Set checks causality, state and range; a value
 * out of range is refused, never clamped. */
fmu_status_t fmu_get(fmu_inst_t *m, const char *fn, uint32_t vr, uint32_t types,
                     int64_t *value);
fmu_status_t fmu_set(fmu_inst_t *m, const char *fn, uint32_t vr, uint32_t types,
                     int64_t value);

/* Refuse a call the FMU does not support (a function of another interface type, a type
 * it has no variable of): log why, enter the error state, FMU_ERROR. */
fmu_status_t fmu_refuse(fmu_inst_t *m, const char *fn, const char *why);

#endif /* FMU_MODEL_H */
