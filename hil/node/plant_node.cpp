// SPDX-License-Identifier: Apache-2.0
// plant_node.cpp — the plant on a CAN bus (plant_node.hpp).
#include "cabsusp/hil/plant_node.hpp"

#include <time.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cabsusp/plant/errors.hpp"
#include "cabsusp/plant/output_file.hpp"
#include "cabsusp/plant/simulation.hpp"
#include "cabsusp/plant/trace.hpp"
#include "config.h"
#include "cs_candump.h"
#include "timespec_ns.hpp"

namespace cabsusp::hil {

namespace cp = cabsusp::plant;
using steady = std::chrono::steady_clock;

namespace {

constexpr long kAnswerOffsetUs = 500;   // lockstep: the ECU's answers, after the sample
constexpr std::uint8_t kConfigReqId = 1;
constexpr std::chrono::microseconds kRtGuard{200};  // real time: stop receiving this early

const char* status_name(unsigned s) {
  static const char* const names[] = {"CS_OK",     "CS_E_NULL",    "CS_E_MODE", "CS_E_BSKY",
                                      "CS_E_VO",   "CS_E_CURRENT", "CS_E_KF",   "CS_E_SIDE"};
  return s < sizeof names / sizeof names[0] ? names[s] : "?";
}

// Q16 multiplier to its wire resolution, 0.1 (the ECU rounds the same way).
double mult_tenths(std::int32_t q16) {
  const long long tenths = (static_cast<long long>(q16) * 10 + 32768) / 65536;
  return static_cast<double>(tenths) / 10.0;
}

}  // namespace

const std::vector<cp::TraceColumn> kTraceColumns = {{"i_cmd_L_mA", 0}, {"i_cmd_R_mA", 0}, {"m_mean_L", 1},
                                                   {"m_mean_R", 1},   {"m_peak_L", 1},   {"m_peak_R", 1},
                                                   {"diag_L", 0},     {"diag_R", 0}};

std::uint32_t PlantNodeStats::rejected() const { return cs_rx_rejected_total(&rx); }

long PlantNodeStats::faults() const {
  long lost = 0;
  for (unsigned m = 0; m < CS_MSG_COUNT; ++m) lost += static_cast<long>(rx.counts[m].lost);
  return static_cast<long>(rejected()) + lost + timeouts + missing_status + unexpected_seq +
         deadline_misses + late_commands;
}

std::string PlantNodeStats::fault_report() const {
  std::ostringstream o;
  o << "faults=" << faults();
  auto item = [&o](const std::string& what, long n) {
    if (n != 0) o << ' ' << what << '=' << n;
  };
  for (unsigned m = 0; m < CS_MSG_COUNT; ++m) {
    const cs_rx_counts_t& c = rx.counts[m];
    const std::string name = cs_msg_name(static_cast<cs_msg_t>(m));
    item(name + ".lost", static_cast<long>(c.lost));
    item(name + ".gaps", static_cast<long>(c.gaps));
    item(name + ".dlc", static_cast<long>(c.bad_dlc));
    item(name + ".crc", static_cast<long>(c.bad_crc));
    item(name + ".range", static_cast<long>(c.out_of_range));
    item(name + ".repeat", static_cast<long>(c.repeated));
    item(name + ".late", static_cast<long>(c.late));
  }
  item("unknown_id", static_cast<long>(rx.unknown_id));
  item("bad_kind", static_cast<long>(rx.bad_kind));
  item("timeouts", timeouts);
  item("missing_status", missing_status);
  item("unexpected_seq", unexpected_seq);
  item("deadline_misses", deadline_misses);
  item("late_commands", late_commands);
  return o.str();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()));
  const std::size_t i = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(i, v.size() - 1)];
}

