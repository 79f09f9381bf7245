// SPDX-License-Identifier: Apache-2.0
// cabsusp-replay — replay a candump log into a bus, or through the firmware (--ecu).
//
//   cabsusp-replay --log FILE [--bus IFACE|inproc] [--map FROM=TO]... [--fast]
//                  [--only ID,...] [--max-gap S] [--ecu [--kf N] [--endstop-zone-mm Z]
//                  [--schedule-scale X]] [--quiet]
//
// Replay: every classic frame goes to the interface named on its line (renamed by --map),
// or to --bus when given, at its original time relative to the previous frame, or back to
// back with --fast. Pacing keeps an absolute schedule (clock_nanosleep(CLOCK_MONOTONIC,
// TIMER_ABSTIME) to the sum of the gaps, so delays never accumulate); a gap longer than
// --max-gap (default 10 s) is slept as --max-gap, and time going backwards as no wait,
// each with a warning naming FILE:LINE. --only keeps the listed IDs (hex, with or without
// 0x). '--bus inproc' sends into an in-process bus with no listener: a dry run that checks
// and paces the log. The log is read twice, a line at a time (memory does not grow with
// it): once to check every line and open every bus before anything is sent, once to send.
// --ecu: no bus. The log is read once, a line at a time: the SENSOR_A/B and ECU_CONFIG
// frames are fed, in log order and with the log's timestamps (so a gap longer than the
// 8-bit SEQ can tell is still a gap: hal/host/hal_host.h), to the firmware (EcuNode,
// lockstep), and every DAMPER_CMD it produces is compared with the recorded DAMPER_CMD of
// the same SEQ (matched in order within a window of 64 commands: SEQ is 8-bit and wraps);
// a command produced for the log's last frame would be answered after the log's end: no
// difference. A replay that differs names the causes the log shows (real-time timing,
// duplicated frames, or for a current alone the build settings).
// --kf/--endstop-zone-mm/--schedule-scale: the firmware's build-time settings, as the run
// that made the log had them (cabsusp-hil run's summary: ecu_build=...; not on CAN).
// Each difference is printed, then what the firmware made of the log (frames read,
// accepted, rejected by reason, skipped by kind, configurations refused) and the summary.
// FD, XL and raw-DLC frames are skipped and counted in both modes (classic CAN only).
// Exit status: 0 replayed / identical; 1 bus failure / DAMPER_CMDs differ / stdout lost; 2 bad usage,
// unreadable file, a malformed line ("FILE:LINE: what"), nothing to replay, or (--ecu)
// nothing compared: a log without a recorded DAMPER_CMD the firmware answered is not a
// regression test that passed.
#include <sys/stat.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cabsusp/hil/ecu_node.hpp"
#include "cabsusp/hil/transport.hpp"
#include "cabsusp/plant/stop_signals.hpp"
#include "cs_candump.h"
#include "cs_types.h"

namespace {

using cabsusp::hil::EcuNode;
using cabsusp::hil::InprocBus;
using cabsusp::hil::Transport;

constexpr double kDefaultMaxGap_s = 10.0;
constexpr unsigned kMaxWarnings = 10;  // of each kind; then only counted
constexpr std::size_t kWindow = 64;    // --ecu: commands matched within this many

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: cabsusp-replay --log FILE [--bus IFACE|inproc] [--map FROM=TO]...\n"
               "                      [--fast] [--only ID,...] [--max-gap S] [--quiet]\n"
               "                      [--ecu [--kf N] [--endstop-zone-mm Z] [--schedule-scale X]]\n"
               "  Replay a candump log (candump -l / -L format: '(SECONDS.UUUUUU) IFACE ID#DATA')\n"
               "  into a CAN bus with the original inter-frame timing, or as fast as possible.\n"
               "  Classic CAN only: CAN FD, CAN XL and raw-DLC frames are skipped and counted.\n"
               "  --log FILE     the log (a file: it is read twice, checked then sent; with\n"
               "                 --ecu once, so a pipe will do)\n"
               "  --bus IFACE    send every frame there (default: the interface on each line);\n"
               "                 'inproc': an in-process bus with no listener (dry run)\n"
               "  --map FROM=TO  send frames logged on FROM to TO (repeatable; not with --bus)\n"
               "  --fast         no pacing: back to back\n"
               "  --only IDS     only these IDs, hex, comma-separated (e.g. 110,111)\n"
               "  --max-gap S    the longest wait between two frames, seconds (default 10): a\n"
               "                 longer gap is warned about (FILE:LINE) and waited as S; time\n"
               "                 going backwards is warned about and not waited\n"
               "  --ecu          no bus: feed the SENSOR and ECU_CONFIG frames to the firmware\n"
               "                 in-process, with the log's timestamps, and compare every\n"
               "                 DAMPER_CMD it produces with the recorded one of the same SEQ;\n"
               "                 prints what was read, accepted and rejected by reason, and\n"
               "                 the comparison (not with --bus, --map or --fast)\n"
               "  --quiet        print only warnings, differences and errors (--ecu: and the\n"
               "                 counts and the summary)\n"
               "  With --ecu only:\n"
               "%s"
               "  Exit status: 0 ok / identical; 1 bus failure / differences / stdout not\n"
               "  written (\"stdout: why\"); 2 bad usage or\n"
               "  bad input (FILE:LINE: what), a log with nothing to replay, or, with --ecu,\n"
               "  one where nothing could be compared (no recorded DAMPER_CMD answered by the\n"
               "  firmware: an empty or foreign log is not a pass).\n",
               cabsusp::hil::kEcuBuildOptionsHelp);
}

