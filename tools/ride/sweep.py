# SPDX-License-Identifier: Apache-2.0
"""ride-sweep — a sweep file (TOML) of axes expanded to closed-loop runs on the run engine
(dask.distributed), results written as they come, resumable, and a summary per
configuration. See tools/ride/README.md ("Sweeps").

    tools/ride-sweep SWEEP.toml --out DIR [--jobs N | --scheduler tcp://HOST:PORT |
                     --scheduler-file F] [--keep-traces] [--build DIR] [--quiet]

The sweep file:

    [run]                            # optional
    duration_s = 2.0                 # --duration of every run (default: the scenario's;
                                     # at least 0.007: the metrics need 8 samples)
    timeout_s = 600                  # per run (default 3600): past it the run fails
    [axes]
    scenarios = ["road-bump-35mph", "route"]   # names in plant/scenarios or paths
    params = ["table-3.2"]           # optional: lab-3.5hz for lab-*/random-*, else table-3.2
    controllers = ["stock", "hsac"]  # ride-report configurations or kinds (sa, nj, ...)
    road_seeds = "1-10"              # optional, or [1, 2, 5]: once per seed where the
                                     # scenario has ISO 8608 components, else once
    bsky_nspm = [50000, 90000]       # optional: b_sky of sa, nj and hsac (cabsusp-hil --bsky)
    vo_mmps = [10, 100]              # optional: V_o of nj and hsac (cabsusp-hil --vo)
    kf_n_per_a = [1000, 1400]        # optional: the ECU's K_F, sa, nj, hsac (--kf)
    endstop_zone_mm = [14, 15.5]     # optional: the endstop zone of hsac (--endstop-zone-mm)
    schedule_scale = [0.5, 1.5]      # optional: hsac's schedule scale (--schedule-scale)
    speed_mph = [35, 55]             # optional: road scenarios' speed (--speed-mph)
    sleeper_mass_kg = [0, 120]       # optional: the sleeper load of scenarios with a
                                     # [sleeper] table (--sleeper-mass-kg)

Each run has a stable key, SCENARIO__PARAMS__CONFIG[__speedV][__sleeperM][__seedN][__durS]
with CONFIG the controller and the b_sky/V_o it runs with (stock, sa_bsky50000,
hsac_bsky50000_vo100), then _kfN, _zoneMM and _schedX where those axes are given
(hsac_bsky50000_vo100_kf1400_zone15.5_sched1.5); __speedV and __sleeperM where the
scenario takes them (road-bump-35mph__table-3.2__stock__speed55).
DIR/results.csv gets one row per key as each run ends (flushed): status ok or failed
(after one retry; with the error), the run's settings, its wall time and worker, and the
headline metrics at full precision. A re-run of the same sweep skips every key already
ok there and runs the rest (failed ones again, and an ok row with a metric that is not a
finite number, with a note): stop it (Ctrl-C) or lose it at any point
and no finished run is lost. When every key is in, DIR/summary.csv has per scenario,
params and configuration the median, 5th and 95th percentile and the worst over the road
seeds of each headline metric and of its improvement over stock on the same road
(percent; needs stock among the controllers), and DIR/boxplot.png the spread per
configuration.

Exit status: 0 every run ok; 1 a run failed (recorded; re-run to retry it), a signal
stopped the sweep or DIR/results.csv could not be written (the finished runs written are
there); 2 bad usage or bad input
(a malformed sweep file, an unknown key or axis value, named FILE:KEY), nothing run.
"""

import argparse
import contextlib
import csv
import math
import os
import re
import subprocess
import sys
import time
import tomllib

import numpy as np

from . import engine, metrics, seeds
from .report import (CONFIGS, PARAMS_DIR, SCENARIO_DIR, Stopped, UsageError, _exists,
                     _scenario_path, catch_stop_signals, default_params, duration_error,
                     expand_configs, extra_metrics, find_hil, Parser, read_text,
                     restore_signals, scenario_name, usage_exit, write_row_whole,
                     write_stdout)