namespace {
cs_ecu_config_t ecu_config_request(const PlantNodeConfig& cfg) {
  cs_ecu_config_t r{};
  r.req_id = kConfigReqId;
  r.mode = controller_mode(cfg.controller);
  r.bsky_nspm = cfg.bsky_nspm;
  r.vo_mmps = cfg.vo_mmps;
  r.on_current_ma = CFG_DEFAULT_ON_MA;
  r.fallback_ma = CFG_DEFAULT_FALLBACK_MA;
  return r;
}

// The checks that need no simulation: the ECU request encodable (b_sky on its 250 N*s/m
// step, ranges), the duration within the scenario. Returns the run's duration, s.
double checked_duration(const PlantNodeConfig& cfg) {
  const cs_ecu_config_t req = ecu_config_request(cfg);
  cs_can_frame_t f{};
  cs_tx_t probe;
  cs_tx_init(&probe);
  if (cs_enc_ecu_config(&probe, &req, &f) != CS_FR_OK) {
    throw cp::InputError("ECU configuration out of range: b_sky " + std::to_string(cfg.bsky_nspm) +
                         " N*s/m (1000..1000000, step 250), V_o " + std::to_string(cfg.vo_mmps) +
                         " mm/s (1..10000)");
  }
  const double duration = cfg.duration_s >= 0.0 ? cfg.duration_s : cfg.scenario.duration_s;
  if (!(duration >= kMinRunDuration_s) || duration > cfg.scenario.duration_s) {
    std::ostringstream os;
    os << "run duration " << duration << " s: outside [" << kMinRunDuration_s << ", "
       << cfg.scenario.duration_s << "] s (one control period to the end of scenario "
       << cfg.scenario.name << ")";
    throw cp::InputError(os.str());
  }
  return duration;
}

cp::DamperKind damper_of(const PlantNodeConfig& cfg) {
  return cfg.controller == Controller::stock ? cp::DamperKind::stock : cp::DamperKind::mr;
}

// The simulation of a run: its inputs tabulated up to the run's end only.
std::unique_ptr<cp::Simulation> make_simulation(const PlantNodeConfig& cfg, double duration_s) {
  cp::SimulationOptions so = cfg.simulation;
  so.duration_s = duration_s;
  // Where a command can apply (erk stops there exactly): the tick after a control step in
  // lockstep, any tick in real time (the newest command that arrived). The stock plant
  // takes no command: none, so erk steps as cabsusp-plant run --damper stock does.
  if (cfg.controller == Controller::stock) {
    so.command_period_s = 0.0;
  } else {
    so.command_period_s = (cfg.realtime ? 1 : kDecimation) * so.sample_s;
  }
  return std::make_unique<cp::Simulation>(cfg.params, cfg.scenario, damper_of(cfg),
                                          Eigen::Vector2d(0.0, 0.0), so);
}
}  // namespace

void check_plant_node_config(const PlantNodeConfig& cfg) {
  (void)make_simulation(cfg, checked_duration(cfg));
  if (!cfg.out_dir.empty()) cp::check_output_dir(cfg.out_dir);
}

struct PlantNode::Impl {
  Transport& bus;
  PlantNodeConfig cfg;
  PlantNodeStats stats;
  std::unique_ptr<cp::OutputFile> log;
  std::unique_ptr<cp::TraceWriter> trace;
  std::unique_ptr<cp::Simulation> sim;
  cs_tx_t tx{};
  long n_samples = 0;                  // last sample index (rows 0..n_samples)
  std::function<void()> peer;          // lockstep: the ECU run on this thread (drive_peer)

  // Received state.
  std::optional<cs_damper_cmd_t> newest_cmd;    // newest accepted DAMPER_CMD
  bool cmd_fresh = false;                        // not applied yet
  std::optional<cs_ecu_status_t> newest_status;
  bool status_fresh = false;
  std::optional<cs_ecu_config_ack_t> ack;
  // Applied (in force from this tick on), shown in the trace.
  cs_damper_cmd_t applied_cmd{};
  cs_ecu_status_t applied_status{};

