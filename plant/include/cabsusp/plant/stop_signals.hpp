// SPDX-License-Identifier: Apache-2.0
// stop_signals.hpp — the signals that stop a run cleanly, the same in every program that
// writes files (cabsusp-plant, cabsusp-hil, cabsusp-ecu), and the check of their stdout.
//
// Every catchable signal whose default action would end the process: HUP, INT, QUIT, TERM,
// PIPE, ALRM, USR1, USR2, VTALRM, PROF, XCPU, XFSZ, IO, PWR, STKFLT and the real-time
// signals. On any of them a program stops at the next sample, writes out what it has
// (whole lines, its files at the same simulated time) and says which signal it was. PIPE
// is among them, so a write to a closed pipe returns EPIPE (reported) instead of killing
// the program in the middle of a line. The faults (SEGV, BUS, FPE, ILL, TRAP, ABRT, SYS)
// are not: the program is broken then, not asked to stop.
#ifndef CABSUSP_PLANT_STOP_SIGNALS_HPP
#define CABSUSP_PLANT_STOP_SIGNALS_HPP

#include <signal.h>

#include <string>

namespace cabsusp::plant {

// The set of stop signals.
sigset_t stop_signal_set();
// Install handler for every stop signal (sigaction, no SA_RESTART: a blocking wait returns
// on the signal, so a loop sees its stop flag).
void install_stop_handler(void (*handler)(int));
// "SIGHUP (Hangup)" for a signal number; "" for 0.
std::string signal_text(int sig);
// Flush stdout, where a program prints its product (a table, a summary): "" if all of it
// went out, else why not (strerror: "No space left on device", "Broken pipe", "Bad file
// descriptor"), for the one-line message naming stdout before the program exits 1.
std::string stdout_error();

}  // namespace cabsusp::plant

#endif
