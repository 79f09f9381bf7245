# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_sweep.py — tools/ride-sweep on the run engine (a LocalCluster of 2
workers, runs of 0.5-2 s simulated): the keys a sweep file expands to; every metric in
results.csv equal to that of the same run made alone (`cabsusp-hil run` and
tools/ride/metrics on its trace) and to that of the trace kept by --keep-traces; the
summary's median/percentiles against numpy on the results; resume (half the rows deleted
and a row cut short: every key once, the finished rows untouched); Ctrl-C mid-sweep (exit
1, no finished row lost, the re-run completes it); a worker process killed mid-sweep
(every key once, all ok); a failing run recorded with its error after one retry and run
again by the next invocation; bad sweep files exit 2 naming FILE:KEY before anything
runs; the speed_mph and sleeper_mass_kg axes (the keys, the options, the scenarios that
do not take them; a 2-speed sweep equal to the single runs, summarised per speed); the
same sweep on an existing cluster (a standalone dask scheduler and workers, by
--scheduler-file and --scheduler) equal to the LocalCluster's. Needs CABSUSP_HIL (set by
the ctest registration); skipped without it.
"""

import contextlib
import csv
import errno
import io
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import unittest.mock

import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "ride-sweep")
HIL = os.environ.get("CABSUSP_HIL")
SCEN = os.path.join(ROOT, "plant", "scenarios")

sys.path.insert(0, os.path.join(ROOT, "tools"))
from ride import metrics, sweep  # noqa: E402
from ride.tracefile import read_trace  # noqa: E402

SWEEP = """\
[run]
duration_s = 1.0
[axes]
scenarios = ["lab-heave-3.5hz", "route"]
controllers = ["stock", "hsac"]
bsky_nspm = [50000, 90000]
road_seeds = [1, 2]
"""
# what that file means, written out here: lab-heave-3.5hz has no ISO 8608 road (one run
# per configuration), route one per road seed; stock takes no b_sky
KEYS = (["lab-heave-3.5hz__lab-3.5hz__" + c + "__dur1" for c in
         ("stock", "hsac_bsky50000_vo100", "hsac_bsky90000_vo100")]
        + [f"route__table-3.2__{c}__seed{s}__dur1" for c in
           ("stock", "hsac_bsky50000_vo100", "hsac_bsky90000_vo100") for s in (1, 2)])


def run_sweep(path, out, *extra, hil=None, timeout=240):
    env = dict(os.environ, CABSUSP_HIL=hil or HIL, TMPDIR=os.path.dirname(out))
    return subprocess.run([sys.executable, TOOL, path, "--out", out, "--jobs", "2", *extra],
                          capture_output=True, text=True, timeout=timeout, env=env)


def rows_of(out):
    with open(os.path.join(out, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def single_run(tmp, scenario, params, controller, bsky=None, vo=None, seed=None,
               duration="1"):
    """The run made alone, as a user would, and its metrics."""
    d = tempfile.mkdtemp(dir=tmp)
    cmd = [HIL, "run", "--scenario", os.path.join(SCEN, scenario + ".toml"), "--params",
           params, "--controller", controller, "--duration", duration, "--out", d,
           "--trace-format", "npy"]
    if bsky:
        cmd += ["--bsky", str(bsky), "--vo", str(vo)]
    if seed is not None:
        cmd += ["--road-seed", str(seed)]
    subprocess.run(cmd, check=True, capture_output=True)
    tr = read_trace(os.path.join(d, "trace.npy"))
    m = metrics.flatten(metrics.run_metrics(tr))
    m["impacts"] = m["dampers.L.bump_impacts"] + m["dampers.R.bump_impacts"]
    m["displacement.peak_abs_m"] = float(np.max(np.abs(np.concatenate((tr["d_L_m"],
                                                                        tr["d_R_m"])))))
    return m


@unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
class Sweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ride-sweep-test-")
        cls.file = os.path.join(cls.tmp, "sweep.toml")
        with open(cls.file, "w") as f:
            f.write(SWEEP)
        cls.out = os.path.join(cls.tmp, "out")
        cls.p = run_sweep(cls.file, cls.out, "--keep-traces")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_every_key_once_and_ok(self):
        self.assertEqual(self.p.returncode, 0, self.p.stderr)
        rows = rows_of(self.out)
        self.assertEqual(sorted(r["key"] for r in rows), sorted(KEYS))
        self.assertTrue(all(r["status"] == "ok" and r["attempts"] == "1" for r in rows))
        self.assertIn("9/9 runs", self.p.stderr)
        self.assertIn("ETA", self.p.stderr)

    def test_metrics_equal_single_runs(self):
        rows = {r["key"]: r for r in rows_of(self.out)}
        for key, args in (
                (KEYS[0], ("lab-heave-3.5hz", "lab-3.5hz", "stock")),
                (KEYS[2], ("lab-heave-3.5hz", "lab-3.5hz", "hsac", 90000, 100)),
                ("route__table-3.2__hsac_bsky90000_vo100__seed2__dur1",
                 ("route", "table-3.2", "hsac", 90000, 100, 2)),
                ("route__table-3.2__stock__seed1__dur1", ("route", "table-3.2", "stock",
                                                          None, None, 1))):
            alone = single_run(self.tmp, *args)
            for m in sweep.METRICS:
                self.assertEqual(float(rows[key][m]), float(alone[m]), f"{key} {m}")
        seeds = {k: rows[k]["accel.a_L_mps2.rms_mps2"] for k in KEYS[3:5]}
        self.assertNotEqual(*seeds.values(), "the two road seeds gave the same road")

    def test_kept_traces_are_the_runs(self):
        rows = {r["key"]: r for r in rows_of(self.out)}
        for key in KEYS:
            d = os.path.join(self.out, "runs", key)
            self.assertTrue(os.path.isfile(os.path.join(d, "bus.log")), key)
            m = metrics.flatten(metrics.run_metrics(read_trace(os.path.join(d, "trace.npy"))))
            self.assertEqual(float(rows[key]["accel.a_R_mps2.vdv_mps175"]),
                             m["accel.a_R_mps2.vdv_mps175"], key)

    def test_summary_against_numpy(self):
        rows = [r for r in rows_of(self.out) if r["scenario"] == "route"]
        with open(os.path.join(self.out, "summary.csv"), newline="") as f:
            summ = {(r["scenario"], r["config"], r["metric"]): r for r in csv.DictReader(f)}
        m = "accel.a_L_mps2.wrms_mps2"
        by = {}
        for r in rows:
            by.setdefault(r["config"], {})[r["road_seed"]] = float(r[m])
        for cfg, vals in by.items():
            s = summ[("route", cfg, m)]
            v = np.array(list(vals.values()))
            self.assertEqual(int(s["n"]), 2)
            for col, ref in (("median", np.median(v)), ("p5", np.percentile(v, 5)),
                             ("p95", np.percentile(v, 95)), ("worst", v.max())):
                self.assertAlmostEqual(float(s[col]), ref, delta=1e-5 * abs(ref), msg=col)
            imp = np.array([100 * (by["stock"][sd] - vals[sd]) / by["stock"][sd]
                            for sd in vals])
            s = summ[("route", cfg, "improvement_pct." + m)]
            self.assertAlmostEqual(float(s["worst"]), imp.min(), delta=1e-4)
            self.assertAlmostEqual(float(s["median"]), np.median(imp), delta=1e-4)
        self.assertTrue(os.path.getsize(os.path.join(self.out, "boxplot.png")) > 1000)

    def test_resume_runs_only_the_missing_keys(self):
        out = os.path.join(self.tmp, "resume")
        shutil.copytree(self.out, out)
        path = os.path.join(out, "results.csv")
        with open(path) as f:
            lines = f.read().splitlines(keepends=True)
        kept = lines[:5]                      # the header and 4 finished runs
        cut = lines[5][: len(lines[5]) // 2]  # a row a crash cut in the middle
        with open(path, "w") as f:
            f.writelines(kept + [cut])
        p = run_sweep(self.file, out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("5 now, 4 resumed", p.stdout)
        rows = rows_of(out)
        self.assertEqual(sorted(r["key"] for r in rows), sorted(KEYS))
        with open(path) as f:
            again = f.read().splitlines(keepends=True)
        self.assertEqual(again[:5], kept, "a finished run was rerun or rewritten")
        p = run_sweep(self.file, out)   # all done: nothing runs
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("0 now, 9 resumed", p.stdout)
        self.assertEqual(len(rows_of(out)), 9)


@unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
class ExistingCluster(unittest.TestCase):
    """The same sweep on a cluster the engine did not start: a `dask scheduler` and two
    `dask worker` processes from the venv, reached through --scheduler-file (as a Slurm
    launch would hand it over) and through --scheduler tcp://HOST:PORT; every key once, the
    metrics equal to the LocalCluster sweep's, and the cluster left running."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ride-sweep-cluster-")
        cls.file = os.path.join(cls.tmp, "sweep.toml")
        with open(cls.file, "w") as f:
            f.write(SWEEP)
        cls.sched_file = os.path.join(cls.tmp, "scheduler.json")
        dask = os.path.join(os.path.dirname(sys.executable), "dask")
        log = open(os.path.join(cls.tmp, "cluster.log"), "w")
        # as tools/ride/README.md "Sweeps" says: the scheduler (it unpickles the task graph)
        # and the workers import the ride package from the repository's tools/
        env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "tools"))
        cls.procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                       "--no-dashboard", "--scheduler-file", cls.sched_file],
                                      stdout=log, stderr=log, env=env)]
        deadline = time.monotonic() + 60
        while not os.path.isfile(cls.sched_file) and time.monotonic() < deadline:
            time.sleep(0.2)
        cls.procs += [subprocess.Popen([dask, "worker", "--scheduler-file", cls.sched_file,
                                        "--nworkers", "1", "--nthreads", "1",
                                        "--no-dashboard", "--local-directory", cls.tmp],
                                       stdout=log, stderr=log, env=env) for _ in range(2)]
        cls.local = os.path.join(cls.tmp, "local")
        cls.p_local = run_sweep(cls.file, cls.local)

    @classmethod
    def tearDownClass(cls):
        for p in cls.procs:
            p.terminate()
        for p in cls.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def check_same_as_local(self, out, p):
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(self.p_local.returncode, 0, self.p_local.stderr)
        got = {r["key"]: r for r in rows_of(out)}
        want = {r["key"]: r for r in rows_of(self.local)}
        self.assertEqual(sorted(got), sorted(KEYS))
        for key in KEYS:
            self.assertEqual(got[key]["status"], "ok", key)
            for m in sweep.METRICS:
                self.assertEqual(got[key][m], want[key][m], f"{key} {m}")
        for proc in self.procs:
            self.assertIsNone(proc.poll(), "the sweep stopped a cluster it did not start")

    def test_scheduler_file(self):
        self.assertTrue(os.path.isfile(self.sched_file), "dask scheduler did not start")
        out = os.path.join(self.tmp, "by-file")
        self.check_same_as_local(out, run_sweep(self.file, out, "--scheduler-file",
                                                self.sched_file))

    def test_scheduler_address(self):
        import json
        with open(self.sched_file) as f:
            address = json.load(f)["address"]
        self.assertTrue(address.startswith("tcp://127.0.0.1:"), address)
        out = os.path.join(self.tmp, "by-address")
        self.check_same_as_local(out, run_sweep(self.file, out, "--scheduler", address))


