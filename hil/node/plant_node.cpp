// SPDX-License-Identifier: Apache-2.0
// plant_node.cpp — the plant on a CAN bus (plant_node.hpp).
#include "cabsusp/hil/plant_node.hpp"

#include <time.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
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

namespace cabsusp::hil {

namespace cp = cabsusp::plant;
using steady = std::chrono::steady_clock;

namespace {

constexpr long kSampleUs = 1000;        // 1 kHz
constexpr long kAnswerOffsetUs = 500;   // lockstep: the ECU's answers, after the sample
constexpr long kDecimation = 5;         // a control tick every 5th sample
constexpr std::uint8_t kConfigReqId = 1;
constexpr std::chrono::microseconds kRtGuard{200};  // real time: stop receiving this early
// The shortest run: one control period, the first DAMPER_CMD exchanged.
constexpr double kMinDuration_s = static_cast<double>(kDecimation) * static_cast<double>(kSampleUs) * 1e-6;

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

struct timespec mono_now() {
  struct timespec ts {};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts;
}

struct timespec add_ns(struct timespec t, long long ns) {
  long long total = static_cast<long long>(t.tv_nsec) + ns;
  t.tv_sec += static_cast<time_t>(total / 1000000000LL);
  total %= 1000000000LL;
  if (total < 0) {
    total += 1000000000LL;
    t.tv_sec -= 1;
  }
  t.tv_nsec = static_cast<long>(total);
  return t;
}

long long diff_ns(const struct timespec& a, const struct timespec& b) {  // a - b
  return (static_cast<long long>(a.tv_sec) - b.tv_sec) * 1000000000LL + (a.tv_nsec - b.tv_nsec);
}

}  // namespace

const std::vector<cp::TraceColumn> kTraceColumns = {{"i_cmd_L_mA", 0}, {"i_cmd_R_mA", 0}, {"m_mean_L", 1},
                                                   {"m_mean_R", 1},   {"m_peak_L", 1},   {"m_peak_R", 1},
                                                   {"diag_L", 0},     {"diag_R", 0}};

std::optional<Controller> controller_from_name(const std::string& name) {
  for (Controller c : {Controller::stock, Controller::off, Controller::on, Controller::sa,
                       Controller::nj, Controller::hsac}) {
    if (name == controller_name(c)) return c;
  }
  return std::nullopt;
}

const char* controller_name(Controller c) {
  switch (c) {
    case Controller::stock: return "stock";
    case Controller::off: return "off";
    case Controller::on: return "on";
    case Controller::sa: return "sa";
    case Controller::nj: return "nj";
    case Controller::hsac: return "hsac";
  }
  return "?";
}

std::uint8_t controller_mode(Controller c) {
  switch (c) {
    case Controller::stock:
    case Controller::off: return CS_MODE_OFF;
    case Controller::on: return CS_MODE_ON;
    case Controller::sa: return CS_MODE_SA;
    case Controller::nj: return CS_MODE_NJ;
    case Controller::hsac: return CS_MODE_HSAC;
  }
  return CS_MODE_OFF;
}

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
  if (!(duration >= kMinDuration_s) || duration > cfg.scenario.duration_s) {
    std::ostringstream os;
    os << "run duration " << duration << " s: outside [" << kMinDuration_s << ", "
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
    std::snprintf(rec.ifname, sizeof rec.ifname, "%s", ifn.c_str());
    rec.dir = 0;
    rec.frame = f;
    char line[CS_CANDUMP_LINE_MAX];
    const int n = cs_candump_format(line, sizeof line, &rec);
    if (n < 0) throw cp::RunError(log->partial_path() + ": frame not formattable as a candump line");
    log->write(line, static_cast<std::size_t>(n));
  }

  // Lockstep: the files go out together once either has gathered this much.
  static constexpr std::size_t kLockstepFlushBytes = std::size_t{1} << 16;
  bool files_full() const {
    return (log && log->buffered() >= kLockstepFlushBytes) ||
           (trace && trace->buffered() >= kLockstepFlushBytes);
  }

