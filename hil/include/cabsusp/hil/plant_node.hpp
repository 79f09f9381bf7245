// SPDX-License-Identifier: Apache-2.0
// plant_node.hpp — the plant (plant/, CAN-free) as a node on a CAN bus.
//
// Lockstep (default, docs/design.md §6): for sample k (t = k ms) the node sends SENSOR_A then
// SENSOR_B with SEQ = k mod 256; after each control tick (k mod 5 == 4) it waits for the
// DAMPER_CMD answering SEQ k and then the ECU_STATUS of that step. The command answering
// sample k applies from the next tick, t_{k+1} (Simulation::set_current_command there, mA -> A),
// which is also when a real-time plant first sees it; row k+1 of the trace is the first to
// show it. A wall-clock timeout on the wait (answer_timeout) fails the run: the ECU is gone.
// Real time: sample k is sent at t0 + k ms (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME));
// the node never waits for a command, applies the newest that arrived at each tick, and counts
// deadline misses (a tick whose time had passed before the node was ready for it). The ECU
// then controls on its own clock and phase, so a command answers whatever SEQ it last had.
//
// Before sample 0 the node sends ECU_CONFIG (the requested mode, b_sky, V_o; the firmware's
// defaults CFG_DEFAULT_ON_MA / CFG_DEFAULT_FALLBACK_MA for the rest) and waits for the
// ECU_CONFIG_ACK; a refused request (RESULT != 0) fails the run with the reason.
// Controller `stock`: the plant has the stock passive dampers and ignores the commands; the
// ECU runs in mode off (its commands are still logged and traced).
//
// Every received frame goes through a cs_rx_t (CS_RX_SUB_PLANT); rejections are counted by
// reason and reported. bus.log (candump, one line per frame) holds every frame the node
// sends and receives, in that order; it and trace.csv are written out together at every
// control period and at the end, so both end at the same sample. Lockstep timestamps are simulated time, base 0:
// frames of sample k at t_k, the ECU's answers at t_k + 500 us, the configuration exchange at
// 0; interface name log_ifname whatever the transport, so logs over inproc and vcan0 are
// byte-identical. Real time: wall-clock (CLOCK_REALTIME) timestamps, the transport's name.
// trace.csv: the columns of `cabsusp-plant run` (plant/trace.hpp) plus kTraceColumns, at 1 kHz,
// the ECU values held from the tick after the control step that sent them.
#ifndef CABSUSP_HIL_PLANT_NODE_HPP
#define CABSUSP_HIL_PLANT_NODE_HPP

#include <atomic>
#include <chrono>
#include <functional>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cabsusp/hil/controllers.hpp"
#include "cabsusp/hil/transport.hpp"
#include "cabsusp/plant/params.hpp"
#include "cabsusp/plant/scenario.hpp"
#include "cabsusp/plant/simulation.hpp"
#include "cabsusp/plant/trace.hpp"
#include "cs_frames.h"

