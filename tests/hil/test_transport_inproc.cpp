// SPDX-License-Identifier: Apache-2.0
// test_transport_inproc.cpp — hil/transport/inproc.cpp: the in-process bus.
// Delivery to every other endpoint (never back to the sender), one global send order seen
// identically by every receiver with several sender threads, receive timeouts (0 = poll,
// a finite wait that expires, a wait that a later send ends), endpoints coming and going.
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
}

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "cabsusp/hil/transport.hpp"

using namespace cabsusp::hil;
using namespace std::chrono_literals;

namespace {
cs_can_frame_t frame(std::uint32_t id, std::uint32_t n) {
  cs_can_frame_t f{};
  f.id = id;
  f.len = 8;
  for (int i = 0; i < 4; ++i) {
    f.data[i] = static_cast<std::uint8_t>(n >> (8 * i));
  }
  return f;
}
std::uint32_t num(const cs_can_frame_t& f) {
  return static_cast<std::uint32_t>(f.data[0]) | (static_cast<std::uint32_t>(f.data[1]) << 8) |
         (static_cast<std::uint32_t>(f.data[2]) << 16) |
         (static_cast<std::uint32_t>(f.data[3]) << 24);
}
}  // namespace

static void test_delivery_to_others(void**) {
  InprocBus bus;
  auto a = bus.endpoint();
  auto b = bus.endpoint();
  auto c = bus.endpoint();
  assert_string_equal(a->name().c_str(), "inproc");
  a->send(frame(0x110, 1));
  a->send(frame(0x111, 2));
  for (Transport* t : {b.get(), c.get()}) {
    auto f1 = t->receive(0ns);
    auto f2 = t->receive(0ns);
    assert_true(f1 && f2);
    assert_int_equal(f1->id, 0x110);
    assert_int_equal(num(*f1), 1);
    assert_int_equal(f2->id, 0x111);
    assert_false(t->receive(0ns).has_value());
  }
  assert_false(a->receive(0ns).has_value());  // never back to the sender
  b->send(frame(0x100, 3));
  auto fa = a->receive(0ns);
  assert_true(fa && num(*fa) == 3);
  assert_false(b->receive(0ns).has_value());
  assert_true(c->receive(0ns).has_value());
}

static void test_timeouts(void**) {
  InprocBus bus;
  auto a = bus.endpoint();
  auto b = bus.endpoint();
  auto t0 = std::chrono::steady_clock::now();
  assert_false(b->receive(0ns).has_value());
  assert_false(b->receive(30ms).has_value());
  auto waited = std::chrono::steady_clock::now() - t0;
  assert_true(waited >= 30ms);
  assert_true(waited < 2s);
  // a wait ended by a send from another thread, well before its timeout
  std::thread sender([&] {
    std::this_thread::sleep_for(20ms);
    a->send(frame(0x200, 42));
  });
  t0 = std::chrono::steady_clock::now();
  auto f = b->receive(10s);
  waited = std::chrono::steady_clock::now() - t0;
  sender.join();
  assert_true(f.has_value());
  assert_int_equal(num(*f), 42);
  assert_true(waited < 5s);
  // a huge timeout does not overflow the clock (returns at once when a frame is there)
  a->send(frame(0x200, 43));
  f = b->receive(std::chrono::nanoseconds::max());
  assert_true(f && num(*f) == 43);
}

// Three sender threads, four receivers: every receiver gets every frame of the others,
// each sender's frames in its own order, and all receivers see the same global order.
static void test_threads_same_order(void**) {
  constexpr int kSenders = 3;
  constexpr std::uint32_t kFrames = 5000;
  InprocBus bus;
  std::vector<std::unique_ptr<Transport>> senders;
  std::vector<std::unique_ptr<Transport>> receivers;
  for (int i = 0; i < kSenders; ++i) senders.push_back(bus.endpoint());
  for (int i = 0; i < 4; ++i) receivers.push_back(bus.endpoint());
  std::vector<std::vector<std::uint32_t>> got(receivers.size());
  std::vector<std::thread> threads;
  for (std::size_t r = 0; r < receivers.size(); ++r) {
    threads.emplace_back([&, r] {
      while (got[r].size() < kSenders * kFrames) {
        auto f = receivers[r]->receive(5s);
        if (!f) break;
        got[r].push_back((f->id << 20) | num(*f));
      }
    });
  }
  for (int s = 0; s < kSenders; ++s) {
    threads.emplace_back([&, s] {
      for (std::uint32_t n = 0; n < kFrames; ++n) {
        senders[s]->send(frame(0x100u + static_cast<std::uint32_t>(s), n));
      }
    });
  }
  for (auto& t : threads) t.join();
  for (std::size_t r = 0; r < receivers.size(); ++r) {
    assert_int_equal(got[r].size(), kSenders * kFrames);
    std::uint32_t next[kSenders] = {0, 0, 0};
    for (std::uint32_t v : got[r]) {
      const std::uint32_t s = (v >> 20) - 0x100u;
      assert_true(s < kSenders);
      assert_int_equal(v & 0xFFFFF, next[s]);  // per-sender order
      ++next[s];
    }
    assert_true(got[r] == got[0]);  // one global order
  }
  // senders received each other's frames, not their own
  for (int s = 0; s < kSenders; ++s) {
    std::uint32_t n = 0;
    while (auto f = senders[s]->receive(0ns)) {
      assert_int_not_equal(f->id, 0x100u + static_cast<std::uint32_t>(s));
      ++n;
    }
    assert_int_equal(n, (kSenders - 1) * kFrames);
  }
}

static void test_endpoints_come_and_go(void**) {
  InprocBus bus;
  auto a = bus.endpoint();
  {
    auto gone = bus.endpoint();
    a->send(frame(1, 1));
    assert_true(gone->receive(0ns).has_value());
  }
  a->send(frame(1, 2));  // no receiver left: nothing happens
  auto late = bus.endpoint();
  assert_false(late->receive(0ns).has_value());  // frames sent before it joined: none
  a->send(frame(1, 3));
  auto f = late->receive(0ns);
  assert_true(f && num(*f) == 3);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_delivery_to_others),
      cmocka_unit_test(test_timeouts),
      cmocka_unit_test(test_threads_same_order),
      cmocka_unit_test(test_endpoints_come_and_go),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