# The headline metrics of a sweep (all: smaller is better); ride-report has every metric.
METRICS = ["accel.a_L_mps2.rms_mps2", "accel.a_R_mps2.rms_mps2",
           "accel.a_L_mps2.wrms_mps2", "accel.a_R_mps2.wrms_mps2",
           "accel.a_L_mps2.vdv_mps175", "accel.a_R_mps2.vdv_mps175",
           "bpost_total.av_mps2", "displacement.peak_abs_m", "impacts",
           "dampers.L.endstop_time_s", "dampers.R.endstop_time_s",
           "dampers.L.current_mean_a", "dampers.R.current_mean_a"]
# those whose improvement over stock on the same road is summarised: 100 (stock - x) / stock
IMPROVED = METRICS[:8]
HEAD = ["key", "status", "attempts", "error", "scenario", "params", "config", "controller",
        "bsky_nspm", "vo_mmps", "kf_n_per_a", "endstop_zone_mm", "schedule_scale", "road_seed",
        "speed_mph", "sleeper_mass_kg", "duration_s", "wall_s", "worker"] + METRICS
# the header before the speed and sleeper axes: such a table is read (and rewritten with
# the new header, those cells empty) when a sweep resumes
HEAD_BEFORE_SCENARIO_AXES = [h for h in HEAD if h not in ("speed_mph", "sleeper_mass_kg")]
AXES = {"scenarios", "params", "controllers", "road_seeds", "bsky_nspm", "vo_mmps",
        "kf_n_per_a", "endstop_zone_mm", "schedule_scale", "speed_mph", "sleeper_mass_kg"}
RUN_KEYS = {"duration_s", "timeout_s"}
DEFAULT_TIMEOUT_S = 3600.0
BSKY_RANGE = (1000, 1000000, 250)   # cabsusp-hil run --help: --bsky
VO_RANGE = (1, 10000)               # --vo
KF_RANGE = (100, 20000)             # --kf, N/A (config.h CFG_KF_MIN/MAX_N_PER_A)
ZONE_RANGE_MM = (1, 24)             # --endstop-zone-mm, in steps of 0.001 mm
SCALE_RANGE = (0, 4)                # --schedule-scale (hsac.h HSAC_SCHED_SCALE_MAX_Q16)
SPEED_RANGE_MPH = (0, 90)           # --speed-mph: the loader's range of input.speed_mph
SLEEPER_RANGE_KG = (-500, 2000)     # --sleeper-mass-kg: that of sleeper.mass_kg


class SweepError(Exception):
    """Bad input: the message names FILE:KEY."""


def run_post(tr, _arg):
    """Engine post-processing on the worker: the headline metrics."""
    m = metrics.flatten(metrics.run_metrics(tr))
    m.update(extra_metrics(tr))
    m["impacts"] = m["dampers.L.bump_impacts"] + m["dampers.R.bump_impacts"]
    return {k: m[k] for k in METRICS}


def _list(doc, key, where, kind):
    v = doc.get(key)
    if v is None:
        return None
    if not isinstance(v, list) or not v:
        raise SweepError(f"{where}.{key}: a non-empty list")
    for x in v:
        if not isinstance(x, kind) or isinstance(x, bool):
            raise SweepError(f"{where}.{key}: {x!r} is not a {kind.__name__}")
    if len(set(v)) != len(v):
        raise SweepError(f"{where}.{key}: a value is given twice")
    return v


def milli_text(v):
    """A number to 0.001 (mm, or the dimensionless schedule scale) as the key and the
    option spell it: 15, 15.5, 14.125."""
    return f"{float(v):.3f}".rstrip("0").rstrip(".")


def config_id(controller, bsky, vo, kf=None, zone=None, scale=None):
    return controller + (f"_bsky{bsky}" if bsky is not None else "") + (
        f"_vo{vo}" if vo is not None else "") + (f"_kf{kf}" if kf is not None else "") + (
        f"_zone{milli_text(zone)}" if zone is not None else "") + (
        f"_sched{milli_text(scale)}" if scale is not None else "")


def number_list(axes, key, where, lo, hi, unit):
    """axes.KEY -> [float] in lo..hi in steps of 0.001 (the keys' resolution) or None."""
    v = axes.get(key)
    if v is None:
        return None
    if not isinstance(v, list) or not v:
        raise SweepError(f"{where}.{key}: a non-empty list")
    out = []
    for x in v:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not (
                math.isfinite(x) and lo <= x <= hi and abs(x * 1000 - round(x * 1000)) < 1e-6):
            raise SweepError(f"{where}.{key}: {x!r} is not in {lo}..{hi}{unit} in steps of "
                             "0.001")
        out.append(float(x) + 0.0)  # + 0.0: -0.0 is 0 (key "0", option "0", not "-0")
    if len(set(out)) != len(out):
        raise SweepError(f"{where}.{key}: a value is given twice")
    return out