class Robustness(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="ride-sweep-test-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def write(self, text):
        path = os.path.join(self.tmp, "sweep.toml")
        with open(path, "w") as f:
            f.write(text)
        return path

    def assert_nothing_left(self):
        """No scratch directory outside dask's worker directories (dask purges those of
        a dead worker) and no cabsusp-hil of this test alive once the tool has exited."""
        import psutil   # a dependency of distributed
        left = [os.path.join(d, n) for d, dirs, _ in os.walk(self.tmp)
                if "dask-scratch-space" not in os.path.relpath(d, self.tmp).split(os.sep)
                for n in dirs if n.startswith("cabsusp-run-")]
        self.assertEqual(left, [])
        deadline = time.monotonic() + 5   # a SIGKILL on the worker's death: asynchronous
        while True:
            alive = []
            for p in psutil.process_iter(["cmdline"]):
                cmd = " ".join(p.info["cmdline"] or [])
                if "cabsusp-hil" in cmd and self.tmp in cmd:
                    alive.append(p.pid)
            if not alive or time.monotonic() > deadline:
                break
            time.sleep(0.2)
        self.assertEqual(alive, [], "cabsusp-hil processes outlived the tool")

    def test_worker_killed_mid_sweep(self):
        import psutil   # a dependency of distributed
        # Runs long enough (20 s simulated, about 0.1 s each at today's speed) and polled
        # often enough that a worker is caught running one: with 2 s runs the sweep could
        # finish between two looks.
        path = self.write('[run]\nduration_s = 20.0\n[axes]\nscenarios = ["route"]\n'
                          'controllers = ["stock", "hsac"]\nroad_seeds = "1-8"\n')
        out = os.path.join(self.tmp, "out")
        env = dict(os.environ, CABSUSP_HIL=HIL, TMPDIR=self.tmp)
        proc = subprocess.Popen([sys.executable, TOOL, path, "--out", out, "--jobs", "2"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                env=env)
        try:
            killed = None
            deadline = time.monotonic() + 120
            while killed is None and time.monotonic() < deadline and proc.poll() is None:
                time.sleep(0.02)
                res = os.path.join(out, "results.csv")
                if not os.path.exists(res) or len(rows_of(out)) < 1:
                    continue
                # a LocalCluster worker: a spawned child of the sweep running a cabsusp-hil
                for child in psutil.Process(proc.pid).children():
                    try:
                        busy = any("cabsusp-hil" in " ".join(g.cmdline())
                                   for g in child.children())
                        if "spawn_main" in " ".join(child.cmdline()) and busy:
                            killed = child.pid
                            os.kill(killed, signal.SIGKILL)
                            break
                    except psutil.NoSuchProcess:
                        continue
            stdout, stderr = proc.communicate(timeout=180)
        finally:
            if proc.poll() is None:
                proc.kill()
        self.assertIsNotNone(killed, "no busy worker was found to kill")
        self.assertEqual(proc.returncode, 0, stderr)
        self.assert_nothing_left()
        keys = [r["key"] for r in rows_of(out)]
        self.assertEqual(len(keys), 16)
        self.assertEqual(len(set(keys)), 16)
        self.assertTrue(all(r["status"] == "ok" for r in rows_of(out)))

    def test_ctrl_c_then_resume(self):
        path = self.write('[run]\nduration_s = 1.0\n[axes]\nscenarios = ["route"]\n'
                          'controllers = ["stock", "hsac"]\nroad_seeds = "1-12"\n')
        out = os.path.join(self.tmp, "out")
        res = os.path.join(out, "results.csv")
        env = dict(os.environ, CABSUSP_HIL=HIL, TMPDIR=self.tmp)
        proc = subprocess.Popen([sys.executable, TOOL, path, "--out", out, "--jobs", "2"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                env=env, start_new_session=True)
        try:
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline and proc.poll() is None and not (
                    os.path.exists(res) and len(rows_of(out)) >= 3):
                time.sleep(0.1)
            os.killpg(proc.pid, signal.SIGINT)   # as Ctrl-C: the whole process group
            _, stderr = proc.communicate(timeout=60)
        finally:
            if proc.poll() is None:
                proc.kill()
        self.assertEqual(proc.returncode, 1, stderr)
        self.assertIn("stopped by SIGINT", stderr)
        self.assertNotIn("Traceback", stderr)
        self.assert_nothing_left()
        # the finished runs (a run the signal itself stopped may be there as failed: it
        # is run again)
        with open(res) as f:
            before = [l for l in f.read().splitlines(keepends=True)[1:] if ",ok," in l]
        n = len(before)
        self.assertTrue(3 <= n < 24, n)
        p = run_sweep(path, out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"{24 - n} now, {n} resumed", p.stdout)
        with open(res) as f:
            after = f.read().splitlines(keepends=True)
        self.assertEqual(after[1:n + 1], before, "a finished run was rerun or rewritten")
        # a run the signal stopped keeps its failed row, its rerun's row comes after it
        rows = rows_of(out)
        last = {r["key"]: r for r in rows}
        self.assertEqual(len(last), 24)
        self.assertTrue(all(r["status"] == "ok" for r in last.values()))
        self.assertEqual(len(rows), 24 + sum(r["status"] == "failed" for r in rows))

    def test_failed_run_recorded_retried_and_rerun(self):
        path = self.write('[run]\nduration_s = 0.5\n[axes]\nscenarios = ["lab-heave-3.5hz"]\n'
                          'controllers = ["stock"]\n')
        log = os.path.join(self.tmp, "calls")
        fake = os.path.join(self.tmp, "fake-hil")
        with open(fake, "w") as f:   # checks pass, every run fails
            f.write(f'#!/bin/sh\nfor a; do [ "$a" = --check ] && exec "{HIL}" "$@"; done\n'
                    f'echo run >> "{log}"\necho "cabsusp-hil: run failed: injected" >&2\n'
                    'exit 1\n')
        os.chmod(fake, 0o755)
        out = os.path.join(self.tmp, "out")
        p = run_sweep(path, out, hil=fake)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("FAILED", p.stderr)
        with open(log) as f:
            self.assertEqual(f.read().count("run"), 2, "not tried exactly twice")
        (row,) = rows_of(out)
        self.assertEqual((row["status"], row["attempts"]), ("failed", "2"))
        self.assertIn("injected", row["error"])
        self.assertFalse(os.path.exists(os.path.join(out, "summary.csv")))
        p = run_sweep(path, out)
        self.assertEqual(p.returncode, 0, p.stderr)
        # the failed row stays on record, the rerun's row (the one that counts) after it
        first, row = rows_of(out)
        self.assertEqual((first["status"], first["key"]), ("failed", row["key"]))
        self.assertEqual((row["status"], row["attempts"]), ("ok", "1"))
        p = run_sweep(path, out)   # all ok: the compaction leaves the last row of the key
        self.assertEqual(p.returncode, 0, p.stderr)
        (row,) = rows_of(out)
        self.assertEqual(row["status"], "ok")

    def test_unwritable_results_exit_1_rows_kept(self):
        path = self.write('[run]\nduration_s = 0.5\n[axes]\nscenarios = ["lab-heave-3.5hz"]\n'
                          'controllers = ["stock", "off"]\n')
        out = os.path.join(self.tmp, "out")
        add, calls = sweep.Results.add, []

        def full_after_one(table, row):   # the disk fills up after the first row
            calls.append(row["key"])
            if len(calls) > 1:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            add(table, row)

        err = io.StringIO()
        with unittest.mock.patch.object(sweep.Results, "add", full_after_one), \
                unittest.mock.patch.dict(os.environ, CABSUSP_HIL=HIL), \
                contextlib.redirect_stderr(err):
            rc = sweep.main([path, "--out", out, "--jobs", "1", "--quiet"])
        self.assertEqual(rc, 1, err.getvalue())
        self.assertIn(os.path.join(out, "results.csv") + ": cannot write the row of "
                      + calls[1], err.getvalue())
        self.assertIn(os.strerror(errno.ENOSPC), err.getvalue())
        self.assertEqual([r["key"] for r in rows_of(out)], calls[:1])


class Keys(unittest.TestCase):
    """The K_F, endstop-zone and schedule-scale axes: which controllers take them, the keys,
    the options."""

    def test_new_axes(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.toml")
            with open(path, "w") as f:
                f.write('[run]\nduration_s = 1\n[axes]\nscenarios = ["lab-heave-3.5hz"]\n'
                        'controllers = ["stock", "sa", "hsac"]\nkf_n_per_a = [1000, 1400]\n'
                        'endstop_zone_mm = [14, 15.5]\nschedule_scale = [0, 1.25]\n')
            sw = sweep.load(path)
        pre = "lab-heave-3.5hz__lab-3.5hz__"
        # stock takes none; sa K_F only; hsac all three (K_F outer, the scale inner)
        want = ["stock", "sa_bsky50000_kf1000", "sa_bsky50000_kf1400"] + [
            f"hsac_bsky50000_vo100_kf{k}_zone{z}_sched{x}" for k in (1000, 1400)
            for z in ("14", "15.5") for x in ("0", "1.25")]
        self.assertEqual([r["key"] for r in sw["runs"]], [pre + c + "__dur1" for c in want])
        by = {r["config"]: r for r in sw["runs"]}
        cmd = sweep.hil_command("H", by["hsac_bsky50000_vo100_kf1400_zone15.5_sched1.25"], 1.0)
        self.assertEqual(cmd[cmd.index("--kf") + 1], "1400")
        self.assertEqual(cmd[cmd.index("--endstop-zone-mm") + 1], "15.5")
        self.assertEqual(cmd[cmd.index("--schedule-scale") + 1], "1.25")
        cmd = sweep.hil_command("H", by["sa_bsky50000_kf1000"], 1.0)
        self.assertFalse({"--endstop-zone-mm", "--schedule-scale"} & set(cmd))
        self.assertEqual(cmd[cmd.index("--kf") + 1], "1000")
        self.assertFalse({"--kf", "--endstop-zone-mm", "--schedule-scale"} & set(
            sweep.hil_command("H", by["stock"], 1.0)))
        # the same file again: the same keys (a resumed sweep finds its rows)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.toml")
            with open(path, "w") as f:
                f.write('[run]\nduration_s = 1\n[axes]\nscenarios = ["lab-heave-3.5hz"]\n'
                        'controllers = ["stock", "sa", "hsac"]\nkf_n_per_a = [1000, 1400]\n'
                        'endstop_zone_mm = [14.0, 15.50]\nschedule_scale = [0.0, 1.250]\n')
            self.assertEqual([r["key"] for r in sweep.load(path)["runs"]],
                             [r["key"] for r in sw["runs"]])


class ScenarioAxes(unittest.TestCase):
    """speed_mph and sleeper_mass_kg: which scenarios take them, the keys, the options; a
    results table of the version before them resumes."""

    def load(self, text):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.toml")
            with open(path, "w") as f:
                f.write(text)
            return sweep.load(path)

    def test_keys_and_options(self):
        sw = self.load('[axes]\nscenarios = ["road-bump-35mph", "lab-heave-3.5hz", '
                       '"road-sleeper-heavy"]\ncontrollers = ["stock"]\n'
                       'speed_mph = [35, 40.5]\nsleeper_mass_kg = [-100, 0, 120.25]\n')
        # written out: the bump takes the speed only, the lab neither, the sleeper both
        want = (["road-bump-35mph__table-3.2__stock__speed35",
                 "road-bump-35mph__table-3.2__stock__speed40.5",
                 "lab-heave-3.5hz__lab-3.5hz__stock"]
                + [f"road-sleeper-heavy__table-3.2__stock__speed{v}__sleeper{m}"
                   for v in ("35", "40.5") for m in ("-100", "0", "120.25")])
        self.assertEqual([r["key"] for r in sw["runs"]], want)
        self.assertEqual(sw["not_taken"], [("road-bump-35mph", "sleeper_mass_kg"),
                                           ("lab-heave-3.5hz", "speed_mph"),
                                           ("lab-heave-3.5hz", "sleeper_mass_kg")])
        by = {r["key"]: r for r in sw["runs"]}
        cmd = sweep.hil_command("H", by[want[-1]], None)
        self.assertEqual(cmd[cmd.index("--speed-mph") + 1], "40.5")
        self.assertEqual(cmd[cmd.index("--sleeper-mass-kg") + 1], "120.25")
        cmd = sweep.hil_command("H", by[want[0]], None)
        self.assertEqual(cmd[cmd.index("--speed-mph") + 1], "35")
        self.assertNotIn("--sleeper-mass-kg", cmd)
        self.assertFalse({"--speed-mph", "--sleeper-mass-kg"} & set(
            sweep.hil_command("H", by[want[2]], None)))
        # -0.0 is 0: key and option "0", not "-0" (number_list: also schedule_scale)
        zero = self.load('[axes]\nscenarios = ["road-sleeper-heavy"]\ncontrollers = ["hsac"]\n'
                         'sleeper_mass_kg = [-0.0]\nschedule_scale = [-0.0]\n')
        (r0,) = zero["runs"]
        self.assertTrue(r0["key"].endswith("_sched0__sleeper0"), r0["key"])
        cmd = sweep.hil_command("H", r0, None)
        self.assertEqual(cmd[cmd.index("--sleeper-mass-kg") + 1], "0")
        self.assertEqual(cmd[cmd.index("--schedule-scale") + 1], "0")
        # 35.0 and 35 are one key
        again = self.load('[axes]\nscenarios = ["road-bump-35mph"]\ncontrollers = ["stock"]\n'
                          'speed_mph = [35.0, 40.50]\n')
        self.assertEqual([r["key"] for r in again["runs"]], want[:2])

    def test_without_the_axes_the_old_keys(self):
        sw = self.load(SWEEP)
        self.assertEqual(sorted(r["key"] for r in sw["runs"]), sorted(KEYS))
        self.assertEqual(sw["not_taken"], [])
        for r in sw["runs"]:
            self.assertFalse({"--speed-mph", "--sleeper-mass-kg"}
                             & set(sweep.hil_command("H", r, 1.0)))

    def test_old_results_table_resumes(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "results.csv")
            # the header of the version before the axes, written out (frozen): not derived
            # from the current one
            old = ["key", "status", "attempts", "error", "scenario", "params", "config",
                   "controller", "bsky_nspm", "vo_mmps", "kf_n_per_a", "endstop_zone_mm",
                   "schedule_scale", "road_seed", "duration_s", "wall_s", "worker",
                   "accel.a_L_mps2.rms_mps2", "accel.a_R_mps2.rms_mps2",
                   "accel.a_L_mps2.wrms_mps2", "accel.a_R_mps2.wrms_mps2",
                   "accel.a_L_mps2.vdv_mps175", "accel.a_R_mps2.vdv_mps175",
                   "bpost_total.av_mps2", "displacement.peak_abs_m", "impacts",
                   "dampers.L.endstop_time_s", "dampers.R.endstop_time_s",
                   "dampers.L.current_mean_a", "dampers.R.current_mean_a"]
            row = ({h: "" for h in old} | {m: "1.0" for m in sweep.METRICS}
                   | {"key": "k1", "status": "ok", "scenario": "route"})
            with open(path, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(old)
                w.writerow([row[h] for h in old])
            t = sweep.Results(path)
            t.close()
            self.assertEqual(list(t.done), ["k1"])
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
            self.assertEqual(rows[0], sweep.HEAD)
            back = dict(zip(sweep.HEAD, rows[1]))
            self.assertEqual((back["key"], back["scenario"], back["speed_mph"]),
                             ("k1", "route", ""))


    def test_a_row_with_a_metric_not_finite_is_no_finished_run(self):
        # resume: an ok row whose headline metric is NaN, inf or empty is run again (its
        # row kept until the new one follows), not summarised with that metric left out
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "results.csv")
            m = sweep.METRICS[2]
            with open(path, "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(sweep.HEAD)
                for key, v in (("k1", "0.5"), ("k2", "nan"), ("k3", "inf"), ("k4", "")):
                    row = {h: "" for h in sweep.HEAD} | {h: "1.0" for h in sweep.METRICS}
                    w.writerow([(row | {"key": key, "status": "ok", m: v})[h]
                                for h in sweep.HEAD])
            t = sweep.Results(path)
            t.close()
            self.assertEqual(list(t.done), ["k1"])
            self.assertEqual(t.redo, [("k2", m, "nan"), ("k3", m, "inf"), ("k4", m, "")])
            self.assertEqual(sorted(sweep.read_results(path)), ["k1", "k2", "k3", "k4"])

    @unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
    def test_a_nan_row_is_run_again(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.toml")
            with open(path, "w") as f:
                f.write('[run]\nduration_s = 0.1\n[axes]\nscenarios = ["still"]\n'
                        'controllers = ["stock"]\n')
            out = os.path.join(d, "out")
            self.assertEqual(run_sweep(path, out).returncode, 0)
            rows = rows_of(out)
            m = "accel.a_L_mps2.wrms_mps2"
            good = rows[0][m]
            rows[0][m] = "nan"
            with open(os.path.join(out, "results.csv"), "w", newline="") as f:
                w = csv.DictWriter(f, sweep.HEAD)
                w.writeheader()
                w.writerows(rows)
            p = run_sweep(path, out)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn(f"{rows[0]['key']}: {m} 'nan' is not a finite number: not a "
                          "finished run, run again", p.stderr)
            self.assertIn("1 runs (1 now, 0 resumed)", p.stdout)
            after = rows_of(out)
            self.assertEqual(after[-1][m], good)
            with open(os.path.join(out, "summary.csv"), newline="") as f:
                summ = {r["metric"]: r for r in csv.DictReader(f)}
            self.assertEqual(summ[m]["n"], "1")


class OverrideErrors(unittest.TestCase):
    """Which axis a cabsusp-hil --check refusal blames: the option's own error or one that
    follows from it (hil/README.md), never a substring elsewhere in the line."""

    def test_shapes(self):
        k = sweep._override_key
        self.assertEqual(k("cabsusp-hil: option --speed-mph: out of range [0, 90], got 95 "
                           "(it replaces s.toml:input.speed_mph)"), "axes.speed_mph")
        self.assertEqual(k("cabsusp-hil: s.toml:road.bump[0].at_m: at 20 m, but ... never "
                           "reached (line 17) (with option --speed-mph for input.speed_mph)"),
                         "axes.speed_mph")
        self.assertEqual(k("cabsusp-hil: option --sleeper-mass-kg: sleeper load: -500 kg ..."),
                         "axes.sleeper_mass_kg")
        self.assertIsNone(k("cabsusp-hil: s.toml:sensor.noise_rms_mv: must be >= 0 (wrong "
                            "sign), got -1 (line 30)"))
        self.assertIsNone(k("cabsusp-hil: s.toml:name: see --speed-mph (line 2)"))


@unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
class SpeedSweep(unittest.TestCase):
    """A tiny sweep over two speeds of the 35 mph bump (2 s: the bump is met at both)."""

    def test_two_speeds(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "speeds.toml")
            with open(path, "w") as f:
                f.write('[run]\nduration_s = 2\n[axes]\nscenarios = ["road-bump-35mph"]\n'
                        'controllers = ["stock", "hsac"]\nspeed_mph = [30, 40]\n')
            out = os.path.join(d, "out")
            p = run_sweep(path, out)
            self.assertEqual(p.returncode, 0, p.stderr)
            rows = {r["key"]: r for r in rows_of(out)}
            pre = "road-bump-35mph__table-3.2__"
            keys = [pre + c + f"__speed{v}__dur2" for c in ("stock", "hsac_bsky50000_vo100")
                    for v in (30, 40)]
            self.assertEqual(sorted(rows), sorted(keys))
            m = "accel.a_L_mps2.wrms_mps2"
            for key, ctl, v in ((keys[0], "stock", "30"), (keys[3], "hsac", "40")):
                run = tempfile.mkdtemp(dir=d)
                r = subprocess.run([HIL, "run", "--scenario", "road-bump-35mph", "--controller",
                                    ctl, "--speed-mph", v, "--duration", "2", "--out", run,
                                    "--trace-format", "npy"], capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn(f"scenario_overrides=speed_mph:{v}", r.stdout)
                alone = metrics.flatten(metrics.run_metrics(
                    read_trace(os.path.join(run, "trace.npy"))))
                self.assertEqual(float(rows[key][m]), alone[m], key)
                self.assertEqual(float(rows[key]["speed_mph"]), float(v))
            self.assertNotEqual(rows[keys[0]][m], rows[keys[1]][m],
                                "30 and 40 mph gave the same run")
            with open(os.path.join(out, "summary.csv"), newline="") as f:
                summ = {(r["speed_mph"], r["config"], r["metric"]): r
                        for r in csv.DictReader(f)}
            for i, v in enumerate(("30.0", "40.0")):
                stock, hsac = float(rows[keys[i]][m]), float(rows[keys[2 + i]][m])
                self.assertEqual(int(summ[(v, "stock", m)]["n"]), 1)
                self.assertAlmostEqual(float(summ[(v, "hsac_bsky50000_vo100", m)]["median"]),
                                       hsac, delta=1e-5 * hsac)
                # the improvement over stock at the same speed
                imp = summ[(v, "hsac_bsky50000_vo100", "improvement_pct." + m)]
                self.assertAlmostEqual(float(imp["median"]), 100 * (stock - hsac) / stock,
                                       delta=1e-4)

    def test_refused_by_the_check(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            # 1 mph: the bump 20 m ahead is out of reach in the file's 6 s
            with open(path, "w") as f:
                f.write('[axes]\nscenarios = ["road-bump-35mph"]\ncontrollers = ["stock"]\n'
                        'speed_mph = [35, 1]\n')
            p = run_sweep(path, os.path.join(d, "out"))
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(f"{path}:axes.speed_mph: scenario road-bump-35mph", p.stderr)
            self.assertIn("road.bump[0].at_m", p.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "out")))

    def test_unrelated_key_is_the_scenarios(self):
        with tempfile.TemporaryDirectory() as d:
            noisy = os.path.join(d, "road-bump-noisy.toml")
            with open(os.path.join(ROOT, "plant", "scenarios", "road-bump-35mph.toml")) as f:
                text = f.read()
            with open(noisy, "w") as f:
                f.write(text.replace('name = "road-bump-35mph"', 'name = "road-bump-noisy"')
                        + "\n[sensor]\nnoise_rms_mv = -1.0\nnoise_seed = 1\n")
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write(f'[axes]\nscenarios = ["{noisy}"]\ncontrollers = ["stock"]\n'
                        'speed_mph = [40]\n')
            p = run_sweep(path, os.path.join(d, "out"))
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(f"{path}:axes.scenarios: scenario road-bump-noisy", p.stderr)
            self.assertIn("sensor.noise_rms_mv: must be >= 0", p.stderr)
            self.assertNotIn("axes.speed_mph", p.stderr)


@unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
class SleeperSweep(unittest.TestCase):
    """Two sleeper loads (1 s): each controller row against stock at the same load."""

    def test_stock_per_load(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "loads.toml")
            with open(path, "w") as f:
                f.write('[run]\nduration_s = 1\n[axes]\nscenarios = ["road-sleeper-heavy"]\n'
                        'controllers = ["stock", "hsac"]\nsleeper_mass_kg = [0, 400]\n')
            out = os.path.join(d, "out")
            p = run_sweep(path, out)
            self.assertEqual(p.returncode, 0, p.stderr)
            rows = {(r["config"], r["sleeper_mass_kg"]): r for r in rows_of(out)}
            m = "accel.a_L_mps2.wrms_mps2"
            with open(os.path.join(out, "summary.csv"), newline="") as f:
                summ = {(r["sleeper_mass_kg"], r["config"], r["metric"]): r
                        for r in csv.DictReader(f)}
            stocks = []
            for kg in ("0.0", "400.0"):
                stock = float(rows[("stock", kg)][m])
                hsac = float(rows[("hsac_bsky50000_vo100", kg)][m])
                stocks.append(stock)
                self.assertEqual(int(summ[(kg, "stock", m)]["n"]), 1)
                imp = summ[(kg, "hsac_bsky50000_vo100", "improvement_pct." + m)]
                self.assertAlmostEqual(float(imp["median"]), 100 * (stock - hsac) / stock,
                                       delta=1e-4)
            self.assertNotEqual(stocks[0], stocks[1], "0 and 400 kg gave the same stock run")


class BadInput(unittest.TestCase):
    """Refused on load, before a cluster or a run: exit 2, FILE:KEY on stderr."""

    def check(self, text, *expect):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write(text)
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                rc = sweep.main([path, "--out", os.path.join(d, "out")])
            self.assertEqual(rc, 2, err.getvalue())
            for e in expect:
                self.assertIn(e.replace("FILE", path), err.getvalue())
            self.assertFalse(os.path.exists(os.path.join(d, "out")))

    def test_bad_files(self):
        ok = '[axes]\nscenarios = ["lab-heave-3.5hz"]\ncontrollers = ["stock"]\n'
        self.check('[axes\n', "FILE: not TOML", "line 1")
        self.check(ok + "speed_mps = [10]\n", "FILE:axes.speed_mps: unknown axis")
        self.check(ok + "[sweep]\n", "FILE:sweep: unknown key")
        self.check(ok + "[run]\nduraton_s = 1\n", "FILE:run.duraton_s: unknown key")
        self.check(ok + "[run]\nduration_s = -1\n", "FILE:run.duration_s:")
        # a trace of 6 samples has no PSD: every run would fail its metrics
        self.check(ok + "[run]\nduration_s = 0.005\n", "FILE:run.duration_s: 0.005 s is too "
                   "short: at least 0.007 s (the metrics need 8 samples of 1 ms)")
        self.check(ok.replace("lab-heave-3.5hz", "no-such-road"),
                   "FILE:axes.scenarios: unknown scenario 'no-such-road'")
        self.check(ok.replace('"stock"', '"skyhook"'), "FILE:axes.controllers: unknown")
        self.check(ok + "bsky_nspm = [50001]\n", "FILE:axes.bsky_nspm: 50001")
        self.check(ok + "vo_mmps = [100, 100]\n", "FILE:axes.vo_mmps: a value is given twice")
        self.check(ok + 'road_seeds = "3-1"\n', "FILE:axes.road_seeds:", "reversed")
        self.check(ok + "kf_n_per_a = [99]\n", "FILE:axes.kf_n_per_a: 99 is not in 100..20000")
        self.check(ok + "kf_n_per_a = [1200.5]\n", "FILE:axes.kf_n_per_a: 1200.5 is not a")
        self.check(ok + "endstop_zone_mm = [24.5]\n",
                   "FILE:axes.endstop_zone_mm: 24.5 is not in 1..24 mm")
        self.check(ok + "endstop_zone_mm = [15.0001]\n", "steps of 0.001")
        self.check(ok + "endstop_zone_mm = [15, 15.0]\n", "a value is given twice")
        self.check(ok + "schedule_scale = [4.5]\n",
                   "FILE:axes.schedule_scale: 4.5 is not in 0..4 in steps of 0.001")
        self.check(ok + 'params = ["nope"]\n', "FILE:axes.params: unknown params 'nope'")
        self.check(ok + "speed_mph = [95]\n",
                   "FILE:axes.speed_mph: 95 is not in 0..90 mph in steps of 0.001")
        self.check(ok + "speed_mph = [40, 40.0]\n", "FILE:axes.speed_mph: a value is given twice")
        self.check(ok + 'sleeper_mass_kg = ["heavy"]\n',
                   "FILE:axes.sleeper_mass_kg: 'heavy' is not in -500..2000 kg")
        self.check(ok + "sleeper_mass_kg = [-500.5]\n", "FILE:axes.sleeper_mass_kg: -500.5")
        self.check('[axes]\ncontrollers = ["stock"]\n', "FILE:axes.scenarios: missing")
        # one name, two files: they would share the runs' key
        route = os.path.join(ROOT, "plant", "scenarios", "route.toml")
        self.check(f'[axes]\nscenarios = ["route", "{route}"]\ncontrollers = ["stock"]\n',
                   "FILE:axes.scenarios:", "both named 'route'")
        params = os.path.join(ROOT, "plant", "params", "table-3.2.toml")
        self.check(ok + f'params = ["table-3.2", "{params}"]\n',
                   "FILE:axes.params:", "both named 'table-3.2'")

    def test_empty_options(self):
        # an --out of '' would be the working directory; '' names no build or cluster
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ok.toml")
            with open(path, "w") as f:
                f.write('[axes]\nscenarios = ["still"]\ncontrollers = ["stock"]\n')
            for opt in ("--out", "--build", "--scheduler", "--scheduler-file"):
                with self.subTest(opt=opt):
                    args = [path, opt, ""] + ([] if opt == "--out" else
                                              ["--out", os.path.join(d, "out")])
                    err = io.StringIO()
                    with contextlib.redirect_stderr(err):
                        rc = sweep.main(args)
                    self.assertEqual(rc, 2, err.getvalue())
                    self.assertEqual(err.getvalue(), f"ride-sweep: {opt}: empty\n")
            # a $CABSUSP_HIL that is not an executable is refused, not passed over
            err = io.StringIO()
            with contextlib.redirect_stderr(err), \
                    unittest.mock.patch.dict(os.environ, {"CABSUSP_HIL": "/nonexist/hil"}):
                rc = sweep.main([path, "--out", os.path.join(d, "out")])
            self.assertEqual(rc, 2, err.getvalue())
            self.assertIn("$CABSUSP_HIL '/nonexist/hil': not an executable file",
                          err.getvalue())
            self.assertFalse(os.path.exists(os.path.join(d, "out")))

    def test_jobs_capped(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ok.toml")
            with open(path, "w") as f:
                f.write('[axes]\nscenarios = ["still"]\ncontrollers = ["stock"]\n')
            most = 4 * (os.cpu_count() or 1)
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                rc = sweep.main([path, "--out", os.path.join(d, "out"), "--jobs",
                                 str(most + 1)])
            self.assertEqual(rc, 2, err.getvalue())
            self.assertIn(f"--jobs {most + 1}: at most {most} (4 per core", err.getvalue())
            self.assertFalse(os.path.exists(os.path.join(d, "out")))

    def test_not_utf8(self):
        # a file of another encoding: exit 2 naming FILE:LINE, no traceback
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "latin1.toml")
            with open(path, "wb") as f:
                f.write(b'[axes]\nscenarios = ["still"] # caf\xe9\ncontrollers = ["stock"]\n')
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                rc = sweep.main([path, "--out", os.path.join(d, "out")])
            self.assertEqual(rc, 2, err.getvalue())
            self.assertEqual(err.getvalue(), f"ride-sweep: {path}:2: not UTF-8 (byte 0xE9)\n")
            self.assertFalse(os.path.exists(os.path.join(d, "out")))

    @unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
    def test_results_not_utf8(self):
        # the results table of a sweep to resume: refused and kept, before any run
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ok.toml")
            with open(path, "w") as f:
                f.write('[run]\nduration_s = 0.1\n[axes]\nscenarios = ["still"]\n'
                        'controllers = ["stock"]\n')
            out = os.path.join(d, "out")
            os.makedirs(out)
            table = os.path.join(out, "results.csv")
            text = (",".join(sweep.HEAD) + "\nx\xe9\n").encode("latin-1")
            with open(table, "wb") as f:
                f.write(text)
            p = run_sweep(path, out)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(f"{table}:2: not UTF-8 (byte 0xE9)", p.stderr)
            self.assertNotIn("Traceback", p.stderr)
            with open(table, "rb") as f:
                self.assertEqual(f.read(), text)

    @unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
    def test_duration_past_the_end_and_the_cli(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write('[run]\nduration_s = 40\n[axes]\nscenarios = ["road-bump-35mph"]\n'
                        'controllers = ["stock"]\n')
            p = run_sweep(path, os.path.join(d, "out"))
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn(f"{path}:run.duration_s: scenario road-bump-35mph", p.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "out")))


if __name__ == "__main__":
    unittest.main()
