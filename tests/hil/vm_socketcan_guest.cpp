// SPDX-License-Identifier: Apache-2.0
// vm_socketcan_guest.cpp — hil_vm_socketcan's program, run where SocketCAN exists
// (tools/vcanvm's VM, or a host with vcan): the SocketCAN transport on vcan0/vcan1.
//   1. 2000 frames (11-bit with DLC 0..8, 29-bit, remote) from one transport to another on
//      vcan0, intact and in order; the sender does not get its own frames back; vcan1 sees
//      none of them; receive() times out when nothing comes.
//   2. Error frames: one sent with CS_CAN_FLAG_ERR reaches the other transport (subscribed
//      with CAN_RAW_ERR_FILTER) as an error frame, and not a plain raw socket that has no
//      error filter (which still gets the data frame sent after it).
//   3. A burst of N frames (argv[1], default 20000) with the transmit queue cut to 10
//      (the guest script sets qlen): every frame arrives, in order; the ENOBUFS retries are
//      printed (0 is possible: vcan on one vCPU transmits synchronously).
//   4. open_socketcan on a missing interface: TransportError naming it and the call.
// Prints "hil_vm_socketcan: OK ..." and exits 0, or the first failure and exits 1.
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "socketcan.hpp"

using namespace cabsusp::hil;
using namespace std::chrono_literals;

#define CHECK(cond)                                                                 \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::printf("hil_vm_socketcan: FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      std::exit(1);                                                                 \
    }                                                                               \
  } while (0)

namespace {
cs_can_frame_t pattern(std::uint32_t n) {
  cs_can_frame_t f{};
  switch (n % 4) {
    case 0:
    case 1:
      f.id = 0x100u + (n % 0x700u);
      f.len = static_cast<std::uint8_t>(n % 9u);
      break;
    case 2:
      f.id = 0x1000000u + n;
      f.flags = CS_CAN_FLAG_EFF;
      f.len = 8;
      break;
    default:
      f.id = 0x7F0u;
      f.flags = CS_CAN_FLAG_RTR;
      f.len = static_cast<std::uint8_t>(n % 9u);
      break;
  }
  if ((f.flags & CS_CAN_FLAG_RTR) == 0U) {
    for (unsigned i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(n * 7u + i);
  }
  return f;
}
bool same(const cs_can_frame_t& a, const cs_can_frame_t& b) {
  return a.id == b.id && a.flags == b.flags && a.len == b.len &&
         std::memcmp(a.data, b.data, a.len) == 0;
}
int plain_socket(const char* ifname) {  // a raw socket without error filter
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  CHECK(s >= 0);
  struct sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(ifname));
  CHECK(bind(s, reinterpret_cast<struct sockaddr*>(&addr), sizeof addr) == 0);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  const std::uint32_t burst = argc > 1 ? static_cast<std::uint32_t>(std::atol(argv[1])) : 20000;
  SocketCanTransport a("vcan0");
  SocketCanTransport b("vcan0");
  SocketCanTransport other("vcan1");
  CHECK(a.name() == "vcan0");
  CHECK(!b.receive(20ms).has_value());

  // 1. frames in order
  const std::uint32_t n = 2000;
  std::thread rx([&] {
    for (std::uint32_t k = 0; k < n; ++k) {
      auto f = b.receive(5s);
      CHECK(f.has_value());
      CHECK(same(*f, pattern(k)));
    }
  });
  for (std::uint32_t k = 0; k < n; ++k) a.send(pattern(k));
  rx.join();
  CHECK(!a.receive(0ns).has_value());      // own frames not looped back to the sender
  CHECK(!other.receive(0ns).has_value());  // another interface

  // 2. error frames
  const int plain = plain_socket("vcan0");
  cs_can_frame_t err{};
  err.id = CAN_ERR_CRTL;
  err.flags = CS_CAN_FLAG_ERR;
  err.len = 8;
  err.data[1] = CAN_ERR_CRTL_RX_WARNING;
  a.send(err);
  cs_can_frame_t data{};
  data.id = 0x123;
  data.len = 1;
  data.data[0] = 0x42;
  a.send(data);
  auto e = b.receive(2s);
  CHECK(e.has_value());
  CHECK(e->flags == CS_CAN_FLAG_ERR);
  CHECK(e->id == CAN_ERR_CRTL);
  CHECK(e->data[1] == CAN_ERR_CRTL_RX_WARNING);
  auto d = b.receive(2s);
  CHECK(d && same(*d, data));
  struct can_frame c{};
  CHECK(read(plain, &c, sizeof c) == static_cast<ssize_t>(sizeof c));  // blocking: data only
  CHECK(c.can_id == 0x123 && c.data[0] == 0x42);
  close(plain);

  // 3. burst with a short queue
  std::atomic<std::uint32_t> got{0};
  std::thread rx2([&] {
    for (std::uint32_t k = 0; k < burst; ++k) {
      auto f = b.receive(10s);
      CHECK(f.has_value());
      if (f->data[0] != static_cast<std::uint8_t>(k) || f->data[1] != static_cast<std::uint8_t>(k >> 8)) {
        std::printf("hil_vm_socketcan: burst frame %u: got %u (frames lost before the receiver "
                    "read them)\n", k, f->data[0] | (f->data[1] << 8) | (f->data[2] << 16));
      }
      CHECK(f->id == 0x110u && f->data[0] == static_cast<std::uint8_t>(k) &&
            f->data[1] == static_cast<std::uint8_t>(k >> 8) &&
            f->data[2] == static_cast<std::uint8_t>(k >> 16));
      got = k + 1;
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t k = 0; k < burst; ++k) {
    cs_can_frame_t f{};
    f.id = 0x110;
    f.len = 8;
    f.data[0] = static_cast<std::uint8_t>(k);
    f.data[1] = static_cast<std::uint8_t>(k >> 8);
    f.data[2] = static_cast<std::uint8_t>(k >> 16);
    a.send(f);
  }
  rx2.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(got == burst);

  // 4. a missing interface
  bool named = false;
  try {
    open_socketcan("nosuch0");
  } catch (const TransportError& ex) {
    named = std::string(ex.what()).find("nosuch0: if_nametoindex") != std::string::npos;
  }
  CHECK(named);

  std::printf("hil_vm_socketcan: OK: %u frames in order, error frame delivered to the "
              "subscribed socket only, burst of %u with qlen 10 in %.3f s (%.0f frames/s), "
              "enobufs_retries=%llu\n",
              n, burst, s, burst / s, static_cast<unsigned long long>(a.enobufs_retries()));
  return 0;
}
