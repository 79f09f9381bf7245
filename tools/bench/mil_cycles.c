/* SPDX-License-Identifier: Apache-2.0 */
/* mil-cycles — Cortex-M4 instructions per frame and per tick of the STM32F4's
 * MCU-in-the-loop receive path (hal/stm32f4/f4_mil.h), counted under qemu (mps2-an386).
 *
 *   QEMU_M4_ICOUNT=1 tools/qemu-m4-run mil-cycles.elf < tests/vectors/adc_road.csv
 *
 * Reads the ADC rows of stdin (the format of ecu-cycles), encodes each as the plant does
 * (cs_enc_sample: SENSOR_A, SENSOR_B), puts both into a stand-in FIFO0 behind
 * f4_reg_read/f4_reg_write (the port's register accessors: this program replaces
 * f4_mmio.c with a receive FIFO and mailboxes that send at once), and runs the MIL loop of
 * hal/stm32f4/main.c, reading SysTick around the two passes of f4_mil_poll() that take a
 * sample's frames (FIFO0 reads and releases, cs_rx_frame(), the sample assembly), its
 * ecu_tick() (the ECU; at a control step DAMPER_CMD and ECU_STATUS into the mailboxes)
 * and the idle pass after it (the loop's period with nothing to do). One SysTick count is
 * 40 instructions under `-icount shift=0` (icount.h, calibrated as ecu-cycles is). The stand-in accessors cost a call and a compare chain each,
 * about what f4_mmio.c's volatile accessors cost, so the figures are of the real code path.
 *
 * Output (stdout), instructions:
 *   mil-cycles: resolution_insn=40 samples=N control_steps=N/5 damper_cmds=N/5
 *   receive median=... worst=... mean=...    (a sample's two frames, the two passes)
 *   tick median=... worst=... mean=...       (its ecu_tick(), control step when due)
 *   idle_pass median=... worst=... mean=...  (a pass with nothing received or due)
 *   sample median=... worst=... mean=...     (receive + tick: one sample's work)
 * Exit: 0 ok, 1 no icount (calibration failed) or a pass did other than expected, 2 bad
 * input.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include "cm4_regs.h"
#include "ecu.h"
#include "cs_frames.h"
#include "f4_can.h"
#include "f4_hal.h"
#include "f4_mil.h"
#include "f4_regs.h"
#include "icount.h"

#define MIL_EXIT_OK        0
#define MIL_EXIT_FAIL      1
#define MIL_MAX_SAMPLES    10000U

static uint16_t mil_rows[MIL_MAX_SAMPLES][HAL_ADC_CHANNELS];
static uint32_t mil_rx_counts[MIL_MAX_SAMPLES];
static uint32_t mil_tick_counts[MIL_MAX_SAMPLES];
static uint32_t mil_idle_counts[MIL_MAX_SAMPLES];
static uint32_t mil_sample_counts[MIL_MAX_SAMPLES];
static uint32_t mil_sort_buf[MIL_MAX_SAMPLES];

/* ---- the stand-in registers: FIFO0 of up to three frames, mailboxes that send at once */
static uint32_t mil_mcr;
static uint32_t mil_fifo[3][4];      /* RI0R, RDT0R, RDL0R, RDH0R */
static uint32_t mil_fifo_n;
static uint32_t mil_sent_cmds;       /* DAMPER_CMD frames requested (TXRQ with ID 0x100) */

uint32_t f4_reg_read(uint32_t addr)
{
    uint32_t v = 0U;
    if (addr == F4_CAN1_MSR) {
        v = mil_mcr & F4_CAN1_MCR_INRQ;                   /* INAK follows INRQ */
    } else if (addr == F4_CAN1_TSR) {
        v = F4_CAN1_TSR_TME0 | F4_CAN1_TSR_TME1 | F4_CAN1_TSR_TME2;
    } else if (addr == F4_CAN1_RF0R) {
        v = mil_fifo_n;
    } else if ((addr >= F4_CAN1_RI0R) && (addr <= F4_CAN1_RDH0R) && (mil_fifo_n > 0U)) {
        v = mil_fifo[0][(addr - F4_CAN1_RI0R) / 4U];
    } else {
        /* every other register reads 0 */
    }
    return v;
}

void f4_reg_write(uint32_t addr, uint32_t value)
{
    if (addr == F4_CAN1_MCR) {
        mil_mcr = value;
    } else if ((addr == F4_CAN1_RF0R) && ((value & F4_CAN1_RF0R_RFOM0) != 0U) && (mil_fifo_n > 0U)) {
        for (uint32_t i = 1U; i < mil_fifo_n; i++) {
            for (uint32_t w = 0U; w < 4U; w++) {
                mil_fifo[i - 1U][w] = mil_fifo[i][w];
            }
        }
        mil_fifo_n--;
    } else if (((addr == F4_CAN1_TI0R) || (addr == F4_CAN1_TI0R + F4X_CAN_MB_STRIDE) ||
                (addr == F4_CAN1_TI0R + 2U * F4X_CAN_MB_STRIDE)) &&
               ((value & F4_CAN1_TI0R_TXRQ) != 0U) &&
               ((value >> F4_CAN1_TI0R_STID_POS) == CS_CAN_ID_DAMPER_CMD)) {
        mil_sent_cmds++;
    } else {
        /* ignored */
    }
}

