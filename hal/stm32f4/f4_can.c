/* SPDX-License-Identifier: Apache-2.0 */
/* f4_can.c — bxCAN1 for the ECU (f4_can.h; registers: f4_regs.h; RM0090 ch. 32). */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "cs_frames.h"
#include "cabsusp.h"
#include "f4_can.h"
#include "f4_hal.h"
#include "f4_regs.h"

static bool f4_can_wait(uint32_t mask, uint32_t want);
static void f4_can_filters(void);
static uint32_t f4_can_btr(bool pll);

/* An 11-bit data-frame ID in a 16-bit filter slot (RTR = 0, IDE = 0: only standard data
 * frames of exactly that ID pass). */
#define F4_CAN_SLOT(id) (((uint32_t)(id) & CS_CAN_SFF_MASK) << F4X_CAN_FILTER16_STID_POS)
#define F4_CAN_PAIR(lo, hi) (F4_CAN_SLOT(lo) | (F4_CAN_SLOT(hi) << 16U))
/* Banks 0 (ECU_CONFIG in all four slots) and 1 (SENSOR_A, SENSOR_B: the MCU-in-the-loop
 * build's; written, not activated). IDs from the DBC's generated codec. */
#define F4_CAN_BANKS_LIST   (F4_CAN1_FM1R_FBM0 | F4_CAN1_FM1R_FBM1)
#define F4_CAN_BANKS_ACTIVE F4_CAN1_FA1R_FACT0
#define F4_CAN_MAILBOXES    3U
#define F4_CAN_FIFO_DEPTH   3U

/* Poll MSR until (MSR & mask) == want, at most F4_CLOCK_TIMEOUT_POLLS reads. */
static bool f4_can_wait(uint32_t mask, uint32_t want)
{
    uint32_t n;
    bool ok = false;

    for (n = 0U; (n < F4_CLOCK_TIMEOUT_POLLS) && !ok; n++) {
        ok = ((f4_reg_read(F4_CAN1_MSR) & mask) == want);
    }
    return ok;
}

static uint32_t f4_can_btr(bool pll)
{
    uint32_t brp = F4_CAN_HSI_BRP;
    uint32_t bs1 = F4_CAN_HSI_BS1;
    uint32_t bs2 = F4_CAN_HSI_BS2;
    const uint32_t sjw = F4_CAN_SJW;

    if (pll) {
        brp = F4_CAN_PLL_BRP;
        bs1 = F4_CAN_PLL_BS1;
        bs2 = F4_CAN_PLL_BS2;
    }
    return ((brp - 1U) << F4_CAN1_BTR_BRP_POS) | ((bs1 - 1U) << F4_CAN1_BTR_TS1_POS) |
           ((bs2 - 1U) << F4_CAN1_BTR_TS2_POS) | ((sjw - 1U) << F4_CAN1_BTR_SJW_POS);
}

/* Filter init mode, banks written while inactive, then activated (RM0090 32.7.4). CAN2SB
 * (the CAN1/CAN2 bank split) keeps its reset value: banks 0..13 are CAN1's. */
static void f4_can_filters(void)
{
    f4_reg_write(F4_CAN1_FMR, f4_reg_read(F4_CAN1_FMR) | F4_CAN1_FMR_FINIT);
    f4_reg_write(F4_CAN1_FA1R, 0U);
    f4_reg_write(F4_CAN1_FM1R, F4_CAN_BANKS_LIST);   /* identifier list            */
    f4_reg_write(F4_CAN1_FS1R, 0U);                  /* 16-bit scale: 4 IDs a bank */
    f4_reg_write(F4_CAN1_FFA1R, 0U);                 /* all to FIFO0               */
    f4_reg_write(F4_CAN1_F0R1, F4_CAN_PAIR(CABSUSP_ECU_CONFIG_FRAME_ID,
                                           CABSUSP_ECU_CONFIG_FRAME_ID));
    f4_reg_write(F4_CAN1_F0R2, F4_CAN_PAIR(CABSUSP_ECU_CONFIG_FRAME_ID,
                                           CABSUSP_ECU_CONFIG_FRAME_ID));
    f4_reg_write(F4_CAN1_F1R1, F4_CAN_PAIR(CABSUSP_SENSOR_A_FRAME_ID,
                                           CABSUSP_SENSOR_B_FRAME_ID));
    f4_reg_write(F4_CAN1_F1R2, F4_CAN_PAIR(CABSUSP_SENSOR_A_FRAME_ID,
                                           CABSUSP_SENSOR_B_FRAME_ID));
    f4_reg_write(F4_CAN1_FA1R, F4_CAN_BANKS_ACTIVE);
    f4_reg_write(F4_CAN1_FMR, f4_reg_read(F4_CAN1_FMR) & ~F4_CAN1_FMR_FINIT);
}

