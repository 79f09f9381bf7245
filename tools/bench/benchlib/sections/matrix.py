# SPDX-License-Identifier: Apache-2.0
"""Section 8, matrix: tools/ride-report --matrix full, wall time and number of runs."""
import os
import re
import shutil

from ..command import ROOT, MeasurementError, need_file, run_cmd
from ..figures import repeat, same_value, spread
from ..markdown import Section, code, failed, table

TITLE = "8. Ride-report matrix (tools/ride-report --matrix full)"
TIMEOUT_MATRIX_S = 7200        # the full matrix takes ~7 min on 2 cores
RIDE_DONE = re.compile(r"^ride-report: (\d+) runs in ([\d.]+) s", re.M)


def matrix_run_count(out, out_dir, where):
    """Runs in the matrix: summary.csv's rows, checked against ride-report's own line."""
    path = os.path.join(out_dir, "summary.csv")
    try:
        with open(path, encoding="utf-8") as f:
            rows = sum(1 for line in f if line.strip()) - 1
    except OSError as e:
        raise MeasurementError(f"{where}: {path}: {e.strerror}") from None
    m = RIDE_DONE.search(out)
    if m and int(m.group(1)) != rows:
        return f"{rows} / {m.group(1)} (summary.csv rows / ride-report's count differ)"
    return str(rows)


def measure(ctx):
    if ctx.skip_matrix:
        return Section(TITLE, ["skipped (--skip-matrix)"])
    need_file(os.path.join(ctx.build, "hil", "cabsusp-hil"), "cabsusp-hil")
    out_dir = os.path.join(ctx.tmp, "matrix")
    argv = [os.path.join(ROOT, "tools", "ride-report"), "--matrix", "full", "--bus", "inproc",
            "--build", ctx.build, "--out", out_dir]
    where = ctx.show(argv)

    def run_once():
        out, _, wall_s = run_cmd(ctx, argv, timeout_s=TIMEOUT_MATRIX_S)
        count = matrix_run_count(out, out_dir, where)
        shutil.rmtree(out_dir, ignore_errors=True)
        return wall_s, count

    try:
        runs = repeat("matrix full", ctx.matrix_runs, run_once,
                      lambda r: f"{r[1]} runs in {r[0]:.1f} s")
        row = [spread([w for w, _ in runs], 0), same_value([c for _, c in runs]),
               str(os.cpu_count()), code(where)]
        failures = []
    except MeasurementError as e:
        row = [failed(str(e)), "", str(os.cpu_count()), code(where)]
        failures = [f"matrix: {e}"]
    body = table([f"wall s, median of {ctx.matrix_runs} (min–max)", "closed-loop runs",
                  "jobs (cores)", "command"], [row])
    return Section(TITLE, body + ["", "Wall time of the whole command (runs, metrics, report, "
                                  "PNGs), timed by this script."], failures)
