# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_seeds.py — tools/ride/seeds.py and calibration.py without a run: the
--road-seeds list parser (ranges, lists, every malformed form refused naming the item), the
aggregation over seeds (median, worst by the metric's direction, min/max) against values
worked out by hand, which scenario files have ISO 8608 components to reseed, and the
calibration table's ratios and verdicts on hand-made runs.
"""

import os
import tempfile
import unittest

from ride import calibration, seeds


class SeedList(unittest.TestCase):
    def test_ranges_and_lists(self):
        self.assertEqual(seeds.parse_seed_list("1-10"), list(range(1, 11)))
        self.assertEqual(seeds.parse_seed_list("1,2,5"), [1, 2, 5])
        self.assertEqual(seeds.parse_seed_list(" 7 , 3-4 ,9"), [7, 3, 4, 9])   # order kept
        self.assertEqual(seeds.parse_seed_list("5-5"), [5])
        self.assertEqual(seeds.parse_seed_list("0"), [0])          # 0: the file's own seeds
        self.assertEqual(seeds.parse_seed_list(str(2 ** 63 - 1)), [2 ** 63 - 1])

    def test_malformed_lists_name_the_item(self):
        for text, what in (("", "empty"), (" ", "empty"), ("1,,3", "''"), ("a", "'a'"),
                           ("1-", "'1-'"), ("-3", "'-3'"), ("1-2-3", "'1-2-3'"),
                           ("1.5", "'1.5'"), ("5-1", "reversed"), ("1,2,1", "given twice"),
                           ("1-3,2", "given twice"), ("0x10", "'0x10'"), ("٣", "'٣'"),
                           (str(2 ** 63), "2^63-1"), ("1-2000", "more than 1000")):
            with self.subTest(text=text):
                with self.assertRaises(seeds.SeedListError) as cm:
                    seeds.parse_seed_list(text)
                self.assertIn(what, str(cm.exception))

    def test_format_is_the_inverse(self):
        self.assertEqual(seeds.format_seed_list([1, 2, 3, 5, 7, 8]), "1-3,5,7-8")
        self.assertEqual(seeds.format_seed_list([4]), "4")
        self.assertEqual(seeds.format_seed_list([]), "")
        for text in ("1-10", "1,3,5", "2-4,9,11-12"):
            self.assertEqual(seeds.format_seed_list(seeds.parse_seed_list(text)), text)


def run(scen, config, seed, **metrics):
    return {"scenario": scen, "params": "table-3.2", "config": config, "road_seed": seed,
            "metrics": metrics}


class Aggregate(unittest.TestCase):
    def test_median_worst_min_max(self):
        rs = [run("route", "stock", 1, rms=0.50, neg=-4.0, mean=1.0, src="cmd"),
              run("route", "stock", 2, rms=0.40, neg=-6.0, mean=3.0, src="cmd"),
              run("route", "hsac", 1, rms=0.30, neg=-1.0, mean=0.0, src="cmd"),
              run("route", "stock", 3, rms=0.70, neg=-5.0, mean=2.0, src="cmd"),
              run("route", "hsac", 2, rms=0.20, neg=-3.0, mean=4.0, src="cmd")]
        agg = seeds.aggregate(rs, {"rms": "min", "neg": "absmin"})
        self.assertEqual([a["config"] for a in agg], ["stock", "hsac"])  # first-run order
        st, hs = agg
        self.assertEqual(st["seeds"], [1, 2, 3])
        # stock rms 0.50, 0.40, 0.70: median 0.50, worst (largest) 0.70
        self.assertAlmostEqual(st["median"]["rms"], 0.50)
        self.assertAlmostEqual(st["worst"]["rms"], 0.70)
        self.assertAlmostEqual(st["min"]["rms"], 0.40)
        self.assertAlmostEqual(st["max"]["rms"], 0.70)
        # peak- -4, -6, -5: median -5, worst the farthest from zero, -6
        self.assertAlmostEqual(st["median"]["neg"], -5.0)
        self.assertAlmostEqual(st["worst"]["neg"], -6.0)
        # a metric without a direction has a median but no worst
        self.assertAlmostEqual(st["median"]["mean"], 2.0)
        self.assertNotIn("mean", st["worst"])
        self.assertEqual(st["median"]["src"], "cmd")
        # an even count: the mean of the middle two (0.30, 0.20 -> 0.25)
        self.assertAlmostEqual(hs["median"]["rms"], 0.25)
        self.assertAlmostEqual(hs["worst"]["rms"], 0.30)
        self.assertAlmostEqual(hs["worst"]["neg"], -3.0)

    def test_worst_of(self):
        self.assertEqual(seeds.worst_of([1, 5, 3], "min"), 5)
        self.assertEqual(seeds.worst_of([-1.0, 2.5, -3.0], "absmin"), -3.0)
        self.assertIsNone(seeds.worst_of([1, 2], None))
        self.assertEqual(seeds.worst_of([float("nan"), 2.0], "min"), 2.0)   # NaN ignored

    def test_iso_components(self):
        root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
        scen = os.path.join(root, "plant", "scenarios")
        self.assertTrue(seeds.has_iso_components(os.path.join(scen, "route.toml")))
        self.assertTrue(seeds.has_iso_components(os.path.join(scen, "road-turn-left-25mph.toml")))
        self.assertFalse(seeds.has_iso_components(os.path.join(scen, "road-bump-35mph.toml")))
        self.assertFalse(seeds.has_iso_components(os.path.join(scen, "lab-heave-3.5hz.toml")))


FIGURES = {
    "calibration": {"source": "hand", "scenario": "route", "params": "table-3.2",
                    "config": "stock", "road_seeds": "1-3", "mean_tolerance_pct": 15.0,
                    "side_tolerance_pct": 35.0},
    "table_7_6": {"a_L_mps2": {"stock": [0.50, 4.0, -5.0]},
                  "a_R_mps2": {"stock": [0.40, 4.0, -4.0]}},
    "table_7_7": {"d_L_m": {"stock": [0.25, 1.0, -1.5]},     # cm
                  "d_R_m": {"stock": [0.35, 2.0, -2.0]}},
}


def cal_run(seed, aL, aR, dL_mm, dR_mm):
    return run("route", "stock", seed, **{
        "accel.a_L_mps2.rms_mps2": aL, "accel.a_R_mps2.rms_mps2": aR,
        "displacement.d_L_m.rms_m": dL_mm / 1e3, "displacement.d_R_m.rms_m": dR_mm / 1e3,
        **{f"accel.a_{s}_mps2.peak_{p}_mps2": v for s in "LR" for p, v in (("pos", 2.0),
                                                                            ("neg", -2.0))},
        **{f"displacement.d_{s}_m.peak_{p}_m": v for s in "LR" for p, v in (("pos", 0.01),
                                                                             ("neg", -0.01))}})


class Calibration(unittest.TestCase):
    def test_ratios_and_verdicts(self):
        rs = [cal_run(1, 0.45, 0.60, 2.0, 3.0), cal_run(2, 0.55, 0.50, 3.0, 3.6),
              cal_run(3, 0.50, 0.56, 4.0, 3.2)]
        rows = {(r["quantity"][:6], r["side"]): r for r in calibration.table(rs, FIGURES)}
        a_l = rows[("rear-c", "L")]     # medians: a_L 0.50, a_R 0.56
        self.assertAlmostEqual(a_l["median"], 0.50)
        self.assertAlmostEqual(a_l["ratio"], 1.0)
        self.assertTrue(a_l["ok"])
        a_r = rows[("rear-c", "R")]
        self.assertAlmostEqual(a_r["ratio"], 0.56 / 0.40)          # 1.40: outside 35 %
        self.assertFalse(a_r["ok"])
        a_m = rows[("rear-c", "L/R mean")]  # per seed (L+R)/2: 0.525, 0.525, 0.53
        self.assertAlmostEqual(a_m["measured"], 0.45)
        self.assertAlmostEqual(a_m["median"], 0.525)
        self.assertAlmostEqual(a_m["min"], 0.525)
        self.assertAlmostEqual(a_m["max"], 0.53)
        self.assertAlmostEqual(a_m["ratio"], 0.525 / 0.45)        # 1.167: outside 15 %
        self.assertFalse(a_m["ok"])
        d_l = rows[("RMS re", "L")]    # Table 7.7 in cm: 0.25 cm = 2.5 mm; median 3.0 mm
        self.assertAlmostEqual(d_l["measured"], 2.5)
        self.assertAlmostEqual(d_l["ratio"], 1.2)
        self.assertTrue(d_l["ok"])
        d_m = rows[("RMS re", "L/R mean")]  # (2.5, 3.3, 3.6) -> 3.3 against 3.0
        self.assertAlmostEqual(d_m["ratio"], 1.1)
        self.assertTrue(d_m["ok"])

    def test_files(self):
        rs = [cal_run(s, 0.5, 0.4, 2.5, 3.5) for s in (1, 2, 3)]
        out = tempfile.mkdtemp(prefix="ride_cal_")
        lines = calibration.write(out, rs, FIGURES)
        with open(os.path.join(out, "calibration.md")) as f:
            text = f.read()
        self.assertEqual(text, "\n".join(lines) + "\n")
        self.assertIn("road seeds 1-3", text)
        self.assertIn("every criterion holds", text)
        with open(os.path.join(out, "calibration.csv")) as f:
            csv_text = f.read().splitlines()
        self.assertEqual(len(csv_text), 1 + 6)
        self.assertTrue(all(line.endswith(",1") for line in csv_text[1:]))


if __name__ == "__main__":
    unittest.main()
