# SPDX-License-Identifier: Apache-2.0
"""ride-tune — b_sky (nominal), V_o, K_F, the endstop zone and the schedule scale searched
with Optuna (TPE) against an objective over a road-seed sweep; each batch of trials runs as
one set of tasks on the run engine (dask.distributed). See tools/ride/README.md ("Tuning").

    tools/ride-tune TUNE.toml --out DIR [--jobs N | --scheduler tcp://HOST:PORT |
                    --scheduler-file F] [--build DIR] [--quiet]

TUNE.toml: [run] and [axes] as in a ride-sweep file (the runs every trial makes: its
scenarios, params and road seeds, and one controller, sa, nj or hsac; no axis of a
searched quantity), and at least one range to search:

    [search]
    trials = 40                   # trials in all
    batch = 4                     # trials run at once (default: 2)
    bsky_nspm = [20000, 150000]   # the range of b_sky, N*s/m, in steps of 250
    vo_mmps = [10, 1000]          # the range of V_o, mm/s, on a log scale (nj, hsac)
    kf_n_per_a = [900, 1500]      # the range of the ECU's K_F, N/A (cabsusp-hil --kf)
    endstop_zone_mm = [13, 17]    # the endstop zone, mm, in steps of 0.1 (hsac)
    schedule_scale = [0.5, 2]     # the b_sky schedule's scale, in steps of 0.05 (hsac)
    impact_penalty_mps2 = 0.05    # added per bump-stop impact (default 0.05)
    sampler_seed = 1              # TPE's seed (default 1): the same file, the same trials

The objective of a trial, minimised: the median over its runs of max(a_w L, a_w R)
(Wk, m/s²) + impact_penalty_mps2 x the run's bump-stop impacts (L+R). A trial with a
failed run (after its retry) or a non-finite objective is a failed trial. DIR/trials.csv
gets one row per trial as its batch ends (flushed to disk): trial, the parameters,
objective, median a_w, median impacts, runs, failed (runs failed, or 1 for a non-finite
objective), error (why a trial failed). DIR/search.json records the search (its [run],
[axes], controller, penalty, sampler seed and ranges). Run again with the same --out,
the search goes on from DIR/trials.csv: its whole rows are told to the sampler as they
are (no trial is run again; a row cut short by a crash is dropped, its trial run anew),
the sampler is reseeded from (sampler_seed, the trials told) so that the new trials are
not the earlier ones again, and the trials up to `trials` are appended; a table of another
search (DIR/search.json differing, other quantities, a value off the ranges) is refused,
naming what differs, never overwritten. At the end DIR/pareto.csv has the trials no other
trial beats on both median a_w and median impacts (the Pareto front, both minimised;
failed trials left out) and DIR/pareto.png every trial with the front drawn. The best
trial is printed, and written to DIR/best.txt, three ways: the cabsusp-hil run options;
the ECU_CONFIG request that sets it on an ECU (can/cabsusp.dbc: the trial's mode, b_sky
and V_o, the currents at the firmware defaults of firmware/include/config.h, COUNTER 0,
REQ_ID 1, the CRC-8 SAE J1850 of the contract) as `cansend can0 200#...` and as a
candump -l line (cabsusp-replay --ecu takes it); and the firmware's default #defines
(config.h, endstop.h, hsac.h) that build it in, K_F, the endstop zone and the schedule
scale included (ECU_CONFIG carries none of them).

Exit status: 0 done; 1 every trial failed or a signal stopped the search (the trials
done are in DIR/trials.csv: run it again to go on); 2 bad usage or bad input (FILE:KEY,
FILE:LINE), nothing run.
"""

import contextlib
import csv
import json
import math
import os
import sys
import time

import numpy as np

from . import ecu_config, engine, sweep
from .report import (Stopped, catch_stop_signals, read_text, restore_signals, usage_exit,
                     write_row_whole, write_stdout)

SEARCHED = ("bsky_nspm", "vo_mmps", "kf_n_per_a", "endstop_zone_mm", "schedule_scale")
SEARCH_KEYS = {"trials", "batch", "impact_penalty_mps2", "sampler_seed", *SEARCHED}
TAKES = {"sa": ("bsky_nspm", "kf_n_per_a"), "nj": ("bsky_nspm", "vo_mmps", "kf_n_per_a"),
         "hsac": SEARCHED}
WHAT = {"bsky_nspm": "b_sky", "vo_mmps": "V_o", "kf_n_per_a": "K_F",
        "endstop_zone_mm": "endstop level", "schedule_scale": "b_sky schedule"}
