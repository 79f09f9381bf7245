# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_tune.py — tools/ride-tune's search (Optuna TPE in batches) on a
synthetic objective whose optimum is known analytically (a bowl in b_sky and log V_o,
minimum at b_sky 62 500 N*s/m, V_o 200 mm/s); the objective of a road-seed sweep (median of
max(a_w L, a_w R) + penalty x impacts) against hand-worked values; bad tune files exit 2
naming FILE:KEY before anything runs. The Pareto front (a_w against impacts) against a
brute-force O(n^2) dominance check and a front known by construction; the best
configuration's ECU_CONFIG frame decoded with cantools from can/cabsusp.dbc, its CRC by a
CRC-8 SAE J1850 written here from the polynomial (and the published check value), with
CABSUSP_CODEC_TOOL byte for byte against the C codec's encoder (hil_codec_tool), and,
with CABSUSP_REPLAY, fed to the firmware by cabsusp-replay --ecu. With
CABSUSP_HIL: a tiny search end to end (trials.csv, pareto.csv/png, best.txt).
"""

import contextlib
import csv
import io
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools"))
from ride import ecu_config, tune  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
HIL = os.environ.get("CABSUSP_HIL")
REPLAY = os.environ.get("CABSUSP_REPLAY")
CODEC_TOOL = os.environ.get("CABSUSP_CODEC_TOOL")   # tests/hil/codec_tool.c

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
        study, number = tune.search(space, evaluate, trials=60, batch=4, seed=1)
        self.assertEqual(calls, [4] * 15)           # 60 trials, 4 at a time
        best = study.best_trial
        self.assertEqual(best.value, min(seen))
        self.assertEqual(seen[number], min(seen))
        self.assertLess(abs(best.params["bsky_nspm"] - B_OPT), 10000, best.params)
        self.assertLess(abs(math.log10(best.params["vo_mmps"] / V_OPT)), 0.15, best.params)
        self.assertEqual(best.params["bsky_nspm"] % 250, 0)
        # and better than the search's first, random, batch
        self.assertLess(best.value, min(seen[:4]))

    def test_failed_trials_do_not_win(self):
        def evaluate(params):  # the best region fails: the search must not report it
            return [{"objective": None if abs(p["bsky_nspm"] - B_OPT) < 20000 else bowl(p)}
                    for p in params]

        study, _ = tune.search({"bsky_nspm": (20000, 150000, 250, False),
                                "vo_mmps": (10, 1000, 1, True)}, evaluate, 20, 5, 3)
        self.assertGreaterEqual(abs(study.best_trial.params["bsky_nspm"] - B_OPT), 20000)

    def test_integer_and_mm_axes(self):
        # K_F an integer, the zone in mm on a 0.1 mm grid: every value asked is one the
        # options take; a bowl at K_F 1300, zone 14.2 mm is found
        seen = []

        def evaluate(params):
            seen.extend(params)
            return [{"objective": ((p["kf_n_per_a"] - 1300) / 200) ** 2
                     + (p["endstop_zone_mm"] - 14.2) ** 2} for p in params]

        study, _ = tune.search({"kf_n_per_a": (900, 1500, 1, False),
                                "endstop_zone_mm": (13.0, 17.0, 0.1, False)}, evaluate, 40,
                               4, 2)
        for p in seen:
            self.assertIsInstance(p["kf_n_per_a"], int)
            self.assertTrue(900 <= p["kf_n_per_a"] <= 1500)
            z = p["endstop_zone_mm"]
            self.assertTrue(13.0 <= z <= 17.0 and abs(z * 10 - round(z * 10)) < 1e-9, z)
            self.assertEqual(z, round(z, 3))
        b = study.best_trial.params
        self.assertLess(abs(b["kf_n_per_a"] - 1300), 120, b)
        self.assertLess(abs(b["endstop_zone_mm"] - 14.2), 0.7, b)

    def test_resumed_trials_are_new(self):
        # a search of 3 trials (all in TPE's random startup phase) told to a new one of
        # the same seed: none of the new trials is an earlier one again
        space = {"bsky_nspm": (20000, 150000, 250, False), "vo_mmps": (10, 1000, 1, True)}
        first, again = [], []

        def record(into):
            def evaluate(params):
                into.extend(params)
                return [{"objective": bowl(p)} for p in params]
            return evaluate

        tune.search(space, record(first), trials=3, batch=3, seed=1)
        numbers = []
        tune.search(space, record(again), trials=9, batch=3, seed=1,
                    on_trial=lambda n, p, o: numbers.append(n),
                    previous=[(p, bowl(p)) for p in first])
        self.assertEqual(len(again), 6)
        self.assertEqual(numbers, list(range(3, 9)))
        key = [tuple(sorted(p.items())) for p in first + again]
        self.assertEqual(len(set(key)), 9, first + again)
        self.assertNotEqual(tune.resumed_seed(1, 3), 1)
        self.assertEqual(tune.resumed_seed(1, 0), 1)

    def test_a_point_tried_is_not_asked_again(self):
        # 4 points in all, 4 trials: each asked once (a repeat is asked again)
        seen = []

        def evaluate(params):
            seen.extend(params)
            return [{"objective": float(p["kf_n_per_a"])} for p in params]

        _, best = tune.search({"kf_n_per_a": (1000, 1003, 1, False)}, evaluate, 4, 2, 5)
        self.assertEqual(sorted(p["kf_n_per_a"] for p in seen), [1000, 1001, 1002, 1003])
        self.assertEqual(seen[best]["kf_n_per_a"], 1000)

    def test_an_exhausted_grid_repeats(self):
        # 2 points, 4 trials: after both, a repeat is run (REDRAWS asks), not an error
        seen = []

        def evaluate(params):
            seen.extend(params)
            return [{"objective": float(p["kf_n_per_a"])} for p in params]

        numbers = []
        tune.search({"kf_n_per_a": (1000, 1001, 1, False)}, evaluate, 4, 1, 5,
                    on_trial=lambda n, p, o: numbers.append(n))
        self.assertEqual(numbers, [0, 1, 2, 3])
        self.assertEqual(sorted({p["kf_n_per_a"] for p in seen}), [1000, 1001])

    def test_non_finite_objectives_fail(self):
        # a NaN or infinite objective is a failed trial, told and resumed as one
        space = {"bsky_nspm": (20000, 150000, 250, False)}
        seen = []

        def evaluate(params):
            seen.extend(params)
            return [{"objective": [math.nan, math.inf, 2.0, 1.0][len(seen) - len(params) + i]}
                    for i, p in enumerate(params)]

        study, best = tune.search(space, evaluate, 4, 2, 1)
        self.assertEqual(best, 3)
        self.assertEqual(study.best_trial.value, 1.0)
        _, best = tune.search(space, lambda ps: [{"objective": 5.0} for _ in ps], 5, 1, 1,
                              previous=[({"bsky_nspm": 50000}, math.nan),
                                        ({"bsky_nspm": 60000}, math.inf),
                                        ({"bsky_nspm": 70000}, None),
                                        ({"bsky_nspm": 80000}, 3.0)])
        self.assertEqual(best, 3)
        ok = {"accel.a_L_mps2.wrms_mps2": 0.5, "accel.a_R_mps2.wrms_mps2": 0.6, "impacts": 2}
        for bad in (math.nan, math.inf):
            o = tune.outcome([ok, dict(ok, **{"accel.a_R_mps2.wrms_mps2": bad})] * 2
                             + [dict(ok, impacts=bad)] * 3, 0, 0.1)
            self.assertIsNone(o["objective"])
            self.assertEqual(o["failed"], 1)
            self.assertIn("not finite", o["error"])
        o = tune.outcome([ok], 2, 0.1)
        self.assertEqual((o["objective"], o["runs"], o["failed"]), (None, 3, 2))
        o = tune.outcome([ok], 0, 0.1)
        self.assertAlmostEqual(o["objective"], 0.8)
        self.assertEqual((o["failed"], o["error"]), (0, ""))

    def test_objective(self):
        rows = [{"accel.a_L_mps2.wrms_mps2": 0.5, "accel.a_R_mps2.wrms_mps2": 0.6, "impacts": 2},
                {"accel.a_L_mps2.wrms_mps2": 0.4, "accel.a_R_mps2.wrms_mps2": 0.3, "impacts": 0},
                {"accel.a_L_mps2.wrms_mps2": 0.7, "accel.a_R_mps2.wrms_mps2": 0.2, "impacts": 1}]
        # per run: 0.6 + 0.1*2 = 0.8, 0.4 + 0 = 0.4, 0.7 + 0.1 = 0.8 -> median 0.8
        o = tune.objective(rows, 0.1)
        self.assertAlmostEqual(o["objective"], 0.8)
        self.assertAlmostEqual(o["median_aw_mps2"], 0.6)
        self.assertEqual(o["median_impacts"], 1)


def dominated_brute(points):
    """Indices not dominated by any other point (both coordinates minimised), O(n^2)."""
    return {i for i, (x, y) in enumerate(points)
            if not any(a <= x and b <= y and (a < x or b < y) for a, b in points)}


def row(trial, aw, imp, failed=0):
    return {"trial": str(trial), "bsky_nspm": "50000", "vo_mmps": "100", "kf_n_per_a": "",
            "endstop_zone_mm": "", "schedule_scale": "",
            "objective": "" if failed else repr(aw + 0.05 * imp),
            "median_aw_mps2": "" if failed else repr(aw),
            "median_impacts": "" if failed else repr(imp), "runs": "2",
            "failed": str(failed), "error": "1 of 2 runs failed" if failed else ""}


class Pareto(unittest.TestCase):
    def test_front_against_brute_force(self):
        rng = np.random.default_rng(7)
        for n in (1, 2, 5, 40, 200):
            # impacts are counts (medians: halves), a_w on a coarse grid: many ties
            pts = [(float(rng.integers(0, 12)) / 10, float(rng.integers(0, 9)) / 2)
                   for _ in range(n)]
            front = tune.pareto_front(pts)
            self.assertEqual(set(front), dominated_brute(pts), pts)
            self.assertEqual(len(front), len(set(front)))
            xs = [pts[i][0] for i in front]
            self.assertEqual(xs, sorted(xs))

    def test_known_front(self):
        # a front y = 12 / x on x = 1..6, every other point strictly above it
        front = [(float(x), 12.0 / x) for x in range(1, 7)]
        above = [(x + 0.5, 12.0 / x) for x in range(1, 6)] + [(3.0, 5.0), (6.0, 3.0)]
        pts = above[:3] + front + above[3:]
        got = tune.pareto_front(pts)
        self.assertEqual([pts[i] for i in got], front)

    def test_non_finite_points_are_not_on_the_front(self):
        pts = [(0.5, 1.0), (math.nan, 0.0), (0.1, math.inf), (0.4, 2.0), (-math.inf, 0.0),
               (0.3, math.nan)]
        self.assertEqual(tune.pareto_front(pts), [3, 0])

    def test_files_with_non_finite_rows(self):
        # rows of a table written before non-finite objectives were failed trials
        nan = dict(row(1, 0.2, 0), objective="nan", median_aw_mps2="nan")
        inf = dict(row(2, 0.2, 0), objective="inf", median_impacts="inf")
        with tempfile.TemporaryDirectory() as d:
            front = tune.write_pareto(d, [row(0, 0.5, 1), nan, inf, row(3, 0.6, 0)])
            self.assertEqual([r["trial"] for r in front], ["0", "3"])
            with open(os.path.join(d, "pareto.csv"), newline="") as f:
                self.assertEqual([r["trial"] for r in csv.DictReader(f)], ["0", "3"])

    def test_files(self):
        rows = [row(0, 0.50, 0), row(1, 0.40, 1), row(2, 0.45, 1), row(3, 0.30, 3),
                row(4, 0.1, 0, failed=1), row(5, 0.40, 1), row(6, 0.60, 0)]
        with tempfile.TemporaryDirectory() as d:
            tune.write_pareto(d, rows)
            with open(os.path.join(d, "pareto.csv"), newline="") as f:
                got = list(csv.DictReader(f))
            ok = [r for r in rows if r["failed"] == "0"]
            ref = dominated_brute([(float(r["median_aw_mps2"]), float(r["median_impacts"]))
                                   for r in ok])
            self.assertEqual(sorted(r["trial"] for r in got),
                             sorted(ok[i]["trial"] for i in ref))
            self.assertEqual(sorted(r["trial"] for r in got), ["0", "1", "3", "5"])
            with open(os.path.join(d, "pareto.png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


def crc8_sae_j1850(data):
    """Written from the definition: the message (MSB first, init 0xFF in the register)
    divided bit by bit by x^8 + x^4 + x^3 + x^2 + 1, the remainder inverted."""
    reg = 0xFF
    for byte in data:
        for k in range(7, -1, -1):
            top = (reg >> 7) ^ ((byte >> k) & 1)
            reg = (reg << 1) & 0xFF
            if top:
                reg ^= 0x1D
    return reg ^ 0xFF


def defines(text):
    return {m.group(1): m.group(2) for m in
            re.finditer(r"^#define\s+(\w+)\s+(\S+)", text, re.M)}


class EcuConfig(unittest.TestCase):
    def test_halves_round_away_from_zero(self):
        # as std::lround (cabsusp-hil's parser): 2.5 -> 3 and 4.5 -> 5, where round()
        # would give 2 and 4
        for x, want in ((2.5, 3), (4.5, 5), (-2.5, -3), (2.4999, 2), (3.5, 4), (0.0, 0)):
            self.assertEqual(ecu_config.round_half_away(x), want, x)
        d = ecu_config.describe("hsac", {"schedule_scale": 2.5 / 65536})
        self.assertEqual(d["config"]["sched_scale_q16"], 3)
        self.assertEqual(defines(d["header"])["HSAC_SCHED_SCALE_Q16_DEFAULT"], "3U")

    def test_crc_reference(self):
        self.assertEqual(crc8_sae_j1850(b"123456789"), 0x4B)   # the published check value
        # can/README.md's SENSOR_A example: 110#0080FF7F34122AB6
        self.assertEqual(crc8_sae_j1850(bytes.fromhex("1001" "0080FF7F34122A")), 0xB6)
        rng = np.random.default_rng(3)
        for _ in range(200):
            data = bytes(rng.integers(0, 256, int(rng.integers(0, 12))).tolist())
            self.assertEqual(ecu_config.crc8_j1850(data), crc8_sae_j1850(data))

    def check_frame(self, controller, params):
        import cantools
        d = ecu_config.describe(controller, params)
        m = re.fullmatch(r"can0 200#([0-9A-F]{16})", d["cansend"])
        self.assertIsNotNone(m, d["cansend"])
        self.assertEqual(d["candump"], "(0.000000) " + d["cansend"])
        data = bytes.fromhex(m.group(1))
        self.assertEqual(data[7], crc8_sae_j1850(bytes([0x00, 0x02]) + data[:7]))
        db = cantools.database.load_file(os.path.join(ROOT, "can", "cabsusp.dbc"))
        sig = db.decode_message(0x200, data, decode_choices=False)
        with open(os.path.join(ROOT, "firmware", "include", "config.h")) as f:
            cfgh = defines(f.read())
        self.assertEqual(sig["MODE"], {"sa": 2, "nj": 3, "hsac": 4}[controller])
        self.assertEqual(sig["BSKY"], params["bsky_nspm"])
        self.assertEqual(sig["VO"], params.get("vo_mmps",
                                               int(cfgh["CFG_DEFAULT_VO_MMPS"].rstrip("U"))))
        self.assertEqual(sig["ON_CURRENT"], int(cfgh["CFG_DEFAULT_ON_MA"].rstrip("U")))
        self.assertEqual(sig["FALLBACK"], int(cfgh["CFG_DEFAULT_FALLBACK_MA"].rstrip("U")))
        self.assertEqual((sig["COUNTER"], sig["REQ_ID"]), (0, 1))
        self.assertEqual(data[0] & 0x38, 0, "reserved bits 3..5")
        h = defines(d["header"])
        self.assertEqual(h["CFG_DEFAULT_MODE"], "CS_MODE_" + controller.upper())
        self.assertEqual(h["CFG_DEFAULT_BSKY_NSPM"], f"{params['bsky_nspm']}U")
        # every name of the snippet is a define of the firmware's headers
        names = set(cfgh)
        for hdr in ("endstop.h", "hsac.h"):
            with open(os.path.join(ROOT, "firmware", "include", hdr)) as f:
                names |= set(defines(f.read()))
        self.assertLessEqual(set(h), names)
        self.assertIn("HSAC_SCHED_SCALE_Q16_DEFAULT", h)
        return d, data

    def test_frames(self):
        self.check_frame("hsac", {"bsky_nspm": 62500, "vo_mmps": 200})
        self.check_frame("nj", {"bsky_nspm": 1000000, "vo_mmps": 10000})
        d, _ = self.check_frame("sa", {"bsky_nspm": 1000})
        self.assertEqual(d["hil"], "--controller sa --bsky 1000")
        d, _ = self.check_frame("hsac", {"bsky_nspm": 50000, "vo_mmps": 100, "kf_n_per_a": 1300,
                                         "endstop_zone_mm": 14.3, "schedule_scale": 1.35})
        self.assertEqual(d["hil"], "--controller hsac --bsky 50000 --vo 100 --kf 1300 "
                         "--endstop-zone-mm 14.3 --schedule-scale 1.35")
        h = defines(d["header"])
        self.assertEqual((h["CFG_DEFAULT_KF_N_PER_A"], h["ENDSTOP_ZONE_UM_DEFAULT"],
                          h["HSAC_SCHED_SCALE_Q16_DEFAULT"]),
                         ("1300U", "14300", f"{round(1.35 * 65536)}U"))

    @unittest.skipUnless(CODEC_TOOL, "CABSUSP_CODEC_TOOL not set (needs hil_codec_tool)")
    def test_the_c_codec_encodes_the_same_bytes(self):
        for controller, params in (("hsac", {"bsky_nspm": 87500, "vo_mmps": 350}),
                                   ("nj", {"bsky_nspm": 1000000, "vo_mmps": 1}),
                                   ("sa", {"bsky_nspm": 1000})):
            d, data = self.check_frame(controller, params)
            c = d["config"]
            line = (f"ECU_CONFIG 1 {ecu_config.modes()[controller]} {c['bsky_nspm']} "
                    f"{c['vo_mmps']} {c['on_current_ma']} {c['fallback_ma']}\n")
            with tempfile.TemporaryDirectory() as tmp:
                log = os.path.join(tmp, "c.log")
                subprocess.run([CODEC_TOOL, "encode", log], input=line, text=True,
                               check=True, timeout=30)
                with open(log) as f:
                    frame = f.read().split()[2]
            self.assertEqual(frame, "200#" + data.hex().upper(), line)

    @unittest.skipUnless(REPLAY, "CABSUSP_REPLAY not set (needs the built cabsusp-replay)")
    def test_the_firmware_applies_it(self):
        d, _ = self.check_frame("hsac", {"bsky_nspm": 87500, "vo_mmps": 350})
        bad = d["candump"][:-2] + "%02X" % (int(d["candump"][-2:], 16) ^ 0x01)
        for line, accepted, crc in ((d["candump"], 1, 0), (bad, 0, 1)):
            with tempfile.NamedTemporaryFile("w", suffix=".log") as f:
                f.write(line + "\n")
                f.flush()
                p = subprocess.run([REPLAY, "--log", f.name, "--ecu"], capture_output=True,
                                   text=True, timeout=30)
            # nothing to compare (no DAMPER_CMD in the log): exit 2, the counts printed
            self.assertIn(f"ECU_CONFIG  accepted {accepted} ", p.stdout)
            self.assertRegex(p.stdout, rf"ECU_CONFIG .*rejected: dlc 0 crc {crc} range 0")
            self.assertIn(f"ECU_CONFIG: {accepted} applied, 0 refused", p.stdout)


TINY = """\
[run]
duration_s = 0.5
[axes]
scenarios = ["lab-heave-3.5hz"]
controllers = ["hsac"]
[search]
trials = 4
batch = 2
bsky_nspm = [20000, 150000]
vo_mmps = [10, 1000]
kf_n_per_a = [900, 1500]
endstop_zone_mm = [13, 17]
schedule_scale = [0.5, 2]
"""


def run_tune(path, out, timeout=240):
    env = dict(os.environ, CABSUSP_HIL=HIL, TMPDIR=os.path.dirname(out))
    return subprocess.run([sys.executable, os.path.join(ROOT, "tools", "ride-tune"), path,
                           "--out", out, "--jobs", "2"], capture_output=True, text=True,
                          timeout=timeout, env=env)


def trials_of(out):
    with open(os.path.join(out, "trials.csv"), newline="") as f:
        return list(csv.DictReader(f))


@unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
class EndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ride-tune-test-")
        cls.file = os.path.join(cls.tmp, "tune.toml")
        with open(cls.file, "w") as f:
            f.write(TINY)
        cls.out = os.path.join(cls.tmp, "out")
        cls.p = run_tune(cls.file, cls.out)

    @classmethod
    def tearDownClass(cls):
        import shutil
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_outputs(self):
        self.assertEqual(self.p.returncode, 0, self.p.stderr)
        rows = trials_of(self.out)
        self.assertEqual([r["trial"] for r in rows], ["0", "1", "2", "3"])
        self.assertTrue(all(r["failed"] == "0" and r["objective"] for r in rows))
        with open(os.path.join(self.out, "pareto.csv"), newline="") as f:
            front = [r["trial"] for r in csv.DictReader(f)]
        pts = [(float(r["median_aw_mps2"]), float(r["median_impacts"])) for r in rows]
        self.assertEqual(sorted(front), sorted(rows[i]["trial"] for i in dominated_brute(pts)))
        self.assertTrue(os.path.getsize(os.path.join(self.out, "pareto.png")) > 0)

    def test_best(self):
        import cantools
        rows = trials_of(self.out)
        best = min(rows, key=lambda r: float(r["objective"]))
        with open(os.path.join(self.out, "best.txt")) as f:
            text = f.read()
        self.assertIn(text, self.p.stdout)
        self.assertIn(f"trial {best['trial']},", text)
        self.assertIn(f"cabsusp-hil run --controller hsac --bsky {best['bsky_nspm']} "
                      f"--vo {best['vo_mmps']} --kf {best['kf_n_per_a']} --endstop-zone-mm "
                      f"{float(best['endstop_zone_mm']):g} --schedule-scale "
                      f"{float(best['schedule_scale']):g}\n", text)
        m = re.search(r"^cansend can0 200#([0-9A-F]{16})$", text, re.M)
        self.assertIsNotNone(m, text)
        self.assertIn(f"\n(0.000000) can0 200#{m.group(1)}\n", text)
        data = bytes.fromhex(m.group(1))
        sig = cantools.database.load_file(os.path.join(ROOT, "can", "cabsusp.dbc")) \
            .decode_message(0x200, data, decode_choices=False)
        self.assertEqual((sig["MODE"], sig["BSKY"], sig["VO"]),
                         (4, int(best["bsky_nspm"]), int(best["vo_mmps"])))
        self.assertEqual(data[7], crc8_sae_j1850(bytes([0x00, 0x02]) + data[:7]))
        h = defines(text)
        self.assertEqual(h["CFG_DEFAULT_BSKY_NSPM"], best["bsky_nspm"] + "U")
        self.assertEqual(h["CFG_DEFAULT_VO_MMPS"], best["vo_mmps"] + "U")
        self.assertEqual(h["CFG_DEFAULT_KF_N_PER_A"], best["kf_n_per_a"] + "U")
        self.assertEqual(int(h["ENDSTOP_ZONE_UM_DEFAULT"]),
                         round(float(best["endstop_zone_mm"]) * 1000))
        self.assertEqual(h["HSAC_SCHED_SCALE_Q16_DEFAULT"],
                         f"{round(float(best['schedule_scale']) * 65536)}U")
        for r in rows:   # every trial's values are the options' (an integer; 0.1 mm steps)
            self.assertTrue(900 <= int(r["kf_n_per_a"]) <= 1500)
            z = float(r["endstop_zone_mm"])
            self.assertTrue(13 <= z <= 17 and abs(z * 10 - round(z * 10)) < 1e-9, z)
            x = float(r["schedule_scale"])
            self.assertTrue(0.5 <= x <= 2 and abs(x * 20 - round(x * 20)) < 1e-9, x)


@unittest.skipUnless(HIL, "CABSUSP_HIL not set (needs the built cabsusp-hil)")
class Resume(unittest.TestCase):
    """A search continued from its trials.csv: the trials there told to Optuna, not run."""

    def test_resume(self):
        import shutil
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "tune.toml")
            with open(path, "w") as f:
                f.write(TINY)
            out = os.path.join(tmp, "out")
            p = run_tune(path, out)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(out, "trials.csv")) as f:
                lines = f.read().splitlines(keepends=True)
            self.assertEqual(len(lines), 5)
            # a crash mid-row: the 4th trial's row cut short, so it is run anew
            with open(os.path.join(out, "trials.csv"), "w") as f:
                f.write("".join(lines[:4]) + lines[4][:9])
            with open(path, "w") as f:
                f.write(TINY.replace("trials = 4", "trials = 6"))
            p = run_tune(path, out)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("3 trials of", p.stderr)
            with open(os.path.join(out, "trials.csv")) as f:
                again = f.read().splitlines(keepends=True)
            self.assertEqual(again[:4], lines[:4])      # the whole rows, as they were
            self.assertEqual([r["trial"] for r in trials_of(out)], [str(i) for i in range(6)])
            ran = re.findall(r"ride-tune: trial (\d+):", p.stderr)
            self.assertEqual(ran, ["3", "4", "5"])      # none of 0..2 run again
            rows = trials_of(out)
            searched = ("bsky_nspm", "vo_mmps", "kf_n_per_a", "endstop_zone_mm",
                        "schedule_scale")
            earlier = {tuple(r[k] for k in searched) for r in rows[:3]}
            for r in rows[3:]:   # the resumed sampler is not the first one replayed
                self.assertNotIn(tuple(r[k] for k in searched), earlier, rows)
            self.assertTrue(os.path.exists(os.path.join(out, "search.json")))
            best = min(rows, key=lambda r: float(r["objective"]))
            self.assertIn(f"best of 6 trials: trial {best['trial']},", p.stdout)
            # all done: nothing runs, the same best
            snap = os.path.join(tmp, "snap")
            shutil.copytree(out, snap)
            p = run_tune(path, out)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertEqual(re.findall(r"ride-tune: trial (\d+):", p.stderr), [])
            with open(os.path.join(out, "trials.csv")) as a, \
                    open(os.path.join(snap, "trials.csv")) as b:
                self.assertEqual(a.read(), b.read())
            self.assertIn(f"best of 6 trials: trial {best['trial']},", p.stdout)
            # a table of another search is refused, kept as it is
            with open(path, "w") as f:   # every recorded V_o is below this range
                f.write(TINY.replace("vo_mmps = [10, 1000]", "vo_mmps = [2000, 3000]"))
            p = run_tune(path, out)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("trials.csv:2: vo_mmps", p.stderr)
            self.assertIn("is off this search's range [2000, 3000]", p.stderr)
            with open(path, "w") as f:
                f.write(TINY.replace("vo_mmps = [10, 1000]\n", ""))
            p = run_tune(path, out)
            self.assertEqual(p.returncode, 2, p.stderr)
            self.assertIn("trials.csv:2: vo_mmps searched", p.stderr)
            with open(os.path.join(out, "trials.csv")) as a, \
                    open(os.path.join(snap, "trials.csv")) as b:
                self.assertEqual(a.read(), b.read())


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
        self.check(ok.replace("[search]", "kf_n_per_a = [1000]\n[search]"),
                   "FILE:axes.kf_n_per_a: searched by ride-tune")
        self.check(ok.replace('"hsac"', '"nj"') + "endstop_zone_mm = [13, 17]\n",
                   "FILE:search.endstop_zone_mm: nj takes no endstop level")
        self.check(ok + "endstop_zone_mm = [13, 24.5]\n", "FILE:search.endstop_zone_mm:",
                   "in 1..24 mm in steps of 0.1")
        self.check(ok + "endstop_zone_mm = [13.05, 17]\n", "steps of 0.1")
        self.check(ok + "kf_n_per_a = [50, 1500]\n", "FILE:search.kf_n_per_a: [50, 1500]")
        self.check(ok.replace("bsky_nspm = [20000, 90000]\n", ""),
                   "FILE:search: give at least one of bsky_nspm, vo_mmps, kf_n_per_a, "
                   "endstop_zone_mm, schedule_scale")
        self.check(ok + "schedule_scale = [0.5, 2.02]\n", "FILE:search.schedule_scale:",
                   "in 0..4 in steps of 0.05")
        self.check(ok.replace('"hsac"', '"sa"') + "schedule_scale = [0.5, 2]\n",
                   "FILE:search.schedule_scale: sa takes no b_sky schedule")

    def test_a_table_of_another_search_is_refused(self):
        # DIR/search.json of the search that wrote trials.csv against this file: the key
        # that differs named, exit 2, both files kept
        ok = self.OK
        for other, key in ((ok.replace('"hsac"', '"nj"'), "axes.controllers"),
                           (ok.replace("[axes]", '[run]\nduration_s = 3\n[axes]'),
                            "run.duration_s"),
                           (ok.replace("lab-heave-3.5hz", "lab-heave-3hz"), "axes.scenarios"),
                           (ok + "impact_penalty_mps2 = 0.2\n", "impact_penalty_mps2"),
                           (ok + "sampler_seed = 7\n", "sampler_seed"),
                           (ok.replace("[20000, 90000]", "[20000, 100000]"),
                            "search.bsky_nspm")):
            with tempfile.TemporaryDirectory() as d:
                here, there = os.path.join(d, "here.toml"), os.path.join(d, "there.toml")
                for p, text in ((here, ok), (there, other)):
                    with open(p, "w") as f:
                        f.write(text)
                out = os.path.join(d, "out")
                os.makedirs(out)
                tune.write_record(os.path.join(out, "search.json"),
                                  tune.search_record(*tune.load(there)))
                with open(os.path.join(out, "trials.csv"), "w") as f:
                    f.write(",".join(tune.HEAD) + "\n")
                with open(os.path.join(out, "search.json")) as f:
                    before = f.read()
                err = io.StringIO()
                with contextlib.redirect_stderr(err):
                    rc = tune.main([here, "--out", out])
                self.assertEqual(rc, 2, err.getvalue())
                self.assertIn(f"{out}/search.json:{key}: ", err.getvalue())
                self.assertIn("another search", err.getvalue())
                with open(os.path.join(out, "search.json")) as f:
                    self.assertEqual(f.read(), before)
                with open(os.path.join(out, "trials.csv")) as f:
                    self.assertEqual(f.read(), ",".join(tune.HEAD) + "\n")
                # trials and batch are no part of it: the same search made longer
                sw, cfg = tune.load(here)
                cfg2 = dict(cfg, trials=99, batch=7)
                self.assertEqual(tune.search_record(sw, cfg), tune.search_record(sw, cfg2))
                # no record beside a table: refused too
                os.remove(os.path.join(out, "search.json"))
                err = io.StringIO()
                with contextlib.redirect_stderr(err):
                    rc = tune.main([here, "--out", out])
                self.assertEqual(rc, 2, err.getvalue())
                self.assertIn(f"{out}/search.json: missing", err.getvalue())

    def test_not_utf8(self):
        # the tune file, a trials.csv or a search.json of another encoding: exit 2 naming
        # FILE:LINE, the files kept
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "latin1.toml")
            with open(path, "wb") as f:
                f.write(self.OK.replace("[search]", "[search] # caf\xe9").encode("latin-1"))
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                rc = tune.main([path, "--out", os.path.join(d, "out")])
            self.assertEqual(rc, 2, err.getvalue())
            self.assertEqual(err.getvalue(), f"ride-tune: {path}:4: not UTF-8 (byte 0xE9)\n")
            with open(path, "w") as f:
                f.write(self.OK)
            out = os.path.join(d, "out")
            os.makedirs(out)
            record = os.path.join(out, "search.json")
            tune.write_record(record, tune.search_record(*tune.load(path)))
            trials = os.path.join(out, "trials.csv")
            for name, text in ((trials, ",".join(tune.HEAD) + "\n0,x\xe9\n"),
                               (record, '{"run": "caf\xe9"}\n')):
                with open(trials, "w") as f:
                    f.write(",".join(tune.HEAD) + "\n")
                with open(name, "wb") as f:
                    f.write(text.encode("latin-1"))
                err = io.StringIO()
                with contextlib.redirect_stderr(err):
                    rc = tune.main([path, "--out", out])
                self.assertEqual(rc, 2, err.getvalue())
                line = 2 if name == trials else 1
                self.assertIn(f"{name}:{line}: not UTF-8 (byte 0xE9)", err.getvalue())
                with open(name, "rb") as f:
                    self.assertEqual(f.read(), text.encode("latin-1"))

    def test_a_bad_number_names_its_column(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ok.toml")
            with open(path, "w") as f:
                f.write(self.OK)
            trials = os.path.join(d, "out", "trials.csv")
            os.makedirs(os.path.dirname(trials))
            good = {h: "" for h in tune.HEAD} | {"trial": "0", "bsky_nspm": "50000",
                                                  "objective": "0.5", "median_aw_mps2": "0.4",
                                                  "median_impacts": "2", "runs": "1",
                                                  "failed": "0"}
            for col, v in (("bsky_nspm", "abc"), ("bsky_nspm", "50000.5"),
                           ("objective", "x"), ("median_aw_mps2", "0,4"),
                           ("median_impacts", "two")):
                with self.subTest(col=col, v=v):
                    with open(trials, "w", newline="") as f:
                        w = csv.DictWriter(f, tune.HEAD)
                        w.writeheader()
                        w.writerow(good | {col: v})
                    err = io.StringIO()
                    with contextlib.redirect_stderr(err):
                        rc = tune.main([path, "--out", os.path.join(d, "out")])
                    self.assertEqual(rc, 2, err.getvalue())
                    self.assertEqual(err.getvalue(),
                                     f"ride-tune: {trials}:2: {col}: not a number: {v!r}\n")

    def test_a_foreign_table_is_kept(self):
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
            self.assertIn(f"{trials}: not a trials table of this ride-tune", err.getvalue())
            with open(trials) as f:
                self.assertEqual(f.read(), "an earlier search\n")


if __name__ == "__main__":
    unittest.main()