  // Round trip: when the SENSOR_B of each SEQ went out, and whether its answer is still open.
  std::array<steady::time_point, 256> sent_b{};
  std::array<bool, 256> rtt_open{};
  bool cmd_since_tick = false;         // real time: a DAMPER_CMD arrived since the last tick
  long ticks_without_cmd = 0;
  // The timestamp given to received frames (lockstep: simulated).
  long long rx_stamp_us = 0;

  Impl(Transport& b, PlantNodeConfig c) : bus(b), cfg(std::move(c)) {
    cs_rx_init(&stats.rx, CS_RX_SUB_PLANT);
    cs_tx_init(&tx);
    const double duration_s = checked_duration(cfg);
    n_samples = std::lround(duration_s / 1e-3);
    applied_status.m_mean_q16[0] = applied_status.m_mean_q16[1] = CS_FR_Q16_ONE;
    applied_status.m_peak_q16[0] = applied_status.m_peak_q16[1] = CS_FR_Q16_ONE;
    // The model first (a sleeper the cab cannot carry is refused here), then the files:
    // nothing is created or written before everything that can be checked is.
    sim = make_simulation(cfg, duration_s);
    if (!cfg.out_dir.empty()) cp::make_output_dir(cfg.out_dir);
    // Both files buffered, written out together (sync_files: at a control period in real
    // time, once 64 kB gathered in lockstep, at the end), so they always end at the same
    // sample.
    if (!cfg.bus_log_path.empty()) log = std::make_unique<cp::OutputFile>(cfg.bus_log_path, 0);
    if (!cfg.trace_path.empty()) {
      trace = std::make_unique<cp::TraceWriter>(cfg.trace_path, cfg.trace_format, kTraceColumns, 0);
    }
  }

  cs_ecu_config_t config_request() const { return ecu_config_request(cfg); }

  std::string log_ifname() const {
    if (!cfg.realtime) return cfg.log_ifname;
    std::string n = bus.name();
    return n.empty() || n.size() >= CS_CANDUMP_IFNAME_MAX ? cfg.log_ifname : n;
  }

  void write_log(const cs_can_frame_t& f, long long stamp_us) {
    if (!log) return;
    cs_candump_rec_t rec{};
    if (cfg.realtime) {
      struct timespec ts {};
      clock_gettime(CLOCK_REALTIME, &ts);
      rec.sec = static_cast<std::uint64_t>(ts.tv_sec);
      rec.usec = static_cast<std::uint32_t>(ts.tv_nsec / 1000);
    } else {
      rec.sec = static_cast<std::uint64_t>(stamp_us / 1000000);
      rec.usec = static_cast<std::uint32_t>(stamp_us % 1000000);
    }
    const std::string ifn = log_ifname();
    // Truncated like snprintf would, without its format parsing (a line per frame); rec is
    // zeroed, so the name stays NUL-terminated.
    std::memcpy(rec.ifname, ifn.data(), std::min(ifn.size(), sizeof rec.ifname - 1));
    rec.dir = 0;
    rec.frame = f;
    char line[CS_CANDUMP_LINE_MAX];
    std::size_t n = 0;
    if (cs_candump_format(line, sizeof line, &rec, &n) != CS_CANDUMP_OK)
      throw cp::RunError(log->partial_path() + ": frame not formattable as a candump line");
    log->write(line, n);
  }

  // Lockstep: the files go out together once either has gathered this much.
  static constexpr std::size_t kLockstepFlushBytes = std::size_t{1} << 16;
  bool files_full() const {
    return (log && log->buffered() >= kLockstepFlushBytes) ||
           (trace && trace->buffered() >= kLockstepFlushBytes);
  }

  // Both files out to the same sample (the log first: the trace never runs ahead of it).
  // If either cannot be written, both stay at the sample of the last sync: the failed one
  // is cut back by its own flush, the log cut back to where it was, and neither is written
  // again.
  void sync_files() {
    if ((log && log->failed()) || (trace && trace->failed())) return;
    const std::size_t log_at = log ? log->written() : 0;
    try {
      if (log) log->flush();
      if (trace) trace->flush();
    } catch (const cp::RunError&) {
      if (log) log->stop_at(log_at);
      if (trace) trace->stop();
      throw;
    }
  }

