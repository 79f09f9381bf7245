// SPDX-License-Identifier: Apache-2.0
// test_transport_faulty.cpp — hil/transport/faulty_transport.cpp: the fault plan.
// Per ID and per frame index: drop, corrupt (a bit flipped: the receiver sees a CRC
// error; sealed: a valid frame with another value), delay (released after N later frames;
// flush), duplicate, stop (from frame N, for count frames); other IDs untouched; a seeded
// probability gives the same hits for the same seed and about the stated rate; the
// counters (total and per ID); the receive direction works the same.
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
}

#include <chrono>
#include <vector>

#include "cabsusp/hil/faulty_transport.hpp"

using namespace cabsusp::hil;
using namespace std::chrono_literals;

namespace {
cs_can_frame_t sensor_a(std::uint8_t seq) {
  cs_sensor_a_t a{seq, 1000, 2000, 3000};
  cs_can_frame_t f{};
  cs_enc_sensor_a(&a, &f);
  return f;
}
cs_can_frame_t sensor_b(std::uint8_t seq) {
  cs_sensor_b_t b{seq, 4000, 5000, 6000};
  cs_can_frame_t f{};
  cs_enc_sensor_b(&b, &f);
  return f;
}
// (id, seq) of everything that arrived
std::vector<std::pair<std::uint32_t, int>> drain(Transport& t) {
  std::vector<std::pair<std::uint32_t, int>> v;
  while (auto f = t.receive(0ns)) v.emplace_back(f->id, f->data[6]);
  return v;
}
using Seq = std::vector<std::pair<std::uint32_t, int>>;
}  // namespace

static void test_drop_dup_stop_by_index(void**) {
  InprocBus bus;
  auto tx = bus.endpoint();
  auto rx = bus.endpoint();
  FaultRule drop{};
  drop.id = CS_CAN_ID_SENSOR_A;
  drop.fault = Fault::drop;
  drop.at = {1, 3};
  FaultRule dup{};
  dup.id = CS_CAN_ID_SENSOR_B;
  dup.fault = Fault::duplicate;
  dup.at = {0};
  FaultRule stop{};
  stop.id = CS_CAN_ID_SENSOR_B;
  stop.fault = Fault::stop;
  stop.from = 4;
  stop.count = 2;
  FaultyTransport ft(*tx, {drop, dup, stop});
  for (int k = 0; k < 8; ++k) {
    ft.send(sensor_a(static_cast<std::uint8_t>(k)));
    ft.send(sensor_b(static_cast<std::uint8_t>(k)));
  }
  const std::uint32_t A = CS_CAN_ID_SENSOR_A, B = CS_CAN_ID_SENSOR_B;
  const Seq want = {{A, 0}, {B, 0}, {B, 0}, {B, 1}, {A, 2}, {B, 2}, {B, 3}, {A, 4},
                    {A, 5}, {A, 6}, {B, 6}, {A, 7}, {B, 7}};
  assert_true(drain(*rx) == want);
  const FaultCounters c = ft.counters();
  assert_int_equal(c.dropped, 2);
  assert_int_equal(c.duplicated, 1);
  assert_int_equal(c.stopped, 2);
  assert_int_equal(c.passed, 16 - 4);
  assert_int_equal(ft.counters(A).dropped, 2);
  assert_int_equal(ft.counters(A).stopped, 0);
  assert_int_equal(ft.counters(B).stopped, 2);
  assert_int_equal(ft.counters(0x300).passed, 0);
}

static void test_corrupt(void**) {
  InprocBus bus;
  auto tx = bus.endpoint();
  auto rx = bus.endpoint();
  FaultRule crc{};
  crc.id = CS_CAN_ID_SENSOR_A;
  crc.fault = Fault::corrupt;
  crc.at = {0};
  crc.bit = 9;  // byte 1 bit 1
  FaultRule sealed = crc;
  sealed.at = {1};
  sealed.seal = true;
  FaultyTransport ft(*tx, {crc, sealed});
  const cs_can_frame_t f0 = sensor_a(0);
  const cs_can_frame_t f1 = sensor_a(1);
  ft.send(f0);
  ft.send(f1);
  ft.send(sensor_a(2));
  cs_rx_t r;
  cs_rx_init(&r, CS_RX_SUB_ECU);
  auto g0 = rx->receive(0ns);
  assert_true(g0.has_value());
  assert_int_equal(g0->data[1], f0.data[1] ^ 0x02);
  assert_int_equal(g0->data[7], f0.data[7]);  // CRC left: now wrong
  assert_int_equal(cs_rx_frame(&r, &*g0, nullptr), CS_RX_E_CRC);
  auto g1 = rx->receive(0ns);
  cs_rx_msg_t m;
  assert_int_equal(cs_rx_frame(&r, &*g1, &m), CS_RX_OK);  // re-sealed: valid, other value
  assert_int_equal(m.u.sensor_a.llv, 1000 ^ 0x0200);
  assert_int_equal(ft.counters().corrupted, 2);
  assert_true(rx->receive(0ns).has_value());
}