  // Both files out to the same sample (the log first: the trace never runs ahead of it).
  void sync_files() {
    if (log) log->flush();
    if (trace) trace->flush();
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

const char* const kHilCliOptions =
    "  --scenario NAME|FILE   scenario (plant/scenarios/NAME.toml or a path), required\n"
    "  --params NAME|FILE     plant parameters (default table-3.2)\n"
    "  --controller C         stock|off|on|sa|nj|hsac (default hsac); stock: passive plant,\n"
    "                         ECU in mode off, its commands logged but not applied\n"
    "  --bsky N               nominal b_sky, N*s/m, 1000..1000000 in steps of 250 (50000);\n"
    "                         sa, nj and hsac only\n"
    "  --vo V                 no-jerk V_o, mm/s, 1..10000 (100); nj and hsac only\n"
    "  --kf N                 the ECU's K_F, damper force per ampere, N/A, 100..20000\n"
    "                         (1200); sa, nj and hsac only. A build-time setting of the\n"
    "                         firmware (CFG_DEFAULT_KF_N_PER_A): not on CAN, the ECU node\n"
    "                         in this process runs as a firmware built with it\n"
    "  --endstop-zone-mm Z    the ECU's endstop zone (Zone 2 from |d| >= Z), mm, 1..24 in\n"
    "                         steps of 0.001 (15); hsac only. Build time as --kf\n"
    "                         (ENDSTOP_ZONE_UM_DEFAULT)\n"
    "  --schedule-scale X     the ECU's scale of the b_sky schedule's excess over 1.0\n"
    "                         (Tables 8.3/8.4: 1 + X (m - 1)), 0..4, taken to the nearest\n"
    "                         1/65536 (1); hsac only. Build time as --kf\n"
    "                         (HSAC_SCHED_SCALE_Q16_DEFAULT, Q16)\n"
    "  --speed-mph V          the road speed at t = 0 instead of the scenario's [input]\n"
    "                         speed_mph, 0..90 mph (its speed changes keep their to_mph);\n"
    "                         road scenarios only\n"
    "  --sleeper-mass-kg M    the sleeper load instead of the scenario's [sleeper] mass_kg\n"
    "                         (the mass beyond the params' design load, at the scenario's\n"
    "                         x_m, y_m, z_m), -500..2000 kg; scenarios with a [sleeper]\n"
    "                         table only. Either is checked as the file's key would be and\n"
    "                         named in the summary line (scenario_overrides=)\n"
    "  --bus B                inproc or a SocketCAN interface (vcan0, can0)\n"
    "  --realtime             pace to the wall clock (default: lockstep)\n"
    "  --duration S           simulated seconds, 0.005 (one control period) up to the\n"
    "                         scenario's duration_s (default: all of it)\n"
    "  --road-seed N          another realisation of the same road: every ISO 8608\n"
    "                         component reseeded from its file seed and N (0 = the\n"
    "                         file's); an error for a scenario without one\n"
    "  --out DIR              write DIR/bus.log (candump) and DIR/trace.csv: as .partial\n"
    "                         files, renamed when the run succeeds (a failed or stopped run\n"
    "                         leaves the files there before as they were); DIR is created\n"
    "                         if missing, its parent must exist\n"
    "  --trace-format F       csv (default: DIR/trace.csv) or npy (DIR/trace.npy: NumPy\n"
    "                         .npy, one float64 field per column, the same names)\n"
    "  --integrator I         cvode (default; CVODE BDF, the reference) or erk (the fast\n"
    "                         path: explicit adaptive Runge-Kutta; plant/MODEL.md)\n"
    "  --rtol X               the integrator's relative tolerance (1e-8 cvode, 3e-7 erk)\n"
    "  --timeout-ms N         lockstep wait for the ECU's answer (default 2000)\n"
    "  --check                check the options and files (the model built, --duration\n"
    "                         against the scenario, --out's parent), run nothing, write\n"
    "                         nothing: exit 0 if a run would start, else 2\n";

namespace {
std::string fmt_s(double s) {
  std::ostringstream os;
  os << s;
  return os.str();
}

long long integer_value(const std::string& opt, const std::string& v, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0) throw HilUsage("option " + opt + ": not an integer: '" + v + "'");
  if (x < lo || x > hi) {
    throw HilUsage("option " + opt + ": " + v + " is outside [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  }
  return x;
}
}  // namespace

std::string scenario_overrides_field(const cp::ScenarioOverrides& ov) {
  std::string out;
  char buf[64];
  for (const auto& [name, v] : {std::pair{"speed_mph", ov.speed_mph},
                                std::pair{"sleeper_mass_kg", ov.sleeper_mass_kg}}) {
    if (!v) continue;
    std::snprintf(buf, sizeof buf, "%s%s:%.10g", out.empty() ? "" : ",", name, *v);
    out += buf;
  }
  return out.empty() ? out : " scenario_overrides=" + out;
}

HilCli parse_hil_cli(int argc, char** argv, int first) {
  HilCli cli;
  std::string scenario, params = "table-3.2";
  bool have_scenario = false;
  double rtol = -1.0;  // --rtol: applied to the chosen integrator once all options are read
  double duration = -1.0;
  std::optional<std::uint64_t> road_seed;
  std::vector<std::string> seen;
  for (int i = first; i < argc; ++i) {
    const std::string o = argv[i];
    if (o == "--help" || o == "-h") {
      cli.help = true;
      return cli;
    }
    if (std::find(seen.begin(), seen.end(), o) != seen.end()) throw HilUsage("option " + o + " given twice");
    seen.push_back(o);
    if (o == "--realtime") {
      cli.node.realtime = true;
      continue;
    }
    if (o == "--check") {
      cli.check = true;
      continue;
    }
    static const char* const with_value[] = {"--scenario", "--params", "--controller", "--bsky", "--vo",
                                             "--kf", "--endstop-zone-mm", "--schedule-scale", "--bus",
                                             "--duration", "--road-seed", "--out", "--timeout-ms",
                                             "--trace-format", "--integrator", "--rtol",
                                             "--speed-mph", "--sleeper-mass-kg"};
    if (std::find(std::begin(with_value), std::end(with_value), o) == std::end(with_value)) {
      throw HilUsage("unknown option '" + o + "'");
    }
    if (i + 1 >= argc) throw HilUsage("option " + o + " needs a value");
    const std::string v = argv[++i];
    if (o == "--scenario") {
      scenario = v;
      have_scenario = true;
    } else if (o == "--params") {
      params = v;
    } else if (o == "--controller") {
      const auto c = controller_from_name(v);
      if (!c) throw HilUsage("option --controller: must be stock, off, on, sa, nj or hsac, got '" + v + "'");
      cli.node.controller = *c;
    } else if (o == "--bsky") {
      const long long b = integer_value(o, v, CFG_BSKY_MIN_NSPM, CFG_BSKY_MAX_NSPM);
      if (b % CS_FR_BSKY_LSB_NSPM != 0) throw HilUsage("option --bsky: " + v + " is not a multiple of 250 N*s/m");
      cli.node.bsky_nspm = static_cast<std::uint32_t>(b);
    } else if (o == "--vo") {
      cli.node.vo_mmps = static_cast<std::uint16_t>(integer_value(o, v, CFG_VO_MIN_MMPS, CFG_VO_MAX_MMPS));
    } else if (is_ecu_build_option(o)) {
      try {
        parse_ecu_build_option(o, v, cli.ecu);
      } catch (const std::invalid_argument& e) {
        throw HilUsage(e.what());
      }
    } else if (o == "--bus") {
      if (v.empty() || v.size() >= CS_CANDUMP_IFNAME_MAX || v.find_first_of(" \t/") != std::string::npos) {
        throw HilUsage("option --bus: bad interface name '" + v + "' (1..15 characters, no blanks)");
      }
      cli.bus = v;
    } else if (o == "--duration") {
      char* end = nullptr;
      duration = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(duration)) {
        throw HilUsage("option --duration: not a number of seconds: '" + v + "'");
      }
      if (!(duration >= kMinDuration_s)) {
        throw HilUsage("option --duration: " + v + " s is shorter than one control period (" +
                       fmt_s(kMinDuration_s) + " s): nothing would be exchanged with the ECU");
      }
    } else if (o == "--road-seed") {
      road_seed = cp::parse_road_seed(v);
      if (!road_seed) throw HilUsage("option --road-seed: not an integer 0..2^63-1: '" + v + "'");
    } else if (o == "--speed-mph" || o == "--sleeper-mass-kg") {
      // As --endstop-zone-mm: a plain decimal, a minus allowed (a lighter sleeper load; a
      // negative speed gets the key's own sign check).
      double x = 0.0;
      if (!plain_decimal(v, x, true)) {
        throw HilUsage("option " + o + ": not a plain decimal number: '" + v + "'");
      }
      (o == "--speed-mph" ? cli.overrides.speed_mph : cli.overrides.sleeper_mass_kg) = x;
    } else if (o == "--out") {
      if (v.empty()) throw HilUsage("option --out: empty directory name");
      cli.out_dir = v;
    } else if (o == "--timeout-ms") {
      cli.node.answer_timeout = std::chrono::milliseconds(integer_value(o, v, 1, 3600000));
    } else if (o == "--trace-format") {
      if (v != "csv" && v != "npy") {
        throw HilUsage("option --trace-format: must be csv or npy, got '" + v + "'");
      }
      cli.node.trace_format = v == "npy" ? cp::TraceFormat::npy : cp::TraceFormat::csv;
    } else if (o == "--integrator") {
      const auto integ = cp::integrator_from_name(v);
      if (!integ) throw HilUsage("option --integrator: must be erk or cvode, got '" + v + "'");
      cli.node.simulation.integrator = *integ;
    } else if (o == "--rtol") {
      char* end = nullptr;
      const double r = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(r >= 1e-13 && r <= 1e-3)) {
        throw HilUsage("option --rtol: not a number in [1e-13, 1e-3]: '" + v + "'");
      }
      rtol = r;
    }
  }
  if (rtol > 0.0) {
    (cli.node.simulation.integrator == cp::Integrator::erk ? cli.node.simulation.erk_rtol
                                                           : cli.node.simulation.rtol) = rtol;
  }
  if (!have_scenario) throw HilUsage("--scenario is required");
  // Values the chosen controller never uses would be silently ignored: refused instead.
  const Controller c = cli.node.controller;
  const bool uses_bsky = c == Controller::sa || c == Controller::nj || c == Controller::hsac;
  const bool uses_vo = c == Controller::nj || c == Controller::hsac;
  const bool have_bsky = std::find(seen.begin(), seen.end(), "--bsky") != seen.end();
  const bool have_vo = std::find(seen.begin(), seen.end(), "--vo") != seen.end();
  if (have_bsky && !uses_bsky) {
    throw HilUsage(std::string("option --bsky: --controller ") + controller_name(c) +
                   " has no skyhook gain (only sa, nj and hsac)");
  }
  if (have_vo && !uses_vo) {
    throw HilUsage(std::string("option --vo: --controller ") + controller_name(c) +
                   " has no no-jerk V_o (only nj and hsac)");
  }
  if (cli.ecu.kf_n_per_a && !uses_bsky) {
    throw HilUsage(std::string("option --kf: --controller ") + controller_name(c) +
                   " does not use K_F (only sa, nj and hsac)");
  }
  if (cli.ecu.sched_scale_q16 && c != Controller::hsac) {
    throw HilUsage(std::string("option --schedule-scale: --controller ") + controller_name(c) +
                   " has no b_sky schedule (only hsac)");
  }
  if (cli.ecu.endstop_zone_um && c != Controller::hsac) {
    throw HilUsage(std::string("option --endstop-zone-mm: --controller ") + controller_name(c) +
                   " has no endstop level (only hsac)");
  }
  cli.node.params = cp::load_params(cp::resolve_data_file(params, "params"));
  cli.node.scenario = cp::load_scenario(cp::resolve_data_file(scenario, "scenarios"), cli.overrides);
  if (road_seed) cp::reseed_road(cli.node.scenario, *road_seed);
  if (duration > cli.node.scenario.duration_s) {
    throw HilUsage("option --duration: " + fmt_s(duration) + " s is past the end of scenario " +
                   cli.node.scenario.name + " (" + cli.node.scenario.source + ", duration_s = " +
                   fmt_s(cli.node.scenario.duration_s) + " s): its inputs end there");
  }
  cli.node.duration_s = duration;
  if (!cli.out_dir.empty()) {
    try {
      cp::check_output_dir(cli.out_dir);  // before any bus is opened; created by the node
    } catch (const cp::InputError& e) {
      throw HilUsage(std::string("option --out: ") + e.what());
    }
    cli.node.out_dir = cli.out_dir;
    cli.node.bus_log_path = cli.out_dir + "/bus.log";
    cli.node.trace_path =
        cli.out_dir + (cli.node.trace_format == cp::TraceFormat::npy ? "/trace.npy" : "/trace.csv");
  }
  return cli;
}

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