  void send(const cs_can_frame_t& f, long long stamp_us) {
    write_log(f, stamp_us);
    bus.send(f);
  }

  // Real time: the receiver measures long silences by the arrival times as well as by the
  // 4-bit counters (cs_rx_frame_at), so commands after an ECU stall are not "late".
  // Lockstep: the counters and the SEQ floor alone (the wait is the protocol).
  void handle(const cs_can_frame_t& f, std::int64_t t_us) {
    const steady::time_point now = steady::now();
    write_log(f, rx_stamp_us);
    cs_rx_msg_t m{};
    const cs_rx_verdict_t v = cs_rx_frame_at(&stats.rx, &f, cfg.realtime ? t_us : CS_RX_NO_TIME, &m);
    if (v != CS_RX_OK && v != CS_RX_OK_GAP) return;
    switch (m.msg) {
      case CS_MSG_DAMPER_CMD:
        ++stats.commands;
        if (rtt_open[m.u.damper_cmd.seq]) {
          stats.rtt_us.push_back(
              std::chrono::duration<double, std::micro>(now - sent_b[m.u.damper_cmd.seq]).count());
          rtt_open[m.u.damper_cmd.seq] = false;
        }
        cmd_since_tick = true;
        newest_cmd = m.u.damper_cmd;
        cmd_fresh = true;
        break;
      case CS_MSG_ECU_STATUS:
        ++stats.statuses;
        newest_status = m.u.ecu_status;
        status_fresh = true;
        break;
      case CS_MSG_ECU_CONFIG_ACK:
        ack = m.u.ecu_config_ack;
        break;
      default:
        break;
    }
  }

