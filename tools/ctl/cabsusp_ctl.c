/* SPDX-License-Identifier: Apache-2.0 */
/* cabsusp-ctl — the golden-vector runner: runs the firmware on a CSV from stdin and
 * prints one CSV row per 200 Hz control step, so anyone can check the controller
 * against a reference. Built for the host and for the Cortex-M4 (qemu, semihosting);
 * both builds must print the same bytes for the same input.
 *
 *   --input law   rows d_L_um,vrel_L_umps,vabs_L_umps,acc_L_umps2,
 *                      d_R_um,vrel_R_umps,vabs_R_umps,acc_R_umps2
 *                 (one per control step; the controller of each side, no sensor chain)
 *   --input adc   rows llv,rlv,vrel_l,vrel_r,acc_l,acc_r in ADC counts (one per 1 kHz
 *                 sample; the whole ECU task through the scripted HAL port)
 * Exit: 0 ok, 1 stdout could not be written ("cabsusp-ctl: stdout: why"), 2 bad usage
 * or bad input ("line N: what" on stderr; rows already printed stay printed).
 */
#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "config.h"
#include "ecu.h"
#include "hal_scripted.h"
#include "hsac.h"
#include "csv_row.h"

#define CTL_EXIT_OK     0
#define CTL_EXIT_FAILED 1
#define CTL_EXIT_USAGE  2
#define CTL_LINE_MAX   256U

static const char ctl_law_header[] =
    "d_L_um,vrel_L_umps,vabs_L_umps,acc_L_umps2,d_R_um,vrel_R_umps,vabs_R_umps,acc_R_umps2";
static const char ctl_adc_header[] = "llv,rlv,vrel_l,vrel_r,acc_l,acc_r";
static const char ctl_out_header[] = "i_L_mA,i_R_mA,bsky_L,bsky_R";
#define CTL_MODE_NAME(value, enumerator, suffix, name) name,
static const char *const ctl_mode_names[CS_NUM_MODES] = { CS_MODE_LIST(CTL_MODE_NAME) };

typedef enum { CTL_INPUT_LAW, CTL_INPUT_ADC } ctl_input_t;

/* The mode names (cs_modes.h) separated by sep, the last two by last_sep. */
static void ctl_put_modes(FILE *f, const char *sep, const char *last_sep)
{
    uint32_t m;
    for (m = 0U; m < CS_NUM_MODES; m++) {
        if (m > 0U) {
            fputs((m + 1U == CS_NUM_MODES) ? last_sep : sep, f);
        }
        fputs(ctl_mode_names[m], f);
    }
}

static void ctl_usage(FILE *f)
{
    fputs("usage: cabsusp-ctl [--input law|adc] [--mode ", f);
    ctl_put_modes(f, "|", "|");
    fputs("] [--bsky NSPM]\n"
          "                   [--vo MMPS] [--on-ma MA] < input.csv > output.csv\n"
          "  --input law  (default) one row per 200 Hz step:\n"
          "               d_L_um,vrel_L_umps,vabs_L_umps,acc_L_umps2,\n"
          "               d_R_um,vrel_R_umps,vabs_R_umps,acc_R_umps2\n"
          "  --input adc  one row per 1 kHz sample, ADC counts 0..65535:\n"
          "               llv,rlv,vrel_l,vrel_r,acc_l,acc_r\n"
          "  --mode       controller (default hsac)\n"
          "  --bsky       nominal skyhook gain, N*s/m (default 50000)\n"
          "  --vo         no-jerk shaping velocity, mm/s (default 100)\n"
          "  --on-ma      current of mode on, mA (default 1000)\n"
          "output: i_L_mA,i_R_mA,bsky_L,bsky_R, one row per control step\n"
          "exit status: 0 ok; 1 stdout could not be written (cabsusp-ctl: stdout: why);\n"
          "2 bad usage (an unknown option, a value out of range, an\n"
          "option given twice) or bad input (line N: field M: what; rows already printed\n"
          "stay printed)\n", f);
}