void f4_can_init(f4_can_t *can, bool pll)
{
    uint32_t v;

    can->state = F4_CAN_OFF;
    can->timeouts = 0U;
    can->rx_frames = 0U;
    can->rx_overruns = 0U;
    can->tx_frames = 0U;
    can->tx_full = 0U;
    can->tx_not_running = 0U;
    can->tx_encode_errors = 0U;
    can->bus_off_events = 0U;
    can->error_passive_events = 0U;
    can->esr = 0U;
    can->bus_off = false;
    can->error_passive = false;
    can->cfg_pending = false;
    can->cfg_in_malformed = false;
    can->cfg_in.req_id = 0U;
    can->cfg_awaiting = false;
    can->cfg_req_id = 0U;
    cs_rx_init(&can->rx, (uint32_t)CS_RX_SUB(CS_MSG_ECU_CONFIG));
    cs_tx_init(&can->tx);

    /* Clocks before the registers (writes to an unclocked peripheral are lost): the pins'
     * port first, so CAN1 never runs with its TX pin not yet on the transceiver. */
    f4_reg_write(F4_RCC_AHB1ENR, f4_reg_read(F4_RCC_AHB1ENR) | F4_RCC_AHB1ENR_GPIODEN);
    /* PD0 = CAN1_RX, PD1 = CAN1_TX: AF9 selected before the pins leave input mode. */
    v = f4_reg_read(F4_GPIOD_AFRL) & ~(F4_GPIOD_AFRL_AFRL0 | F4_GPIOD_AFRL_AFRL1);
    f4_reg_write(F4_GPIOD_AFRL, v | ((uint32_t)F4_GPIOD_AFRL_AFRL0_AF9 << F4_GPIOD_AFRL_AFRL0_POS) |
                                ((uint32_t)F4_GPIOD_AFRL_AFRL1_AF9 << F4_GPIOD_AFRL_AFRL1_POS));
    f4_reg_write(F4_GPIOD_OSPEEDR, f4_reg_read(F4_GPIOD_OSPEEDR) |
                 ((uint32_t)F4_GPIOD_OSPEEDR_OSPEEDR1_MEDIUM << F4_GPIOD_OSPEEDR_OSPEEDR1_POS));
    v = f4_reg_read(F4_GPIOD_MODER) & ~(F4_GPIOD_MODER_MODER0 | F4_GPIOD_MODER_MODER1);
    f4_reg_write(F4_GPIOD_MODER, v |
                 ((uint32_t)F4_GPIOD_MODER_MODER0_AF << F4_GPIOD_MODER_MODER0_POS) |
                 ((uint32_t)F4_GPIOD_MODER_MODER1_AF << F4_GPIOD_MODER_MODER1_POS));
    f4_reg_write(F4_RCC_APB1ENR, f4_reg_read(F4_RCC_APB1ENR) | F4_RCC_APB1ENR_CAN1EN);

    /* Out of sleep (the reset state) into initialisation: INAK = 1, SLAK = 0. */
    f4_reg_write(F4_CAN1_MCR, F4_CAN1_MCR_INRQ);
    if (!f4_can_wait(F4_CAN1_MSR_INAK | F4_CAN1_MSR_SLAK, F4_CAN1_MSR_INAK)) {
        can->timeouts++;
        can->state = F4_CAN_INIT_TIMEOUT;
    } else {
        f4_reg_write(F4_CAN1_BTR, f4_can_btr(pll));   /* normal mode: no loop-back, no silent */
        /* ABOM: the controller leaves bus-off by itself after 128 x 11 recessive bits;
         * NART 0: automatic retransmission; RFLM 0: an overrun keeps the newest frame;
         * TXFP 0: mailboxes leave by identifier priority, as on the bus. */
        f4_reg_write(F4_CAN1_MCR, F4_CAN1_MCR_INRQ | F4_CAN1_MCR_ABOM);
        f4_can_filters();
        f4_reg_write(F4_CAN1_MCR, F4_CAN1_MCR_ABOM);
        if (!f4_can_wait(F4_CAN1_MSR_INAK, 0U)) {
            can->timeouts++;
            can->state = F4_CAN_SYNC_TIMEOUT;
        } else {
            can->state = F4_CAN_RUNNING;
        }
    }
}