  // Receive until pred() holds (true), the wall-clock timeout runs out or stop (false).
  template <class Pred>
  bool wait_for(Pred pred, std::chrono::nanoseconds timeout, const std::atomic<bool>& stop) {
    const steady::time_point deadline = steady::now() + timeout;
    while (!pred()) {
      if (stop.load()) return false;
      const auto left = deadline - steady::now();
      if (left <= std::chrono::nanoseconds::zero()) return false;
      const auto slice = std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds(20));
      std::optional<Transport::Received> f;
      if (peer) {  // the ECU on this thread: run it once nothing is queued for the plant
        f = bus.receive_timed(std::chrono::nanoseconds::zero());
        if (!f) {
          peer();
          f = bus.receive_timed(std::chrono::nanoseconds::zero());
        }
      }
      if (!f) f = bus.receive_timed(slice);
      if (f) handle(f->frame, f->t_us);
    }
    return true;
  }

  // Apply the newest command (and status) received: in force from this tick on.
  void apply_received() {
    if (cmd_fresh) {
      applied_cmd = *newest_cmd;
      cmd_fresh = false;
      if (cfg.controller != Controller::stock) {
        sim->set_current_command({applied_cmd.current_ma[0] / 1000.0, applied_cmd.current_ma[1] / 1000.0});
      }
    }
    if (status_fresh) {
      applied_status = *newest_status;
      status_fresh = false;
    }
  }

  void trace_row() {
    if (!trace) return;
    const double extra[] = {static_cast<double>(applied_cmd.current_ma[0]),
                            static_cast<double>(applied_cmd.current_ma[1]),
                            mult_tenths(applied_status.m_mean_q16[0]),
                            mult_tenths(applied_status.m_mean_q16[1]),
                            mult_tenths(applied_status.m_peak_q16[0]),
                            mult_tenths(applied_status.m_peak_q16[1]),
                            static_cast<double>(applied_status.diag[0]),
                            static_cast<double>(applied_status.diag[1])};
    static_assert(sizeof extra / sizeof extra[0] == 8, "one value per kTraceColumns entry");
    trace->row(*sim, extra);
  }

  void send_sample(long k, long long stamp_us) {
    const std::uint8_t seq = static_cast<std::uint8_t>(k & 0xFF);
    const auto& counts = sim->sample().adc.counts;
    cs_can_frame_t a{}, b{};
    if (cs_enc_sample(seq, counts.data(), &a, &b) != CS_FR_OK) {
      throw cp::RunError("cs_enc_sample failed at sample " + std::to_string(k));
    }
    send(a, stamp_us);
    sent_b[seq] = steady::now();  // the round trip starts as SENSOR_B goes out
    rtt_open[seq] = true;
    send(b, stamp_us);
    ++stats.samples;
  }

  PlantNodeResult configure(const std::atomic<bool>& stop) {
    const cs_ecu_config_t req = config_request();
    cs_can_frame_t f{};
    cs_enc_ecu_config(&tx, &req, &f);  // checked in the constructor
    rx_stamp_us = 0;
    send(f, 0);
    const bool got = wait_for(
        [this] { return ack.has_value() && ack->req_id == kConfigReqId; }, cfg.answer_timeout, stop);
    if (!got) {
      if (stop.load()) return {PlantNodeResult::Status::interrupted, "interrupted before the ECU_CONFIG_ACK"};
      ++stats.timeouts;
      return {PlantNodeResult::Status::failed,
              "no ECU_CONFIG_ACK within " + std::to_string(cfg.answer_timeout.count()) +
                  " ms on " + bus.name() + ": the ECU is not running or not on this bus"};
    }
    if (ack->result != 0) {
      return {PlantNodeResult::Status::failed,
              std::string("the ECU refused the configuration (mode ") + controller_name(cfg.controller) +
                  ", b_sky " + std::to_string(cfg.bsky_nspm) + " N*s/m, V_o " +
                  std::to_string(cfg.vo_mmps) + " mm/s): RESULT " + std::to_string(ack->result) +
                  " " + status_name(ack->result)};
    }
    return {};
  }

  PlantNodeResult lockstep(const std::atomic<bool>& stop) {
    for (long k = 0;; ++k) {
      if (stop.load()) return interrupted();
      apply_received();
      const long long t_us = k * kSampleUs;
      send_sample(k, t_us);
      if (k % kDecimation == kDecimation - 1) {
        const std::uint8_t seq = static_cast<std::uint8_t>(k & 0xFF);
        cs_rx_set_min_seq(&stats.rx, CS_MSG_DAMPER_CMD, seq);
        rx_stamp_us = t_us + kAnswerOffsetUs;
        bool got_cmd = false;
        bool got_status = false;
        const std::uint32_t status_before = stats.rx.counts[CS_MSG_ECU_STATUS].accepted;
        const bool ok = wait_for(
            [&] {
              if (cmd_fresh && newest_cmd->seq == seq) got_cmd = true;
              else if (cmd_fresh) {  // accepted, but not the answer to this sample
                ++stats.unexpected_seq;
                cmd_fresh = false;
              }
              return got_cmd;
            },
            cfg.answer_timeout, stop);
        if (!ok) {
          if (stop.load()) return interrupted_at_sample();
          ++stats.timeouts;
          return {PlantNodeResult::Status::failed,
                  "no DAMPER_CMD answering sample " + std::to_string(k) + " (SEQ " +
                      std::to_string(seq) + ", t=" + fmt_t(k) + " s) within " +
                      std::to_string(cfg.answer_timeout.count()) + " ms on " + bus.name() +
                      ": the ECU is gone"};
        }
        // Its ECU_STATUS follows it; a lost one is counted, not waited for long.
        got_status = wait_for([&] { return stats.rx.counts[CS_MSG_ECU_STATUS].accepted != status_before; },
                              std::min<std::chrono::nanoseconds>(cfg.answer_timeout, std::chrono::milliseconds(50)),
                              stop);
        if (!got_status) {
          if (stop.load()) return interrupted_at_sample();
          ++stats.missing_status;
        }
      }
      trace_row();
      if (k % kDecimation == kDecimation - 1 && files_full()) sync_files();
      if (k >= n_samples) break;
      sim->step();
    }
    return {};
  }

  PlantNodeResult realtime(const std::atomic<bool>& stop) {
    const struct timespec t0 = add_ns(mono_now(), 5000000);  // 5 ms to settle
    for (long k = 0;; ++k) {
      if (stop.load()) return interrupted();
      const struct timespec deadline = add_ns(t0, static_cast<long long>(k) * kSampleUs * 1000);
      if (diff_ns(mono_now(), deadline) > 0) ++stats.deadline_misses;
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
        if (stop.load()) return interrupted();
      }
      while (auto f = bus.receive_timed(std::chrono::nanoseconds::zero())) handle(f->frame, f->t_us);
      apply_received();
      // The ECU controls on its own clock and phase: count each whole control period
      // (5 ticks) that passed without a new DAMPER_CMD.
      if (cmd_since_tick) {
        ticks_without_cmd = 0;
      } else if (k > 0 && ++ticks_without_cmd % kDecimation == 0) {
        ++stats.late_commands;
      }
      cmd_since_tick = false;
      send_sample(k, 0);
      trace_row();
      if (k % kDecimation == kDecimation - 1) sync_files();
      if (k >= n_samples) break;
      sim->step();
      // Take frames as they come until just before the next tick (exact arrival times).
      const struct timespec next = add_ns(deadline, kSampleUs * 1000);
      for (;;) {
        const long long left = diff_ns(next, mono_now()) -
                               std::chrono::duration_cast<std::chrono::nanoseconds>(kRtGuard).count();
        if (left <= 0) break;
        if (auto f = bus.receive_timed(std::chrono::nanoseconds(left))) handle(f->frame, f->t_us);
      }
    }
    return {};
  }

  static std::string fmt_t(long k) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", static_cast<double>(k) * 1e-3);
    return b;
  }

  PlantNodeResult interrupted() {
    return {PlantNodeResult::Status::interrupted, "interrupted at t=" + fmt_t(std::lround(sim->t() * 1e3)) + " s"};
  }

  // Stopped while waiting for the answer to the sample just sent: its row too, so the
  // trace ends at the sample the log ends at.
  PlantNodeResult interrupted_at_sample() {
    trace_row();
    return interrupted();
  }

  PlantNodeResult run(const std::atomic<bool>& stop) {
    const steady::time_point w0 = steady::now();
    PlantNodeResult r = configure(stop);
    if (r.status == PlantNodeResult::Status::ok) {
      try {
        r = cfg.realtime ? realtime(stop) : lockstep(stop);
      } catch (...) {
        finish(w0);
        throw;
      }
    }
    finish(w0);
    return r;
  }

  void finish(steady::time_point w0) {
    stats.wall_s = std::chrono::duration<double>(steady::now() - w0).count();
    stats.sim_s = sim->t();
    stats.bump_impacts = sim->bump_stops().impacts[0] + sim->bump_stops().impacts[1];
    sync_files();
  }

  void commit() {
    if (log) log->commit();
    if (trace) trace->commit();
  }
};

PlantNode::PlantNode(Transport& bus, PlantNodeConfig cfg)
    : impl_(std::make_unique<Impl>(bus, std::move(cfg))) {}
PlantNode::~PlantNode() = default;

void PlantNode::drive_peer(std::function<void()> poll_peer) {
  if (impl_->cfg.realtime) throw std::invalid_argument("PlantNode::drive_peer: lockstep only");
  impl_->peer = std::move(poll_peer);
}
PlantNodeResult PlantNode::run(const std::atomic<bool>& stop) { return impl_->run(stop); }
void PlantNode::commit() { impl_->commit(); }
std::string PlantNode::partial_files() const {
  std::string s;
  if (impl_->log) s = impl_->log->partial_path();
  if (impl_->trace) s += (s.empty() ? "" : " and ") + impl_->trace->partial_path();
  return s;
}
const PlantNodeStats& PlantNode::stats() const { return impl_->stats; }

}  // namespace cabsusp::hil
