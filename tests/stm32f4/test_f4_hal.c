/* SPDX-License-Identifier: Apache-2.0 */
/* test_f4_hal.c — hal/stm32f4/f4_hal.c at register level, behind a fake register file
 * (this file implements f4_reg_read/f4_reg_write/f4_ram_addr in place of f4_mmio.c).
 * The fake models only what the port polls: RCC ready flags that follow their enables
 * (or never come, as on qemu, whose RCC reads 0), SWS following SW, on request a flash
 * that keeps LATENCY at 0 and a DMA stream that will not disable, and the rest as plain
 * memory; for bxCAN1, INAK following INRQ (or never, or never leaving init) and a receive
 * FIFO0 of up to three frames that RFOM0 pops. Expected values come from RM0090's formulas
 * and bit positions written out here (PLL output, TIM2 rate, IWDG timeout, DAC code, CAN
 * bit timing and filter/mailbox layouts, the DBC's IDs), not from the port's constants;
 * the contract frames themselves come from the contract library (can/cs_frames.h), which
 * has its own tests. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <cmocka.h>
#include "f4_hal.h"
#include "f4_regs.h"
#include "cs_frames.h"

#define NREGS 256U
#define NLOG  1024U

typedef struct { uint32_t addr; uint32_t value; } reg_t;

static reg_t regs[NREGS];
static uint32_t nregs;
static reg_t wlog[NLOG];
static uint32_t nlog;
static uint32_t rcc_cr_reads;
static int hse_starts, pll_locks, sw_follows, acr_sticks, dma_en_sticks;
static int acr_read_at;   /* write-log index at the first FLASH_ACR read, or -1 */
static f4_hal_board_t board;
/* bxCAN1 fake: MSR.INAK, the FIFO0 output mailbox */
static int can_init_acks, can_leaves_init, can_inak;
static uint32_t can_msr_reads;
typedef struct { uint32_t ri, rdt, rdl, rdh; } can_rx_mb_t;
static can_rx_mb_t can_fifo[3];
static uint32_t can_fifo_n;
static int can_fovr;
static hal_port_t port;

#define DMA_BUF_BUS_ADDR 0x20000100U

static uint32_t *slot(uint32_t addr)
{
    uint32_t i;
    for (i = 0U; i < nregs; i++) {
        if (regs[i].addr == addr) {
            return &regs[i].value;
        }
    }
    assert_true(nregs < NREGS);
    regs[nregs].addr = addr;
    regs[nregs].value = 0U;
    return &regs[nregs++].value;
}

uint32_t f4_reg_read(uint32_t addr)
{
    uint32_t v = *slot(addr);
    if (addr == 0x40023800U) {                 /* RCC_CR: RDY bits follow ON bits */
        rcc_cr_reads++;
        v &= ~((1U << 17) | (1U << 25));
        if (hse_starts && (v & (1U << 16))) { v |= 1U << 17; }
        if (pll_locks && (v & (1U << 24))) { v |= 1U << 25; }
    } else if (addr == 0x40023808U) {          /* RCC_CFGR: SWS (3:2) follows SW (1:0) */
        v &= ~0xCU;
        if (sw_follows) { v |= (v & 3U) << 2; }
    } else if (addr == 0x40023C00U) {          /* FLASH_ACR */
        if (acr_read_at < 0) { acr_read_at = (int)nlog; }
        if (acr_sticks) { v &= ~7U; }
    } else if (addr == 0x40026410U && dma_en_sticks) {   /* DMA2_S0CR: EN stays 1 */
        v |= 1U;
    } else if (addr == 0x40006404U) {          /* CAN1_MSR: INAK (0), SLAK (1) = MCR.SLEEP */
        uint32_t mcr = *slot(0x40006400U);
        can_msr_reads++;
        if ((mcr & 1U) && can_init_acks) { can_inak = 1; }
        if (!(mcr & 1U) && can_leaves_init) { can_inak = 0; }
        v = (uint32_t)can_inak | (((mcr >> 1) & 1U) << 1);
    } else if (addr == 0x4000640CU) {          /* CAN1_RF0R: FMP0 (1:0), FOVR0 (4) */
        v = can_fifo_n | (can_fovr ? (1U << 4) : 0U);
    } else if (addr >= 0x400065B0U && addr <= 0x400065BCU) {   /* RI0R..RDH0R */
        const can_rx_mb_t *m = &can_fifo[0];
        v = (can_fifo_n == 0U) ? 0U : (addr == 0x400065B0U) ? m->ri :
            (addr == 0x400065B4U) ? m->rdt : (addr == 0x400065B8U) ? m->rdl : m->rdh;
    }
    return v;
}

void f4_reg_write(uint32_t addr, uint32_t value)
{
    if (addr == 0x4000640CU) {                 /* CAN1_RF0R: RFOM0 pops, FOVR0 rc_w1 */
        if ((value & (1U << 5)) && can_fifo_n > 0U) {
            can_fifo[0] = can_fifo[1];
            can_fifo[1] = can_fifo[2];
            can_fifo_n--;
        }
        if (value & (1U << 4)) { can_fovr = 0; }
    }
    *slot(addr) = value;
    if (nlog < NLOG) {
        wlog[nlog].addr = addr;
        wlog[nlog].value = value;
    }
    nlog++;
}

uint32_t f4_ram_addr(const volatile uint16_t *buf)
{
    return (buf == &board.adc_dma[0]) ? DMA_BUF_BUS_ADDR : 0xDEADBEEFU;
}

void f4_wait_for_interrupt(void) {}

static void poke(uint32_t addr, uint32_t v) { *slot(addr) = v; }
static uint32_t peek(uint32_t addr) { return *slot(addr); }

/* Index of the first logged write to addr with (value & mask) == want, or -1. */
static int first_write(uint32_t addr, uint32_t mask, uint32_t want, int from)
{
    uint32_t i;
    for (i = (uint32_t)from; i < nlog && i < NLOG; i++) {
        if (wlog[i].addr == addr && (wlog[i].value & mask) == want) {
            return (int)i;
        }
    }
    return -1;
}

/* Index of the first logged write into [lo, hi]. */
static int first_write_in(uint32_t lo, uint32_t hi)
{
    uint32_t i;
    for (i = 0U; i < nlog && i < NLOG; i++) {
        if (wlog[i].addr >= lo && wlog[i].addr <= hi) {
            return (int)i;
        }
    }
    return -1;
}

static void reset_fake(int hse, int pll, int sw)
{
    nregs = 0U;
    nlog = 0U;
    rcc_cr_reads = 0U;
    hse_starts = hse;
    pll_locks = pll;
    sw_follows = sw;
    acr_sticks = 0;
    dma_en_sticks = 0;
    acr_read_at = -1;
    can_init_acks = 1;
    can_leaves_init = 1;
    can_inak = 0;
    can_msr_reads = 0U;
    can_fifo_n = 0U;
    can_fovr = 0;
    poke(0x40006400U, 0x00010002U);            /* CAN1_MCR reset value: SLEEP, DBF */
    poke(0x40006404U, 0x00000C02U);            /* CAN1_MSR reset value */
    poke(0x4000641CU, 0x01230000U);            /* CAN1_BTR reset value */
    poke(0x40006600U, 0x2A1C0E01U);            /* CAN1_FMR reset value: FINIT, CAN2SB 14 */
    poke(0x40006408U, 0x1C000000U);            /* CAN1_TSR: all three mailboxes empty */
}

