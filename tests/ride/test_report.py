# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_report.py — the tools/ride-report contract: bad usage exits 2 naming
the scenario or configuration; a tiny matrix (two configurations, 0.5 s) writes
summary.csv (one row per run, every metric), README.md (tables, stock first, bold best,
Marcu's (2009) figure and the ratio) and one PNG per scenario; bad input (a bad scenario file,
--duration past its end) exits 2 before any run; a run that fails exits 1, names it and
leaves the report already in OUT as it was, naming its road seed if it has one;
--keep-traces keeps each run's trace.npy and bus.log under OUT/runs (else they are deleted);
--road-seeds runs each scenario with ISO 8608 components once per seed (a note for the
others), summary.csv names the road seed, the report gives the median and the worst; a
malformed seed list exits 2; --calibration writes its table. Needs CABSUSP_HIL (set by
the ctest registration); skipped without it.
"""

import csv
import os
import stat
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TOOL = os.path.join(ROOT, "tools", "ride-report")
HIL = os.environ.get("CABSUSP_HIL")


def report(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True,
                          timeout=120)


class Usage(unittest.TestCase):
    def test_unknown_scenario(self):
        p = report("--scenarios", "no-such-road", "--out", tempfile.mkdtemp())
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("no-such-road", p.stderr)

    def test_unknown_controller(self):
        p = report("--controllers", "stock,turbo", "--out", tempfile.mkdtemp())
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("turbo", p.stderr)

    def test_bad_seed_list(self):
        # one a range, one a list item (ride_seeds has every malformed form)
        for text, what in (("5-1", "reversed"), ("1,x", "'x'")):
            with self.subTest(text=text):
                p = report("--scenarios", "route", "--road-seeds", text, "--out",
                           tempfile.mkdtemp())
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertIn("--road-seeds", p.stderr)
                self.assertIn(what, p.stderr)

    def test_empty_lists_and_items(self):
        # '' is no list (it ran the whole matrix), 'a,' has an empty item, 'a,a' a repeat;
        # an empty path or interface names nothing
        for opt, text, what in (("--scenarios", "", "--scenarios: empty list"),
                                ("--controllers", "", "--controllers: empty list"),
                                ("--params", " , ", "--params: empty list"),
                                ("--controllers", "stock,", "--controllers 'stock,': an empty"),
                                ("--scenarios", "still,,route", "an empty item"),
                                ("--controllers", "stock,stock", "'stock' given twice"),
                                ("--road-seeds", "", "--road-seeds: empty seed list"),
                                ("--road-seeds", "1,", "--road-seeds: '' is not a seed"),
                                ("--bus", "", "--bus: empty"), ("--out", "", "--out: empty"),
                                ("--scheduler", "", "--scheduler: empty")):
            with self.subTest(opt=opt, text=text):
                args = [opt, text] + ([] if opt == "--out" else ["--out", tempfile.mkdtemp()])
                p = report(*args)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertEqual(p.stderr, f"ride-report: {p.stderr[13:]}")
                self.assertIn(what, p.stderr)
                self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)

    def test_jobs_capped(self):
        most = 4 * (os.cpu_count() or 1)
        p = report("--scenarios", "still", "--jobs", "1000", "--out", tempfile.mkdtemp())
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr, f"ride-report: --jobs 1000: at most {most} (4 per core of "
                         f"{os.cpu_count() or 1})\n")

    def test_duration_too_short_for_the_metrics(self):
        # refused before any run: a trace of 6 samples has no PSD, every run would fail
        for d in ("0.005", "0.0069"):
            p = report("--scenarios", "still", "--controllers", "stock", "--duration", d,
                       "--out", tempfile.mkdtemp())
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertEqual(p.stderr, f"ride-report: --duration: {d} s is too short: at least "
                             "0.007 s (the metrics need 8 samples of 1 ms)\n")

    def test_two_scenarios_of_one_name(self):
        # "route" and a path to route.toml would be one run key and one run folder
        path = os.path.join(ROOT, "plant", "scenarios", "route.toml")
        p = report("--scenarios", f"route,{path}", "--controllers", "stock", "--out",
                   tempfile.mkdtemp())
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("share the run route__table-3.2__stock", p.stderr)

    def test_calibration_takes_no_matrix(self):
        p = report("--calibration", "--scenarios", "road-bump-35mph", "--out", tempfile.mkdtemp())
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--calibration runs stock on route", p.stderr)
        self.assertIn("--scenarios", p.stderr)
        # nor a shorter run: Marcu's figures are of the whole route
        p = report("--calibration", "--duration", "5", "--out", tempfile.mkdtemp())
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("it takes no --duration", p.stderr)

    def test_help_not_written(self):
        # --help to a full device (one made here, c 1 7) or a closed stdout: exit 1, one
        # line (argparse alone drops it and exits 0)
        d = tempfile.mkdtemp()
        full = os.path.join(d, "full")
        try:
            os.mknod(full, 0o600 | stat.S_IFCHR, os.makedev(1, 7))
        except OSError as e:
            self.skipTest(f"mknod: {e.strerror}")
        self.addCleanup(os.remove, full)   # no device node left behind
        for tool in ("ride-report", "ride-sweep", "ride-tune"):
            with self.subTest(tool=tool), open(full, "w") as f:
                p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", tool), "--help"],
                                   stdout=f, stderr=subprocess.PIPE, text=True, timeout=60)
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertEqual(p.stderr, f"{tool}: stdout: No space left on device "
                                 "(help lost)\n")

    def test_unknown_matrix_and_option(self):
        self.assertEqual(report("--matrix", "huge").returncode, 2)
        self.assertEqual(report("--frobnicate").returncode, 2)
        self.assertEqual(report("--help").returncode, 0)


class Percentages(unittest.TestCase):
    def test_no_percentage_of_nothing(self):
        # Marcu's lab lines divide by MR on's RMS too: a base of 0 is n/a there as well
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from ride import report as rr
        self.assertEqual(rr.change_pct(1.5, 1.0), 50.0)
        for x, base in ((1.0, 0.0), (0.0, 0.0), (float("nan"), 1.0), (1.0, None)):
            self.assertIsNone(rr.change_pct(x, base), (x, base))
        m = {"accel.a_L_mps2.rms_mps2": 0.0, "displacement.peak_abs_m": 0.0}
        for scen in ("lab-heave-3.5hz", "lab-heave-7hz"):
            lines = rr.marcu_lines(scen, [{"config": c, "metrics": m} for c in ("on", "sa")],
                                   rr.load_marcu())
            self.assertTrue(any("n/a" in line for line in lines), lines)


@unittest.skipUnless(HIL and os.access(HIL, os.X_OK), "CABSUSP_HIL not set")
class Runs(unittest.TestCase):
    def test_tiny_matrix(self):
        out = tempfile.mkdtemp(prefix="ride_report_")
        p = subprocess.run([sys.executable, TOOL, "--scenarios", "lab-heave-3.5hz",
                            "--controllers", "stock,on,sa", "--duration", "0.5",
                            "--jobs", "2", "--out", out, "--quiet"],
                           capture_output=True, text=True, timeout=120,
                           env={**os.environ, "CABSUSP_HIL": HIL})
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("3/3 runs", p.stderr)            # the progress line
        with open(os.path.join(out, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([r["config"] for r in rows], ["stock", "on", "sa"])
        self.assertEqual({r["params"] for r in rows}, {"lab-3.5hz"})
        for key in ("accel.a_L_mps2.rms_mps2", "accel.a_bpost_z_mps2.wrms_mps2",
                    "accel.a_L_mps2.vdv_mps175", "displacement.d_R_m.peak_neg_m",
                    "dampers.L.bump_impacts", "dampers.R.saturation_time_s",
                    "clip.adc_acc_l"):
            self.assertTrue(all(r[key] != "" for r in rows), key)
        text = open(os.path.join(out, "README.md")).read()
        self.assertIn("| stock |", text)
        self.assertLess(text.index("| stock |"), text.index("| on |"))
        self.assertIn("**", text)
        self.assertIn("40–50 %", text)                  # Marcu's figure beside ours
        self.assertTrue(os.path.exists(os.path.join(out, "lab-heave-3.5hz__lab-3.5hz.png")))
        self.assertFalse(os.path.exists(os.path.join(out, "partial")))  # published

    def test_road_seeds(self):
        out = tempfile.mkdtemp(prefix="ride_report_")
        p = self.run_report(out, "--scenarios", "road-turn-left-25mph,road-bump-35mph",
                            "--controllers", "stock", "--road-seeds", "1,2", "--duration", "1",
                            "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("3/3 runs", p.stderr)        # two seeds for the turn, one bump run
        self.assertIn("road-bump-35mph has no ISO 8608 component", p.stderr)
        with open(os.path.join(out, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        got = sorted((r["scenario"], r["road_seed"]) for r in rows)
        self.assertEqual(got, [("road-bump-35mph", ""), ("road-turn-left-25mph", "1"),
                               ("road-turn-left-25mph", "2")])
        turn = [float(r["accel.a_L_mps2.rms_mps2"]) for r in rows
                if r["scenario"] == "road-turn-left-25mph"]
        self.assertNotAlmostEqual(turn[0], turn[1], places=4)   # two roads, not one
        with open(os.path.join(out, "README.md")) as f:
            text = f.read()
        self.assertIn("median over road seeds 1-2", text)
        self.assertIn("one run: no ISO 8608 component to reseed", text)
        # the headline's median of two seeds is their mean, the worst their larger
        head = text[text.index("median over road seeds 1-2"):]
        median_row = head[head.index("| stock |"):].splitlines()[0]
        worst = head[head.index("Worst over the 2 seeds"):]
        worst_row = worst[worst.index("| stock |"):].splitlines()[0]
        self.assertIn(f"{sum(turn) / 2:.3f}", median_row.replace("*", ""))
        self.assertIn(f"{max(turn):.3f}", worst_row.replace("*", ""))
        self.assertTrue(os.path.isdir(os.path.join(
            out, "runs", "road-turn-left-25mph__table-3.2__stock__seed2")))

    def test_a_base_of_zero_is_no_percentage(self):
        # stock's rear-cab RMS is exactly 0 where nothing moved (the cab at rest, a bump
        # not reached yet): the report is written, the change against it n/a
        for scen, dur in (("still", "0.3"), ("road-bump-35mph", "0.5")):
            with self.subTest(scenario=scen):
                out = tempfile.mkdtemp(prefix="ride_report_")
                p = self.run_report(out, "--scenarios", scen, "--controllers", "stock,hsac",
                                    "--duration", dur, "--jobs", "1")
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertNotIn("Traceback", p.stderr)
                with open(os.path.join(out, "README.md")) as f:
                    self.assertIn("Rear-cab RMS L against stock: hsac n/a.", f.read())
                self.assertFalse(os.path.exists(os.path.join(out, "partial")))

    def test_headline_not_written(self):
        # stdout a full device: the report is written, one line says the headline is lost
        out = tempfile.mkdtemp(prefix="ride_report_")
        full = os.path.join(out, "full")
        try:
            os.mknod(full, 0o600 | stat.S_IFCHR, os.makedev(1, 7))
        except OSError as e:
            self.skipTest(f"mknod: {e.strerror}")
        self.addCleanup(os.remove, full)
        rep = os.path.join(out, "r")
        with open(full, "w") as f:
            p = subprocess.run([sys.executable, TOOL, "--scenarios", "still", "--controllers",
                                "stock", "--duration", "0.1", "--jobs", "1", "--out", rep],
                               stdout=f, stderr=subprocess.PIPE, text=True, timeout=120,
                               env={**os.environ, "CABSUSP_HIL": HIL})
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertEqual(p.stderr.splitlines()[-1], "ride-report: stdout: No space left on "
                         f"device (the headline is lost; {rep} is written)")
        self.assertNotIn("Traceback", p.stderr)
        self.assertTrue(os.path.isfile(os.path.join(rep, "README.md")))

    def test_readme_commands_pass_their_checks(self):
        # every ride-report command of tools/ride/README.md gets past its up-front checks
        # (options, names, cabsusp-hil run --check of each scenario and duration): one
        # documented with --duration 10 for a 6 s scenario exited 2
        import shlex
        sys.path.insert(0, os.path.join(ROOT, "tools"))
        from ride import report as rr
        with open(os.path.join(ROOT, "tools", "ride", "README.md")) as f:
            text = f.read().replace("\\\n", " ")
        cmds = [shlex.split(line, comments=True)[1:] for line in text.splitlines()
                if line.startswith("tools/ride-report --")]
        self.assertGreaterEqual(len(cmds), 5)
        for args in cmds:
            with self.subTest(args=" ".join(args)):
                a = rr.parse_args(args)
                if a.calibration:
                    cal = rr.load_marcu()["calibration"]
                    runs = rr.build_matrix("full", [cal["scenario"]], [cal["config"]],
                                           [cal["params"]])
                else:
                    runs = rr.build_matrix(a.matrix, rr.split_list("--scenarios", a.scenarios),
                                           rr.split_list("--controllers", a.controllers),
                                           rr.split_list("--params", a.params))
                if a.road_seeds:
                    rr.seeds.parse_seed_list(a.road_seeds)
                self.assertIsNone(rr.duration_error(a.duration) if a.duration else None)
                rr.check_runs(HIL, runs, a.duration, 2, a.out)

    def test_which_cabsusp_hil(self):
        # an explicit --build wins over $CABSUSP_HIL; a $CABSUSP_HIL that is not an
        # executable is refused, not passed over for build/host's binary
        out = tempfile.mkdtemp(prefix="ride_report_")
        args = ("--scenarios", "still", "--controllers", "stock", "--duration", "0.1",
                "--jobs", "1")
        for bad in ("/nonexist/hil", out, ""):
            with self.subTest(env=bad):
                p = self.run_report(out, *args, hil=bad)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertEqual(p.stderr, f"ride-report: $CABSUSP_HIL {bad!r}: not an "
                                 "executable file (unset it to use build/host, or give "
                                 "--build)\n")
        build = os.path.dirname(os.path.dirname(os.path.abspath(HIL)))
        p = self.run_report(out, *args, "--build", build, hil="/nonexist/hil")
        self.assertEqual(p.returncode, 0, p.stderr)
        p = self.run_report(out, *args, "--build", out)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(f"--build {out}: no cabsusp-hil in {out}/hil", p.stderr)

    def test_calibration_files(self):
        out = tempfile.mkdtemp(prefix="ride_report_")
        p = self.run_report(out, "--calibration", "--road-seeds", "3,4", "--jobs", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "calibration.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["side"], r["tolerance_pct"]) for r in rows],
                         [("L", "35"), ("R", "35"), ("L/R mean", "15")] * 2)
        with open(os.path.join(out, "summary.csv")) as f:
            runs = list(csv.DictReader(f))
        self.assertEqual(sorted(r["road_seed"] for r in runs), ["3", "4"])
        a_l = sorted(float(r["accel.a_L_mps2.rms_mps2"]) for r in runs)
        self.assertAlmostEqual(float(rows[0]["median"]), sum(a_l) / 2, places=5)
        self.assertAlmostEqual(float(rows[0]["ratio"]), sum(a_l) / 2 / 0.50, places=5)
        self.assertTrue(os.path.exists(os.path.join(out, "calibration.md")))

    def test_failed_run_names_its_road_seed(self):
        out = tempfile.mkdtemp(prefix="ride_report_")
        p = self.run_report(out, "--scenarios", "road-turn-left-25mph", "--controllers", "stock",
                            "--road-seeds", "3", "--duration", "0.5", hil=self.failing_hil(out))
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("FAILED: road-turn-left-25mph --params table-3.2 config stock road seed 3 ",
                      p.stderr)

    def test_keep_traces(self):
        # A run's trace.npy and bus.log stay under OUT/runs with --keep-traces; without it
        # they are deleted once the metrics and the plot data are taken from them.
        for keep in (False, True):
            with self.subTest(keep=keep):
                out = tempfile.mkdtemp(prefix="ride_report_")
                p = self.run_report(out, "--scenarios", "lab-heave-3.5hz", "--controllers",
                                    "stock", "--duration", "0.5",
                                    *(["--keep-traces"] if keep else []))
                self.assertEqual(p.returncode, 0, p.stderr)
                rdir = os.path.join(out, "runs", "lab-heave-3.5hz__lab-3.5hz__stock")
                self.assertTrue(os.path.exists(os.path.join(rdir, "plot.npz")))
                for name in ("trace.npy", "bus.log"):
                    path = os.path.join(rdir, name)
                    self.assertEqual(os.path.exists(path), keep, name)
                    if keep:
                        self.assertGreater(os.path.getsize(path), 0, name)

    def failing_hil(self, out):
        # A cabsusp-hil whose checks pass and whose runs fail (as a run failing after
        # start-up would).
        fake = os.path.join(out, "fake-hil")
        with open(fake, "w") as f:
            f.write(f'#!/bin/sh\nfor a; do [ "$a" = --check ] && exec "{HIL}" "$@"; done\n'
                    'echo "cabsusp-hil: run failed: injected" >&2\nexit 1\n')
        os.chmod(fake, 0o755)
        return fake

    def run_report(self, out, *args, hil=None):
        return subprocess.run([sys.executable, TOOL, *args, "--out", out, "--quiet"],
                              capture_output=True, text=True, timeout=120,
                              env={**os.environ, "CABSUSP_HIL": HIL if hil is None else hil})

    def old_report(self):
        out = tempfile.mkdtemp(prefix="ride_report_")
        for name in ("summary.csv", "README.md", "lab-heave-3.5hz__lab-3.5hz.png"):
            with open(os.path.join(out, name), "w") as f:
                f.write("the report before\n")
        return out

    def assert_untouched(self, out):
        for name in ("summary.csv", "README.md", "lab-heave-3.5hz__lab-3.5hz.png"):
            with open(os.path.join(out, name)) as f:
                self.assertEqual(f.read(), "the report before\n", name)

    def test_bad_input_is_refused_before_any_run(self):
        out = self.old_report()
        bad = os.path.join(out, "bad.toml")
        with open(bad, "w") as f:
            f.write('name = "bad"\nduration_s = 1.0\n[input]\nkind = "sine"\n')
        p = self.run_report(out, "--scenarios", bad, "--controllers", "stock")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn(bad + ":input.pattern: missing key", p.stderr)
        p = self.run_report(out, "--scenarios", "road-bump-35mph", "--controllers", "stock",
                            "--duration", "40")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("40 s is past the end of scenario road-bump-35mph", p.stderr)
        self.assert_untouched(out)
        self.assertFalse(os.path.exists(os.path.join(out, "partial")))
        self.assertFalse(os.path.exists(os.path.join(out, "runs")))

    def test_failed_run_is_named_and_the_old_report_kept(self):
        out = self.old_report()
        p = self.run_report(out, "--scenarios", "lab-heave-3.5hz", "--controllers", "stock",
                            "--duration", "0.5", hil=self.failing_hil(out))
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("FAILED: lab-heave-3.5hz", p.stderr)
        self.assertIn("injected", p.stderr)
        self.assertIn("is left as it was", p.stderr)
        self.assert_untouched(out)
        self.assertTrue(os.path.isdir(os.path.join(out, "partial", "runs")))
if __name__ == "__main__":
    unittest.main()
