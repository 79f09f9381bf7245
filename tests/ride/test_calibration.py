# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_calibration.py — the model's calibration (plant/MODEL.md "Route
calibration"): the stock damper on `route` (table-3.2) over road seeds 1-10, through
`tools/ride-report --calibration` (closed loop, two runs at a time), against Marcu (2009)
Table 7.6 (rear-cab RMS acceleration 0.50 / 0.44 m/s^2, L/R) and Table 7.7 (RMS relative
displacement 0.25 / 0.36 cm). Criteria on the median over the road seeds: the L/R mean of each
within 15 %, each side within 35 %. The medians are computed here from summary.csv (every
run's metrics), not taken from the tool's table; the tool's verdicts must agree. Prints the
tool's table. Registered in the plain build only (a sanitizer or coverage build is several
times slower and adds nothing to a physics check). Needs CABSUSP_HIL.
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

# Marcu (2009), stock rows: Table 7.6 (m/s^2) and Table 7.7 (cm -> m)
MEASURED = {"accel.a_L_mps2.rms_mps2": 0.50, "accel.a_R_mps2.rms_mps2": 0.44,
            "displacement.d_L_m.rms_m": 0.0025, "displacement.d_R_m.rms_m": 0.0036}
SEEDS = list(range(1, 11))


@unittest.skipUnless(HIL and os.access(HIL, os.X_OK), "CABSUSP_HIL not set")
class Calibration(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = tempfile.mkdtemp(prefix="ride_calibration_")
        cls.p = subprocess.run([sys.executable, TOOL, "--calibration", "--jobs", "2",
                                "--out", cls.out], capture_output=True, text=True,
                               timeout=540, env={**os.environ, "CABSUSP_HIL": HIL})
        print(cls.p.stdout, file=sys.stderr)

    def setUp(self):
        self.assertEqual(self.p.returncode, 0, self.p.stderr[-2000:])

    def runs(self):
        with open(os.path.join(self.out, "summary.csv")) as f:
            return list(csv.DictReader(f))

    def test_ten_seeds_ten_roads(self):
        rows = self.runs()
        self.assertEqual(sorted(int(r["road_seed"]) for r in rows), SEEDS)
        self.assertEqual({(r["scenario"], r["params"], r["config"]) for r in rows},
                         {("route", "table-3.2", "stock")})
        rms = [r["accel.a_L_mps2.rms_mps2"] for r in rows]
        self.assertEqual(len(set(rms)), len(rms), "two seeds gave the same road")

    def test_criteria_on_the_median(self):
        rows = self.runs()
        for quantity in ("accel.a_{}_mps2.rms_mps2", "displacement.d_{}_m.rms_m"):
            med = {}
            for side in "LR":
                key = quantity.format(side)
                med[side] = statistics.median(float(r[key]) for r in rows)
                ratio = med[side] / MEASURED[key]
                print(f"{key}: median {med[side]:.5g} against {MEASURED[key]:g}, ratio "
                      f"{ratio:.3f}", file=sys.stderr)
                self.assertLessEqual(abs(ratio - 1.0), 0.35, key)
            # the L/R mean: per run (L + R)/2, its median against the measured mean
            keys = [quantity.format(s) for s in "LR"]
            mean = statistics.median(0.5 * (float(r[keys[0]]) + float(r[keys[1]]))
                                     for r in rows)
            want = 0.5 * (MEASURED[keys[0]] + MEASURED[keys[1]])
            print(f"{quantity.format('L/R mean')}: median {mean:.5g} against {want:g}, ratio "
                  f"{mean / want:.3f}", file=sys.stderr)
            self.assertLessEqual(abs(mean / want - 1.0), 0.15, quantity)

    def test_the_tool_table_agrees(self):
        rows = self.runs()
        with open(os.path.join(self.out, "calibration.csv")) as f:
            table = list(csv.DictReader(f))
        self.assertEqual(len(table), 6)
        by_side = {"L": "L", "R": "R"}
        for t in table:
            unit = 1e3 if t["unit"] == "mm" else 1.0
            quantity = ("accel.a_{}_mps2.rms_mps2" if t["table"] == "Table 7.6"
                        else "displacement.d_{}_m.rms_m")
            if t["side"] in by_side:
                key = quantity.format(t["side"])
                want = statistics.median(float(r[key]) for r in rows) * unit
                self.assertAlmostEqual(float(t["measured"]), MEASURED[key] * unit, places=9)
            else:
                keys = [quantity.format(s) for s in "LR"]
                want = statistics.median(0.5 * (float(r[keys[0]]) + float(r[keys[1]]))
                                         for r in rows) * unit
            self.assertAlmostEqual(float(t["median"]), want, delta=1e-5 * abs(want))
            self.assertEqual(t["ok"], "1", t)
        with open(os.path.join(self.out, "calibration.md")) as f:
            self.assertIn("every criterion holds", f.read())


if __name__ == "__main__":
    unittest.main()
