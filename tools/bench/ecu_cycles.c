/* ecu-cycles — Cortex-M4 instructions per ECU step, counted under qemu (mps2-an386).
 *
 *   QEMU_M4_ICOUNT=1 tools/qemu-m4-run ecu-cycles.elf < tests/vectors/adc_road.csv
 *
 * Runs the whole ECU task (default configuration: HSAC, both sides) through the scripted
 * HAL port on the ADC rows of stdin (cabsusp-ctl's --input adc format, one row per 1 kHz
 * sample) and reads SysTick around every ecu_sample_step() and ecu_control_step() call.
 * Under `-icount shift=0` one instruction is 1 ns of virtual time and SysTick counts the
 * 25 MHz processor clock, so one count is 40 instructions (DESIGN.md §8): each per-step
 * figure is known to one count, the mean over all steps far better. A timed loop of a
 * known instruction count measures that resolution instead of assuming it; without
 * icount the readings follow the host's clock and the program refuses to report.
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
#define CYC_LINE_MAX      256U
#define CYC_SYST_MASK     0x00FFFFFFUL
#define CYC_CAL_LOOPS     10000U    /* two instructions each: 20 000 instructions */

static const char cyc_adc_header[] = "llv,rlv,vrel_l,vrel_r,acc_l,acc_r";

/* SysTick counts per step; a tick's control part is 0 when no control step was due. */
static uint32_t cyc_sample_counts[CYC_MAX_SAMPLES];
static uint32_t cyc_control_counts[CYC_MAX_SAMPLES / 5U];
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

/* Instructions per SysTick count, from the difference of two loops (the fixed cost
 * cancels): 4 * CYC_CAL_LOOPS instructions apart. 0 when that is not within 2 % of a
 * whole number, i.e. virtual time is not the instruction count. */
static uint32_t cyc_insn_per_count(void)
{
    const uint32_t short_counts = cyc_loop_counts(CYC_CAL_LOOPS);
    const uint32_t long_counts = cyc_loop_counts(3U * CYC_CAL_LOOPS);
    const uint32_t diff = long_counts - short_counts;
    uint32_t per = 0U;
    if ((long_counts > short_counts) && (diff <= 4U * CYC_CAL_LOOPS)) {
        per = (4U * CYC_CAL_LOOPS + (diff / 2U)) / diff;
        const uint32_t err = (per * diff > 4U * CYC_CAL_LOOPS) ? (per * diff - 4U * CYC_CAL_LOOPS)
                                                               : (4U * CYC_CAL_LOOPS - per * diff);
        if (err * 50U > 4U * CYC_CAL_LOOPS) {
            per = 0U;
        }
    }
    return per;
}

static int cyc_compare(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a;
    const uint32_t y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* "<name> median=M worst=W mean=A" in instructions from n SysTick counts. */
static void cyc_print_stats(const char *name, const uint32_t counts[], uint32_t n,
                            uint32_t insn_per_count)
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
    const uint64_t mean_tenths = (n > 0U) ? ((sum * insn_per_count * 10U) + (n / 2U)) / n : 0U;
    printf("%s median=%lu worst=%lu mean=%lu.%lu\n", name,
           (unsigned long)(cyc_sort_buf[n / 2U] * insn_per_count),
           (unsigned long)(worst * insn_per_count), (unsigned long)(mean_tenths / 10U),
           (unsigned long)(mean_tenths % 10U));
}

/* Reads and runs the rows; returns the exit status. n_samples/n_control: steps timed. */
static int cyc_run(uint32_t *n_samples, uint32_t *n_control)
{
    static ecu_t ecu;              /* large (the 5 s windows): not on the stack */
    hal_scripted_t scripted;
    hal_port_t port;
    char line[CYC_LINE_MAX];
    unsigned long line_no = 0U;
    int status = CYC_EXIT_OK;

    hal_scripted_init(&scripted, &port);
    ecu_init(&ecu, &port);
    *n_samples = 0U;
    *n_control = 0U;
    while ((status == CYC_EXIT_OK) && (fgets(line, (int)sizeof line, stdin) != NULL)) {
        int64_t v[HAL_ADC_CHANNELS];
        csv_row_result_t r;
        line_no++;
        if (line_no == 1U) {
            if (!csv_row_is_header(line, cyc_adc_header)) {
                fprintf(stderr, "line 1: expected header \"%s\"\n", cyc_adc_header);
                status = CYC_EXIT_INPUT;
            }
            continue;
        }
        if ((line[0] == '\n') || (line[0] == '\r')) {
            continue;   /* trailing blank lines */
        }
        if (*n_samples >= CYC_MAX_SAMPLES) {
            fprintf(stderr, "line %lu: more than %u samples\n", line_no, CYC_MAX_SAMPLES);
            status = CYC_EXIT_INPUT;
            continue;
        }
        r = csv_row_parse(line, HAL_ADC_CHANNELS, 0, 65535, v);
        if (r.status != CSV_ROW_OK) {
            fprintf(stderr, "line %lu: field %lu: not 6 ADC counts 0..65535\n", line_no,
                    (unsigned long)r.field + 1UL);
            status = CYC_EXIT_INPUT;
            continue;
        }
        for (uint32_t ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
            scripted.counts[ch] = (uint16_t)v[ch];
        }
        scripted.tick_ms++;

        const uint32_t t0 = cm4_reg_read(CM4_SYST_CVR);
        const bool control_due = ecu_sample_step(&ecu);
        const uint32_t t1 = cm4_reg_read(CM4_SYST_CVR);
        uint32_t control = 0U;
        if (control_due) {
            ecu_control_step(&ecu);
            control = cyc_elapsed(t1, cm4_reg_read(CM4_SYST_CVR));
            cyc_control_counts[*n_control] = control;
            (*n_control)++;
        }
        cyc_sample_counts[*n_samples] = cyc_elapsed(t0, t1);
        cyc_tick_counts[*n_samples] = cyc_sample_counts[*n_samples] + control;
        (*n_samples)++;
    }
    if ((status == CYC_EXIT_OK) && (*n_samples == 0U)) {
        fprintf(stderr, "line %lu: no samples, expected header \"%s\" and rows\n", line_no,
                cyc_adc_header);
        status = CYC_EXIT_INPUT;
    }
    return status;
}

int main(void)
{
    uint32_t n_samples = 0U;
    uint32_t n_control = 0U;
    cyc_systick_start();

    const uint32_t insn_per_count = cyc_insn_per_count();
    if (insn_per_count == 0U) {
        fprintf(stderr, "ecu-cycles: SysTick does not count whole instructions: run under "
                "qemu -icount shift=0 (QEMU_M4_ICOUNT=1 tools/qemu-m4-run)\n");
        return CYC_EXIT_NO_ICOUNT;
    }

    const int status = cyc_run(&n_samples, &n_control);
    if (status != CYC_EXIT_OK) {
        return status;
    }
    printf("ecu-cycles: resolution_insn=%lu samples=%lu control_steps=%lu\n",
           (unsigned long)insn_per_count, (unsigned long)n_samples, (unsigned long)n_control);
    cyc_print_stats("sample_step", cyc_sample_counts, n_samples, insn_per_count);
    cyc_print_stats("control_step", cyc_control_counts, n_control, insn_per_count);
    cyc_print_stats("tick", cyc_tick_counts, n_samples, insn_per_count);
    return CYC_EXIT_OK;
}