ZONE_STEP_MM = 0.1   # the endstop zone is searched in steps of 0.1 mm
SCALE_STEP = 0.05    # the schedule scale in steps of 0.05
HEAD = ["trial", *SEARCHED, "objective", "median_aw_mps2", "median_impacts", "runs",
        "failed", "error"]
SEARCH_JSON = "search.json"
REDRAWS = 100        # asks for a point not tried yet before a repeat is accepted


def distributions(space):
    """space {name: (low, high, step, log)} -> Optuna distributions: integers, or floats
    where the step is a float (a value rounded to 0.001, the option's resolution)."""
    import optuna.distributions as od
    return {n: od.FloatDistribution(lo, hi, step=st) if isinstance(st, float)
            else od.IntDistribution(lo, hi, step=st, log=lg)
            for n, (lo, hi, st, lg) in space.items()}


def resumed_seed(seed, n_told):
    """The sampler's seed for a search that goes on after n_told trials: the startup trials
    of TPE come from its own generator, which a fresh sampler of the same seed would replay
    (the trials told again), so it is seeded from both."""
    if not n_told:
        return seed
    return int(np.random.SeedSequence([seed, n_told]).generate_state(1)[0])


def search(space, evaluate, trials, batch, seed, on_trial=None, previous=()):
    """Optuna TPE over space {name: (low, high, step, log)}, asking `batch` trials at a
    time; evaluate([params]) -> [{"objective": value or None (failed), ...}];
    on_trial(number, params, outcome) after each, numbered 0, 1, ... (the earlier trials
    first). `previous`: [(params, value or None)] of an earlier search, told to the study
    first (not run again; they count towards `trials`; the sampler seeded by
    resumed_seed). A point asked that was tried already (the grid is discrete) is asked
    again, up to REDRAWS times. Returns the study and the best trial's number (None if
    every trial failed)."""
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="minimize", sampler=optuna.samplers.TPESampler(
        seed=resumed_seed(seed, len(previous))))
    dists = distributions(space)
    tried, best = set(), (math.inf, None)
    for n, (p, v) in enumerate(previous):
        ok = v is not None and math.isfinite(v)
        study.add_trial(optuna.trial.create_trial(
            params=p, distributions=dists, value=v if ok else None,
            state=optuna.trial.TrialState.COMPLETE if ok else optuna.trial.TrialState.FAIL))
        tried.add(tuple(sorted(p.items())))
        if ok and v < best[0]:
            best = (v, n)
    done = len(previous)

    def ask():
        for attempt in range(REDRAWS):
            t = study.ask(dists)
            p = {n: round(v, 3) if isinstance(v, float) else v for n, v in t.params.items()}
            key = tuple(sorted(p.items()))
            if key not in tried or attempt == REDRAWS - 1:   # the last: a repeat is run
                tried.add(key)
                return t, p
            # a repeat: dropped as failed (TPE models complete trials only), asked again
            study.tell(t, state=optuna.trial.TrialState.FAIL)

    while done < trials:
        asked = [ask() for _ in range(min(batch, trials - done))]
        for k, ((t, p), out) in enumerate(zip(asked, evaluate([p for _, p in asked]))):
            v = out["objective"]
            if v is None or not math.isfinite(v):
                study.tell(t, state=optuna.trial.TrialState.FAIL)
            else:
                study.tell(t, v)
                if v < best[0]:
                    best = (v, done + k)
            if on_trial:
                on_trial(done + k, p, out)
        done += len(asked)
    return study, best[1]


def objective(rows, penalty):
    """The runs' metric dicts -> {objective, median_aw_mps2, median_impacts}."""
    aw = [max(r["accel.a_L_mps2.wrms_mps2"], r["accel.a_R_mps2.wrms_mps2"]) for r in rows]
    imp = [r["impacts"] for r in rows]
    obj = [a + penalty * i for a, i in zip(aw, imp)]
    return {"objective": float(np.median(obj)), "median_aw_mps2": float(np.median(aw)),
            "median_impacts": float(np.median(imp))}


