# SPDX-License-Identifier: Apache-2.0
"""The ride report (docs/design.md §8): scenarios x controller configurations through
the closed loop (`cabsusp-hil run`), the per-run metrics of tools/ride (run_metrics), and
OUT/summary.csv, OUT/README.md (tables like Marcu's (2009) Tables 7.5-7.7, Marcu's own
figure beside ours) and one PNG per scenario (rear-cab acceleration, time and Welch PSD).

    tools/ride-report [--matrix full|demo] [--scenarios A,B] [--controllers C,D]
                      [--params P] [--out DIR] [--jobs N] [--duration S] [--bus B]
                      [--keep-traces] [--road-seeds LIST] [--scheduler ADDR]
    tools/ride-report --calibration [--road-seeds LIST] [--out DIR] [--jobs N]
                      (no --duration: Marcu's figures are of whole runs)

--road-seeds LIST (1-10, 1,2,5) runs each scenario with ISO 8608 components once per
`--road-seed` (the others once, with a note); summary.csv has a road_seed column, the
report the median and the worst over the road seeds (tools/ride/seeds.py). --calibration runs
stock on route (table-3.2) over road seeds 1-10 (or --road-seeds) and prints the table
against Marcu (2009) Tables 7.6/7.7, also OUT/calibration.md and .csv
(tools/ride/calibration.py). A malformed seed list exits 2, as does a comma list
(--scenarios, --controllers, --params) that is empty, has an empty item ('a,') or an
item twice, and an empty --out, --bus, --build or --scheduler.

The runs go to the run engine (tools/ride/engine.py, dask.distributed): a LocalCluster of
--jobs workers by default, or an existing cluster with --scheduler tcp://HOST:PORT or
--scheduler-file FILE; a run that fails is tried once more (tools/ride/README.md "Sweeps").

Every scenario and parameter set is checked first (`cabsusp-hil run --check`: the files,
the model, --duration against each scenario's duration_s): bad input exits 2 before
anything is written. The report is written in OUT/partial/ and replaces the one in OUT
(runs/, summary.csv, README.md, PNGs) only when every run succeeded; OUT is created if
missing (its parent must exist).

Exit status: 0 ok; 1 a run failed (named, with the tail of its stderr; OUT is left as it
was, the report of the runs that worked is in OUT/partial) or a signal stopped it (OUT left
as it was); 2 bad usage or bad input (unknown scenario, params or configuration, a bad
file, --duration past a scenario's end or under 0.007 s, the shortest trace the metrics
take: 8 samples of 1 ms, named), nothing written.
"""

import argparse
import concurrent.futures as cf
import csv
import errno
import functools
import math
import os
import shutil
import signal
import subprocess
import sys
import time
import tomllib

import numpy as np

from . import calibration, engine, metrics, seeds

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENARIO_DIR = os.path.join(ROOT, "plant", "scenarios")
PARAMS_DIR = os.path.join(ROOT, "plant", "params")
MARCU_FIGURES = os.path.join(HERE, "marcu_figures.toml")

# name -> (controller, b_sky N*s/m, V_o mm/s, label); the order is the report's (stock first)
CONFIGS = {
    "stock": ("stock", None, None, "stock damper (passive)"),
    "off": ("off", None, None, "MR off (0 A)"),
    "on": ("on", None, None, "MR on (1 A)"),
    "sa": ("sa", 50000, None, "skyhook, b_sky 50 000"),
    "nj10": ("nj", 50000, 10, "no-jerk V_o 10, b_sky 50 000"),
    "nj100": ("nj", 50000, 100, "no-jerk V_o 100, b_sky 50 000"),
    "nj1000": ("nj", 50000, 1000, "no-jerk V_o 1000, b_sky 50 000"),
    "nj10-90k": ("nj", 90000, 10, "no-jerk V_o 10, b_sky 90 000"),
    "nj100-90k": ("nj", 90000, 100, "no-jerk V_o 100, b_sky 90 000"),
    "nj1000-90k": ("nj", 90000, 1000, "no-jerk V_o 1000, b_sky 90 000"),
    "hsac": ("hsac", 50000, 100, "HSAC (no-jerk V_o 100, b_sky 50 000 nominal)"),
}
# a controller kind named on --controllers stands for all its configurations; the kinds
# are stock and the firmware's modes (ecu_config.modes(), the DBC's MODE table: the ctest
# hil_mode_list checks that each mode has a configuration here and nothing else does)
KINDS = {kind: [n for n, c in CONFIGS.items() if c[0] == kind]
         for kind in dict.fromkeys(c[0] for c in CONFIGS.values())}

# docs/design.md §8: the lab sines and random on the lab cab, the road on the default cab
LAB_SCENARIOS = [f"lab-{p}-{f}hz" for p in ("heave", "roll") for f in ("3", "3.5", "4", "4.5", "7")]
LAB_SCENARIOS.insert(2, "lab-heave-3.5hz-6.5mm")
LAB_SCENARIOS.append("random-15hz")
ROAD_SCENARIOS = ["road-highway-iso-a", "road-rough-iso-c", "road-rough-iso-d",
                  "road-bump-35mph", "road-bump-35mph-left", "road-bump-35mph-right",
                  "road-bump-55mph", "road-bump-55mph-left", "road-bump-55mph-right",
                  "road-turn-left-25mph", "road-turn-right-25mph", "road-crowned",
                  "road-sleeper-heavy", "road-sleeper-light", "road-braking", "route",
                  "route-events"]
MATRICES = {
    "full": [(s, None, list(CONFIGS)) for s in LAB_SCENARIOS + ROAD_SCENARIOS],
    "demo": [("route", "table-3.2", ["stock", "nj100", "hsac"]),
             ("route-events", "table-3.2", ["stock", "hsac"]),
             ("lab-heave-3.5hz-6.5mm", "lab-3.5hz", ["stock", "on", "sa", "nj10", "hsac"])],
}

ADC_CHANNELS = ("adc_llv", "adc_rlv", "adc_vrel_l", "adc_vrel_r", "adc_acc_l", "adc_acc_r")
ADC_WHAT = {"adc_llv": "LVDT L (±50 mm)", "adc_rlv": "LVDT R (±50 mm)",
            "adc_vrel_l": "v_rel L (±1 m/s)", "adc_vrel_r": "v_rel R (±1 m/s)",
            "adc_acc_l": "accelerometer L (±1 g)", "adc_acc_r": "accelerometer R (±1 g)"}
