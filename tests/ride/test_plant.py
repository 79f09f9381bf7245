# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_plant.py — ride metrics on real plant traces (cabsusp-plant run).

The plant prints its own bump-stop summary (impacts and peak force per side, counted in
C++ by the plant); tools/ride must count the same from the trace it wrote. Also: the
lab sine at 3.5 Hz gives a cab response whose PSD peaks at the drive frequency, and a
symmetric input gives L = R. Needs CABSUSP_PLANT (the ctest registration sets it);
skipped without it.
"""

import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from ride import metrics  # noqa: E402

PLANT = os.environ.get("CABSUSP_PLANT")
SCENARIOS = os.path.join(ROOT, "plant", "scenarios")


def run_plant(scenario, damper, out):
    p = subprocess.run([PLANT, "run", "--params", "table-3.2", "--scenario",
                        os.path.join(SCENARIOS, scenario + ".toml"), "--damper", *damper,
                        "--out", out], capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise AssertionError(f"cabsusp-plant {scenario}: exit {p.returncode}: {p.stderr}")
    return p.stdout


@unittest.skipUnless(PLANT and os.access(PLANT, os.X_OK), "CABSUSP_PLANT not set")
class PlantTraces(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_bump_stop_counts_match_the_plant(self):
        out = os.path.join(self.tmp.name, "bump.csv")
        summary = run_plant("bump-rear-left", ["mr", "--current-a", "0"], out)
        m = metrics.run_metrics(out)
        found = 0
        for side in ("L", "R"):
            im = re.search(rf"\bimpacts_{side}=(\d+)", summary)
            pk = re.search(rf"\bpeak_force_{side}_N=([0-9.eE+-]+)", summary)
            if not (im and pk):
                continue
            found += 1
            d = m["dampers"][side]
            self.assertEqual(d["bump_impacts"], int(im.group(1)), side)
            # the plant prints one decimal
            self.assertLessEqual(abs(d["bump_peak_force_n"] - float(pk.group(1))), 0.051)
        if not found:
            self.skipTest(f"no bump-stop summary in the plant's output: {summary!r}")

    def test_lab_sine(self):
        out = os.path.join(self.tmp.name, "lab.csv")
        run_plant("lab-heave-3.5hz", ["stock"], out)
        m = metrics.run_metrics(out)
        for name in ("a_L_mps2", "a_R_mps2"):
            a = m["accel"][name]
            self.assertLessEqual(abs(a["psd_peak_hz"] - 3.5), 1000.0 / 4096, name)
            for key in ("rms_mps2", "wrms_mps2", "mtvv_mps2", "vdv_mps175"):
                self.assertTrue(math.isfinite(a[key]) and a[key] > 0.0, f"{name} {key}")
        left, right = m["accel"]["a_L_mps2"], m["accel"]["a_R_mps2"]
        self.assertLess(abs(left["wrms_mps2"] / right["wrms_mps2"] - 1), 0.02)


    def test_npy_trace_holds_the_csv_values(self):
        """--out F.npy (by extension): numpy reads the same columns, and values the CSV shows
        to its 9 significant digits (t_s to its 3 decimals, counts exactly)."""
        import numpy as np
        csv_path = os.path.join(self.tmp.name, "bump.csv")
        npy_path = os.path.join(self.tmp.name, "bump.npy")
        s_csv = run_plant("bump-rear-left", ["mr", "--current-a", "0.5"], csv_path)
        s_npy = run_plant("bump-rear-left", ["mr", "--current-a", "0.5"], npy_path)
        self.assertIn("trace=npy", s_npy)
        with open(csv_path) as f:
            header = f.readline().strip().split(",")
        ref = np.loadtxt(csv_path, delimiter=",", skiprows=1)
        arr = np.load(npy_path)
        self.assertEqual(list(arr.dtype.names), header)
        self.assertEqual(arr.shape, (ref.shape[0],))
        for j, name in enumerate(header):
            self.assertEqual(arr.dtype[name], np.dtype("<f8"), name)
            np.testing.assert_allclose(arr[name], ref[:, j], rtol=6e-9, atol=1e-300, err_msg=name)
        np.testing.assert_array_equal(arr["t_s"], np.arange(ref.shape[0]) / 1000.0)
        self.assertEqual(metrics.flatten(metrics.run_metrics(npy_path))["dampers.L.bump_impacts"],
                         metrics.flatten(metrics.run_metrics(csv_path))["dampers.L.bump_impacts"])
        self.assertEqual(re.sub(r"wall_s=\S+ sim_per_wall=\S+|trace=\w+", "", s_csv),
                         re.sub(r"wall_s=\S+ sim_per_wall=\S+|trace=\w+", "", s_npy))


if __name__ == "__main__":
    unittest.main()
