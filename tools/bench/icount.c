/* SPDX-License-Identifier: Apache-2.0 */
/* icount.c — SysTick as an instruction counter, and the ADC rows reader (icount.h). */
#include "icount.h"

#include <stdio.h>
#include <stdlib.h>
#include "cm4_regs.h"
#include "csv_row.h"
#include "sigcond.h"

#define ICOUNT_SYST_MASK 0x00FFFFFFUL
#define ICOUNT_CAL_LOOPS 10000U    /* two instructions each: 20 000 instructions */
#define ICOUNT_LINE_MAX  256U

static const char icount_adc_header[] = "llv,rlv,vrel_l,vrel_r,acc_l,acc_r";

void icount_start(void)
{
    cm4_reg_write(CM4_SYST_CSR, 0U);
    cm4_reg_write(CM4_SYST_RVR, CM4_SYST_RVR_MAX);
    cm4_reg_write(CM4_SYST_CVR, 0U);
    cm4_reg_write(CM4_SYST_CSR, CM4_SYST_CSR_ENABLE | CM4_SYST_CSR_CLKSOURCE);
}

uint32_t icount_elapsed(uint32_t start, uint32_t end)
{
    return (start - end) & ICOUNT_SYST_MASK;
}

/* SysTick counts of a loop of exactly 2 * loops instructions (subs, bne) plus the fixed
 * cost of the two reads. */
static uint32_t icount_loop_counts(uint32_t loops)
{
    uint32_t n = loops;
    const uint32_t t0 = cm4_reg_read(CM4_SYST_CVR);
    __asm__ volatile("1: subs %0, %0, #1\n\t"
                     "bne 1b"
                     : "+l"(n)
                     :
                     : "cc");
    return icount_elapsed(t0, cm4_reg_read(CM4_SYST_CVR));
}

bool icount_ok(void)
{
    const uint32_t short_counts = icount_loop_counts(ICOUNT_CAL_LOOPS);
    const uint32_t long_counts = icount_loop_counts(3U * ICOUNT_CAL_LOOPS);
    const uint32_t want = 4U * ICOUNT_CAL_LOOPS / ICOUNT_INSN_PER_COUNT;
    const uint32_t diff = long_counts - short_counts;
    return (long_counts > short_counts) && (diff + 2U >= want) && (diff <= want + 2U);
}

static int icount_compare(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a;
    const uint32_t y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

void icount_print_stats(const char *name, const uint32_t counts[], uint32_t n,
                        uint32_t sort_buf[])
{
    uint64_t sum = 0U;
    uint32_t worst = 0U;
    for (uint32_t i = 0U; i < n; i++) {
        sum += counts[i];
        worst = (counts[i] > worst) ? counts[i] : worst;
        sort_buf[i] = counts[i];
    }
    qsort(sort_buf, n, sizeof sort_buf[0], icount_compare);
    const uint64_t mean_tenths = ((sum * ICOUNT_INSN_PER_COUNT * 10U) + (n / 2U)) / n;
    printf("%s median=%lu worst=%lu mean=%lu.%lu\n", name,
           (unsigned long)(sort_buf[n / 2U] * ICOUNT_INSN_PER_COUNT),
           (unsigned long)(worst * ICOUNT_INSN_PER_COUNT), (unsigned long)(mean_tenths / 10U),
           (unsigned long)(mean_tenths % 10U));
}

int icount_read_adc_rows(uint16_t rows[][HAL_ADC_CHANNELS], uint32_t max_rows,
                         uint32_t *n_rows)
{
    char line[ICOUNT_LINE_MAX];
    unsigned long line_no = 0U;
    int status = 0;

    *n_rows = 0U;
    while ((status == 0) && (fgets(line, (int)sizeof line, stdin) != NULL)) {
        int64_t v[HAL_ADC_CHANNELS];
        line_no++;
        if (line_no == 1U) {
            if (!csv_row_is_header(line, icount_adc_header)) {
                fprintf(stderr, "line 1: expected header \"%s\"\n", icount_adc_header);
                status = ICOUNT_EXIT_INPUT;
            }
        } else if ((line[0] == '\n') || (line[0] == '\r')) {
            /* trailing blank lines */
        } else if (*n_rows >= max_rows) {
            fprintf(stderr, "line %lu: more than %lu samples\n", line_no,
                    (unsigned long)max_rows);
            status = ICOUNT_EXIT_INPUT;
        } else {
            const csv_row_result_t r = csv_row_parse(line, HAL_ADC_CHANNELS, 0, 65535, v);
            if (r.status != CSV_ROW_OK) {
                fprintf(stderr, "line %lu: field %lu: not 6 ADC counts 0..65535\n", line_no,
                        (unsigned long)r.field + 1UL);
                status = ICOUNT_EXIT_INPUT;
            } else {
                for (uint32_t ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
                    rows[*n_rows][ch] = (uint16_t)v[ch];
                }
                (*n_rows)++;
            }
        }
    }
    if ((status == 0) && (*n_rows < SIGCOND_DECIMATION)) {
        fprintf(stderr, "line %lu: %lu samples, need at least %u (one control step)\n",
                line_no, (unsigned long)*n_rows, SIGCOND_DECIMATION);
        status = ICOUNT_EXIT_INPUT;
    }
    return status;
}