namespace cabsusp::hil {

// The node's clock: a sample every kSampleUs µs (1 kHz), a control step every kDecimation-th.
constexpr long kSampleUs = 1000;
constexpr long kDecimation = 5;
// The shortest run: one control period, the first DAMPER_CMD exchanged.
constexpr double kMinRunDuration_s =
    static_cast<double>(kDecimation) * static_cast<double>(kSampleUs) * 1e-6;

// The columns the HIL adds to the plant trace.
extern const std::vector<plant::TraceColumn> kTraceColumns;

struct PlantNodeConfig {
  plant::Params params;
  plant::Scenario scenario;
  plant::SimulationOptions simulation;  // integrator (its duration_s is the run's, set here)
  Controller controller = Controller::hsac;
  std::uint32_t bsky_nspm = 50000;      // CFG_DEFAULT_BSKY_NSPM; multiple of 250
  std::uint16_t vo_mmps = 100;          // CFG_DEFAULT_VO_MMPS
  bool realtime = false;
  double duration_s = -1.0;             // < 0: the scenario's duration; else 0.005 s (one
                                        // control period) up to it (InputError otherwise)
  std::chrono::milliseconds answer_timeout{2000};  // lockstep wait for DAMPER_CMD / ACK
  std::string log_ifname = "vcan0";     // interface named in a lockstep bus.log
  std::string out_dir;                  // created (last level only) once all else is checked
  std::string bus_log_path;             // empty: no bus.log
  std::string trace_path;               // empty: no trace
  plant::TraceFormat trace_format = plant::TraceFormat::csv;
};

struct PlantNodeStats {
  cs_rx_t rx;                           // per-stream counts and rejections by reason
  long samples = 0;                     // samples sent
  long commands = 0;                    // DAMPER_CMD accepted
  long statuses = 0;                    // ECU_STATUS accepted
  long timeouts = 0;                    // lockstep waits that ran out (the run failed)
  long missing_status = 0;              // lockstep: a command without its ECU_STATUS
  long unexpected_seq = 0;              // accepted DAMPER_CMD answering another sample
  long deadline_misses = 0;             // real time only
  long late_commands = 0;               // real time: control periods (5 ticks) without a DAMPER_CMD
  std::vector<double> rtt_us;           // SENSOR_B of sample s sent -> DAMPER_CMD with SEQ s in, wall µs
  double sim_s = 0.0;
  double wall_s = 0.0;
  long bump_impacts = 0;

  std::uint32_t rejected() const;       // cs_rx_rejected_total
  long faults() const;                  // rejected + lost + timeouts + missing + unexpected + misses
  // "rejected=N (crc=.. dlc=..) lost=N ..." : every nonzero fault counter by reason.
  std::string fault_report() const;
};

struct PlantNodeResult {
  enum class Status { ok, failed, interrupted };
  Status status = Status::ok;
  std::string message;                  // why it failed / where it was interrupted
};

class PlantNode {
 public:
  // Builds the simulation (plant::InputError / RunError from the plant), then creates
  // out_dir and opens bus.log and trace.csv as .partial files (plant::OutputFile;
  // plant::InputError if one cannot be written): nothing is written if anything is wrong.
  PlantNode(Transport& bus, PlantNodeConfig cfg);
  ~PlantNode();
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;

  // Lockstep only: poll_peer() runs the ECU on the plant's thread (both nodes in one
  // thread: no handoff through the bus's condition variables at every sample). It is
  // called whenever the plant waits for an answer and finds none queued; it should handle
  // every frame queued for the ECU and return (EcuNode::poll with a zero timeout). The
  // frames and their order on the bus are the same as with the ECU on its own thread.
  void drive_peer(std::function<void()> poll_peer);
  // Configure the ECU, then run the scenario to its end, until stop is set, or until a
  // failure. The .partial files are complete (whole lines, both up to the same sample)
  // when it returns: in real time they are written out together every control period; in
  // lockstep at the control period where 64 kB of either have gathered, and at the end
  // (a stop signal ends the run there too). A write that fails leaves both at the sample
  // of the last write out before it (the failed part cut back off).
  PlantNodeResult run(const std::atomic<bool>& stop);
  // The run succeeded: rename the .partial files to bus.log and trace.csv. RunError on
  // failure. Not called, the files there before are left as they were.
  void commit();
  // "DIR/bus.log.partial and DIR/trace.csv.partial" (what is written), for messages.
  std::string partial_files() const;
  const PlantNodeStats& stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Everything the PlantNode constructor checks before it writes (the ECU request, the
// duration, the model built from params and scenario, out_dir creatable), without a bus
// and without creating or writing anything. plant::InputError / RunError as it would.
void check_plant_node_config(const PlantNodeConfig& cfg);

// Median and 99th percentile (nearest rank) of v; 0 for an empty v.
double percentile(std::vector<double> v, double p);

}  // namespace cabsusp::hil

#endif