def load(path, tables=()):
    """The sweep file -> {"duration_s", "timeout_s", "runs": [run dict], "doc": the TOML}
    in a stable order (scenario, params, configuration, seed); `tables`: other top-level
    tables a caller reads itself (ride-tune's [search]). SweepError naming FILE:KEY."""
    try:
        doc = tomllib.loads(read_text(path, SweepError))
    except OSError as e:
        raise SweepError(f"{path}: cannot read: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise SweepError(f"{path}: not TOML: {e}") from None
    p = path
    for k in doc:
        if k not in ("run", "axes", *tables):
            raise SweepError(f"{p}:{k}: unknown key ({', '.join(('run', 'axes', *tables))})")
    run = doc.get("run", {})
    axes = doc.get("axes")
    if not isinstance(run, dict):
        raise SweepError(f"{p}:run: a table")
    if not isinstance(axes, dict):
        raise SweepError(f"{p}:axes: missing table (at least axes.scenarios, "
                         "axes.controllers)")
    for k in run:
        if k not in RUN_KEYS:
            raise SweepError(f"{p}:run.{k}: unknown key ({', '.join(sorted(RUN_KEYS))})")
    for k in axes:
        if k not in AXES:
            raise SweepError(f"{p}:axes.{k}: unknown axis ({', '.join(sorted(AXES))}; "
                             "cabsusp-hil takes no other override)")
    out = {}
    for k, dflt in (("duration_s", None), ("timeout_s", DEFAULT_TIMEOUT_S)):
        v = run.get(k, dflt)
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))
                              or not math.isfinite(v) or v <= 0):
            raise SweepError(f"{p}:run.{k}: a number of seconds > 0")
        out[k] = None if v is None else float(v)
    if out["duration_s"] is not None and duration_error(out["duration_s"]):
        raise SweepError(f"{p}:run.duration_s: {duration_error(out['duration_s'])}")
    try:
        scen = _list(axes, "scenarios", "axes", str)
        ctl = _list(axes, "controllers", "axes", str)
        params = _list(axes, "params", "axes", str)
        bsky = _list(axes, "bsky_nspm", "axes", int)
        vo = _list(axes, "vo_mmps", "axes", int)
        kf = _list(axes, "kf_n_per_a", "axes", int)
        zone = number_list(axes, "endstop_zone_mm", "axes", *ZONE_RANGE_MM, " mm")
        scale = number_list(axes, "schedule_scale", "axes", *SCALE_RANGE, "")
        speed = number_list(axes, "speed_mph", "axes", *SPEED_RANGE_MPH, " mph")
        sleeper = number_list(axes, "sleeper_mass_kg", "axes", *SLEEPER_RANGE_KG, " kg")
    except SweepError as e:
        raise SweepError(f"{p}:{e}") from None
    for name, v in (("scenarios", scen), ("controllers", ctl)):
        if v is None:
            raise SweepError(f"{p}:axes.{name}: missing")
    for s in scen:
        if not _exists(s, SCENARIO_DIR):
            raise SweepError(f"{p}:axes.scenarios: unknown scenario {s!r} (no {s} and no "
                             f"plant/scenarios/{s}.toml)")
    for pp in params or []:
        if not _exists(pp, PARAMS_DIR):
            raise SweepError(f"{p}:axes.params: unknown params {pp!r} (no "
                             f"plant/params/{pp}.toml)")
    try:
        names = expand_configs(ctl)
    except UsageError as e:
        raise SweepError(f"{p}:axes.controllers: {e}") from None
    lo, hi, step = BSKY_RANGE
    for b in bsky or []:
        if not lo <= b <= hi or b % step:
            raise SweepError(f"{p}:axes.bsky_nspm: {b} is not in {lo}..{hi} in steps of "
                             f"{step} N*s/m")
    for v in vo or []:
        if not VO_RANGE[0] <= v <= VO_RANGE[1]:
            raise SweepError(f"{p}:axes.vo_mmps: {v} is not in {VO_RANGE[0]}..{VO_RANGE[1]}"
                             " mm/s")
    for k in kf or []:
        if not KF_RANGE[0] <= k <= KF_RANGE[1]:
            raise SweepError(f"{p}:axes.kf_n_per_a: {k} is not in {KF_RANGE[0]}..{KF_RANGE[1]}"
                             " N/A")
    sd = axes.get("road_seeds")
    seed_list = None
    if sd is not None:
        try:
            if isinstance(sd, str):
                seed_list = seeds.parse_seed_list(sd)
            elif isinstance(sd, list) and all(isinstance(x, int) and not isinstance(x, bool)
                                              for x in sd):
                seed_list = seeds.parse_seed_list(",".join(str(x) for x in sd))
            else:
                raise seeds.SeedListError("a list of integers or a string like \"1-10\"")
        except seeds.SeedListError as e:
            raise SweepError(f"{p}:axes.road_seeds: {e}") from None
    configs = []   # (controller, bsky, vo, kf, zone, scale), each once, in axis order
    for n in names:
        c, b0, v0, _ = CONFIGS[n]
        # K_F: every controller with a skyhook gain; the endstop zone and the schedule
        # scale: hsac's only
        hs = c == "hsac"
        for b in (bsky or [b0]) if b0 is not None else [None]:
            for v in (vo or [v0]) if v0 is not None else [None]:
                for k in (kf or [None]) if b0 is not None else [None]:
                    for z in (zone or [None]) if hs else [None]:
                        for x in (scale or [None]) if hs else [None]:
                            if (c, b, v, k, z, x) not in configs:
                                configs.append((c, b, v, k, z, x))
    for name, vals in (("scenarios", scen), ("params", params or [])):
        seen = {}
        for v in vals:   # the name is the run's key: two files of one name would share it
            if scenario_name(v) in seen:
                raise SweepError(f"{p}:axes.{name}: {seen[scenario_name(v)]!r} and {v!r} "
                                 f"are both named {scenario_name(v)!r} (the runs' key); "
                                 "rename one")
            seen[scenario_name(v)] = v
    runs = []
    out["not_taken"] = []   # (scenario, axis): run once, on the file's value
    for s in scen:
        reseed = seed_list and seeds.has_iso_components(_scenario_path(s))
        takes = scenario_takes(_scenario_path(s))
        sp = speed if speed and takes["speed_mph"] else [None]
        sl = sleeper if sleeper and takes["sleeper_mass_kg"] else [None]
        out["not_taken"] += [(scenario_name(s), a) for a, v in (("speed_mph", speed),
                                                                ("sleeper_mass_kg", sleeper))
                             if v and not takes[a]]
        for pp in params or [default_params(scenario_name(s))]:
            for c, b, v, k, z, x in configs:
                for mph in sp:
                    for kg in sl:
                        for seed in (seed_list if reseed else [None]):
                            key = "__".join(
                                [scenario_name(s), scenario_name(pp),
                                 config_id(c, b, v, k, z, x)]
                                + ([f"speed{milli_text(mph)}"] if mph is not None else [])
                                + ([f"sleeper{milli_text(kg)}"] if kg is not None else [])
                                + ([f"seed{seed}"] if seed is not None else [])
                                + ([f"dur{out['duration_s']:g}"]
                                   if out["duration_s"] else []))
                            runs.append({"key": key, "scenario": s, "params": pp,
                                         "controller": c, "bsky_nspm": b, "vo_mmps": v,
                                         "kf_n_per_a": k, "endstop_zone_mm": z,
                                         "schedule_scale": x, "road_seed": seed,
                                         "speed_mph": mph, "sleeper_mass_kg": kg,
                                         "config": config_id(c, b, v, k, z, x)})
    out["runs"] = runs
    out["doc"] = doc
    out["fixed"] = sorted({scenario_name(s) for s in scen
                           if seed_list and not seeds.has_iso_components(_scenario_path(s))})
    return out


