# SPDX-License-Identifier: Apache-2.0
"""Section 6, loop: cabsusp-hil run over the in-process bus, real-time factor and round trip."""
import os
import shutil

from ..command import MeasurementError, key_values, last_line, need_file, number, run_cmd
from ..figures import median_of, repeat, same_value, spread
from ..inputs import PARAMS, RUN_SECONDS, VARIANTS
from ..markdown import Section, code, failed, table

TITLE = "6. Closed loop, in-process bus (cabsusp-hil run)"
HIL_HEADER = ["bus", "mode", "simulated s", "real-time factor, median (min–max)",
              "RTT median µs (median of runs)", "RTT p99 µs (median of runs)", "command"]
LOCKSTEP_NOTE = ("Lockstep (the plant waits for each DAMPER_CMD): the real-time factor is "
                 "simulated s per wall s. RTT: wall time from sending SENSOR_B of each 5th "
                 "sample to receiving its DAMPER_CMD.")


def parse_hil(out, where):
    """rtf, RTT median and p99 (µs), simulated s and lockstep of a cabsusp-hil summary."""
    lines = [ln.strip() for ln in out.splitlines() if ln.strip().startswith("cabsusp-hil: ok")]
    if not lines:
        raise MeasurementError(f"{where}: no 'cabsusp-hil: ok ...' summary line "
                               f"(last line: {last_line(out)!r})")
    kv = key_values(lines[-1], where)
    res = {k: number(kv, k, where)
           for k in ("sim_s", "wall_s", "rtf", "rtt_median_us", "rtt_p99_us")}
    res["lockstep"] = " lockstep " in f" {lines[-1]} "
    return res


def describe_hil(r):
    return f"rtf {r['rtf']:g}, RTT median {r['rtt_median_us']:g} µs, p99 {r['rtt_p99_us']:g} µs"


def hil_row(runs, where_label, shown):
    sim_s = same_value([f"{r['sim_s']:g}" for r in runs])
    mode = "lockstep" if all(r["lockstep"] for r in runs) else "not lockstep"
    return [where_label, mode, sim_s, spread([r["rtf"] for r in runs], 2),
            median_of([r["rtt_median_us"] for r in runs]),
            median_of([r["rtt_p99_us"] for r in runs]), code(shown)]


def measure(ctx):
    hil = need_file(os.path.join(ctx.build, "hil", "cabsusp-hil"), "cabsusp-hil")
    out_dir = os.path.join(ctx.tmp, "loop")
    rows, failures = [], []
    for integrator, fmt in VARIANTS:
        argv = [hil, "run", "--scenario", "route", "--params", PARAMS, "--controller", "hsac",
                "--bus", "inproc", "--duration", f"{RUN_SECONDS:g}", "--integrator", integrator,
                "--trace-format", fmt, "--out", out_dir]
        where = ctx.show(argv)

        def run_once():
            out, _, _ = run_cmd(ctx, argv)
            shutil.rmtree(out_dir, ignore_errors=True)
            return parse_hil(out, where)

        label = f"inproc, {integrator}, {fmt}"
        try:
            rows.append(hil_row(repeat(f"loop {label} route/hsac", ctx.runs, run_once,
                                       describe_hil), label, where))
        except MeasurementError as e:
            rows.append([label, failed(str(e)), "", "", "", "", code(where)])
            failures.append(f"loop {label}: {e}")
    return Section(TITLE, table(HIL_HEADER, rows) + [
        "", f"Runs: {ctx.runs}. bus.log and the trace written (csv / npy: `--trace-format`); "
        "lockstep over inproc runs the ECU on the plant's thread. " + LOCKSTEP_NOTE], failures)
