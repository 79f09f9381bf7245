// SPDX-License-Identifier: Apache-2.0
// test_f4_mil.cpp — the MCU-in-the-loop port (hal/stm32f4/f4_mil.c) at register level,
// behind a fake register file (this file implements f4_reg_read/f4_reg_write/f4_ram_addr
// in place of f4_mmio.c), with f4_hal.c and f4_can.c compiled with the firmware warning
// set. The fake's bxCAN1: INAK following INRQ; a receive FIFO0 of three frames that RFOM0
// pops and that a fourth frame overruns (FOVR0; RFLM = 0: the newest replaces the last,
// RM0090 32.7.5); transmit mailboxes that send at once (TXRQ: the frame is logged, the
// mailbox empty again) unless held busy. Mailbox and FIFO layouts are RM0090 32.9.3's,
// written out here; frames come from the contract library (can/cs_frames.h), the plant
// side's cs_enc_sample() among them.
//
// The reference for the whole chain is the host ECU node (hil/node/ecu_node.cpp, lockstep,
// the firmware behind hal/host): the same frames into both, the same frames must come out
// of both, byte for byte (the DAMPER_CMD currents first of all), with faults in the stream;
// and the closed loop with the lockstep plant node (hil/node/plant_node.cpp, as
// `cabsusp-plant hil` runs it) on an in-process bus: the board in place of the host node
// gives the same bus.log and trace.csv, byte for byte.
//   test_f4_mil ADC_CSV OUT_DIR   (tests/vectors/adc_road.csv: six counts per row, a road
//                                  trace; OUT_DIR: the closed loops' files)
#include <array>
#include <atomic>
#include <iterator>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <filesystem>

#include "cabsusp/hil/ecu_node.hpp"
#include "cabsusp/hil/plant_node.hpp"
#include "cabsusp/hil/transport.hpp"
#include "cabsusp/plant/params.hpp"
#include "cabsusp/plant/scenario.hpp"

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
#include "ecu.h"
#include "f4_hal.h"
#include "f4_can.h"
#include "f4_mil.h"
#include "f4_regs.h"
#include "cs_frames.h"
#include "config.h"
}


namespace {

// ---- the fake register file -------------------------------------------------------
constexpr std::uint32_t RCC_CR = 0x40023800U, RCC_CFGR = 0x40023808U;
constexpr std::uint32_t CAN1_MCR = 0x40006400U, CAN1_MSR = 0x40006404U, CAN1_TSR = 0x40006408U;
constexpr std::uint32_t CAN1_RF0R = 0x4000640CU, CAN1_FMR = 0x40006600U, CAN1_FA1R = 0x4000661CU;
constexpr std::uint32_t CAN1_RI0R = 0x400065B0U, CAN1_RDH0R = 0x400065BCU;
constexpr std::uint32_t CAN1_TI0R = 0x40006580U;   // mailbox n at + 0x10 n: TIR TDTR TDLR TDHR
constexpr std::uint32_t IWDG_KR = 0x40003000U;
constexpr std::uint32_t DAC_DHR12R1 = 0x40007408U, DAC_DHR12R2 = 0x40007414U;

struct RxMb {
  std::uint32_t ri, rdt, rdl, rdh;
};

std::map<std::uint32_t, std::uint32_t> regs;
std::vector<std::pair<std::uint32_t, std::uint32_t>> wlog;   // every write, in order
std::deque<RxMb> fifo;                                        // FIFO0, at most 3
bool fovr = false;
bool tx_busy = false;                                         // mailboxes held full
bool can_acks = true;                                         // false: INAK never comes
std::vector<cs_can_frame_t> sent;                             // frames the mailboxes sent

void reset_fake() {
  regs.clear();
  wlog.clear();
  fifo.clear();
  fovr = false;
  tx_busy = false;
  can_acks = true;
  sent.clear();
  regs[CAN1_MCR] = 0x00010002U;    // reset values: SLEEP, DBF
  regs[CAN1_FMR] = 0x2A1C0E01U;    // FINIT, CAN2SB 14
}

// One frame arrives (RM0090 32.9.3: RIxR STID 31:21 / EXID 31:3, IDE 2, RTR 1; RDTxR DLC;
// RDLxR/RDHxR the data, byte 0 lowest).
void arrive(const cs_can_frame_t& f) {
  RxMb m{};
  m.ri = (f.flags & CS_CAN_FLAG_EFF) ? ((f.id << 3) | 4U) : (f.id << 21);
  if (f.flags & CS_CAN_FLAG_RTR) m.ri |= 2U;
  m.rdt = f.len;
  m.rdl = f.data[0] | (std::uint32_t{f.data[1]} << 8) | (std::uint32_t{f.data[2]} << 16) |
          (std::uint32_t{f.data[3]} << 24);
  m.rdh = f.data[4] | (std::uint32_t{f.data[5]} << 8) | (std::uint32_t{f.data[6]} << 16) |
          (std::uint32_t{f.data[7]} << 24);
  if (fifo.size() == 3U) {
    fifo.back() = m;               // RFLM = 0: the last message is overwritten
    fovr = true;
  } else {
    fifo.push_back(m);
  }
}

cs_can_frame_t mailbox_frame(std::uint32_t n) {
  const std::uint32_t b = CAN1_TI0R + 0x10U * n;
  cs_can_frame_t f{};
  f.id = regs[b] >> 21;
  f.len = static_cast<std::uint8_t>(regs[b + 4U] & 0xFU);
  for (unsigned i = 0; i < 4; ++i) {
    f.data[i] = static_cast<std::uint8_t>(regs[b + 8U] >> (8 * i));
    f.data[4 + i] = static_cast<std::uint8_t>(regs[b + 12U] >> (8 * i));
  }
  return f;
}

}  // namespace