static int setup_board(void **state)
{
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    f4_hal_port_make(&port, &board);
    nlog = 0U;
    return 0;
}

/* ---- clocks --------------------------------------------------------------------- */

static double pll_out_hz(uint32_t pllcfgr, double hse_hz, double hsi_hz)
{
    double src = ((pllcfgr >> 22) & 1U) ? hse_hz : hsi_hz;
    uint32_t m = pllcfgr & 0x3FU, n = (pllcfgr >> 6) & 0x1FFU, p = (pllcfgr >> 16) & 3U;
    return src / m * n / (2.0 * (p + 1U));
}

static void test_clock_hse_pll(void **state)
{
    uint32_t pll;
    int acr, sw;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    pll = peek(0x40023804U);
    assert_int_equal(board.clock, F4_CLOCK_HSE_PLL);
    assert_int_equal(board.timeouts, 0);
    assert_true(fabs(pll_out_hz(pll, 8e6, 16e6) - 168e6) < 1.0);
    assert_int_equal(board.sysclk_hz, 168000000U);
    /* VCO input 1..2 MHz, VCO 100..432 MHz, 48 MHz clock = VCO / Q (RM0090 6.3.2) */
    assert_true(8e6 / (pll & 0x3FU) >= 1e6 && 8e6 / (pll & 0x3FU) <= 2e6);
    assert_true(fabs(8e6 / (pll & 0x3FU) * ((pll >> 6) & 0x1FFU) / ((pll >> 24) & 0xFU) - 48e6) < 1.0);
    /* 5 wait states (RM0090 table 10, 168 MHz at 2.7..3.6 V) before the switch to PLL */
    acr = first_write(0x40023C00U, 7U, 5U, 0);
    sw = first_write(0x40023808U, 3U, 2U, 0);
    assert_true(acr >= 0 && sw > acr);
    /* ... and read back before the switch (RM0090 3.5.1) */
    assert_true(acr_read_at > acr && acr_read_at <= sw);
    /* APB1 = HCLK / 4 (42 MHz <= 42), APB2 = HCLK / 2 (84 MHz <= 84) */
    assert_int_equal((peek(0x40023808U) >> 10) & 7U, 5U);
    assert_int_equal((peek(0x40023808U) >> 13) & 7U, 4U);
}

static void test_clock_hse_timeout_runs_pll_from_hsi(void **state)
{
    uint32_t pll;
    (void)state;
    reset_fake(0, 1, 1);
    f4_hal_board_init(&board);
    pll = peek(0x40023804U);
    assert_int_equal(board.clock, F4_CLOCK_HSI_PLL);
    assert_int_equal(board.timeouts, 1);
    assert_int_equal((pll >> 22) & 1U, 0U);                 /* PLLSRC = HSI */
    assert_true(fabs(pll_out_hz(pll, 8e6, 16e6) - 168e6) < 1.0);
    assert_int_equal(peek(0x40023800U) & (1U << 16), 0U);   /* HSEON dropped */
    /* the wait is bounded: HSE polls + PLL polls */
    assert_true(rcc_cr_reads <= F4_CLOCK_TIMEOUT_POLLS + 20U);
}

static void test_clock_all_timeouts_stay_on_hsi(void **state)
{
    (void)state;
    reset_fake(0, 0, 0);                    /* qemu: RCC reads 0, nothing ever ready */
    f4_hal_board_init(&board);
    assert_int_equal(board.clock, F4_CLOCK_HSI);
    assert_int_equal(board.sysclk_hz, 16000000U);
    assert_int_equal(board.timeouts, 2);
    assert_true(rcc_cr_reads <= 2U * F4_CLOCK_TIMEOUT_POLLS + 20U);
    assert_int_equal(first_write(0x40023808U, 3U, 2U, 0), -1);   /* never switched */
    /* TIM2 counts at 1 MHz from the 16 MHz HSI, SysTick reloads every 1 ms */
    assert_int_equal(16e6 / (peek(0x40000028U) + 1U), 1e6);
    f4_hal_ticks_start(&board);
    assert_int_equal(peek(0xE000E014U) + 1U, 16000U);
}

static void test_clock_switch_timeout(void **state)
{
    (void)state;
    reset_fake(1, 1, 0);
    f4_hal_board_init(&board);
    assert_int_equal(board.clock, F4_CLOCK_HSI);
    assert_int_equal(board.sysclk_hz, 16000000U);
    assert_int_equal(board.timeouts, 1);
    assert_int_equal(peek(0x40023808U), 0U);                 /* buses back undivided */
}

static void test_clock_flash_latency_timeout_stays_on_hsi(void **state)
{
    (void)state;
    reset_fake(1, 1, 1);
    acr_sticks = 1;                          /* LATENCY never reads back 5 */
    f4_hal_board_init(&board);
    assert_int_equal(board.clock, F4_CLOCK_HSI);
    assert_int_equal(board.sysclk_hz, 16000000U);
    assert_int_equal(board.timeouts, 1);
    assert_int_equal(first_write(0x40023808U, 3U, 2U, 0), -1);   /* never switched */
    assert_int_equal(peek(0x40023800U) & (1U << 24), 0U);        /* PLLON dropped */
}

static void test_peripheral_clock_before_registers(void **state)
{
    static const struct { uint32_t en_reg, en_bit, lo, hi; } p[] = {
        { 0x40023830U, 1U << 0,  0x40020000U, 0x400203FFU },   /* GPIOA */
        { 0x40023830U, 1U << 1,  0x40020400U, 0x400207FFU },   /* GPIOB */
        { 0x40023830U, 1U << 2,  0x40020800U, 0x40020BFFU },   /* GPIOC */
        { 0x40023830U, 1U << 22, 0x40026400U, 0x400267FFU },   /* DMA2  */
        { 0x40023840U, 1U << 0,  0x40000000U, 0x400003FFU },   /* TIM2  */
        { 0x40023840U, 1U << 29, 0x40007400U, 0x400077FFU },   /* DAC   */
        { 0x40023844U, 1U << 8,  0x40012000U, 0x400123FFU },   /* ADC1 + common */
        { 0x40023830U, 1U << 3,  0x40020C00U, 0x40020FFFU },   /* GPIOD (CAN1 pins) */
        { 0x40023840U, 1U << 25, 0x40006400U, 0x400067FFU },   /* CAN1  */
    };
    uint32_t i;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    for (i = 0U; i < sizeof p / sizeof p[0]; i++) {
        int en = first_write(p[i].en_reg, p[i].en_bit, p[i].en_bit, 0);
        int use = first_write_in(p[i].lo, p[i].hi);
        assert_true(en >= 0);
        assert_true(use > en);
    }
}

