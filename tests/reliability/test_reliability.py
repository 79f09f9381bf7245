#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""reliability_*: what the programs do with bad input, one case per class of defect.

usage: test_reliability.py CASE --plant EXE --hil EXE --ecu EXE --replay EXE --ctl EXE
                           --loop-log EXE --root SRC --workdir DIR

Each case runs the built programs as a user would, on inputs of its class made here
(several per class, not only the one that was reported), and asserts the exit status
(0 ok, 1 the run failed, 2 bad usage or bad input), the message (FILE:KEY or FILE:LINE and
what is wrong) and what happened to the files already there. README.md "Bad input" has
the table these cases check.
"""
import argparse
import os
import resource
import shutil
import signal
import socket
import stat
import struct
import subprocess
import sys
import threading
import time

ARGS = None


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def run(argv, expect=None, timeout=120, **kw):
    """Run argv; check its exit status if expect is given. Returns the CompletedProcess."""
    r = subprocess.run([str(a) for a in argv], capture_output=True, text=True, timeout=timeout,
                       check=False, **kw)
    tail = (r.stdout + r.stderr).strip().splitlines()[-6:]
    print("$ " + " ".join(str(a) for a in argv) + f"  -> {r.returncode}\n  " + "\n  ".join(tail))
    if expect is not None:
        check(r.returncode == expect, f"{argv[0]}: exit {r.returncode}, want {expect}")
    return r


def expect_bad(argv, *what):
    """Exit 2, no crash, every string of what on stderr."""
    r = run(argv, expect=2)
    for w in what:
        check(w in r.stderr, f"stderr does not say {w!r}:\n{r.stderr}")
    return r


def work(name):
    d = os.path.join(ARGS.workdir, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def write(path, text):
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    return path


def dotted(n, stem="x"):
    return ".".join(f"{stem}{i}" for i in range(n))


# ---- 1. TOML files of absurd size or depth ----------------------------------------------

def case_toml_limits():
    """A table header or dotted key of tens of thousands of parts crashed toml++ (stack
    overflow): every loader, in every program, refuses absurd files with FILE:LINE, exit 2,
    and writes nothing."""
    d = work("toml_limits")
    files = {
        "header-40000": ("[" + dotted(40000) + "]\n", "1: key nested deeper than 32 levels"),
        "aot-20000": ("# x\n[[" + dotted(20000) + "]]\n", "2: key nested deeper than 32 levels"),
        "dotted-40000": ("name = \"x\"\n" + dotted(40000) + " = 1\n", "2: key nested deeper"),
        "dotted-33": ("name = \"x\"\n" + dotted(33) + " = 1\n", "2: key nested deeper than 32"),
        "inline-33": ("a = {" + dotted(32) + " = 1}\n", "1: key nested deeper than 32"),
        "nested-arrays": ("a = " + "[" * 40 + "]" * 40 + "\n", "1: arrays and inline tables nested"),
        "line-5000": ("name = \"" + "n" * 5000 + "\"\n", "1: line longer than 4096 bytes"),
        "keys-20000": ("".join(f"k{i} = {i}\n" for i in range(20000)), "10001: more than 10000 keys"),
        "size-2MiB": (("#" + "c" * 70 + "\n") * 30000, "larger than 1048576 bytes"),
    }
    for name, (text, what) in files.items():
        path = write(os.path.join(d, name + ".toml"), text)
        out = os.path.join(d, "never.csv")
        where = path if "larger" in what else path + ":"
        for argv in ([ARGS.plant, "run", "--scenario", path, "--out", out],
                     [ARGS.plant, "run", "--params", path, "--scenario", "still", "--out", out],
                     [ARGS.plant, "modes", "--params", path],
                     [ARGS.hil, "run", "--scenario", path, "--out", os.path.join(d, "hil")],
                     [ARGS.hil, "run", "--params", path, "--scenario", "still", "--out",
                      os.path.join(d, "hil")],
                     [ARGS.plant, "hil", "--bus", "vcan0", "--scenario", path]):
            expect_bad(argv, where, what)
        check(not os.path.exists(out) and not os.path.exists(os.path.join(d, "hil")),
              f"{name}: a refused run wrote files")
    # The tractor file of a road scenario goes through the same reader.
    tractor = os.path.join(d, "header-40000.toml")
    with open(os.path.join(ARGS.root, "plant", "scenarios", "road-bump-35mph.toml")) as f:
        road = f.read().replace('tractor = "tractor-class8"', f'tractor = "{tractor}"')
    path = write(os.path.join(d, "road.toml"), road)
    expect_bad([ARGS.plant, "run", "--scenario", path, "--out", os.path.join(d, "x.csv")],
               path + ":input.tractor: bad tractor file: " + tractor + ":1: key nested deeper")
    print("ok: absurd TOML files refused by every loader and program, FILE:LINE, exit 2")


# ---- 2. a duration past the scenario's end -----------------------------------------------

def case_duration_past_end():
    """After a scenario's end its tables extrapolated (u_L 591 m/s after 6 s of
    road-bump-35mph) with exit 0. Every program that takes --duration refuses a duration
    past the end (exit 2, naming the scenario and its duration_s) and writes nothing; up to
    the end is fine and the trace stops exactly there."""
    d = work("duration_past_end")
    hil_out = os.path.join(d, "hil")
    for scen, dur, past in (("road-bump-35mph", 6.0, ("60", "6.001", "40")),
                            ("bump-rear", 5.0, ("5.5", "1000000")),
                            ("route", 90.0, ("90.5",)),
                            ("lab-heave-3.5hz", 20.0, ("21",))):
        for p in past:
            expect_bad([ARGS.hil, "run", "--scenario", scen, "--duration", p, "--out", hil_out],
                       "--duration", "past the end of scenario " + scen, f"duration_s = {dur:g} s")
            expect_bad([ARGS.plant, "hil", "--bus", "vcan0", "--scenario", scen, "--duration", p,
                        "--out", hil_out], "past the end of scenario " + scen)
            expect_bad([ARGS.plant, "run", "--scenario", scen, "--duration", p, "--out",
                        os.path.join(d, "t.csv")], "--duration", "past the end of scenario " + scen)
        check(not os.path.exists(hil_out) and not os.path.exists(os.path.join(d, "t.csv")),
              "a refused run wrote files")
    ride = os.path.join(d, "ride")
    r = expect_bad([sys.executable, os.path.join(ARGS.root, "tools", "ride-report"),
                    "--scenarios", "road-bump-35mph,bump-rear", "--controllers", "stock",
                    "--duration", "40", "--out", ride],
                   "past the end of scenario", "40 s")
    check(not os.path.exists(ride), "ride-report wrote its folder for a refused duration")
    # Exactly to the end: accepted, the trace ends at duration_s.
    run([ARGS.hil, "run", "--scenario", "road-bump-35mph", "--duration", "6", "--out", hil_out],
        expect=0)
    with open(os.path.join(hil_out, "trace.csv")) as f:
        last = f.read().splitlines()[-1]
    check(last.startswith("6.000,"), f"the trace does not end at 6.000 s: {last[:40]}")
    print("ok: --duration past the end refused by cabsusp-hil, cabsusp-plant run/hil, ride-report")


# ---- 3. output kept when a run fails ---------------------------------------------------------

def case_output_kept():
    """A run that fails after start-up truncated the good output of an earlier run. Now
    whatever can be checked is checked before the first byte (a sleeper the cab cannot
    carry: exit 2, nothing written, not even a partial file), the outputs go to .partial
    names and replace the old files only when the run succeeds; a run stopped half way keeps
    its rows in the .partial files and leaves the old files as they were."""
    d = work("output_kept")
    light = write(os.path.join(d, "light.toml"), open(os.path.join(
        ARGS.root, "plant", "params", "table-3.2.toml")).read().replace(
            "mass_kg = 1702.0", "mass_kg = 100.0"))
    sleeper = write(os.path.join(d, "sleeper.toml"), open(os.path.join(
        ARGS.root, "plant", "scenarios", "road-sleeper-light.toml")).read().replace(
            "mass_kg = -100.0", "mass_kg = -500.0"))
    trace = os.path.join(d, "trace.csv")
    run([ARGS.plant, "run", "--scenario", "bump-rear", "--duration", "0.5", "--out", trace], expect=0)
    good = open(trace).read()
    hil_dir = os.path.join(d, "hil")
    run([ARGS.hil, "run", "--scenario", "bump-rear", "--duration", "0.5", "--out", hil_dir], expect=0)
    hil_good = {n: open(os.path.join(hil_dir, n)).read() for n in ("bus.log", "trace.csv")}

    def unchanged(what):
        check(open(trace).read() == good, f"{what}: {trace} changed")
        for n, text in hil_good.items():
            check(open(os.path.join(hil_dir, n)).read() == text, f"{what}: {n} changed")

    # Refused before the first byte: no partial file either.
    for params, scen in ((light, "road-sleeper-light"), (light, sleeper)):
        expect_bad([ARGS.plant, "run", "--params", params, "--scenario", scen, "--out", trace],
                   "sleeper load")
        expect_bad([ARGS.hil, "run", "--params", params, "--scenario", scen, "--out", hil_dir],
                   "sleeper load")
        unchanged("refused sleeper")
        check(not os.path.exists(trace + ".partial") and
              not os.path.exists(os.path.join(hil_dir, "trace.csv.partial")),
              "a refused run left a partial file")
    # --out that cannot be written: refused before the run.
    expect_bad([ARGS.plant, "run", "--scenario", "still", "--out", d], "is a directory")
    expect_bad([ARGS.plant, "run", "--scenario", "still", "--out",
                os.path.join(d, "no", "such", "dir", "t.csv")], "does not exist")
    # Failing after start-up (stopped half way): the old files stay, the rows go to .partial.
    for argv, partial in (([ARGS.plant, "run", "--scenario", "random-15hz", "--out", trace],
                           [trace + ".partial"]),
                          ([ARGS.hil, "run", "--scenario", "random-15hz", "--out", hil_dir],
                           [os.path.join(hil_dir, "bus.log.partial"),
                            os.path.join(hil_dir, "trace.csv.partial")])):
        for f in partial:
            if os.path.exists(f):
                os.remove(f)
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60   # some rows out first, however slow the host
        while time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.05)
            if all(os.path.exists(f) and os.path.getsize(f) > 1 << 16 for f in partial):
                break
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=30)
        print(err.strip())
        check(p.returncode == 1, f"stopped run: exit {p.returncode}, want 1")
        check("partial" in err and "left as" in err, "the message does not say where the data is")
        unchanged("stopped run")
        for f in partial:
            text = open(f).read()
            check(text.endswith("\n") and len(text.splitlines()) > 100, f"{f}: not whole")
    # A successful run replaces the old files and leaves no partial file.
    run([ARGS.plant, "run", "--scenario", "bump-rear", "--duration", "0.2", "--out", trace], expect=0)
    check(not os.path.exists(trace + ".partial") and len(open(trace).read().splitlines()) == 202,
          "success did not replace the trace")
    print("ok: refused runs write nothing, failed runs keep the old files and their own rows")


# ---- 7. --duration 0 ------------------------------------------------------------------------

def case_duration_zero():
    """cabsusp-hil run --duration 0 (0.0001, -0) ran one row and exited 0. Durations
    shorter than one control period (cabsusp-hil, cabsusp-plant hil) or one sample
    (cabsusp-plant run), negative, NaN or not plain decimals (blanks, signs, hex,
    exponents): exit 2 naming --duration."""
    d = work("duration_zero")
    out = os.path.join(d, "o")
    for v in ("0", "0.0", "-0", "0.0001", "0.004", "-1", "nan", "inf", "-inf", "1e-300", "",
              "5x", "0x10", "1e6"):
        expect_bad([ARGS.hil, "run", "--scenario", "still", "--duration", v, "--out", out], "--duration")
        expect_bad([ARGS.plant, "hil", "--bus", "vcan0", "--scenario", "still", "--duration", v],
                   "--duration")
    for v in ("0", "-0", "0.0001", "-1", "nan", "inf", "", " 1", "+1", "0x1p0", "1e0", ".5", "1."):
        expect_bad([ARGS.plant, "run", "--scenario", "still", "--duration", v, "--out",
                    os.path.join(d, "t.csv")], "--duration")
    # cabsusp-plant's own numbers in the HIL programs' grammar (number_text.hpp)
    for v in ("0x1p0", " 1", "+1", "1e0"):
        expect_bad([ARGS.plant, "modes", "--damper", "mr", "--current-a", v], "--current-a")
    run([ARGS.plant, "modes", "--damper", "mr", "--current-a", "1.5"], expect=0)
    expect_bad([sys.executable, os.path.join(ARGS.root, "tools", "ride-report"), "--scenarios",
                "still", "--controllers", "stock", "--duration", "0", "--out", out], "--duration")
    check(not os.path.exists(out), "a refused run created its folder")
    # One control period is the shortest run: 6 rows (0..5 ms), one DAMPER_CMD.
    run([ARGS.hil, "run", "--scenario", "still", "--duration", "0.005", "--out", out], expect=0)
    rows = open(os.path.join(out, "trace.csv")).read().splitlines()
    cmds = [l for l in open(os.path.join(out, "bus.log")) if " 100#" in l]
    check(len(rows) == 7 and len(cmds) == 1, f"{len(rows) - 1} rows, {len(cmds)} DAMPER_CMD")
    print("ok: zero, negative, tiny and non-numeric durations refused everywhere")


# ---- 8. signals ---------------------------------------------------------------------------------

def last_sample_s(log_text):
    """Time of the last SENSOR_A in (the tail of) a candump log."""
    t = None
    for line in log_text.splitlines():
        if " 110#" in line and line.startswith("("):
            t = float(line[1:line.index(")")])
    return t


def tail(path, n=8192):
    """The last whole lines of a file (at most n bytes)."""
    with open(path, "rb") as f:
        f.seek(0, os.SEEK_END)
        size = f.tell()
        f.seek(max(0, size - n))
        text = f.read().decode("ascii")
    return text if size <= n else text[text.index("\n") + 1:]


def last_row_s(trace_text):
    lines = [l for l in trace_text.splitlines() if l and l[0].isdigit()]
    return float(lines[-1].split(",")[0]) if lines else None


def case_signals():
    """SIGHUP left a partial last row, SIGPIPE an empty trace, and the trace lagged bus.log
    by ~0.6 s. Every signal that would end cabsusp-hil, cabsusp-plant run or cabsusp-ecu
    stops it cleanly with a message naming it; bus.log and trace.csv are whole and end at the
    same sample; while a run goes the trace is never ahead of the log and never behind it by
    more than one write batch (lockstep writes both files out together at the control
    period where 64 kB of either have gathered: a reader can look between the two writes)."""
    d = work("signals")
    out = os.path.join(d, "hil")
    sigs = (signal.SIGHUP, signal.SIGPIPE, signal.SIGQUIT, signal.SIGUSR1, signal.SIGUSR2,
            signal.SIGALRM, signal.SIGINT, signal.SIGTERM, signal.SIGXCPU, signal.SIGRTMIN + 2)
    for sig in sigs:
        name = (f"SIGRTMIN+{sig - signal.SIGRTMIN}" if signal.SIGRTMIN <= sig <= signal.SIGRTMAX
                else signal.Signals(sig).name)
        for n in ("bus.log.partial", "trace.csv.partial"):   # the last run's: not this one's
            if os.path.exists(os.path.join(out, n)):
                os.remove(os.path.join(out, n))
        p = subprocess.Popen([ARGS.hil, "run", "--scenario", "random-15hz", "--out", out],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # While it runs, as another program reads them: the log (written out first), the
        # trace, the log again; the trace must never be ahead of the second look at the log
        # and at most one batch behind the first: 64 kB of trace rows (at 1 kHz) plus one
        # control period.
        lag = []
        t_end = time.monotonic() + 60.0   # at least 10 looks, however slow the host
        while time.monotonic() < t_end and len(lag) < 10 and p.poll() is None:
            time.sleep(0.05)
            try:
                log1 = last_sample_s(tail(os.path.join(out, "bus.log.partial")))
                rows = tail(os.path.join(out, "trace.csv.partial"))
                log2 = last_sample_s(tail(os.path.join(out, "bus.log.partial")))
            except FileNotFoundError:
                continue
            # (a write in progress can show half a row to a reader: only whole rows count)
            whole = rows[:rows.rfind("\n") + 1]
            tr = last_row_s(whole)
            if None in (log1, log2, tr):
                continue
            body = [l for l in whole.splitlines()[1:] if l]
            batch_s = 65536 / (len(whole) / max(len(body), 1)) * 1e-3 if body else 0.0
            # batch_s is estimated from the rows of the tail, whose length varies along the
            # run (seen: 0.205 s behind with a batch estimated at 0.192 s): a quarter more,
            # far from the 0.6 s (three batches) this case was written for.
            check(log1 - 1.25 * batch_s - 0.005 - 1e-9 <= tr <= log2 + 1e-9,
                  f"signal {sig}: trace at {tr} s, log at {log1}..{log2} s while running "
                  f"(one batch {batch_s:.3f} s)")
            lag.append(log1 - tr)
        p.send_signal(sig)
        so, se = p.communicate(timeout=30)
        check(p.returncode == 1, f"signal {name}: exit {p.returncode}, want 1\n{se}")
        check("interrupted" in se and ("by " + name) in se,
              f"signal {name}: no message naming it: {se!r}")
        log = open(os.path.join(out, "bus.log.partial")).read()
        rows = open(os.path.join(out, "trace.csv.partial")).read()
        check(log.endswith("\n") and rows.endswith("\n"), f"signal {name}: a partial last line")
        header, *body = rows.splitlines()
        ncol = len(header.split(","))
        check(all(len(r.split(",")) == ncol for r in body), f"signal {name}: a short row")
        t_trace = float(body[-1].split(",")[0])
        check(abs(last_sample_s(log) - t_trace) < 1e-9,
              f"signal {name}: log ends at {last_sample_s(log)}, trace at {t_trace}")
        check(len(lag) >= 10, f"signal {name}: the files were not seen while running")
        print(f"ok: {name}: stopped at {t_trace:.3f} s, both files whole at the same sample; "
              f"{len(lag)} looks while running, the trace at most {max(lag):.3f} s behind the log")
    # cabsusp-plant run: the same signals, whole rows.
    trace = os.path.join(d, "t.csv")
    for sig in (signal.SIGHUP, signal.SIGPIPE, signal.SIGQUIT, signal.SIGTERM):
        if os.path.exists(trace + ".partial"):
            os.remove(trace + ".partial")
        p = subprocess.Popen([ARGS.plant, "run", "--scenario", "random-15hz", "--out", trace],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60   # some rows out first, however slow the host
        while time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.05)
            if os.path.exists(trace + ".partial") and os.path.getsize(trace + ".partial") > 1 << 17:
                break
        p.send_signal(sig)
        _, se = p.communicate(timeout=30)
        check(p.returncode == 1 and signal.Signals(sig).name in se, f"plant {sig}: {p.returncode} {se}")
        rows = open(trace + ".partial").read()
        check(rows.endswith("\n") and len({len(r.split(",")) for r in rows.splitlines()}) == 1,
              f"plant {sig}: a partial row")
    # A closed stdout: the run completes, its files are written, the lost summary is reported.
    rd, wr = os.pipe()
    os.close(rd)   # nobody reads: every write to stdout gets EPIPE
    r = subprocess.run([ARGS.hil, "run", "--scenario", "bump-rear", "--duration", "0.3", "--out",
                        out], stdout=wr, stderr=subprocess.PIPE, text=True, timeout=60)
    os.close(wr)
    check(r.returncode == 1, f"closed stdout: exit {r.returncode}, want 1")
    check(os.path.exists(os.path.join(out, "trace.csv")), "closed stdout: trace.csv not written")
    check("Broken pipe (the summary is lost" in r.stderr, f"closed stdout not reported: {r.stderr}")
    # cabsusp-ecu: HUP and PIPE stop it like TERM, with its statistics.
    for sig in (signal.SIGHUP, signal.SIGPIPE, signal.SIGQUIT):
        p = subprocess.Popen([ARGS.ecu, "--bus", "inproc"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        time.sleep(0.3)
        p.send_signal(sig)
        so, _ = p.communicate(timeout=10)
        check(p.returncode == 0 and "stopped (signal)" in so and signal.Signals(sig).name in so,
              f"cabsusp-ecu {sig}: exit {p.returncode}: {so}")
    print("ok: every stop signal handled by cabsusp-hil, cabsusp-plant run, cabsusp-ecu")


# ---- smaller: impossible scenario events, --out parents -----------------------------------------

def case_impossible_events():
    """Events that can never happen (a bump at 100 s in a 5 s scenario, a road at 0 mph, a
    road bump past the distance covered) were accepted silently: exit 2 naming FILE:KEY."""
    d = work("impossible_events")
    src = os.path.join(ARGS.root, "plant", "scenarios")

    def variant(name, base, old, new):
        text = open(os.path.join(src, base + ".toml")).read()
        check(old in text, f"{base}: no {old!r}")
        return write(os.path.join(d, name + ".toml"), text.replace(old, new, 1))

    cases = [
        (variant("bump100", "bump-rear", "start_s = 0.5", "start_s = 100.0"), "input.start_s"),
        (variant("bump5", "bump-rear", "start_s = 0.5", "start_s = 5.0"), "input.start_s"),
        (variant("lateral", "turn-left", "start_s = 1.0", "start_s = 10.0"), "lateral.start_s"),
        (variant("brake", "braking", "start_s = 1.0", "start_s = 9.0"), "braking.start_s"),
        (variant("mph0", "road-bump-35mph", "speed_mph = 35.0", "speed_mph = 0.0"), "input.speed_mph"),
        (variant("far", "road-bump-35mph", "at_m = 20.0", "at_m = 200.0"), "road.bump[0].at_m"),
        (variant("crown", "road-crowned", "start_m = 20.0", "start_m = 2000.0"), "road.crown.start_m"),
        (variant("change", "route-events", "start_s = 70.0", "start_s = 95.0"),
         "road.speed_change[3].start_s"),
        (variant("turn", "route-events", "start_s = 38.0", "start_s = 95.0"), "road.turn[0].start_s"),
        (variant("iso", "route", "from_m = 680.0", "from_m = 1.0e5"), "road.iso8608[1].from_m"),
    ]
    for path, key in cases:
        for argv in ([ARGS.plant, "run", "--scenario", path, "--out", os.path.join(d, "t.csv")],
                     [ARGS.hil, "run", "--scenario", path, "--out", os.path.join(d, "h")]):
            expect_bad(argv, f"{path}:{key}:")
    print(f"ok: {len(cases)} impossible events refused naming FILE:KEY")


def case_out_parent():
    """--out created missing parent directories anywhere (even at the root). Now only the
    last level is created; a missing parent, a file in the way: exit 2, nothing created."""
    d = work("out_parent")
    deep = os.path.join(d, "a", "b", "c")
    for argv in ([ARGS.hil, "run", "--scenario", "still", "--duration", "0.1", "--out", deep],
                 [ARGS.plant, "hil", "--bus", "vcan0", "--scenario", "still", "--out", deep],
                 [sys.executable, os.path.join(ARGS.root, "tools", "ride-report"), "--scenarios",
                  "still", "--controllers", "stock", "--duration", "0.1", "--out", deep],
                 [ARGS.plant, "run", "--scenario", "still", "--out", os.path.join(deep, "t.csv")]):
        expect_bad(argv, "does not exist")
        check(not os.path.exists(os.path.join(d, "a")), "a parent directory was created")
    blocker = write(os.path.join(d, "file"), "x")
    expect_bad([ARGS.hil, "run", "--scenario", "still", "--duration", "0.1", "--out", blocker],
               "not a directory")
    # a file where the parent should be: named as such, not as missing
    for argv in ([ARGS.hil, "run", "--scenario", "still", "--duration", "0.1", "--out",
                  os.path.join(blocker, "sub")],
                 [ARGS.plant, "run", "--scenario", "still", "--out", os.path.join(blocker, "t.csv")]):
        expect_bad(argv, blocker + " is not a directory")
    # One level is created.
    run([ARGS.hil, "run", "--scenario", "still", "--duration", "0.1", "--out",
         os.path.join(d, "new") + "/"], expect=0)
    check(os.path.isfile(os.path.join(d, "new", "trace.csv")), "the last level was not created")
    print("ok: --out creates only its last level")


# ---- helpers for logs --------------------------------------------------------------------

def loop_log(path, samples, *extra):
    """A candump log of the ECU's own closed loop (hil_loop_log): sample k at 1700000000 s +
    k ms, every frame both ways."""
    run([ARGS.loop_log, path, str(samples), *extra], expect=0)
    with open(path) as f:
        return f.read().splitlines()


def stamp_ms(line):
    """Milliseconds since 1700000000 s of a loop-log line."""
    sec, frac = line[1:line.index(")")].split(".")
    return (int(sec) - 1700000000) * 1000 + int(frac) // 1000


# ---- 4. comparing nothing is not "identical" -------------------------------------------------

def case_replay_vacuous():
    """cabsusp-replay --ecu said "identical" (exit 0) for an empty file, blank lines,
    /dev/null, a foreign log, and a truck log of 765 frames on the same IDs with no sample
    accepted. Comparing nothing now exits 2 and says why; the counts (read, accepted,
    rejected by reason, skipped) are always printed, a refused ECU_CONFIG too."""
    d = work("replay_vacuous")
    good = loop_log(os.path.join(d, "loop.log"), 200)
    logs = {
        "empty": "",
        "blank": "\n\n   \n\t\n",
        "foreign": "".join(f"(1700000000.{i:06d}) can0 {0x123 + i % 5:03X}#{i % 256:02X}1122\n"
                           for i in range(300)),
        # a truck's J1939 log: 29-bit frames, and 11-bit frames on the contract's IDs whose
        # bytes are not the contract's (no CRC matches): 765 on the same IDs
        "truck": "".join(f"(1700000000.{i * 1000:06d}) can0 "
                         f"{(0x110, 0x111, 0x100)[i % 3]:03X}#{(i * 37) % 256:02X}{i % 256:02X}00FF00FF00FF\n"
                         for i in range(765)) +
                 "".join(f"(1700000001.{i * 1000:06d}) can0 0CF00400#F17D7D0000F0FFFF\n" for i in range(50)),
        # the contract's SENSOR frames alone: samples accepted, nothing recorded to compare
        "sensors-only": "\n".join(l for l in good if " 110#" in l or " 111#" in l) + "\n",
        # recorded commands only: the firmware never ticks
        "commands-only": "\n".join(l for l in good if " 100#" in l) + "\n",
    }
    for name, text in logs.items():
        path = write(os.path.join(d, name + ".log"), text)
        r = run([ARGS.replay, "--log", path, "--ecu"], expect=2)
        check("nothing compared" in r.stderr and "NOTHING COMPARED" in r.stdout,
              f"{name}: not reported as nothing compared")
        for counts in ("frames read", "SENSOR_A    accepted", "rejected: dlc", "crc", "repeat",
                       "not fed"):
            check(counts in r.stdout, f"{name}: no {counts!r} in the summary")
        r = run([ARGS.replay, "--log", path, "--ecu", "--quiet"], expect=2)
        check("frames read" in r.stdout, f"{name}: --quiet hides the counts")
    r = run([ARGS.replay, "--log", "/dev/null", "--ecu"], expect=2)
    truck = run([ARGS.replay, "--log", os.path.join(d, "truck.log"), "--ecu"], expect=2)
    import re
    crc = [int(m) for m in re.findall(r"rejected: dlc 0 crc (\d+)", truck.stdout)]
    check(len(crc) == 3 and sum(crc[:2]) > 500 and "50 29-bit frames" in truck.stdout and
          "255 recorded DAMPER_CMD" in truck.stdout,
          "the truck log's rejections are not counted by reason")
    # A refused ECU_CONFIG is reported (V_o 0 is out of range: CS_E_VO).
    cfg = [l for l in loop_log(os.path.join(d, "cfg.log"), 300, "--config-at", "100") if " 200#" in l]
    check(len(cfg) == 1, "no ECU_CONFIG in the loop log")
    # The real thing still passes, with the counts.
    r = run([ARGS.replay, "--log", os.path.join(d, "cfg.log"), "--ecu"], expect=0)
    check("identical" in r.stdout and "ECU_CONFIG: 1 applied, 0 refused" in r.stdout,
          "the loop log is not identical with its counts")
    print("ok: empty, blank, /dev/null, foreign, truck and one-sided logs compare nothing: exit 2")


def case_config_refused():
    """A refused ECU_CONFIG is reported with its line, REQ_ID and reason."""
    d = work("config_refused")
    lines = loop_log(os.path.join(d, "cfg.log"), 300, "--config-at", "100")
    # ECU_CONFIG fields (can/cabsusp.dbc, Intel): VO bits 18..31, ON_CURRENT 32..39 (10 mA).
    for field, (start, length, value), reason in (("vo0", (18, 14, 0), "CS_E_VO"),
                                                  ("on2010mA", (32, 8, 201), "CS_E_CURRENT")):
        out = []
        for l in lines:
            if " 200#" in l:
                head, data = l.split("#")
                v = int.from_bytes(bytes.fromhex(data), "little")
                v = (v & ~(((1 << length) - 1) << start)) | (value << start)
                b = bytearray(v.to_bytes(8, "little"))
                b[7] = crc8_j1850(bytes([0x00, 0x02]) + bytes(b[:7]))   # re-sealed: valid CRC
                l = head + "#" + b.hex().upper()
                line_no = len(out) + 1
            out.append(l)
        path = write(os.path.join(d, field + ".log"), "\n".join(out) + "\n")
        r = run([ARGS.replay, "--log", path, "--ecu"])
        check(f"line {line_no}: ECU_CONFIG (REQ_ID" in r.stdout and
              f"refused by the firmware: RESULT" in r.stdout and reason in r.stdout,
              f"{field}: the refused configuration is not reported with its line and {reason}")
        check("ECU_CONFIG: 0 applied, 1 refused" in r.stdout, f"{field}: the refusal is not counted")
    print("ok: a refused ECU_CONFIG is reported with its line and reason")


def crc8_j1850(data):
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


# ---- 5. a SEQ wrap over a gap ----------------------------------------------------------------

def case_seq_wrap():
    """Both SENSOR frames missing for n samples: fail-safe for n = 126, but for 127, 200, 255
    and 256 never. With the log's timestamps every gap of 5 samples or more makes the inputs
    stale: the commands the firmware produces after it carry FAILSAFE on both sides, whatever
    n is; shorter gaps do not."""
    d = work("seq_wrap")
    base = loop_log(os.path.join(d, "loop.log"), 4000)
    k0 = 1000
    for n in (5, 25, 126, 127, 128, 200, 255, 256, 257, 384, 511, 512, 1000, 2500):
        kept = [l for l in base if not k0 <= stamp_ms(l) < k0 + n]
        path = write(os.path.join(d, f"gap{n}.log"), "\n".join(kept) + "\n")
        r = run([ARGS.replay, "--log", path, "--ecu"], expect=1)
        failsafe = [l for l in r.stdout.splitlines() if "produced L" in l and "failsafe 1/1" in l]
        check(failsafe, f"gap {n}: no produced command in fail-safe")
        sa = next(l for l in r.stdout.splitlines() if l.startswith("  SENSOR_A    accepted"))
        check(sa.endswith(" late 0"), f"gap {n}: SENSOR_A frames turned away as late: {sa}")
        if n >= 127:
            check("time gaps 1" in r.stdout, f"gap {n}: the clock did not measure the gap by time")
        print(f"  gap {n}: {len(failsafe)} commands in fail-safe after it")
    for n in (1, 2, 4):
        kept = [l for l in base if not k0 <= stamp_ms(l) < k0 + n]
        path = write(os.path.join(d, f"short{n}.log"), "\n".join(kept) + "\n")
        r = run([ARGS.replay, "--log", path, "--ecu"])
        check(not [l for l in r.stdout.splitlines() if "failsafe 1/1" in l],
              f"short gap {n}: fail-safe for a gap under the stale limit")
    print("ok: every gap of 5 samples or more is a stale input, 127..2500 included")


# ---- 6. timestamps ------------------------------------------------------------------------------

def case_timestamps():
    """A paced replay of a log stamped +1e9 s slept ~31 years; 1e13 s overflowed (a negative
    span), 2^64-1 s printed -1 s; time going backwards passed silently. Stamps past 64-bit
    microseconds are refused (FILE:LINE); backwards time and gaps past --max-gap are warned
    about with FILE:LINE and never slept longer than --max-gap."""
    d = work("timestamps")
    frame = "vcan0 123#00"
    for stamp in ("10000000000000.000000", "18446744073709551615.000000",
                  "99999999999999999999999.000000", "9223372036854.000000"):
        path = write(os.path.join(d, "big.log"), f"(1.000000) {frame}\n({stamp}) {frame}\n")
        for argv in ([ARGS.replay, "--log", path, "--bus", "inproc"],
                     [ARGS.replay, "--log", path, "--ecu"]):
            expect_bad(argv, path + ":2: bad timestamp", "9223372036853")
    # The largest stamp parses and its span prints right.
    path = write(os.path.join(d, "max.log"), f"(0.000000) {frame}\n(9223372036853.999999) {frame}\n")
    r = run([ARGS.replay, "--log", path, "--bus", "inproc", "--fast"], expect=0)
    check("log span 9223372036853.999999 s" in r.stdout, r.stdout)
    # +1e9 s: warned, waited as --max-gap (0.3 s here), not 31 years.
    path = write(os.path.join(d, "gap.log"),
                 f"(1700000000.000000) {frame}\n(2700000000.000000) {frame}\n"
                 f"(2700000000.100000) {frame}\n")
    t0 = time.monotonic()
    r = run([ARGS.replay, "--log", path, "--bus", "inproc", "--max-gap", "0.3"], expect=0, timeout=30)
    wall = time.monotonic() - t0
    check(path + ":2: warning: a gap of 1000000000.000000 s" in r.stderr, r.stderr)
    check(wall < 10, f"slept {wall:.1f} s for a 1e9 s gap with --max-gap 0.3")
    check("log span 1000000000.100000 s" in r.stdout and "over 0.400000 s" in r.stdout, r.stdout)
    # The default limit (10 s) is in --help, and the gap is warned about with it too.
    check("--max-gap" in run([ARGS.replay, "--help"], expect=0).stdout, "--max-gap not in --help")
    # Backwards: warned with FILE:LINE, sent without a wait, the span signed.
    path = write(os.path.join(d, "back.log"),
                 f"(1700000005.000000) {frame}\n(1700000001.000000) {frame}\n"
                 f"(1700000001.200000) {frame}\n")
    t0 = time.monotonic()
    r = run([ARGS.replay, "--log", path, "--bus", "inproc"], expect=0)
    check(path + ":2: warning: time goes backwards by 4.000000 s" in r.stderr, r.stderr)
    check(time.monotonic() - t0 < 3 and "log span -3.800000 s" in r.stdout, r.stdout)
    r = run([ARGS.replay, "--log", path, "--ecu"], expect=2)
    check(path + ":2: warning: time goes backwards" in r.stderr, "--ecu: no backwards warning")
    for bad in ("0", "-1", "x", "nan", "1e9"):
        expect_bad([ARGS.replay, "--log", path, "--bus", "inproc", "--max-gap", bad], "--max-gap")
    print("ok: overflowing stamps refused, backwards time and long gaps warned and capped")


# ---- smaller: foreign logs -----------------------------------------------------------------------

def case_candump_kinds():
    """One CAN FD frame anywhere made the whole log exit 2. FD, XL and raw-DLC frames are
    skipped and counted (as 29-bit, remote and error frames are), in both modes, and the
    summary says so."""
    d = work("candump_kinds")
    base = loop_log(os.path.join(d, "loop.log"), 500)
    foreign = ["(1700000000.000100) vcan0 123##0112233",
               "(1700000000.000200) vcan0 1ABCDEF0##1" + "A5" * 64,
               "(1700000000.000300) vcan0 7FF##3",
               "(1700000000.000400) vcan0 45123#81:00:12345678#" + "11223344." * 20 + "55",
               "(1700000000.000500) vcan0 123###80.00.00000000.AABB",
               "(1700000000.000600) vcan0 321#1122334455667788_9",
               "(1700000000.000700) vcan0 321#R8_F T",
               "(1700000000.000800) vcan0 45000#00:00:00000000#" + "00" * 2048]
    mixed = base[:10] + foreign + base[10:]
    path = write(os.path.join(d, "mixed.log"), "\n".join(mixed) + "\n")
    r = run([ARGS.replay, "--log", path, "--bus", "inproc", "--fast"], expect=0)
    check(f"{len(base)} frames replayed" in r.stdout, r.stdout)
    check("skipped (not classic CAN): 2 raw-DLC, 3 FD, 3 XL" in r.stdout, r.stdout)
    r = run([ARGS.replay, "--log", path, "--ecu"], expect=0)
    check("identical" in r.stdout and "skipped (not classic CAN): 2 raw-DLC, 3 FD, 3 XL" in r.stdout,
          r.stdout)
    # A skipped frame's time still counts: 0.6 s of log with an FD frame half way is paced
    # over 0.6 s.
    path = write(os.path.join(d, "paced.log"), "(1700000000.000000) vcan0 110#00\n"
                 "(1700000000.300000) vcan0 123##0112233\n(1700000000.600000) vcan0 110#01\n")
    r = run([ARGS.replay, "--log", path, "--bus", "inproc"], expect=0)
    check("2 frames replayed" in r.stdout and "over 0.600000 s" in r.stdout, r.stdout)
    # A log of nothing else has nothing to replay.
    path = write(os.path.join(d, "fd-only.log"), "\n".join(foreign) + "\n")
    expect_bad([ARGS.replay, "--log", path, "--bus", "inproc"], "nothing to replay", "3 FD")
    # Malformed FD/XL/raw-DLC lines are still errors naming FILE:LINE.
    for bad, what in (("(1.000000) vcan0 123##", "bad CAN FD flags"),
                      ("(1.000000) vcan0 123##0" + "00" * 65, "more than 64 data bytes"),
                      ("(1.000000) vcan0 123#11_9", "bad raw DLC"),
                      ("(1.000000) vcan0 45123#81:00:12345678#", "bad CAN XL header")):
        path = write(os.path.join(d, "bad.log"), base[0] + "\n" + bad + "\n")
        expect_bad([ARGS.replay, "--log", path, "--bus", "inproc"], path + ":2: " + what)
    print("ok: FD, XL and raw-DLC frames skipped and counted")


def case_bad_timestamp_message():
    """"FILE:1: bad timestamp" for ASC files, candump's screen output, a BOM, 3 or 9
    fractional digits: the message says what the line looks like, what is expected and how
    to convert ASC/BLF logs."""
    d = work("bad_timestamp_message")
    cases = {
        "asc": ("date Wed Dec 17 10:00:00.000 am 2025\nbase hex  timestamps absolute\n"
                "   0.010000 1  110             Rx   d 8 00 80 FF 7F 34 12 2A B6\n",
                ("Vector ASC", "can.logconvert")),
        "asc-body": ("   0.010000 1  110             Rx   d 8 00 80 FF 7F 34 12 2A B6\n",
                     ("ASC", "can.logconvert")),
        "screen": ("  vcan0  110   [8]  00 80 FF 7F 34 12 2A B6\n", ("screen output", "candump -l")),
        "bom": ("\ufeff(1700000000.000000) vcan0 110#0080FF7F34122AB6\n", ("byte-order mark",)),
        "ms": ("(1700000000.123) vcan0 110#00\n", ("6 fractional digits", "UUUUUU")),
        "ns": ("(1700000000.123456789) vcan0 110#00\n", ("6 fractional digits", "UUUUUU")),
        "csv": ("Time,ID,Data\n0.001,110,0080FF7F34122AB6\n", ("candump -l", "can.logconvert")),
    }
    # candump -ta's screen output (a timestamp, then the screen columns) and a binary log
    path = write(os.path.join(d, "screen-ta.log"),
                 "(1700000000.123456)  vcan0  110   [8]  00 80 FF 7F 34 12 2A B6\n")
    expect_bad([ARGS.replay, "--log", path, "--ecu"], path + ":1: bad id", "screen output", "candump -l")
    blf = os.path.join(d, "bus.blf")
    with open(blf, "wb") as f:
        f.write(b"LOGG\x90\x00\x00\x00\x01\x02" + bytes(200))
    expect_bad([ARGS.replay, "--log", blf, "--bus", "inproc"], blf + ":1: NUL byte", "can.logconvert")
    for name, (text, words) in cases.items():
        path = write(os.path.join(d, name + ".log"), text)
        for argv in ([ARGS.replay, "--log", path, "--bus", "inproc"], [ARGS.replay, "--log", path, "--ecu"]):
            expect_bad(argv, path + ":1: bad timestamp", *words)
    print("ok: non-candump logs are named as what they are, with the way to convert them")


def case_log_directory():
    """A directory as --log said "read error": it says it is a directory (and a FIFO for a
    paced replay says it is read twice)."""
    d = work("log_directory")
    for argv in ([ARGS.replay, "--log", d, "--bus", "inproc"], [ARGS.replay, "--log", d, "--ecu"],
                 [ARGS.replay, "--log", d + "/", "--fast", "--bus", "inproc"]):
        expect_bad(argv, "is a directory")
    fifo = os.path.join(d, "fifo")
    os.mkfifo(fifo)
    expect_bad([ARGS.replay, "--log", fifo, "--bus", "inproc"], "not a regular file", "--ecu reads once")
    expect_bad([ARGS.replay, "--log", os.path.join(d, "missing.log"), "--ecu"], "No such file")
    print("ok: a directory, a FIFO and a missing file as --log are named as such")


def case_duplicate_options():
    """Duplicate or conflicting options were accepted silently (the last one won, or one was
    ignored): each is refused with exit 2 naming it; a too-long interface name is a usage
    error (2), not a bus failure (1)."""
    d = work("duplicate_options")
    log = os.path.join(d, "loop.log")
    loop_log(log, 50)
    rows = "d_L_um,vrel_L_umps,vabs_L_umps,d_R_um,vrel_R_umps,vabs_R_umps\n1,2,3,4,5,6\n"
    for argv, what in (
            ([ARGS.ctl, "--mode", "off", "--mode", "on"], "--mode: given twice"),
            ([ARGS.ctl, "--bsky", "50000", "--bsky", "60000"], "--bsky: given twice"),
            ([ARGS.ctl, "--input", "adc", "--input", "law"], "--input: given twice"),
            ([ARGS.replay, "--log", log, "--log", log, "--ecu"], "--log given twice"),
            ([ARGS.replay, "--log", log, "--ecu", "--fast"], "--ecu"),
            ([ARGS.replay, "--log", log, "--ecu", "--map", "vcan0=inproc"], "--ecu"),
            ([ARGS.replay, "--log", log, "--ecu", "--ecu"], "--ecu given twice"),
            ([ARGS.replay, "--log", log, "--fast", "--fast", "--bus", "inproc"], "--fast given twice"),
            ([ARGS.replay, "--log", log, "--bus", ""], "--bus: bad interface name"),
            ([ARGS.replay, "--log", log, "--bus", "averyveryverylongname"], "--bus: bad interface name"),
            ([ARGS.replay, "--log", log, "--bus", "inproc", "--map", "vcan0=vcan1"], "--map has no effect"),
            ([ARGS.replay, "--log", log, "--map", "vcan0=a", "--map", "vcan0=b"], "mapped twice"),
            ([ARGS.replay, "--log", log, "--map", "vcan0=averyveryverylongname"], "bad interface name"),
            ([ARGS.hil, "run", "--scenario", "still", "--controller", "stock", "--bsky", "90000",
              "--out", os.path.join(d, "h")], "--bsky"),
            ([ARGS.hil, "run", "--scenario", "still", "--controller", "on", "--vo", "10",
              "--out", os.path.join(d, "h")], "--vo"),
            ([ARGS.hil, "run", "--scenario", "still", "--controller", "sa", "--vo", "10",
              "--out", os.path.join(d, "h")], "--vo"),
            ([ARGS.hil, "run", "--scenario", "still", "--controller", "off", "--bsky", "50000",
              "--out", os.path.join(d, "h")], "--bsky"),
            ([ARGS.hil, "run", "--scenario", "still", "--scenario", "still", "--out",
              os.path.join(d, "h")], "given twice"),
            ([ARGS.hil, "run", "--scenario", "still", "--bus", "", "--out", os.path.join(d, "h")],
             "--bus"),
            ([ARGS.hil, "run", "--scenario", "still", "--bus", "averyveryverylongname", "--out",
              os.path.join(d, "h")], "--bus"),
            ([ARGS.plant, "hil", "--scenario", "still", "--bus", "averyveryverylongname"], "--bus"),
            ([ARGS.ecu, "--bus", "averyveryverylongname"], "bad interface name"),
            ([ARGS.ecu, "--bus", ""], "bad interface name"),
            ([ARGS.ecu, "--bus", "vcan0", "--bus", "vcan1"], "given twice"),
            ([ARGS.plant, "run", "--scenario", "still", "--scenario", "bump-rear", "--out",
              os.path.join(d, "t.csv")], "given twice"),
            ([sys.executable, os.path.join(ARGS.root, "tools", "ride-report"), "--jobs", "1",
              "--jobs", "2", "--out", os.path.join(d, "r")], "--jobs given twice")):
        r = subprocess.run([str(a) for a in argv], input=rows, capture_output=True, text=True, timeout=60)
        print(f"$ {' '.join(str(a) for a in argv)} -> {r.returncode}: {r.stderr.splitlines()[:1]}")
        check(r.returncode == 2 and what in r.stderr, f"{argv[1:]}: exit {r.returncode}\n{r.stderr}")
    check(not os.path.exists(os.path.join(d, "h")) and not os.path.exists(os.path.join(d, "r")),
          "a refused run wrote its folder")
    # The combinations that make sense still run.
    run([ARGS.hil, "run", "--scenario", "still", "--controller", "nj", "--bsky", "90000", "--vo",
         "10", "--duration", "0.05", "--out", os.path.join(d, "h")], expect=0)
    print("ok: duplicate and conflicting options refused everywhere")


def case_replay_streams():
    """Replay held the whole log in memory (100 MB: 232 MB of RSS). It reads a line at a
    time: a log 20 times longer costs no more memory, in both modes."""
    d = work("replay_streams")
    base = loop_log(os.path.join(d, "loop.log"), 2000)
    body = [l for l in base if " 110#" in l or " 111#" in l]

    def big(path, copies):
        # the sensor frames again and again, each copy 2 s later (a long drive)
        with open(path, "w") as f:
            for c in range(copies):
                for l in body:
                    ms = stamp_ms(l) + 2000 * c
                    f.write(f"(1700{ms // 1000:06d}.{(ms % 1000) * 1000:06d}) " + l.split(") ", 1)[1] + "\n")
        return os.path.getsize(path)

    rss = {}
    for copies in (2, 40):
        path = os.path.join(d, f"big{copies}.log")
        size = big(path, copies)
        for mode in (["--bus", "inproc", "--fast"], ["--ecu"]):
            pid = subprocess.Popen([ARGS.replay, "--log", path] + mode, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
            _, status, usage = os.wait4(pid.pid, 0)
            rss[(copies, mode[0])] = usage.ru_maxrss  # kB
            print(f"  {size / 1e6:.1f} MB log, {mode[0]}: max RSS {usage.ru_maxrss / 1024:.1f} MB")
    for mode in ("--bus", "--ecu"):
        grow = rss[(40, mode)] - rss[(2, mode)]
        check(grow < 4096, f"{mode}: {grow} kB more memory for a 20 times longer log")
    print("ok: replay streams its log")


# ---- an --out that is not a regular file -----------------------------------------------------

def drain(path, got):
    """A reader for the FIFO at path (the program opens it as a shell would, waiting for one)."""
    def read():
        with open(path, "rb") as f:
            got.append(f.read())
    t = threading.Thread(target=read, daemon=True)
    t.start()
    return t


def case_special_outputs():
    """An --out that existed and was not a regular file was replaced by one (as root, --out
    /dev/null destroyed the device). Now a character device or a FIFO is written as it is (no
    .partial, no rename; a FIFO's reader gets the bytes a file would hold), a symbolic link
    is followed (the file it names replaced, the link kept), and a socket or a block device
    is refused naming it, before anything is written. Devices made here, never the system's."""
    d = work("special_outputs")
    ref = os.path.join(d, "ref.csv")
    run([ARGS.plant, "run", "--scenario", "still", "--duration", "0.1", "--out", ref], expect=0)
    ref_road = os.path.join(d, "ref_road.csv")
    run([ARGS.plant, "road", "--scenario", "road-rough-iso-c", "--out", ref_road], expect=0)
    null = os.path.join(d, "null")
    os.mknod(null, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    hil_dir = os.path.join(d, "hil")
    os.makedirs(hil_dir)
    for n in ("bus.log", "trace.csv"):
        os.mknod(os.path.join(hil_dir, n), 0o666 | stat.S_IFCHR, os.makedev(1, 3))

    def still_null(path):
        st = os.lstat(path)
        check(stat.S_ISCHR(st.st_mode) and st.st_rdev == os.makedev(1, 3), f"{path} is no longer the device")
        check(not os.path.exists(path + ".partial"), f"{path}.partial was written")

    for argv in ([ARGS.plant, "run", "--scenario", "still", "--duration", "0.1", "--out", null],
                 [ARGS.plant, "run", "--scenario", "still", "--duration", "0.1", "--out", null + ".npy"],
                 [ARGS.plant, "road", "--scenario", "road-rough-iso-c", "--out", null]):
        if argv[-1].endswith(".npy"):
            os.mknod(argv[-1], 0o666 | stat.S_IFCHR, os.makedev(1, 3))
        run(argv, expect=0)
        still_null(argv[-1])
    run([ARGS.hil, "run", "--scenario", "bump-rear", "--duration", "0.1", "--out", hil_dir], expect=0)
    for n in ("bus.log", "trace.csv"):
        still_null(os.path.join(hil_dir, n))
    # FIFOs: the reader gets what the file would have held, the FIFO stays.
    fifo = os.path.join(d, "fifo.csv")
    for argv, want in (([ARGS.plant, "run", "--scenario", "still", "--duration", "0.1", "--out", fifo], ref),
                       ([ARGS.plant, "road", "--scenario", "road-rough-iso-c", "--out", fifo], ref_road)):
        os.mkfifo(fifo)
        got = []
        t = drain(fifo, got)
        run(argv, expect=0, timeout=60)
        t.join(30)
        check(got and got[0] == open(want, "rb").read(), f"{argv[1]}: the FIFO's reader did not get the output")
        check(stat.S_ISFIFO(os.lstat(fifo).st_mode) and not os.path.exists(fifo + ".partial"),
              f"{argv[1]}: the FIFO was replaced")
        os.remove(fifo)
    fifo_dir = os.path.join(d, "hil_fifo")
    os.makedirs(fifo_dir)
    os.mkfifo(os.path.join(fifo_dir, "trace.csv"))
    got = []
    t = drain(os.path.join(fifo_dir, "trace.csv"), got)
    run([ARGS.hil, "run", "--scenario", "bump-rear", "--duration", "0.1", "--out", fifo_dir], expect=0, timeout=60)
    t.join(30)
    check(got and len(got[0].decode().splitlines()) == 102, "hil: the FIFO's reader did not get the 101 rows")
    check(stat.S_ISFIFO(os.lstat(os.path.join(fifo_dir, "trace.csv")).st_mode), "hil: the FIFO was replaced")
    # A .npy into a FIFO cannot have its row count rewritten: refused (its reader sees EOF).
    npy_fifo = os.path.join(d, "fifo.npy")
    os.mkfifo(npy_fifo)
    got = []
    t = drain(npy_fifo, got)
    expect_bad([ARGS.plant, "run", "--scenario", "still", "--duration", "0.1", "--out", npy_fifo],
               npy_fifo, "seek")
    t.join(30)
    # Symbolic links: followed; the file named is replaced, the link stays, no partial left.
    real = write(os.path.join(d, "real.csv"), "old\n")
    for link, target in ((os.path.join(d, "link.csv"), "real.csv"),
                         (os.path.join(d, "dangling.csv"), "new.csv")):
        os.symlink(target, link)
        run([ARGS.plant, "run", "--scenario", "still", "--duration", "0.1", "--out", link], expect=0)
        check(os.path.islink(link) and os.readlink(link) == target, f"{link}: the link was replaced")
        check(open(os.path.join(d, target), "rb").read() == open(ref, "rb").read(),
              f"{link}: {target} does not hold the trace")
        check(not os.path.exists(link + ".partial") and not os.path.exists(os.path.join(d, target) + ".partial"),
              f"{link}: a partial file is left")
    check(open(real).read() != "old\n", "the link's target was not replaced")
    # A socket and a block device: refused, named, left as they are.
    sock_path = os.path.join(d, "sock")
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(sock_path)
    blk = os.path.join(d, "blk")
    os.mknod(blk, 0o600 | stat.S_IFBLK, os.makedev(7, 0))
    for path, what in ((sock_path, "is a socket"), (blk, "is a block device")):
        for cmd in ("run", "road"):
            scen = "still" if cmd == "run" else "road-rough-iso-c"
            expect_bad([ARGS.plant, cmd, "--scenario", scen, "--out", path], "option --out", path, what)
        mode = os.lstat(path).st_mode
        check(stat.S_ISSOCK(mode) or stat.S_ISBLK(mode), f"{path} was replaced")
        check(not os.path.exists(path + ".partial"), f"{path}.partial was written")
    sock.close()
    print("ok: devices and FIFOs written as they are, links followed, sockets and block devices refused")


# ---- a write that fails (file size limit) -----------------------------------------------------

def file_limit(limit):
    """preexec_fn: a file size limit of limit bytes (as ulimit -f; SIGXFSZ as the shell leaves it)."""
    def set_limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return set_limit


def npy_rows(path, row_bytes):
    """The row count in a .npy's header, checked against the bytes after it."""
    data = open(path, "rb").read()
    check(data[:6] == b"\x93NUMPY", f"{path}: not a .npy")
    (hlen,) = struct.unpack("<H", data[8:10])
    header = data[10:10 + hlen].decode("latin1")
    rows = int(header.split("'shape': (")[1].split(",")[0])
    check(len(data) - 10 - hlen == rows * row_bytes,
          f"{path}: {len(data) - 10 - hlen} bytes of data for the {rows} rows its header counts")
    return rows


def own_lines(stderr):
    """The program's own lines of stderr: under the coverage build, the file-size limit also
    stops libgcov's .gcda writes at exit, and it says so ("libgcov profiling error: ...")."""
    return [l for l in stderr.strip().splitlines() if not l.startswith("libgcov profiling error:")]


def case_write_error():
    """A write that failed (ulimit -f) left the .partial cut mid-row (14 of 28 fields), the
    message said twice, and in hil a bus.log.partial past the trace's last sample. Now the
    failed write is cut back off the file (a .npy keeps a header counting its whole rows), the
    message says it once, and the two files of hil end at the same sample; the old files stay."""
    d = work("write_error")
    limit = 300_000   # not a multiple of the 64 kB writes: the limit falls inside one
    outs = {}
    for name, argv in (("run.csv", ["run", "--scenario", "random-15hz", "--duration", "3"]),
                       ("run.npy", ["run", "--scenario", "random-15hz", "--duration", "3"]),
                       ("road.csv", ["road", "--scenario", "route"])):
        out = os.path.join(d, name)
        run([ARGS.plant] + argv + ["--out", out], expect=0)
        old = open(out, "rb").read()
        check(len(old) > limit, f"{name}: too short for the test")
        r = run([ARGS.plant] + argv + ["--out", out], expect=1, preexec_fn=file_limit(limit))
        check(open(out, "rb").read() == old, f"{name}: the old file was changed")
        said = r.stderr.count("write error: File too large")
        check(said == 1 and len(own_lines(r.stderr)) == 1,
              f"{name}: the write error is not said once on one line:\n{r.stderr}")
        check(out + ".partial" in r.stderr and "left as it was" in r.stderr, f"{name}: where the data is not said")
        part = open(out + ".partial", "rb").read()
        check(0 < len(part) <= limit, f"{name}.partial: {len(part)} bytes")
        if name.endswith(".npy"):
            rows = npy_rows(out + ".partial", 28 * 8)
            check(rows > 100, f"{name}.partial: {rows} rows")
        else:
            lines = part.decode().split("\n")
            check(lines[-1] == "", f"{name}.partial: the last row is cut: {lines[-1][:60]!r}")
            fields = len(lines[0].split(","))
            check(all(len(x.split(",")) == fields for x in lines[1:-1]), f"{name}.partial: a row is not whole")
        outs[name] = len(part)
    # hil: both files whole and at the same sample (the trace fills up first).
    hil_dir = os.path.join(d, "hil")
    r = run([ARGS.hil, "run", "--scenario", "random-15hz", "--duration", "8", "--out", hil_dir],
            expect=1, preexec_fn=file_limit(limit))
    check(r.stderr.count("File too large") == 1, f"hil: the write error is not said once:\n{r.stderr}")
    log = open(os.path.join(hil_dir, "bus.log.partial")).read()
    trace = open(os.path.join(hil_dir, "trace.csv.partial")).read()
    check(log.endswith("\n") and trace.endswith("\n"), "hil: a partial file ends mid-line")
    rows = trace.splitlines()
    check(all(len(x.split(",")) == len(rows[0].split(",")) for x in rows[1:]), "hil: a trace row is not whole")
    t_last = float(rows[-1].split(",")[0])
    last_sample = max(float(x[1:x.index(")")]) for x in log.splitlines() if " 110#" in x)
    check(abs(last_sample - t_last) < 1e-9, f"hil: the log ends at sample {last_sample}, the trace at {t_last}")
    print(f"ok: partial files of whole rows ({outs}), hil's both at t={t_last:.3f} s, said once")


# ---- a stdout that cannot be written ----------------------------------------------------------

def case_stdout_errors():
    """Programs whose stdout is their product exited 0 when it could not be written (modes,
    road, cabsusp-replay --ecu), or named the wrong error (EPIPE for ENOSPC). Now each exits 1
    with one line naming stdout and the real error: a full device (one made here, as
    /dev/full) and a closed stdout."""
    d = work("stdout_errors")
    full = os.path.join(d, "full")
    os.mknod(full, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
    hil_dir = os.path.join(d, "hil")
    run([ARGS.hil, "run", "--scenario", "bump-rear", "--duration", "0.2", "--out", hil_dir], expect=0)
    bus_log = os.path.join(hil_dir, "bus.log")
    for argv in ([ARGS.plant, "modes"],
                 [ARGS.plant, "road", "--scenario", "road-rough-iso-c", "--out", os.path.join(d, "road.csv")],
                 [ARGS.plant, "run", "--scenario", "still", "--duration", "0.1", "--out", os.path.join(d, "t.csv")],
                 [ARGS.hil, "run", "--scenario", "bump-rear", "--duration", "0.1", "--out", os.path.join(d, "h")],
                 [ARGS.replay, "--log", bus_log, "--ecu"],
                 [ARGS.replay, "--log", bus_log, "--bus", "inproc", "--fast"]):
        for how, why in (("full", "stdout: No space left on device"), ("closed", "stdout: Bad file descriptor")):
            if how == "full":
                with open(full, "w") as f:
                    r = subprocess.run(argv, stdout=f, stderr=subprocess.PIPE, text=True, check=False, timeout=120)
            else:
                r = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                   check=False, timeout=120, preexec_fn=lambda: os.close(1))
            print("$ " + " ".join(argv) + f" ({how} stdout) -> {r.returncode}\n  " + r.stderr.strip())
            check(r.returncode == 1, f"{argv[0]} {argv[1]} ({how} stdout): exit {r.returncode}, want 1")
            check(why in r.stderr and len(r.stderr.strip().splitlines()) == 1,
                  f"{argv[0]} {argv[1]} ({how} stdout): not one line saying {why!r}")
    print("ok: a stdout that cannot be written fails the program, naming stdout and why")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    for opt in ("plant", "hil", "ecu", "replay", "ctl", "loop-log", "root", "workdir"):
        ap.add_argument("--" + opt, required=True)
    ARGS = ap.parse_args()
    os.makedirs(ARGS.workdir, exist_ok=True)
    # Data files by name from the source tree, whatever the working directory.
    os.environ["CABSUSP_PLANT_DATA_DIR"] = os.path.join(ARGS.root, "plant")
    globals()["case_" + ARGS.case]()


if __name__ == "__main__":
    main()