extern "C" std::uint32_t f4_reg_read(std::uint32_t addr) {
  std::uint32_t v = regs[addr];
  if (addr == RCC_CR) {                       // RDY bits follow ON bits (HSE 16/17, PLL 24/25)
    v = (v & ~((1U << 17) | (1U << 25))) | ((v & (1U << 16)) << 1) | ((v & (1U << 24)) << 1);
  } else if (addr == RCC_CFGR) {              // SWS (3:2) follows SW (1:0)
    v = (v & ~0xCU) | ((v & 3U) << 2);
  } else if (addr == CAN1_MSR) {              // INAK (0) follows MCR.INRQ
    v = can_acks ? (regs[CAN1_MCR] & 1U) : 0U;
  } else if (addr == CAN1_TSR) {              // TME0..2 (26..28)
    v = tx_busy ? 0U : (7U << 26);
  } else if (addr == CAN1_RF0R) {             // FMP0 (1:0), FOVR0 (4)
    v = static_cast<std::uint32_t>(fifo.size()) | (fovr ? (1U << 4) : 0U);
  } else if (addr >= CAN1_RI0R && addr <= CAN1_RDH0R) {
    if (fifo.empty()) return 0U;
    const RxMb& m = fifo.front();
    v = addr == CAN1_RI0R ? m.ri : addr == CAN1_RI0R + 4U ? m.rdt : addr == CAN1_RI0R + 8U ? m.rdl : m.rdh;
  }
  return v;
}

extern "C" void f4_reg_write(std::uint32_t addr, std::uint32_t value) {
  wlog.emplace_back(addr, value);
  if (addr == CAN1_RF0R) {                    // RFOM0 (5) pops, FOVR0 rc_w1
    if ((value & (1U << 5)) && !fifo.empty()) fifo.pop_front();
    if (value & (1U << 4)) fovr = false;
    return;
  }
  regs[addr] = value;
  for (std::uint32_t n = 0; n < 3U; ++n) {    // TXRQ (0) of TIxR: sent at once
    if (addr == CAN1_TI0R + 0x10U * n && (value & 1U)) sent.push_back(mailbox_frame(n));
  }
}

extern "C" std::uint32_t f4_ram_addr(const volatile std::uint16_t* buf) {
  (void)buf;
  return 0x20000100U;
}

extern "C" void f4_wait_for_interrupt(void) {}