static void test_ticks_start_phase(void **state)
{
    (void)state;
    nlog = 0U;
    f4_hal_ticks_start(&board);
    /* TIM2: 84 MHz / (PSC + 1) / (ARR + 1) = 1 kHz, started half a period ahead */
    assert_true(fabs(84e6 / (peek(0x40000028U) + 1U) / (peek(0x4000002CU) + 1U) - 1000.0) < 1e-9);
    assert_int_equal(peek(0x40000024U), (peek(0x4000002CU) + 1U) / 2U);
    assert_int_equal(peek(0x40000004U) & 0x70U, 2U << 4);       /* TRGO = update */
    assert_int_equal(peek(0xE000E014U) + 1U, 168000U);          /* 168 MHz / 1 kHz */
    assert_int_equal(peek(0xE000E010U) & 7U, 7U);
    assert_true(first_write(0x40000000U, 1U, 1U, 0) < first_write(0xE000E010U, 1U, 1U, 0));
}

/* ---- ADC + DMA -------------------------------------------------------------------- */

static void test_adc_config(void **state)
{
    uint32_t sqr3, cr2, cr;
    static const uint32_t in[6] = { 1U, 2U, 3U, 8U, 9U, 11U };
    uint32_t i;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    sqr3 = peek(0x40012034U);
    for (i = 0U; i < 6U; i++) {
        assert_int_equal((sqr3 >> (5U * i)) & 0x1FU, in[i]);
    }
    assert_int_equal((peek(0x4001202CU) >> 20) & 0xFU, 5U);      /* 6 conversions */
    cr2 = peek(0x40012008U);
    assert_int_equal(cr2 & 1U, 1U);                              /* ADON */
    assert_int_equal((cr2 >> 8) & 3U, 3U);                       /* DMA, DDS */
    assert_int_equal((cr2 >> 11) & 1U, 1U);                      /* left aligned */
    assert_int_equal((cr2 >> 24) & 0xFU, 6U);                    /* TIM2_TRGO */
    assert_int_equal((cr2 >> 28) & 3U, 1U);                      /* rising edge */
    assert_int_equal(peek(0x40012004U) & (1U << 8), 1U << 8);    /* SCAN */
    cr = peek(0x40026410U);
    assert_int_equal(cr & 1U, 1U);                               /* stream enabled */
    assert_int_equal((cr >> 25) & 7U, 0U);                       /* channel 0 = ADC1 */
    assert_int_equal((cr >> 6) & 3U, 0U);                        /* peripheral to memory */
    assert_int_equal((cr >> 8) & 1U, 1U);                        /* circular */
    assert_int_equal((cr >> 10) & 1U, 1U);                       /* memory increment */
    assert_int_equal((cr >> 11) & 0xFU, 5U);                     /* 16-bit both sides */
    assert_int_equal(peek(0x40026414U), 6U);
    assert_int_equal(peek(0x40026418U), 0x4001204CU);            /* ADC1_DR */
    assert_int_equal(peek(0x4002641CU), DMA_BUF_BUS_ADDR);
    /* 84-cycle sample time (0b100) on every scanned channel */
    for (i = 0U; i < 6U; i++) {
        uint32_t smpr = (in[i] < 10U) ? peek(0x40012010U) : peek(0x4001200CU);
        assert_int_equal((smpr >> (3U * (in[i] % 10U))) & 7U, 4U);
    }
}

static void scan_done(uint16_t base)
{
    uint32_t ch;
    for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
        board.adc_dma[ch] = (uint16_t)(base + (ch << 4));
    }
    poke(0x40026400U, peek(0x40026400U) | (1U << 5));    /* TCIF0 */
    poke(0x40026414U, 6U);                                /* NDTR back at 6 */
}

static void test_adc_fresh_then_stale(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 0 };
    uint32_t ch;
    (void)state;
    scan_done(0x1230U);
    assert_int_equal(port.adc_read(port.ctx, c), HAL_ADC_ALL_FRESH);
    for (ch = 0U; ch < HAL_ADC_CHANNELS; ch++) {
        assert_int_equal(c[ch], 0x1230U + (ch << 4));
    }
    assert_true(first_write(0x40026408U, 1U << 5, 1U << 5, 0) >= 0);   /* CTCIF0 */
    poke(0x40026400U, 0U);            /* the fake's LIFCR does not clear: do it here */
    board.adc_dma[0] = 0x9990U;       /* a DMA write in a scan that has not completed */
    assert_int_equal(port.adc_read(port.ctx, c), 0U);
    assert_int_equal(c[0], 0x1230U);  /* stale: previous count kept */
    assert_int_equal(board.adc_overruns, 0U);
}

static void test_adc_torn_scan_is_stale(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 7U, 7U, 7U, 7U, 7U, 7U };
    (void)state;
    scan_done(0x4000U);
    poke(0x40026414U, 3U);            /* next scan in flight: 3 transfers to go */
    assert_int_equal(port.adc_read(port.ctx, c), 0U);
    assert_int_equal(c[0], 7U);
    assert_int_equal(c[5], 7U);
    assert_int_equal(board.adc_torn, 1U);
    assert_int_equal(first_write(0x40026408U, 1U << 5, 1U << 5, 0), -1);  /* TC kept */
    poke(0x40026414U, 6U);            /* the scan completed: next tick reads it */
    assert_int_equal(port.adc_read(port.ctx, c), HAL_ADC_ALL_FRESH);
}

/* RM0090 13.8.1: re-initialise the DMA (address, NDTR, enable), then clear OVR, then
 * restart the ADC's DMA requests: the DMA bit cleared and set again. */
static void check_rearmed(void)
{
    int dis = first_write(0x40026410U, 1U, 0U, 0);
    int ndtr = first_write(0x40026414U, 0xFFFFU, 6U, 0);
    int en = first_write(0x40026410U, 1U, 1U, 0);
    int dma_off = first_write(0x40012008U, 1U << 8, 0U, 0);
    int ovr = first_write(0x40012000U, 1U << 5, 0U, 0);          /* rc_w0: 0 clears */
    int dma_on;
    assert_true(dis >= 0 && ndtr > dis && en > ndtr);
    assert_true(ovr > en);
    assert_true(dma_off > en);
    dma_on = first_write(0x40012008U, 1U << 8, 1U << 8, (ovr > dma_off) ? ovr : dma_off);
    assert_true(dma_on > ovr && dma_on > dma_off);
    assert_int_equal(peek(0x4002641CU), DMA_BUF_BUS_ADDR);
    assert_int_equal(peek(0x40012008U) & (1U << 8), 1U << 8);    /* DMA requests on */
}

static void test_adc_overrun_rearms(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 5U, 5U, 5U, 5U, 5U, 5U };
    (void)state;
    scan_done(0x2000U);
    poke(0x40012000U, 1U << 5);        /* ADC1 OVR */
    assert_int_equal(port.adc_read(port.ctx, c), 0U);
    assert_int_equal(c[2], 5U);
    assert_int_equal(board.adc_overruns, 1U);
    check_rearmed();
}

