#!/usr/bin/env python3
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
import shutil
import signal
import subprocess
import sys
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
                            ("bump-rear", 5.0, ("5.5", "1e6")),
                            ("route", 90.0, ("90.5",)),
                            ("lab-heave-3.5hz", 20.0, ("21",))):
        for p in past:
            expect_bad([ARGS.hil, "run", "--scenario", scen, "--duration", p, "--out", hil_out],
                       "--duration", "past the end of scenario " + scen, f"duration_s = {dur:g} s")
            expect_bad([ARGS.plant, "hil", "--bus", "vcan0", "--scenario", scen, "--duration", p,
                        "--out", hil_out], "past the end of scenario " + scen)
            expect_bad([ARGS.plant, "run", "--scenario", scen, "--duration", p, "--out",
                        os.path.join(d, "t.csv")], "--duration")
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
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(1.0)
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
    (cabsusp-plant run), negative, NaN or not numbers: exit 2 naming --duration."""
    d = work("duration_zero")
    out = os.path.join(d, "o")
    for v in ("0", "0.0", "-0", "0.0001", "0.004", "-1", "nan", "inf", "-inf", "1e-300", "",
              "5x", "0x10"):
        expect_bad([ARGS.hil, "run", "--scenario", "still", "--duration", v, "--out", out], "--duration")
        expect_bad([ARGS.plant, "hil", "--bus", "vcan0", "--scenario", "still", "--duration", v],
                   "--duration")
    for v in ("0", "-0", "0.0001", "-1", "nan", "inf", ""):
        expect_bad([ARGS.plant, "run", "--scenario", "still", "--duration", v, "--out",
                    os.path.join(d, "t.csv")], "--duration")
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
    same sample; while a run goes they never differ by more than one control period."""
    d = work("signals")
    out = os.path.join(d, "hil")
    sigs = (signal.SIGHUP, signal.SIGPIPE, signal.SIGQUIT, signal.SIGUSR1, signal.SIGUSR2,
            signal.SIGALRM, signal.SIGINT, signal.SIGTERM, signal.SIGXCPU, signal.SIGRTMIN + 2)
    for sig in sigs:
        name = (f"SIGRTMIN+{sig - signal.SIGRTMIN}" if signal.SIGRTMIN <= sig <= signal.SIGRTMAX
                else signal.Signals(sig).name)
        p = subprocess.Popen([ARGS.hil, "run", "--scenario", "random-15hz", "--out", out],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # While it runs, as another program reads them: the log (written out first), the
        # trace, the log again; the trace must lie within one control period (5 ms) behind
        # the first look at the log and never ahead of the second.
        lag = []
        t_end = time.monotonic() + 1.0
        while time.monotonic() < t_end:
            time.sleep(0.05)
            try:
                log1 = last_sample_s(tail(os.path.join(out, "bus.log.partial")))
                rows = tail(os.path.join(out, "trace.csv.partial"))
                log2 = last_sample_s(tail(os.path.join(out, "bus.log.partial")))
            except FileNotFoundError:
                continue
            # (a write in progress can show half a row to a reader: only whole rows count)
            tr = last_row_s(rows[:rows.rfind("\n") + 1])
            if None in (log1, log2, tr):
                continue
            check(log1 - 0.005 - 1e-9 <= tr <= log2 + 1e-9,
                  f"signal {sig}: trace at {tr} s, log at {log1}..{log2} s while running")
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
        check(len(lag) > 3, f"signal {name}: the files were not seen while running")
        print(f"ok: {name}: stopped at {t_trace:.3f} s, both files whole at the same sample; "
              f"{len(lag)} looks while running, the trace within 5 ms of the log")
    # cabsusp-plant run: the same signals, whole rows.
    trace = os.path.join(d, "t.csv")
    for sig in (signal.SIGHUP, signal.SIGPIPE, signal.SIGQUIT, signal.SIGTERM):
        p = subprocess.Popen([ARGS.plant, "run", "--scenario", "random-15hz", "--out", trace],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(0.8)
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
        (variant("change", "route", "start_s = 79.0", "start_s = 90.0"), "road.speed_change[3].start_s"),
        (variant("turn", "route", "start_s = 50.0", "start_s = 95.0"), "road.turn[0].start_s"),
        (variant("iso", "route", "from_m = 620.0", "from_m = 1.0e5"), "road.iso8608[1].from_m"),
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
    # One level is created.
    run([ARGS.hil, "run", "--scenario", "still", "--duration", "0.1", "--out",
         os.path.join(d, "new") + "/"], expect=0)
    check(os.path.isfile(os.path.join(d, "new", "trace.csv")), "the last level was not created")
    print("ok: --out creates only its last level")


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