namespace {

f4_hal_board_t board;
f4_mil_t mil;
hal_port_t port;
const char* g_csv = nullptr;
std::filesystem::path g_dir;

void setup() {
  reset_fake();
  f4_hal_board_init(&board);
  f4_mil_init(&mil, &port, &board);
  assert_int_equal(board.can.state, F4_CAN_RUNNING);
}

int setup_mil(void** state) {
  (void)state;
  setup();
  return 0;
}

cs_can_frame_t sensor(int half, std::uint8_t seq, const std::uint16_t c[6]) {
  cs_can_frame_t a{}, b{};
  assert_int_equal(cs_enc_sample(seq, c, &a, &b), CS_FR_OK);
  return half == 0 ? a : b;
}

// The counts of sample seq in a test: distinct per channel and per sample.
void counts_of(std::uint8_t seq, std::uint16_t c[6]) {
  for (unsigned ch = 0; ch < 6; ++ch) c[ch] = static_cast<std::uint16_t>(1000U * (ch + 1U) + seq);
}

// Background passes until nothing is due; returns what they asked for, in order.
std::vector<std::uint32_t> drain() {
  std::vector<std::uint32_t> what;
  for (;;) {
    const std::uint32_t w = f4_mil_poll(&mil);
    if (w != F4_MIL_IDLE) {                  // the caller runs it (adc_read, config_request)
      what.push_back(w);
      return what;
    }
    if (mil.ring_count == 0U && fifo.empty()) return what;
  }
}

// ---- filters and DACs -----------------------------------------------------------------

void test_mil_filters(void** state) {
  (void)state;
  reset_fake();
  f4_hal_board_init(&board);
  assert_int_equal(regs[CAN1_FA1R], 1U);                      // plain image: bank 0 only
  const std::size_t before = wlog.size();
  f4_mil_init(&mil, &port, &board);
  assert_int_equal(regs[CAN1_FA1R], 3U);                      // banks 0 and 1 (SENSOR_A/B)
  int finit = -1, fa = -1, finit_off = -1;
  for (std::size_t i = before; i < wlog.size(); ++i) {
    if (wlog[i].first == CAN1_FMR && (wlog[i].second & 1U) && finit < 0) finit = static_cast<int>(i);
    if (wlog[i].first == CAN1_FA1R) fa = static_cast<int>(i);
    if (wlog[i].first == CAN1_FMR && !(wlog[i].second & 1U) && fa >= 0) finit_off = static_cast<int>(i);
  }
  assert_true(finit >= 0 && fa > finit && finit_off > fa);    // under FINIT
  assert_int_equal(regs[CAN1_FMR] & 0x3F00U, 14U << 8);       // CAN2SB kept
  // CAN never initialised (qemu: no INAK): no filter written, FIFO0 never read
  reset_fake();
  can_acks = false;
  f4_hal_board_init(&board);
  assert_int_equal(board.can.state, F4_CAN_INIT_TIMEOUT);
  wlog.clear();
  f4_mil_init(&mil, &port, &board);
  std::uint16_t c[6];
  counts_of(0, c);
  arrive(sensor(0, 0, c));                                    // what the registers would show
  fovr = true;
  assert_int_equal(f4_mil_poll(&mil), F4_MIL_IDLE);
  for (const auto& w : wlog) assert_true(w.first < 0x40006400U || w.first > 0x400067FFU);
  assert_int_equal(board.can.rx_frames, 0U);
  assert_int_equal(board.can.rx_overruns, 0U);
  assert_int_equal(mil.ring_count, 0U);
}

void test_mil_dacs_stay_zero(void** state) {
  (void)state;
  hal_diag_t d{};
  d.current_ma[0] = 1500U;
  d.current_ma[1] = 700U;
  d.m_mean_q16[0] = d.m_mean_q16[1] = 65536;
  d.m_peak_q16[0] = d.m_peak_q16[1] = 65536;
  wlog.clear();
  port.driver_write_ma(port.ctx, 0U, 1500U);
  port.driver_write_ma(port.ctx, 1U, 700U);
  port.diag_publish(port.ctx, &d);
  for (const auto& w : wlog) {
    assert_true(w.first != DAC_DHR12R1 && w.first != DAC_DHR12R2);
  }
  assert_int_equal(mil.host.current_ma[0], 1500U);            // recorded for DAMPER_CMD
  assert_int_equal(mil.host.current_ma[1], 700U);
}

// ---- receive -> sample ---------------------------------------------------------------

void test_mil_sample_from_frames(void** state) {
  (void)state;
  std::uint16_t c[6], got[6] = {0};
  counts_of(7, c);
  arrive(sensor(0, 7, c));
  assert_true(drain().empty());                               // a half: nothing due
  assert_int_equal(fifo.size(), 0U);                          // released
  arrive(sensor(1, 7, c));
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});
  // the counts as sent, raw (hal.h's left-justified 16-bit counts), all six fresh
  assert_int_equal(port.adc_read(port.ctx, got), HAL_ADC_ALL_FRESH);
  assert_memory_equal(got, c, sizeof c);
  assert_int_equal(mil.ticks, 1U);
  assert_true(drain().empty());                               // one tick per sample
  assert_int_equal(board.can.rx_frames, 2U);
  assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_A].accepted, 1U);
  assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_B].accepted, 1U);
}

void test_mil_bad_crc_is_stale(void** state) {
  (void)state;
  std::uint16_t c0[6], c1[6], got[6] = {0};
  counts_of(0, c0);
  counts_of(1, c1);
  cs_can_frame_t bad = sensor(1, 0, c0);
  bad.data[0] ^= 0x40U;                                       // CRC no longer matches
  arrive(sensor(0, 0, c0));
  arrive(bad);
  assert_true(drain().empty());
  assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_B].bad_crc, 1U);
  arrive(sensor(0, 1, c1));                                   // newer SEQ closes sample 0
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});
  assert_int_equal(port.adc_read(port.ctx, got), 0x07U);      // SENSOR_A's three only
  assert_memory_equal(got, c0, 3 * sizeof c0[0]);
  assert_int_equal(mil.host.incomplete, 1U);
}