static void test_adc_dma_error_rearms(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 0 };
    (void)state;
    scan_done(0x2000U);
    poke(0x40026400U, (1U << 3) | (1U << 5));   /* TEIF0 with TCIF0 */
    assert_int_equal(port.adc_read(port.ctx, c), 0U);
    assert_int_equal(board.adc_overruns, 1U);
    check_rearmed();
}

static void test_adc_dma_disable_timeout(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 0 };
    (void)state;
    reset_fake(1, 1, 1);
    dma_en_sticks = 1;                       /* the stream never reports EN = 0 */
    f4_hal_board_init(&board);
    assert_int_equal(board.timeouts, 1);
    assert_int_equal(board.clock, F4_CLOCK_HSE_PLL);   /* the rest of the set-up went on */
    poke(0x40012000U, 1U << 5);              /* overrun: the re-arm times out too */
    assert_int_equal(port.adc_read(port.ctx, c), 0U);
    assert_int_equal(board.timeouts, 2);
    assert_int_equal(board.adc_overruns, 1U);
}

static void test_null_arguments(void **state)
{
    uint16_t c[HAL_ADC_CHANNELS] = { 3U, 3U, 3U, 3U, 3U, 3U };
    hal_diag_t d = { 0 };
    hal_port_t p = { 0 };
    (void)state;
    f4_hal_port_make(NULL, &board);              /* no port: nothing to fill, no crash */
    f4_hal_port_make(&p, NULL);
    scan_done(0x1000U);
    assert_int_equal(port.adc_read(NULL, c), 0U);
    assert_int_equal(port.adc_read(port.ctx, NULL), 0U);
    assert_int_equal(c[0], 3U);
    assert_int_equal(p.tick_ms(p.ctx), 0U);
    p.diag_publish(p.ctx, &d);
    port.diag_publish(port.ctx, NULL);
    assert_int_equal(board.diag_count, 0U);
    p.driver_write_ma(p.ctx, 0U, 2000U);     /* no board: the DAC is still written */
    assert_int_equal(peek(0x40007408U), 4095U);
    assert_int_equal(board.dac_code[0], 0U);
    nlog = 0U;
    f4_hal_tick_begin(NULL);
    poke(0xE000ED04U, 1U << 26);
    f4_hal_tick_end(NULL);                       /* no board to count in; watchdog still kicked */
    assert_int_equal(first_write(0x40003000U, 0xFFFFU, 0xAAAAU, 0), 0);
    assert_int_equal(board.overruns, 0U);
}

/* ---- drivers, watchdog, fault ----------------------------------------------------- */

static uint32_t code_ref(uint32_t ma)
{
    double m = (ma > 2000U) ? 2000.0 : (double)ma;
    return (uint32_t)floor(m * 4095.0 / 2000.0 + 0.5);
}

static void test_driver_codes(void **state)
{
    static const uint16_t ma[] = { 0U, 1U, 1000U, 1999U, 2000U, 2001U, 65535U };
    uint32_t i;
    (void)state;
    for (i = 0U; i < sizeof ma / sizeof ma[0]; i++) {
        port.driver_write_ma(port.ctx, 0U, ma[i]);
        port.driver_write_ma(port.ctx, 1U, (uint16_t)(2000U - (ma[i] > 2000U ? 2000U : ma[i])));
        assert_int_equal(peek(0x40007408U), code_ref(ma[i]));
        assert_int_equal(peek(0x40007414U), code_ref(2000U - (ma[i] > 2000U ? 2000U : ma[i])));
        assert_int_equal(board.dac_code[0], code_ref(ma[i]));
    }
    assert_int_equal(code_ref(1000U), 2048U);
    nlog = 0U;
    port.driver_write_ma(port.ctx, 2U, 1500U);        /* no such side: nothing written */
    assert_int_equal(nlog, 0U);
}

static void test_dac_zero_before_enable(void **state)
{
    int z1, z2, en;
    (void)state;
    reset_fake(1, 1, 1);
    poke(0x40007408U, 4095U);                            /* garbage from before */
    poke(0x40007414U, 4095U);
    f4_hal_board_init(&board);
    z1 = first_write(0x40007408U, 0xFFFU, 0U, 0);
    z2 = first_write(0x40007414U, 0xFFFU, 0U, 0);
    en = first_write(0x40007400U, (1U << 0) | (1U << 16), (1U << 0) | (1U << 16), 0);
    assert_true(z1 >= 0 && z2 >= 0 && en > z1 && en > z2);
}

/* Output buffers off (BOFF1 bit 1, BOFF2 bit 17, RM0090 14.5.1): the buffered output does
 * not reach 0 V, so code 0 would not command 0 mA. */
static void test_dac_buffers_off(void **state)
{
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    assert_int_equal(peek(0x40007400U) & ((1U << 1) | (1U << 17)), (1U << 1) | (1U << 17));
    assert_int_equal(peek(0x40007400U) & ((1U << 0) | (1U << 16)), (1U << 0) | (1U << 16));
    assert_true(first_write(0x40007400U, 1U << 1, 1U << 1, 0) ==
                first_write(0x40007400U, 1U, 1U, 0));      /* never enabled buffered */
}

/* PA4/PA5 analog (MODER 0b11) before the DAC is enabled (RM0090 14.2). */
static void test_dac_pins_analog_before_enable(void **state)
{
    int moder, en;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    moder = first_write(0x40020000U, 0xF00U, 0xF00U, 0);
    en = first_write(0x40007400U, 1U, 1U, 0);
    assert_true(moder >= 0 && en > moder);
}

/* TIM2's UG write (an update event: TRGO) comes before the ADC is switched on, so it
 * cannot start a scan. */
static void test_tim2_update_before_adc_on(void **state)
{
    int ug, adon;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    ug = first_write(0x40000014U, 1U, 1U, 0);
    adon = first_write(0x40012008U, 1U, 1U, 0);
    assert_true(ug >= 0 && adon > ug);
}

static void test_watchdog_start_and_kick(void **state)
{
    int start, unlock, pr, rlr, reload;
    double timeout_s;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    start = first_write(0x40003000U, 0xFFFFU, 0xCCCCU, 0);
    unlock = first_write(0x40003000U, 0xFFFFU, 0x5555U, 0);
    pr = first_write_in(0x40003004U, 0x40003004U);
    rlr = first_write_in(0x40003008U, 0x40003008U);
    reload = first_write(0x40003000U, 0xFFFFU, 0xAAAAU, 0);
    assert_true(start >= 0 && unlock > start && pr > unlock && rlr > unlock && reload > rlr);
    /* timeout = 4 * 2^PR * (RL + 1) / f_LSI, RM0090 21.3.3; 32 kHz nominal */
    timeout_s = 4.0 * (double)(1U << peek(0x40003004U)) * (peek(0x40003008U) + 1U) / 32000.0;
    assert_true(timeout_s >= 0.020 && timeout_s <= 0.100);       /* >> 1 ms tick */
    /* over the LSI's 17..47 kHz (datasheet): the shortest timeout is at the fastest LSI
     * and stays >= 20 ms; the longest, at the slowest, stays within the README's 100 ms
     * fault reaction */
    assert_true(timeout_s * 32000.0 / 47000.0 >= 0.020);
    assert_true(timeout_s * 32000.0 / 17000.0 <= 0.100);
    nlog = 0U;
    f4_hal_tick_begin(&board);
    f4_hal_tick_end(&board);
    assert_int_equal(first_write(0x40003000U, 0xFFFFU, 0xAAAAU, 0), 0);
    assert_int_equal(board.ms, 1U);
    assert_int_equal(board.overruns, 0U);
    poke(0xE000ED04U, 1U << 26);                                 /* next tick pending */
    f4_hal_tick_end(&board);
    assert_int_equal(board.overruns, 1U);
    assert_int_equal(port.tick_ms(port.ctx), 1U);
}

