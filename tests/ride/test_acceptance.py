# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_acceptance.py — the product's claim, closed loop (docs/CONTROLLER.md):
on the calibrated `route` (plant/MODEL.md "Route calibration"; table-3.2) over road seeds
1-10, through `tools/ride-report --road-seeds` (two runs at a time), HSAC beats the stock
damper in rear-cab RMS acceleration and in a_w (ISO 2631-1 Wk) on both sides, beats no-jerk
V_o 100 (HSAC's own base law at Marcu's gain) on the L/R mean of both, and has no more
bump-stop impacts than stock: asserted on the median over the road seeds and on the worst seed.
On the lab cab (lab-3.5hz) at its 3.5 Hz resonance sa, no-jerk V_o 10 and HSAC cut the
rear-cab RMS acceleration of MR on (1 A, "resembles the stock damper", Marcu 2009 ch. 6) by
at least 37 % (Marcu: 40-50 %). Every figure is computed here from summary.csv (the
metrics of each run). Plain build only (physics, several minutes; nothing a sanitizer adds).
Needs CABSUSP_HIL.
"""

import csv
import os
import statistics
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TOOL = os.path.join(ROOT, "tools", "ride-report")
HIL = os.environ.get("CABSUSP_HIL")
SEEDS = "1-10"
RMS = "accel.a_{}_mps2.rms_mps2"
AW = "accel.a_{}_mps2.wrms_mps2"
IMPACTS = "dampers.{}.bump_impacts"
# The lab cut's floor: the product's requirement, below Marcu's 40-50 % (measured: sa
# 41.6 %, nj V_o 10 41.5 %, hsac 38.0 %; hsac gives up some of it for the road, where its
# frequency factor lowers the gain)
LAB_CUT_MIN = 0.37


def ride_report(*args, timeout):
    with tempfile.TemporaryDirectory(prefix="ride_acceptance_") as out:
        p = subprocess.run([sys.executable, TOOL, *args, "--jobs", "2", "--quiet", "--out", out],
                           capture_output=True, text=True, timeout=timeout,
                           env={**os.environ, "CABSUSP_HIL": HIL})
        if p.returncode != 0:
            raise AssertionError(f"ride-report {' '.join(args)}: exit {p.returncode}: "
                                 f"{p.stderr[-2000:]}")
        with open(os.path.join(out, "summary.csv")) as f:
            return list(csv.DictReader(f))


@unittest.skipUnless(HIL and os.access(HIL, os.X_OK), "CABSUSP_HIL not set")
class Acceptance(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rows = ride_report("--scenarios", "route", "--params", "table-3.2",
                           "--controllers", "stock,nj100,hsac", "--road-seeds", SEEDS,
                           timeout=1500)
        cls.route = {(int(r["road_seed"]), r["config"]): r for r in rows}
        cls.seeds = sorted({s for s, _ in cls.route})

    def ratios(self, config, base, key):
        """Per seed: config / base - 1 of the metric key."""
        return [float(self.route[(s, config)][key]) / float(self.route[(s, base)][key]) - 1.0
                for s in self.seeds]

    def check(self, name, values):
        med, worst = statistics.median(values), max(values)
        print(f"{name}: median {100 * med:+.1f} %, worst seed {100 * worst:+.1f} % "
              f"({len(values)} seeds)", file=sys.stderr)
        self.assertLess(med, 0.0, f"{name}: median")
        self.assertLess(worst, 0.0, f"{name}: worst seed")

    def test_ten_road_seeds(self):
        self.assertEqual(self.seeds, list(range(1, 11)))
        rms = [self.route[(s, "stock")][RMS.format("L")] for s in self.seeds]
        self.assertEqual(len(set(rms)), len(rms), "two seeds gave the same road")

    def test_hsac_beats_stock_on_both_sides(self):
        for side in "LR":
            self.check(f"hsac vs stock, RMS {side}", self.ratios("hsac", "stock", RMS.format(side)))
            self.check(f"hsac vs stock, a_w {side}", self.ratios("hsac", "stock", AW.format(side)))

    def test_hsac_beats_its_base_law(self):
        for key, name in ((RMS, "RMS"), (AW, "a_w")):
            vals = []
            for s in self.seeds:
                mean = [0.5 * sum(float(self.route[(s, c)][key.format(x)]) for x in "LR")
                        for c in ("hsac", "nj100")]
                vals.append(mean[0] / mean[1] - 1.0)
            self.check(f"hsac vs nj V_o 100, {name} L/R mean", vals)

    def test_no_more_impacts_than_stock(self):
        for s in self.seeds:
            got = [sum(int(float(self.route[(s, c)][IMPACTS.format(x)])) for x in "LR")
                   for c in ("hsac", "stock")]
            self.assertLessEqual(got[0], got[1], f"road seed {s}: hsac {got[0]}, stock {got[1]}")

    def test_lab_resonance_cut(self):
        rows = ride_report("--scenarios", "lab-heave-3.5hz-6.5mm", "--params", "lab-3.5hz",
                           "--controllers", "on,sa,nj10,hsac", timeout=300)
        by = {r["config"]: 0.5 * sum(float(r[RMS.format(x)]) for x in "LR") for r in rows}
        for c in ("sa", "nj10", "hsac"):
            cut = 1.0 - by[c] / by["on"]
            print(f"lab 3.5 Hz: {c} {100 * cut:.1f} % below MR on (Marcu ch. 6: 40-50 %)",
                  file=sys.stderr)
            self.assertGreaterEqual(cut, LAB_CUT_MIN, c)


if __name__ == "__main__":
    unittest.main()