void test_mil_repeated_counter(void** state) {
  (void)state;
  std::uint16_t c[6], got[6];
  counts_of(3, c);
  arrive(sensor(0, 3, c));
  arrive(sensor(0, 3, c));                                    // the same SEQ again
  arrive(sensor(1, 3, c));
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});
  assert_int_equal(port.adc_read(port.ctx, got), HAL_ADC_ALL_FRESH);
  assert_true(drain().empty());
  assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_A].repeated, 1U);
  assert_int_equal(mil.ticks, 1U);
}

void test_mil_missing_sample(void** state) {
  (void)state;
  std::uint16_t c[6], got[6];
  for (std::uint8_t s : {std::uint8_t{10}, std::uint8_t{12}}) {   // SEQ 11 never comes
    counts_of(s, c);
    arrive(sensor(0, s, c));
    arrive(sensor(1, s, c));
    std::vector<std::uint32_t> w = drain();
    assert_true(w == std::vector<std::uint32_t>{F4_MIL_TICK});
    if (s == 12) {
      assert_int_equal(port.adc_read(port.ctx, got), 0U);     // SEQ 11: nothing fresh
      assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});
    }
    assert_int_equal(port.adc_read(port.ctx, got), HAL_ADC_ALL_FRESH);
    assert_memory_equal(got, c, sizeof c);
  }
  assert_true(drain().empty());
  assert_int_equal(mil.ticks, 3U);
  assert_int_equal(mil.host.missing_ticks, 1U);
  assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_A].lost, 1U);
}

// A frame older than the newest of its stream (SEQ 1 after 2) is refused as late and
// counted; its sample was ticked with nothing fresh already, nothing is due.
void test_mil_late_frame(void** state) {
  (void)state;
  std::uint16_t c[6], got[6];
  for (std::uint8_t s : {std::uint8_t{0}, std::uint8_t{2}}) {
    counts_of(s, c);
    arrive(sensor(0, s, c));
    arrive(sensor(1, s, c));
    while (!drain().empty()) (void)port.adc_read(port.ctx, got);
  }
  assert_int_equal(mil.ticks, 3U);                            // 0, 1 (missing), 2
  counts_of(1, c);
  arrive(sensor(0, 1, c));
  assert_true(drain().empty());
  assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_A].late, 1U);
  assert_int_equal(mil.ticks, 3U);
}

void test_mil_fifo_overrun(void** state) {
  (void)state;
  std::uint16_t c[6], got[6];
  counts_of(0, c);
  arrive(sensor(0, 0, c));
  arrive(sensor(1, 0, c));
  counts_of(1, c);
  arrive(sensor(0, 1, c));
  arrive(sensor(1, 1, c));                                    // 4th: overwrites SENSOR_A 1
  assert_true(fovr);
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});
  assert_int_equal(board.can.rx_overruns, 1U);
  assert_false(fovr);                                         // cleared (rc_w1)
  assert_int_equal(port.adc_read(port.ctx, got), HAL_ADC_ALL_FRESH);   // sample 0 whole
  assert_true(drain().empty());                               // 1 has its B half only
  counts_of(2, c);
  arrive(sensor(0, 2, c));
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});
  assert_int_equal(port.adc_read(port.ctx, got), 0x38U);      // SENSOR_A 1 was lost
  assert_int_equal(mil.host.incomplete, 1U);
}

// Ticks not run while frames keep coming: the ring fills, then FIFO0 overruns; counted,
// and everything goes on once the ticks run.
void test_mil_ring_full(void** state) {
  (void)state;
  std::uint16_t c[6], got[6];
  counts_of(0, c);
  arrive(sensor(0, 0, c));
  arrive(sensor(1, 0, c));
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});   // due, not run
  std::uint8_t seq = 1;
  int half = 0;
  for (int pass = 0; pass < 14; ++pass) {                     // 42 frames arrive
    for (int i = 0; i < 3; ++i) {
      counts_of(seq, c);
      arrive(sensor(half, seq, c));
      if (half == 1) ++seq;
      half ^= 1;
    }
    assert_int_equal(f4_mil_poll(&mil), F4_MIL_TICK);
  }
  assert_int_equal(mil.ring_count, F4_MIL_RING);
  assert_int_equal(mil.ring_peak, F4_MIL_RING);
  assert_true(mil.ring_full > 0U);
  assert_true(board.can.rx_overruns > 0U);
  // now run every tick due: 1 + the samples whole in the ring, each one tick
  std::uint32_t ticks = 0;
  for (int guard = 0; guard < 1000; ++guard) {
    const std::uint32_t w = f4_mil_poll(&mil);
    if (w == F4_MIL_IDLE && mil.ring_count == 0U && fifo.empty()) break;
    if (w == F4_MIL_TICK) {
      (void)port.adc_read(port.ctx, got);
      ++ticks;
    }
  }
  assert_int_equal(mil.ring_count, 0U);
  assert_true(ticks >= 1U + F4_MIL_RING / 2U);                // sample 0 + the ring's pairs
  assert_int_equal(mil.ticks, ticks);
}