static void test_watchdog_update_timeout(void **state)
{
    (void)state;
    reset_fake(1, 1, 1);
    poke(0x4000300CU, 3U);                   /* PVU, RVU never clear */
    f4_hal_board_init(&board);
    assert_int_equal(board.timeouts, 1);
    /* bounded: the reload key still comes after the RLR write */
    assert_true(first_write(0x40003000U, 0xFFFFU, 0xAAAAU, 0) >
                first_write_in(0x40003008U, 0x40003008U));
}

static void test_fault_outputs_zero(void **state)
{
    (void)state;
    port.driver_write_ma(port.ctx, 0U, 1500U);
    port.driver_write_ma(port.ctx, 1U, 2000U);
    assert_int_not_equal(peek(0x40007408U), 0U);
    nlog = 0U;
    f4_hal_drivers_off();                  /* what f4_fault_handler() does first */
    assert_int_equal(peek(0x40007408U), 0U);
    assert_int_equal(peek(0x40007414U), 0U);
    assert_int_equal(nlog, 2U);        /* only the two data registers: no RAM, no clock */
}

/* boot_smoke.sh reads the first nine words of f4_hal_board_t in this order (f4_hal.h),
 * and can.state, can.timeouts at words 24, 25. */
static void test_board_layout(void **state)
{
    (void)state;
    assert_int_equal(offsetof(f4_hal_board_t, ms), 0U);
    assert_int_equal(offsetof(f4_hal_board_t, overruns), 4U);
    assert_int_equal(offsetof(f4_hal_board_t, adc_overruns), 8U);
    assert_int_equal(offsetof(f4_hal_board_t, adc_torn), 12U);
    assert_int_equal(offsetof(f4_hal_board_t, diag_count), 16U);
    assert_int_equal(offsetof(f4_hal_board_t, sysclk_hz), 20U);
    assert_int_equal(offsetof(f4_hal_board_t, clock), 24U);
    assert_int_equal(offsetof(f4_hal_board_t, timeouts), 28U);
    assert_int_equal(offsetof(f4_hal_board_t, dac_code), 32U);
    assert_int_equal(sizeof board.dac_code, 4U);
    assert_int_equal(offsetof(f4_hal_board_t, can), 96U);
    assert_int_equal(offsetof(f4_can_t, state), 0U);
    assert_int_equal(offsetof(f4_can_t, timeouts), 4U);
}

static void test_diag_publish(void **state)
{
    hal_diag_t d = { 0 };
    (void)state;
    d.control_step = 41U;
    port.diag_publish(port.ctx, &d);
    assert_int_equal(board.diag_count, 1U);
    assert_int_equal(board.last_diag.control_step, 41U);
}

/* ---- bxCAN1 ------------------------------------------------------------------------ */

/* IDs from can/cabsusp.dbc (BO_ 512 ECU_CONFIG, BO_ 513 ECU_CONFIG_ACK, BO_ 768
 * ECU_STATUS, BO_ 272 SENSOR_A, BO_ 273 SENSOR_B), typed here from the DBC. */
#define DBC_ECU_CONFIG      512U
#define DBC_ECU_CONFIG_ACK  513U
#define DBC_ECU_STATUS      768U
#define DBC_SENSOR_A        272U
#define DBC_SENSOR_B        273U
#define CAN1_MCR   0x40006400U
#define CAN1_MSR   0x40006404U
#define CAN1_TSR   0x40006408U
#define CAN1_RF0R  0x4000640CU
#define CAN1_ESR   0x40006418U
#define CAN1_BTR   0x4000641CU
#define CAN1_TIR(n)  (0x40006580U + 0x10U * (n))
#define CAN1_TDTR(n) (0x40006584U + 0x10U * (n))
#define CAN1_TDLR(n) (0x40006588U + 0x10U * (n))
#define CAN1_TDHR(n) (0x4000658CU + 0x10U * (n))
#define CAN1_FMR   0x40006600U
#define CAN1_FM1R  0x40006604U
#define CAN1_FS1R  0x4000660CU
#define CAN1_FFA1R 0x40006614U
#define CAN1_FA1R  0x4000661CU
#define CAN1_FR(bank, r) (0x40006640U + 8U * (bank) + 4U * ((r) - 1U))

static void can_push(const cs_can_frame_t *f)
{
    can_rx_mb_t *m = &can_fifo[can_fifo_n++];
    /* RM0090 32.9.5: CAN_RIxR STID 31:21; CAN_RDTxR DLC 3:0; RDLxR DATA0 in 7:0 ... */
    m->ri = f->id << 21;
    m->rdt = f->len;
    m->rdl = f->data[0] | ((uint32_t)f->data[1] << 8) | ((uint32_t)f->data[2] << 16) |
             ((uint32_t)f->data[3] << 24);
    m->rdh = f->data[4] | ((uint32_t)f->data[5] << 8) | ((uint32_t)f->data[6] << 16) |
             ((uint32_t)f->data[7] << 24);
}

/* Mailbox n holds frame f, requested: TIxR STID 31:21 + TXRQ, TDTxR DLC, data LE. */
static void assert_mailbox(uint32_t n, const cs_can_frame_t *f)
{
    assert_int_equal(peek(CAN1_TIR(n)), (f->id << 21) | 1U);
    assert_int_equal(peek(CAN1_TDTR(n)) & 0xFU, 8U);
    assert_int_equal(peek(CAN1_TDLR(n)), f->data[0] | ((uint32_t)f->data[1] << 8) |
                     ((uint32_t)f->data[2] << 16) | ((uint32_t)f->data[3] << 24));
    assert_int_equal(peek(CAN1_TDHR(n)), f->data[4] | ((uint32_t)f->data[5] << 8) |
                     ((uint32_t)f->data[6] << 16) | ((uint32_t)f->data[7] << 24));
}

static void valid_diag(hal_diag_t *d)
{
    uint32_t s;
    for (s = 0U; s < 2U; s++) {
        d->m_mean_q16[s] = 65536 * 3;          /* 3.0 */
        d->m_peak_q16[s] = 65536 + 6554;       /* 1.1 */
        d->diag_code[s] = 0U;
        d->peak_count[s] = (uint8_t)(2U + s);
    }
}

static const cs_ecu_config_t cfg_ref = { 5U, 2U, 40000U, 250U, 1500U, 300U };