/* Parse a decimal option value in [min, max]; 0 on success. */
static int ctl_parse_uint(const char *text, unsigned long min, unsigned long max,
                          unsigned long *value)
{
    char *end = NULL;
    unsigned long v;
    int rc = -1;
    if ((text != NULL) && (text[0] >= '0') && (text[0] <= '9')) {
        v = strtoul(text, &end, 10);
        if ((end != NULL) && (*end == '\0') && (v >= min) && (v <= max)) {
            *value = v;
            rc = 0;
        }
    }
    return rc;
}

static int ctl_bad_option(const char *opt, const char *why)
{
    fprintf(stderr, "cabsusp-ctl: %s: %s\n", opt, why);
    ctl_usage(stderr);
    return CTL_EXIT_USAGE;
}

static int ctl_bad_mode(const char *opt)
{
    fprintf(stderr, "cabsusp-ctl: %s: expected ", opt);
    ctl_put_modes(stderr, ", ", " or ");
    fputs("\n", stderr);
    ctl_usage(stderr);
    return CTL_EXIT_USAGE;
}

static int ctl_bad_range(const char *opt, unsigned long min, unsigned long max,
                         const char *unit)
{
    fprintf(stderr, "cabsusp-ctl: %s: expected an integer in [%lu, %lu] %s\n", opt, min, max,
            unit);
    ctl_usage(stderr);
    return CTL_EXIT_USAGE;
}

/* Prints one output row; *out_err gets errno of the first write to stdout that failed (the
 * C library may drop the rows it could not write, so a later fflush cannot say why). */
static void ctl_print_row(int *out_err, uint16_t i_l, uint16_t i_r, uint32_t bsky_l,
                          uint32_t bsky_r)
{
    if ((printf("%u,%u,%lu,%lu\n", (unsigned)i_l, (unsigned)i_r, (unsigned long)bsky_l,
                (unsigned long)bsky_r) < 0) && (*out_err == 0)) {
        *out_err = errno;
    }
}

static const char *ctl_row_error(csv_row_status_t st)
{
    const char *why = "malformed row";
    if (st == CSV_ROW_FIELD_COUNT) {
        why = "wrong number of fields";
    } else if (st == CSV_ROW_NOT_INTEGER) {
        why = "not an integer";
    } else if (st == CSV_ROW_RANGE) {
        why = "out of range";
    } else {
        /* keep the generic text */
    }
    return why;
}

