# SPDX-License-Identifier: Apache-2.0
"""bench/run — the project's benchmarks as one Markdown document (`make bench`).

    tools/bench/run [--build DIR] [--m4 DIR] [--runs N] [--vm-runs N] [--matrix-runs N]
                    [--sweep-runs N] [--out FILE] [--skip-vm] [--skip-matrix]
                    [--only SECTION[,SECTION]] [--vm-cache DIR]

Sections, in this order (names for --only):
  machine  CPU, cores, memory, kernel, Debian, git HEAD, compilers, qemu, load average
  m4       Cortex-M4 instructions per step: ecu-cycles.elf under qemu -icount shift=0
  host     host instructions per step: tools/bench/ecu-instructions (callgrind)
  size     flash, RAM and stack of the Cortex-M4 image: tools/size-report
  plant    cabsusp-plant run alone, CVODE and erk, CSV and .npy traces: simulated s per
           wall s, solver statistics; erk's accuracy (tests/plant/test_integrator_accuracy.py)
  loop     cabsusp-hil run over the in-process bus, CVODE and erk, CSV and .npy: real-time
           factor, round trip
  vm       cabsusp-hil run over vcan0 through tools/vcanvm (qemu TCG VM, or native)
  matrix   tools/ride-report --matrix full: wall time and number of runs
  sweep    runs per second of a 200-run road-seed sweep (route for 2 s, stock and hsac,
           road seeds 1-100) on the run engine's LocalCluster and on a plain
           ProcessPoolExecutor (tools/bench/sweep-rate, in the venv)

Every figure names the command that produced it. Timed figures are the median of --runs
runs (default 5; --vm-runs, default 3, for the loop in the VM; --matrix-runs, default 3,
for the ride matrix; --sweep-runs, default 3, rounds of the sweep, each mode twice in the
order engine, pool, pool, engine) with their
min-max;
deterministic counts (instructions, sizes, CVODE statistics) are taken from one run and
checked against a second (both are shown when they differ). Figures are never pass/fail.
Progress goes to stderr; the document to stdout and to --out (rewritten after every
section, so an interrupted or failing run keeps what it measured).

Exit status: 0 every measurement ran (skipped ones included), 1 one or more failed (shown
as "failed: <reason>" in the document), 2 bad usage. Python 3 standard library
only (section sweep runs tools/bench/sweep-rate under build/venv).
"""
import argparse
import os
import shlex
import signal
import sys
import tempfile
import time

from .command import ROOT, Ctx, progress
from .document import document, write_out
from .markdown import Section, failed
from .sections import SECTION_TITLES, SECTIONS, measure_section
from .sections.machine import MachineSection


class Interrupted(Exception):
    """SIGINT or SIGTERM: write what was measured, then stop."""


def on_signal(signum, _frame):
    raise Interrupted(signal.Signals(signum).name)


def positive_int(option):
    def parse(text):
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if n < 1:
            raise argparse.ArgumentTypeError(f"{n} must be at least 1")
        return n
    parse.__name__ = option
    return parse


def section_list(text):
    names = [s.strip() for s in text.split(",") if s.strip()]
    bad = [s for s in names if s not in SECTIONS]
    if bad or not names:
        raise argparse.ArgumentTypeError(f"unknown section {', '.join(bad) or repr(text)} "
                                         f"(sections: {','.join(SECTIONS)})")
    return names


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="tools/bench/run", description=__doc__.split("\n\n")[0],
                                 epilog="\n\n".join(__doc__.split("\n\n")[2:]),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "host"),
                    help="host build tree (default build/host)")
    ap.add_argument("--m4", default=os.path.join(ROOT, "build", "m4"),
                    help="Cortex-M4 build tree (default build/m4)")
    ap.add_argument("--runs", type=positive_int("--runs"), default=5,
                    help="runs per timed figure (5)")
    ap.add_argument("--vm-runs", type=positive_int("--vm-runs"), default=3,
                    help="runs of the 60 s closed loop in the VM (default 3; ~2 min each under TCG)")
    ap.add_argument("--matrix-runs", type=positive_int("--matrix-runs"), default=3,
                    help="runs of the ride matrix (3)")
    ap.add_argument("--sweep-runs", type=positive_int("--sweep-runs"), default=3,
                    help="rounds of the 200-run sweep, each engine, pool, pool, engine (3)")
    ap.add_argument("--out", help="also write the document to this file")
    ap.add_argument("--skip-vm", action="store_true", help="skip the vcan0 run in the VM")
    ap.add_argument("--skip-matrix", action="store_true", help="skip the ride matrix")
    ap.add_argument("--only", type=section_list, default=list(SECTIONS),
                    help="comma list of sections: " + ",".join(SECTIONS))
    ap.add_argument("--vm-cache", help="tools/vcanvm --cache (default BUILD/vcanvm-cache, "
                    "the one ctest uses)")
    a = ap.parse_args(argv)
    needs = {"build": {"host", "plant", "loop", "vm", "matrix", "sweep"},
             "m4": {"m4", "size"}}
    for opt in ("build", "m4"):
        setattr(a, opt, os.path.abspath(getattr(a, opt)))
        if needs[opt] & set(a.only) and not os.path.isdir(getattr(a, opt)):
            ap.error(f"--{opt} {getattr(a, opt)}: no such directory (run make build)")
    if a.out:
        a.out = os.path.abspath(a.out)
        if not os.path.isdir(os.path.dirname(a.out)):
            ap.error(f"--out {a.out}: no such directory {os.path.dirname(a.out)}")
    if a.vm_cache:
        a.vm_cache = os.path.abspath(a.vm_cache)
    return a


def main(argv):
    args = parse_args(argv)            # argparse exits 2 naming the option
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    shown = "tools/bench/run " + shlex.join(argv) if argv else "tools/bench/run"
    t0 = time.monotonic()
    order = [s for s in SECTIONS if s in args.only]
    sections, interrupted = [], None
    with tempfile.TemporaryDirectory(prefix="cabsusp-bench-") as tmp:
        ctx = Ctx(args, tmp)
        for k, name in enumerate(order):
            try:
                sections.append(measure_section(ctx, name))
            except Interrupted as e:
                interrupted = str(e)
                sections.append(Section(SECTION_TITLES[name], [failed(f"interrupted ({e})")],
                                        [f"{name}: interrupted"]))
                break
            write_out(args.out, document(shown, sections, order[k + 1:]))
    if sections and isinstance(sections[0], MachineSection):
        sections[0].finish(time.monotonic() - t0)
    pending = order[len(sections):]
    text = document(shown, sections, pending)
    sys.stdout.write(text)
    write_out(args.out, text)
    failures = [f for s in sections for f in s.failures]
    for f in failures:
        progress(f"FAILED {f}")
    progress(f"done in {time.monotonic() - t0:.0f} s"
             + (f" -> {args.out}" if args.out else "")
             + (f" (interrupted by {interrupted})" if interrupted else ""))
    return 1 if failures or interrupted else 0
