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
 * One SysTick count is 40 instructions under `-icount shift=0` (icount.h): each per-step
 * figure is known to one count, the mean over all steps far better. Without icount (the
 * readings follow the host's clock) the calibration fails and the program refuses to
 * report.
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
#include "cm4_regs.h"
#include "ecu.h"
#include "hal_scripted.h"
#include "icount.h"

#define CYC_EXIT_OK       0
#define CYC_EXIT_NO_ICOUNT 1
#define CYC_MAX_SAMPLES   20000U
#define CYC_MAX_CONTROL   (CYC_MAX_SAMPLES / SIGCOND_DECIMATION)

/* The input, and the SysTick counts per step of the two passes. */
static uint16_t cyc_rows[CYC_MAX_SAMPLES][HAL_ADC_CHANNELS];
static uint32_t cyc_sample_counts[CYC_MAX_SAMPLES];
static uint32_t cyc_control_counts[CYC_MAX_CONTROL];
static uint32_t cyc_tick_counts[CYC_MAX_SAMPLES];
static uint32_t cyc_sort_buf[CYC_MAX_SAMPLES];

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
            cyc_tick_counts[k] = icount_elapsed(t0, cm4_reg_read(CM4_SYST_CVR));
        } else {
            /* Nothing between the reads but the calls: the stores come after both. */
            const bool control_due = ecu_sample_step(&ecu);
            const uint32_t t1 = cm4_reg_read(CM4_SYST_CVR);
            uint32_t t2 = t1;
            if (control_due) {
                ecu_control_step(&ecu);
                t2 = cm4_reg_read(CM4_SYST_CVR);
            }
            cyc_sample_counts[k] = icount_elapsed(t0, t1);
            if (control_due && (*n_control < CYC_MAX_CONTROL)) {
                cyc_control_counts[*n_control] = icount_elapsed(t1, t2);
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
    icount_start();
    if (!icount_ok()) {
        fprintf(stderr, "ecu-cycles: SysTick does not count %u instructions per count: run under "
                "qemu -icount shift=0 (QEMU_M4_ICOUNT=1 tools/qemu-m4-run)\n", ICOUNT_INSN_PER_COUNT);
        return CYC_EXIT_NO_ICOUNT;
    }
    const int status = icount_read_adc_rows(cyc_rows, CYC_MAX_SAMPLES, &n_rows);
    if (status != CYC_EXIT_OK) {
        return status;
    }
    cyc_pass(n_rows, true, &n_control);
    cyc_pass(n_rows, false, &unused);
    printf("ecu-cycles: resolution_insn=%u samples=%lu control_steps=%lu\n", ICOUNT_INSN_PER_COUNT,
           (unsigned long)n_rows, (unsigned long)n_control);
    icount_print_stats("sample_step", cyc_sample_counts, n_rows, cyc_sort_buf);
    icount_print_stats("control_step", cyc_control_counts, n_control, cyc_sort_buf);
    icount_print_stats("tick", cyc_tick_counts, n_rows, cyc_sort_buf);
    return CYC_EXIT_OK;
}
