#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""hil_run_*: cabsusp-hil run (both nodes in one process) and cabsusp-plant hil, end to end.

usage: test_hil_run.py CASE --hil EXE --plant EXE [--replay EXE] --dbc DBC --workdir DIR

Cases (one ctest each, hil_run_<case>):
  deterministic  two lockstep runs over inproc give byte-identical bus.log and trace.csv
  protocol       ECU_CONFIG/ACK (RESULT 0) come first; every DAMPER_CMD answers the SEQ of a
                 fifth sample, right after its SENSOR frames, at t_k + 500 us; the trace's
                 i_cmd columns take each command exactly one sample after its sample
  stock          --controller stock: the plant columns equal `cabsusp-plant run --damper
                 stock` byte for byte; the ECU ran in mode off (0 mA commands); the same with
                 --road-seed on a road scenario (both programs reseed the same road)
  decode         `python -m cantools decode --single-line DBC < bus.log` decodes every line
                 (no unknown frame, no error); python-can's CanutilsLogReader reads every line
  sigint         SIGINT (and TERM, HUP, PIPE, QUIT) some 200 rows into a 60 s run: exit 1 naming the
                 signal; the bus.log and trace.csv of an earlier run in the same DIR untouched;
                 bus.log.partial and trace.csv.partial parseable up to there (every line whole)
                 and ending at the same sample
  usage          bad usage or input: exit 2 naming the option or file (the build options
                 of cabsusp-hil run, cabsusp-ecu and cabsusp-replay --ecu alike), an option
                 without its value in every program; --help: exit 0, listing only the
                 options its program takes
  check          --check: exit 2 without --out as a run; cabsusp-plant hil --check: exit 0
                 without opening the bus, 2 for a bad scenario, duration or --out, nothing
                 written; a table of accepted and refused spellings per numeric option
  replay_ecu     cabsusp-replay --log bus.log --ecu reproduces every DAMPER_CMD
  build          --kf, --endstop-zone-mm, --schedule-scale (the ECU's build-time K_F,
                 endstop zone and schedule scale; the scale on the 55 mph bump):
                 their default values give the run without them byte for byte; another
                 K_F or zone (8 mm: the 35 mph bump reaches 12 mm) changes the run (hsac);
                 --kf 2400 halves the first skyhook command of a sa run (I = F / K_F on
                 the same motion)
  scenario       --speed-mph, --sleeper-mass-kg: the scenario's own value gives the run
                 without the option byte for byte (bus.log, trace.csv); another value gives
                 the run of a copy of the file with that value written in it, and not the
                 base run; the summary names the override; bad values, a lab scenario
                 (speed), one without [sleeper] (mass) and a bump out of reach exit 2
                 naming the option
  realtime       --realtime over inproc, 2 s: exit 0, the 2001 samples spanning at least 2 s of
                 wall clock (a last sample over 50 ms late only with deadline misses counted), wall-clock
                 timestamps in order, config first, DAMPER_CMDs answer samples sent, the
                 trace whole (2001 rows); deadline misses are reported, not asserted (shared host)
