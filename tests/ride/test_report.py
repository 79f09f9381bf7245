"""tests/ride/test_report.py — the tools/ride-report contract: bad usage exits 2 naming
the scenario or configuration; a tiny matrix (two configurations, 0.5 s) writes
summary.csv (one row per run, every metric), README.md (tables, stock first, bold best,
the seed's figure and the ratio) and one PNG per scenario; a run that fails exits 1 and
names it. Needs CABSUSP_HIL (set by the ctest registration); skipped without it.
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

    def test_failed_run_is_named(self):
        out = tempfile.mkdtemp(prefix="ride_report_")
        bad = os.path.join(out, "bad.toml")
        with open(bad, "w") as f:
            f.write('name = "bad"\nduration_s = 1.0\n[input]\nkind = "sine"\n')
        p = subprocess.run([sys.executable, TOOL, "--scenarios", bad, "--controllers",
                            "stock", "--out", out, "--quiet"], capture_output=True,
                           text=True, timeout=120, env={**os.environ, "CABSUSP_HIL": HIL})
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("FAILED: bad", p.stderr)


if __name__ == "__main__":
    unittest.main()
