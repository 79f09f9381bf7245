# SPDX-License-Identifier: Apache-2.0
"""Section 5, plant: cabsusp-plant run alone, sim s per wall s, solver counts, erk's accuracy."""
import os
import subprocess
import sys
import tomllib

from ..command import (ROOT, TIMEOUT_SHORT_S, MeasurementError, key_values, last_line,
                       need_file, number, rel, run_cmd)
from ..figures import repeat, same_value, spread
from ..inputs import PARAMS, RUN_SECONDS, VARIANTS
from ..markdown import Section, code, failed, table

TITLE = "5. Plant alone (cabsusp-plant run, table-3.2): CVODE and erk, CSV and .npy"
PLANT_SCENARIOS = (("lab-heave-3.5hz", "lab sine, heave 3.5 Hz"),
                   ("random-15hz", "lab band-limited random to 15 Hz"),
                   ("route", "road route"))
# (damper arguments, label) x (integrator, trace format): every scenario with the stock
# damper, the route also with the MR damper at 1 A.
PLANT_DAMPERS = ((("stock",), "stock"), (("mr", "--current-a", "1"), "MR 1 A"))
ACCURACY_TEST = "tests/plant/test_integrator_accuracy.py"
PLANT_COUNTS = ("solver_steps", "rhs_evals", "jac_evals", "restarts")


def scenario_seconds(name):
    path = os.path.join(ROOT, "plant", "scenarios", name + ".toml")
    try:
        with open(path, "rb") as f:
            return float(tomllib.load(f)["duration_s"])
    except (OSError, KeyError, ValueError, tomllib.TOMLDecodeError) as e:
        raise MeasurementError(f"{rel(path)}: cannot read duration_s: {e}") from None


def plant_argv(ctx, plant, name, damper, integrator, fmt):
    """(argv, trace, note): 60 s, or the scenario's length when shorter (the plant refuses
    more)."""
    seconds = scenario_seconds(name)
    argv = [plant, "run", "--params", PARAMS, "--scenario", name, "--damper", *damper,
            "--integrator", integrator]
    note = ""
    if seconds <= RUN_SECONDS:
        note = f"the scenario is {seconds:g} s long"
    else:
        argv += ["--duration", f"{RUN_SECONDS:g}"]
    trace = os.path.join(ctx.tmp, "plant." + fmt)
    return argv + ["--out", trace], trace, note


def parse_plant(out, where):
    kv = key_values(last_line(out), where)
    res = {k: number(kv, k, where) for k in ("sim_s", "wall_s", "sim_per_wall")}
    for k in PLANT_COUNTS:
        res[k] = number(kv, k, where, int)
    return res


def describe_plant(r):
    return f"{r['sim_per_wall']:g} simulated s per wall s"


def plant_row(ctx, plant, name, label, damper, damper_label, integrator, fmt):
    argv, trace, note = plant_argv(ctx, plant, name, damper, integrator, fmt)
    where = ctx.show(argv)

    def run_once():
        out, _, _ = run_cmd(ctx, argv)
        os.remove(trace)
        return parse_plant(out, where)

    what = f"plant {name} {damper_label} {integrator} {fmt}"
    runs = repeat(what, ctx.runs, run_once, describe_plant)
    if len(runs) < 2:
        runs += repeat(f"{what} (check of the solver counts)", 1, run_once)[:1]
        timed = runs[:1]
    else:
        timed = runs
    counts = [same_value([r[k] for r in runs]) for k in PLANT_COUNTS]
    sim_s = same_value([f"{r['sim_s']:g}" for r in runs])
    scenario = f"{name} ({label}" + (f"; {note})" if note else ")")
    return [scenario, damper_label, integrator, fmt, sim_s,
            spread([r["sim_per_wall"] for r in timed])] + counts + [code(ctx.show(argv))]


def accuracy_lines(ctx):
    """The accuracy test's summary lines (erk against CVODE at rtol 1e-10, every scenario
    family), run as ctest runs it; MeasurementError if it fails or prints none."""
    venv_python = os.path.join(ROOT, "build", "venv", "bin", "python")
    python = venv_python if os.access(venv_python, os.X_OK) else sys.executable
    env = dict(os.environ, CABSUSP_PLANT=os.path.join(ctx.build, "plant", "cabsusp-plant"),
               CABSUSP_HIL=os.path.join(ctx.build, "hil", "cabsusp-hil"),
               PYTHONDONTWRITEBYTECODE="1")
    argv = [python, "-B", os.path.join(ROOT, ACCURACY_TEST)]
    p = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=TIMEOUT_SHORT_S * 2)
    found = [ln.strip() for ln in p.stderr.splitlines()
             if ln.startswith(("plant: worst", "loop: worst"))]
    if p.returncode != 0 or len(found) != 2:
        raise MeasurementError(f"{ACCURACY_TEST}: exit {p.returncode}: {last_line(p.stderr)}")
    return found


def measure(ctx):
    plant = need_file(os.path.join(ctx.build, "plant", "cabsusp-plant"), "cabsusp-plant")
    rows, failures = [], []
    for name, label in PLANT_SCENARIOS:
        for damper, damper_label in PLANT_DAMPERS:
            if damper[0] != "stock" and name != "route":
                continue
            for integrator, fmt in VARIANTS:
                try:
                    rows.append(plant_row(ctx, plant, name, label, damper, damper_label,
                                          integrator, fmt))
                except MeasurementError as e:
                    rows.append([name, damper_label, integrator, fmt, failed(str(e)),
                                 "", "", "", "", "", ""])
                    failures.append(f"plant {name} {damper_label} {integrator} {fmt}: {e}")
    body = table(["scenario", "damper", "integrator", "trace", "simulated s",
                  f"simulated s per wall s, median of {ctx.runs} (min–max)", "solver steps",
                  "RHS evaluations", "Jacobian evaluations", "restarts", "command"], rows)
    body += ["", "Solver counts are deterministic: every run (at least two) gave the value "
             "shown, or all the values are listed. cvode: CVODE BDF at rtol 1e-8 (the "
             "reference); erk: ARKODE ERKStep at its default rtol, 3e-6 with the stock "
             "damper and 3e-7 with the MR damper (the fast path). csv / npy: the "
             "trace's format (`--out` by extension).", "",
             f"Accuracy of erk against CVODE at rtol 1e-10 (`{ACCURACY_TEST}`, every scenario "
             "family, stock and MR 1 A, and the closed loop with hsac; plant/MODEL.md "
             "\"Integration\" states the bounds: traces within half a count, metrics within "
             "0.5 % over a one-count floor):", ""]
    try:
        body += ["    " + ln for ln in accuracy_lines(ctx)]
    except (MeasurementError, subprocess.TimeoutExpired, OSError) as e:
        body += [failed(str(e))]
        failures.append(f"plant accuracy: {e}")
    return Section(TITLE, body, failures)