"""
import argparse
import csv
import os
import re
import shutil
import signal
import subprocess
import sys
import time

LINE_RE = re.compile(r"^\(\d+\.\d{6}\) [A-Za-z0-9_.-]{1,15} [0-9A-F]{3}#([0-9A-F]{2}){0,8}$")
N_HIL_COLUMNS = 8   # i_cmd_L_mA .. diag_R after the plant's own columns (plant_node.hpp)


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def run_hil(args, out, *extra, expect=0):
    cmd = [args.hil, "run", "--out", out] + list(extra)
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    print("$ " + " ".join(cmd))
    print(r.stdout + r.stderr, end="")
    check(r.returncode == expect, f"exit {r.returncode}, want {expect}")
    return r


def read_log(path):
    frames = []
    with open(path, encoding="ascii") as f:
        for n, line in enumerate(f, 1):
            check(line.endswith("\n"), f"{path}:{n}: no newline")
            line = line.rstrip("\n")
            check(LINE_RE.match(line) is not None, f"{path}:{n}: not a candump line: {line!r}")
            ts, ifname, frame = line.split(" ")
            cid, data = frame.split("#")
            frames.append((float(ts[1:-1]), int(cid, 16), bytes.fromhex(data)))
    return frames


def read_trace(path):
    with open(path, encoding="ascii", newline="") as f:
        text = f.read()
    check(text.endswith("\n"), f"{path}: last line not whole")
    rows = list(csv.reader(text.splitlines()))
    header = rows[0]
    check(len(header) > N_HIL_COLUMNS and header[-N_HIL_COLUMNS] == "i_cmd_L_mA",
          f"{path}: header does not end in the {N_HIL_COLUMNS} HIL columns: {header}")
    for i, r in enumerate(rows[1:], 2):
        check(len(r) == len(header), f"{path}:{i}: {len(r)} columns, header has {len(header)}")
        for c in r:
            float(c)  # every cell a number
    return header, rows[1:]


def case_deterministic(args):
    a, b = os.path.join(args.workdir, "a"), os.path.join(args.workdir, "b")
    for d in (a, b):
        run_hil(args, d, "--scenario", "random-15hz", "--controller", "hsac", "--duration", "3")
    for name in ("bus.log", "trace.csv"):
        with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
            check(fa.read() == fb.read(), f"{name} differs between two runs")
    print("ok: two runs byte-identical")


def case_protocol(args):
    out = os.path.join(args.workdir, "p")
    run_hil(args, out, "--scenario", "random-15hz", "--controller", "hsac", "--duration", "1.5")
    log = read_log(os.path.join(out, "bus.log"))
    check(log[0][1] == 0x200 and log[1][1] == 0x201, "the ECU_CONFIG/ACK exchange is not first")
    check((log[1][2][0] >> 3) & 7 == 0, "ECU_CONFIG_ACK RESULT not 0")
    check(log[0][2][0] & 7 == 4, "ECU_CONFIG MODE is not hsac (4)")
    k = -1
    last_ts = 0.0
    commands = []  # (sample index, CURRENT_L, CURRENT_R)
    for i, (ts, cid, data) in enumerate(log[2:], 2):
        check(ts >= last_ts, f"line {i + 1}: timestamps go back")
        last_ts = ts
        if cid == 0x110:
            k += 1
            check(data[6] == k & 0xFF, f"line {i + 1}: SENSOR_A SEQ {data[6]}, want {k & 0xFF}")
            check(abs(ts - k * 1e-3) < 1e-9, f"line {i + 1}: sample {k} at {ts}")
        elif cid == 0x111:
            check(data[6] == k & 0xFF and log[i - 1][1] == 0x110, f"line {i + 1}: SENSOR_B out of place")
        elif cid == 0x100:
            check(k % 5 == 4, f"line {i + 1}: DAMPER_CMD after sample {k}, not a fifth sample")
            check(log[i - 1][1] == 0x111, f"line {i + 1}: DAMPER_CMD not right after the sample")
            check(data[4] == k & 0xFF, f"line {i + 1}: DAMPER_CMD SEQ {data[4]}, want {k & 0xFF}")
            check(abs(ts - (k * 1e-3 + 5e-4)) < 1e-9, f"line {i + 1}: DAMPER_CMD at {ts}")
            check(log[i + 1][1] == 0x300, f"line {i + 2}: no ECU_STATUS after the DAMPER_CMD")
            commands.append((k, data[0] | data[1] << 8, data[2] | data[3] << 8))
        elif cid != 0x300:
            fail(f"line {i + 1}: unexpected ID {cid:03X}")
    check(k == 1500 and len(commands) == 300, f"{k + 1} samples, {len(commands)} commands")
    check(any(c[1] > 0 for c in commands), "hsac never commanded a current")
    header, rows = read_trace(os.path.join(out, "trace.csv"))
    il, ir = header.index("i_cmd_L_mA"), header.index("i_cmd_R_mA")
    want_l, want_r, j = 0, 0, 0
    changes = 0
    for r, row in enumerate(rows):
        while j < len(commands) and commands[j][0] < r:  # a command applies from the next sample
            want_l, want_r = commands[j][1], commands[j][2]
            j += 1
        check(int(row[il]) == want_l and int(row[ir]) == want_r,
              f"trace row {r}: i_cmd {row[il]},{row[ir]}, want {want_l},{want_r}")
        if r > 0 and (row[il], row[ir]) != (rows[r - 1][il], rows[r - 1][ir]):
            check((r - 1) % 5 == 4, f"trace row {r}: i_cmd changes, not one sample after a control step")
            changes += 1
    check(changes > 10, f"only {changes} command changes")
    print(f"ok: config first, {len(commands)} commands answer fifth samples, {changes} changes one sample late")


def case_stock(args):
    out = os.path.join(args.workdir, "s")
    run_hil(args, out, "--scenario", "bump-rear", "--controller", "stock", "--duration", "5")
    ref = os.path.join(args.workdir, "plant_stock.csv")
    r = subprocess.run([args.plant, "run", "--scenario", "bump-rear", "--damper", "stock", "--out", ref],
                       capture_output=True, text=True, check=False)
    check(r.returncode == 0, "cabsusp-plant run failed: " + r.stderr)
    with open(ref, encoding="ascii") as f:
        want = f.read().splitlines()
    n_plant = len(want[0].split(","))   # the columns of `cabsusp-plant run`
    with open(os.path.join(out, "trace.csv"), encoding="ascii") as f:
        got = [",".join(line.split(",")[:n_plant]) for line in f.read().splitlines()]
    check(len(got[0].split(",")) == n_plant and
          len(open(os.path.join(out, "trace.csv"), encoding="ascii").readline().split(",")) ==
          n_plant + N_HIL_COLUMNS, "trace.csv: not the plant columns plus the HIL columns")
    check(len(got) == len(want) == 5002, f"{len(got)} rows vs {len(want)}")
    for i, (g, w) in enumerate(zip(got, want), 1):
        check(g == w, f"trace.csv:{i}: plant columns differ from cabsusp-plant run:\n  {g}\n  {w}")
    log = read_log(os.path.join(out, "bus.log"))
    check(log[0][2][0] & 7 == 0, "stock: the ECU is not configured in mode off")
    cmds = [d for _, cid, d in log if cid == 0x100]
    check(len(cmds) == 1000, f"stock: {len(cmds)} commands")
    for d in cmds:  # mode off: 0 mA, but for a side on its fail-safe fallback (FAILSAFE_L/R)
        check(d[5] & 7 == 0, "stock: a DAMPER_CMD not in mode off")
        for side in (0, 1):
            cur, fs = d[2 * side] | d[2 * side + 1] << 8, (d[5] >> (5 + side)) & 1
            check(cur == 0 or fs == 1, f"stock: {cur} mA on side {side} without fail-safe")
    print("ok: stock trace = cabsusp-plant run --damper stock (5002 rows)")
    seeded = os.path.join(args.workdir, "s_seed")
    run_hil(args, seeded, "--scenario", "road-rough-iso-c", "--controller", "stock",
            "--road-seed", "5", "--duration", "1")
    for seed_opt in (["--road-seed", "5"], []):
        ref = os.path.join(args.workdir, "plant_seed.csv")
        r = subprocess.run([args.plant, "run", "--scenario", "road-rough-iso-c", "--damper", "stock",
                            "--duration", "1", "--out", ref] + seed_opt,
                           capture_output=True, text=True, check=False)
        check(r.returncode == 0, "cabsusp-plant run failed: " + r.stderr)
        with open(ref, encoding="ascii") as f:
            want = f.read().splitlines()
        with open(os.path.join(seeded, "trace.csv"), encoding="ascii") as f:
            got = [",".join(line.split(",")[:len(want[0].split(","))]) for line in f.read().splitlines()]
        check((got == want) == bool(seed_opt),
              f"--road-seed 5: cabsusp-hil and cabsusp-plant run {'differ' if seed_opt else 'agree without it'}")
    print("ok: --road-seed 5 gives the same road in cabsusp-hil run and cabsusp-plant run")


def case_decode(args):
    out = os.path.join(args.workdir, "d")
    run_hil(args, out, "--scenario", "bump-rear-left", "--controller", "nj", "--bsky", "90000",
            "--vo", "10", "--duration", "1")
    path = os.path.join(out, "bus.log")
    with open(path, encoding="ascii") as f:
        lines = f.read().splitlines()
    r = subprocess.run([sys.executable, "-m", "cantools", "decode", "--single-line", args.dbc],
                       input="\n".join(lines) + "\n", capture_output=True, text=True, check=False)
    check(r.returncode == 0, "cantools decode failed: " + r.stderr)
    dec = r.stdout.splitlines()
    check(len(dec) == len(lines), f"cantools decoded {len(dec)} of {len(lines)} lines")
    names = {"200": "ECU_CONFIG", "201": "ECU_CONFIG_ACK", "110": "SENSOR_A", "111": "SENSOR_B",
             "100": "DAMPER_CMD", "300": "ECU_STATUS"}
    for line, d in zip(lines, dec):
        cid = line.split(" ")[2].split("#")[0]
        check(f" {names[cid]}(" in d and "Unknown" not in d and "rror" not in d,
              f"cantools: {line!r} -> {d!r}")
    check("BSKY: 90000" in dec[0] and "VO: 10" in dec[0], "ECU_CONFIG: " + dec[0])
    import can  # python-can, from the same venv
    msgs = list(can.io.CanutilsLogReader(path))
    check(len(msgs) == len(lines), f"python-can read {len(msgs)} of {len(lines)} frames")
    check(all(m.dlc == 8 and not m.is_extended_id for m in msgs), "python-can: odd frames")
    check(abs(msgs[-1].timestamp - 1.0) < 1e-6, f"python-can: last timestamp {msgs[-1].timestamp}")
    print(f"ok: cantools decoded and python-can read all {len(lines)} frames")


def case_sigint(args):
    # A good run first: its files must survive the interrupted runs into the same DIR.
    out = os.path.join(args.workdir, "sig")
    run_hil(args, out, "--scenario", "random-15hz", "--controller", "hsac", "--duration", "0.2")
    good = {n: open(os.path.join(out, n), "rb").read() for n in ("bus.log", "trace.csv")}
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGPIPE, signal.SIGQUIT):
        for n in ("bus.log.partial", "trace.csv.partial"):   # the last run's: not this one's
            if os.path.exists(os.path.join(out, n)):
                os.remove(os.path.join(out, n))
        p = subprocess.Popen([args.hil, "run", "--scenario", "random-15hz", "--controller", "hsac",
                              "--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # signal once the run has written a few hundred rows (whatever the host's speed)
        partial = os.path.join(out, "trace.csv.partial")
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.05)
            if os.path.exists(partial) and os.path.getsize(partial) > 200 * 300:
                break
        check(p.poll() is None, "the 60 s run ended before the signal")
        p.send_signal(sig)
        try:
            so, se = p.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            fail(f"{sig.name}: cabsusp-hil did not stop within 20 s")
        print(so + se, end="")
        check(p.returncode == 1, f"{sig.name}: exit {p.returncode}, want 1")
        check("interrupted" in se and sig.name in se and "bus.log.partial" in se,
              f"{sig.name}: no 'interrupted ... by {sig.name}' message naming the partial files")
        for n, data in good.items():
            check(open(os.path.join(out, n), "rb").read() == data, f"{sig.name}: {n} was changed")
        log = read_log(os.path.join(out, "bus.log.partial"))
        _, rows = read_trace(os.path.join(out, "trace.csv.partial"))
        check(100 < len(rows) < 60001, f"{sig.name}: {len(rows)} trace rows")
        t_last = float(rows[-1][0])
        # Both end at the same sample: the log at its frames (and the ECU's answer to it).
        last_sample = max(ts for ts, cid, _ in log if cid == 0x110)
        check(abs(last_sample - t_last) < 1e-9, f"{sig.name}: log ends at sample {last_sample}, "
                                                f"trace at {t_last}")
        check(log[-1][0] <= t_last + 0.0005 + 1e-9, f"{sig.name}: log goes beyond the trace")
        print(f"ok: {sig.name} at t={t_last:.3f} s: {len(log)} log lines, {len(rows)} rows, "
              "all whole, at the same sample; the files there before untouched")


def case_usage(args):
    def expect2(argv, what):
        r = subprocess.run(argv, capture_output=True, text=True, check=False)
        check(r.returncode == 2, f"{argv[1:]}: exit {r.returncode}, want 2\n{r.stderr}")
        check(what in r.stderr, f"{argv[1:]}: stderr does not name {what!r}:\n{r.stderr}")
    out = os.path.join(args.workdir, "u")
    h = args.hil
    expect2([h, "run", "--scenario", "no-such-scenario", "--out", out], "no-such-scenario")
    expect2([h, "run", "--scenario", "still", "--controller", "turbo", "--out", out], "--controller")
    expect2([h, "run", "--scenario", "still", "--bogus", "1", "--out", out], "--bogus")
    expect2([h, "run", "--scenario", "still", "--bsky", "50001", "--out", out], "--bsky")
    expect2([h, "run", "--scenario", "still", "--vo", "0", "--out", out], "--vo")
    expect2([h, "run", "--scenario", "still", "--kf", "99", "--out", out],
            "option --kf: 99 is outside [100, 20000]")
    expect2([h, "run", "--scenario", "still", "--kf", "20001", "--out", out], "[100, 20000]")
    expect2([h, "run", "--scenario", "still", "--kf", "1e3", "--out", out], "--kf: not an integer")
    expect2([h, "run", "--scenario", "still", "--controller", "stock", "--kf", "1200",
             "--out", out], "--kf: --controller stock")
    # plain decimals only: what strtod would also take (blanks, a sign, hex, an exponent)
    # is refused, as the integer options refuse it
    for z in ("0.999", "24.001", "15.0005", "x", "nan", " 15", "15 ", "+15", "0xF", "1.5e1",
              "15.", ".5", ""):
        expect2([h, "run", "--scenario", "still", "--endstop-zone-mm", z, "--out", out],
                "option --endstop-zone-mm: not a number of mm in [1, 24] in steps of 0.001")
    expect2([h, "run", "--scenario", "still", "--controller", "nj", "--endstop-zone-mm", "15",
             "--out", out], "--endstop-zone-mm: --controller nj")
    for x in ("-0.1", "4.01", "x", "inf", " 1.5", "+1", "0x1", "1e0", "-0", "1."):
        expect2([h, "run", "--scenario", "still", "--schedule-scale", x, "--out", out],
                "option --schedule-scale: not a number in [0, 4]")
    expect2([h, "run", "--scenario", "still", "--controller", "sa", "--schedule-scale", "1",
             "--out", out], "--schedule-scale: --controller sa")
    for opt, v in (("--kf", "1200"), ("--endstop-zone-mm", "15"), ("--schedule-scale", "1")):
        expect2([args.plant, "hil", "--scenario", "still", "--bus", "vcan0", opt, v],
                "cabsusp-plant hil: options --kf, --endstop-zone-mm and --schedule-scale: "
                "settings of the ECU node, which runs elsewhere: give them to cabsusp-ecu")
    # cabsusp-ecu and cabsusp-replay --ecu take them through the same parser
    for prog in ([args.ecu, "--bus", "vcan0"], [args.replay, "--log", out, "--ecu"]):
        expect2(prog + ["--schedule-scale", "0xF"],
                "option --schedule-scale: not a number in [0, 4]: '0xF'")
        expect2(prog + ["--endstop-zone-mm", " 15"],
                "option --endstop-zone-mm: not a number of mm in [1, 24] in steps of 0.001")
        expect2(prog + ["--kf", "99"], "option --kf: 99 is outside [100, 20000]")
        expect2(prog + ["--kf", "1200", "--kf", "1300"], "option --kf given twice")
    expect2([args.replay, "--log", out, "--kf", "1400"],
            "--kf, --endstop-zone-mm and --schedule-scale are the firmware's build: only with "
            "--ecu")
    # the scenario overrides: plain decimals (a minus for the key's own sign check), as
    # --endstop-zone-mm; cabsusp-plant hil parses them before it opens any socket
    for opt, scen in (("--speed-mph", "road-bump-35mph"), ("--sleeper-mass-kg", "road-sleeper-heavy")):
        for v in (" 35", "35 ", "+35", "0x23", "3.5e1", "35.", ".5", "--5", "nan", "inf", ""):
            for prog in ([h, "run", "--out", out], [args.plant, "hil", "--bus", "vcan0"]):
                expect2(prog + ["--scenario", scen, opt, v],
                        f"option {opt}: not a plain decimal number: '{v}'")
    expect2([args.plant, "hil", "--bus", "vcan0", "--scenario", "road-bump-35mph",
             "--speed-mph", "95"], "option --speed-mph: out of range [0, 90], got 95")
    expect2([h, "run", "--scenario", "still", "--duration", "x", "--out", out], "--duration")
    expect2([h, "run", "--scenario", "road-rough-iso-c", "--road-seed", "-1", "--out", out],
            "--road-seed")
    expect2([h, "run", "--scenario", "still", "--road-seed", "1", "--out", out], "still.toml")
    expect2([h, "run", "--scenario", "still"], "--out")
    expect2([h, "run", "--out", out], "--scenario")
    expect2([h, "run", "--scenario", "still", "--params", "no-such-set", "--out", out], "no-such-set")
    expect2([h, "frobnicate"], "frobnicate")
    expect2([h], "missing command")
    expect2([args.plant, "hil", "--scenario", "still", "--bus", "inproc"], "--bus")
    expect2([args.plant, "hil", "--bus", "vcan0"], "--scenario")
    for argv, what in (([h, "--help"], "usage: cabsusp-hil"), ([h, "run", "--help"], "--controller"),
                       ([args.plant, "hil", "--help"], "usage: cabsusp-plant hil"),
                       ([args.plant, "--help"], "cabsusp-plant hil")):
        r = subprocess.run(argv, capture_output=True, text=True, check=False)
        check(r.returncode == 0 and what in r.stdout, f"{argv[1:]}: exit {r.returncode}")
    # each --help lists only the options its program takes: cabsusp-plant hil refuses the
    # ECU node's build and --bus inproc (its ECU runs elsewhere)
    r = subprocess.run([args.plant, "hil", "--help"], capture_output=True, text=True, check=False)
    for absent in ("--kf", "--endstop-zone-mm", "--schedule-scale", "inproc", "in this process"):
        check(absent not in r.stdout, f"cabsusp-plant hil --help lists {absent!r}, which it refuses")
    check("--check" in r.stdout and "the bus is not\n                         opened" in r.stdout,
          "cabsusp-plant hil --help: --check does not say the bus is not opened")
    r = subprocess.run([h, "run", "--help"], capture_output=True, text=True, check=False)
    for present in ("--kf", "--endstop-zone-mm", "--schedule-scale", "inproc"):
        check(present in r.stdout, f"cabsusp-hil run --help does not list {present!r}")
    # an option given last without its value is named as such, in every program
    for prog, opts in (([h, "run", "--scenario", "still", "--out", out], ("--duration", "--bsky", "--kf")),
                       ([args.plant, "hil", "--bus", "vcan0", "--scenario", "still"], ("--duration", "--out")),
                       ([args.ecu, "--bus", "vcan0"], ("--kf", "--endstop-zone-mm", "--schedule-scale")),
                       ([args.ecu], ("--bus",)),
                       ([args.replay, "--log", out], ("--bus", "--max-gap", "--kf"))):
        for opt in opts:
            expect2(prog + [opt], f"option {opt} needs a value")
    print("ok: bad usage and input exit 2 naming it; --help exits 0 listing its program's options")


def case_check(args):
    """--check: what a run needs (--out too), cabsusp-plant hil's without opening the bus,
    and one number grammar for every numeric option (a table of spellings per option)."""
    h, out = args.hil, os.path.join(args.workdir, "check-out")

    def expect(argv, code, what):
        r = subprocess.run(argv, capture_output=True, text=True, check=False)
        check(r.returncode == code and what in (r.stdout if code == 0 else r.stderr),
              f"{argv[1:]}: exit {r.returncode}, want {code} with {what!r}\n{r.stdout}{r.stderr}")
    expect([h, "run", "--check", "--scenario", "still"], 2, "--out is required")
    expect([h, "run", "--check", "--scenario", "still", "--out", out], 0, "check ok")
    # no CAN here: without --check it would fail opening vcan0 (exit 1); with it nothing
    # is opened or written
    plant_hil = [args.plant, "hil", "--bus", "vcan0", "--check"]
    expect(plant_hil + ["--scenario", "still", "--out", out], 0, "check ok")
    expect(plant_hil + ["--scenario", "still"], 0, "bus vcan0 not opened")
    expect(plant_hil + ["--scenario", "no-such-scenario"], 2, "no-such-scenario")
    expect(plant_hil + ["--scenario", "still", "--duration", "11"], 2, "past the end of scenario")
    afile = os.path.join(args.workdir, "check-afile")
    with open(afile, "w", encoding="ascii") as f:
        f.write("x\n")
    expect(plant_hil + ["--scenario", "still", "--out", os.path.join(afile, "sub")], 2, "option --out")
    check(not os.path.exists(out), "--check wrote --out")
    # option, scenario, accepted spellings, refused spellings, the refusal's words: integers
    # are digits only, the rest plain decimals (a minus for the mass, an exponent for --rtol)
    ints = (" 5", "5 ", "+5", "-5", "5e0", "0x5", "5.0", "")
    table = (
        ("--bsky", "still", ("50000", "1000", "1000000"), ints + ("5e4",), "option --bsky: not an integer"),
        ("--vo", "still", ("100", "1", "10000"), ints, "option --vo: not an integer"),
        ("--kf", "still", ("1200", "100"), ints + ("1.2e3",), "option --kf: not an integer"),
        ("--timeout-ms", "still", ("2000", "1"), ints, "option --timeout-ms: not an integer"),
        ("--road-seed", "road-rough-iso-c", ("5", "0"), ints, "option --road-seed: not an integer"),
        ("--duration", "still", ("1", "1.5", "0.005", "10"),
         (" 1", "1 ", "+1", "-1", "0x1p0", "1e0", "1E0", "1.", ".5", "inf", "nan", ""),
         "option --duration: not a plain decimal"),
        ("--endstop-zone-mm", "still", ("14.5", "15", "15.000", "1"), (" 15", "+15", "0xF", "1.5e1"),
         "option --endstop-zone-mm: not a number"),
        ("--schedule-scale", "still", ("1.5", "0", "4"), (" 1", "+1", "0x1", "1e0"),
         "option --schedule-scale: not a number"),
        ("--speed-mph", "road-bump-35mph", ("35", "40.5"), (" 35", "+35", "0x23", "1e1", "3.5e1"),
         "option --speed-mph: not a plain decimal"),
        ("--sleeper-mass-kg", "road-sleeper-heavy", ("120", "-100", "0.5"), (" 120", "+120", "1.2e2", "-0x1"),
         "option --sleeper-mass-kg: not a plain decimal"),
        ("--rtol", "still", ("1e-8", "0.0001", "1e-10", "5e-4"),
         (" 1e-8", "1e-8 ", "+1e-8", "1E-8", "1e+-8", "1e", "e-8", "1.e-8", "0x1p-20", "inf", "-1e-8", ""),
         "option --rtol: not a number"),
    )
    for opt, scen, good, bad, msg in table:
        for v in good:
            expect([h, "run", "--check", "--scenario", scen, "--out", out, opt, v], 0, "check ok")
        for v in bad:
            expect([h, "run", "--check", "--scenario", scen, "--out", out, opt, v], 2, msg)
    print(f"ok: --check needs --out, cabsusp-plant hil --check opens no bus; "
          f"{sum(len(t[2]) + len(t[3]) for t in table)} spellings of {len(table)} numeric options")


def case_build(args):
    def run(name, *extra, controller="hsac", scenario="road-bump-35mph", duration="3"):
        d = os.path.join(args.workdir, name)
        run_hil(args, d, "--scenario", scenario, "--controller", controller, "--duration",
                duration, *extra)
        with open(os.path.join(d, "trace.csv"), "rb") as f:
            return f.read()
    base = run("default")
    check(run("kf1200", "--kf", "1200") == base, "--kf 1200 (the default) changed the run")
    check(run("zone15", "--endstop-zone-mm", "15.000") == base,
          "--endstop-zone-mm 15 (the default) changed the run")
    for name, extra in (("kf1600", ("--kf", "1600")), ("zone8", ("--endstop-zone-mm", "8"))):
        check(run(name, *extra) != base, f"{' '.join(extra)} did not change the run")
    # the schedule acts near the stops: the 55 mph bump
    big = run("sched-default", scenario="road-bump-55mph", duration="4")
    check(run("sched1", "--schedule-scale", "1", scenario="road-bump-55mph", duration="4")
          == big, "--schedule-scale 1 (the default) changed the run")
    for x in ("0", "4"):
        check(run("sched" + x, "--schedule-scale", x, scenario="road-bump-55mph",
                  duration="4") != big, f"--schedule-scale {x} did not change the run")
    # sa on the 3.5 Hz sine: the same motion up to the first command applied, so the first
    # non-zero command with K_F 2400 is the one with K_F 1200 halved (each rounded to 1 mA)
    first = {}
    for kf in ("1200", "2400"):
        d = os.path.join(args.workdir, "sa" + kf)
        run_hil(args, d, "--scenario", "lab-heave-3.5hz", "--params", "lab-3.5hz",
                "--controller", "sa", "--duration", "0.5", "--kf", kf)
        header, rows = read_trace(os.path.join(d, "trace.csv"))
        col = header.index("i_cmd_L_mA")
        first[kf] = next((float(r[col]), float(r[0])) for r in rows if float(r[col]) > 0)
    (i1, t1), (i2, t2) = first["1200"], first["2400"]
    check(t1 == t2 and abs(i2 - i1 / 2) <= 1.0 and 0 < i1 < 2000,
          f"first sa command: {i1} mA at {t1} s with K_F 1200, {i2} mA at {t2} s with 2400")
    print(f"ok: --kf/--endstop-zone-mm/--schedule-scale at their defaults identical; other "
          f"values change the run; first sa command {i1:.0f} mA -> {i2:.0f} mA with K_F doubled")


def case_scenario(args):
    scen_dir = os.path.join(os.path.dirname(args.dbc), "..", "plant", "scenarios")

    def run(name, scenario, *extra, duration):
        d = os.path.join(args.workdir, name)
        r = run_hil(args, d, "--scenario", scenario, "--controller", "hsac", "--duration",
                    duration, *extra)
        files = []
        for f in ("bus.log", "trace.csv"):
            with open(os.path.join(d, f), "rb") as fh:
                files.append(fh.read())
        return tuple(files), r.stdout

    def copy_with(name, line, new_line):
        # the same scenario with the value written in the file: what the option must equal
        with open(os.path.join(scen_dir, name + ".toml"), encoding="utf-8") as f:
            text = f.read()
        check(text.count(line + "\n") == 1, f"{name}.toml: no single line {line!r}")
        path = os.path.join(args.workdir, f"{name}-copy.toml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace(line + "\n", new_line + "\n"))
        return path

    for scen, opt, line, same, other, dur in (
            ("road-bump-35mph", "--speed-mph", "speed_mph = 35.0", "35", "40", "3"),
            ("road-sleeper-heavy", "--sleeper-mass-kg", "mass_kg = 120.0", "120", "0", "1")):
        base, out = run(scen + "-base", scen, duration=dur)
        check("scenario_overrides" not in out, f"{scen}: an override in the summary without one")
        got, out = run(scen + "-same", scen, opt, same, duration=dur)
        check(got == base, f"{opt} {same} (the file's value) changed the run")
        field = "scenario_overrides=" + opt[2:].replace("-", "_") + ":" + same
        check(out.rstrip("\n").endswith(" " + field), f"summary does not end in {field}: {out}")
        got, _ = run(scen + "-other", scen, opt, other, duration=dur)
        key = line.split(" = ")[0]
        ref, _ = run(scen + "-copy", copy_with(scen, line, f"{key} = {float(other)}"), duration=dur)
        check(got == ref, f"{opt} {other} differs from the file with {key} = {other}")
        check(got != base, f"{opt} {other} did not change the run")

    def expect2(argv, *what):
        r = subprocess.run([args.hil, "run"] + argv + ["--out", os.path.join(args.workdir, "u")],
                           capture_output=True, text=True, check=False)
        check(r.returncode == 2, f"{argv}: exit {r.returncode}, want 2\n{r.stderr}")
        for w in what:
            check(w in r.stderr, f"{argv}: stderr does not name {w!r}:\n{r.stderr}")
    bump, heavy = ["--scenario", "road-bump-35mph"], ["--scenario", "road-sleeper-heavy"]
    expect2(bump + ["--speed-mph", "95"], "option --speed-mph: out of range [0, 90], got 95",
            "(it replaces ", "road-bump-35mph.toml:input.speed_mph)")
    expect2(bump + ["--speed-mph", "-1"], "option --speed-mph: must be >= 0")
    for v in ("x", "", "nan", "inf", "40mph"):
        expect2(bump + ["--speed-mph", v], f"option --speed-mph: not a plain decimal number: '{v}'")
    expect2(bump + ["--speed-mph", "0"], "option --speed-mph: the tractor never moves")
    # 1 mph for 6 s: 2.7 m, the bump is at 20 m
    expect2(bump + ["--speed-mph", "1"], "road-bump-35mph.toml:road.bump[0].at_m: at 20 m",
            "(with option --speed-mph for input.speed_mph)")
    expect2(bump + ["--speed-mph", "30", "--speed-mph", "40"], "option --speed-mph given twice")
    expect2(["--scenario", "lab-heave-3.5hz", "--params", "lab-3.5hz", "--speed-mph", "30"],
            "option --speed-mph: ", "lab-heave-3.5hz.toml is a sine scenario (input.kind), "
            "not a road one")
    expect2(heavy + ["--sleeper-mass-kg", "2001"],
            "option --sleeper-mass-kg: out of range [-500, 2000], got 2001",
            "road-sleeper-heavy.toml:sleeper.mass_kg)")
    expect2(heavy + ["--sleeper-mass-kg", "1e"],
            "option --sleeper-mass-kg: not a plain decimal number: '1e'")
    # an error in a key the speed does not touch is the file's alone
    noisy = os.path.join(args.workdir, "road-bump-noisy.toml")
    with open(os.path.join(scen_dir, "road-bump-35mph.toml"), encoding="utf-8") as f:
        text = f.read()
    with open(noisy, "w", encoding="utf-8") as f:
        f.write(text + "\n[sensor]\nnoise_rms_mv = -1.0\nnoise_seed = 1\n")
    r = subprocess.run([args.hil, "run", "--scenario", noisy, "--speed-mph", "40", "--out",
                        os.path.join(args.workdir, "u")], capture_output=True, text=True, check=False)
    check(r.returncode == 2 and "road-bump-noisy.toml:sensor.noise_rms_mv: must be >= 0" in r.stderr
          and "--speed-mph" not in r.stderr, f"unrelated key blamed on the option:\n{r.stderr}")
    expect2(bump + ["--sleeper-mass-kg", "100"], "option --sleeper-mass-kg: ",
            "road-bump-35mph.toml has no [sleeper] table")
    # the model's check of the load (positive mass and inertia with the params' cab) names
    # the scenario key, or the option that set it: -500 kg at (3, 1.5, 2) m leaves the
    # 1702 kg table-3.2 cab a mass matrix with a negative eigenvalue (about -3617 kg m^2)
    far = copy_with("road-sleeper-heavy", "x_m = -0.8\ny_m = 0.2\nz_m = 0.3",
                    "x_m = 3.0\ny_m = 1.5\nz_m = 2.0")
    expect2(["--scenario", far, "--sleeper-mass-kg", "-500"], "option --sleeper-mass-kg: sleeper "
            "load: -500", "without positive mass or inertia with params table-3.2 (it replaces ",
            "-copy.toml:sleeper.mass_kg)")
    farm = copy_with("road-sleeper-heavy", "mass_kg = 120.0\nx_m = -0.8\ny_m = 0.2\nz_m = 0.3",
                     "mass_kg = -500.0\nx_m = 3.0\ny_m = 1.5\nz_m = 2.0")
    expect2(["--scenario", farm], "-copy.toml:sleeper.mass_kg: sleeper load: -500")
    r = subprocess.run([args.hil, "run", "--check", "--out", os.path.join(args.workdir, "scen-check")]
                       + heavy + ["--speed-mph", "50", "--sleeper-mass-kg", "80"],
                       capture_output=True, text=True, check=False)
    check(r.returncode == 0 and r.stdout.rstrip("\n").endswith(
        "scenario_overrides=speed_mph:50,sleeper_mass_kg:80"), f"--check: {r.stdout}{r.stderr}")
    print("ok: --speed-mph/--sleeper-mass-kg: the file's value identical, another value the "
          "run of the file with it; bad values and scenarios refused naming the option")


def case_replay_ecu(args):
    out = os.path.join(args.workdir, "r")
    run_hil(args, out, "--scenario", "random-15hz", "--controller", "hsac", "--duration", "10")
    r = subprocess.run([args.replay, "--log", os.path.join(out, "bus.log"), "--ecu"],
                       capture_output=True, text=True, check=False)
    print(r.stdout + r.stderr, end="")
    check(r.returncode == 0, f"cabsusp-replay --ecu: exit {r.returncode}")
    n = sum(1 for _, cid, _ in read_log(os.path.join(out, "bus.log")) if cid == 0x100)
    check(n == 2000 and f"{n} compared, 0 differ" in r.stdout, f"replay did not compare all {n} commands")
    print(f"ok: cabsusp-replay --ecu reproduces all {n} DAMPER_CMDs")


def case_realtime(args):
    out = os.path.join(args.workdir, "rt")
    t0 = time.monotonic()
    r = run_hil(args, out, "--scenario", "random-15hz", "--controller", "hsac", "--realtime",
                "--duration", "2")
    wall = time.monotonic() - t0
    check(" realtime " in r.stdout and "rtt_median_us=" in r.stdout, "summary line")
    # The summary prints a count only when it is not 0 (ecu_deadline_misses is another one).
    m = re.search(r"(?<![\w.])deadline_misses=(\d+)", r.stdout)
    misses = int(m[1]) if m else 0
    wall_s = float(re.search(r"(?<![\w.])wall_s=([0-9.]+)", r.stdout)[1])
    check(1.99 <= wall_s <= wall, f"reported wall_s={wall_s} against {wall:.3f} s measured")
    log = read_log(os.path.join(out, "bus.log"))
    check(log[0][1] == 0x200 and log[1][1] == 0x201, "the ECU_CONFIG/ACK exchange is not first")
    check(all(b[0] >= a[0] for a, b in zip(log, log[1:])), "wall-clock timestamps go back")
    # Paced to the wall clock: sample k is due k ms after the start and never goes out
    # before, so the run lasts at least 2 s and its 2001 samples span about 2 s (less only
    # by a late first sample). A loaded host (a coverage build beside a long test) may send
    # the last ones late; then the summary must count deadline misses.
    stamps = [t for t, cid, _ in log if cid == 0x110]
    span = stamps[-1] - stamps[0]
    check(log[0][0] > 1.6e9 and 1.9 <= span <= wall,
          f"samples span {span:.4f} s in a {wall:.3f} s run: not paced to the wall clock")
    check(span <= 2.05 or misses > 0,
          f"the last sample {1e3 * (span - 2.0):.0f} ms late, no deadline miss reported")
    seqs = [d[6] for _, cid, d in log if cid == 0x110]
    check(len(seqs) == 2001 and seqs[:300] == list(range(256)) + list(range(44)), "samples")
    # Each DAMPER_CMD answers the latest sample sent with its 8-bit SEQ: unwrapped against
    # the samples sent so far, so a stall of the ECU thread longer than 128 ms (a loaded
    # host) is a gap, not a command out of order.
    cmds, n_sent = [], 0
    for _, cid, d in log:
        if cid == 0x111:
            check(d[6] == n_sent % 256, f"SENSOR_B {n_sent} has SEQ {d[6]}")
            n_sent += 1
        elif cid == 0x100 and n_sent:  # the ECU's own clock and phase: it answers a sample sent
            back = (n_sent - 1 - d[4]) % 256
            check(back < n_sent, f"DAMPER_CMD answers SEQ {d[4]}, never sent")
            cmds.append(n_sent - 1 - back)
    # How many of the 400 control steps make it depends on the machine's load (deadline
    # misses are counted, not failed: speed is a benchmark's business, not a test's); that
    # the ECU answers on its own clock, in order, is the behaviour.
    check(len(cmds) > 0, "no DAMPER_CMD in 2 s of real time")
    check(all(b >= a for a, b in zip(cmds, cmds[1:])), "commands out of order")
    _, rows = read_trace(os.path.join(out, "trace.csv"))
    check(len(rows) == 2001, f"{len(rows)} trace rows")
    print(f"ok: real time 2 s in {wall:.2f} s wall, {len(cmds)} commands")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--hil", required=True)
    ap.add_argument("--plant", required=True)
    ap.add_argument("--replay")
    ap.add_argument("--ecu")
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--workdir", required=True)
    args = ap.parse_args()
    args.workdir = os.path.join(args.workdir, args.case)
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    globals()["case_" + args.case](args)


if __name__ == "__main__":
    main()