bool f4_can_send(f4_can_t *can, const cs_can_frame_t *f)
{
    static const uint32_t tme[F4_CAN_MAILBOXES] = {
        F4_CAN1_TSR_TME0, F4_CAN1_TSR_TME1, F4_CAN1_TSR_TME2
    };
    bool sent = false;

    if ((can == NULL) || (f == NULL)) {
        /* nothing to send */
    } else if ((can->state != F4_CAN_RUNNING) && (can->state != F4_CAN_SYNC_TIMEOUT)) {
        can->tx_not_running++;
    } else {
        const uint32_t tsr = f4_reg_read(F4_CAN1_TSR);
        const uint32_t len = (f->len > CS_CAN_MAX_LEN) ? CS_CAN_MAX_LEN : (uint32_t)f->len;
        uint32_t mb = F4_CAN_MAILBOXES;
        uint32_t i;

        for (i = F4_CAN_MAILBOXES; i > 0U; i--) {       /* lowest empty mailbox wins */
            if ((tsr & tme[i - 1U]) != 0U) {
                mb = i - 1U;
            }
        }
        if (mb == F4_CAN_MAILBOXES) {
            can->tx_full++;
        } else {
            const uint32_t off = mb * F4X_CAN_MB_STRIDE;
            f4_reg_write(F4_CAN1_TDT0R + off, len & F4_CAN1_TDT0R_DLC);
            f4_reg_write(F4_CAN1_TDL0R + off, (uint32_t)f->data[0] |
                                              ((uint32_t)f->data[1] << 8U) |
                                              ((uint32_t)f->data[2] << 16U) |
                                              ((uint32_t)f->data[3] << 24U));
            f4_reg_write(F4_CAN1_TDH0R + off, (uint32_t)f->data[4] |
                                              ((uint32_t)f->data[5] << 8U) |
                                              ((uint32_t)f->data[6] << 16U) |
                                              ((uint32_t)f->data[7] << 24U));
            /* TXRQ last: the mailbox is the hardware's from this write on. */
            f4_reg_write(F4_CAN1_TI0R + off, ((f->id & CS_CAN_SFF_MASK) << F4_CAN1_TI0R_STID_POS) |
                                             F4_CAN1_TI0R_TXRQ);
            can->tx_frames++;
            sent = true;
        }
    }
    return sent;
}

bool f4_can_rx_overrun(f4_can_t *can)
{
    bool ovr = false;

    if ((can != NULL) && (can->state != F4_CAN_OFF) && (can->state != F4_CAN_INIT_TIMEOUT) &&
        ((f4_reg_read(F4_CAN1_RF0R) & F4_CAN1_RF0R_FOVR0) != 0U)) {
        can->rx_overruns++;
        f4_reg_write(F4_CAN1_RF0R, F4_CAN1_RF0R_FOVR0);    /* rc_w1 */
        ovr = true;
    }
    return ovr;
}

bool f4_can_pending(const f4_can_t *can)
{
    return (can != NULL) && (can->state != F4_CAN_OFF) && (can->state != F4_CAN_INIT_TIMEOUT) &&
           ((f4_reg_read(F4_CAN1_RF0R) & F4_CAN1_RF0R_FMP0) != 0U);
}

bool f4_can_read(f4_can_t *can, cs_can_frame_t *f)
{
    bool got = false;

    if ((f != NULL) && f4_can_pending(can)) {
        const uint32_t ri = f4_reg_read(F4_CAN1_RI0R);
        const uint32_t dlc = f4_reg_read(F4_CAN1_RDT0R) & F4_CAN1_RDT0R_DLC;
        const uint32_t lo = f4_reg_read(F4_CAN1_RDL0R);
        const uint32_t hi = f4_reg_read(F4_CAN1_RDH0R);

        f4_reg_write(F4_CAN1_RF0R, F4_CAN1_RF0R_RFOM0);    /* release the mailbox */
        can->rx_frames++;
        f->flags = 0U;
        if ((ri & F4_CAN1_RI0R_IDE) != 0U) {
            f->id = (ri >> F4_CAN1_RI0R_EXID_POS) & CS_CAN_EFF_MASK;
            f->flags |= (uint8_t)CS_CAN_FLAG_EFF;
        } else {
            f->id = (ri >> F4_CAN1_RI0R_STID_POS) & CS_CAN_SFF_MASK;
        }
        if ((ri & F4_CAN1_RI0R_RTR) != 0U) {
            f->flags |= (uint8_t)CS_CAN_FLAG_RTR;
        }
        f->len = (uint8_t)dlc;    /* 0..15: > 8 is refused by the receiver */
        f->data[0] = (uint8_t)(lo & 0xFFU);
        f->data[1] = (uint8_t)((lo >> 8U) & 0xFFU);
        f->data[2] = (uint8_t)((lo >> 16U) & 0xFFU);
        f->data[3] = (uint8_t)((lo >> 24U) & 0xFFU);
        f->data[4] = (uint8_t)(hi & 0xFFU);
        f->data[5] = (uint8_t)((hi >> 8U) & 0xFFU);
        f->data[6] = (uint8_t)((hi >> 16U) & 0xFFU);
        f->data[7] = (uint8_t)((hi >> 24U) & 0xFFU);
        got = true;
    }
    return got;
}