bool parse_ids(const std::string& s, std::set<std::uint32_t>& ids) {
  std::size_t pos = 0;
  while (pos <= s.size()) {
    std::size_t comma = s.find(',', pos);
    if (comma == std::string::npos) {
      comma = s.size();
    }
    std::string tok = s.substr(pos, comma - pos);
    if (tok.rfind("0x", 0) == 0 || tok.rfind("0X", 0) == 0) {
      tok = tok.substr(2);
    }
    if (tok.empty() || tok.size() > 8 ||
        tok.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
      return false;
    }
    ids.insert(static_cast<std::uint32_t>(std::strtoul(tok.c_str(), nullptr, 16)));
    pos = comma + 1;
  }
  return true;
}

bool is_data11(const cs_can_frame_t& f, std::uint32_t id) {
  return f.id == id && (f.flags & (CS_CAN_FLAG_EFF | CS_CAN_FLAG_RTR | CS_CAN_FLAG_ERR)) == 0U;
}

// ---- Reading the log ------------------------------------------------------------------

// The log, read a line at a time; counts what it skips and warns about its timestamps
// (saying how the replay waits only when it is paced: --fast and --ecu wait for nothing).
class LogReader {
 public:
  LogReader(std::FILE* fp, const std::string& name, double max_gap_s, bool warn, bool paced)
      : name_(name), max_gap_us_(static_cast<std::int64_t>(max_gap_s * 1e6)), warn_(warn),
        paced_(paced) {
    cs_candump_reader_init(&reader_, fp, name_.c_str());
  }

  // The next classic frame: CS_CANDUMP_OK, CS_CANDUMP_END at the end, CS_CANDUMP_E_LINE
  // for a malformed line (printed), another CS_CANDUMP_E_* on a read error (printed).
  // Skipped kinds are counted.
  cs_candump_status_t next(cs_candump_rec_t& r) {
    for (;;) {
      char err[512];
      const cs_candump_status_t got = cs_candump_read(&reader_, &r, err, sizeof err);
      if (got == CS_CANDUMP_E_LINE) {
        std::fprintf(stderr, "%s\n", err);
        return got;
      }
      if (got == CS_CANDUMP_END) return got;
      if (got != CS_CANDUMP_OK) {
        std::fprintf(stderr, "%s: read error: %s\n", name_.c_str(), std::strerror(errno));
        return got;
      }
      ++lines_with_frames_;
      timing(r);
      pending_us_ += wait_us_;  // a skipped frame's gap still belongs to the schedule
      if (r.kind != CS_CANDUMP_CC) {
        ++skipped_[r.kind];
        continue;
      }
      wait_us_ = pending_us_;
      pending_us_ = 0;
      return CS_CANDUMP_OK;
    }
  }

  unsigned long line() const { return reader_.line; }
  unsigned long frames() const { return lines_with_frames_; }
  // The wait before the frame just read: the gaps since the previous frame returned (each
  // 0 if time went backwards, at most --max-gap).
  std::int64_t wait_us() const { return wait_us_; }
  std::int64_t first_us() const { return first_us_; }
  std::int64_t last_us() const { return last_us_; }
  std::string skipped_text() const {
    std::string s;
    for (const auto& [kind, n] : skipped_) {
      s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + cs_candump_kind_name(kind);
    }
    return s;
  }
  unsigned long skipped() const {
    unsigned long n = 0;
    for (const auto& kv : skipped_) n += kv.second;
    return n;
  }
  void print_warning_totals() const {
    if (warn_ && backwards_ > kMaxWarnings) {
      std::fprintf(stderr, "%s: time goes backwards %lu times in all\n", name_.c_str(), backwards_);
    }
    if (warn_ && long_gaps_ > kMaxWarnings) {
      std::fprintf(stderr, "%s: %lu gaps longer than --max-gap in all\n", name_.c_str(), long_gaps_);
    }
  }

