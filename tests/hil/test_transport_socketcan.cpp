// SPDX-License-Identifier: Apache-2.0
// test_transport_socketcan.cpp — hil/transport/socketcan.cpp without a CAN kernel.
// The conversions struct can_frame <-> cs_can_frame_t (standard, extended, remote and error
// frames, DLC clipping), and the transport's send/receive logic over a SOCK_SEQPACKET
// socketpair standing in for the raw CAN socket (one record per frame, like CAN_RAW):
// frames both ways, receive timeout, ENOBUFS waited out and retried (injected through the
// write hook), a hard write error and a short record reported as TransportError naming the
// interface and the call, and open_socketcan() failing with the interface and the call
// named where the kernel has no CAN (or the interface does not exist).
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
}

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>

#include <linux/can/error.h>

#include "socketcan.hpp"

using namespace cabsusp::hil;
using namespace std::chrono_literals;

static void test_conversions(void**) {
  cs_can_frame_t f{};
  f.id = 0x123;
  f.len = 3;
  f.data[0] = 1; f.data[1] = 2; f.data[2] = 3;
  struct can_frame c = to_can_frame(f);
  assert_int_equal(c.can_id, 0x123);
  assert_int_equal(c.len, 3);
  assert_int_equal(c.data[2], 3);
  cs_can_frame_t g = from_can_frame(c);
  assert_memory_equal(&f, &g, sizeof f);

  f.id = 0x1ABCDEF0;
  f.flags = CS_CAN_FLAG_EFF;
  c = to_can_frame(f);
  assert_int_equal(c.can_id, 0x1ABCDEF0u | CAN_EFF_FLAG);
  g = from_can_frame(c);
  assert_int_equal(g.id, 0x1ABCDEF0u);
  assert_int_equal(g.flags, CS_CAN_FLAG_EFF);

  f = cs_can_frame_t{};
  f.id = 0x7FF;
  f.flags = CS_CAN_FLAG_RTR;
  f.len = 4;
  c = to_can_frame(f);
  assert_int_equal(c.can_id, 0x7FFu | CAN_RTR_FLAG);
  g = from_can_frame(c);
  assert_int_equal(g.flags, CS_CAN_FLAG_RTR);
  assert_int_equal(g.len, 4);

  f = cs_can_frame_t{};
  f.id = CAN_ERR_BUSOFF;
  f.flags = CS_CAN_FLAG_ERR;
  f.len = 8;
  c = to_can_frame(f);
  assert_int_equal(c.can_id, CAN_ERR_BUSOFF | CAN_ERR_FLAG);
  g = from_can_frame(c);
  assert_int_equal(g.flags, CS_CAN_FLAG_ERR);
  assert_int_equal(g.id, CAN_ERR_BUSOFF);

  struct can_frame big{};
  big.can_id = 0x10;
  big.len = 15;  // not a classic length: clipped
  g = from_can_frame(big);
  assert_int_equal(g.len, 8);
  f.flags = 0;
  f.len = 12;
  c = to_can_frame(f);
  assert_int_equal(c.len, 8);
}

static void test_pair_send_receive(void**) {
  int sv[2];
  assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  SocketCanTransport a(sv[0], "pair0");
  SocketCanTransport b(sv[1], "pair1");
  assert_string_equal(b.name().c_str(), "pair1");
  auto t0 = std::chrono::steady_clock::now();
  assert_false(b.receive(20ms).has_value());
  assert_true(std::chrono::steady_clock::now() - t0 >= 20ms);
  assert_false(b.receive(0ns).has_value());
  for (std::uint32_t n = 0; n < 100; ++n) {
    cs_can_frame_t f{};
    f.id = 0x110 + (n % 2);
    f.len = 8;
    f.data[0] = static_cast<std::uint8_t>(n);
    a.send(f);
  }
  cs_can_frame_t e{};
  e.id = CAN_ERR_CRTL;
  e.flags = CS_CAN_FLAG_ERR;
  e.len = 8;
  a.send(e);
  for (std::uint32_t n = 0; n < 100; ++n) {
    auto f = b.receive(1s);
    assert_true(f.has_value());
    assert_int_equal(f->id, 0x110 + (n % 2));
    assert_int_equal(f->data[0], n);
  }
  auto err = b.receive(1s);
  assert_true(err && err->flags == CS_CAN_FLAG_ERR && err->id == CAN_ERR_CRTL);
  assert_int_equal(a.frames_sent(), 101);
  assert_int_equal(b.frames_received(), 101);
  // a record that is not a CAN frame: TransportError naming the interface and the call
  const char junk[3] = {1, 2, 3};
  assert_int_equal(write(sv[0], junk, sizeof junk), 3);
  bool threw = false;
  try {
    b.receive(1s);
  } catch (const TransportError& ex) {
    threw = std::string(ex.what()).find("pair1: read") != std::string::npos;
  }
  assert_true(threw);
}

static void test_enobufs_retried(void**) {
  int sv[2];
  assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
  int failures = 0;
  SocketCanTransport a(sv[0], "fake0", [&](int fd, const void* buf, size_t len) -> ssize_t {
    if (failures < 5) {
      ++failures;
      errno = ENOBUFS;
      return -1;
    }
    return write(fd, buf, len);
  });
  SocketCanTransport b(sv[1], "fake1");
  cs_can_frame_t f{};
  f.id = 0x100;
  f.len = 8;
  f.data[7] = 0x5A;
  a.send(f);
  assert_int_equal(a.enobufs_retries(), 5);
  auto g = b.receive(1s);
  assert_true(g && g->data[7] == 0x5A);
  assert_false(b.receive(0ns).has_value());  // exactly one copy went out

  // ENOBUFS for ever: gives up after the limit with a TransportError
  SocketCanTransport c(dup(sv[0]), "full0", [](int, const void*, size_t) -> ssize_t {
    errno = ENOBUFS;
    return -1;
  });
  c.enobufs_limit = std::chrono::milliseconds(50);
  bool threw = false;
  try {
    c.send(f);
  } catch (const TransportError& ex) {
    threw = std::string(ex.what()).find("full0: write") != std::string::npos;
  }
  assert_true(threw);
  assert_true(c.enobufs_retries() > 1);

  // any other error at once
  SocketCanTransport d(dup(sv[0]), "down0", [](int, const void*, size_t) -> ssize_t {
    errno = ENETDOWN;
    return -1;
  });
  threw = false;
  try {
    d.send(f);
  } catch (const TransportError& ex) {
    threw = std::string(ex.what()).find("down0: write") != std::string::npos;
  }
  assert_true(threw);
  assert_int_equal(d.enobufs_retries(), 0);
}

static void test_open_fails_named(void**) {
  // Here the kernel has no CAN (socket fails) or the interface does not exist
  // (if_nametoindex fails): either way the message names the interface and the call.
  bool threw = false;
  try {
    open_socketcan("nosuchcan9");
  } catch (const TransportError& ex) {
    const std::string w = ex.what();
    threw = w.find("nosuchcan9") != std::string::npos &&
            (w.find("socket(") != std::string::npos ||
             w.find("if_nametoindex") != std::string::npos);
  }
  assert_true(threw);
  threw = false;
  try {
    open_socketcan("an-interface-name-far-too-long");
  } catch (const TransportError&) {
    threw = true;
  }
  assert_true(threw);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_conversions),
      cmocka_unit_test(test_pair_send_receive),
      cmocka_unit_test(test_enobufs_retried),
      cmocka_unit_test(test_open_fails_named),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