void f4_can_receive(f4_can_t *can)
{
    bool got = false;
    uint32_t n;
    cs_can_frame_t f;

    if ((can != NULL) && !can->cfg_pending) {
        (void)f4_can_rx_overrun(can);
        for (n = 0U; (n < F4_CAN_FIFO_DEPTH) && !got && f4_can_read(can, &f); n++) {
            cs_rx_msg_t m;
            const cs_rx_verdict_t v = cs_rx_frame(&can->rx, &f, &m);

            if (((v == CS_RX_OK) || (v == CS_RX_OK_GAP)) && (m.msg == CS_MSG_ECU_CONFIG)) {
                can->cfg_in = m.u.ecu_config;
                can->cfg_in_malformed = false;
                got = true;
            } else if ((v == CS_RX_E_RANGE) && (f.id == CS_CAN_ID_ECU_CONFIG) &&
                       ((f.flags & CS_CAN_FLAG_EFF) == 0U)) {
                can->cfg_in = m.u.ecu_config;
                can->cfg_in_malformed = true;
                got = true;
            } else {
                /* rejected: counted by the receiver under its one reason */
            }
        }
        /* Volatile stores stay in program order: the slot is full only after it is
         * written (one core; the tick sees this core's stores in order). */
        if (got) {
            can->cfg_pending = true;
        }
    }
}

void f4_can_enable_sensors(f4_can_t *can)
{
    if ((can != NULL) && (can->state != F4_CAN_OFF) && (can->state != F4_CAN_INIT_TIMEOUT)) {
        /* Bank 1's registers were written by the set-up and are not touched; FA1R under
         * FINIT as there (RM0090 32.9.4), reception pauses for these three writes. */
        f4_reg_write(F4_CAN1_FMR, f4_reg_read(F4_CAN1_FMR) | F4_CAN1_FMR_FINIT);
        f4_reg_write(F4_CAN1_FA1R, f4_reg_read(F4_CAN1_FA1R) | F4_CAN1_FA1R_FACT1);
        f4_reg_write(F4_CAN1_FMR, f4_reg_read(F4_CAN1_FMR) & ~F4_CAN1_FMR_FINIT);
    }
}

bool f4_can_take_config(f4_can_t *can, cs_ecu_config_t *cfg, bool *malformed)
{
    bool got = false;

    if ((can != NULL) && (cfg != NULL) && (malformed != NULL) && can->cfg_pending) {
        *cfg = can->cfg_in;
        *malformed = can->cfg_in_malformed;
        can->cfg_pending = false;
        got = true;
    }
    return got;
}

void f4_can_status(f4_can_t *can)
{
    if (can != NULL) {
        const uint32_t esr = f4_reg_read(F4_CAN1_ESR);
        const bool boff = ((esr & F4_CAN1_ESR_BOFF) != 0U);
        const bool epv = ((esr & F4_CAN1_ESR_EPVF) != 0U);

        if (boff && !can->bus_off) {
            can->bus_off_events++;
        }
        if (epv && !can->error_passive) {
            can->error_passive_events++;
        }
        can->esr = esr;
        can->bus_off = boff;
        can->error_passive = epv;
        /* The INRQ clear of f4_can_init() stays requested: the hardware joins once it sees
         * 11 recessive bits, possibly long after the boot-time wait gave up. */
        if ((can->state == F4_CAN_SYNC_TIMEOUT) &&
            ((f4_reg_read(F4_CAN1_MSR) & F4_CAN1_MSR_INAK) == 0U)) {
            can->state = F4_CAN_RUNNING;
        }
    }
}
