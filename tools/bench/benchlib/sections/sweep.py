# SPDX-License-Identifier: Apache-2.0
"""Section 9, sweep: runs per second of a 200-run sweep, LocalCluster against a process pool."""
import os

from ..command import ROOT, MeasurementError, key_values, last_line, need_file, number, run_cmd
from ..figures import abba, repeat, same_value, spread
from ..markdown import Section, code, failed, table

TITLE = "9. Sweep throughput: the run engine's LocalCluster against a process pool"
TIMEOUT_SWEEP_S = 1800         # 200 runs of 2 s take ~1 min on 2 cores
SWEEP_SEEDS = 100              # x stock, hsac: 200 runs


def measure(ctx):
    need_file(os.path.join(ctx.build, "hil", "cabsusp-hil"), "cabsusp-hil")
    python = os.path.join(ROOT, "build", "venv", "bin", "python")
    if not os.access(python, os.X_OK):
        raise MeasurementError("build/venv: no venv (run make deps)")
    jobs = os.cpu_count() or 1
    argvs = {m: [python, os.path.join(ROOT, "tools", "bench", "sweep-rate"), "--mode", m,
                 "--jobs", str(jobs), "--seeds", str(SWEEP_SEEDS), "--build", ctx.build]
             for m in ("engine", "pool")}
    figures = {m: [] for m in argvs}

    def run_round():
        for m in abba("engine", "pool"):
            argv = argvs[m]
            out, _, _ = run_cmd(ctx, argv, timeout_s=TIMEOUT_SWEEP_S)
            kv = key_values(last_line(out), ctx.show(argv))
            figures[m].append({k: number(kv, k, ctx.show(argv)) for k in
                               ("runs", "start_s", "runs_s", "wall_s", "rate")})
        return {m: f[-1] for m, f in figures.items()}

    rows, failures = [], []
    try:
        repeat("sweep", ctx.sweep_runs, run_round,
               lambda r: ", ".join(f"{m} {v['rate']:.2f} runs/s" for m, v in r.items()))
        for m, f in figures.items():
            rows.append([m, same_value([int(x["runs"]) for x in f]),
                         spread([x["rate"] for x in f], 2),
                         spread([x["runs_s"] for x in f]), spread([x["start_s"] for x in f]),
                         spread([x["wall_s"] for x in f]), str(jobs), code(ctx.show(argvs[m]))])
    except MeasurementError as e:
        rows = [[m, "", failed(str(e)), "", "", "", str(jobs), code(ctx.show(a))]
                for m, a in argvs.items()]
        failures = [f"sweep: {e}"]
    body = table(["mode", "runs", f"runs/s, median of {2 * ctx.sweep_runs} (min–max)",
                  "s of runs", "start-up s", "wall s", "workers", "command"], rows)
    return Section(TITLE, body + [
        "", "The same runs both ways (route for 2 s, stock and hsac, road seeds 1–"
        f"{SWEEP_SEEDS}): each one `ride.engine.execute` (cabsusp-hil run in a scratch "
        "directory, the sweep's headline metrics on its trace) on one single-process "
        "worker per core, so only the scheduling differs. runs/s is over the runs (first "
        "submission to last result); start-up is the LocalCluster's start (its worker "
        "processes spawned, each importing numpy/scipy) or the pool's (forked from the "
        "process that has imported them: near 0); wall s includes both and the shutdown. "
        "Each round runs the modes in the order engine, pool, pool, engine (ABBA), so a "
        "load that drifts during the round biases neither; the figures are over every run "
        "of a mode (two per round)."],
        failures)
