/* SPDX-License-Identifier: Apache-2.0 */
/* ecu-cycles — Cortex-M4 instructions per ECU step, counted under qemu (mps2-an386).
 *
 *   QEMU_M4_ICOUNT=1 tools/qemu-m4-run ecu-cycles.elf < tests/vectors/adc_road.csv
 *
 * Reads the ADC rows of stdin (cabsusp-ctl's --input adc format, one row per 1 kHz
 * sample), then runs the whole ECU task (default configuration: HSAC, both sides) over
 * them twice through the scripted HAL port: once reading SysTick around every
 * ecu_sample_step() and ecu_control_step() call, once around every ecu_tick() (the
 * SysTick handler's work). The tick figures are thus measured, not summed, and their mean
 * must agree with the two steps' (tests/gates/ecu_cycles_test.sh).
 * Under `-icount shift=0` one instruction is 1 ns of virtual time and SysTick counts the
 * 25 MHz processor clock, so one count is 40 instructions (docs/design.md §9): each per-step
 * figure is known to one count, the mean over all steps far better. Two timed loops of
 * known instruction counts must show exactly that; otherwise (no icount: the readings
 * follow the host's clock) the program refuses to report.
 *
 * Output (stdout), instructions per step:
 *   ecu-cycles: resolution_insn=40 samples=10000 control_steps=2000
 *   sample_step median=... worst=... mean=...
 *   control_step median=... worst=... mean=...
 *   tick median=... worst=... mean=...      (one SysTick period: sample + control when due)
 * Exit: 0 ok, 1 no icount (calibration failed), 2 bad input ("line N: ..." on stderr).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cm4_regs.h"
#include "csv_row.h"
#include "ecu.h"
#include "hal_scripted.h"

#define CYC_EXIT_OK       0
#define CYC_EXIT_NO_ICOUNT 1
#define CYC_EXIT_INPUT    2
#define CYC_MAX_SAMPLES   20000U
#define CYC_MAX_CONTROL   (CYC_MAX_SAMPLES / SIGCOND_DECIMATION)
#define CYC_LINE_MAX      256U
#define CYC_SYST_MASK     0x00FFFFFFUL
#define CYC_CAL_LOOPS     10000U    /* two instructions each: 20 000 instructions */
#define CYC_INSN_PER_COUNT 40U      /* 1 ns per instruction, SysTick at 25 MHz (40 ns) */

static const char cyc_adc_header[] = "llv,rlv,vrel_l,vrel_r,acc_l,acc_r";

/* The input, and the SysTick counts per step of the two passes. */
static uint16_t cyc_rows[CYC_MAX_SAMPLES][HAL_ADC_CHANNELS];
static uint32_t cyc_sample_counts[CYC_MAX_SAMPLES];
static uint32_t cyc_control_counts[CYC_MAX_CONTROL];
static uint32_t cyc_tick_counts[CYC_MAX_SAMPLES];
static uint32_t cyc_sort_buf[CYC_MAX_SAMPLES];

static void cyc_systick_start(void)
{
    cm4_reg_write(CM4_SYST_CSR, 0U);
    cm4_reg_write(CM4_SYST_RVR, CM4_SYST_RVR_MAX);
    cm4_reg_write(CM4_SYST_CVR, 0U);
    cm4_reg_write(CM4_SYST_CSR, CM4_SYST_CSR_ENABLE | CM4_SYST_CSR_CLKSOURCE);
}

/* Counts from start to end of the down-counter (one wrap at most: 16.7 M counts). */
static uint32_t cyc_elapsed(uint32_t start, uint32_t end)
{
    return (start - end) & CYC_SYST_MASK;
}

/* SysTick counts of a loop of exactly 2 * loops instructions (subs, bne) plus the
 * fixed cost of the two reads. */
static uint32_t cyc_loop_counts(uint32_t loops)
{
    uint32_t n = loops;
    const uint32_t t0 = cm4_reg_read(CM4_SYST_CVR);
    __asm__ volatile("1: subs %0, %0, #1\n\t"
                     "bne 1b"
                     : "+l"(n)
                     :
                     : "cc");
    return cyc_elapsed(t0, cm4_reg_read(CM4_SYST_CVR));
}

/* True when the difference of two loops 4 * CYC_CAL_LOOPS instructions apart (the fixed
 * cost cancels) reads CYC_INSN_PER_COUNT instructions per count, to two counts of
 * rounding: virtual time is the instruction count. */
static bool cyc_icount_ok(void)
{
    const uint32_t short_counts = cyc_loop_counts(CYC_CAL_LOOPS);
    const uint32_t long_counts = cyc_loop_counts(3U * CYC_CAL_LOOPS);
    const uint32_t want = 4U * CYC_CAL_LOOPS / CYC_INSN_PER_COUNT;
    const uint32_t diff = long_counts - short_counts;
    return (long_counts > short_counts) && (diff + 2U >= want) && (diff <= want + 2U);
}