static void test_can_clock_and_pins(void **state)
{
    int gpiod_en, afrl, moder, can_en, mcr;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    gpiod_en = first_write(0x40023830U, 1U << 3, 1U << 3, 0);
    afrl = first_write(0x40020C20U, 0xFFU, 0x99U, 0);          /* AF9 on PD0, PD1 */
    moder = first_write(0x40020C00U, 0xFU, 0xAU, 0);           /* PD0, PD1 alternate */
    can_en = first_write(0x40023840U, 1U << 25, 1U << 25, 0);
    mcr = first_write_in(0x40006400U, 0x400067FFU);
    assert_true(gpiod_en >= 0 && afrl > gpiod_en && moder > afrl);
    assert_true(can_en > moder && mcr > can_en);
    assert_int_equal((peek(0x40020C08U) >> 2) & 3U, 1U);         /* PD1 medium speed */
    assert_int_equal(board.can.state, F4_CAN_RUNNING);
}

static void test_can_init_handshake(void **state)
{
    int inrq, btr, leave;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    inrq = first_write(CAN1_MCR, 3U, 1U, 0);          /* INRQ set, SLEEP cleared */
    btr = first_write(CAN1_BTR, 0U, 0U, 0);
    leave = first_write(CAN1_MCR, 1U, 0U, inrq);      /* INRQ cleared */
    assert_true(inrq >= 0 && btr > inrq && leave > btr);
    /* the filters are written while in init mode */
    assert_true(first_write(CAN1_FM1R, 0U, 0U, 0) > inrq);
    assert_true(first_write(CAN1_FM1R, 0U, 0U, 0) < leave);
    /* ABOM chosen; normal mode: no sleep, no init, no loop-back/silent in BTR */
    assert_int_equal(peek(CAN1_MCR) & 0x43U, 0x40U);
    assert_int_equal(peek(CAN1_BTR) >> 30, 0U);
    assert_int_equal(board.can.state, F4_CAN_RUNNING);
    assert_int_equal(board.can.timeouts, 0U);
    assert_int_equal(board.timeouts, 0U);
}

static void test_can_init_timeout(void **state)
{
    cs_can_frame_t f = { 0 };
    (void)state;
    reset_fake(1, 1, 1);
    can_init_acks = 0;                                 /* INAK never comes (qemu) */
    f4_hal_board_init(&board);
    assert_int_equal(board.can.state, F4_CAN_INIT_TIMEOUT);
    assert_int_equal(board.can.timeouts, 1U);
    assert_int_equal(can_msr_reads, F4_CLOCK_TIMEOUT_POLLS);   /* bounded */
    assert_int_equal(first_write(CAN1_BTR, 0U, 0U, 0), -1);    /* not configured */
    f.id = DBC_ECU_STATUS;
    f.len = 8U;
    assert_false(f4_can_send(&board.can, &f));
    assert_int_equal(board.can.tx_not_running, 1U);
    assert_int_equal(peek(CAN1_TIR(0)), 0U);
    /* FIFO0 is not read, its overrun flag not cleared: the controller is not set up */
    can_push(&f);
    can_fovr = 1;
    f4_hal_background(&board);
    assert_int_equal(can_fifo_n, 1U);
    assert_int_equal(can_fovr, 1);
    assert_int_equal(board.can.rx_frames, 0U);
    assert_int_equal(board.can.rx_overruns, 0U);
}

static void test_can_sync_timeout(void **state)
{
    hal_diag_t d = { 0 };
    (void)state;
    reset_fake(1, 1, 1);
    can_leaves_init = 0;                               /* bus never idle: stays in init */
    f4_hal_board_init(&board);
    assert_int_equal(board.can.state, F4_CAN_SYNC_TIMEOUT);
    assert_int_equal(board.can.timeouts, 1U);
    assert_int_equal(can_msr_reads, 1U + F4_CLOCK_TIMEOUT_POLLS);
    assert_true(first_write(CAN1_BTR, 0U, 0U, 0) >= 0);        /* configured all the same */
    /* the bus comes up later: INAK clears by itself (RM0090 32.4.2), the status read says so */
    f4_hal_port_make(&port, &board);
    can_leaves_init = 1;
    valid_diag(&d);
    port.diag_publish(port.ctx, &d);
    assert_int_equal(board.can.state, F4_CAN_RUNNING);
    assert_int_equal(board.can.timeouts, 1U);
}

/* RM0090 32.7.7: NominalBitTime = tq (1 + (TS1 + 1) + (TS2 + 1)), tq = (BRP + 1) / PCLK1;
 * sample point at the end of BS1. */
static void check_bit_timing(double pclk1_hz, uint32_t btr)
{
    double brp = (double)((btr & 0x3FFU) + 1U);
    double bs1 = (double)(((btr >> 16) & 0xFU) + 1U);
    double bs2 = (double)(((btr >> 20) & 0x7U) + 1U);
    double sjw = (double)(((btr >> 24) & 0x3U) + 1U);
    double tq_per_bit = 1.0 + bs1 + bs2;
    double sample = (1.0 + bs1) / tq_per_bit;
    assert_true(fabs(pclk1_hz / brp / tq_per_bit - 1e6) < 1e-6);   /* exactly 1 Mbit/s */
    assert_true(sample >= 0.80 && sample <= 0.90);                  /* CiA 301: 87.5 % */
    assert_true(sjw <= bs2);
}

static void test_can_bit_timing(void **state)
{
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    /* 42 MHz / 3 = 14 MHz tq, 14 tq = 1 + 11 + 2: BRP 2, TS1 10, TS2 1, SJW 0 */
    assert_int_equal(peek(CAN1_BTR), (0U << 24) | (1U << 20) | (10U << 16) | 2U);
    check_bit_timing(42e6, peek(CAN1_BTR));
    /* PLL lost: 16 MHz HSI, undivided APB1 */
    reset_fake(0, 0, 0);
    f4_hal_board_init(&board);
    assert_int_equal(board.clock, F4_CLOCK_HSI);
    check_bit_timing(16e6, peek(CAN1_BTR));
}

static uint32_t slot16(uint32_t id) { return id << 5; }   /* STID 15:5, RTR 4 = IDE 3 = 0 */

static void test_can_filters(void **state)
{
    int finit, finit_off;
    (void)state;
    reset_fake(1, 1, 1);
    f4_hal_board_init(&board);
    finit = first_write(CAN1_FMR, 1U, 1U, 0);
    finit_off = first_write(CAN1_FMR, 1U, 0U, finit);
    assert_true(finit >= 0 && finit_off > finit);
    assert_true(first_write(CAN1_FR(0U, 1U), 0U, 0U, 0) > finit);
    assert_true(first_write(CAN1_FR(0U, 1U), 0U, 0U, 0) < finit_off);
    assert_int_equal(peek(CAN1_FMR) & 0x3F00U, 14U << 8);     /* CAN2SB kept: 0..13 CAN1 */
    assert_int_equal(peek(CAN1_FM1R) & 3U, 3U);                /* banks 0, 1: list mode  */
    assert_int_equal(peek(CAN1_FS1R) & 3U, 0U);                /* 16-bit: 4 IDs a bank  */
    assert_int_equal(peek(CAN1_FFA1R) & 3U, 0U);               /* FIFO0                 */
    assert_int_equal(peek(CAN1_FR(0U, 1U)), slot16(DBC_ECU_CONFIG) | (slot16(DBC_ECU_CONFIG) << 16));
    assert_int_equal(peek(CAN1_FR(0U, 2U)), slot16(DBC_ECU_CONFIG) | (slot16(DBC_ECU_CONFIG) << 16));
    assert_int_equal(peek(CAN1_FR(1U, 1U)), slot16(DBC_SENSOR_A) | (slot16(DBC_SENSOR_B) << 16));
    assert_int_equal(peek(CAN1_FR(1U, 2U)), slot16(DBC_SENSOR_A) | (slot16(DBC_SENSOR_B) << 16));
    assert_int_equal(peek(CAN1_FA1R), 1U);     /* only bank 0 (ECU_CONFIG) active today */
}

