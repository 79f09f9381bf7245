# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_iso2631.py — tools/ride/iso2631.py against ISO 2631-1:1997.

Golden values: Table 3 of ISO 2631-1:1997 (weighting factors x 1000 at the nominal
one-third-octave band centres 0.1-400 Hz) and the parameters of Annex A, Table A.2.
The Table 3 column below was cross-checked against two independent transcriptions of
the standard; at the nominal frequencies the Annex A formulas reproduce it within
0.33 % (rounding to three significant figures) except one entry, Wd at 10 Hz, printed
as 212: the Annex A definition gives 201.7 there, and its neighbours (253 at 8 Hz,
161 at 12.5 Hz) follow the 1/f slope of the a-v transition above f4 = 2 Hz
(2/10 = 0.200), so 212 is a misprint; the test uses 202 and says so.
"""

import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools"))
from ride import iso2631  # noqa: E402

# ISO 2631-1:1997 Table 3: nominal band centre (Hz), Wk x 1000, Wd x 1000.
TABLE3 = [
    (0.1, 31.2, 62.4), (0.125, 48.6, 97.3), (0.16, 79.0, 158), (0.2, 121, 243),
    (0.25, 182, 365), (0.315, 263, 530), (0.4, 352, 713), (0.5, 418, 853),
    (0.63, 459, 944), (0.8, 477, 992), (1.0, 482, 1011), (1.25, 484, 1008),
    (1.6, 494, 968), (2.0, 531, 890), (2.5, 631, 776), (3.15, 804, 642),
    (4.0, 967, 512), (5.0, 1039, 409), (6.3, 1054, 323), (8.0, 1036, 253),
    (10.0, 988, 202),  # Wd printed as 212 in Table 3: misprint, see the docstring
    (12.5, 902, 161), (16.0, 768, 125), (20.0, 636, 100), (25.0, 513, 80.0),
    (31.5, 405, 63.2), (40.0, 314, 49.4), (50.0, 246, 38.8), (63.0, 186, 29.5),
    (80.0, 132, 21.1), (100.0, 88.7, 14.1), (125.0, 54.0, 8.63), (160.0, 28.5, 4.55),
    (200.0, 15.2, 2.43), (250.0, 7.90, 1.26), (315.0, 3.98, 0.64), (400.0, 1.95, 0.31),
]
F_HZ = np.array([r[0] for r in TABLE3])
TABLE = {"Wk": np.array([r[1] for r in TABLE3]) / 1000.0,
         "Wd": np.array([r[2] for r in TABLE3]) / 1000.0}

TOL = 0.01          # the 1 %
FS_HZ = 1000.0      # our traces


def rel_err(got, want):
    return np.abs(np.asarray(got) / np.asarray(want) - 1.0)


class Parameters(unittest.TestCase):
    """Annex A, Table A.2 values, typed from the standard."""

    def test_wk(self):
        w = iso2631.WK
        self.assertEqual((w.f1_hz, w.f2_hz, w.f3_hz, w.f4_hz, w.q4, w.f5_hz, w.q5,
                          w.f6_hz, w.q6, w.k),
                         (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0))
        self.assertAlmostEqual(w.q1, 1 / math.sqrt(2), places=15)
        self.assertAlmostEqual(w.q2, 1 / math.sqrt(2), places=15)

    def test_wd(self):
        w = iso2631.WD
        self.assertEqual((w.f1_hz, w.f2_hz, w.f3_hz, w.f4_hz, w.q4, w.f5_hz, w.f6_hz,
                          w.k), (0.4, 100.0, 2.0, 2.0, 0.63, None, None, 1.0))

    def test_lookup(self):
        self.assertIs(iso2631.get("Wk"), iso2631.WK)
        self.assertIs(iso2631.get(iso2631.WD), iso2631.WD)
        with self.assertRaises(ValueError):
            iso2631.get("Wz")


class AnalogAgainstTable3(unittest.TestCase):
    def check(self, name):
        err = rel_err(iso2631.magnitude(name, F_HZ), TABLE[name])
        worst = int(np.argmax(err))
        print(f"\n{name} analog vs Table 3, 0.1-400 Hz: max error {100 * err[worst]:.3f} % "
              f"at {F_HZ[worst]:g} Hz", file=sys.stderr)
        for f, e in zip(F_HZ, err):
            self.assertLess(e, TOL, f"{name} at {f:g} Hz: {100 * e:.2f} %")

    def test_wk(self):
        self.check("Wk")

    def test_wd(self):
        self.check("Wd")

    def test_analog_tf_is_the_product(self):
        for name in ("Wk", "Wd"):
            b, a = iso2631.analog_tf(name)
            s = 2j * math.pi * F_HZ
            np.testing.assert_allclose(np.abs(np.polyval(b, s) / np.polyval(a, s)),
                                       iso2631.magnitude(name, F_HZ), rtol=1e-9)


class DigitalAgainstTable3(unittest.TestCase):
    """The digital filters at our 1 kHz, against the standard's table.

    matched: within 1 % of Table 3 over 0.1-200 Hz (the band claimed in iso2631.py);
    bilinear: within 1 % over 0.1-63 Hz only (1.4 % at 80 Hz).
    """

    def check(self, name, method, f_max_hz, fs_hz=FS_HZ):
        sel = F_HZ <= f_max_hz
        got = iso2631.digital_magnitude(name, fs_hz, F_HZ[sel], method)
        err = rel_err(got, TABLE[name][sel])
        worst = int(np.argmax(err))
        print(f"\n{name} {method} at {fs_hz:g} Hz vs Table 3, 0.1-{f_max_hz:g} Hz: max "
              f"error {100 * err[worst]:.3f} % at {F_HZ[sel][worst]:g} Hz", file=sys.stderr)
        for f, e in zip(F_HZ[sel], err):
            self.assertLess(e, TOL, f"{name} {method} fs {fs_hz:g} at {f:g} Hz: "
                                    f"{100 * e:.2f} %")

    def test_matched_wk(self):
        self.check("Wk", "matched", 200.0)

    def test_matched_wd(self):
        self.check("Wd", "matched", 200.0)

    def test_bilinear_wk(self):
        self.check("Wk", "bilinear", 63.0)

    def test_bilinear_wd(self):
        self.check("Wd", "bilinear", 63.0)

    def test_matched_other_rates(self):
        # fs/5: 100 Hz at 500 Hz, 400 Hz at 2 kHz
        for fs in (500.0, 2000.0):
            for name in ("Wk", "Wd"):
                self.check(name, "matched", fs / 5.0, fs)


class DigitalAgainstAnalog(unittest.TestCase):
    """Dense grid, digital (matched, 1 kHz) against the analog definition: the numbers
    quoted in iso2631.py's docstring."""

    F = np.logspace(-1, math.log10(200.0), 600)

    def test_magnitude_and_phase(self):
        for name in ("Wk", "Wd"):
            ha = iso2631.analog_response(name, self.F)
            hd = iso2631.digital_response(name, FS_HZ, self.F, "matched")
            mag = rel_err(np.abs(hd), np.abs(ha))
            phase = np.abs(np.degrees(np.angle(hd / ha)))
            lo = self.F <= 80.0
            print(f"\n{name} matched vs analog at 1 kHz: |H| within {100 * mag[lo].max():.3f} "
                  f"% to 80 Hz, {100 * mag.max():.3f} % to 200 Hz; phase within "
                  f"{phase[lo].max():.2f} deg to 80 Hz", file=sys.stderr)
            self.assertLess(mag[lo].max(), 0.0005)
            self.assertLess(mag.max(), 0.008)
            self.assertLess(phase[lo].max(), 2.0)
            self.assertLess(phase.max(), 7.0)

    def test_stable_and_no_dc(self):
        for name in ("Wk", "Wd"):
            for method in iso2631.METHODS:
                sos = iso2631.digital_sos(name, FS_HZ, method)
                for row in sos:
                    self.assertTrue(np.all(np.abs(np.roots(row[3:])) < 1.0) or
                                    np.allclose(row[4:], 0.0))
                # the band-limiting high-pass: the weighted signal of a constant is 0
                x = np.full(5000, 3.0)
                self.assertLess(np.max(np.abs(iso2631.weight(x, FS_HZ, name, method))),
                                1e-9)

    def test_bad_rate(self):
        with self.assertRaises(ValueError):
            iso2631.digital_sos("Wk", 200.0)
        with self.assertRaises(ValueError):
            iso2631.digital_sos("Wk", 1000.0, method="fir")


