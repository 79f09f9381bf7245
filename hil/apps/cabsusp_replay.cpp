// cabsusp-replay — replay a candump log into a bus, or through the firmware (--ecu).
//
//   cabsusp-replay --log FILE [--bus IFACE|inproc] [--map FROM=TO]... [--fast]
//                  [--only ID,...] [--ecu] [--quiet]
//
// Replay: every frame goes to the interface named on its line (renamed by --map), or to
// --bus when given, at its original time relative to the first frame (absolute-time
// pacing: clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to start + (t_i - t_0), so
// delays never accumulate), or back to back with --fast. --only keeps the listed IDs
// (hex, with or without 0x). '--bus inproc' sends into an in-process bus with no
// listener: a dry run that checks and paces the log.
// --ecu: no bus. The SENSOR_A/B and ECU_CONFIG frames of the log are fed, in log order,
// to the firmware (EcuNode, lockstep, over an in-process bus), and every DAMPER_CMD it
// produces is compared with the recorded DAMPER_CMD of the same SEQ (matched in order:
// SEQ is 8-bit and wraps). Each difference is printed (SEQ, recorded vs produced
// currents, mode and flags), then a summary.
// The whole log is read (and checked) before anything is sent.
// Exit status: 0 replayed / identical, 1 bus failure / DAMPER_CMDs differ, 2 bad usage,
// unreadable file or a malformed line ("FILE:LINE: what" on stderr).
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cabsusp/hil/ecu_node.hpp"
#include "cabsusp/hil/transport.hpp"
#include "cs_candump.h"

namespace {

using cabsusp::hil::EcuNode;
using cabsusp::hil::InprocBus;
using cabsusp::hil::Transport;

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: cabsusp-replay --log FILE [--bus IFACE|inproc] [--map FROM=TO]...\n"
               "                      [--fast] [--only ID,...] [--ecu] [--quiet]\n"
               "  Replay a candump log (candump -l / -L format) into a CAN bus with the\n"
               "  original inter-frame timing (absolute-time pacing), or as fast as possible.\n"
               "  --log FILE     the log\n"
               "  --bus IFACE    send every frame there (default: the interface on each line);\n"
               "                 'inproc': an in-process bus with no listener (dry run)\n"
               "  --map FROM=TO  send frames logged on FROM to TO (repeatable)\n"
               "  --fast         no pacing: back to back\n"
               "  --only IDS     only these IDs, hex, comma-separated (e.g. 110,111)\n"
               "  --ecu          no bus: feed the SENSOR and ECU_CONFIG frames to the firmware\n"
               "                 in-process and compare every DAMPER_CMD it produces with the\n"
               "                 recorded one of the same SEQ\n"
               "  --quiet        print only differences and errors\n"
               "  Exit status: 0 ok / identical, 1 bus failure / differences, 2 bad usage or\n"
               "  bad input (FILE:LINE: what).\n");
}

struct Rec {
  cs_candump_rec_t r;
  unsigned long line;
};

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

std::int64_t rec_us(const cs_candump_rec_t& r) {
  return static_cast<std::int64_t>(r.sec) * 1000000 + r.usec;
}

bool is_data11(const cs_can_frame_t& f, std::uint32_t id) {
  return f.id == id && (f.flags & (CS_CAN_FLAG_EFF | CS_CAN_FLAG_RTR | CS_CAN_FLAG_ERR)) == 0U;
}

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

struct Cmd {
  cs_damper_cmd_t c;
  unsigned long line;  // recorded: the log line; produced: the line of the frame fed last
};