def outcome(rows, n_failed, penalty):
    """A trial's runs (the metric dicts of those that ran, the number that failed) -> its
    trials.csv fields: the objective's, or a failed trial (objective None, error why) for a
    failed run or a non-finite objective (a metric NaN or infinite)."""
    runs = len(rows) + n_failed
    if n_failed:
        return {"objective": None, "runs": runs, "failed": n_failed,
                "error": f"{n_failed} of {runs} runs failed"}
    o = objective(rows, penalty)
    bad = [k for k, v in o.items() if not math.isfinite(v)]
    if bad:
        return {"objective": None, "runs": runs, "failed": 1,
                "error": "not finite: " + ", ".join(f"{k} {o[k]!r}" for k in bad)}
    return dict(o, runs=runs, failed=0, error="")


def pareto_front(points):
    """Indices of the non-dominated points of [(x, y)], both minimised, in order of x: no
    other point is <= in both and < in one. Equal points are all kept (neither dominates
    the other). A point with a coordinate NaN or infinite is no point of the front (it
    neither dominates nor is ordered). O(n log n): sorted by x, a group of equal x keeps
    its smallest y if that is below every y of a smaller x."""
    order = sorted((i for i, (x, y) in enumerate(points)
                    if math.isfinite(x) and math.isfinite(y)), key=lambda i: points[i])
    front, best_y, k = [], math.inf, 0
    while k < len(order):
        x = points[order[k]][0]
        group = []
        while k < len(order) and points[order[k]][0] == x:
            group.append(order[k])
            k += 1
        y = points[group[0]][1]          # the group's smallest y (sorted by (x, y))
        if y < best_y:
            front += [i for i in group if points[i][1] == y]
            best_y = y
    return front


def read_trials(path):
    """DIR/trials.csv -> [row dict]; a row cut short by a crash is dropped."""
    text = read_text(path, sweep.SweepError)
    if not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    r = csv.reader(text.splitlines(keepends=True))
    head = next(r, None)
    if head != HEAD:
        raise sweep.SweepError(f"{path}: not a trials table of this ride-tune (another "
                               "header); move it away or use another --out")
    return [dict(zip(HEAD, line)) for line in r if len(line) == len(HEAD)]


def resume_rows(path, cfg):
    """The whole rows of an earlier search's trials.csv, checked against this search: the
    trials numbered 0, 1, ... in order, each with a value of every searched quantity in
    its range (and none of another). SweepError naming FILE:LINE otherwise."""
    rows = read_trials(path)
    space = cfg["space"]
    for n, r in enumerate(rows):
        where = f"{path}:{n + 2}"
        if r["trial"] != str(n):
            raise sweep.SweepError(f"{where}: trial {r['trial']!r}, expected {n} (the trials "
                                   "of one search, in order); move the file away or use "
                                   "another --out")
        for k in SEARCHED:
            if (r[k] != "") != (k in space):
                raise sweep.SweepError(
                    f"{where}: {k} {'missing' if k in space else 'searched'}: a search "
                    f"of other quantities than {', '.join(space)}; use another --out")
        for k in (*space, "objective", "median_aw_mps2", "median_impacts"):
            try:
                if k in space:
                    params_of(r, {k: space[k]})
                elif r[k] != "":   # empty: a failed trial's
                    float(r[k])
            except ValueError:
                raise sweep.SweepError(f"{where}: {k}: not a number: {r[k]!r}") from None
        p = params_of(r, space)
        for k, (lo, hi, st, _) in space.items():
            if not lo <= p[k] <= hi or abs((p[k] - lo) / st - round((p[k] - lo) / st)) > 1e-6:
                raise sweep.SweepError(f"{where}: {k} {p[k]} is off this search's range "
                                       f"[{lo}, {hi}] in steps of {st}; use another --out")
    return rows


def search_record(sw, cfg):
    """What makes two searches the same (DIR/search.json): the runs of a trial ([run],
    [axes], the controller), the objective's penalty, the sampler's seed and the ranges
    searched; not trials or batch (a search may be made longer, its batches other)."""
    doc = sw["doc"]
    return {"run": doc.get("run", {}), "axes": doc.get("axes", {}),
            "controller": cfg["controller"], "impact_penalty_mps2": cfg["penalty"],
            "sampler_seed": cfg["sampler_seed"],
            "search": {k: list(v[:2]) for k, v in cfg["space"].items()}}


