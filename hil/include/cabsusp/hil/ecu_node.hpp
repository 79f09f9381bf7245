// SPDX-License-Identifier: Apache-2.0
// ecu_node.hpp — the firmware's ECU task behind the host HAL port (hal/host/), on a bus.
//
// The firmware is the same code as on the target: ecu_tick() from firmware/, with a
// hal_port_t whose ADC is the latest SENSOR_A/SENSOR_B pair received and whose driver
// writes and diagnostics go out as DAMPER_CMD and ECU_STATUS. ECU_CONFIG requests are
// applied with ecu_configure() and answered with ECU_CONFIG_ACK.
//
// Lockstep (default): one ecu_tick() per complete sample received (both frames of one
// SEQ); a control step (every fifth sample) sends DAMPER_CMD (SEQ = the sample's) and
// then ECU_STATUS, in that order. Real time: ecu_tick() on the node's own 1 kHz clock
// (absolute-time sleeps), on whatever has arrived; missing samples make the channels
// stale and the firmware's fail-safe acts.
//
// Lockstep and missing samples (hal/host/hal_host.h): the ECU clock is the sample SEQ.
// A sample is ready when both frames of its SEQ arrived, or, with one frame only, when a
// frame of a newer SEQ arrives (the missing half's channels are then not fresh for that
// tick). A SEQ gap of n before the ready sample runs n ticks that read no fresh channel
// (the firmware's stale counters advance as on a target that lost the frames), then the
// ready sample's tick. So FAILSAFE_STALE_SAMPLES (5) samples lost in a row make the
// channels stale and the next control step puts the side on its fallback current; the
// clock never stops as long as either SENSOR stream keeps coming. A control step falling
// on a missing SEQ still sends its DAMPER_CMD, with that SEQ, when the next sample is
// ready. A half arriving for a SEQ already ticked is counted in late_halves, unused.
// Real time: frames are read at each 1 kHz tick (latency up to one period); a tick
// started more than one period after its deadline is a deadline miss; more than 50
// periods behind, the clock resyncs to now (the skipped ticks are counted as misses).
//
// Frame times (FrameTime): the 8-bit SEQ wraps every 256 samples, so a gap of 256 lost
// samples looks like none and one of 127..255 like a late frame. With FrameTime::arrival
// every frame is handed to the port with its arrival time (Transport::receive_timed) and
// the port measures long silences by it (hal/host/hal_host.h "Frame times"): any gap of
// FAILSAFE_STALE_SAMPLES or more makes the channels stale, whatever its length. That is
// the default in real time. In lockstep the default is FrameTime::none: a lockstep plant
// waits for the answer to every control step, so it loses no sample without failing its
// run, and a pause of that plant (a loaded host) is not lost time; a standalone ECU on a
// live bus, whose source may not wait (canplayer, a real plant), asks for arrival times.
// deliver() hands a frame over with a time of the caller's (a replay: the log's stamps).
#ifndef CABSUSP_HIL_ECU_NODE_HPP
#define CABSUSP_HIL_ECU_NODE_HPP

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "cabsusp/hil/transport.hpp"
#include "cabsusp/plant/number_text.hpp"
#include "cs_frames.h"