ADC_RAIL = 65535
# ECU_STATUS DIAG bit "accelerometer over range" (FAILSAFE_DIAG_OVERRANGE_ACC): the side
# stays on its controller; every other bit is a fault or a recovery (fail-safe)
DIAG_OVERRANGE_ACC = 0x008


# cabsusp-hil traces one row per 1 ms sample (hil/README.md, "Lockstep"): the shortest
# --duration whose trace the metrics take (run_metrics: a PSD per channel)
HIL_SAMPLE_S = 0.001
MIN_DURATION_S = (metrics.PSD_MIN_SAMPLES - 1) * HIL_SAMPLE_S


def duration_error(value):
    """What is wrong with a --duration / run.duration_s of `value` s, or None."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
            math.isfinite(value) and value > 0):
        return "a number of seconds > 0"
    if value < MIN_DURATION_S - 1e-12:
        return (f"{value:g} s is too short: at least {MIN_DURATION_S:g} s (the metrics need "
                f"{metrics.PSD_MIN_SAMPLES} samples of {HIL_SAMPLE_S * 1e3:g} ms)")
    return None


class UsageError(Exception):
    pass


def utf8_text(path, data, error=UsageError):
    """The bytes of the file at path as text; error("PATH:LINE: not UTF-8 ...") if they
    are not UTF-8 (every file the ride tools read is)."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise error(f"{path}:{line}: not UTF-8 (byte 0x{data[e.start]:02X})") from None


def read_text(path, error=UsageError):
    """The file at path as UTF-8 text (newlines as they are, as csv wants them)."""
    with open(path, "rb") as f:
        return utf8_text(path, f.read(), error)


def default_params(scenario):
    return "lab-3.5hz" if scenario.startswith(("lab-", "random-")) else "table-3.2"


def _exists(name, folder):
    return os.path.isfile(name) or os.path.isfile(os.path.join(folder, name + ".toml"))


def _scenario_path(name):
    return name if os.path.isfile(name) else os.path.join(SCENARIO_DIR, name + ".toml")


def scenario_name(s):
    b = os.path.basename(s)
    return b[:-5] if b.endswith(".toml") else b


def expand_configs(names):
    out = []
    for n in names:
        if n in CONFIGS:
            out.append(n)
        elif n in KINDS:
            out.extend(KINDS[n])
        else:
            raise UsageError(f"unknown controller configuration {n!r} (one of "
                             f"{', '.join(CONFIGS)}, or a kind: {', '.join(sorted(KINDS))})")
    return list(dict.fromkeys(out))


def build_matrix(matrix, scenarios=None, controllers=None, params=None):
    """[(scenario, params, config)] in report order; UsageError on unknown names."""
    if matrix not in MATRICES:
        raise UsageError(f"unknown matrix {matrix!r} (full or demo)")
    base = MATRICES[matrix]
    if scenarios:
        known = {s: (p, c) for s, p, c in base}
        base = [(s, *known.get(s, (None, list(CONFIGS)))) for s in scenarios]
    cfg = expand_configs(controllers) if controllers else None
    plist = params if params else None
    runs = []
    for s, p, cs in base:
        if not _exists(s, SCENARIO_DIR):
            raise UsageError(f"unknown scenario {s!r} (no {s} and no "
                             f"plant/scenarios/{s}.toml)")
        for pp in (plist or [p or default_params(scenario_name(s))]):
            if not _exists(pp, PARAMS_DIR):
                raise UsageError(f"unknown params {pp!r} (no plant/params/{pp}.toml)")
            for c in (cfg or cs):
                runs.append((s, pp, c))
    seen = {}
    for s, pp, c in runs:   # the names are the run's key and its folder
        k = (scenario_name(s), scenario_name(pp), c)
        if k in seen:
            raise UsageError(f"scenario {s!r} on params {pp!r} and scenario "
                             f"{seen[k][0]!r} on params {seen[k][1]!r} share the run "
                             f"{k[0]}__{k[1]}__{c}: give each scenario and params once, "
                             "under names of their own")
        seen[k] = (s, pp)
    return runs


def run_dir(out, scenario, params, config, seed=None):
    tail = "" if seed is None else f"__seed{seed}"
    return os.path.join(out, "runs",
                        f"{scenario_name(scenario)}__{scenario_name(params)}__{config}{tail}")


def hil_command(hil, scenario, params, config, bus, duration, seed=None):
    """cabsusp-hil run ... of one run, without --out (the engine's scratch directory)."""
    controller, bsky, vo, _ = CONFIGS[config]
    cmd = [hil, "run", "--scenario", _scenario_path(scenario), "--params", params,
           "--controller", controller, "--bus", bus]
    if seed is not None:
        cmd += ["--road-seed", str(seed)]
    if bsky is not None:
        cmd += ["--bsky", str(bsky)]
    if vo is not None:
        cmd += ["--vo", str(vo)]
    if duration is not None:
        cmd += ["--duration", f"{duration:g}"]
    return cmd


def extra_metrics(tr):
    """What the report adds to run_metrics: sensor clipping, fail-safe, HSAC multipliers."""
    fs = tr.fs_hz
    out = {}
    for ch in ADC_CHANNELS:
        if tr.has(ch):
            x = tr[ch]
            out[f"clip.{ch}"] = int(np.count_nonzero((x <= 0) | (x >= ADC_RAIL)))
    for side in ("L", "R"):
        if tr.has(f"diag_{side}"):
            diag = tr[f"diag_{side}"].astype(np.int64)
            fault = diag & ~DIAG_OVERRANGE_ACC
            over = (diag & DIAG_OVERRANGE_ACC) != 0
            out[f"failsafe.{side}.time_s"] = float(np.count_nonzero(fault) / fs)
            out[f"failsafe.{side}.diag_bits"] = int(np.bitwise_or.reduce(fault))
            # over range: a flag of the firmware, not a fault (firmware/include/sigcond.h)
            out[f"overrange.{side}.time_s"] = float(np.count_nonzero(over) / fs)
            out[f"overrange.{side}.events"] = int(np.count_nonzero(np.diff(
                np.concatenate(([0], over.astype(np.int8)))) == 1))
        for m in ("m_mean", "m_peak"):
            if tr.has(f"{m}_{side}"):
                out[f"hsac.{m}_{side}.max"] = float(np.max(tr[f"{m}_{side}"]))
    out["displacement.peak_abs_m"] = float(max(np.max(np.abs(tr["d_L_m"])),
                                               np.max(np.abs(tr["d_R_m"]))))
    return out


