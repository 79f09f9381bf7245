# SPDX-License-Identifier: Apache-2.0
"""tests/plant/test_integrator_accuracy.py — the fast path (--integrator erk) against the
reference (--integrator cvode --rtol 1e-10) on every scenario family, plant alone (stock
and MR at 1 A) and in the closed loop (hsac). plant/MODEL.md "Integration" states the
bounds and why:

- ride metrics (tools/ride metrics: RMS, Wk/Wd a_w, MTVV, VDV, peaks, mean and RMS
  deflection, bump-stop impacts, contact time and peak force) agree within 0.5 %, with an
  absolute floor of one ADC count of the channel (accelerations 2.99e-4 m/s^2, deflections
  1.53e-6 m, forces 1 N, times one 1 ms sample); impacts are equal;
- plant alone, the traces: deflection, relative velocity and acceleration within half a
  count of their channel at every sample (1 count = 5 V / 2^16 at the ADC, x4 divider,
  through the sensor's scale: 1.53e-6 m, 3.05e-5 m/s, 2.99e-4 m/s^2), and the ADC counts
  within one count (a value near a count boundary rounds either way);
- closed loop: metrics only (the ECU quantises the samples it feeds back, so one count's
  difference changes a command and the traces part by design).

Needs CABSUSP_PLANT and CABSUSP_HIL (the ctest registration sets them); skipped without.
"""

import concurrent.futures
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from ride import metrics  # noqa: E402

PLANT = os.environ.get("CABSUSP_PLANT")
HIL = os.environ.get("CABSUSP_HIL")
SCENARIOS = os.path.join(ROOT, "plant", "scenarios")

# One count at the sensor, V: 5 V / 2^16 at the ADC, the box divides by 4 (cs_sensor_cal.h).
COUNT_V = 5.0 / 65536 * 4
COUNT = {"m": COUNT_V * 5e-3, "mps": COUNT_V * 0.1, "mps2": COUNT_V * 0.980665}
REL = 0.005

# Every family: lab sines (heave, roll), random, rear bumps, turn, braking, sleeper load,
# still; on the road: ISO 8608 classes A and D, bump, turn, braking, crown, sleeper; and
# the route (its first 30 s: the calibrated roughness, class A then the slow-down; no
# bump-stop contact, which road-bump-55mph has). Durations cut to what shows each family's
# behaviour.
PLANT_CASES = [("lab-heave-3.5hz", 10), ("lab-roll-7hz", 10), ("random-15hz", 10),
               ("bump-rear-left", 5), ("bump-rear", 5), ("turn-left", 10), ("braking", 8),
               ("sleeper-heavy", 10), ("still", 5), ("road-highway-iso-a", 10),
               ("road-rough-iso-d", 10), ("road-bump-55mph", 6), ("road-turn-left-25mph", 12),
               ("road-braking", 15), ("road-crowned", 10), ("road-sleeper-heavy", 10),
               ("route", 30)]
DAMPERS = {"stock": ["stock"], "mr1": ["mr", "--current-a", "1"]}
LOOP_CASES = [("lab-heave-3.5hz", 10), ("random-15hz", 10), ("bump-rear-left", 5),
              ("road-bump-55mph", 6), ("road-turn-left-25mph", 12), ("route", 30)]
REFERENCE = ["--integrator", "cvode", "--rtol", "1e-10"]
FAST = ["--integrator", "erk"]


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr}")
    return p.stdout


def plant_run(tmp, scenario, duration, damper, integrator):
    out = os.path.join(tmp, f"{scenario}-{damper}-{integrator[1]}.npy")
    run([PLANT, "run", "--params", "table-3.2", "--scenario",
         os.path.join(SCENARIOS, scenario + ".toml"), "--damper", *DAMPERS[damper],
         "--duration", str(duration), *integrator, "--out", out])
    return out


def loop_run(tmp, scenario, duration, integrator):
    out = os.path.join(tmp, f"loop-{scenario}-{integrator[1]}")
    run([HIL, "run", "--params", "table-3.2", "--scenario",
         os.path.join(SCENARIOS, scenario + ".toml"), "--controller", "hsac", "--bus", "inproc",
         "--duration", str(duration), "--trace-format", "npy", *integrator, "--out", out])
    return os.path.join(out, "trace.npy")


RATIOS = ("crest_factor", "mtvv_ratio", "vdv_ratio")


def floor_of(key, ref):
    """The absolute floor of a metric: one count (or sample) in its unit; for a ratio of a
    channel's values to its weighted RMS, that count carried through the RMS (a channel
    that hardly moves, e.g. the lateral B-post on a symmetric road, has no ratio to speak
    of)."""
    if key.endswith(RATIOS):
        wrms = ref[key.rsplit(".", 1)[0] + ".wrms_mps2"]
        return abs(ref[key]) * COUNT["mps2"] / max(wrms, 1e-300)
    if key.endswith("_s"):
        return 1e-3
    if key.endswith("_n"):
        return 1.0
    if key.endswith("_m"):
        return COUNT["m"]
    if key.endswith("_a"):
        return 1e-3
    return COUNT["mps2"]  # accelerations, VDV, and the ratios of them