namespace cabsusp::hil {

struct EcuNodeStats {
  cs_rx_t rx;                      // per-stream counts, rejections by reason
  std::uint64_t samples = 0;       // ecu_tick() calls
  std::uint64_t control_steps = 0; // DAMPER_CMD frames sent
  std::uint64_t incomplete_samples = 0;  // lockstep: a SEQ whose other frame never came;
                                         // real time: a tick without both frames fresh
  std::uint64_t configs_applied = 0;
  std::uint64_t configs_refused = 0;
  std::uint64_t deadline_misses = 0;     // real time only
  std::uint64_t late_halves = 0;         // lockstep: a SENSOR frame for a SEQ already ticked
  std::uint64_t missing_ticks = 0;       // lockstep: ticks for SEQs that never arrived
  std::uint64_t time_gaps = 0;           // lockstep: gaps measured by time beyond the SEQ
  std::uint64_t tx_frames = 0;           // frames sent (DAMPER_CMD, ECU_STATUS, ACK)
  int last_config_result = -1;           // cs_status_t of the last ECU_CONFIG answered
  std::uint8_t last_config_req_id = 0;   // its REQ_ID
};

// Settings a firmware takes at build time, not over CAN (ECU_CONFIG has no K_F, no
// endstop zone and no schedule scale): a node with them runs as a firmware built with
// those defaults (CFG_DEFAULT_KF_N_PER_A in config.h, ENDSTOP_ZONE_UM_DEFAULT in
// endstop.h, HSAC_SCHED_SCALE_Q16_DEFAULT in hsac.h). Unset: the firmware's default.
struct EcuBuild {
  std::optional<std::uint16_t> kf_n_per_a;      // K_F, N/A, CFG_KF_MIN..MAX_N_PER_A
  std::optional<std::int32_t> endstop_zone_um;  // start of the endstop's Zone 2, um,
                                                // kEndstopZoneMin_um..kEndstopZoneMax_um
  std::optional<std::uint32_t> sched_scale_q16; // hsac's schedule scale, Q16,
                                                // 0..kSchedScaleMax_q16 (4.0)
};
// The zone's accepted range: a zone at the 25 mm bump stops would never act.
constexpr std::int32_t kEndstopZoneMin_um = 1000;
constexpr std::int32_t kEndstopZoneMax_um = 24000;
// HSAC_SCHED_SCALE_MAX_Q16 of hsac.h (4.0; ecu_node.cpp checks that they agree).
constexpr std::uint32_t kSchedScaleMax_q16 = 262144;

// The build settings on a command line, one parser for cabsusp-hil run, cabsusp-ecu and
// cabsusp-replay --ecu (a log replayed through the firmware needs the build that made it):
// --kf N (an integer, N/A), --endstop-zone-mm Z (mm, to 0.001) and --schedule-scale X
// (to the nearest 1/65536, halves away from zero). Z and X are plain decimals (digits,
// an optional fraction): no sign, blank, exponent or hex.
bool is_ecu_build_option(const std::string& opt);
// OPT's VALUE into build; std::invalid_argument "option OPT: what is wrong" otherwise.
void parse_ecu_build_option(const std::string& opt, const std::string& value, EcuBuild& build);
// The real-valued options' grammar (number_text.hpp): every HIL program's too.
using cabsusp::plant::plain_decimal;
// The options that give build ("--kf 1400 --schedule-scale 1.5"; "" for none set).
std::string ecu_build_options(const EcuBuild& build);
// --help text of the three options for a program where every controller takes them.
extern const char* const kEcuBuildOptionsHelp;

class EcuNode {
 public:
  enum class Clock { lockstep, realtime };
  enum class FrameTime { none, arrival };
  // FrameTime: arrival in real time, none in lockstep (see above).
  explicit EcuNode(Transport& bus, Clock clock = Clock::lockstep);
  EcuNode(Transport& bus, Clock clock, FrameTime time);
  ~EcuNode();
  EcuNode(const EcuNode&) = delete;
  EcuNode& operator=(const EcuNode&) = delete;

  // Lockstep: handle the frames that arrive within timeout (at least one wait); returns
  // false when none arrived. Real time: runs ticks due by now, then returns true.
  bool poll(std::chrono::nanoseconds timeout);
  // poll() until stop is set.
  void run(const std::atomic<bool>& stop);
  // Lockstep: handle one frame as if received, with its time t_us (HAL_HOST_NO_TIME:
  // none); the answers go out on the bus as usual.
  void deliver(const cs_can_frame_t& frame, std::int64_t t_us);
  // The build-time settings, before the first frame (after ecu_init: the running K_F,
  // both sides' endstop zone and schedule scale; kept across ECU_CONFIG requests and
  // fault recoveries).
  // std::invalid_argument naming the value and its range if one is out of range.
  void apply_build(const EcuBuild& build);
  // Up to date after every poll(); read it from the thread that polls, or after run().
  const EcuNodeStats& stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace cabsusp::hil

#endif