def plot_data(tr, scenario):
    """Rear-cab acceleration for the figure: a time window and the Welch PSD to 30 Hz."""
    t = tr.t_s
    fs = tr.fs_hz
    if scenario_name(scenario).startswith("lab-") and t[-1] > 3:
        sel = t >= t[-1] - 2.0               # last 2 s of a sine: the steady state
        step = 1
    else:
        sel = np.ones_like(t, dtype=bool)
        step = max(1, int(round(fs / 200)))  # 200 Hz is plenty on paper
    d = {"t": t[sel][::step]}
    for name in ("a_L_mps2", "a_R_mps2"):
        d[name] = tr[name][sel][::step]
        f, p = metrics.welch_psd(tr[name], fs)
        keep = f <= 30.0
        d["f"] = f[keep]
        d["psd_" + name] = p[keep]
    return d


def run_post(tr, scenario):
    """Engine post-processing on the worker: the metrics and the figure's data."""
    m = metrics.flatten(metrics.run_metrics(tr))
    m.update(extra_metrics(tr))
    return {"metrics": m, "plot": plot_data(tr, scenario)}


def run_task(hil, scenario, params, config, out, bus, duration, keep, seed):
    """(key, cmd, timeout_s, keep_dir, post, post_arg) for engine.Engine.run."""
    rdir = run_dir(out, scenario, params, config, seed)
    cmd = hil_command(hil, scenario, params, config, bus, duration, seed)
    return (os.path.basename(rdir), cmd, None, os.path.abspath(rdir) if keep else None,
            run_post, scenario)


# --- the report -----------------------------------------------------------------------