// ---- control -> DAMPER_CMD ------------------------------------------------------------

void test_mil_damper_cmd_mailboxes(void** state) {
  (void)state;
  std::uint16_t c[6], got[6];
  counts_of(4, c);
  arrive(sensor(0, 4, c));
  arrive(sensor(1, 4, c));
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_TICK});
  (void)port.adc_read(port.ctx, got);                         // the tick of SEQ 4
  hal_diag_t d{};
  d.current_ma[0] = 1234U;
  d.current_ma[1] = 2000U;
  d.mode = 4U;
  d.endstop_active[1] = true;
  d.failsafe_active[0] = true;
  d.m_mean_q16[0] = d.m_mean_q16[1] = 3 * 65536;
  d.m_peak_q16[0] = d.m_peak_q16[1] = 65536;
  d.peak_count[0] = 2U;
  port.diag_publish(port.ctx, &d);
  // the contract's frames from its encoder, in this order (the fake's mailbox 0 sends at
  // once): DAMPER_CMD (ID 256 in the DBC) answering SEQ 4, then ECU_STATUS (768).
  cs_tx_t tx;
  cs_tx_init(&tx);
  cs_damper_cmd_t want_cmd{};
  want_cmd.current_ma[0] = 1234U;
  want_cmd.current_ma[1] = 2000U;
  want_cmd.seq = 4U;
  want_cmd.mode = 4U;
  want_cmd.endstop[1] = true;
  want_cmd.failsafe[0] = true;
  cs_can_frame_t cmd{}, status{};
  assert_int_equal(cs_enc_damper_cmd(&tx, &want_cmd, &cmd), CS_FR_OK);
  cs_ecu_status_t s{};
  s.m_mean_q16[0] = s.m_mean_q16[1] = 3 * 65536;
  s.m_peak_q16[0] = s.m_peak_q16[1] = 65536;
  s.peaks[0] = 2U;
  assert_int_equal(cs_enc_ecu_status(&tx, &s, &status), CS_FR_OK);
  assert_int_equal(sent.size(), 2U);
  assert_int_equal(sent[0].id, 256U);
  assert_int_equal(sent[1].id, 768U);
  assert_memory_equal(sent[0].data, cmd.data, 8);
  assert_memory_equal(sent[1].data, status.data, 8);
  assert_int_equal(sent[0].len, 8U);
  assert_int_equal(board.diag_count, 1U);
  // all three mailboxes busy: both dropped and counted, nothing waits
  tx_busy = true;
  port.diag_publish(port.ctx, &d);
  assert_int_equal(sent.size(), 2U);
  assert_int_equal(board.can.tx_full, 2U);
}

void test_mil_config(void** state) {
  (void)state;
  cs_tx_t tx;
  cs_tx_init(&tx);
  const cs_ecu_config_t req = {1U, 4U, 50000U, 100U, 1500U, 1000U};
  cs_can_frame_t f{};
  assert_int_equal(cs_enc_ecu_config(&tx, &req, &f), CS_FR_OK);
  arrive(f);
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_CONFIG});
  hal_config_req_t r{};
  assert_true(port.config_request(port.ctx, &r));
  assert_int_equal(r.set.bsky_nspm, 50000U);
  hal_config_ack_t ack{};
  ack.result = 0U;
  ack.running = r.set;
  port.config_ack(port.ctx, &ack);
  assert_int_equal(sent.size(), 1U);
  assert_int_equal(sent[0].id, 513U);                         // ECU_CONFIG_ACK in the DBC
  cs_rx_t rx;
  cs_rx_init(&rx, CS_RX_SUB_PLANT);
  cs_rx_msg_t m{};
  assert_int_equal(cs_rx_frame(&rx, &sent[0], &m), CS_RX_OK);
  assert_int_equal(m.u.ecu_config_ack.req_id, 1U);
  assert_int_equal(m.u.ecu_config_ack.bsky_nspm, 50000U);
}

