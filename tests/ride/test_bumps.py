# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_bumps.py — HSAC on the bump events (docs/CONTROLLER.md "Bumps"), closed
loop on table-3.2 through `tools/ride-report`, against the stock damper, and against the
same MR damper held at a fixed current (the open-loop plant, `cabsusp-plant run --damper mr
--current-a I`, I = 0, 0.2, ..., 2 A) as the reference of what the damper can reach.

Scenarios: the shipped bumps (road-bump-35mph and -55mph across both tracks, and under one
track, left and right), bumps of other sizes written here from them (heights, lengths and
tracks: the first four are the sizes hsac's changes 7 and 8 were designed on; the three at
other speeds were added after them, and change 9 was designed on the 65 mph one; the next
five were written while change 9 was, five after it; change 10 was designed on the 45 and
58 mph ones, and five were written after change 10: nothing was tuned on them; change 11
was designed on the 62 mph one, eight were written once its event level was fixed, ten
were drawn at random and made us drop a third part of it, and the last ten were drawn at
random once it was fixed and run once), and route-events.

Per bump, asserted:
  impacts  hsac has no more bump-stop impacts than stock; where every fixed current has
           more (the stock damper outforces the MR damper's 2 A above about 0.33 m/s), no
           more than the fewest of them;
  travel   hsac's peak |d| is within 10 % of stock's; where the MR damper at 2 A from the
           first sample (the ideal bound: its largest force at every velocity over the whole
           event) cannot reach that, because its force at 2 A falls below the stock damper's
           above about 0.33 m/s, no worse than that bound's;
  peak a   hsac's peak rear-cab acceleration is within 10 % of stock's where some fixed MR
           current meets the impact and travel criteria with it; where none does, no worse
           than the lowest peak of the fixed currents that meet them.
SHORT lists the criteria hsac misses today (docs/CONTROLLER.md says by how much and why):
they are printed, not asserted, and the test fails if one of them starts to hold, so the
list cannot go stale.
route-events: hsac has no more impacts than stock, fewer where stock has any, and never
enters fail-safe (an accelerometer over-range is held and flagged, not taken for a sensor
fault).

Every figure comes from the metrics of each run (tools/ride; the plant's from its trace).
Plain build only (physics, about a minute on 2 cores). Needs CABSUSP_HIL and CABSUSP_PLANT.
"""

import concurrent.futures
import csv
import os
import re
import subprocess
import sys
import tempfile
import tomllib
import unittest

import numpy as np

from ride import metrics   # tools/ (PYTHONPATH)

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TOOL = os.path.join(ROOT, "tools", "ride-report")
SCEN_DIR = os.path.join(ROOT, "plant", "scenarios")
HIL = os.environ.get("CABSUSP_HIL")
PLANT = os.environ.get("CABSUSP_PLANT")
SHIPPED = ["road-bump-35mph", "road-bump-55mph", "road-bump-35mph-left",
           "road-bump-35mph-right", "road-bump-55mph-left", "road-bump-55mph-right"]
# Other sizes and speeds: (shipped scenario, height m, length m, tracks, speed mph or None
# for the scenario's own).
VARIANTS = [("road-bump-35mph", 0.045, 2.0, "both", None),
            ("road-bump-35mph", 0.075, 4.0, "right", None),
            ("road-bump-55mph", 0.080, 4.0, "both", None),
            ("road-bump-55mph", 0.120, 8.0, "left", None),
            ("road-bump-55mph", 0.100, 3.0, "both", 40),
            ("road-bump-55mph", 0.110, 6.0, "right", 45),
            ("road-bump-55mph", 0.120, 10.0, "left", 65),
            # written while change 9 was designed (its 20 mm threshold was chosen inside the
            # 18-21 mm within which all five hold)
            ("road-bump-55mph", 0.100, 6.0, "left", 60),
            ("road-bump-55mph", 0.120, 5.0, "both", 50),
            ("road-bump-55mph", 0.090, 10.0, "right", 70),
            ("road-bump-35mph", 0.100, 4.0, "both", 30),
            ("road-bump-55mph", 0.130, 8.0, "right", 55),
            # written after change 9 was fixed, run once with it: nothing tuned on them
            ("road-bump-55mph", 0.110, 7.0, "left", 58),
            ("road-bump-55mph", 0.100, 5.0, "right", 48),
            ("road-bump-35mph", 0.080, 3.0, "both", 38),
            ("road-bump-55mph", 0.140, 9.0, "both", 62),
            ("road-bump-55mph", 0.120, 12.0, "right", 68),
            # written after change 10 was fixed, run once with it and once without
            ("road-bump-55mph", 0.100, 5.0, "left", 50),
            ("road-bump-35mph", 0.090, 4.0, "both", 42),
            ("road-bump-55mph", 0.130, 6.0, "right", 60),
            ("road-bump-55mph", 0.110, 9.0, "both", 66),
            ("road-bump-35mph", 0.120, 5.0, "left", None),
            # written after change 11's event level (28 mm) was fixed; its stop rule's
            # prediction (d and v over the 25 ms lookahead) was chosen with them in view
            ("road-bump-55mph", 0.135, 8.0, "both", 60),
            ("road-bump-55mph", 0.125, 10.0, "left", 63),
            ("road-bump-55mph", 0.115, 7.0, "right", 52),
            ("road-bump-35mph", 0.110, 4.5, "right", 44),
            ("road-bump-55mph", 0.145, 10.0, "both", 64),
            ("road-bump-55mph", 0.100, 8.0, "both", 57),
            ("road-bump-55mph", 0.130, 9.0, "left", 61),
            ("road-bump-55mph", 0.150, 11.0, "both", 66),
            # drawn at random (heights 60-150 mm, lengths 2-12 m, 30-70 mph, the track and
            # the shipped file at random; Python's random.Random(20261218)) and run on a
            # first form of change 11, whose third part (the ceiling's lift only toward the
            # stop) two of them then made us drop: not held out any more
            ("road-bump-55mph", 0.061, 7.8, "left", 32),
            ("road-bump-55mph", 0.142, 8.6, "right", 39),
            ("road-bump-55mph", 0.141, 6.8, "left", 42),
            ("road-bump-35mph", 0.071, 5.0, "left", 55),
            ("road-bump-55mph", 0.102, 10.1, "left", 43),
            ("road-bump-35mph", 0.108, 3.4, "both", 55),
            ("road-bump-55mph", 0.126, 5.7, "left", 68),
            ("road-bump-35mph", 0.149, 5.8, "left", 38),
            ("road-bump-35mph", 0.111, 8.9, "left", 67),
            ("road-bump-35mph", 0.124, 7.1, "right", 36),
            # drawn the same way (random.Random(20261219)) once change 11 was fixed, run once
            ("road-bump-55mph", 0.137, 9.1, "right", 50),
            ("road-bump-35mph", 0.122, 10.9, "both", 53),
            ("road-bump-55mph", 0.074, 7.0, "right", 37),
            ("road-bump-55mph", 0.146, 3.9, "left", 47),
            ("road-bump-35mph", 0.101, 9.5, "left", 67),
            ("road-bump-35mph", 0.081, 4.2, "right", 60),
            ("road-bump-35mph", 0.123, 10.5, "both", 57),
            ("road-bump-35mph", 0.077, 6.0, "left", 65),
            ("road-bump-35mph", 0.102, 4.7, "right", 50),
            ("road-bump-55mph", 0.101, 9.9, "both", 64)]
CURRENTS_A = [round(0.2 * k, 1) for k in range(11)]
MARGIN = 1.10
CRITERIA = ("impacts", "travel", "peak a")
# Criteria hsac misses today: (bump, one of CRITERIA); docs/CONTROLLER.md says why.
SHORT = {("road-bump-55mph-h61-l7.8-left-at32mph", "peak a"),
         ("road-bump-55mph-h74-l7-right-at37mph", "peak a"),
         ("road-bump-55mph-h146-l3.9-left-at47mph", "peak a"),
         ("road-bump-55mph-h146-l3.9-left-at47mph", "travel"),
         ("road-bump-35mph-h81-l4.2-right-at60mph", "peak a"),
         ("road-bump-35mph-h77-l6-left-at65mph", "peak a")}


def ride_report(scenarios, out):
    p = subprocess.run([sys.executable, TOOL, "--scenarios", ",".join(scenarios), "--params",
                        "table-3.2", "--controllers", "stock,hsac", "--jobs", "2", "--quiet",
                        "--out", out], capture_output=True, text=True, timeout=840,
                       env={**os.environ, "CABSUSP_HIL": HIL})
    if p.returncode != 0:
        raise AssertionError(f"ride-report: exit {p.returncode}: {p.stderr[-2000:]}")
    with open(os.path.join(out, "summary.csv")) as f:
        return list(csv.DictReader(f))


def variant(base, height_m, length_m, tracks, speed_mph, folder):
    """The shipped scenario `base` with its one bump resized and moved to `tracks`, driven
    at speed_mph (None: the scenario's own speed)."""
    with open(os.path.join(SCEN_DIR, base + ".toml")) as f:
        text = f.read()
    name = f"{base}-h{round(height_m * 1e3)}-l{length_m:g}-{tracks}" + (
        "" if speed_mph is None else f"-at{speed_mph}mph")
    edits = [("name", f'"{name}"'), ("height_m", f"{height_m}"), ("length_m", f"{length_m}"),
             ("tracks", f'"{tracks}"')]
    if speed_mph is not None:
        edits.append(("speed_mph", f"{float(speed_mph)}"))
    for key, value in edits:
        text, n = re.subn(rf"(?m)^{key} = .*$", f"{key} = {value}", text)
        assert n == 1, f"{base}.toml: {key} {n} times"
    got = tomllib.loads(text)
    bumps = got["road"]["bump"]
    assert got["name"] == name and len(bumps) == 1 and (bumps[0]["height_m"],
           bumps[0]["length_m"], bumps[0]["tracks"]) == (height_m, length_m, tracks), name
    assert speed_mph is None or got["input"]["speed_mph"] == float(speed_mph), name
    path = os.path.join(folder, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def figures(row):
    """(impacts, peak |d| m, peak |a| m/s^2) of a ride-report summary row."""
    f = lambda k: float(row[k])
    imp = int(f("dampers.L.bump_impacts") + f("dampers.R.bump_impacts"))
    peak_a = max(abs(f(f"accel.a_{s}_mps2.peak_{p}_mps2")) for s in "LR" for p in ("pos", "neg"))
    return imp, f("displacement.peak_abs_m"), peak_a


def fixed_current(scenario, current_a, folder):
    """(impacts, peak |d| m, peak |a| m/s^2) of the plant with the MR damper held at current_a."""
    if not os.path.isabs(scenario):
        scenario = os.path.join(SCEN_DIR, scenario + ".toml")
    out = os.path.join(folder, f"{os.path.basename(scenario).removesuffix('.toml')}"
                               f"-{current_a:.1f}A.npy")
    p = subprocess.run([PLANT, "run", "--params", "table-3.2", "--scenario", scenario,
                        "--damper", "mr", "--current-a", f"{current_a}", "--out", out],
                       capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        raise AssertionError(f"cabsusp-plant {scenario} {current_a} A: {p.stderr}")
    tr = np.load(out)
    os.remove(out)
    # counted as tools/ride counts the closed-loop runs' (rising edges of the sampled force)
    fs_hz = 1.0 / (tr["t_s"][1] - tr["t_s"][0])
    imp = sum(metrics.bump_stop(tr[f"f_bump_{s}_N"], fs_hz)["bump_impacts"] for s in "LR")
    peak_d = max(np.max(np.abs(tr["d_L_m"])), np.max(np.abs(tr["d_R_m"])))
    peak_a = max(np.max(np.abs(tr["a_L_mps2"])), np.max(np.abs(tr["a_R_mps2"])))
    return imp, float(peak_d), float(peak_a)


@unittest.skipUnless(HIL and os.access(HIL, os.X_OK) and PLANT and os.access(PLANT, os.X_OK),
                     "CABSUSP_HIL or CABSUSP_PLANT not set")
class Bumps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="ride_bumps_")
        d = cls.tmp.name
        cls.bumps = SHIPPED + [variant(*v, d) for v in VARIANTS]
        names = [cls.name(b) for b in cls.bumps]
        assert len(set(names)) == len(names), f"bump names not unique: {names}"
        for bump, what in SHORT:
            assert bump in names and what in CRITERIA, f"SHORT: no such bump or criterion: {bump}, {what}"
        rows = ride_report(cls.bumps + ["route-events"], os.path.join(d, "report"))
        cls.loop = {(r["scenario"], r["config"]): figures(r) for r in rows}
        cls.events_hsac = next(r for r in rows
                               if (r["scenario"], r["config"]) == ("route-events", "hsac"))
        jobs = [(s, i) for s in cls.bumps for i in CURRENTS_A]
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            cls.fixed = dict(zip(jobs, pool.map(lambda j: fixed_current(*j, d), jobs)))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    @staticmethod
    def name(scenario):
        return os.path.basename(scenario).removesuffix(".toml")

    def test_bumps_impacts(self):
        for s in self.bumps:
            hsac, stock = self.loop[(self.name(s), "hsac")], self.loop[(self.name(s), "stock")]
            print(f"{self.name(s)}: impacts hsac {hsac[0]}, stock {stock[0]}; peak |d| hsac "
                  f"{1e3 * hsac[1]:.1f} mm ({100 * (hsac[1] / stock[1] - 1):+.1f} % vs stock), "
                  f"peak a {hsac[2]:.2f} m/s^2 ({100 * (hsac[2] / stock[2] - 1):+.1f} %)",
                  file=sys.stderr)
            bound, why = self.impact_bound(s)
            self.check(s, "impacts", hsac[0], bound, why, "")

    def impact_bound(self, s):
        """(bound, why): stock's impacts where some fixed current stays within them, else
        the fewest of any fixed current (the stock damper outforces the MR damper's 2 A
        above about 0.33 m/s, so it can keep a cab off the stop that no current can)."""
        stock = self.loop[(self.name(s), "stock")][0]
        fewest = min(self.fixed[(s, i)][0] for i in CURRENTS_A)
        if fewest <= stock:
            return stock, "stock's"
        return fewest, f"every fixed current has more than stock's {stock}: the fewest"

    def travel_bound(self, s):
        """(bound m, why): 10 % over stock's peak |d|, or the ideal 2 A bound if beyond."""
        d_stock, d_2a = self.loop[(self.name(s), "stock")][1], self.fixed[(s, 2.0)][1]
        if d_2a <= MARGIN * d_stock:
            return MARGIN * d_stock, "1.1 x stock"
        return d_2a, f"2 A from the first sample: {1e3 * d_2a:.1f} mm > 1.1 x stock"

    def accel_bound(self, s):
        """(bound m/s^2, why): 10 % over stock's peak a where a fixed current meets it with
        the impact and travel criteria, else the lowest peak of those that meet them."""
        stock = self.loop[(self.name(s), "stock")]
        bound_d, _ = self.travel_bound(s)
        bound_imp, _ = self.impact_bound(s)
        ok = [self.fixed[(s, i)][2] for i in CURRENTS_A
              if self.fixed[(s, i)][0] <= bound_imp and self.fixed[(s, i)][1] <= bound_d]
        self.assertTrue(ok, f"{self.name(s)}: no fixed current meets the impact and travel "
                            "bounds: the peak-a bound would be vacuous")
        best = min(ok)
        if best <= MARGIN * stock[2]:
            return MARGIN * stock[2], "1.1 x stock: a fixed current reaches it"
        return best, (f"no fixed current reaches 1.1 x stock; the best that keeps impacts "
                      f"and travel: {best:.2f}")

    def check(self, s, what, got, bound, why, unit):
        key = (self.name(s), what)
        shown = (lambda x: f"{x:.2f} {unit}") if unit else (lambda x: f"{x}")
        print(f"{self.name(s)}: {what} hsac {shown(got)}, bound {shown(bound)} ({why})"
              f"{'  [short, known]' if key in SHORT else ''}", file=sys.stderr)
        with self.subTest(self.name(s), criterion=what):
            if key in SHORT:
                self.assertGreater(got, bound, f"{key} holds now: take it off SHORT")
            else:
                self.assertLessEqual(got, bound, f"{self.name(s)}: {what} ({why})")

    def test_bumps_peak_travel(self):
        for s in self.bumps:
            bound, why = self.travel_bound(s)
            self.check(s, "travel", 1e3 * self.loop[(self.name(s), "hsac")][1], 1e3 * bound,
                       why, "mm")

    def test_bumps_peak_acceleration(self):
        for s in self.bumps:
            bound, why = self.accel_bound(s)
            self.check(s, "peak a", self.loop[(self.name(s), "hsac")][2], bound, why, "m/s^2")

    def test_route_events(self):
        hsac, stock = self.loop[("route-events", "hsac")], self.loop[("route-events", "stock")]
        self.assertLessEqual(hsac[0], stock[0], "route-events: impacts")
        if stock[0] > 0:
            self.assertLess(hsac[0], stock[0], "route-events: stock has impacts, hsac as many")
        for s in "LR":
            self.assertEqual(float(self.events_hsac[f"failsafe.{s}.time_s"]), 0.0,
                             f"route-events: hsac in fail-safe on side {s}")


if __name__ == "__main__":
    unittest.main()