def _fmt(v, nd=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if isinstance(v, int):
        return str(v)
    text = f"{v:.{nd}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


# column: (header, metric key, scale, decimals, better) ; better: 'min' | 'absmin' | None
def _accel_cols(ch, short):
    k = f"accel.{ch}."
    return [(f"{short} RMS", k + "rms_mps2", 1, 3, "min"),
            (f"{short} peak+", k + "peak_pos_mps2", 1, 2, "min"),
            (f"{short} peak−", k + "peak_neg_mps2", 1, 2, "absmin"),
            (f"{short} a_w", k + "wrms_mps2", 1, 3, "min"),
            (f"{short} VDV", k + "vdv_mps175", 1, 2, "min")]


TABLES = [
    ("Rear-cab vertical acceleration (m/s²; a_w Wk-weighted, VDV m/s^1.75) — "
     "Marcu (2009) Table 7.6",
     _accel_cols("a_L_mps2", "L") + _accel_cols("a_R_mps2", "R")),
    ("B-post acceleration (m/s²; a_w: x, y Wd, z Wk) — Marcu (2009) Table 7.5",
     [c for ch, s in (("a_bpost_x_mps2", "x"), ("a_bpost_y_mps2", "y"), ("a_bpost_z_mps2", "z"))
      for c in _accel_cols(ch, s) if "VDV" not in c[0]]),
    ("Relative displacement (mm) — Marcu (2009) Table 7.7",
     [(f"{s} {h}", f"displacement.d_{s}_m.{k}", 1e3, 2, b)
      for s in ("L", "R") for h, k, b in (("mean", "mean_m", None), ("RMS", "rms_m", "min"),
                                          ("peak+", "peak_pos_m", "min"),
                                          ("peak−", "peak_neg_m", "absmin"))]),
    ("Bump stops, endstop zone (|d| ≥ 15 mm), current",
     [(f"{s} {h}", f"dampers.{s}.{k}", sc, nd, b) for s in ("L", "R")
      for h, k, sc, nd, b in (("impacts", "bump_impacts", 1, 0, "min"),
                              ("peak F N", "bump_peak_force_n", 1, 0, "min"),
                              ("endstop s", "endstop_time_s", 1, 2, "min"),
                              ("mean I A", "current_mean_a", 1, 2, None),
                              ("at 2 A s", "saturation_time_s", 1, 2, None))]),
]


def change_pct(x, base):
    """100 (x / base - 1), x against base in percent; None where there is nothing to
    compare with: a base of 0 (a run that did not move, e.g. a bump not reached in a short
    --duration) or a value that is not a finite number."""
    nums = [v for v in (x, base) if isinstance(v, (int, float)) and math.isfinite(v)]
    if len(nums) < 2 or base == 0:
        return None
    return 100.0 * (x / base - 1.0)


def _pct(v, fmt="+.1f"):
    return "n/a" if v is None else f"{v:{fmt}} %"


def _best(values, better):
    vals = [v for v in values if isinstance(v, (int, float)) and math.isfinite(v)]
    if not vals or better is None:
        return None
    if better == "min":
        return min(vals)
    return min(vals, key=abs)


def md_table(rows, cols):
    head = "| config | " + " | ".join(c[0] for c in cols) + " |"
    sep = "|---|" + "---:|" * len(cols)
    out = [head, sep]
    bests = []
    for _, key, sc, nd, better in cols:
        vals = [r["metrics"].get(key) for r in rows]
        vals = [v * sc if isinstance(v, (int, float)) else v for v in vals]
        b = _best(vals, better)
        bests.append(None if b is None else round(b, nd))
    for r in rows:
        cells = []
        for (_, key, sc, nd, _), b in zip(cols, bests):
            v = r["metrics"].get(key)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                v = v * sc
                text = _fmt(int(round(v)) if nd == 0 else float(v), nd)
                if b is not None and math.isfinite(v) and round(v, nd) == b \
                        and len(rows) > 1:
                    text = f"**{text}**"
            else:
                text = "–"
            cells.append(text)
        out.append(f"| {r['config']} | " + " | ".join(cells) + " |")
    return out


def clipping_lines(rows):
    lines = []
    for r in rows:
        m = r["metrics"]
        clipped = [(ch, m.get(f"clip.{ch}", 0)) for ch in ADC_CHANNELS if m.get(f"clip.{ch}", 0)]
        fs = [s for s in ("L", "R") if m.get(f"failsafe.{s}.time_s", 0) > 0]
        if clipped:
            over = [s for s in ("L", "R") if m.get(f"overrange.{s}.events", 0) > 0]
            fs_text = ("; the ECU flagged accelerometer over-range on " + ", ".join(
                f"{s} {m[f'overrange.{s}.events']} times ({m[f'overrange.{s}.time_s']:.3f} s)"
                for s in over)) if over else ""
            fs_text += ("; the ECU was in fail-safe on " + ", ".join(
                f"{s} for {m[f'failsafe.{s}.time_s']:.2f} s (diag bits "
                f"{m[f'failsafe.{s}.diag_bits']})" for s in fs)) if fs else ""
            lines.append(f"- **{r['config']}: sensor clipped** — " + ", ".join(
                f"{ADC_WHAT[ch]} {n} samples ({n / m['fs_hz']:.3f} s)" for ch, n in clipped)
                + fs_text + ". Values from the plant's true acceleration; the controller "
                "saw the clipped signal.")
        elif fs:
            lines.append(f"- {r['config']}: fail-safe " + ", ".join(
                f"{s} {m[f'failsafe.{s}.time_s']:.2f} s (diag {m[f'failsafe.{s}.diag_bits']})"
                for s in fs) + " without a clipped channel.")
    return lines


@functools.cache
def load_marcu():
    """marcu_figures.toml; UsageError naming it if it cannot be read (checked before any
    run: the report and the calibration need it at the end)."""
    try:
        return tomllib.loads(read_text(MARCU_FIGURES))
    except OSError as e:
        raise UsageError(f"{MARCU_FIGURES}: cannot read: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise UsageError(f"{MARCU_FIGURES}: not TOML: {e}") from None


def marcu_lines(scen, rows, marcu):
    """Marcu's figure for this experiment and ours beside it, with the ratio."""
    by = {r["config"]: r["metrics"] for r in rows}
    out = []
    lr = marcu["lab_resonance"]
    if scen in lr["scenarios"]:
        lo, hi = lr["reduction_pct_low"], lr["reduction_pct_high"]
        mid = 0.5 * (lo + hi)
        out.append(f"Marcu (2009) {lr['source']}: {lr['claim']} — a cut of {lo:g}–{hi:g} % "
                   f"against MR on (1 A).")
        base = by.get(lr["baseline"])
        if base is None:
            out.append("- (no MR-on run in this report to compare with)")
        else:
            out.append("")
            out.append("| config | rear-cab RMS L m/s² | cut vs MR on | Marcu "
                       "| ours/Marcu (vs 45 %) | peak abs(d) mm, vs MR on |")
            out.append("|---|---:|---:|---:|---:|---:|")
            b = base["accel.a_L_mps2.rms_mps2"]
            for c in lr["controllers"]:
                if c not in by:
                    continue
                v = by[c]["accel.a_L_mps2.rms_mps2"]
                change = change_pct(v, b)
                cut = None if change is None else -change
                dd = by[c]["displacement.peak_abs_m"] * 1e3
                db = base["displacement.peak_abs_m"] * 1e3
                ratio = "n/a" if cut is None else f"{cut / mid:.2f}"
                out.append(f"| {c} | {v:.3f} | {_pct(cut, '.1f')} | {lo:g}–{hi:g} % | "
                           f"{ratio} | {dd:.1f} vs {db:.1f} |")
    for key in ("lab_above", "lab_random"):
        s = marcu[key]
        if scen in s["scenarios"]:
            out.append(f"Marcu (2009) {s['source']}: {s['claim']}.")
            if "on" in by:
                b = by["on"]["accel.a_L_mps2.rms_mps2"]
                parts = [f"{c} {_pct(change_pct(by[c]['accel.a_L_mps2.rms_mps2'], b))}"
                         for c in ("off", "stock", "sa", "nj10", "nj100", "hsac") if c in by]
                out.append(f"- Ours, rear-cab RMS L against MR on: {', '.join(parts)}.")
    for key in ("bump_35mph", "bump_55mph", "turns"):
        s = marcu.get(key)
        if not s or scen not in s["scenarios"]:
            continue
        out.append(f"Marcu (2009) {s['source']}: {s['claim']}.")
        if "peak_abs_d_mm" in s:
            ref = s["peak_abs_d_mm"]
            parts = [f"{c} {by[c]['displacement.peak_abs_m'] * 1e3:.1f} mm "
                     f"(ratio {by[c]['displacement.peak_abs_m'] * 1e3 / ref:.2f})" if ref else
                     f"{c} {by[c]['displacement.peak_abs_m'] * 1e3:.1f} mm (ratio n/a)"
                     for c in s["peak_abs_d_configs"] if c in by]
            if parts:
                out.append(f"- Marcu (2009): at most {ref:g} mm of stroke; ours, peak abs(d): "
                           + ", ".join(parts) + ".")
        parts = [f"{c} {1e3 * m['displacement.peak_abs_m']:.1f} mm, "
                 f"{m['dampers.L.bump_impacts'] + m['dampers.R.bump_impacts']} impacts"
                 for c, m in by.items()]
        out.append("- Ours, peak abs(d) and bump-stop impacts: " + "; ".join(parts) + ".")
    for key in ("table_7_5", "table_7_6", "table_7_7"):
        t = marcu[key]
        if scen not in t["scenarios"]:
            continue
        cm = t["unit"] == "cm"
        out.append("")
        out.append(f"Marcu (2009) {t['source']}, beside ours (ratio ours/Marcu; Marcu's run "
                   f"is the whole road test, ours the `{scen}` scenario):")
        out.append("")
        u = "cm" if cm else "m/s²"
        out.append(f"| channel | config | RMS ours | Marcu | ratio | peak+ ours | Marcu | ratio "
                   f"| peak− ours | Marcu | ratio |  ({u})")
        out.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for ch, cfgs in t.items():
            if not isinstance(cfgs, dict):
                continue
            for c, vals in cfgs.items():
                if c not in by:
                    continue
                m = by[c]
                if cm:
                    pre = f"displacement.{ch}."
                    ours = [m[pre + "rms_m"] * 100, m[pre + "peak_pos_m"] * 100,
                            m[pre + "peak_neg_m"] * 100]
                else:
                    pre = f"accel.{ch}."
                    ours = [m[pre + "rms_mps2"], m[pre + "peak_pos_mps2"],
                            m[pre + "peak_neg_mps2"]]
                cells = []
                for o, s in zip(ours, vals):
                    cells += [f"{o:.2f}", f"{s:.2f}", f"{o / s:.2f}" if s else "n/a"]
                out.append(f"| {ch} | {c} | " + " | ".join(cells) + " |")
    return out


def plot_scenario(job):
    """One figure per scenario: rear-cab acceleration L/R, time traces and PSDs. job:
    (scenario, params, road seed, [(config, plot_data)]); returns (file name, PNG bytes)
    (an engine task: the figure is drawn where the cluster has room, written here)."""
    import io
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scen, params, seed, curves = job
    fig, ax = plt.subplots(2, 2, figsize=(12, 7))
    for c, d in curves:
        style = dict(lw=1.6, color="k") if c == "stock" else dict(lw=0.9)
        for j, name in enumerate(("a_L_mps2", "a_R_mps2")):
            ax[0, j].plot(d["t"], d[name], label=c, **style)
            ax[1, j].semilogy(d["f"], d["psd_" + name], label=c, **style)
    for j, side in enumerate(("left", "right")):
        ax[0, j].set_title(f"rear-cab vertical acceleration, {side}")
        ax[0, j].set_xlabel("t (s)")
        ax[0, j].set_ylabel("m/s²")
        ax[1, j].set_xlabel("f (Hz)")
        ax[1, j].set_ylabel("PSD (m/s²)²/Hz")
        ax[1, j].set_xlim(0, 30)
        for a in ax[:, j]:
            a.grid(True, alpha=0.3)
    for j in range(2):
        lo, hi = ax[1, j].get_ylim()
        ax[1, j].set_ylim(max(lo, hi * 1e-9), hi)
    if ax[0, 0].lines:
        ax[0, 0].legend(fontsize=7, ncol=2)
    on_seed = "" if seed is None else f", road seed {seed}"
    fig.suptitle(f"{scen} on {params}{on_seed}: stock against each controller "
                 "(Welch, 4.096 s Hann)")
    fig.tight_layout()
    name = f"{scen}__{params}.png"
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    plt.close(fig)
    return name, buf.getvalue()


def csv_rows(results):
    keys = []
    for r in results:
        for k in r["metrics"]:
            if k not in keys:
                keys.append(k)
    keys = [k for k in keys if k != "file"]
    head = ["scenario", "params", "controller", "config", "bsky_nspm", "vo_mmps", "road_seed",
            "wall_s"] + keys
    rows = []
    for r in results:
        controller, bsky, vo, _ = CONFIGS[r["config"]]
        seed = r.get("road_seed")
        row = [r["scenario"], r["params"], controller, r["config"],
               "" if bsky is None else bsky, "" if vo is None else vo,
               "" if seed is None else seed, f"{r['wall_s']:.2f}"]
        for k in keys:
            v = r["metrics"].get(k, "")
            row.append(f"{v:.6g}" if isinstance(v, float) else v)
        rows.append(row)
    return head, rows


HEADLINE_COLS = [("RMS a_L", "accel.a_L_mps2.rms_mps2", 1, 3, "min"),
                 ("RMS a_R", "accel.a_R_mps2.rms_mps2", 1, 3, "min"),
                 ("a_w L (Wk)", "accel.a_L_mps2.wrms_mps2", 1, 3, "min"),
                 ("VDV L", "accel.a_L_mps2.vdv_mps175", 1, 2, "min"),
                 ("B-post a_v", "bpost_total.av_mps2", 1, 3, "min"),
                 ("peak abs(d) mm", "displacement.peak_abs_m", 1e3, 1, "min"),
                 ("impacts L+R", "impacts", 1, 0, "min"),
                 ("mean I L A", "dampers.L.current_mean_a", 1, 2, None)]


def headline(groups):
    """Short Markdown table per scenario (the demo's stdout and the README's top)."""
    out = []
    for (scen, params), rows in groups.items():
        for r in rows:
            m = r["metrics"]
            m.setdefault("impacts", m["dampers.L.bump_impacts"] + m["dampers.R.bump_impacts"])
        out.append(f"**{scen}** on {params} ({rows[0]['metrics']['duration_s']:.0f} s)")
        out.append("")
        out += md_table(rows, HEADLINE_COLS)
        base = next((r for r in rows if r["config"] == ("on" if scen.startswith("lab-")
                                                          else "stock")), None)
        if base is not None:
            b = base["metrics"]["accel.a_L_mps2.rms_mps2"]
            parts = [f"{r['config']} "
                     f"{_pct(change_pct(r['metrics']['accel.a_L_mps2.rms_mps2'], b))}"
                     for r in rows if r is not base]
            out.append("")
            out.append(f"Rear-cab RMS L against {base['config']}: " + ", ".join(parts) + ".")
        out.append("")
    return out


def _directions():
    """Every ranked column of the report: metric -> 'min' | 'absmin' (the worst seed)."""
    d = {k: b for _, cols in TABLES for _, k, _, _, b in cols if b}
    d.update({k: b for _, k, _, _, b in HEADLINE_COLS if b})
    return d


def seed_sweep(results):
    """Runs over road seeds -> (one result per scenario/params/config holding the median
    of every metric over its seeds, the seeds.aggregate records)."""
    for r in results:
        m = r["metrics"]
        m["impacts"] = m["dampers.L.bump_impacts"] + m["dampers.R.bump_impacts"]
    aggs = seeds.aggregate(results, _directions())
    med = [{"scenario": a["scenario"], "params": a["params"], "config": a["config"],
            "metrics": a["median"]} for a in aggs]
    return med, aggs


def seed_headline(groups, aggs):
    """The headline over road seeds: per scenario the median table and the worst one."""
    out = []
    for key, rows in groups.items():
        ag = [a for a in aggs if (a["scenario"], a["params"]) == key]
        sd = sorted(s for s in ag[0]["seeds"] if s is not None)
        part = headline({key: rows})
        if sd:
            part[0] += f", median over road seeds {seeds.format_seed_list(sd)}"
            worst = [{"config": a["config"], "metrics": a["worst"]} for a in ag]
            part += [f"Worst over the {len(sd)} seeds (largest RMS, peak, impacts; peak− "
                     "farthest from zero):", ""] + md_table(worst, HEADLINE_COLS) + [""]
        else:
            part[0] += ", one run: no ISO 8608 component to reseed"
        out += part
    return out


def write_report(out, results, matrix_desc, wall_s, bus, figures):
    marcu = load_marcu()
    head, rows = csv_rows(results)
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(rows)
    n_runs = len(results)
    aggs = None
    if any(r.get("road_seed") is not None for r in results):
        results, aggs = seed_sweep(results)
    groups = {}
    for r in results:
        groups.setdefault((r["scenario"], r["params"]), []).append(r)
    md = ["# Ride report", "",
          f"{n_runs} closed-loop runs ({matrix_desc}) through `cabsusp-hil run` "
          f"(firmware ECU node + plant node, lockstep, bus `{bus}`), {wall_s:.0f} s wall "
          f"on {os.cpu_count()} cores. Written by `tools/ride-report`; metrics by "
          "`tools/ride` (run_metrics: ISO 2631-1 Wk/Wd, VDV, Welch PSD). Every row: "
          "`summary.csv`.", "",
          "Configurations: " + "; ".join(f"`{n}` {CONFIGS[n][3]}" for n in CONFIGS
                                        if any(r["config"] == n for r in results)) + ".", "",
          "Bold: the best value in the column (smallest RMS, peak, a_w, VDV, impacts, force, "
          "time; peak− closest to zero); means and currents are not ranked. Peaks and RMS "
          "are of the plant's true signals (Marcu's accelerometers clipped at ±1 g; "
          "where ours did, it is said below the tables).", "",
          *(["Road seeds: every scenario with ISO 8608 components ran once per seed "
             "(`--road-seed`); the tables give the median over the seeds, the headline also "
             "the worst; `summary.csv` has every run (`road_seed`).", ""] if aggs else []),
          "## Headline", ""]
    top = seed_headline(groups, aggs) if aggs else headline(groups)
    md += top
    for (scen, params), rs in groups.items():
        md += [f"## {scen} on {params}", ""]
        fig = figures.get((scen, params))
        if fig:
            md += [f"![{scen}]({fig})", ""]
        sl = marcu_lines(scen, rs, marcu)
        if sl:
            md += sl + [""]
        else:
            md += ["Marcu (2009) gives no figure for this experiment.", ""]
        for title, cols in TABLES:
            md += [f"### {title}", ""] + md_table(rs, cols) + [""]
        cl = clipping_lines(rs)
        md += (["Sensor clipping:", ""] + cl if cl else
               ["No sensor channel clipped (ADC rails never reached)."]) + [""]
    with open(os.path.join(out, "README.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    return top


def progress(done, total, failed, t0, last):
    line = (f"ride-report: {done}/{total} runs, {failed} failed, "
            f"{time.monotonic() - t0:.0f} s — {last}")
    if sys.stderr.isatty():
        sys.stderr.write("\r\033[K" + line)
        if done == total:
            sys.stderr.write("\n")
    else:
        sys.stderr.write(line + "\n")
    sys.stderr.flush()


DEFAULT_BUILD = os.path.join(ROOT, "build", "host")


def _executable(path):
    return os.path.isfile(path) and os.access(path, os.X_OK)


def find_hil(build, error=UsageError):
    """The cabsusp-hil to run: BUILD/hil/cabsusp-hil of an explicit --build, else
    $CABSUSP_HIL when it is set, else build/host's. error(...) naming where it looked
    when that one is not an executable file (no fallback to another binary: a run of
    the wrong build is worse than none)."""
    if build is not None:
        cand = os.path.join(build, "hil", "cabsusp-hil")
        if not _executable(cand):
            raise error(f"--build {build}: no cabsusp-hil in {build}/hil (build first: "
                        "make build)")
        return cand
    env = os.environ.get("CABSUSP_HIL")
    if env is not None:
        if not _executable(env):
            raise error(f"$CABSUSP_HIL {env!r}: not an executable file (unset it to use "
                        "build/host, or give --build)")
        return env
    cand = os.path.join(DEFAULT_BUILD, "hil", "cabsusp-hil")
    if not _executable(cand):
        raise error(f"no cabsusp-hil in {DEFAULT_BUILD}/hil (build first: make build; or "
                    "--build DIR, $CABSUSP_HIL)")
    return cand


def write_stdout(prog, text, lost="output lost"):
    """text on stdout, flushed. True, or False after one line on stderr: 'PROG: stdout:
    what (LOST)' when stdout is closed, a full device or a closed pipe (the caller exits
    1; stdout is dropped, so that nothing fails again at exit)."""
    try:
        if sys.stdout is None:   # started with stdout closed
            raise OSError(errno.EBADF, "closed")
        sys.stdout.write(text)
        sys.stdout.flush()
        return True
    except OSError as e:
        sys.stdout = None
        print(f"{prog}: stdout: {e.strerror or e} ({lost})", file=sys.stderr)
        return False


class Parser(argparse.ArgumentParser):
    """argparse, its --help through write_stdout: a help that cannot be written exits 1
    (argparse itself would drop it and exit 0); no abbreviated options (the checks on the
    options given, twice or together, read their full names)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, allow_abbrev=False, **kwargs)

    def print_help(self, file=None):
        if file is not None:
            return super().print_help(file)
        if not write_stdout(self.prog, self.format_help(), "help lost"):
            self.exit(1)
        return None


def usage_exit(e):
    """The exit status of argparse's SystemExit: 0 --help, 1 a help not written, else 2."""
    return e.code if e.code in (0, 1) else 0 if e.code is None else 2


def split_list(option, text):
    """A comma list option -> [item], or None when the option is not given. UsageError on
    an empty list, an empty item ('a,', 'a,,b') or an item given twice: each would
    otherwise stand for something not asked (the whole matrix, a run twice)."""
    if text is None:
        return None
    items = [x.strip() for x in text.split(",")]
    if not any(items):
        raise UsageError(f"{option}: empty list")
    if not all(items):
        raise UsageError(f"{option} {text!r}: an empty item")
    twice = next((x for i, x in enumerate(items) if x in items[:i]), None)
    if twice is not None:
        raise UsageError(f"{option}: {twice!r} given twice")
    return items


def nonempty(option, text):
    """An option's value that names something: UsageError if it is empty."""
    if text is not None and not text.strip():
        raise UsageError(f"{option}: empty")
    return text


def parse_args(argv):
    paras = __doc__.split("\n\n")
    ap = Parser(prog="ride-report", description=paras[0], epilog="\n\n".join(paras[2:]),
                formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--matrix", default="full", help="full (default) or demo")
    ap.add_argument("--scenarios", help="comma list: names in plant/scenarios or paths")
    ap.add_argument("--controllers", help="comma list of configurations: " + ", ".join(CONFIGS)
                    + " (or a kind: " + ", ".join(KINDS) + ")")
    ap.add_argument("--params", help="comma list; default lab-3.5hz for lab-*/random-*, "
                    "table-3.2 for the road")
    ap.add_argument("--out", default="report", help="output folder (default report; created "
                    "if missing, its parent must exist)")
    engine.add_arguments(ap)
    ap.add_argument("--duration", type=float, help="simulated seconds per run (override; at "
                    f"least {MIN_DURATION_S:g} s: the metrics need "
                    f"{metrics.PSD_MIN_SAMPLES} samples)")
    ap.add_argument("--bus", default="inproc", help="inproc (default), vcan0 where the "
                    "kernel has it (runs one at a time: one bus), or auto")
    ap.add_argument("--build", help="host build tree holding hil/cabsusp-hil (default: "
                    "$CABSUSP_HIL if set, else build/host)")
    ap.add_argument("--keep-traces", action="store_true",
                    help="keep every run's trace.npy and bus.log under OUT/runs/")
    ap.add_argument("--quiet", action="store_true", help="no headline on stdout")
    ap.add_argument("--road-seeds", metavar="LIST",
                    help="run every scenario once per road seed (cabsusp-hil --road-seed), "
                    "e.g. 1-10 or 1,2,5; scenarios without ISO 8608 components run once; "
                    "the report gives the median and the worst over the seeds")
    ap.add_argument("--calibration", action="store_true",
                    help="the model's calibration: stock on route (table-3.2) over the road "
                    "seeds (default 1-10) against Marcu (2009) Tables 7.6/7.7, the table on "
                    "stdout and in OUT/calibration.md, OUT/calibration.csv")

    return ap.parse_args(argv)


class Stopped(BaseException):
    """A signal asked ride-report to stop (a BaseException, as KeyboardInterrupt: library
    code that catches Exception, e.g. around a Dask future, must not swallow it)."""


def _stop(signum, _frame):
    raise Stopped(signal.Signals(signum).name)


# Every signal that would end ride-report: it stops, leaves OUT as it was and says where
# the runs done so far are.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGPIPE,
                signal.SIGUSR1, signal.SIGUSR2, signal.SIGALRM)


def catch_stop_signals():
    """Every STOP_SIGNALS raises Stopped from now on; returns the handlers it replaced."""
    return {sig: signal.signal(sig, _stop) for sig in STOP_SIGNALS}


def restore_signals(previous):
    """Put back the handlers catch_stop_signals() replaced."""
    for sig, handler in previous.items():
        signal.signal(sig, handler)


def write_row_whole(f, writer, cells):
    """One CSV row on disk (flushed and synced) before a stop signal may act."""
    old = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    try:
        writer.writerow(cells)
        f.flush()
        os.fsync(f.fileno())
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def check_runs(hil, runs, duration, jobs, out):
    """Everything cabsusp-hil can check before a run (files, the model, --duration against
    each scenario), once per scenario and parameter set, before anything is written; OUT
    (checked by check_out) as the --out a run needs. UsageError with cabsusp-hil's own
    message on the first refusal."""
    pairs = list(dict.fromkeys((s, p) for s, p, _ in runs))

    def one(pair):
        s, p = pair
        cmd = [hil, "run", "--check", "--scenario", _scenario_path(s), "--params", p, "--out", out]
        if duration is not None:
            cmd += ["--duration", f"{duration:g}"]
        r = subprocess.run(cmd, capture_output=True, text=True, errors="replace")
        return pair, r

    with cf.ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
        for (s, p), r in ex.map(one, pairs):
            if r.returncode != 0:
                first = next((l for l in r.stderr.splitlines() if l.strip()), "")
                raise UsageError(f"scenario {scenario_name(s)} on params {p}: "
                                 f"{first.removeprefix('cabsusp-hil: ')}")


def check_out(out):
    """OUT: an existing directory, or one to create in an existing parent (only the last
    level is created)."""
    if os.path.isdir(out):
        return
    if os.path.exists(out):
        raise UsageError(f"--out {out}: exists and is not a directory")
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        raise UsageError(f"--out {out}: parent directory {parent} does not exist "
                         "(only the last level is created)")


def publish(staging, out):
    """Replace the report in OUT with the one in staging: the old runs/, PNGs, summary.csv
    and README.md go, the new ones take their names (each file by one rename)."""
    old_runs = os.path.join(out, "runs")
    new_runs = os.path.join(staging, "runs")
    if os.path.isdir(old_runs):
        trash = os.path.join(out, ".runs.old")
        shutil.rmtree(trash, ignore_errors=True)
        os.replace(old_runs, trash)
        shutil.rmtree(trash, ignore_errors=True)
    if os.path.isdir(new_runs):
        os.replace(new_runs, old_runs)
    fresh = set(os.listdir(staging))
    for f in os.listdir(out):
        if (f.endswith(".png") or f in calibration.FILES) and f not in fresh:
            os.remove(os.path.join(out, f))
    for f in fresh:
        os.replace(os.path.join(staging, f), os.path.join(out, f))
    os.rmdir(staging)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    given = [t.split("=")[0] for t in argv if t.startswith("--")]
    twice = sorted({t for t in given if given.count(t) > 1})
    if twice:   # argparse would let the last one win without a word
        print(f"ride-report: option {twice[0]} given twice", file=sys.stderr)
        return 2
    try:
        a = parse_args(argv)
    except SystemExit as e:      # argparse: --help 0, bad option 2
        return usage_exit(e)
    previous = {}
    try:
        for opt, v in (("--out", a.out), ("--bus", a.bus), ("--build", a.build),
                       ("--matrix", a.matrix), ("--scheduler", a.scheduler),
                       ("--scheduler-file", a.scheduler_file)):
            nonempty(opt, v)
        cal = load_marcu()["calibration"] if a.calibration else None
        if cal:
            # --duration too: Marcu's figures are of whole runs, a shorter one is no
            # calibration
            mixed = [o for o in ("--matrix", "--scenarios", "--controllers", "--params",
                                 "--duration") if o in given]
            if mixed:
                raise UsageError(f"--calibration runs {cal['config']} on {cal['scenario']} "
                                 f"({cal['params']}); it takes no {mixed[0]}")
            runs = build_matrix("full", [cal["scenario"]], [cal["config"]], [cal["params"]])
        else:
            runs = build_matrix(a.matrix, split_list("--scenarios", a.scenarios),
                                split_list("--controllers", a.controllers),
                                split_list("--params", a.params))
        seed_list = None
        if a.road_seeds is not None or cal:
            try:
                seed_list = seeds.parse_seed_list(a.road_seeds if a.road_seeds is not None
                                                  else cal["road_seeds"])
            except seeds.SeedListError as e:
                raise UsageError(f"--road-seeds: {e}") from None
        if engine.jobs_error(a.jobs):
            raise UsageError(engine.jobs_error(a.jobs))
        if a.duration is not None and duration_error(a.duration):
            raise UsageError(f"--duration: {duration_error(a.duration)}")
        bus = a.bus
        if bus == "auto":
            bus = "vcan0" if os.path.exists("/sys/class/net/vcan0") else "inproc"
        if bus != "inproc" and not os.path.exists(f"/sys/class/net/{bus}"):
            raise UsageError(f"--bus {bus}: no such interface on this kernel (use inproc)")
        check_out(a.out)
        hil = find_hil(a.build)
        check_runs(hil, runs, a.duration, a.jobs, a.out)
        jobs = a.jobs if bus == "inproc" else 1   # two runs on one vcan would hear each other
        # the handlers first: a signal while the cluster starts closes what it started
        previous = catch_stop_signals()
        eng = engine.Engine(jobs, a.scheduler, a.scheduler_file).start()
    except (engine.EngineError, UsageError, Stopped) as e:
        restore_signals(previous)
        if isinstance(e, Stopped):
            print(f"\nride-report: stopped by {e} before any run: {a.out} is left as it was",
                  file=sys.stderr)
            return 1
        print(f"ride-report: {e}", file=sys.stderr)
        return 2
    results, failed = {}, []
    staging = os.path.join(a.out, "partial")
    try:
        per_seed = [None]
        if seed_list:
            fixed = sorted({scenario_name(s) for s, _, _ in runs
                            if not seeds.has_iso_components(_scenario_path(s))})
            for name in fixed:
                print(f"ride-report: note: {name} has no ISO 8608 component: one run on its "
                      "file's road, not one per road seed", file=sys.stderr)
            per_seed = seed_list
        runs = [(s, p, c, sd) for s, p, c in runs
                for sd in (per_seed if seeds.has_iso_components(_scenario_path(s)) else [None])]
        out = a.out
        os.makedirs(out, exist_ok=True)
        # The new report is written in OUT/partial and takes the place of the old one only
        # when every run succeeded: a failed or stopped report leaves OUT as it was.
        shutil.rmtree(staging, ignore_errors=True)
        os.makedirs(staging)
        t0 = time.monotonic()
        work = [(s, p, c, sd) for s, p, c, sd in runs]
        tasks = [run_task(hil, s, p, c, staging, bus, a.duration, a.keep_traces, sd)
                 for s, p, c, sd in work]
        index = {t[0]: i for i, t in enumerate(tasks)}
        with eng:
            for key, res in eng.run(tasks):
                s, p, c, sd = work[index[key]]
                r = {"scenario": scenario_name(s), "params": scenario_name(p), "config": c,
                     "road_seed": sd, "cmd": res["cmd"], "wall_s": res["wall_s"],
                     "returncode": res["returncode"], "stderr": res["stderr"],
                     "summary": res["summary"]}
                rdir = run_dir(staging, s, p, c, sd)
                os.makedirs(rdir, exist_ok=True)   # also for a failed run: it ran
                if res["returncode"] == 0:
                    r["metrics"] = res["data"]["metrics"]
                    r["plot"] = res["data"]["plot"]
                    npz = os.path.join(rdir, "plot.npz")
                    try:
                        np.savez_compressed(npz, **r["plot"])
                    except OSError as e:   # e.g. a full disk: what is written stays
                        print(f"\nride-report: {npz}: cannot write: {e.strerror}; {a.out} "
                              f"is left as it was; the {len(results)} runs done so far are "
                              f"in {staging}/runs", file=sys.stderr)
                        return 1
                results[index[key]] = r
                if r["returncode"] != 0:
                    failed.append(r)
                seed_tag = "" if sd is None else f"/seed {sd}"
                progress(len(results), len(work), len(failed), t0,
                         f"{r['scenario']}/{r['params']}/{c}{seed_tag}"
                         + (" FAILED" if r["returncode"] else f" {r['wall_s']:.1f} s"))
            ok = [results[i] for i in range(len(work)) if results[i]["returncode"] == 0]
            groups = {}
            for r in ok:   # the figure: the first seed's runs
                g = groups.setdefault((r["scenario"], r["params"]),
                                      {"seed": r["road_seed"], "curves": []})
                if r["road_seed"] == g["seed"]:
                    g["curves"].append((r["config"], r.pop("plot")))
                else:
                    r.pop("plot")
            figures = {}
            pj = [(s, p, g["seed"], g["curves"]) for (s, p), g in groups.items()]
            for (s, p, _, _), (name, png) in zip(pj, eng.map(plot_scenario, pj)):
                with open(os.path.join(staging, name), "wb") as f:
                    f.write(png)
                figures[(s, p)] = name
        wall = time.monotonic() - t0
        desc = ("--calibration" if cal else f"matrix {a.matrix}") + (
            f", --duration {a.duration:g} s" if a.duration else "") + (
            f", road seeds {seeds.format_seed_list(sorted(seed_list))}" if seed_list else "")
        head = write_report(staging, ok, desc, wall, bus, figures) if ok else []
        if cal and ok and not failed:
            head = calibration.write(staging, ok, load_marcu())
        if not failed:
            publish(staging, out)
    except Stopped as e:
        print(f"\nride-report: stopped by {e}: {a.out} is left as it was; the {len(results)} "
              f"runs done so far are in {staging}/runs", file=sys.stderr)
        return 1
    finally:
        eng.close()   # a no-op after `with eng`; a signal before it: the cluster too
        restore_signals(previous)
    where = out if not failed else staging
    stdout_lost = False   # stdout could not be written
    if not a.quiet:
        extra = f", {where}/calibration.md, {where}/calibration.csv" if cal else ""
        if not write_stdout("ride-report", "\n".join(head) + "\n"
                            f"ride-report: {len(ok)} runs in {wall:.1f} s -> {where}/README.md, "
                            f"{where}/summary.csv, {len(figures)} PNG{extra}\n",
                            f"the headline is lost; {where} is written"):
            stdout_lost = True
    for r in failed:
        tail = "\n".join(r["stderr"].strip().splitlines()[-8:])
        seed = "" if r["road_seed"] is None else f" road seed {r['road_seed']}"
        print(f"ride-report: run FAILED: {r['scenario']} --params {r['params']} "
              f"config {r['config']}{seed} (exit {r['returncode']}): {' '.join(r['cmd'])}\n"
              f"{tail}", file=sys.stderr)
    if failed:
        print(f"ride-report: {len(failed)} of {len(work)} runs failed: {out} is left as it "
              f"was; the report of the {len(ok)} that ran is in {staging}", file=sys.stderr)
    return 1 if failed or stdout_lost else 0