uint32_t f4_ram_addr(const volatile uint16_t *buf)
{
    (void)buf;
    return 0U;
}

static void mil_arrive(const cs_can_frame_t *f)
{
    uint32_t *m = mil_fifo[mil_fifo_n];
    m[0] = f->id << F4_CAN1_RI0R_STID_POS;
    m[1] = f->len;
    m[2] = (uint32_t)f->data[0] | ((uint32_t)f->data[1] << 8U) | ((uint32_t)f->data[2] << 16U) |
           ((uint32_t)f->data[3] << 24U);
    m[3] = (uint32_t)f->data[4] | ((uint32_t)f->data[5] << 8U) | ((uint32_t)f->data[6] << 16U) |
           ((uint32_t)f->data[7] << 24U);
    mil_fifo_n++;
}

int main(void)
{
    static f4_hal_board_t board;
    static f4_mil_t mil;
    static ecu_t ecu;
    hal_port_t port;
    uint32_t n_rows = 0U;

    icount_start();
    if (!icount_ok()) {
        fprintf(stderr, "mil-cycles: SysTick does not count %u instructions per count: run "
                "under qemu -icount shift=0 (QEMU_M4_ICOUNT=1 tools/qemu-m4-run)\n",
                ICOUNT_INSN_PER_COUNT);
        return MIL_EXIT_FAIL;
    }
    const int status = icount_read_adc_rows(mil_rows, MIL_MAX_SAMPLES, &n_rows);
    if (status != MIL_EXIT_OK) {
        return status;
    }
    f4_can_init(&board.can, true);
    f4_mil_init(&mil, &port, &board);
    ecu_init(&ecu, &port);
    for (uint32_t k = 0U; k < n_rows; k++) {
        cs_can_frame_t a;
        cs_can_frame_t b;
        (void)cs_enc_sample((uint8_t)(k & 0xFFU), mil_rows[k], &a, &b);
        mil_arrive(&a);
        mil_arrive(&b);
        /* main.c's loop, unrolled for one sample: SENSOR_A (both frames leave FIFO0 in
         * this pass), SENSOR_B (the sample is due), its tick, an idle pass. Nothing
         * between the reads but the calls. */
        const uint32_t t0 = cm4_reg_read(CM4_SYST_CVR);
        const uint32_t w_a = f4_mil_poll(&mil);
        const uint32_t t1 = cm4_reg_read(CM4_SYST_CVR);
        const uint32_t w_b = f4_mil_poll(&mil);
        const uint32_t t2 = cm4_reg_read(CM4_SYST_CVR);
        ecu_tick(&ecu);
        const uint32_t t3 = cm4_reg_read(CM4_SYST_CVR);
        const uint32_t w_idle = f4_mil_poll(&mil);
        const uint32_t t4 = cm4_reg_read(CM4_SYST_CVR);
        if ((w_a != F4_MIL_IDLE) || (w_b != F4_MIL_TICK) || (w_idle != F4_MIL_IDLE)) {
            fprintf(stderr, "mil-cycles: sample %lu: passes gave %lu %lu %lu, want idle, tick, "
                    "idle\n", (unsigned long)k, (unsigned long)w_a, (unsigned long)w_b,
                    (unsigned long)w_idle);
            return MIL_EXIT_FAIL;
        }
        mil_rx_counts[k] = icount_elapsed(t0, t1) + icount_elapsed(t1, t2);
        mil_tick_counts[k] = icount_elapsed(t2, t3);
        mil_idle_counts[k] = icount_elapsed(t3, t4);
        mil_sample_counts[k] = mil_rx_counts[k] + mil_tick_counts[k];
    }
    printf("mil-cycles: resolution_insn=%u samples=%lu control_steps=%lu damper_cmds=%lu\n",
           ICOUNT_INSN_PER_COUNT, (unsigned long)n_rows, (unsigned long)board.diag_count,
           (unsigned long)mil_sent_cmds);
    if ((mil.host.samples_complete != n_rows) || (mil_sent_cmds != board.diag_count) ||
        (board.diag_count != n_rows / SIGCOND_DECIMATION)) {
        fprintf(stderr, "mil-cycles: %lu complete samples, %lu DAMPER_CMDs for %lu rows\n",
                (unsigned long)mil.host.samples_complete, (unsigned long)mil_sent_cmds,
                (unsigned long)n_rows);
        return MIL_EXIT_FAIL;
    }
    icount_print_stats("receive", mil_rx_counts, n_rows, mil_sort_buf);
    icount_print_stats("tick", mil_tick_counts, n_rows, mil_sort_buf);
    icount_print_stats("idle_pass", mil_idle_counts, n_rows, mil_sort_buf);
    icount_print_stats("sample", mil_sample_counts, n_rows, mil_sort_buf);
    return MIL_EXIT_OK;
}
