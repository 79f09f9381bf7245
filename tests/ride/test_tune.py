# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_tune.py — tools/ride-tune's search (Optuna TPE in batches) on a
synthetic objective whose optimum is known analytically (a bowl in b_sky and log V_o,
minimum at b_sky 62 500 N*s/m, V_o 200 mm/s); the objective of a road-seed sweep (median of
max(a_w L, a_w R) + penalty x impacts) against hand-worked values; bad tune files exit 2
naming FILE:KEY before anything runs. No closed-loop run (the engine under it is
tests/ride/test_sweep.py's).
"""

import contextlib
import io
import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools"))
from ride import tune  # noqa: E402

B_OPT, V_OPT = 62500, 200


def bowl(p):
    return ((p["bsky_nspm"] - B_OPT) / 20000.0) ** 2 + (math.log10(p["vo_mmps"] / V_OPT)) ** 2


class Search(unittest.TestCase):
    def test_finds_the_known_optimum_in_batches(self):
        calls, seen = [], []

        def evaluate(params):
            calls.append(len(params))
            out = [{"objective": bowl(p)} for p in params]
            seen.extend(o["objective"] for o in out)
            return out

        space = {"bsky_nspm": (20000, 150000, 250, False), "vo_mmps": (10, 1000, 1, True)}
        study = tune.search(space, evaluate, trials=60, batch=4, seed=1)
        self.assertEqual(calls, [4] * 15)           # 60 trials, 4 at a time
        best = study.best_trial
        self.assertEqual(best.value, min(seen))
        self.assertLess(abs(best.params["bsky_nspm"] - B_OPT), 10000, best.params)
        self.assertLess(abs(math.log10(best.params["vo_mmps"] / V_OPT)), 0.15, best.params)
        self.assertEqual(best.params["bsky_nspm"] % 250, 0)
        # and better than the search's first, random, batch
        self.assertLess(best.value, min(seen[:4]))

    def test_failed_trials_do_not_win(self):
        def evaluate(params):  # the best region fails: the search must not report it
            return [{"objective": None if abs(p["bsky_nspm"] - B_OPT) < 20000 else bowl(p)}
                    for p in params]

        study = tune.search({"bsky_nspm": (20000, 150000, 250, False),
                             "vo_mmps": (10, 1000, 1, True)}, evaluate, 20, 5, 3)
        self.assertGreaterEqual(abs(study.best_trial.params["bsky_nspm"] - B_OPT), 20000)

    def test_objective(self):
        rows = [{"accel.a_L_mps2.wrms_mps2": 0.5, "accel.a_R_mps2.wrms_mps2": 0.6, "impacts": 2},
                {"accel.a_L_mps2.wrms_mps2": 0.4, "accel.a_R_mps2.wrms_mps2": 0.3, "impacts": 0},
                {"accel.a_L_mps2.wrms_mps2": 0.7, "accel.a_R_mps2.wrms_mps2": 0.2, "impacts": 1}]
        # per run: 0.6 + 0.1*2 = 0.8, 0.4 + 0 = 0.4, 0.7 + 0.1 = 0.8 -> median 0.8
        o = tune.objective(rows, 0.1)
        self.assertAlmostEqual(o["objective"], 0.8)
        self.assertAlmostEqual(o["median_aw_mps2"], 0.6)
        self.assertEqual(o["median_impacts"], 1)


class BadInput(unittest.TestCase):
    OK = ('[axes]\nscenarios = ["lab-heave-3.5hz"]\ncontrollers = ["hsac"]\n'
          '[search]\ntrials = 4\nbsky_nspm = [20000, 90000]\n')

    def check(self, text, *expect):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            with open(path, "w") as f:
                f.write(text)
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                rc = tune.main([path, "--out", os.path.join(d, "out")])
            self.assertEqual(rc, 2, err.getvalue())
            for e in expect:
                self.assertIn(e.replace("FILE", path), err.getvalue())
            self.assertFalse(os.path.exists(os.path.join(d, "out")))

    def test_bad_files(self):
        ok = self.OK
        self.check(ok.replace('"hsac"', '"stock"'), "FILE:axes.controllers: one controller")
        self.check(ok.replace('"hsac"', '"sa", "hsac"'), "FILE:axes.controllers: one")
        self.check(ok.replace("[search]", "bsky_nspm = [50000]\n[search]"),
                   "FILE:axes.bsky_nspm: searched by ride-tune")
        self.check(ok.replace('"hsac"', '"sa"') + "vo_mmps = [10, 100]\n",
                   "FILE:search.vo_mmps: sa takes no V_o")
        self.check(ok.replace("[20000, 90000]", "[90000, 20000]"), "FILE:search.bsky_nspm:")
        self.check(ok.replace("[20000, 90000]", "[20001, 90000]"), "steps of 250")
        self.check(ok.replace("trials = 4", "trials = 0"), "FILE:search.trials:")
        self.check(ok.replace("trials = 4", "trails = 4"), "FILE:search.trails: unknown key")
        self.check(ok.replace("[search]", "[serch]"), "FILE:serch: unknown key")
        self.check(ok + "impact_penalty_mps2 = -1\n", "FILE:search.impact_penalty_mps2:")

    def test_existing_trials_are_kept(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ok.toml")
            with open(path, "w") as f:
                f.write(self.OK)
            trials = os.path.join(d, "out", "trials.csv")
            os.makedirs(os.path.dirname(trials))
            with open(trials, "w") as f:
                f.write("an earlier search\n")
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                rc = tune.main([path, "--out", os.path.join(d, "out")])
            self.assertEqual(rc, 2, err.getvalue())
            self.assertIn(f"{trials}: exists", err.getvalue())
            with open(trials) as f:
                self.assertEqual(f.read(), "an earlier search\n")


if __name__ == "__main__":
    unittest.main()