static int cyc_compare(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a;
    const uint32_t y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* "<name> median=M worst=W mean=A" in instructions from n SysTick counts (n > 0). */
static void cyc_print_stats(const char *name, const uint32_t counts[], uint32_t n)
{
    uint64_t sum = 0U;
    uint32_t worst = 0U;
    uint32_t i;
    for (i = 0U; i < n; i++) {
        sum += counts[i];
        worst = (counts[i] > worst) ? counts[i] : worst;
        cyc_sort_buf[i] = counts[i];
    }
    qsort(cyc_sort_buf, n, sizeof cyc_sort_buf[0], cyc_compare);
    /* Integer mean to 0.1 instruction: newlib's printf of double would pull in soft float. */
    const uint64_t mean_tenths = ((sum * CYC_INSN_PER_COUNT * 10U) + (n / 2U)) / n;
    printf("%s median=%lu worst=%lu mean=%lu.%lu\n", name,
           (unsigned long)(cyc_sort_buf[n / 2U] * CYC_INSN_PER_COUNT),
           (unsigned long)(worst * CYC_INSN_PER_COUNT), (unsigned long)(mean_tenths / 10U),
           (unsigned long)(mean_tenths % 10U));
}

/* Reads the rows of stdin into cyc_rows; returns the exit status, *n_rows the count. */
static int cyc_read(uint32_t *n_rows)
{
    char line[CYC_LINE_MAX];
    unsigned long line_no = 0U;
    int status = CYC_EXIT_OK;

    *n_rows = 0U;
    while ((status == CYC_EXIT_OK) && (fgets(line, (int)sizeof line, stdin) != NULL)) {
        int64_t v[HAL_ADC_CHANNELS];
        csv_row_result_t r;
        line_no++;
        if (line_no == 1U) {
            if (!csv_row_is_header(line, cyc_adc_header)) {
                fprintf(stderr, "line 1: expected header \"%s\"\n", cyc_adc_header);
                status = CYC_EXIT_INPUT;
            }
        } else if ((line[0] == '\n') || (line[0] == '\r')) {
            /* trailing blank lines */
        } else if (*n_rows >= CYC_MAX_SAMPLES) {
            fprintf(stderr, "line %lu: more than %u samples\n", line_no, CYC_MAX_SAMPLES);
            status = CYC_EXIT_INPUT;
        } else {
            r = csv_row_parse(line, HAL_ADC_CHANNELS, 0, 65535, v);
            if (r.status != CSV_ROW_OK) {
                fprintf(stderr, "line %lu: field %lu: not 6 ADC counts 0..65535\n", line_no,
                        (unsigned long)r.field + 1UL);
                status = CYC_EXIT_INPUT;
            } else {
                for (uint32_t ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
                    cyc_rows[*n_rows][ch] = (uint16_t)v[ch];
                }
                (*n_rows)++;
            }
        }
    }
    if ((status == CYC_EXIT_OK) && (*n_rows < SIGCOND_DECIMATION)) {
        fprintf(stderr, "line %lu: %lu samples, need at least %u (one control step)\n",
                line_no, (unsigned long)*n_rows, SIGCOND_DECIMATION);
        status = CYC_EXIT_INPUT;
    }
    return status;
}

/* One pass over the rows from a fresh ECU. split: time the sample and control steps apart
 * (cyc_sample_counts, cyc_control_counts, *n_control); else time ecu_tick()
 * (cyc_tick_counts). */
static void cyc_pass(uint32_t n_rows, bool split, uint32_t *n_control)
{
    static ecu_t ecu;              /* large (the 5 s windows): not on the stack */
    hal_scripted_t scripted;
    hal_port_t port;

    hal_scripted_init(&scripted, &port);
    ecu_init(&ecu, &port);
    *n_control = 0U;
    for (uint32_t k = 0U; k < n_rows; k++) {
        for (uint32_t ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
            scripted.counts[ch] = cyc_rows[k][ch];
        }
        scripted.tick_ms++;
        const uint32_t t0 = cm4_reg_read(CM4_SYST_CVR);
        if (!split) {
            ecu_tick(&ecu);
            cyc_tick_counts[k] = cyc_elapsed(t0, cm4_reg_read(CM4_SYST_CVR));
        } else {
            /* Nothing between the reads but the calls: the stores come after both. */
            const bool control_due = ecu_sample_step(&ecu);
            const uint32_t t1 = cm4_reg_read(CM4_SYST_CVR);
            uint32_t t2 = t1;
            if (control_due) {
                ecu_control_step(&ecu);
                t2 = cm4_reg_read(CM4_SYST_CVR);
            }
            cyc_sample_counts[k] = cyc_elapsed(t0, t1);
            if (control_due && (*n_control < CYC_MAX_CONTROL)) {
                cyc_control_counts[*n_control] = cyc_elapsed(t1, t2);
                (*n_control)++;
            }
        }
    }
}

int main(void)
{
    uint32_t n_rows = 0U;
    uint32_t n_control = 0U;
    uint32_t unused = 0U;
    cyc_systick_start();
    if (!cyc_icount_ok()) {
        fprintf(stderr, "ecu-cycles: SysTick does not count %u instructions per count: run under "
                "qemu -icount shift=0 (QEMU_M4_ICOUNT=1 tools/qemu-m4-run)\n", CYC_INSN_PER_COUNT);
        return CYC_EXIT_NO_ICOUNT;
    }
    const int status = cyc_read(&n_rows);
    if (status != CYC_EXIT_OK) {
        return status;
    }
    cyc_pass(n_rows, true, &n_control);
    cyc_pass(n_rows, false, &unused);
    printf("ecu-cycles: resolution_insn=%u samples=%lu control_steps=%lu\n", CYC_INSN_PER_COUNT,
           (unsigned long)n_rows, (unsigned long)n_control);
    cyc_print_stats("sample_step", cyc_sample_counts, n_rows);
    cyc_print_stats("control_step", cyc_control_counts, n_control);
    cyc_print_stats("tick", cyc_tick_counts, n_rows);
    return CYC_EXIT_OK;
}