class WeightedSine(unittest.TestCase):
    """a_w of a pure sine = its rms times |W(f)| (§6.1 with the weighting linear)."""

    def test_weighted_rms_of_sines(self):
        from ride import metrics
        amp = 1.3
        t = np.arange(0, 40.0, 1.0 / FS_HZ)
        worst = 0.0
        for name, freqs in (("Wk", (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0)),
                            ("Wd", (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0))):
            for f in freqs:
                x = amp * np.sin(2 * math.pi * f * t)
                got = metrics.weighted_rms(x, FS_HZ, name, settle_s=10.0)
                want_analog = amp / math.sqrt(2) * float(iso2631.magnitude(name, f))
                # against the definition: the filter error (< 0.05 % below 80 Hz)
                self.assertLess(abs(got / want_analog - 1), 0.001, f"{name} {f} Hz")
                # against the standard's table: 1 %
                want_table = amp / math.sqrt(2) * TABLE[name][list(F_HZ).index(f)]
                e = abs(got / want_table - 1)
                worst = max(worst, e)
                self.assertLess(e, TOL, f"{name} {f} Hz vs Table 3")
        print(f"\nweighted rms of sines vs Table 3: max error {100 * worst:.3f} %",
              file=sys.stderr)


if __name__ == "__main__":
    unittest.main()