// A CRC-valid ECU_CONFIG outside its DBC range (MODE raw 7, range 0..4) is handed to the
// ECU as malformed: answered with a refusal, never applied.
void test_mil_config_out_of_range(void** state) {
  (void)state;
  static ecu_t ecu;
  ecu_init(&ecu, &port);
  cs_tx_t tx;
  cs_tx_init(&tx);
  const cs_ecu_config_t req = {9U, 4U, 50000U, 100U, 1500U, 1000U};
  cs_can_frame_t f{};
  assert_int_equal(cs_enc_ecu_config(&tx, &req, &f), CS_FR_OK);
  f.data[0] = static_cast<std::uint8_t>(f.data[0] | 0x07U);  // MODE: bits 0..2
  cs_frame_seal(&f);
  arrive(f);
  assert_true(drain() == std::vector<std::uint32_t>{F4_MIL_CONFIG});
  (void)ecu_config_poll(&ecu, nullptr);
  assert_int_equal(mil.host.rx.counts[CS_MSG_ECU_CONFIG].out_of_range, 1U);
  assert_int_equal(sent.size(), 1U);
  cs_rx_t rx;
  cs_rx_init(&rx, CS_RX_SUB_PLANT);
  cs_rx_msg_t m{};
  assert_int_equal(cs_rx_frame(&rx, &sent[0], &m), CS_RX_OK);
  assert_int_equal(m.msg, CS_MSG_ECU_CONFIG_ACK);
  assert_int_equal(m.u.ecu_config_ack.req_id, 9U);
  assert_int_not_equal(m.u.ecu_config_ack.result, 0U);       // refused
  assert_int_not_equal(m.u.ecu_config_ack.mode, 7U);         // not applied
}

// The CAN error state is read at every published step (f4_can_status()), as on the plain
// image: a bus-off seen in ESR is counted once.
void test_mil_can_status_each_step(void** state) {
  (void)state;
  constexpr std::uint32_t CAN1_ESR = 0x40006418U;
  hal_diag_t d{};
  d.m_mean_q16[0] = d.m_mean_q16[1] = 65536;
  d.m_peak_q16[0] = d.m_peak_q16[1] = 65536;
  regs[CAN1_ESR] = 1U << 2;                                   // BOFF
  port.diag_publish(port.ctx, &d);
  port.diag_publish(port.ctx, &d);
  assert_true(board.can.bus_off);
  assert_int_equal(board.can.bus_off_events, 1U);
  assert_int_equal(board.can.esr, 1U << 2);
}

// ---- SysTick: ms and the watchdog -----------------------------------------------------

int kr_reloads() {
  int n = 0;
  for (const auto& w : wlog) n += (w.first == IWDG_KR && w.second == 0xAAAAU) ? 1 : 0;
  return n;
}

// main.c's SysTick handler of this build
void systick() {
  f4_hal_tick_begin(&board);
  if (f4_mil_alive(&mil)) f4_hal_tick_end(&board);
}

void test_mil_watchdog_needs_the_loop(void** state) {
  (void)state;
  wlog.clear();
  (void)f4_mil_poll(&mil);
  systick();
  assert_int_equal(kr_reloads(), 1);                          // a pass since: reloaded
  systick();
  systick();
  assert_int_equal(kr_reloads(), 1);                          // loop hung: left to run out
  assert_int_equal(mil.watchdog_held, 2U);
  (void)f4_mil_poll(&mil);
  systick();
  assert_int_equal(kr_reloads(), 2);
  assert_int_equal(board.ms, 4U);                             // ms counted every tick
  assert_int_equal(mil.ticks, 0U);                            // SysTick never ticks the ECU
  assert_false(f4_mil_alive(nullptr));
}

// ---- the chain against the host ECU node ------------------------------------------------

