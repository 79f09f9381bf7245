# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_tracefile.py — tools/ride/tracefile.py and metrics.run_metrics on a
synthetic trace whose answers are counted by hand, and on bad files.

The synthetic trace (1 kHz, 20 s, 20 000 samples):
  a_L_mps2   1.0 sin(2 pi 5 t)      rms 1/sqrt2, peaks +-1, a_w = 1.039/sqrt2 (Table 3)
  a_R_mps2   0.5 sin(2 pi 10 t)     rms 0.5/sqrt2, peaks +-0.5, a_w = 0.5*0.988/sqrt2
             (fs/f a multiple of 4: the peaks fall on samples)
  d_L_m      0 except 0.020 for 200 samples, -0.016 for 50, 0.0149 for 100 (outside the
             zone), exactly 0.015 for 10 (inside: |d| >= 15 mm)  -> endstop 0.260 s
  d_R_m      0.002 throughout                                    -> mean 2 mm, 0 s
  f_bump_L_N 10 N on samples 0-4 (a contact at the start counts), a 50-sample pulse
             100..1500..100 N at 1000, 800 N on 1100-1119        -> 3 impacts, 1500 N
  f_bump_R_N -2500 N on 2000-2009                                -> 1 impact, 2500 N
  i_L_A      2.0 A on 0-499, 1.995 A on 500-599 (saturated: >= 1.995), 1.99 A on
             600-999, else 0    -> mean 1995.5/20000 A, saturated 0.600 s
  i_R_A      0.3 A              -> mean 0.3 A, saturated 0 s
