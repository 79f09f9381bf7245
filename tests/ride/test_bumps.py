# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_bumps.py — HSAC on the bump events (docs/CONTROLLER.md "Bumps"), closed
loop on table-3.2 through `tools/ride-report`, against the stock damper.

Scenarios: the shipped bumps (road-bump-35mph and -55mph across both tracks, and under one
track, left and right), bumps of other sizes written here from them (heights, lengths and
tracks nobody tuned on), and route-events.

Asserted: on every bump, hsac has no more bump-stop impacts than stock; on route-events, no
more than stock, fewer where stock has any, and hsac never enters fail-safe (an
accelerometer over-range is held and flagged, not taken for a sensor fault). Printed beside
them, not asserted: hsac's peak |d| and peak rear-cab acceleration against stock's
(docs/CONTROLLER.md "Bumps" says where they miss the 10 % aim and why).

Every figure comes from the metrics of each run (tools/ride). Plain build only (physics,
about two minutes on 2 cores). Needs CABSUSP_HIL.
"""

import csv
import os
import re
import subprocess
import sys
import tempfile
import tomllib
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
TOOL = os.path.join(ROOT, "tools", "ride-report")
SCEN_DIR = os.path.join(ROOT, "plant", "scenarios")
HIL = os.environ.get("CABSUSP_HIL")
SHIPPED = ["road-bump-35mph", "road-bump-55mph", "road-bump-35mph-left",
           "road-bump-35mph-right", "road-bump-55mph-left", "road-bump-55mph-right"]
# Other sizes: (shipped scenario, height m, length m, tracks).
VARIANTS = [("road-bump-35mph", 0.045, 2.0, "both"), ("road-bump-35mph", 0.075, 4.0, "right"),
            ("road-bump-55mph", 0.080, 4.0, "both"), ("road-bump-55mph", 0.120, 8.0, "left")]


def ride_report(scenarios, out):
    p = subprocess.run([sys.executable, TOOL, "--scenarios", ",".join(scenarios), "--params",
                        "table-3.2", "--controllers", "stock,hsac", "--jobs", "2", "--quiet",
                        "--out", out], capture_output=True, text=True, timeout=840,
                       env={**os.environ, "CABSUSP_HIL": HIL})
    if p.returncode != 0:
        raise AssertionError(f"ride-report: exit {p.returncode}: {p.stderr[-2000:]}")
    with open(os.path.join(out, "summary.csv")) as f:
        return list(csv.DictReader(f))


def variant(base, height_m, length_m, tracks, folder):
    """The shipped scenario `base` with its one bump resized and moved to `tracks`."""
    with open(os.path.join(SCEN_DIR, base + ".toml")) as f:
        text = f.read()
    name = f"{base}-h{round(height_m * 1e3)}-l{length_m:g}-{tracks}"
    for key, value in (("name", f'"{name}"'), ("height_m", f"{height_m}"),
                       ("length_m", f"{length_m}"), ("tracks", f'"{tracks}"')):
        text, n = re.subn(rf"(?m)^{key} = .*$", f"{key} = {value}", text)
        assert n == 1, f"{base}.toml: {key} {n} times"
    got = tomllib.loads(text)
    bumps = got["road"]["bump"]
    assert got["name"] == name and len(bumps) == 1 and (bumps[0]["height_m"],
           bumps[0]["length_m"], bumps[0]["tracks"]) == (height_m, length_m, tracks), name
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


@unittest.skipUnless(HIL and os.access(HIL, os.X_OK), "CABSUSP_HIL not set")
class Bumps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="ride_bumps_")
        d = cls.tmp.name
        cls.bumps = SHIPPED + [variant(*v, d) for v in VARIANTS]
        rows = ride_report(cls.bumps + ["route-events"], os.path.join(d, "report"))
        cls.loop = {(r["scenario"], r["config"]): figures(r) for r in rows}
        cls.events_hsac = next(r for r in rows
                               if (r["scenario"], r["config"]) == ("route-events", "hsac"))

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
            with self.subTest(self.name(s)):
                self.assertLessEqual(hsac[0], stock[0], f"{self.name(s)}: impacts")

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