std::vector<std::array<std::uint16_t, 6>> read_csv(const char* path) {
  std::ifstream in(path);
  if (!in) fail_msg("%s: cannot open", path);
  std::vector<std::array<std::uint16_t, 6>> rows;
  std::string line;
  std::getline(in, line);                                     // header
  while (std::getline(in, line)) {
    std::array<std::uint16_t, 6> r{};
    unsigned v[6];
    if (std::sscanf(line.c_str(), "%u,%u,%u,%u,%u,%u", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) != 6)
      fail_msg("%s: bad row '%s'", path, line.c_str());
    for (int i = 0; i < 6; ++i) r[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(v[i]);
    rows.push_back(r);
  }
  return rows;
}

// The frames a lockstep plant sends for n samples of the trace: its ECU_CONFIG first (hsac,
// as PlantNode asks), then SENSOR_A/B per sample; with faults: a bad CRC, a lost half, a
// whole sample lost, a duplicate.
std::vector<cs_can_frame_t> plant_frames(const std::vector<std::array<std::uint16_t, 6>>& rows, long n,
                                         bool faults) {
  std::vector<cs_can_frame_t> out;
  cs_tx_t tx;
  cs_tx_init(&tx);
  const cs_ecu_config_t req = {1U, 4U, 50000U, 100U, CFG_DEFAULT_ON_MA, CFG_DEFAULT_FALLBACK_MA};
  cs_can_frame_t f{};
  assert_int_equal(cs_enc_ecu_config(&tx, &req, &f), CS_FR_OK);
  out.push_back(f);
  for (long k = 0; k < n; ++k) {
    cs_can_frame_t a{}, b{};
    assert_int_equal(cs_enc_sample(static_cast<std::uint8_t>(k & 0xFF), rows[static_cast<std::size_t>(k)].data(), &a, &b),
                     CS_FR_OK);
    if (faults && k == 301) b.data[3] ^= 0x10U;               // bad CRC
    if (faults && k == 612) continue;                         // whole sample lost
    if (!(faults && k == 457)) out.push_back(a);              // SENSOR_A lost
    out.push_back(b);
    if (faults && k == 800) out.push_back(b);                 // duplicate
  }
  return out;
}

// The board: frames into FIFO0 burst at a time, the loop of main.c after each burst.
std::vector<cs_can_frame_t> run_board(const std::vector<cs_can_frame_t>& in, std::size_t burst, ecu_t& ecu) {
  setup();
  ecu_init(&ecu, &port);
  for (std::size_t i = 0; i < in.size();) {
    for (std::size_t j = 0; j < burst && i < in.size(); ++j) arrive(in[i++]);
    for (;;) {
      const std::uint32_t w = f4_mil_poll(&mil);
      if (w == F4_MIL_TICK) {
        ecu_tick(&ecu);
      } else if (w == F4_MIL_CONFIG) {
        (void)ecu_config_poll(&ecu, nullptr);
      } else if (mil.ring_count == 0U && fifo.empty()) {
        break;
      }
    }
  }
  assert_int_equal(board.can.rx_overruns, 0U);
  return sent;
}

std::vector<cs_can_frame_t> run_host_node(const std::vector<cs_can_frame_t>& in) {
  cabsusp::hil::InprocBus bus;
  auto plant = bus.endpoint();
  auto ecu_end = bus.endpoint();
  cabsusp::hil::EcuNode node(*ecu_end);
  std::vector<cs_can_frame_t> out;
  for (const cs_can_frame_t& f : in) node.deliver(f, HAL_HOST_NO_TIME);
  while (auto f = plant->receive(std::chrono::nanoseconds::zero())) out.push_back(*f);
  return out;
}

void compare_with_host(bool faults, std::size_t burst) {
  const auto rows = read_csv(g_csv);
  const long n = 2000;
  assert_true(rows.size() >= static_cast<std::size_t>(n));
  const std::vector<cs_can_frame_t> in = plant_frames(rows, n, faults);
  static ecu_t ecu;
  const std::vector<cs_can_frame_t> got = run_board(in, burst, ecu);
  const std::vector<cs_can_frame_t> want = run_host_node(in);
  // the ACK, then a DAMPER_CMD and an ECU_STATUS per control step (every 5th SEQ)
  assert_int_equal(want.size(), 1U + 2U * static_cast<std::size_t>(n / 5));
  assert_int_equal(got.size(), want.size());
  long nonzero = 0;
  cs_rx_t rx;
  cs_rx_init(&rx, CS_RX_SUB_PLANT);
  for (std::size_t i = 0; i < want.size(); ++i) {
    assert_int_equal(got[i].id, want[i].id);
    assert_int_equal(got[i].len, want[i].len);
    assert_memory_equal(got[i].data, want[i].data, 8);
    cs_rx_msg_t m{};
    assert_true(cs_rx_frame(&rx, &got[i], &m) <= CS_RX_OK_GAP);   // a valid contract frame
    if (m.msg == CS_MSG_DAMPER_CMD && (m.u.damper_cmd.current_ma[0] | m.u.damper_cmd.current_ma[1])) ++nonzero;
  }
  assert_int_equal(rx.counts[CS_MSG_DAMPER_CMD].accepted, static_cast<std::uint32_t>(n / 5));
  assert_true(nonzero > 100);                                 // the law ran on the road
  assert_int_equal(mil.ticks, static_cast<std::uint32_t>(n));
  if (faults) {
    assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_B].bad_crc, 1U);
    assert_int_equal(mil.host.rx.counts[CS_MSG_SENSOR_B].repeated, 1U);
    assert_int_equal(mil.host.incomplete, 2U);                // 301 (B bad), 457 (A lost)
    assert_int_equal(mil.host.missing_ticks, 1U);             // 612
  }
}

// ---- the closed loop with the plant node -------------------------------------------------

namespace ch = cabsusp::hil;
namespace cp = cabsusp::plant;

ch::PlantNodeConfig loop_config(const std::string& tag) {
  ch::PlantNodeConfig cfg;
  cfg.params = cp::load_params(cp::resolve_data_file("table-3.2", "params"));
  cfg.scenario = cp::load_scenario(cp::resolve_data_file("road-bump-35mph", "scenarios"));
  cfg.controller = ch::Controller::hsac;
  cfg.duration_s = 2.0;
  cfg.answer_timeout = std::chrono::milliseconds(500);
  cfg.bus_log_path = (g_dir / (tag + ".log")).string();
  cfg.trace_path = (g_dir / (tag + ".csv")).string();
  return cfg;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return s;
}