def compare_metrics(ref_path, fast_path):
    """((worst relative difference of a metric above its floor, its key), failures as text)."""
    ref = metrics.flatten(metrics.run_metrics(ref_path))
    fast = metrics.flatten(metrics.run_metrics(fast_path))
    bad, worst = [], (0.0, "")
    for key, r in ref.items():
        f = fast[key]
        if key in ("file", "fs_hz", "n_samples", "duration_s") or key.endswith("psd_peak_hz"):
            continue
        if isinstance(r, str):
            continue
        if key.endswith("bump_impacts"):
            if f != r:
                bad.append(f"{key}: {f} (reference {r})")
            continue
        if not (np.isfinite(r) and np.isfinite(f)):
            if not (np.isnan(r) and np.isnan(f)):
                bad.append(f"{key}: {f} (reference {r})")
            continue
        d = abs(f - r)
        floor = floor_of(key, ref)
        if abs(r) > floor and d / abs(r) > worst[0]:
            worst = (d / abs(r), key)
        if d > REL * abs(r) + floor:
            bad.append(f"{key}: {f:.9g} (reference {r:.9g}, {d / max(abs(r), 1e-300):.2%})")
    return worst, bad


def compare_traces(ref_path, fast_path):
    """(worst difference in counts per physical channel, failures as text)."""
    ref, fast = np.load(ref_path), np.load(fast_path)
    bad, worst = [], {}
    if ref.shape != fast.shape:
        return worst, [f"{ref.shape[0]} rows against {fast.shape[0]}"]
    for side in ("L", "R"):
        for name, unit in ((f"d_{side}_m", "m"), (f"vrel_{side}_mps", "mps"),
                           (f"a_{side}_mps2", "mps2")):
            d = np.abs(fast[name] - ref[name]) / COUNT[unit]
            k = int(np.argmax(d))
            worst[name] = float(d[k])
            if d[k] > 0.5:
                bad.append(f"{name}: {d[k]:.3f} counts at t={ref['t_s'][k]:.3f} s")
    for name in ("adc_llv", "adc_rlv", "adc_vrel_l", "adc_vrel_r", "adc_acc_l", "adc_acc_r"):
        d = np.abs(fast[name] - ref[name])
        if d.max() > 1:
            bad.append(f"{name}: {d.max():.0f} counts at t={ref['t_s'][int(np.argmax(d))]:.3f} s")
    return worst, bad


class IntegratorAccuracy(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.pool = concurrent.futures.ThreadPoolExecutor(max_workers=2)

    def tearDown(self):
        self.pool.shutdown()
        self.tmp.cleanup()

    @unittest.skipUnless(PLANT and os.access(PLANT, os.X_OK), "CABSUSP_PLANT not set")
    def test_plant_traces_and_metrics(self):
        jobs = {}
        for scenario, duration in PLANT_CASES:
            for damper in DAMPERS:
                for integ in (REFERENCE, FAST):
                    jobs[(scenario, damper, integ[1])] = self.pool.submit(
                        plant_run, self.tmp.name, scenario, duration, damper, integ)
        failures, worst_rel, worst_counts = [], (0.0, ""), {}
        for scenario, _ in PLANT_CASES:
            for damper in DAMPERS:
                ref = jobs[(scenario, damper, "cvode")].result()
                fast = jobs[(scenario, damper, "erk")].result()
                rel, bad_m = compare_metrics(ref, fast)
                counts, bad_t = compare_traces(ref, fast)
                worst_rel = max(worst_rel, rel)
                for k, v in counts.items():
                    worst_counts[k] = max(worst_counts.get(k, 0.0), v)
                failures += [f"{scenario} {damper}: {b}" for b in bad_m + bad_t]
                worst_a = max(counts[f"a_{s}_mps2"] for s in "LR")
                print(f"plant {scenario:22s} {damper:5s}: metrics worst {rel[0]:.2e} ({rel[1]}), "
                      f"acceleration worst {worst_a:.3f} counts", file=sys.stderr)
        print(f"plant: worst metric {worst_rel[0]:.2e} relative ({worst_rel[1]}); worst trace differences in counts "
              + " ".join(f"{k}={v:.3f}" for k, v in sorted(worst_counts.items())), file=sys.stderr)
        self.assertEqual(failures, [], "\n".join(failures))

    @unittest.skipUnless(HIL and os.access(HIL, os.X_OK), "CABSUSP_HIL not set")
    def test_closed_loop_metrics(self):
        jobs = {(s, i[1]): self.pool.submit(loop_run, self.tmp.name, s, d, i)
                for s, d in LOOP_CASES for i in (REFERENCE, FAST)}
        failures, worst_rel = [], (0.0, "")
        for scenario, _ in LOOP_CASES:
            rel, bad = compare_metrics(jobs[(scenario, "cvode")].result(),
                                       jobs[(scenario, "erk")].result())
            worst_rel = max(worst_rel, rel)
            failures += [f"{scenario} hsac: {b}" for b in bad]
            print(f"loop {scenario:22s} hsac: metrics worst {rel[0]:.2e} ({rel[1]})", file=sys.stderr)
        print(f"loop: worst metric {worst_rel[0]:.2e} relative ({worst_rel[1]})", file=sys.stderr)
        self.assertEqual(failures, [], "\n".join(failures))


if __name__ == "__main__":
    unittest.main()
