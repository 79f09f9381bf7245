// SPDX-License-Identifier: Apache-2.0
// test_ecu_node_realtime.cpp — hil/node/ecu_node.cpp on its own 1 kHz clock.
// A plant thread sends 600 samples paced with absolute-time sleeps, then goes silent for
// 150 ms; the node (run() on its thread) ticks on its clock: it sends a DAMPER_CMD every
// fifth tick whatever arrives, answering the newest SEQ (never an older sample, the bus's
// send stamps unwrapping the 8-bit SEQ across stalls of a loaded host), and once the
// samples stop the channels go stale and both sides fail safe while the loop goes on. Wall-clock bounds
// are generous (two shared cores); the measured tick count and deadline misses are printed.
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
}

#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "cabsusp/hil/ecu_node.hpp"
#include "hil_test_plant.hpp"

using namespace cabsusp::hil;
using namespace hil_test;
using namespace std::chrono_literals;

static void test_realtime(void**) {
  InprocBus bus;
  auto plant = bus.endpoint();
  auto ecu_end = bus.endpoint();
  EcuNode node(*ecu_end, EcuNode::Clock::realtime);
  std::atomic<bool> stop{false};
  std::thread t([&] { node.run(stop); });

  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  const long n = 600;
  std::vector<std::int64_t> sample_us(n);  // when each sample went out (the bus's clock)
  for (long k = 0; k < n; ++k) {
    struct timespec at = t0;
    const long ns = k * 1000000L;
    at.tv_sec += ns / 1000000000L;
    at.tv_nsec += ns % 1000000000L;
    if (at.tv_nsec >= 1000000000L) {
      at.tv_nsec -= 1000000000L;
      ++at.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr);
    sample_us[static_cast<std::size_t>(k)] = Transport::monotonic_us();
    send_sample(*plant, static_cast<std::uint8_t>(k), counts_at(k));
  }
  std::this_thread::sleep_for(150ms);
  stop = true;
  t.join();
  struct timespec t1;
  clock_gettime(CLOCK_MONOTONIC, &t1);
  const double wall_ms = (t1.tv_sec - t0.tv_sec) * 1e3 + (t1.tv_nsec - t0.tv_nsec) * 1e-6;

  std::vector<cs_damper_cmd_t> cmds;
  std::vector<std::int64_t> sent_us;  // when the node sent each (the in-process bus's stamp)
  while (auto f = plant->receive_timed(0ns)) {
    cs_rx_msg_t m;
    assert_true(decode(f->frame, m));
    if (m.msg == CS_MSG_DAMPER_CMD) {
      cmds.push_back(m.u.damper_cmd);
      sent_us.push_back(f->t_us);
    }
  }
  const EcuNodeStats& s = node.stats();
  std::printf("realtime: wall %.1f ms, %llu ticks, %llu control steps, %llu deadline misses, "
              "%llu ticks without a full sample, %zu DAMPER_CMD\n",
              wall_ms, static_cast<unsigned long long>(s.samples),
              static_cast<unsigned long long>(s.control_steps),
              static_cast<unsigned long long>(s.deadline_misses),
              static_cast<unsigned long long>(s.incomplete_samples), cmds.size());
  // ticks follow the wall clock: never ahead of it. How far behind depends on the load
  // (a resync skips ticks and counts them as deadline misses): a benchmark's figure, not
  // this test's.
  assert_true(s.samples > 0);
  assert_true(static_cast<double>(s.samples) <= wall_ms + 5.0);
  assert_int_equal(s.control_steps, s.samples / 5);
  assert_int_equal(cmds.size(), s.control_steps);
  assert_int_equal(s.rx.counts[CS_MSG_SENSOR_A].accepted, n);
  // every command answers a sample that had been sent; the samples answered never go
  // backwards. The 8-bit SEQ alone cannot say which sample across a stall of the node or a
  // burst of the plant longer than 128 samples (a loaded host): each command stands for
  // the newest sample of its SEQ sent before the command was (the bus's send stamps).
  long prev = -1;
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    long k = -1;
    for (long j = cmds[i].seq; j < n; j += 256) {
      if (sample_us[static_cast<std::size_t>(j)] <= sent_us[i]) k = j;
    }
    assert_true(k >= 0);
    assert_true(k >= prev);
    prev = k;
  }
  assert_int_equal(cmds.back().seq, static_cast<std::uint8_t>(n - 1));
  // 150 ms of silence: the last commands fail safe on both sides at the fallback current
  assert_true(cmds.back().failsafe[0] && cmds.back().failsafe[1]);
  assert_int_equal(cmds.back().current_ma[0], CFG_DEFAULT_FALLBACK_MA);
  // (While the samples came, fail-safe is not asserted either way: on two shared cores
  // the plant thread can be late by 5 ms, which is a real stale input.)
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_realtime),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