static void test_delay_and_flush(void**) {
  InprocBus bus;
  auto tx = bus.endpoint();
  auto rx = bus.endpoint();
  FaultRule d{};
  d.id = CS_CAN_ID_SENSOR_B;
  d.fault = Fault::delay;
  d.at = {1, 5};
  d.delay_frames = 2;
  FaultyTransport ft(*tx, {d});
  for (int k = 0; k < 6; ++k) {
    ft.send(sensor_a(static_cast<std::uint8_t>(k)));
    ft.send(sensor_b(static_cast<std::uint8_t>(k)));
  }
  const std::uint32_t A = CS_CAN_ID_SENSOR_A, B = CS_CAN_ID_SENSOR_B;
  // B1 held while A2, B2 pass, then released after B2; B5 is still held at the end
  Seq want = {{A, 0}, {B, 0}, {A, 1}, {A, 2}, {B, 2}, {B, 1}, {A, 3}, {B, 3},
              {A, 4}, {B, 4}, {A, 5}};
  assert_true(drain(*rx) == want);
  ft.flush();
  want = {{B, 5}};
  assert_true(drain(*rx) == want);
  assert_int_equal(ft.counters().delayed, 2);
}

static void test_seeded_probability(void**) {
  auto run = [](std::uint64_t seed) {
    InprocBus bus;
    auto tx = bus.endpoint();
    auto rx = bus.endpoint();
    FaultRule p{};
    p.id = CS_CAN_ID_SENSOR_A;
    p.fault = Fault::drop;
    p.probability = 0.1;
    p.seed = seed;
    FaultyTransport ft(*tx, {p});
    std::vector<int> kept;
    for (int k = 0; k < 10000; ++k) {
      ft.send(sensor_a(static_cast<std::uint8_t>(k)));
      if (rx->receive(0ns)) kept.push_back(k);
    }
    return kept;
  };
  const auto a = run(7), b = run(7), c = run(8);
  assert_true(a == b);  // same seed, same plan
  assert_false(a == c);
  const int dropped = 10000 - static_cast<int>(a.size());
  assert_in_range(dropped, 850, 1150);  // 10 % +- 15 %
}

static void test_receive_direction(void**) {
  InprocBus bus;
  auto tx = bus.endpoint();
  auto rx = bus.endpoint();
  FaultRule drop{};
  drop.id = CS_CAN_ID_SENSOR_A;
  drop.fault = Fault::drop;
  drop.at = {0};
  FaultRule dup{};
  dup.id = CS_CAN_ID_SENSOR_B;
  dup.fault = Fault::duplicate;
  dup.at = {0};
  FaultyTransport ft(*rx, {drop, dup}, FaultyTransport::Direction::receive);
  tx->send(sensor_a(0));
  tx->send(sensor_b(0));
  tx->send(sensor_a(1));
  cs_can_frame_t other{};
  other.id = 0x555;
  other.flags = CS_CAN_FLAG_EFF;
  tx->send(other);
  const std::uint32_t A = CS_CAN_ID_SENSOR_A, B = CS_CAN_ID_SENSOR_B;
  Seq got;
  while (auto f = ft.receive(10ms)) got.emplace_back(f->id, f->data[6]);
  const Seq want = {{B, 0}, {B, 0}, {A, 1}, {0x555, 0}};
  assert_true(got == want);
  assert_int_equal(ft.counters().dropped, 1);
  assert_int_equal(ft.counters().duplicated, 1);
  tx->send(sensor_a(2));
  auto big = ft.receive(std::chrono::nanoseconds::max());  // no clock overflow
  assert_true(big && big->data[6] == 2);
  ft.send(sensor_a(9));  // the other direction is not faulted
  assert_true(tx->receive(0ns).has_value());
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_drop_dup_stop_by_index),
      cmocka_unit_test(test_corrupt),
      cmocka_unit_test(test_delay_and_flush),
      cmocka_unit_test(test_seeded_probability),
      cmocka_unit_test(test_receive_direction),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