// The plant node against the board (fake registers): each frame for the board arrives in
// FIFO0 and main.c's loop runs until nothing is due; what the mailboxes sent goes on the bus.
void test_mil_closed_loop_equals_host_node(void** state) {
  (void)state;
  static ecu_t ecu;
  setup();
  ecu_init(&ecu, &port);
  {
    ch::InprocBus bus;
    auto plant_ep = bus.endpoint();
    auto board_ep = bus.endpoint();
    ch::PlantNode plant(*plant_ep, loop_config("board"));
    plant.drive_peer([&] {
      while (auto f = board_ep->receive(std::chrono::nanoseconds::zero())) {
        arrive(*f);
        for (;;) {
          const std::uint32_t w = f4_mil_poll(&mil);
          if (w == F4_MIL_TICK) {
            ecu_tick(&ecu);
          } else if (w == F4_MIL_CONFIG) {
            (void)ecu_config_poll(&ecu, nullptr);
          } else if (mil.ring_count == 0U && fifo.empty()) {
            break;
          }
        }
        for (const cs_can_frame_t& out : sent) board_ep->send(out);
        sent.clear();
      }
    });
    std::atomic<bool> stop{false};
    const ch::PlantNodeResult r = plant.run(stop);
    assert_true(r.status == ch::PlantNodeResult::Status::ok);
    assert_int_equal(plant.stats().faults(), 0);
    plant.commit();
  }
  {
    ch::InprocBus bus;
    auto plant_ep = bus.endpoint();
    auto ecu_ep = bus.endpoint();
    ch::EcuNode node(*ecu_ep);
    ch::PlantNode plant(*plant_ep, loop_config("host"));
    plant.drive_peer([&] { node.poll(std::chrono::nanoseconds::zero()); });
    std::atomic<bool> stop{false};
    assert_true(plant.run(stop).status == ch::PlantNodeResult::Status::ok);
    plant.commit();
  }
  const std::string board_log = slurp(g_dir / "board.log"), host_log = slurp(g_dir / "host.log");
  const std::string board_csv = slurp(g_dir / "board.csv"), host_csv = slurp(g_dir / "host.csv");
  std::size_t cmds = 0;
  for (std::size_t at = board_log.find(" 100#"); at != std::string::npos; at = board_log.find(" 100#", at + 1)) ++cmds;
  assert_int_equal(cmds, 400U);                               // a DAMPER_CMD per control step
  assert_true(board_log == host_log);
  assert_true(board_csv == host_csv);
  // samples 0..2000 sent; the plant waits (and so runs its peer) last for the answer to
  // sample 1999: the board ticked 2000, as the host node
  assert_int_equal(mil.ticks, 2000U);
  assert_int_equal(board.can.rx_overruns, 0U);
}

void test_mil_equals_host_node(void** state) {
  (void)state;
  compare_with_host(false, 1U);
}

void test_mil_equals_host_node_faults_bursts(void** state) {
  (void)state;
  compare_with_host(true, 1U);
  compare_with_host(true, 3U);                                // FIFO0 full at every pass
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: test_f4_mil ADC_CSV OUT_DIR\n");
    return 2;
  }
  g_csv = argv[1];
  g_dir = argv[2];
  std::filesystem::create_directories(g_dir);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mil_filters),
      cmocka_unit_test_setup(test_mil_dacs_stay_zero, setup_mil),
      cmocka_unit_test_setup(test_mil_sample_from_frames, setup_mil),
      cmocka_unit_test_setup(test_mil_bad_crc_is_stale, setup_mil),
      cmocka_unit_test_setup(test_mil_repeated_counter, setup_mil),
      cmocka_unit_test_setup(test_mil_missing_sample, setup_mil),
      cmocka_unit_test_setup(test_mil_late_frame, setup_mil),
      cmocka_unit_test_setup(test_mil_fifo_overrun, setup_mil),
      cmocka_unit_test_setup(test_mil_ring_full, setup_mil),
      cmocka_unit_test_setup(test_mil_damper_cmd_mailboxes, setup_mil),
      cmocka_unit_test_setup(test_mil_config, setup_mil),
      cmocka_unit_test_setup(test_mil_config_out_of_range, setup_mil),
      cmocka_unit_test_setup(test_mil_can_status_each_step, setup_mil),
      cmocka_unit_test_setup(test_mil_watchdog_needs_the_loop, setup_mil),
      cmocka_unit_test(test_mil_equals_host_node),
      cmocka_unit_test(test_mil_equals_host_node_faults_bursts),
      cmocka_unit_test(test_mil_closed_loop_equals_host_node),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