/* Reads rows from stdin and runs them; returns the exit status. */
static int ctl_run(ctl_input_t input, const cs_config_t *cfg)
{
    static ecu_t ecu;              /* large (the 5 s windows): not on the stack */
    static hsac_side_t sides[CS_NUM_SIDES];
    hal_scripted_t scripted;
    hal_port_t port;
    char line[CTL_LINE_MAX];
    unsigned long line_no = 0U;
    unsigned long blank_line_no = 0U;   /* first blank line seen, 0 = none */
    int status = CTL_EXIT_OK;
    int out_err = 0;   /* errno of the first write to stdout that failed, 0 = none */
    const char *header = (input == CTL_INPUT_LAW) ? ctl_law_header : ctl_adc_header;

    hal_scripted_init(&scripted, &port);
    ecu_init(&ecu, &port);
    (void)ecu_configure(&ecu, cfg);
    hsac_init(&sides[CS_SIDE_L]);
    hsac_init(&sides[CS_SIDE_R]);

    puts(ctl_out_header);
    memset(line, 0, sizeof line);
    while ((status == CTL_EXIT_OK) && (fgets(line, (int)sizeof line, stdin) != NULL)) {
        size_t len = strlen(line);
        /* the buffer is cleared before each read: a newline past strlen means a NUL byte */
        const char *nl = memchr(line, '\n', sizeof line - 1U);
        line_no++;
        if ((len == (sizeof line - 1U)) && (line[len - 1U] != '\n')) {
            fprintf(stderr, "line %lu: longer than %u characters\n", line_no,
                    CTL_LINE_MAX - 2U);
            status = CTL_EXIT_USAGE;
        } else if ((nl != NULL) && ((size_t)(nl - line) > len)) {
            fprintf(stderr, "line %lu: NUL byte in the line (a text CSV has none)\n", line_no);
            status = CTL_EXIT_USAGE;
        } else if ((line_no == 1U) && ((unsigned char)line[0] == 0xEFU) &&
                   ((unsigned char)line[1] == 0xBBU) && ((unsigned char)line[2] == 0xBFU)) {
            fprintf(stderr, "line 1: a UTF-8 byte-order mark before the header: save the file "
                            "without it\n");
            status = CTL_EXIT_USAGE;
        } else if (line_no == 1U) {
            if (!csv_row_is_header(line, header)) {
                fprintf(stderr, "line 1: expected header \"%s\"\n", header);
                status = CTL_EXIT_USAGE;
            }
        } else if ((line[0] == '\n') || ((line[0] == '\r') && (line[1] == '\n'))) {
            /* Blank lines are allowed at the end of the file only: one in the middle would
             * shift every later row against its control step. */
            if (blank_line_no == 0U) {
                blank_line_no = line_no;
            }
        } else if (blank_line_no != 0U) {
            fprintf(stderr, "line %lu: empty row\n", blank_line_no);
            status = CTL_EXIT_USAGE;
        } else {
            int64_t v[8];
            csv_row_result_t r;
            if (input == CTL_INPUT_LAW) {
                r = csv_row_parse(line, 8U, INT32_MIN, INT32_MAX, v);
            } else {
                r = csv_row_parse(line, 6U, 0, 65535, v);
            }
            if (r.status != CSV_ROW_OK) {
                fprintf(stderr, "line %lu: field %lu: %s\n", line_no,
                        (unsigned long)r.field + 1UL, ctl_row_error(r.status));
                status = CTL_EXIT_USAGE;
            } else if (input == CTL_INPUT_LAW) {
                hsac_out_t out_l;
                hsac_out_t out_r;
                hsac_step(&sides[CS_SIDE_L], cfg, (int32_t)v[0], (int32_t)v[1], (int32_t)v[2],
                          (int32_t)v[3], &out_l);
                hsac_step(&sides[CS_SIDE_R], cfg, (int32_t)v[4], (int32_t)v[5], (int32_t)v[6],
                          (int32_t)v[7], &out_r);
                ctl_print_row(&out_err, out_l.current_ma, out_r.current_ma, out_l.bsky_nspm,
                              out_r.bsky_nspm);
            } else {
                uint32_t ch;
                for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
                    scripted.counts[ch] = (uint16_t)v[ch];
                }
                scripted.tick_ms++;
                if (ecu_sample_step(&ecu)) {
                    ecu_control_step(&ecu);
                    ctl_print_row(&out_err, scripted.current_ma[CS_SIDE_L],
                                  scripted.current_ma[CS_SIDE_R],
                                  scripted.diag.bsky_nspm[CS_SIDE_L],
                                  scripted.diag.bsky_nspm[CS_SIDE_R]);
                }
            }
        }
        memset(line, 0, sizeof line);
    }
    if ((status == CTL_EXIT_OK) && (line_no == 0U)) {
        fprintf(stderr, "line 1: empty input, expected header \"%s\"\n", header);
        status = CTL_EXIT_USAGE;
    }
    /* The rows are the product: a stdout that could not take them all fails the run. */
    errno = 0;
    if (fflush(stdout) != 0) {
        out_err = errno;
    }
    if ((out_err != 0) || (ferror(stdout) != 0)) {
        fprintf(stderr, "cabsusp-ctl: stdout: %s\n",
                (out_err != 0) ? strerror(out_err) : "write error");
        if (status == CTL_EXIT_OK) {
            status = CTL_EXIT_FAILED;
        }
    }
    return status;
}