 private:
  void timing(const cs_candump_rec_t& r) {
    const std::int64_t t = cs_candump_time_us(&r);
    wait_us_ = 0;
    if (!have_time_) {
      first_us_ = t;
      have_time_ = true;
    } else if (t < last_us_) {
      if (warn_ && ++backwards_ <= kMaxWarnings) {
        std::fprintf(stderr, "%s:%lu: warning: time goes backwards by %.6f s%s\n", name_.c_str(),
                     reader_.line, static_cast<double>(last_us_ - t) * 1e-6,
                     paced_ ? " (not waited)" : "");
      }
    } else {
      wait_us_ = t - last_us_;
      if (wait_us_ > max_gap_us_) {
        if (warn_ && ++long_gaps_ <= kMaxWarnings) {
          std::fprintf(stderr, "%s:%lu: warning: a gap of %.6f s after the previous frame, more "
                       "than --max-gap %.6g s%s\n", name_.c_str(), reader_.line,
                       static_cast<double>(wait_us_) * 1e-6, static_cast<double>(max_gap_us_) * 1e-6,
                       paced_ ? " (waited as that)" : "");
        }
        wait_us_ = max_gap_us_;
      }
    }
    last_us_ = t;
  }

  std::string name_;
  cs_candump_reader_t reader_;
  std::int64_t max_gap_us_;
  bool warn_, paced_;
  bool have_time_ = false;
  std::int64_t first_us_ = 0, last_us_ = 0, wait_us_ = 0, pending_us_ = 0;
  unsigned long lines_with_frames_ = 0, backwards_ = 0, long_gaps_ = 0;
  std::map<std::uint8_t, unsigned long> skipped_;
};

// ---- --ecu ----------------------------------------------------------------------------

// A DAMPER_CMD decoded on its own (a fresh receiver: no sequence history); false with the
// receiver's reason when the frame is not a valid DAMPER_CMD.
bool decode_cmd(const cs_can_frame_t& f, cs_damper_cmd_t& out, const char*& why) {
  cs_rx_t rx;
  cs_rx_init(&rx, CS_RX_SUB_ALL);
  cs_rx_msg_t m;
  const cs_rx_verdict_t v = cs_rx_frame(&rx, &f, &m);
  if ((v != CS_RX_OK && v != CS_RX_OK_GAP) || m.msg != CS_MSG_DAMPER_CMD) {
    why = cs_rx_verdict_name(v);
    return false;
  }
  out = m.u.damper_cmd;
  return true;
}

std::string cmd_text(const cs_damper_cmd_t& c) {
  char b[128];
  std::snprintf(b, sizeof b, "L %u mA R %u mA mode %u endstop %d/%d failsafe %d/%d",
                c.current_ma[0], c.current_ma[1], c.mode, c.endstop[0] ? 1 : 0,
                c.endstop[1] ? 1 : 0, c.failsafe[0] ? 1 : 0, c.failsafe[1] ? 1 : 0);
  return b;
}

bool same_cmd(const cs_damper_cmd_t& a, const cs_damper_cmd_t& b) {
  return a.current_ma[0] == b.current_ma[0] && a.current_ma[1] == b.current_ma[1] &&
         a.seq == b.seq && a.mode == b.mode && a.endstop[0] == b.endstop[0] &&
         a.endstop[1] == b.endstop[1] && a.failsafe[0] == b.failsafe[0] &&
         a.failsafe[1] == b.failsafe[1];
}

const char* status_name(int s) {
  static const char* const names[] = {"CS_OK",     "CS_E_NULL",    "CS_E_MODE", "CS_E_BSKY",
                                      "CS_E_VO",   "CS_E_CURRENT", "CS_E_KF",   "CS_E_SIDE"};
  return s >= 0 && s < static_cast<int>(sizeof names / sizeof names[0]) ? names[s] : "?";
}

struct Cmd {
  cs_damper_cmd_t c;
  unsigned long line;  // recorded: the log line; produced: the line of the frame fed last
};