def _flat(d, pre=""):
    """{"a": {"b": 1}} -> {"a.b": 1}: a key per value, to name the one that differs."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):     # an empty table: no key (as one not given)
            out.update(_flat(v, f"{pre}{k}."))
        else:
            out[f"{pre}{k}"] = v
    return out


def check_record(path, record):
    """DIR/search.json against this search's record (as JSON: a TOML value the same way):
    SweepError naming PATH:KEY of the first that differs, or if it is missing or bad."""
    try:
        old = json.loads(read_text(path, sweep.SweepError))
    except FileNotFoundError:
        raise sweep.SweepError(f"{path}: missing: the trials.csv beside it cannot be checked "
                               "to be of this search; use another --out") from None
    except (OSError, ValueError) as e:
        raise sweep.SweepError(f"{path}: not a search record ({e}); use another --out") \
            from None
    new = json.loads(json.dumps(record, default=str))
    a, b = _flat(old) if isinstance(old, dict) else {}, _flat(new)
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            raise sweep.SweepError(
                f"{path}:{k}: {json.dumps(a.get(k))} there, {json.dumps(b.get(k))} in this "
                "file: trials.csv is of another search; use another --out")


def write_record(path, record):
    """DIR/search.json, replaced at once."""
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        json.dump(record, f, indent=1, sort_keys=True, default=str)
        f.write("\n")
    os.replace(path + ".tmp", path)


def params_of(row, space):
    """A trials.csv row's searched values, typed as the space's (int, or mm as float)."""
    return {n: float(row[n]) if isinstance(st, float) else int(row[n])
            for n, (_, _, st, _) in space.items()}


def finite(text):
    """A trials.csv field: a finite number (not empty, NaN or infinite)?"""
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def write_pareto(out, rows):
    """OUT/pareto.csv (the trials not dominated on median a_w and median impacts, both
    minimised; failed trials left out) and OUT/pareto.png (every trial, the front)."""
    done = [r for r in rows if finite(r["objective"]) and finite(r["median_aw_mps2"])
            and finite(r["median_impacts"])]
    pts = [(float(r["median_aw_mps2"]), float(r["median_impacts"])) for r in done]
    front = [done[i] for i in pareto_front(pts)]
    with open(os.path.join(out, "pareto.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEAD)
        w.writerows([r[h] for h in HEAD] for r in front)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    if pts:
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=14, c="0.6",
                   label=f"trials ({len(pts)})")
        fx = [float(r["median_aw_mps2"]) for r in front]
        fy = [float(r["median_impacts"]) for r in front]
        ax.step(fx, fy, where="post", color="C3", lw=1.2)
        ax.scatter(fx, fy, s=28, color="C3", zorder=3, label=f"Pareto front ({len(front)})")
        for r, x, y in zip(front, fx, fy):
            ax.annotate(r["trial"], (x, y), textcoords="offset points", xytext=(3, 3),
                        fontsize=7)
        ax.legend(fontsize=8)
    ax.set_xlabel("median max(a_w L, a_w R) (Wk), m/s²")
    ax.set_ylabel("median bump-stop impacts (L+R)")
    ax.set_title("ride-tune: a_w against impacts", fontsize=9)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pareto.png"), dpi=80)
    plt.close(fig)
    return front


def _range(search_doc, key, lo, hi, step, path):
    v = search_doc[key]
    if (not isinstance(v, list) or len(v) != 2
            or not all(isinstance(x, int) and not isinstance(x, bool) for x in v)):
        raise sweep.SweepError(f"{path}:search.{key}: a range [low, high] of integers")
    a, b = v
    if not (lo <= a < b <= hi) or a % step or b % step:
        raise sweep.SweepError(f"{path}:search.{key}: [{a}, {b}] is not low < high in "
                               f"{lo}..{hi}" + (f" in steps of {step}" if step > 1 else ""))
    return a, b


def _float_range(search_doc, key, lo, hi, step, unit, path):
    v = search_doc[key]
    if (not isinstance(v, list) or len(v) != 2
            or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                       and math.isfinite(x) for x in v)):
        raise sweep.SweepError(f"{path}:search.{key}: a range [low, high] of numbers")
    a, b = (float(x) for x in v)
    if not (lo <= a < b <= hi) or any(abs(x / step - round(x / step)) > 1e-9 for x in (a, b)):
        raise sweep.SweepError(f"{path}:search.{key}: [{v[0]}, {v[1]}] is not low < high in "
                               f"{lo}..{hi}{unit} in steps of {step}")
    return a, b


def load(path):
    """The tune file -> (the road-seed sweep of sweep.load, the search settings)."""
    sw = sweep.load(path, tables=("search",))
    doc = sw["doc"]
    axes = doc["axes"]
    for k in SEARCHED:
        if k in axes:
            raise sweep.SweepError(f"{path}:axes.{k}: searched by ride-tune ([search].{k}), "
                                   "not an axis here")
    ctl = {r["controller"] for r in sw["runs"]}
    if len(ctl) != 1 or next(iter(ctl)) not in TAKES:
        raise sweep.SweepError(f"{path}:axes.controllers: one controller of sa, nj, hsac "
                               f"(got {', '.join(sorted(ctl))})")
    controller = next(iter(ctl))
    s = doc.get("search")
    if not isinstance(s, dict):
        raise sweep.SweepError(f"{path}:search: missing table")
    for k in s:
        if k not in SEARCH_KEYS:
            raise sweep.SweepError(f"{path}:search.{k}: unknown key "
                                   f"({', '.join(sorted(SEARCH_KEYS))})")
    out = {"controller": controller, "space": {}}
    for k, dflt, lo in (("trials", None, 1), ("batch", 2, 1), ("sampler_seed", 1, 0)):
        v = s.get(k, dflt)
        if v is None:
            raise sweep.SweepError(f"{path}:search.{k}: missing")
        if not isinstance(v, int) or isinstance(v, bool) or v < lo:
            raise sweep.SweepError(f"{path}:search.{k}: an integer >= {lo}")
        out[k] = v
    pen = s.get("impact_penalty_mps2", 0.05)
    if isinstance(pen, bool) or not isinstance(pen, (int, float)) or not (
            math.isfinite(pen) and pen >= 0):
        raise sweep.SweepError(f"{path}:search.impact_penalty_mps2: a number >= 0")
    out["penalty"] = float(pen)
    for k in s:
        if k in SEARCHED and k not in TAKES[controller]:
            raise sweep.SweepError(f"{path}:search.{k}: {controller} takes no {WHAT[k]}")
    if "bsky_nspm" in s:
        lo, hi, st = sweep.BSKY_RANGE
        out["space"]["bsky_nspm"] = (*_range(s, "bsky_nspm", lo, hi, st, path), st, False)
    if "vo_mmps" in s:
        out["space"]["vo_mmps"] = (*_range(s, "vo_mmps", *sweep.VO_RANGE, 1, path), 1, True)
    if "kf_n_per_a" in s:
        out["space"]["kf_n_per_a"] = (*_range(s, "kf_n_per_a", *sweep.KF_RANGE, 1, path), 1,
                                      False)
    if "endstop_zone_mm" in s:
        out["space"]["endstop_zone_mm"] = (
            *_float_range(s, "endstop_zone_mm", *sweep.ZONE_RANGE_MM, ZONE_STEP_MM, " mm",
                          path), ZONE_STEP_MM, False)
    if "schedule_scale" in s:
        out["space"]["schedule_scale"] = (
            *_float_range(s, "schedule_scale", *sweep.SCALE_RANGE, SCALE_STEP, "", path),
            SCALE_STEP, False)
    if not out["space"]:
        raise sweep.SweepError(f"{path}:search: give at least one of "
                               f"{', '.join(TAKES[controller])} to search")
    return sw, out


def make_evaluate(eng, hil, sw, cfg):
    """evaluate([params]) on the engine: every run of the road-seed sweep per trial, in one
    batch of tasks."""
    counter = [0]

    def evaluate(params):
        tasks, owner = [], {}
        for i, p in enumerate(params):
            counter[0] += 1
            for r in sw["runs"]:
                run = dict(r, **p)
                key = f"b{counter[0]}-{i}__{r['key']}"
                owner[key] = i
                tasks.append((key, sweep.hil_command(hil, run, sw["duration_s"]),
                              sw["timeout_s"], None, sweep.run_post, None))
        got = [[] for _ in params]
        failed = [0] * len(params)
        for key, res in eng.run(tasks, retries=1):
            if res["returncode"] == 0:
                got[owner[key]].append(res["data"])
            else:
                failed[owner[key]] += 1
        return [outcome(g, nf, cfg["penalty"]) for g, nf in zip(got, failed)]

    return evaluate


def parse_args(argv):
    return sweep.tool_parser("ride-tune", __doc__, "TUNE.toml", "trials.csv",
                             "no line per trial").parse_args(argv)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        a = parse_args(argv)
    except SystemExit as e:
        return usage_exit(e)
    try:
        sweep.tool_options(a)
        sw, cfg = load(a.file)
        path = os.path.join(a.out, "trials.csv")
        record = search_record(sw, cfg)
        if os.path.exists(path):
            earlier = resume_rows(path, cfg)
            check_record(os.path.join(a.out, SEARCH_JSON), record)
        else:
            earlier = None
        hil = sweep.tool_setup(a, sw)
    except sweep.SweepError as e:
        print(f"ride-tune: {e}", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    if earlier is None:
        write_record(os.path.join(a.out, SEARCH_JSON), record)
    previous = catch_stop_signals()
    t0 = time.monotonic()
    told = [(params_of(r, cfg["space"]), float(r["objective"]) if finite(r["objective"])
             else None) for r in earlier or []]
    if earlier and not a.quiet:
        print(f"ride-tune: {len(told)} trials of {path} told to the search, not run again; "
              f"{max(0, cfg['trials'] - len(told))} to run", file=sys.stderr)
    f = None
    try:
        # an earlier search's table, compacted to its whole rows (replaced at once), and
        # continued
        tmp = path + ".tmp"
        with open(tmp, "w", newline="", encoding="utf-8") as t:
            tw = csv.writer(t)
            tw.writerow(HEAD)
            tw.writerows([r[h] for h in HEAD] for r in earlier or [])
            t.flush()
            os.fsync(t.fileno())
        os.replace(tmp, path)
        f = open(path, "a", newline="", encoding="utf-8")
        w = csv.writer(f)
        with (engine.Engine(a.jobs, a.scheduler, a.scheduler_file)
              if len(told) < cfg["trials"] else contextlib.nullcontext()) as eng:
            def on_trial(number, p, out):
                row = dict(out, trial=number, **p)
                write_row_whole(f, w, ["" if row.get(h) is None else
                                       repr(row[h]) if isinstance(row[h], float) else row[h]
                                       for h in HEAD])
                if not a.quiet:
                    v = out["objective"]
                    print(f"ride-tune: trial {number}: {p} -> "
                          + (f"FAILED ({out['error']})" if v is None else f"{v:.4f}")
                          + f" ({time.monotonic() - t0:.0f} s)", file=sys.stderr)

            _, best = search(cfg["space"], make_evaluate(eng, hil, sw, cfg), cfg["trials"],
                             cfg["batch"], cfg["sampler_seed"], on_trial, told)
    except Stopped as e:
        print(f"\nride-tune: stopped by {e}: the trials done are in {path}; run it again "
              "to go on", file=sys.stderr)
        return 1
    except engine.EngineError as e:
        print(f"ride-tune: {e}", file=sys.stderr)
        return 2
    finally:
        if f is not None:
            f.close()
        restore_signals(previous)
    rows = read_trials(path)
    front = write_pareto(a.out, rows)
    if best is None:
        print(f"ride-tune: every trial failed ({path})", file=sys.stderr)
        return 1
    row = next(r for r in rows if r["trial"] == str(best))
    text = best_text(cfg, len(rows), best, float(row["objective"]),
                     params_of(row, cfg["space"]), row)
    with open(os.path.join(a.out, "best.txt"), "w") as f:
        f.write(text)
    if not write_stdout("ride-tune", text + f"ride-tune: {len(rows)} trials in "
                        f"{time.monotonic() - t0:.0f} s -> {path}, {a.out}/pareto.csv "
                        f"({len(front)} on the front), {a.out}/pareto.png, {a.out}/best.txt\n",
                        f"the best trial is in {a.out}/best.txt"):
        return 1
    return 0


def best_text(cfg, n_trials, number, value, params, row):
    """The best trial as cabsusp-hil options, as the ECU_CONFIG request (cansend and
    candump -l) and as the firmware's default #defines (best.txt)."""
    d = ecu_config.describe(cfg["controller"], params)
    c = d["config"]
    return (f"# ride-tune: best of {n_trials} trials: "
            f"trial {number}, objective {value:.6g} (median a_w {float(row['median_aw_mps2']):.6g}"
            f" m/s², median impacts {row['median_impacts']})\n"
            f"# cabsusp-hil run options\n"
            f"cabsusp-hil run {d['hil']}\n"
            f"# ECU_CONFIG request (can/cabsusp.dbc: MODE {c['mode']}, BSKY {c['bsky_nspm']}, "
            f"VO {c['vo_mmps']}, ON_CURRENT {c['on_current_ma']}, FALLBACK {c['fallback_ma']}"
            f", COUNTER 0, REQ_ID 1, CRC-8 SAE J1850), as cansend and as a candump -l line\n"
            f"cansend {d['cansend']}\n"
            f"{d['candump']}\n"
            f"# firmware defaults (build time: K_F, the endstop zone and the schedule "
            f"scale are not on CAN)\n"
            f"{d['header']}\n")