The weighted values include the weighting's start-up transient (the sines start
abruptly at t = 0); the 1 % tolerance covers it for a_w, MTVV and VDV (< 0.2 % for
these 20 s records); the crest factor is bounded (the transient overshoots 3-9 %).
"""

import json
import math
import os
import stat
import subprocess
import sys
import tempfile
import unittest

import numpy as np

TOOLS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools")
sys.path.insert(0, TOOLS)
from ride import metrics, tracefile  # noqa: E402
from ride.tracefile import TraceError  # noqa: E402

FS = 1000.0
N = 20000
COLUMNS = ["t_s", "d_L_m", "d_R_m", "vrel_L_mps", "vrel_R_mps", "a_L_mps2", "a_R_mps2",
           "i_L_A", "i_R_A", "f_bump_L_N", "f_bump_R_N"]


def synthetic(extra=None, drop=()):
    """Columns of the synthetic trace as a dict name -> array."""
    t = np.arange(N) / FS
    c = {name: np.zeros(N) for name in COLUMNS}
    c["t_s"] = t
    c["a_L_mps2"] = 1.0 * np.sin(2 * math.pi * 5 * t)
    c["a_R_mps2"] = 0.5 * np.sin(2 * math.pi * 10 * t)
    c["d_L_m"][1000:1200] = 0.020
    c["d_L_m"][2000:2050] = -0.016
    c["d_L_m"][3000:3100] = 0.0149
    c["d_L_m"][3500:3510] = 0.015
    c["d_R_m"][:] = 0.002
    c["f_bump_L_N"][0:5] = 10.0
    k = np.arange(50)
    c["f_bump_L_N"][1000:1050] = 100.0 + 1400.0 * (1 - np.abs(k - 25) / 25)
    c["f_bump_L_N"][1100:1120] = 800.0
    c["f_bump_R_N"][2000:2010] = -2500.0
    c["i_L_A"][0:500] = 2.0
    c["i_L_A"][500:600] = 1.995
    c["i_L_A"][600:1000] = 1.99
    c["i_R_A"][:] = 0.3
    if extra:
        c.update(extra)
    for name in drop:
        del c[name]
    return c


def write(path, cols):
    names = list(cols)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*(cols[n] for n in names)):
            f.write(",".join(f"{v:.3f}" if n == "t_s" else f"{v:.9g}"
                             for n, v in zip(names, row)) + "\n")


def write_npy(path, cols, dtype="<f8"):
    """The columns as a .npy structured array (numpy's own writer), one field per column."""
    names = list(cols)
    arr = np.zeros(len(cols[names[0]]), dtype=[(n, dtype) for n in names])
    for n in names:
        arr[n] = cols[n]
    np.save(path, arr)


def write_text(path, text):
    with open(path, "w") as f:
        f.write(text)


class Synthetic(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.path = os.path.join(cls.tmp.name, "synthetic.csv")
        write(cls.path, synthetic())
        cls.m = metrics.run_metrics(cls.path)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_header_facts(self):
        m = self.m
        self.assertEqual(m["n_samples"], N)
        self.assertAlmostEqual(m["fs_hz"], FS, places=6)
        self.assertAlmostEqual(m["duration_s"], 20.0, places=6)
        self.assertEqual(m["file"], self.path)

    def test_accel(self):
        a = self.m["accel"]
        self.assertEqual(sorted(a), ["a_L_mps2", "a_R_mps2"])
        for name, amp, wk in (("a_L_mps2", 1.0, 1.039), ("a_R_mps2", 0.5, 0.988)):
            c = a[name]
            self.assertEqual(c["weighting"], "Wk")
            self.assertAlmostEqual(c["rms_mps2"], amp / math.sqrt(2), places=9)
            self.assertAlmostEqual(c["peak_pos_mps2"], amp, places=9)
            self.assertAlmostEqual(c["peak_neg_mps2"], -amp, places=9)
            self.assertLess(abs(c["wrms_mps2"] / (amp * wk / math.sqrt(2)) - 1), 0.01)
            # stationary sine: MTVV = a_w, VDV = a_w-amplitude (3T/8)^(1/4), crest sqrt2
            self.assertLess(abs(c["mtvv_ratio"] - 1), 0.01)
            self.assertLess(abs(c["vdv_mps175"] / (amp * wk * (3 * 20 / 8) ** 0.25) - 1),
                            0.01)
            # the crest factor sees the weighting's overshoot at the abrupt start (3 %
            # at 5 Hz, 9 % at 10 Hz); sqrt 2 of a stationary sine is in test_metrics
            self.assertGreater(c["crest_factor"], math.sqrt(2) * (1 - 1e-3))
            self.assertLess(c["crest_factor"], math.sqrt(2) * 1.10)
        self.assertLess(abs(a["a_L_mps2"]["psd_peak_hz"] - 5.0), FS / 4096 / 2)
        self.assertLess(abs(a["a_R_mps2"]["psd_peak_hz"] - 10.0), FS / 4096 / 2)
        self.assertNotIn("bpost_total", self.m)

    def test_displacement(self):
        d = self.m["displacement"]
        dl = d["d_L_m"]
        self.assertAlmostEqual(dl["peak_pos_m"], 0.020, places=12)
        self.assertAlmostEqual(dl["peak_neg_m"], -0.016, places=12)
        want_ms = (200 * 0.020 ** 2 + 50 * 0.016 ** 2 + 100 * 0.0149 ** 2
                   + 10 * 0.015 ** 2) / N
        self.assertAlmostEqual(dl["rms_m"], math.sqrt(want_ms), places=12)
        self.assertAlmostEqual(d["d_R_m"]["mean_m"], 0.002, places=12)
        self.assertAlmostEqual(d["d_R_m"]["rms_m"], 0.002, places=12)

    def test_dampers(self):
        left, right = self.m["dampers"]["L"], self.m["dampers"]["R"]
        self.assertEqual(left["bump_impacts"], 3)
        self.assertAlmostEqual(left["bump_peak_force_n"], 1500.0, places=6)
        self.assertAlmostEqual(left["bump_contact_time_s"], 0.075, places=9)
        self.assertEqual(right["bump_impacts"], 1)
        self.assertAlmostEqual(right["bump_peak_force_n"], 2500.0, places=6)
        self.assertAlmostEqual(right["bump_contact_time_s"], 0.010, places=9)
        self.assertAlmostEqual(left["endstop_time_s"], 0.260, places=9)
        self.assertEqual(right["endstop_time_s"], 0.0)
        self.assertAlmostEqual(left["current_mean_a"], 1995.5 / N, places=12)
        self.assertAlmostEqual(left["saturation_time_s"], 0.600, places=9)
        self.assertEqual(left["current_source"], "i_L_A")
        self.assertAlmostEqual(right["current_mean_a"], 0.3, places=12)
        self.assertEqual(right["saturation_time_s"], 0.0)

    def test_flatten(self):
        flat = metrics.flatten(self.m)
        self.assertEqual(flat["dampers.L.bump_impacts"], 3)
        self.assertIn("accel.a_R_mps2.vdv_mps175", flat)
        self.assertTrue(all(not isinstance(v, dict) for v in flat.values()))


class Variants(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.tmp.name, "v.csv")

    def tearDown(self):
        self.tmp.cleanup()

    def test_commanded_current_preferred(self):
        cmd = np.full(N, 500.0)
        cmd[:1000] = 2000.0
        write(self.path, synthetic({"i_cmd_R_mA": cmd}))
        r = metrics.run_metrics(self.path)["dampers"]["R"]
        self.assertEqual(r["current_source"], "i_cmd_R_mA")
        self.assertAlmostEqual(r["current_mean_a"], 0.575, places=12)
        self.assertAlmostEqual(r["saturation_time_s"], 1.0, places=9)
        self.assertAlmostEqual(r["coil_current_mean_a"], 0.3, places=12)
        self.assertEqual(r["coil_saturation_time_s"], 0.0)

    def test_commanded_only(self):
        write(self.path, synthetic({"i_cmd_L_mA": np.full(N, 1995.0)}, drop=("i_L_A",)))
        left = metrics.run_metrics(self.path)["dampers"]["L"]
        self.assertEqual(left["current_source"], "i_cmd_L_mA")
        self.assertAlmostEqual(left["saturation_time_s"], 20.0, places=9)
        self.assertNotIn("coil_current_mean_a", left)

    def test_bpost(self):
        t = np.arange(N) / FS
        extra = {"a_bpost_x_mps2": 0.2 * np.sin(2 * math.pi * 1 * t),
                 "a_bpost_y_mps2": 0.3 * np.sin(2 * math.pi * 2 * t),
                 "a_bpost_z_mps2": 0.4 * np.sin(2 * math.pi * 5 * t)}
        write(self.path, synthetic(extra))
        m = metrics.run_metrics(self.path)
        want = {"a_bpost_x_mps2": ("Wd", 0.2 * 1.011), "a_bpost_y_mps2": ("Wd", 0.3 * 0.890),
                "a_bpost_z_mps2": ("Wk", 0.4 * 1.039)}   # Table 3 at 1, 2 and 5 Hz
        for name, (weighting, aw_amp) in want.items():
            c = m["accel"][name]
            self.assertEqual(c["weighting"], weighting)
            self.assertLess(abs(c["wrms_mps2"] / (aw_amp / math.sqrt(2)) - 1), 0.01, name)
        av = math.sqrt(sum((a / math.sqrt(2)) ** 2 for _, a in want.values()))
        self.assertLess(abs(m["bpost_total"]["av_mps2"] / av - 1), 0.01)

    def test_short_trace_has_no_mtvv(self):
        c = synthetic()
        write(self.path, {k: v[:500] for k, v in c.items()})
        m = metrics.run_metrics(self.path)
        self.assertTrue(math.isnan(m["accel"]["a_L_mps2"]["mtvv_mps2"]))


class BadFiles(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.tmp.name, "bad.csv")

    def tearDown(self):
        self.tmp.cleanup()

    def small(self, rows=6):
        c = synthetic()
        return {k: v[:rows] for k, v in c.items()}

    def assertTraceError(self, text, fn=None, path=None):
        with self.assertRaises(TraceError) as cm:
            (fn or (lambda: metrics.run_metrics(self.path)))()
        msg = str(cm.exception)
        self.assertTrue(msg.startswith(path or self.path), msg)
        self.assertIn(text, msg)
        return msg

    def test_missing_column(self):
        write(self.path, {k: v[:50] for k, v in synthetic(drop=("f_bump_R_N",)).items()})
        msg = self.assertTraceError("missing column f_bump_R_N")
        self.assertEqual(msg, f"{self.path}: missing column f_bump_R_N")

    def test_missing_current(self):
        write(self.path, {k: v[:50] for k, v in synthetic(drop=("i_L_A",)).items()})
        self.assertTraceError("missing column i_L_A (or i_cmd_L_mA)")

    def test_missing_time(self):
        write(self.path, {k: v[:50] for k, v in synthetic(drop=("t_s",)).items()})
        self.assertTraceError("missing column t_s")

    def test_read_required(self):
        write(self.path, self.small())
        msg = self.assertTraceError("missing column a_bpost_x_mps2", lambda: tracefile.read_trace(
            self.path, required=("a_L_mps2", "a_bpost_x_mps2")))
        self.assertTrue(msg.startswith(f"{self.path}:1: "), msg)

    def edit_line(self, line, column, value):
        write(self.path, self.small())
        with open(self.path) as f:
            lines = f.read().splitlines()
        cells = lines[line - 1].split(",")
        cells[COLUMNS.index(column)] = value
        lines[line - 1] = ",".join(cells)
        write_text(self.path, "\n".join(lines) + "\n")

    def test_non_numeric(self):
        self.edit_line(5, "a_L_mps2", "abc")
        msg = self.assertTraceError("column a_L_mps2: not a number: 'abc'")
        self.assertTrue(msg.startswith(f"{self.path}:5: "), msg)

    def test_empty_cell(self):
        self.edit_line(3, "i_R_A", "")
        self.assertTraceError(":3: column i_R_A: not a number: ''")

    def test_not_finite(self):
        self.edit_line(4, "d_L_m", "nan")
        self.assertTraceError(":4: column d_L_m: not finite: 'nan'")

    def test_ragged(self):
        write(self.path, self.small())
        with open(self.path, "a") as f:
            f.write("0.006,1,2\n")
        self.assertTraceError(f":8: 3 fields, the header has {len(COLUMNS)}")

    def test_empty_and_header_only(self):
        write_text(self.path, "")
        self.assertTraceError("empty file")
        write_text(self.path, ",".join(COLUMNS) + "\n")
        self.assertTraceError("no data lines")

    def test_header_problems(self):
        write_text(self.path, "t_s,a_L_mps2,a_L_mps2\n0,0,0\n")
        self.assertTraceError(":1: header: column a_L_mps2 appears twice")
        write_text(self.path, "t_s,,x\n0,0,0\n")
        self.assertTraceError(":1: header: column 2 has no name")

    def test_time(self):
        self.edit_line(4, "t_s", "0.001")
        self.assertTraceError(":4: column t_s: time does not increase")
        self.edit_line(4, "t_s", "0.0025")
        self.assertTraceError("column t_s: non-uniform sampling")

    def test_not_utf8(self):
        with open(self.path, "wb") as f:
            f.write(b"t_s,a_L_mps2\n0,1\n0.001,caf\xe9\n")
        self.assertEqual(self.assertTraceError(":3: not UTF-8"),
                         f"{self.path}:3: not UTF-8 (byte 0xE9)")

    def test_unreadable(self):
        absent = os.path.join(self.tmp.name, "absent.csv")
        self.assertTraceError("cannot read", lambda: tracefile.read_trace(absent), absent)

    def test_comments_and_blank_lines_skipped(self):
        write(self.path, self.small())
        with open(self.path) as f:
            text = f.read()
        write_text(self.path, "# from the HIL\n\n" + text + "\n")
        tr = tracefile.read_trace(self.path)
        self.assertEqual(tr.n_samples, 6)
        self.assertAlmostEqual(tr.fs_hz, FS, places=6)


class Npy(unittest.TestCase):
    """A .npy trace (by extension) gives the same columns and metrics as the CSV."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.path = os.path.join(self.tmp.name, "trace.npy")

    def tearDown(self):
        self.tmp.cleanup()

    def assertTraceError(self, text):
        with self.assertRaises(TraceError) as cm:
            tracefile.read_trace(self.path)
        msg = str(cm.exception)
        self.assertTrue(msg.startswith(self.path + ": "), msg)
        self.assertIn(text, msg)
        return msg

    def test_same_metrics_as_csv(self):
        c = synthetic()
        write_npy(self.path, c)
        csv_path = os.path.join(self.tmp.name, "trace.csv")
        write(csv_path, c)
        tr = tracefile.read_trace(self.path)
        self.assertEqual(tr.names, tuple(COLUMNS))
        self.assertEqual(tr.n_samples, N)
        self.assertAlmostEqual(tr.fs_hz, FS, places=6)
        np.testing.assert_array_equal(tr["a_L_mps2"], c["a_L_mps2"])  # the doubles themselves
        m_npy = metrics.flatten(metrics.run_metrics(self.path))
        m_csv = metrics.flatten(metrics.run_metrics(csv_path))
        self.assertEqual(sorted(m_npy), sorted(m_csv))
        for k, v in m_csv.items():  # the CSV has 9 significant digits
            if k == "file":
                continue
            if isinstance(v, float):
                self.assertAlmostEqual(m_npy[k], v, delta=1e-6 * max(1.0, abs(v)), msg=k)
            else:
                self.assertEqual(m_npy[k], v, k)

    def test_integer_fields_read(self):
        c = {k: v[:10] for k, v in synthetic().items()}
        write_npy(self.path, c, dtype="<f4")
        self.assertEqual(tracefile.read_trace(self.path).n_samples, 10)

    def test_bad_files(self):
        c = {k: v[:10] for k, v in synthetic().items()}
        write_npy(self.path, {k: v for k, v in c.items() if k != "t_s"})
        self.assertTraceError("missing column t_s")
        np.save(self.path, np.zeros((10, 3)))
        self.assertTraceError("not a trace")
        bad = dict(c)
        bad["d_L_m"] = c["d_L_m"].copy()
        bad["d_L_m"][7] = np.inf
        write_npy(self.path, bad)
        msg = self.assertTraceError("row 7: column d_L_m: not finite")
        self.assertTrue(msg.endswith("row 7: column d_L_m: not finite: inf"), msg)
        bad = dict(c)
        bad["t_s"] = c["t_s"].copy()
        bad["t_s"][4] = bad["t_s"][3]
        write_npy(self.path, bad)
        self.assertTraceError("row 4: column t_s: time does not increase")
        write_npy(self.path, {k: v[:0] for k, v in c.items()})
        self.assertTraceError("no rows")
        write_text(self.path, "t_s\n0\n")
        self.assertTraceError("cannot read as .npy")


def full_device(test, folder):
    """A character device like /dev/full (c 1 7) made in folder, or the test skipped."""
    path = os.path.join(folder, "full")
    if not os.path.exists(path):
        try:
            os.mknod(path, 0o600 | stat.S_IFCHR, os.makedev(1, 7))
        except OSError as e:
            test.skipTest(f"mknod: {e.strerror}")
    return path


class Cli(unittest.TestCase):
    """tools/ride-metrics: the command-line contract (exit 0 / 2, FILE: what)."""

    SCRIPT = os.path.join(TOOLS, "ride-metrics")

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.good = os.path.join(cls.tmp.name, "good.csv")
        write(cls.good, synthetic())
        cls.bad = os.path.join(cls.tmp.name, "bad.csv")
        c = {k: v[:6] for k, v in synthetic().items()}
        write(cls.bad, c)
        with open(cls.bad) as f:
            lines = f.read().splitlines()
        cells = lines[4].split(",")
        cells[COLUMNS.index("f_bump_L_N")] = "x1"
        lines[4] = ",".join(cells)
        write_text(cls.bad, "\n".join(lines) + "\n")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def run_cli(self, *args):
        return subprocess.run([self.SCRIPT, *args], capture_output=True, text=True,
                              timeout=60)

    def test_json(self):
        p = self.run_cli(self.good, "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        m = json.loads(p.stdout)
        self.assertEqual(m["dampers"]["L"]["bump_impacts"], 3)
        self.assertAlmostEqual(m["dampers"]["L"]["saturation_time_s"], 0.6, places=9)

    def test_markdown_default(self):
        code, out, _ = self.main_in_process(self.good)
        self.assertEqual(code, 0)
        self.assertIn("| a_L_mps2 |", out)
        self.assertIn("| L | 3 | 1500 |", out)
        self.assertEqual(self.main_in_process(self.good, "--markdown")[1], out)

    def test_bad_input(self):
        p = self.run_cli(self.bad, "--json")
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stdout, "")
        self.assertEqual(p.stderr.strip(),
                         f"ride-metrics: {self.bad}:5: column f_bump_L_N: not a number: 'x1'")

    def test_stdout_not_written(self):
        # a full device (one made here: c 1 7), a closed stdout, a closed pipe: one line
        # 'stdout: what' and exit 1, no traceback; the same for --help
        full = full_device(self, self.tmp.name)
        cases = [("full", [self.good], "No space left on device (output lost)"),
                 ("full", ["--help"], "No space left on device (help lost)"),
                 ("closed", [self.good], "closed (output lost)"),
                 ("pipe", [self.good], "Broken pipe (output lost)")]
        for how, args, what in cases:
            with self.subTest(how=how, args=args):
                if how == "full":
                    with open(full, "w") as f:
                        p = subprocess.run([self.SCRIPT, *args], stdout=f, stderr=subprocess.PIPE,
                                           text=True, timeout=60)
                    err = p.stderr
                elif how == "closed":
                    p = subprocess.run(["sh", "-c", 'exec "$0" "$@" >&-', self.SCRIPT, *args],
                                       stderr=subprocess.PIPE, text=True, timeout=60)
                    err = p.stderr
                else:
                    r, w = os.pipe()
                    os.close(r)
                    p = subprocess.run([self.SCRIPT, *args], stdout=w, stderr=subprocess.PIPE,
                                       text=True, timeout=60)
                    os.close(w)
                    err = p.stderr
                self.assertEqual(p.returncode, 1, err)
                self.assertEqual(err, f"ride-metrics: stdout: {what}\n")

    def test_usage(self):
        self.assertEqual(self.main_in_process()[0], 2)
        self.assertEqual(self.main_in_process(self.good, "--json", "--markdown")[0], 2)
        code, out, _ = self.main_in_process("--help")
        self.assertEqual(code, 0)
        self.assertIn("TRACE.csv", out)

    @staticmethod
    def main_in_process(*args):
        import contextlib
        import io
        from ride import cli
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = cli.main(list(args))
            except SystemExit as e:
                code = e.code
        return code, out.getvalue(), err.getvalue()


if __name__ == "__main__":
    unittest.main()
