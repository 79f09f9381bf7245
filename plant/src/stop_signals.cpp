// SPDX-License-Identifier: Apache-2.0
// stop_signals.cpp — see stop_signals.hpp.
#include "cabsusp/plant/stop_signals.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace cabsusp::plant {

namespace {
constexpr int kStop[] = {SIGHUP,  SIGINT,  SIGQUIT, SIGTERM, SIGPIPE, SIGALRM, SIGUSR1, SIGUSR2,
                         SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ, SIGIO, SIGPWR, SIGSTKFLT};
}  // namespace

sigset_t stop_signal_set() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : kStop) sigaddset(&set, s);
  for (int s = SIGRTMIN; s <= SIGRTMAX; ++s) sigaddset(&set, s);
  return set;
}

void install_stop_handler(void (*handler)(int)) {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  const sigset_t set = stop_signal_set();
  for (int s = 1; s < NSIG; ++s) {
    if (sigismember(&set, s) == 1) sigaction(s, &sa, nullptr);
  }
}

std::string signal_text(int sig) {
  if (sig <= 0) return "";
  const char* abbrev = sigabbrev_np(sig);
  const char* desc = sigdescr_np(sig);
  std::string t = abbrev                                ? std::string("SIG") + abbrev
                  : sig >= SIGRTMIN && sig <= SIGRTMAX ? "SIGRTMIN+" + std::to_string(sig - SIGRTMIN)
                                                        : "signal " + std::to_string(sig);
  if (desc) t += std::string(" (") + desc + ")";
  return t;
}

std::string stdout_error() {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::ferror(stdout)) return "";
  // A write that failed earlier, with nothing left for fflush to retry, leaves no errno.
  return errno != 0 ? std::strerror(errno) : "write error";
}

}  // namespace cabsusp::plant
