/* SPDX-License-Identifier: Apache-2.0 */
/* icount.h — SysTick as an instruction counter under qemu `-icount shift=0`, and the ADC
 * rows the counting programs (ecu-cycles, mil-cycles) read from stdin.
 *
 * Under `-icount shift=0` one instruction is 1 ns of virtual time and SysTick counts the
 * 25 MHz processor clock, so one count is ICOUNT_INSN_PER_COUNT instructions (docs/design.md
 * §9). icount_ok() proves it with two timed loops of known instruction counts before a
 * program reports anything: without icount the readings follow the host's clock.
 */
#ifndef CABSUSP_BENCH_ICOUNT_H
#define CABSUSP_BENCH_ICOUNT_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"

#define ICOUNT_INSN_PER_COUNT 40U   /* 1 ns per instruction, SysTick at 25 MHz (40 ns) */
#define ICOUNT_EXIT_INPUT     2     /* a program's exit status on bad input */

/** SysTick free-running from its largest reload, on the processor clock. */
void icount_start(void);

/** SysTick counts from start to end of the down-counter (one wrap at most: 16.7 M counts). */
uint32_t icount_elapsed(uint32_t start, uint32_t end);

/** True when two loops 4 * 10 000 instructions apart read ICOUNT_INSN_PER_COUNT
 *  instructions per count, to two counts of rounding (the loops' fixed cost cancels). */
bool icount_ok(void);

/**
 * Prints "<name> median=M worst=W mean=A" in instructions from n > 0 SysTick counts; the
 * mean to 0.1 instruction in integers (newlib's printf of double would pull in soft
 * float). sort_buf (n words) receives the sorted counts.
 */
void icount_print_stats(const char *name, const uint32_t counts[], uint32_t n,
                        uint32_t sort_buf[]);

/**
 * Reads stdin's ADC rows (header "llv,rlv,vrel_l,vrel_r,acc_l,acc_r", six counts 0..65535
 * per row, trailing blank lines allowed) into rows[0 .. max_rows-1]; *n_rows their count.
 * At least one control step's samples are needed.
 * @return 0, or ICOUNT_EXIT_INPUT with "line N: ..." on stderr.
 */
int icount_read_adc_rows(uint16_t rows[][HAL_ADC_CHANNELS], uint32_t max_rows,
                         uint32_t *n_rows);

#endif /* CABSUSP_BENCH_ICOUNT_H */
