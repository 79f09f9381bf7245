// SPDX-License-Identifier: Apache-2.0
// transport.hpp — a CAN bus as the HIL nodes see it: send a frame, receive a frame.
//
// Two kinds: SocketCAN (a raw socket on vcan0, vcan1 or a real can0) and an in-process
// bus (any number of endpoints in one process; a frame sent on one endpoint is received by
// every other endpoint, in send order, like a CAN bus). The nodes are written against
// Transport only, so a scenario gives the same frames over both.
#ifndef CABSUSP_HIL_TRANSPORT_HPP
#define CABSUSP_HIL_TRANSPORT_HPP

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "cs_frames.h"

namespace cabsusp::hil {

// A transport failure that is not transient (socket errors, interface down, ...): names
// the interface and the call.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Transport {
 public:
  virtual ~Transport() = default;
  Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  // Queue one frame for the bus. Transient back-pressure (ENOBUFS on a full vcan queue)
  // is waited out; anything else throws TransportError.
  virtual void send(const cs_can_frame_t& frame) = 0;
  // The next frame from the bus, or nullopt when none arrives within timeout (0: poll).
  // Error frames (SocketCAN) come with CS_CAN_FLAG_ERR set. SocketCAN: a signal
  // interrupting the wait returns nullopt early (so a loop sees its stop flag).
  virtual std::optional<cs_can_frame_t> receive(std::chrono::nanoseconds timeout) = 0;
  // "inproc" or the interface name.
  virtual std::string name() const = 0;

  // A frame and the time it arrived, in microseconds of a clock of the transport's own
  // (only differences between frames of one transport mean anything).
  struct Received {
    cs_can_frame_t frame;
    std::int64_t t_us;
  };
  // receive() with the arrival time: in-process, when the frame was sent; SocketCAN, the
  // kernel's receive timestamp (SO_TIMESTAMP, wall clock); this default: when receive()
  // returned it. With the first two, frames that queued while the receiver was busy keep
  // the times they arrived at, so a stalled receiver sees no silence that was not there.
  virtual std::optional<Received> receive_timed(std::chrono::nanoseconds timeout) {
    std::optional<cs_can_frame_t> f = receive(timeout);
    if (!f) return std::nullopt;
    return Received{*f, monotonic_us()};
  }
  static std::int64_t monotonic_us() {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

// The in-process bus. Endpoints share it (endpoints and bus share one state, so either may
// go first). Thread-safe: any thread may send or receive on any endpoint; one global send
// order is seen by every receiver; queues are unbounded. An endpoint receives only frames
// sent after it was created.
class InprocBus {
 public:
  InprocBus();
  ~InprocBus();
  InprocBus(const InprocBus&) = delete;
  InprocBus& operator=(const InprocBus&) = delete;
  std::unique_ptr<Transport> endpoint();

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

// A raw CAN socket bound to ifname (error frames subscribed, own frames not looped back to
// this socket; other sockets of the host do see them). hil/transport/socketcan.hpp has the
// concrete class (ENOBUFS retry count, receive buffer, frame conversions).
std::unique_ptr<Transport> open_socketcan(const std::string& ifname);

}  // namespace cabsusp::hil

#endif
