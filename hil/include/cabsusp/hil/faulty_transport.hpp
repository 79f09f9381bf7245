// SPDX-License-Identifier: Apache-2.0
// faulty_transport.hpp — fault injection on a bus: a Transport decorator that drops,
// corrupts, delays or duplicates frames, or stops a stream, by a deterministic plan.
//
// The plan is a list of rules, each for one CAN ID (11-bit data frames; other frames pass).
// Frames of an ID are numbered 0, 1, 2, ... in the order they pass the decorator in the
// faulted direction (send() or receive(), chosen at construction); a rule hits a frame when
//   - its index is in `at`, or
//   - `probability` > 0 and a draw of the rule's own generator (std::mt19937_64 seeded
//     with `seed`, one draw per frame of the ID, u = draw >> 11 scaled to [0, 1)) is below
//     it: the same seed gives the same hits on every platform;
//   - stop: every frame with index >= `from` (and < from + count).
// The first rule that hits a frame decides; one fault per frame. Faults:
//   drop       the frame never goes through
//   corrupt    bit `bit` (0..63: bit b of byte b/8) flipped; the CRC is left as it was,
//              so a receiver sees a CRC error (seal = true re-seals it instead: the frame
//              is then valid with a changed value, or out of range)
//   delay      held back and released right after `delay_frames` later frames (of any
//              ID) have passed; flush() releases what is held
//   duplicate  goes through twice in a row
//   stop       dropped, like drop, for every frame from `from` on (count frames)
// Counters say what was done. Thread-safe (one mutex); the inner transport's own
// thread-safety is what it is (InprocBus endpoints and SocketCAN are fine for one sender
// and one receiver thread).
#ifndef CABSUSP_HIL_FAULTY_TRANSPORT_HPP
#define CABSUSP_HIL_FAULTY_TRANSPORT_HPP

#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

#include "cabsusp/hil/transport.hpp"

namespace cabsusp::hil {

enum class Fault { drop, corrupt, delay, duplicate, stop };

struct FaultRule {
  std::uint32_t id = 0;                 // CAN ID the rule applies to
  Fault fault = Fault::drop;
  std::vector<std::uint64_t> at;        // frame indices (of this ID) hit
  double probability = 0.0;             // or: seeded probability per frame
  std::uint64_t seed = 1;
  std::uint64_t from = 0;               // stop: first index stopped
  std::uint64_t count = std::numeric_limits<std::uint64_t>::max();  // stop: how many
  unsigned bit = 0;                     // corrupt: bit to flip, 0..63
  bool seal = false;                    // corrupt: re-seal the CRC after the flip
  unsigned delay_frames = 1;            // delay: later frames to let pass first
};

struct FaultCounters {
  std::uint64_t passed = 0;       // frames delivered unchanged (duplicates count once here)
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delayed = 0;      // frames held back (and later released or flushed)
  std::uint64_t duplicated = 0;   // extra copies delivered
  std::uint64_t stopped = 0;      // frames dropped by a stop rule
};

class FaultyTransport final : public Transport {
 public:
  enum class Direction { send, receive };
  // inner must outlive this decorator.
  FaultyTransport(Transport& inner, std::vector<FaultRule> plan,
                  Direction dir = Direction::send);
  // Owning variant.
  FaultyTransport(std::unique_ptr<Transport> inner, std::vector<FaultRule> plan,
                  Direction dir = Direction::send);

  void send(const cs_can_frame_t& frame) override;
  std::optional<cs_can_frame_t> receive(std::chrono::nanoseconds timeout) override;
  std::string name() const override;

  // Release every held (delayed) frame now, in the order held.
  void flush();
  FaultCounters counters() const;
  // Counters of one ID (all zero if no frame of it passed).
  FaultCounters counters(std::uint32_t id) const;

 private:
  struct Held {
    cs_can_frame_t frame;
    unsigned remaining;
  };
  // Decide what happens to one frame; appends what is to go out now to `out`.
  void apply(const cs_can_frame_t& f, std::vector<cs_can_frame_t>& out);
  bool hits(std::size_t rule, std::uint64_t index);

  std::unique_ptr<Transport> owned_;
  Transport& inner_;
  std::vector<FaultRule> plan_;
  std::vector<std::mt19937_64> rng_;
  Direction dir_;
  mutable std::mutex mu_;
  std::map<std::uint32_t, std::uint64_t> index_;     // next frame index per ID
  std::map<std::uint32_t, FaultCounters> per_id_;
  FaultCounters total_;
  std::deque<Held> held_;
  std::deque<cs_can_frame_t> rx_ready_;              // receive direction: to hand out
};

}  // namespace cabsusp::hil

#endif