static void test_can_tx_status_and_mailboxes(void **state)
{
    hal_diag_t d = { 0 };
    cs_ecu_status_t v;
    cs_tx_t tx;
    cs_can_frame_t want;
    (void)state;
    valid_diag(&d);
    cs_tx_init(&tx);
    v.m_mean_q16[0] = d.m_mean_q16[0]; v.m_mean_q16[1] = d.m_mean_q16[1];
    v.m_peak_q16[0] = d.m_peak_q16[0]; v.m_peak_q16[1] = d.m_peak_q16[1];
    v.diag[0] = 0U; v.diag[1] = 0U; v.peaks[0] = 2U; v.peaks[1] = 3U;
    assert_int_equal(cs_enc_ecu_status(&tx, &v, &want), CS_FR_OK);
    assert_int_equal(want.id, DBC_ECU_STATUS);
    port.diag_publish(port.ctx, &d);
    assert_mailbox(0U, &want);
    /* mailbox 0 busy: the next one goes to mailbox 1, with the next counter */
    poke(CAN1_TSR, (1U << 27) | (1U << 28));
    assert_int_equal(cs_enc_ecu_status(&tx, &v, &want), CS_FR_OK);
    port.diag_publish(port.ctx, &d);
    assert_mailbox(1U, &want);
    assert_int_equal(board.can.tx_frames, 2U);
    /* all three busy: counted, nothing written, no waiting */
    poke(CAN1_TSR, 0U);
    nlog = 0U;
    port.diag_publish(port.ctx, &d);
    assert_int_equal(board.can.tx_full, 1U);
    assert_int_equal(board.can.tx_frames, 2U);
    assert_int_equal(first_write_in(0x40006580U, 0x400065AFU), -1);
    assert_int_equal(board.diag_count, 3U);
}

static void test_can_config_round_trip(void **state)
{
    cs_tx_t tx;
    cs_can_frame_t f, want;
    hal_config_req_t req;
    hal_config_ack_t ack;
    cs_ecu_config_ack_t a;
    (void)state;
    cs_tx_init(&tx);
    f4_hal_background(&board);
    assert_false(port.config_request(port.ctx, &req));         /* FIFO empty */
    assert_int_equal(cs_enc_ecu_config(&tx, &cfg_ref, &f), CS_FR_OK);
    assert_int_equal(f.id, DBC_ECU_CONFIG);
    can_push(&f);
    /* the tick alone never reads the FIFO: the background loop validates first */
    assert_false(port.config_request(port.ctx, &req));
    assert_int_equal(can_fifo_n, 1U);
    f4_hal_background(&board);
    assert_int_equal(can_fifo_n, 0U);                           /* released */
    assert_true(port.config_request(port.ctx, &req));
    assert_false(req.malformed);
    assert_int_equal(req.set.mode, cfg_ref.mode);
    assert_int_equal(req.set.bsky_nspm, cfg_ref.bsky_nspm);
    assert_int_equal(req.set.vo_mmps, cfg_ref.vo_mmps);
    assert_int_equal(req.set.on_current_ma, cfg_ref.on_current_ma);
    assert_int_equal(req.set.fallback_ma, cfg_ref.fallback_ma);
    assert_false(port.config_request(port.ctx, &req));         /* each request once */
    ack.result = 0U;
    ack.running = req.set;
    port.config_ack(port.ctx, &ack);
    a.req_id = cfg_ref.req_id; a.result = 0U; a.mode = cfg_ref.mode;
    a.bsky_nspm = cfg_ref.bsky_nspm; a.vo_mmps = cfg_ref.vo_mmps;
    a.on_current_ma = cfg_ref.on_current_ma; a.fallback_ma = cfg_ref.fallback_ma;
    cs_tx_init(&tx);
    assert_int_equal(cs_enc_ecu_config_ack(&tx, &a, &want), CS_FR_OK);
    assert_int_equal(want.id, DBC_ECU_CONFIG_ACK);
    assert_mailbox(0U, &want);
    nlog = 0U;
    port.config_ack(port.ctx, &ack);                            /* no second answer */
    assert_int_equal(first_write_in(0x40006580U, 0x400065AFU), -1);
}

static void test_can_config_bad_frames(void **state)
{
    cs_tx_t tx;
    cs_can_frame_t f, bad;
    hal_config_req_t req;
    (void)state;
    cs_tx_init(&tx);
    assert_int_equal(cs_enc_ecu_config(&tx, &cfg_ref, &f), CS_FR_OK);
    bad = f;
    bad.data[2] ^= 0x01U;                                       /* CRC no longer matches */
    can_push(&bad);
    f4_hal_background(&board);
    assert_false(port.config_request(port.ctx, &req));
    assert_int_equal(can_fifo_n, 0U);                           /* released all the same */
    assert_int_equal(board.can.rx.counts[CS_MSG_ECU_CONFIG].bad_crc, 1U);
    can_push(&f);                                               /* the good one */
    can_push(&f);                                               /* its repeat (counter) */
    f4_hal_background(&board);
    assert_int_equal(can_fifo_n, 1U);                           /* one request a slot */
    f4_hal_background(&board);                                  /* slot full: FIFO kept */
    assert_int_equal(can_fifo_n, 1U);
    assert_true(port.config_request(port.ctx, &req));
    f4_hal_background(&board);
    assert_int_equal(can_fifo_n, 0U);
    assert_false(port.config_request(port.ctx, &req));
    assert_int_equal(board.can.rx.counts[CS_MSG_ECU_CONFIG].repeated, 1U);
    assert_int_equal(board.can.rx_frames, 3U);
}

/* Frames the contract does not carry are rejected by kind or length and released, never
 * handed over, even with a valid ECU_CONFIG payload: RM0090 32.9.5 CAN_RIxR IDE (bit 2:
 * EXID in 31:3) and RTR (bit 1), CAN_RDTxR DLC 7. */
