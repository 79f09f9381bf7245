"""tests/ride/test_report.py — the tools/ride-report contract: bad usage exits 2 naming
the scenario or configuration; a tiny matrix (two configurations, 0.5 s) writes
summary.csv (one row per run, every metric), README.md (tables, stock first, bold best,
the seed's figure and the ratio) and one PNG per scenario; bad input (a bad scenario file,
--duration past its end) exits 2 before any run; a run that fails exits 1, names it and
leaves the report already in OUT as it was. Needs CABSUSP_HIL (set by the ctest registration); skipped without it.
"""

import csv
import os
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

    def test_unknown_matrix_and_option(self):
        self.assertEqual(report("--matrix", "huge").returncode, 2)
        self.assertEqual(report("--frobnicate").returncode, 2)
        self.assertEqual(report("--help").returncode, 0)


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
        self.assertIn("40–50 %", text)                  # the seed's figure beside ours
        self.assertTrue(os.path.exists(os.path.join(out, "lab-heave-3.5hz__lab-3.5hz.png")))
        self.assertFalse(os.path.exists(os.path.join(out, "partial")))  # published

    def run_report(self, out, *args, hil=None):
        return subprocess.run([sys.executable, TOOL, *args, "--out", out, "--quiet"],
                              capture_output=True, text=True, timeout=120,
                              env={**os.environ, "CABSUSP_HIL": hil or HIL})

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
        # A cabsusp-hil whose checks pass and whose runs fail (as a run failing after
        # start-up would).
        fake = os.path.join(out, "fake-hil")
        with open(fake, "w") as f:
            f.write(f'#!/bin/sh\nfor a; do [ "$a" = --check ] && exec "{HIL}" "$@"; done\n'
                    'echo "cabsusp-hil: run failed: injected" >&2\nexit 1\n')
        os.chmod(fake, 0o755)
        p = self.run_report(out, "--scenarios", "lab-heave-3.5hz", "--controllers", "stock",
                            "--duration", "0.5", hil=fake)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("FAILED: lab-heave-3.5hz", p.stderr)
        self.assertIn("injected", p.stderr)
        self.assertIn("is left as it was", p.stderr)
        self.assert_untouched(out)
        self.assertTrue(os.path.isdir(os.path.join(out, "partial", "runs")))
if __name__ == "__main__":
    unittest.main()