int run_ecu(const std::vector<Rec>& recs, bool quiet) {
  InprocBus bus;
  std::unique_ptr<Transport> ecu_end = bus.endpoint();
  std::unique_ptr<Transport> feed = bus.endpoint();
  EcuNode node(*ecu_end);
  std::vector<Cmd> recorded;
  std::vector<Cmd> produced;
  unsigned long fed = 0;
  unsigned long unreadable = 0;
  for (const Rec& rec : recs) {
    const cs_can_frame_t& f = rec.r.frame;
    if (is_data11(f, CS_CAN_ID_SENSOR_A) || is_data11(f, CS_CAN_ID_SENSOR_B) ||
        is_data11(f, CS_CAN_ID_ECU_CONFIG)) {
      feed->send(f);
      ++fed;
      while (node.poll(std::chrono::nanoseconds::zero())) {
      }
      while (std::optional<cs_can_frame_t> out = feed->receive(std::chrono::nanoseconds::zero())) {
        cs_damper_cmd_t c;
        const char* why = nullptr;
        if (is_data11(*out, CS_CAN_ID_DAMPER_CMD) && decode_cmd(*out, c, why)) {
          produced.push_back(Cmd{c, rec.line});
        }
      }
    } else if (is_data11(f, CS_CAN_ID_DAMPER_CMD)) {
      cs_damper_cmd_t c;
      const char* why = nullptr;
      if (decode_cmd(f, c, why)) {
        recorded.push_back(Cmd{c, rec.line});
      } else {
        ++unreadable;
        std::printf("line %lu: recorded DAMPER_CMD not readable (%s), not compared\n",
                    rec.line, why);
      }
    }
  }
  // Match in order by SEQ: for each produced command, the first unmatched recorded one
  // with its SEQ within the next 64 recorded; recorded ones skipped over are missing.
  constexpr std::size_t kWindow = 64;
  std::size_t i = 0;
  unsigned long compared = 0, differ = 0, missing = 0, extra = 0;
  for (const Cmd& p : produced) {
    std::size_t k = i;
    while (k < recorded.size() && k < i + kWindow && recorded[k].c.seq != p.c.seq) {
      ++k;
    }
    if (k < recorded.size() && k < i + kWindow) {
      for (std::size_t j = i; j < k; ++j) {
        ++missing;
        std::printf("SEQ %u: recorded (line %lu: %s), not produced\n", recorded[j].c.seq,
                    recorded[j].line, cmd_text(recorded[j].c).c_str());
      }
      ++compared;
      if (!same_cmd(recorded[k].c, p.c)) {
        ++differ;
        std::printf("SEQ %u: recorded %s (line %lu), produced %s\n", p.c.seq,
                    cmd_text(recorded[k].c).c_str(), recorded[k].line,
                    cmd_text(p.c).c_str());
      }
      i = k + 1;
    } else {
      ++extra;
      std::printf("SEQ %u: produced %s (after line %lu), not recorded\n", p.c.seq,
                  cmd_text(p.c).c_str(), p.line);
    }
  }
  for (std::size_t j = i; j < recorded.size(); ++j) {
    ++missing;
    std::printf("SEQ %u: recorded (line %lu: %s), not produced\n", recorded[j].c.seq,
                recorded[j].line, cmd_text(recorded[j].c).c_str());
  }
  const bool same = differ == 0 && missing == 0 && extra == 0;
  if (!quiet || !same) {
    const cabsusp::hil::EcuNodeStats& s = node.stats();
    std::printf("cabsusp-replay: --ecu: %lu frames fed, %llu samples, %zu DAMPER_CMD "
                "produced, %zu recorded (%lu unreadable): %lu compared, %lu differ, "
                "%lu not produced, %lu not recorded: %s\n",
                fed, static_cast<unsigned long long>(s.samples), produced.size(),
                recorded.size(), unreadable, compared, differ, missing, extra,
                same ? "identical" : "DIFFERENT");
  }
  return same ? 0 : 1;
}

