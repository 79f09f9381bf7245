// SPDX-License-Identifier: Apache-2.0
// socketcan.hpp — the SocketCAN transport behind open_socketcan() (transport.hpp), with the
// frame conversions, for the tests and tools that need more than the Transport interface.
//
// A raw socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one interface; error frames subscribed
// (CAN_RAW_ERR_FILTER = CAN_ERR_MASK) and delivered with CS_CAN_FLAG_ERR, the error class
// bits in id. Local loopback stays on (other sockets of this host see our frames, as
// candump and the other node need on vcan); own frames are not received
// (CAN_RAW_RECV_OWN_MSGS off, the default). The receive buffer is raised to
// kDefaultRcvbuf (SO_RCVBUFFORCE as root, else SO_RCVBUF up to net.core.rmem_max): at
// 2,400 frames/s a node descheduled for a few ms would otherwise lose frames on the
// receive queue (the kernel drops them silently there; the codec's counters then see gaps).
// send(): write() of one struct can_frame; ENOBUFS (the interface's transmit queue is
// full) is waited out with poll(POLLOUT) and the write retried, up to enobufs_limit in
// total, then TransportError; EINTR is retried. receive(): ppoll() with the timeout, then
// read(); a signal interrupting the wait returns nullopt early (so a node's loop can see
// its stop flag). The frame's time (receive_timed) is the kernel's receive timestamp
// (SO_TIMESTAMP, enabled at open; CLOCK_REALTIME microseconds). Every failure throws
// TransportError naming the interface and the call.
#ifndef CABSUSP_HIL_SOCKETCAN_HPP
#define CABSUSP_HIL_SOCKETCAN_HPP

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include <linux/can.h>

#include "cabsusp/hil/transport.hpp"

namespace cabsusp::hil {

// struct can_frame <-> cs_can_frame_t. EFF/RTR/ERR flags map both ways; an error frame's
// id is the class bits (CAN_ERR_MASK) without CAN_ERR_FLAG. len > 8 is clipped to 8 on
// the way out (cs_can_frame_t never holds more).
struct can_frame to_can_frame(const cs_can_frame_t& f);
cs_can_frame_t from_can_frame(const struct can_frame& f);

class SocketCanTransport final : public Transport {
 public:
  using WriteFn = std::function<ssize_t(int fd, const void* buf, size_t len)>;
  // Opens and binds the socket on ifname.
  explicit SocketCanTransport(const std::string& ifname);
  // Takes ownership of an already open descriptor (tests: a SOCK_SEQPACKET socketpair
  // stands in for the CAN socket); write_fn replaces ::write (tests inject ENOBUFS).
  SocketCanTransport(int fd, std::string ifname, WriteFn write_fn = {});
  ~SocketCanTransport() override;

  void send(const cs_can_frame_t& frame) override;
  std::optional<cs_can_frame_t> receive(std::chrono::nanoseconds timeout) override;
  std::optional<Received> receive_timed(std::chrono::nanoseconds timeout) override;
  std::string name() const override { return ifname_; }

  static constexpr int kDefaultRcvbuf = 4 << 20;
  // Best effort: SO_RCVBUFFORCE, falling back to SO_RCVBUF. Returns the size in effect.
  int set_receive_buffer(int bytes);

  std::uint64_t enobufs_retries() const { return enobufs_retries_; }
  std::uint64_t frames_sent() const { return sent_; }
  std::uint64_t frames_received() const { return received_; }
  // Longest total wait on ENOBUFS for one frame before send() gives up.
  std::chrono::milliseconds enobufs_limit{2000};

 private:
  [[noreturn]] void raise_error(const char* call, int err) const;
  int fd_ = -1;
  std::string ifname_;
  WriteFn write_;
  std::uint64_t enobufs_retries_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t received_ = 0;
};

}  // namespace cabsusp::hil

#endif