int main(int argc, char **argv)
{
    cs_config_t cfg;
    ctl_input_t input = CTL_INPUT_LAW;
    int status = CTL_EXIT_OK;
    int i;

    static const char *const ctl_options[] = { "--input", "--mode", "--bsky", "--vo", "--on-ma" };
    unsigned seen = 0U;   /* bit k: ctl_options[k] given */

    config_defaults(&cfg);
    for (i = 1; (i < argc) && (status == CTL_EXIT_OK); i++) {
        const char *opt = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        unsigned long n = 0U;
        unsigned k;
        bool twice = false;
        for (k = 0U; k < sizeof ctl_options / sizeof ctl_options[0]; k++) {
            if (strcmp(opt, ctl_options[k]) == 0) {
                break;
            }
        }
        if (k < sizeof ctl_options / sizeof ctl_options[0]) {
            twice = (seen & (1U << k)) != 0U;   /* a second value would silently win */
            seen |= 1U << k;
        }
        if ((strcmp(opt, "--help") == 0) || (strcmp(opt, "-h") == 0)) {
            ctl_usage(stdout);
            return CTL_EXIT_OK;
        } else if (twice) {
            status = ctl_bad_option(opt, "given twice");
        } else if (val == NULL) {
            status = ctl_bad_option(opt, "unknown option or missing value");
        } else if (strcmp(opt, "--input") == 0) {
            if (strcmp(val, "law") == 0) {
                input = CTL_INPUT_LAW;
            } else if (strcmp(val, "adc") == 0) {
                input = CTL_INPUT_ADC;
            } else {
                status = ctl_bad_option(opt, "expected law or adc");
            }
            i++;
        } else if (strcmp(opt, "--mode") == 0) {
            uint32_t m = 0U;
            while ((m < CS_NUM_MODES) && (strcmp(val, ctl_mode_names[m]) != 0)) {
                m++;
            }
            if (m < CS_NUM_MODES) {
                cfg.mode = (cs_mode_t)m;
            } else {
                status = ctl_bad_mode(opt);
            }
            i++;
        } else if (strcmp(opt, "--bsky") == 0) {
            if (ctl_parse_uint(val, CFG_BSKY_MIN_NSPM, CFG_BSKY_MAX_NSPM, &n) != 0) {
                status = ctl_bad_range(opt, CFG_BSKY_MIN_NSPM, CFG_BSKY_MAX_NSPM, "N*s/m");
            } else {
                cfg.bsky_nspm = (uint32_t)n;
            }
            i++;
        } else if (strcmp(opt, "--vo") == 0) {
            if (ctl_parse_uint(val, CFG_VO_MIN_MMPS, CFG_VO_MAX_MMPS, &n) != 0) {
                status = ctl_bad_range(opt, CFG_VO_MIN_MMPS, CFG_VO_MAX_MMPS, "mm/s");
            } else {
                cfg.vo_mmps = (uint16_t)n;
            }
            i++;
        } else if (strcmp(opt, "--on-ma") == 0) {
            if (ctl_parse_uint(val, 0U, CS_I_MAX_MA, &n) != 0) {
                status = ctl_bad_range(opt, 0U, CS_I_MAX_MA, "mA");
            } else {
                cfg.on_current_ma = (uint16_t)n;
            }
            i++;
        } else {
            status = ctl_bad_option(opt, "unknown option");
        }
    }
    if ((status == CTL_EXIT_OK) && (config_validate(&cfg) != CS_OK)) {
        status = ctl_bad_option("configuration", "refused by config_validate");
    }
    if (status == CTL_EXIT_OK) {
        status = ctl_run(input, &cfg);
    }
    return status;
}