int run_replay(const std::vector<Rec>& recs, const std::string& bus_name,
               const std::map<std::string, std::string>& map, bool fast, bool quiet) {
  std::map<std::string, std::unique_ptr<Transport>> buses;
  std::unique_ptr<InprocBus> inproc;
  auto bus_for = [&](const std::string& logged) -> Transport& {
    std::string name = bus_name;
    if (name.empty()) {
      auto it = map.find(logged);
      name = it == map.end() ? logged : it->second;
    }
    auto& slot = buses[name];
    if (!slot) {
      if (name == "inproc") {
        if (!inproc) {
          inproc = std::make_unique<InprocBus>();
        }
        slot = inproc->endpoint();
      } else {
        slot = cabsusp::hil::open_socketcan(name);
      }
    }
    return *slot;
  };
  try {
    // Open every bus first, so a missing interface fails before anything is sent.
    for (const Rec& rec : recs) {
      bus_for(rec.r.ifname);
    }
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const std::int64_t first_us = recs.empty() ? 0 : rec_us(recs.front().r);
    for (const Rec& rec : recs) {
      if (!fast) {
        std::int64_t off_us = rec_us(rec.r) - first_us;
        if (off_us > 0) {
          struct timespec at = t0;
          at.tv_sec += static_cast<time_t>(off_us / 1000000);
          at.tv_nsec += static_cast<long>(off_us % 1000000) * 1000L;
          if (at.tv_nsec >= 1000000000L) {
            at.tv_nsec -= 1000000000L;
            ++at.tv_sec;
          }
          while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
          }
        }
      }
      bus_for(rec.r.ifname).send(rec.r.frame);
    }
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (!quiet) {
      const double wall = static_cast<double>(t1.tv_sec - t0.tv_sec) +
                          static_cast<double>(t1.tv_nsec - t0.tv_nsec) * 1e-9;
      const double span =
          recs.empty() ? 0.0
                       : static_cast<double>(rec_us(recs.back().r) - first_us) * 1e-6;
      std::printf("cabsusp-replay: %zu frames replayed in %.6f s (log span %.6f s, %s)\n",
                  recs.size(), wall, span, fast ? "fast" : "paced");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cabsusp-replay: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string log, bus_name;
  std::map<std::string, std::string> map;
  std::set<std::uint32_t> only;
  bool fast = false, ecu = false, quiet = false, have_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_val = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else if (a == "--log" && has_val) {
      log = argv[++i];
    } else if (a == "--bus" && has_val) {
      bus_name = argv[++i];
    } else if (a == "--map" && has_val) {
      const std::string m = argv[++i];
      const std::size_t eq = m.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) {
        std::fprintf(stderr, "cabsusp-replay: --map needs FROM=TO, got '%s'\n", m.c_str());
        return 2;
      }
      map[m.substr(0, eq)] = m.substr(eq + 1);
    } else if (a == "--only" && has_val) {
      if (!parse_ids(argv[++i], only)) {
        std::fprintf(stderr, "cabsusp-replay: --only needs hex IDs, e.g. 110,111\n");
        return 2;
      }
      have_only = true;
    } else if (a == "--fast") {
      fast = true;
    } else if (a == "--ecu") {
      ecu = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else {
      std::fprintf(stderr, "cabsusp-replay: bad argument '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (log.empty()) {
    std::fprintf(stderr, "cabsusp-replay: --log FILE is required\n");
    usage(stderr);
    return 2;
  }
  if (ecu && !bus_name.empty()) {
    std::fprintf(stderr, "cabsusp-replay: --ecu feeds the firmware in-process: no --bus\n");
    return 2;
  }

  std::FILE* fp = std::fopen(log.c_str(), "r");
  if (fp == nullptr) {
    std::fprintf(stderr, "%s: %s\n", log.c_str(), std::strerror(errno));
    return 2;
  }
  std::vector<Rec> recs;
  cs_candump_reader_t reader;
  cs_candump_reader_init(&reader, fp, log.c_str());
  char err[256];
  int status = 0;
  for (;;) {
    cs_candump_rec_t r;
    const int got = cs_candump_read(&reader, &r, err, sizeof err);
    if (got == 1) {
      if (!have_only || only.count(r.frame.id) != 0U) {
        recs.push_back(Rec{r, reader.line});
      }
    } else if (got == 0) {
      break;
    } else if (got == -1) {
      std::fprintf(stderr, "%s\n", err);
      status = 2;
      break;
    } else {
      std::fprintf(stderr, "%s: read error\n", log.c_str());
      status = 2;
      break;
    }
  }
  std::fclose(fp);
  if (status != 0) {
    return status;
  }
  return ecu ? run_ecu(recs, quiet) : run_replay(recs, bus_name, map, fast, quiet);
}