def scenario_takes(path):
    """{"speed_mph": a road scenario, "sleeper_mass_kg": one with a [sleeper] table}: the
    scenarios cabsusp-hil run --speed-mph / --sleeper-mass-kg take. A file this cannot read
    takes neither (cabsusp-hil run --check names what is wrong with it)."""
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except (OSError, ValueError):   # TOMLDecodeError, UnicodeDecodeError
        doc = {}
    inp = doc.get("input")
    return {"speed_mph": isinstance(inp, dict) and inp.get("kind") == "road",
            "sleeper_mass_kg": isinstance(doc.get("sleeper"), dict)}


def scenario_options(run):
    """The cabsusp-hil run options of the run's speed and sleeper axes."""
    cmd = []
    if run.get("speed_mph") is not None:
        cmd += ["--speed-mph", milli_text(run["speed_mph"])]
    if run.get("sleeper_mass_kg") is not None:
        cmd += ["--sleeper-mass-kg", milli_text(run["sleeper_mass_kg"])]
    return cmd


def hil_command(hil, run, duration_s):
    cmd = [hil, "run", "--scenario", _scenario_path(run["scenario"]), "--params",
           run["params"], "--controller", run["controller"], "--bus", "inproc"]
    if run["road_seed"] is not None:
        cmd += ["--road-seed", str(run["road_seed"])]
    if run["bsky_nspm"] is not None:
        cmd += ["--bsky", str(run["bsky_nspm"])]
    if run["vo_mmps"] is not None:
        cmd += ["--vo", str(run["vo_mmps"])]
    if run.get("kf_n_per_a") is not None:
        cmd += ["--kf", str(run["kf_n_per_a"])]
    if run.get("endstop_zone_mm") is not None:
        cmd += ["--endstop-zone-mm", milli_text(run["endstop_zone_mm"])]
    if run.get("schedule_scale") is not None:
        cmd += ["--schedule-scale", milli_text(run["schedule_scale"])]
    cmd += scenario_options(run)
    if duration_s is not None:
        cmd += ["--duration", f"{duration_s:g}"]
    return cmd