static void test_can_rx_kind_and_dlc(void **state)
{
    cs_tx_t tx;
    cs_can_frame_t f;
    hal_config_req_t req;
    (void)state;
    cs_tx_init(&tx);
    assert_int_equal(cs_enc_ecu_config(&tx, &cfg_ref, &f), CS_FR_OK);
    can_push(&f);
    can_fifo[0].ri = ((uint32_t)DBC_ECU_CONFIG << 21) | (1U << 2);  /* 29-bit, same top bits */
    can_push(&f);
    can_fifo[1].ri |= 1U << 1;                                      /* remote frame */
    can_push(&f);
    can_fifo[2].rdt = 7U;                                           /* DLC 7 */
    f4_hal_background(&board);
    assert_int_equal(can_fifo_n, 0U);                               /* all three released */
    assert_false(port.config_request(port.ctx, &req));
    assert_int_equal(board.can.rx.bad_kind, 2U);
    assert_int_equal(board.can.rx.counts[CS_MSG_ECU_CONFIG].bad_dlc, 1U);
    assert_int_equal(board.can.rx_frames, 3U);
}

/* Up to three frames a pass: two bad ones ahead of a good one do not delay it. */
static void test_can_rx_drains_to_the_request(void **state)
{
    cs_tx_t tx;
    cs_can_frame_t f, bad;
    hal_config_req_t req;
    (void)state;
    cs_tx_init(&tx);
    assert_int_equal(cs_enc_ecu_config(&tx, &cfg_ref, &f), CS_FR_OK);
    bad = f;
    bad.data[7] ^= 0xFFU;                                           /* CRC wrong */
    can_push(&bad);
    can_push(&bad);
    can_push(&f);
    f4_hal_background(&board);
    assert_int_equal(can_fifo_n, 0U);
    assert_true(port.config_request(port.ctx, &req));
    assert_false(req.malformed);
    assert_int_equal(board.can.rx.counts[CS_MSG_ECU_CONFIG].bad_crc, 2U);
}

/* A CRC-valid ECU_CONFIG with a value outside its DBC range (MODE raw 7, range 0..4) is
 * handed over as malformed, so the ECU answers it and never applies it. */
static void test_can_config_out_of_range(void **state)
{
    cs_tx_t tx;
    cs_can_frame_t f;
    hal_config_req_t req;
    (void)state;
    cs_tx_init(&tx);
    assert_int_equal(cs_enc_ecu_config(&tx, &cfg_ref, &f), CS_FR_OK);
    f.data[0] = (uint8_t)(f.data[0] | 0x07U);                       /* MODE: bits 0..2 */
    cs_frame_seal(&f);
    can_push(&f);
    f4_hal_background(&board);
    assert_int_equal(can_fifo_n, 0U);
    assert_true(port.config_request(port.ctx, &req));
    assert_true(req.malformed);
    assert_int_equal(board.can.rx.counts[CS_MSG_ECU_CONFIG].out_of_range, 1U);
    assert_false(port.config_request(port.ctx, &req));              /* once */
}

static void test_can_fifo_overrun(void **state)
{
    hal_config_req_t req;
    (void)state;
    can_fovr = 1;
    nlog = 0U;
    f4_hal_background(&board);
    assert_false(port.config_request(port.ctx, &req));
    assert_int_equal(board.can.rx_overruns, 1U);
    assert_int_equal(can_fovr, 0);                              /* cleared by writing 1 */
    assert_true(first_write(CAN1_RF0R, 1U << 4, 1U << 4, 0) >= 0);
    f4_hal_background(&board);
    assert_false(port.config_request(port.ctx, &req));
    assert_int_equal(board.can.rx_overruns, 1U);
}

static void test_can_error_states(void **state)
{
    hal_diag_t d = { 0 };
    (void)state;
    valid_diag(&d);
    poke(CAN1_ESR, (96U << 16) | 2U | 1U);                      /* TEC 96 error passive */
    port.diag_publish(port.ctx, &d);
    assert_true(board.can.error_passive);
    assert_false(board.can.bus_off);
    assert_int_equal(board.can.error_passive_events, 1U);
    poke(CAN1_ESR, (255U << 16) | 4U | 2U | 1U);                /* bus-off */
    port.diag_publish(port.ctx, &d);
    port.diag_publish(port.ctx, &d);
    assert_true(board.can.bus_off);
    assert_int_equal(board.can.bus_off_events, 1U);             /* one transition */
    assert_int_equal(board.can.error_passive_events, 1U);
    poke(CAN1_ESR, 0U);                                         /* ABOM recovered */
    port.diag_publish(port.ctx, &d);
    assert_false(board.can.bus_off);
    assert_false(board.can.error_passive);
    poke(CAN1_ESR, 4U | 2U);
    port.diag_publish(port.ctx, &d);
    assert_int_equal(board.can.bus_off_events, 2U);
    assert_int_equal(board.can.esr, 6U);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clock_hse_pll),
        cmocka_unit_test(test_clock_hse_timeout_runs_pll_from_hsi),
        cmocka_unit_test(test_clock_all_timeouts_stay_on_hsi),
        cmocka_unit_test(test_clock_switch_timeout),
        cmocka_unit_test(test_clock_flash_latency_timeout_stays_on_hsi),
        cmocka_unit_test(test_peripheral_clock_before_registers),
        cmocka_unit_test_setup(test_ticks_start_phase, setup_board),
        cmocka_unit_test(test_adc_config),
        cmocka_unit_test_setup(test_adc_fresh_then_stale, setup_board),
        cmocka_unit_test_setup(test_adc_torn_scan_is_stale, setup_board),
        cmocka_unit_test_setup(test_adc_overrun_rearms, setup_board),
        cmocka_unit_test_setup(test_adc_dma_error_rearms, setup_board),
        cmocka_unit_test(test_adc_dma_disable_timeout),
        cmocka_unit_test_setup(test_null_arguments, setup_board),
        cmocka_unit_test_setup(test_driver_codes, setup_board),
        cmocka_unit_test(test_dac_zero_before_enable),
        cmocka_unit_test(test_dac_buffers_off),
        cmocka_unit_test(test_dac_pins_analog_before_enable),
        cmocka_unit_test(test_tim2_update_before_adc_on),
        cmocka_unit_test(test_watchdog_start_and_kick),
        cmocka_unit_test(test_watchdog_update_timeout),
        cmocka_unit_test_setup(test_fault_outputs_zero, setup_board),
        cmocka_unit_test(test_board_layout),
        cmocka_unit_test_setup(test_diag_publish, setup_board),
        cmocka_unit_test(test_can_clock_and_pins),
        cmocka_unit_test(test_can_init_handshake),
        cmocka_unit_test(test_can_init_timeout),
        cmocka_unit_test(test_can_sync_timeout),
        cmocka_unit_test(test_can_bit_timing),
        cmocka_unit_test(test_can_filters),
        cmocka_unit_test_setup(test_can_tx_status_and_mailboxes, setup_board),
        cmocka_unit_test_setup(test_can_config_round_trip, setup_board),
        cmocka_unit_test_setup(test_can_config_bad_frames, setup_board),
        cmocka_unit_test_setup(test_can_rx_kind_and_dlc, setup_board),
        cmocka_unit_test_setup(test_can_rx_drains_to_the_request, setup_board),
        cmocka_unit_test_setup(test_can_config_out_of_range, setup_board),
        cmocka_unit_test_setup(test_can_fifo_overrun, setup_board),
        cmocka_unit_test_setup(test_can_error_states, setup_board),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