// Produced and recorded commands matched in order as they come: a produced command takes
// the first unmatched recorded one of its SEQ within the next kWindow recorded; recorded
// ones skipped over are "not produced", a produced one without a match "not recorded".
// Both queues stay within the window, so memory does not grow with the log.
class Matcher {
 public:
  void recorded(const Cmd& c) {
    rec_.push_back(c);
    match(false);
  }
  void produced(const Cmd& c) {
    prod_.push_back(c);
    match(false);
  }
  // LAST_LINE: the log's last frame. A command produced for it would be answered after
  // the log ends (a log cut there): not recorded, and no difference.
  void finish(unsigned long last_line) {
    last_line_ = last_line;
    match(true);
  }
  unsigned long compared = 0, differ = 0, missing = 0, extra = 0, after_end = 0;
  // Differences in the current or endstop flags alone, in a mode that uses K_F: the only
  // ones other build settings (--kf, --endstop-zone-mm, --schedule-scale) can make.
  unsigned long by_build = 0;

 private:
  void not_produced(const Cmd& r) {
    ++missing;
    std::printf("SEQ %u: recorded (line %lu: %s), not produced\n", r.c.seq, r.line, cmd_text(r.c).c_str());
  }
  void match(bool final) {
    for (;;) {
      if (prod_.empty()) {
        while (rec_.size() > (final ? 0 : kWindow)) {
          not_produced(rec_.front());
          rec_.pop_front();
        }
        return;
      }
      const Cmd& p = prod_.front();
      std::size_t k = 0;
      while (k < rec_.size() && k < kWindow && rec_[k].c.seq != p.c.seq) ++k;
      if (k < rec_.size() && k < kWindow) {
        for (std::size_t j = 0; j < k; ++j) not_produced(rec_[j]);
        ++compared;
        if (!same_cmd(rec_[k].c, p.c)) {
          ++differ;
          const cs_damper_cmd_t& a = rec_[k].c;
          if (a.mode == p.c.mode && a.mode >= CS_MODE_SA && a.failsafe[0] == p.c.failsafe[0] &&
              a.failsafe[1] == p.c.failsafe[1]) {
            ++by_build;
          }
          std::printf("SEQ %u: recorded %s (line %lu), produced %s\n", p.c.seq,
                      cmd_text(rec_[k].c).c_str(), rec_[k].line, cmd_text(p.c).c_str());
        }
        rec_.erase(rec_.begin(), rec_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
        prod_.pop_front();
      } else if (final && p.line >= last_line_) {
        ++after_end;
        std::printf("SEQ %u: produced %s (after line %lu), not recorded (after the log's end)\n",
                    p.c.seq, cmd_text(p.c).c_str(), p.line);
        prod_.pop_front();
      } else if (final || rec_.size() >= kWindow || prod_.size() > kWindow) {
        ++extra;
        std::printf("SEQ %u: produced %s (after line %lu), not recorded\n", p.c.seq,
                    cmd_text(p.c).c_str(), p.line);
        prod_.pop_front();
      } else {
        return;  // its recorded command may still come
      }
    }
  }
  std::deque<Cmd> rec_, prod_;
  unsigned long last_line_ = 0;
};

void print_counts(const char* name, const cs_rx_counts_t& c) {
  std::printf("  %-11s accepted %u (gaps %u, lost %u, %u beyond the SEQ by time); rejected: dlc %u "
              "crc %u range %u repeat %u late %u\n",
              name, c.accepted, c.gaps, c.lost, c.time_gaps, c.bad_dlc, c.bad_crc, c.out_of_range,
              c.repeated, c.late);
}

// The counts and the summary are printed whatever --quiet says.
int run_ecu(LogReader& log, const std::string& name, const std::set<std::uint32_t>* only,
            const cabsusp::hil::EcuBuild& build) {
  InprocBus bus;
  std::unique_ptr<Transport> ecu_end = bus.endpoint();
  std::unique_ptr<Transport> out = bus.endpoint();
  EcuNode node(*ecu_end);
  node.apply_build(build);  // in range: checked by parse_ecu_build_option
  Matcher match;
  unsigned long fed = 0, recorded = 0, unreadable = 0, filtered = 0;
  std::map<std::string, unsigned long> not_fed;  // by what they are
  std::uint64_t refused_before = 0;
  // What the log says about how it was made. A lockstep ECU (and this replay) makes its
  // control step on every fifth sample, so each recorded DAMPER_CMD answers the SEQ 5 after
  // the one before; a real-time ECU ticks on its own clock and answers whichever sample
  // had arrived when its step fell. And a DAMPER_CMD byte for byte the one before it: a
  // duplicated frame.
  std::optional<cs_can_frame_t> last_cmd;
  unsigned long off_cadence = 0, duplicated = 0, last_line = 0;
  cs_candump_rec_t r;
  cs_candump_status_t got;
  while ((got = log.next(r)) == CS_CANDUMP_OK) {
    const cs_can_frame_t& f = r.frame;
    last_line = log.line();
    if (only != nullptr && only->count(f.id) == 0U) {
      ++filtered;
      continue;
    }
    if (is_data11(f, CS_CAN_ID_SENSOR_A) || is_data11(f, CS_CAN_ID_SENSOR_B) ||
        is_data11(f, CS_CAN_ID_ECU_CONFIG)) {
      node.deliver(f, cs_candump_time_us(&r));
      ++fed;
      while (std::optional<cs_can_frame_t> o = out->receive(std::chrono::nanoseconds::zero())) {
        cs_damper_cmd_t c;
        const char* why = nullptr;
        if (is_data11(*o, CS_CAN_ID_DAMPER_CMD) && decode_cmd(*o, c, why)) {
          match.produced(Cmd{c, log.line()});
        }
      }
      const cabsusp::hil::EcuNodeStats& s = node.stats();
      if (s.configs_refused != refused_before) {
        refused_before = s.configs_refused;
        std::printf("line %lu: ECU_CONFIG (REQ_ID %u) refused by the firmware: RESULT %d %s\n",
                    log.line(), s.last_config_req_id, s.last_config_result,
                    status_name(s.last_config_result));
      }
    } else if (is_data11(f, CS_CAN_ID_DAMPER_CMD)) {
      cs_damper_cmd_t c;
      const char* why = nullptr;
      if (decode_cmd(f, c, why)) {
        ++recorded;
        if (last_cmd && std::memcmp(last_cmd->data, f.data, f.len) == 0) {
          ++duplicated;
        } else if (last_cmd && c.seq != static_cast<std::uint8_t>(last_cmd->data[4] + 5U)) {  // SEQ
          ++off_cadence;
        }
        last_cmd = f;
        match.recorded(Cmd{c, log.line()});
      } else {
        ++unreadable;
        std::printf("line %lu: recorded DAMPER_CMD not readable (%s), not compared\n", log.line(), why);
      }
    } else {
      cs_msg_t m;
      const char* what = (f.flags & CS_CAN_FLAG_ERR) != 0U   ? "error frames"
                         : (f.flags & CS_CAN_FLAG_RTR) != 0U ? "remote frames"
                         : (f.flags & CS_CAN_FLAG_EFF) != 0U ? "29-bit frames"
                         : cs_msg_of_id(f.id, &m)              ? cs_msg_name(m)
                                                               : "other 11-bit IDs";
      ++not_fed[what];
    }
  }
  if (got != CS_CANDUMP_END) return 2;
  match.finish(last_line);
  log.print_warning_totals();
  const cabsusp::hil::EcuNodeStats& s = node.stats();
  std::printf("cabsusp-replay: --ecu: %s: %lu lines, %lu frames read", name.c_str(), log.line(), log.frames());
  if (log.skipped() != 0) std::printf(", skipped (not classic CAN): %s", log.skipped_text().c_str());
  if (filtered != 0) std::printf(", %lu not in --only", filtered);
  std::printf("\n  fed to the firmware: %lu frames (SENSOR_A, SENSOR_B, ECU_CONFIG)\n", fed);
  print_counts("SENSOR_A", s.rx.counts[CS_MSG_SENSOR_A]);
  print_counts("SENSOR_B", s.rx.counts[CS_MSG_SENSOR_B]);
  print_counts("ECU_CONFIG", s.rx.counts[CS_MSG_ECU_CONFIG]);
  std::printf("  ECU_CONFIG: %llu applied, %llu refused; samples ticked %llu (incomplete %llu, "
              "missing %llu, late halves %llu, time gaps %llu)\n",
              static_cast<unsigned long long>(s.configs_applied),
              static_cast<unsigned long long>(s.configs_refused),
              static_cast<unsigned long long>(s.samples),
              static_cast<unsigned long long>(s.incomplete_samples),
              static_cast<unsigned long long>(s.missing_ticks),
              static_cast<unsigned long long>(s.late_halves),
              static_cast<unsigned long long>(s.time_gaps));
  std::string nf;
  for (const auto& [what, n] : not_fed) nf += (nf.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  std::printf("  not fed: %lu recorded DAMPER_CMD%s%s\n", recorded + unreadable, nf.empty() ? "" : ", ",
              nf.c_str());
  const bool same = match.differ == 0 && match.missing == 0 && match.extra == 0;
  const char* verdict = match.compared == 0 ? "NOTHING COMPARED" : same ? "identical" : "DIFFERENT";
  std::printf("cabsusp-replay: --ecu: %lu frames fed, %llu samples, %llu DAMPER_CMD "
              "produced, %lu recorded (%lu unreadable): %lu compared, %lu differ, "
              "%lu not produced, %lu not recorded (%lu after the log's end): %s\n",
              fed, static_cast<unsigned long long>(s.samples),
              static_cast<unsigned long long>(s.control_steps), recorded + unreadable, unreadable,
              match.compared, match.differ, match.missing, match.extra + match.after_end,
              match.after_end, verdict);
  const std::string lost = cabsusp::plant::stdout_error();
  if (!lost.empty()) {
    std::fprintf(stderr, "cabsusp-replay: --ecu: stdout: %s (the report is lost)\n", lost.c_str());
    return 1;
  }
  if (match.compared == 0) {
    std::fprintf(stderr,
                 "cabsusp-replay: --ecu: %s: nothing compared (%s): not a log of the cabsusp contract "
                 "the firmware can check\n",
                 name.c_str(),
                 recorded == 0 ? "no recorded DAMPER_CMD"
                 : s.samples == 0 ? "no SENSOR sample accepted"
                                  : "no recorded DAMPER_CMD answers a sample the firmware ticked");
    return 2;
  }
  // The causes the log shows, each said where it applies. bus.log records nothing of the
  // build (cabsusp-hil run's summary does): it is suspected only for the differences it
  // can make, and not in a real-time log, where the timing explains them.
  if (!same && off_cadence != 0) {
    std::fprintf(stderr,
                 "cabsusp-replay: --ecu: %s: %lu of the %lu recorded DAMPER_CMDs do not answer "
                 "the fifth sample after the one before, as a lockstep ECU's do (or frames were "
                 "lost): a real-time log (cabsusp-hil run --realtime, a live bus) is not "
                 "expected to replay identically. There the "
                 "ECU ticked on its own 1 kHz clock: its control steps took whichever sample "
                 "had arrived (not every fifth), and a tick without a new whole sample (before "
                 "the first, or a deadline missed on a busy host) made its inputs stale and its "
                 "current the fail-safe one; the log has the frames, not those ticks, and the "
                 "replay ticks once per sample\n",
                 name.c_str(), off_cadence, recorded);
  }
  if (!same && duplicated != 0) {
    std::fprintf(stderr,
                 "cabsusp-replay: --ecu: %s: %lu recorded DAMPER_CMDs are byte for byte the one "
                 "before: the log holds duplicated frames (the firmware rejects a repeated "
                 "sample, so a copy is not produced)\n",
                 name.c_str(), duplicated);
  }
  if (match.by_build != 0 && off_cadence == 0) {
    const std::string b = cabsusp::hil::ecu_build_options(build);
    std::fprintf(stderr,
                 "cabsusp-replay: --ecu: %s: the firmware here was built with %s; a log of a run "
                 "with other build settings differs by them (cabsusp-hil run's summary line "
                 "names its ecu_build=...: give the same --kf, --endstop-zone-mm, "
                 "--schedule-scale)\n",
                 name.c_str(), b.empty() ? "the defaults" : b.c_str());
  }
  return same ? 0 : 1;
}

// ---- replay to a bus ------------------------------------------------------------------

struct ReplayOptions {
  std::string bus_name;
  std::map<std::string, std::string> map;
  const std::set<std::uint32_t>* only = nullptr;
  bool fast = false;
  bool quiet = false;
};

// Microseconds as seconds with 6 decimals, exactly (a double would round 9.2e12 s).
std::string seconds_text(std::int64_t us) {
  const bool neg = us < 0;
  const std::uint64_t a = neg ? 0U - static_cast<std::uint64_t>(us) : static_cast<std::uint64_t>(us);
  char b[48];
  std::snprintf(b, sizeof b, "%s%" PRIu64 ".%06" PRIu64, neg ? "-" : "", a / 1000000U, a % 1000000U);
  return b;
}

std::string bus_of(const ReplayOptions& o, const std::string& logged) {
  if (!o.bus_name.empty()) return o.bus_name;
  auto it = o.map.find(logged);
  return it == o.map.end() ? logged : it->second;
}

int run_replay(std::FILE* fp, const std::string& name, double max_gap_s, const ReplayOptions& o) {
  // Pass 1: every line checked, the interfaces collected, nothing sent.
  std::set<std::string> names;
  unsigned long n_frames = 0, filtered = 0;
  std::int64_t paced_us = 0;
  LogReader check(fp, name, max_gap_s, true, !o.fast);
  cs_candump_rec_t r;
  cs_candump_status_t got;
  while ((got = check.next(r)) == CS_CANDUMP_OK) {
    paced_us += check.wait_us();
    if (o.only != nullptr && o.only->count(r.frame.id) == 0U) {
      ++filtered;
      continue;
    }
    names.insert(bus_of(o, r.ifname));
    ++n_frames;
  }
  if (got != CS_CANDUMP_END) return 2;
  check.print_warning_totals();
  if (n_frames == 0) {
    std::fprintf(stderr, "cabsusp-replay: %s: nothing to replay (%lu lines, %lu frames: %lu skipped%s%s%s)\n",
                 name.c_str(), check.line(), check.frames(), check.skipped(),
                 check.skipped() ? " (" : "", check.skipped_text().c_str(), check.skipped() ? ")" : "");
    if (filtered != 0) std::fprintf(stderr, "cabsusp-replay: %lu frames not in --only\n", filtered);
    return 2;
  }
  std::map<std::string, std::unique_ptr<Transport>> buses;
  std::unique_ptr<InprocBus> inproc;
  try {
    // Every bus opened first, so a missing interface fails before anything is sent.
    for (const std::string& b : names) {
      if (b == "inproc") {
        if (!inproc) inproc = std::make_unique<InprocBus>();
        buses[b] = inproc->endpoint();
      } else {
        buses[b] = cabsusp::hil::open_socketcan(b);
      }
    }
    // Pass 2: send.
    if (std::fseek(fp, 0, SEEK_SET) != 0) {
      std::fprintf(stderr, "%s: cannot read it again: %s\n", name.c_str(), std::strerror(errno));
      return 2;
    }
    LogReader send(fp, name, max_gap_s, false, !o.fast);
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    std::int64_t at_us = 0;  // the schedule: the sum of the (clamped) gaps
    unsigned long sent = 0;
    while ((got = send.next(r)) == CS_CANDUMP_OK) {
      at_us += send.wait_us();
      if (o.only != nullptr && o.only->count(r.frame.id) == 0U) continue;
      if (!o.fast && at_us > 0) {
        struct timespec at = t0;
        at.tv_sec += static_cast<time_t>(at_us / 1000000);
        at.tv_nsec += static_cast<long>(at_us % 1000000) * 1000L;
        if (at.tv_nsec >= 1000000000L) {
          at.tv_nsec -= 1000000000L;
          ++at.tv_sec;
        }
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
        }
      }
      buses.at(bus_of(o, r.ifname))->send(r.frame);
      ++sent;
    }
    // Not the end: the file changed under us.
    if (got != CS_CANDUMP_END) return got == CS_CANDUMP_E_LINE ? 2 : 1;
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (!o.quiet) {
      const double wall = static_cast<double>(t1.tv_sec - t0.tv_sec) +
                          static_cast<double>(t1.tv_nsec - t0.tv_nsec) * 1e-9;
      std::printf("cabsusp-replay: %lu frames replayed in %.6f s (log span %s s, %s", sent, wall,
                  seconds_text(check.last_us() - check.first_us()).c_str(), o.fast ? "fast" : "paced");
      if (!o.fast) std::printf(" over %s s", seconds_text(paced_us).c_str());
      std::printf(")");
      if (check.skipped() != 0) std::printf("; skipped (not classic CAN): %s", check.skipped_text().c_str());
      if (filtered != 0) std::printf("; %lu not in --only", filtered);
      std::printf("\n");
      const std::string lost = cabsusp::plant::stdout_error();
      if (!lost.empty()) {
        std::fprintf(stderr, "cabsusp-replay: stdout: %s (the summary is lost; the frames were sent)\n",
                     lost.c_str());
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cabsusp-replay: %s\n", e.what());
    return 1;
  }
  return 0;
}

int bad_usage(const std::string& what) {
  std::fprintf(stderr, "cabsusp-replay: %s\n", what.c_str());
  usage(stderr);
  return 2;
}

bool good_ifname(const std::string& n) {
  return !n.empty() && n.size() < CS_CANDUMP_IFNAME_MAX && n.find_first_of(" \t\n/") == std::string::npos;
}

}  // namespace

int main(int argc, char** argv) {
  std::string log;
  ReplayOptions o;
  std::set<std::uint32_t> only;
  bool ecu = false, have_only = false;
  cabsusp::hil::EcuBuild build;
  double max_gap_s = kDefaultMaxGap_s;
  std::set<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    }
    const bool build_option = cabsusp::hil::is_ecu_build_option(a);
    const bool takes_value =
        a == "--log" || a == "--bus" || a == "--map" || a == "--only" || a == "--max-gap" || build_option;
    const bool flag = a == "--fast" || a == "--ecu" || a == "--quiet";
    if (!takes_value && !flag) return bad_usage("bad argument '" + a + "'");
    if (a != "--map" && !seen.insert(a).second) return bad_usage("option " + a + " given twice");
    if (takes_value && i + 1 >= argc) return bad_usage("option " + a + " needs a value");
    const std::string v = takes_value ? argv[++i] : "";
    if (a == "--log") {
      if (v.empty()) return bad_usage("--log: empty file name");
      log = v;
    } else if (a == "--bus") {
      if (!good_ifname(v)) {
        return bad_usage("--bus: bad interface name '" + v + "' (1.." +
                         std::to_string(CS_CANDUMP_IFNAME_MAX - 1) + " characters, no blanks)");
      }
      o.bus_name = v;
    } else if (a == "--map") {
      const std::size_t eq = v.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == v.size()) {
        return bad_usage("--map needs FROM=TO, got '" + v + "'");
      }
      const std::string from = v.substr(0, eq), to = v.substr(eq + 1);
      if (!good_ifname(from) || !good_ifname(to)) return bad_usage("--map " + v + ": bad interface name");
      if (!o.map.emplace(from, to).second) return bad_usage("--map: " + from + " mapped twice");
    } else if (a == "--only") {
      if (!parse_ids(v, only)) return bad_usage("--only needs hex IDs, e.g. 110,111");
      have_only = true;
    } else if (a == "--max-gap") {
      if (!cabsusp::hil::plain_decimal(v, max_gap_s) || !(max_gap_s > 0.0) || max_gap_s > 86400.0) {
        return bad_usage("--max-gap: a number of seconds in (0, 86400], got '" + v + "'");
      }
    } else if (build_option) {
      try {
        cabsusp::hil::parse_ecu_build_option(a, v, build);
      } catch (const std::invalid_argument& e) {
        return bad_usage(e.what());
      }
    } else if (a == "--fast") {
      o.fast = true;
    } else if (a == "--ecu") {
      ecu = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    }
  }
  if (log.empty()) return bad_usage("--log FILE is required");
  if (ecu && (!o.bus_name.empty() || !o.map.empty() || o.fast)) {
    return bad_usage("--ecu feeds the firmware in-process: no --bus, --map or --fast");
  }
  if (!ecu && (build.kf_n_per_a || build.endstop_zone_um || build.sched_scale_q16)) {
    return bad_usage("--kf, --endstop-zone-mm and --schedule-scale are the firmware's build: only "
                     "with --ecu (a replay into a bus runs no firmware)");
  }
  if (!o.bus_name.empty() && !o.map.empty()) {
    return bad_usage("--map has no effect with --bus (every frame goes to --bus)");
  }
  o.only = have_only ? &only : nullptr;

  struct stat st;
  if (::stat(log.c_str(), &st) != 0) {
    std::fprintf(stderr, "%s: %s\n", log.c_str(), std::strerror(errno));
    return 2;
  }
  if (S_ISDIR(st.st_mode)) {
    std::fprintf(stderr, "%s: is a directory, not a candump log\n", log.c_str());
    return 2;
  }
  if (!ecu && !S_ISREG(st.st_mode) && !S_ISCHR(st.st_mode)) {
    std::fprintf(stderr, "%s: not a regular file: a replay reads its log twice (checked, then sent); "
                 "save it to a file first (--ecu reads once)\n", log.c_str());
    return 2;
  }
  std::FILE* fp = std::fopen(log.c_str(), "r");
  if (fp == nullptr) {
    std::fprintf(stderr, "%s: %s\n", log.c_str(), std::strerror(errno));
    return 2;
  }
  int status;
  if (ecu) {
    LogReader reader(fp, log, max_gap_s, true, false);
    status = run_ecu(reader, log, o.only, build);
  } else {
    status = run_replay(fp, log, max_gap_s, o);
  }
  std::fclose(fp);
  return status;
}