# cabsusp-hil's errors that come from an override (hil/README.md): on the option's own
# value "option OPT: ..." and a check that follows from it "FILE:KEY: ... (with option OPT
# for KEY)"; an error in any other key is the scenario file's.
_OVERRIDE_ERROR = re.compile(r"^(?:cabsusp-hil: )?option (--speed-mph|--sleeper-mass-kg): |"
                             r" \(with option (--speed-mph|--sleeper-mass-kg) for [\w.]+\)$")


def _override_key(first):
    """The axis (axes.speed_mph, axes.sleeper_mass_kg) an error line blames, or None."""
    m = _OVERRIDE_ERROR.search(first)
    return None if m is None else "axes." + (m[1] or m[2])[2:].replace("-", "_")


def check(hil, path, sweep, out):
    """cabsusp-hil run --check once per scenario, params, speed and sleeper mass (OUT, the
    tool's checked --out, as the --out a run needs): FILE:KEY on a refusal."""
    for s, pp, opts in dict.fromkeys((r["scenario"], r["params"], tuple(scenario_options(r)))
                                     for r in sweep["runs"]):
        cmd = [hil, "run", "--check", "--scenario", _scenario_path(s), "--params", pp,
               "--out", out, *opts]
        if sweep["duration_s"] is not None:
            cmd += ["--duration", f"{sweep['duration_s']:g}"]
        r = subprocess.run(cmd, capture_output=True, text=True, errors="replace")
        if r.returncode != 0:
            first = next((l for l in r.stderr.splitlines() if l.strip()), "")
            key = ("run.duration_s" if "past the end" in first else
                   _override_key(first) or "axes.scenarios")
            raise SweepError(f"{path}:{key}: scenario {scenario_name(s)} on params {pp}: "
                             f"{first.removeprefix('cabsusp-hil: ')}")


# --- the results table ------------------------------------------------------------------

def _cell(v):
    if v is None:
        return ""
    return repr(float(v)) if isinstance(v, float) else str(v)


def read_results(path):
    """DIR/results.csv -> {key: row dict}, the last row of each key; rows cut short by a
    crash are dropped. SweepError if the header is not this tool's."""
    rows = {}
    if not os.path.exists(path):
        return rows
    text = read_text(path, SweepError)
    if not text.endswith("\n"):      # a row cut short by a crash: its last value may be too
        text = text[:text.rfind("\n") + 1]
    r = csv.reader(text.splitlines(keepends=True))
    head = next(r, None)
    if head is None:
        return rows
    if head not in (HEAD, HEAD_BEFORE_SCENARIO_AXES):
        raise SweepError(f"{path}: not a results table of this ride-sweep (another "
                         "header); move it away or use another --out")
    for line in r:
        if len(line) == len(head) and line[1] in ("ok", "failed"):
            rows[line[0]] = {h: "" for h in HEAD} | dict(zip(head, line))
    return rows


class Results:
    """The table on disk: opened by compacting what is there to the last row of each key
    (a failed one too: the error stays on record until its rerun's row follows it), then
    one flushed row per run."""

    def __init__(self, path):
        self.path = path
        old = read_results(path)
        # an ok row with a headline metric that is not a finite number (an edited or
        # damaged table: a run's metrics are finite) is no finished run: run again
        self.redo = [(k, m, r[m]) for k, r in old.items() if r["status"] == "ok"
                     for m in [next((m for m in METRICS if _num(r[m]) is None), None)]
                     if m is not None]
        bad = {k for k, _, _ in self.redo}
        self.done = {k: r for k, r in old.items() if r["status"] == "ok" and k not in bad}
        # the ok rows first, as they were: a resumed table starts with its finished runs
        keep = list(self.done.values()) + [r for k, r in old.items() if k not in self.done]
        tmp = path + ".tmp"
        with open(tmp, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(HEAD)
            w.writerows([r[h] for h in HEAD] for r in keep)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        self.f = open(path, "a", newline="", encoding="utf-8")
        self.w = csv.writer(self.f)

    def add(self, row):
        write_row_whole(self.f, self.w, [_cell(row.get(h)) for h in HEAD])

    def close(self):
        try:
            self.f.close()
        except OSError:   # after a failed write only: every whole row is on disk
            pass


# --- the summary --------------------------------------------------------------------------

def _num(text):
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


SUMMARY_HEAD = ["scenario", "params", "speed_mph", "sleeper_mass_kg", "config", "metric", "n",
                "median", "p5", "p95", "worst"]


def summarize(rows):
    """Rows (results.csv dicts, all ok) -> summary rows: per scenario, params, speed,
    sleeper mass, config and metric (and improvement.METRIC over stock on the same road,
    speed and load), n, median, p5, p95, worst."""
    def road(r):
        return r["scenario"], r["params"], r["speed_mph"], r["sleeper_mass_kg"]
    stock = {(*road(r), r["road_seed"]): r for r in rows if r["controller"] == "stock"}
    groups = {}
    for r in rows:
        groups.setdefault((*road(r), r["config"]), []).append(r)
    out = []
    for (scen, params, mph, kg, config), rs in groups.items():
        series = {m: [_num(r[m]) for r in rs] for m in METRICS}
        for m in IMPROVED:
            vals = []
            for r in rs:
                s = stock.get((*road(r), r["road_seed"]))
                x, b = _num(r[m]), _num(s[m]) if s else None
                vals.append(100.0 * (b - x) / b if x is not None and b else None)
            series["improvement_pct." + m] = vals
        for name, vals in series.items():
            v = np.array([x for x in vals if x is not None])
            if not v.size:
                continue
            worst = float(v.min() if name.startswith("improvement") else v.max())
            out.append({"scenario": scen, "params": params, "speed_mph": mph,
                        "sleeper_mass_kg": kg, "config": config, "metric": name, "n": int(v.size),
                        "median": float(np.median(v)), "p5": float(np.percentile(v, 5)),
                        "p95": float(np.percentile(v, 95)), "worst": worst})
    return out


def write_summary(out, rows):
    summ = summarize(rows)
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(SUMMARY_HEAD)
        for s in summ:
            w.writerow([s[h] if isinstance(s[h], (str, int)) else f"{s[h]:.6g}"
                        for h in SUMMARY_HEAD])
    boxplot(os.path.join(out, "boxplot.png"), rows)
    return summ


def boxplot(path, rows):
    """Per scenario/params (and speed, sleeper mass): a_w L (Wk) of each configuration over
    its runs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m = "accel.a_L_mps2.wrms_mps2"
    groups = {}
    for r in rows:
        groups.setdefault((r["scenario"], r["params"], r["speed_mph"], r["sleeper_mass_kg"]),
                          {}).setdefault(r["config"], []).append(_num(r[m]))
    fig, ax = plt.subplots(len(groups), 1, figsize=(max(6, 1.2 * max(
        len(g) for g in groups.values()) + 2), 3.2 * len(groups)), squeeze=False)
    for a, ((scen, params, mph, kg), g) in zip(ax[:, 0], groups.items()):
        names = list(g)
        a.boxplot([[x for x in g[n] if x is not None] for n in names], whis=(5, 95))
        a.set_xticks(range(1, len(names) + 1), names, rotation=20, fontsize=8)
        a.set_ylabel("a_w L (Wk) m/s²")
        at = (f" at {mph} mph" if mph else "") + (f", sleeper {kg} kg" if kg else "")
        a.set_title(f"{scen} on {params}{at} (whiskers 5-95 %)", fontsize=9)
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


# --- the command ----------------------------------------------------------------------------

def progress(done, total, failed, skipped, t0, n_new, last, quiet):
    if quiet:
        return
    el = time.monotonic() - t0
    rate = n_new / el if el > 0 and n_new else 0.0
    eta = f"{(total - done) / rate:.0f} s" if rate else "?"
    line = (f"ride-sweep: {done}/{total} runs ({skipped} resumed), {failed} failed, "
            f"{rate:.2f} runs/s, ETA {eta} — {last}")
    if sys.stderr.isatty():
        sys.stderr.write("\r\033[K" + line + ("\n" if done == total else ""))
    else:
        sys.stderr.write(line + "\n")
    sys.stderr.flush()


def tool_parser(prog, doc, file_metavar, out_help, quiet_help):
    """The options ride-sweep and ride-tune share (the file, --out, the engine's, --build,
    --quiet); the --help text from the module docstring."""
    paras = doc.split("\n\n")
    ap = Parser(prog=prog, description=paras[0], epilog="\n\n".join(paras[1:]),
                formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file", metavar=file_metavar)
    ap.add_argument("--out", required=True, help=f"output folder: {out_help} (created if "
                    "missing; its parent must exist)")
    engine.add_arguments(ap)
    ap.add_argument("--build", help="host build tree holding hil/cabsusp-hil (default: "
                    "$CABSUSP_HIL if set, else build/host)")
    ap.add_argument("--quiet", action="store_true", help=quiet_help)
    return ap


def tool_options(a):
    """The options both tools check first: a path or address given empty names nothing
    (an --out of '' would be the working directory's files). SweepError."""
    for opt, v in (("--out", a.out), ("--build", a.build), ("--scheduler", a.scheduler),
                   ("--scheduler-file", a.scheduler_file)):
        if v is not None and not v.strip():
            raise SweepError(f"{opt}: empty")


def tool_setup(a, sw):
    """What both tools check before anything runs: --jobs, --out, the cabsusp-hil binary
    and its --check of every scenario. Returns the binary; SweepError otherwise."""
    if engine.jobs_error(a.jobs):
        raise SweepError(engine.jobs_error(a.jobs))
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        raise SweepError(f"--out {a.out}: exists and is not a directory")
    if not os.path.isdir(os.path.dirname(os.path.abspath(a.out))):
        raise SweepError(f"--out {a.out}: its parent directory does not exist")
    hil = find_hil(a.build, SweepError)
    check(hil, a.file, sw, a.out)
    return hil


def parse_args(argv):
    ap = tool_parser("ride-sweep", __doc__, "SWEEP.toml",
                     "results.csv, summary.csv, boxplot.png", "no progress lines")
    ap.add_argument("--keep-traces", action="store_true",
                    help="keep each run's trace.npy and bus.log in OUT/runs/KEY/")
    return ap.parse_args(argv)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        a = parse_args(argv)
    except SystemExit as e:
        return usage_exit(e)
    try:
        tool_options(a)
        sweep = load(a.file)
        hil = tool_setup(a, sweep)
        out = a.out
        os.makedirs(out, exist_ok=True)
        runs = sweep["runs"]
        table = Results(os.path.join(out, "results.csv"))
    except (SweepError, engine.EngineError) as e:
        print(f"ride-sweep: {e}", file=sys.stderr)
        return 2
    for key, m, v in table.redo:
        print(f"ride-sweep: note: {table.path}: {key}: {m} {v!r} is not a finite number: "
              "not a finished run, run again", file=sys.stderr)
    for name in sweep["fixed"]:
        print(f"ride-sweep: note: {name} has no ISO 8608 component: one run on its file's "
              "road, not one per road seed", file=sys.stderr)
    for name, axis in sweep["not_taken"]:
        why = ("is not a road scenario" if axis == "speed_mph" else "has no [sleeper] table")
        print(f"ride-sweep: note: {name} {why}: one run with its file's value, not one per "
              f"axes.{axis}", file=sys.stderr)
    todo = [r for r in runs if r["key"] not in table.done]
    skipped = len(runs) - len(todo)
    by_key = {r["key"]: r for r in runs}
    tasks = [(r["key"], hil_command(hil, r, sweep["duration_s"]), sweep["timeout_s"],
              os.path.abspath(os.path.join(out, "runs", r["key"])) if a.keep_traces else None,
              run_post, None)
             for r in todo]
    previous = catch_stop_signals()
    t0 = time.monotonic()
    failed, n_new = [], 0
    try:
        with (engine.Engine(a.jobs, a.scheduler, a.scheduler_file) if todo
              else contextlib.nullcontext()) as eng:   # all done: no cluster to start
            t0 = time.monotonic()   # the rate and the ETA: of the runs, not the start-up
            if todo:
                progress(skipped, len(runs), 0, skipped, t0, 0,
                         f"{len(todo)} to run on {eng.describe()}", a.quiet)
            for key, res in eng.run(tasks, retries=1) if todo else []:
                r = dict(by_key[key])
                r.update(status="ok" if res["returncode"] == 0 else "failed",
                         attempts=res["attempts"], error=res["error"],
                         scenario=scenario_name(r["scenario"]),
                         params=scenario_name(r["params"]),
                         duration_s=sweep["duration_s"], wall_s=round(res["wall_s"], 3),
                         worker=res["worker"])
                if res["returncode"] == 0:
                    r.update(res["data"])
                    bad = next((m for m in METRICS if _num(_cell(r[m])) is None), None)
                    if bad is not None:   # no finished run either (see Results)
                        r.update(status="failed", error=f"{bad}: not a finite number "
                                 f"({r[bad]!r})")
                if r["status"] == "failed":
                    failed.append(r)
                try:
                    table.add(r)
                except OSError as e:   # e.g. a full disk: what is on disk stays
                    print(f"\nride-sweep: {table.path}: cannot write the row of {key}: "
                          f"{e.strerror}; the {n_new} rows written now and the ones before "
                          "are kept; run it again to go on", file=sys.stderr)
                    return 1
                n_new += 1
                progress(skipped + n_new, len(runs), len(failed), skipped, t0, n_new,
                         key + (f" FAILED: {res['error']}" if res["returncode"] else ""),
                         a.quiet)
    except Stopped as e:
        ok = skipped + n_new - len(failed)
        print(f"\nride-sweep: stopped by {e}: {n_new} runs done now, {ok} of {len(runs)} ok "
              f"in {table.path}; run it again to go on", file=sys.stderr)
        return 1
    except engine.EngineError as e:
        print(f"ride-sweep: {e}", file=sys.stderr)
        return 2
    finally:
        table.close()
        restore_signals(previous)
    wall = time.monotonic() - t0
    for r in failed:
        print(f"ride-sweep: run FAILED: {r['key']} (after {r['attempts']} tries): "
              f"{r['error']}", file=sys.stderr)
    if failed:
        print(f"ride-sweep: {len(failed)} of {len(runs)} runs failed (in {table.path}); "
              "no summary; run it again to retry them", file=sys.stderr)
        return 1
    done = read_results(table.path)
    write_summary(out, [done[r["key"]] for r in runs])
    if not a.quiet:
        rate = f", {n_new / wall:.2f} runs/s" if n_new and wall > 0 else ""
        if not write_stdout("ride-sweep", f"ride-sweep: {len(runs)} runs ({n_new} now, "
                            f"{skipped} resumed) in {wall:.1f} s{rate} -> {out}/results.csv, "
                            f"{out}/summary.csv, {out}/boxplot.png\n",
                            f"the summary line is lost; {out} is written"):
            return 1
    return 0
