# SPDX-License-Identifier: Apache-2.0
"""tests/ride/test_metrics.py — tools/ride/metrics.py signal functions against closed forms.

Golden values and tolerances (no value here comes from the code under test):
- sine of amplitude A: rms = A/sqrt(2); crest factor = sqrt(2) (the sampled peak is A
  when fs/f is a multiple of 4, else within A cos(pi f/fs) of it); over T seconds of
  whole periods VDV = A (3T/8)^(1/4) since mean(sin^4) = 3/8, exact for the discrete sum
  too (sin^4 = 3/8 - cos(2x)/2 + cos(4x)/8 and the cosines sum to 0 over whole periods);
  MTVV (linear, 1 s) = A/sqrt(2) when 1 s holds whole periods, else the running mean
  square is within (A^2/2)/(2 pi f tau) of A^2/2; MTVV (exponential, tau) after settling
  = (A/sqrt 2) sqrt(1 + 1/sqrt(1 + (2 w tau)^2)) (first-order low-pass of
  A^2/2 (1 - cos 2wt)).
- Welch PSD: one-sided density, so its integral is the mean square: A^2/2 for a sine
  (Parseval per Hann segment; leakage into the window's far side lobes < 1e-4; the
  per-segment mean removal costs at most 2/(pi L)^2 for L periods per segment), and
  sigma^2 for white noise, whose one-sided level is 2 sigma^2/fs. The noise estimate
  has a relative standard deviation of about sqrt(2/N) (0.6 % for N = 60 000); the
  tolerance is 3 % (5 sigma), the random seed fixed.
"""

import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools"))
from ride import metrics  # noqa: E402

FS = 1000.0


def sine(amp, f_hz, duration_s, fs=FS, phase=0.0):
    t = np.arange(int(round(duration_s * fs))) / fs
    return amp * np.sin(2 * math.pi * f_hz * t + phase)


class Plain(unittest.TestCase):
    def test_rms_peaks(self):
        x = np.array([3.0, -4.0, 0.0, 1.0])
        self.assertAlmostEqual(metrics.rms(x), math.sqrt(26 / 4), places=14)
        self.assertEqual(metrics.peak_pos(x), 3.0)
        self.assertEqual(metrics.peak_neg(x), -4.0)
        self.assertAlmostEqual(metrics.crest_factor(x), 4 / math.sqrt(26 / 4), places=14)
        self.assertTrue(math.isnan(metrics.crest_factor(np.zeros(10))))
        with self.assertRaises(ValueError):
            metrics.rms([])

    def test_sine_rms_and_crest(self):
        x = sine(2.5, 5.0, 10.0)     # 200 samples per period: the peak is sampled
        self.assertAlmostEqual(metrics.rms(x), 2.5 / math.sqrt(2), places=12)
        self.assertAlmostEqual(metrics.crest_factor(x), math.sqrt(2), places=12)
        f = 3.3                       # peak not on a sample
        x = sine(1.0, f, 1 / f * 300)
        cf = metrics.crest_factor(x)
        self.assertLessEqual(cf, math.sqrt(2) * (1 + 1e-3))
        self.assertGreaterEqual(cf, math.sqrt(2) * math.cos(math.pi * f / FS) * (1 - 1e-3))


class Vdv(unittest.TestCase):
    def test_sine_whole_periods(self):
        for amp, f, dur in ((1.5, 4.0, 20.0), (0.3, 7.0, 8.0), (2.0, 0.5, 30.0)):
            got = metrics.vdv(sine(amp, f, dur), FS)
            self.assertAlmostEqual(got / (amp * (3 * dur / 8) ** 0.25), 1.0, places=10)

    def test_sine_partial_period(self):
        # |integral of the cosine terms| <= 9/(16 w): relative error of the 4th power
        # <= 3/(2 w T); of VDV a quarter of that.
        amp, f, dur = 1.0, 3.3, 20.0
        got = metrics.vdv(sine(amp, f, dur), FS)
        bound = 3 / (2 * 2 * math.pi * f * dur) / 4
        self.assertLess(abs(got / (amp * (3 * dur / 8) ** 0.25) - 1), bound)

    def test_units_scale(self):
        # VDV scales with the amplitude and with T^(1/4)
        x = sine(1.0, 5.0, 4.0)
        self.assertAlmostEqual(metrics.vdv(3 * x, FS), 3 * metrics.vdv(x, FS), places=12)
        self.assertAlmostEqual(metrics.vdv(np.tile(x, 16), FS), 2 * metrics.vdv(x, FS),
                               places=12)


class Mtvv(unittest.TestCase):
    def test_stationary_sine_is_rms(self):
        for amp, f in ((1.0, 5.0), (0.7, 4.0), (2.0, 12.0)):
            x = sine(amp, f, 12.0)
            self.assertAlmostEqual(metrics.mtvv(x, FS) / (amp / math.sqrt(2)), 1.0,
                                   places=10)

    def test_partial_period_bound(self):
        amp, f, tau = 1.0, 3.3, 1.0
        x = sine(amp, f, 12.0)
        r = amp / math.sqrt(2)
        got = metrics.mtvv(x, FS)
        self.assertGreaterEqual(got, r * (1 - 1e-12))
        self.assertLessEqual(got, r * math.sqrt(1 + 1 / (2 * math.pi * f * tau)))

    def test_running_rms_shape(self):
        x = sine(1.0, 5.0, 3.0)
        r = metrics.running_rms(x, FS)
        self.assertEqual(r.size, x.size - 1000 + 1)
        with self.assertRaises(ValueError):
            metrics.running_rms(x[:999], FS)
        with self.assertRaises(ValueError):
            metrics.running_rms(x, FS, method="median")

    def test_transient(self):
        # a 0.5 s burst of amplitude 4 in a 10 s record: the 1 s window holding the
        # whole burst has mean square (16/2 * 0.5)/1 = 4, MTVV = 2 (5 Hz: whole periods)
        x = np.zeros(10000)
        x[3000:3500] = sine(4.0, 5.0, 0.5)
        self.assertAlmostEqual(metrics.mtvv(x, FS), 2.0, places=10)
        self.assertAlmostEqual(metrics.rms(x), math.sqrt(8 * 0.5 / 10), places=10)

    def test_exponential(self):
        amp, f, tau = 1.0, 2.0, 1.0
        x = sine(amp, f, 40.0)
        w = 2 * math.pi * f
        want = amp / math.sqrt(2) * math.sqrt(1 + 1 / math.sqrt(1 + (2 * w * tau) ** 2))
        r = metrics.running_rms(x, FS, tau, method="exponential")
        got = float(np.max(r[20000:]))       # settled: 20 time constants
        self.assertLess(abs(got / want - 1), 1e-3)


class Welch(unittest.TestCase):
    def test_sine_integrates_to_half_a_squared(self):
        for amp, f in ((2.0, 7.0), (0.5, 3.3), (1.0, 0.9), (1.0, 123.4)):
            x = sine(amp, f, 60.0, phase=0.3)
            fr, p = metrics.welch_psd(x, FS)
            self.assertAlmostEqual(fr[1] - fr[0], FS / 4096, places=12)  # segment 4096
            got = metrics.psd_power(fr, p)
            # each segment's mean is removed: for L = f * 4.096 s periods per segment
            # that takes at most (A/(pi L))^2 / (A^2/2) = 2/(pi L)^2 of the power
            cycles = f * 4.096
            tol = max(1e-3, 2 / (math.pi * cycles) ** 2)
            self.assertLess(abs(got / (amp ** 2 / 2) - 1), tol, f"{f} Hz")
            df = fr[1] - fr[0]
            self.assertLessEqual(abs(metrics.psd_peak_hz(fr, p, 0.5, 200.0) - f), df / 2)
            # the band around the line holds it all (Hann main lobe: +-2 bins)
            band = metrics.psd_power(fr, p, f - 3 * df, f + 3 * df)
            self.assertLess(abs(band / (amp ** 2 / 2) - 1), tol)

    def test_white_noise_integrates_to_variance(self):
        rng = np.random.default_rng(20260513)
        sigma = 0.7
        x = rng.normal(0.0, sigma, 60000)
        fr, p = metrics.welch_psd(x, FS)
        self.assertLess(abs(metrics.psd_power(fr, p) / sigma ** 2 - 1), 0.03)
        # one-sided density level: 2 sigma^2 / fs, in (unit)^2/Hz
        inner = (fr > 1.0) & (fr < FS / 2 - 1.0)
        self.assertLess(abs(np.mean(p[inner]) / (2 * sigma ** 2 / FS) - 1), 0.03)

    def test_short_record_uses_one_segment(self):
        x = sine(1.0, 10.0, 2.0)
        fr, p = metrics.welch_psd(x, FS)
        self.assertAlmostEqual(fr[1] - fr[0], 0.5, places=12)
        self.assertLess(abs(metrics.psd_power(fr, p) / 0.5 - 1), 1e-3)


class Events(unittest.TestCase):
    def test_rising_edges(self):
        e = metrics.count_rising_edges
        self.assertEqual(e([]), 0)
        self.assertEqual(e([0, 0, 0]), 0)
        self.assertEqual(e([1, 1, 1]), 1)
        self.assertEqual(e([0, 1, 1, 0, 1, 0, 0, 1]), 3)
        self.assertEqual(e([1, 0, 1]), 2)

    def test_bump_stop(self):
        f = np.array([0, 0, -5.0, -300.0, 0, 0, 120.0, 0, 1e-3])
        b = metrics.bump_stop(f, 100.0)
        self.assertEqual(b["bump_impacts"], 3)
        self.assertEqual(b["bump_peak_force_n"], 300.0)
        self.assertAlmostEqual(b["bump_contact_time_s"], 0.04, places=12)
        self.assertEqual(metrics.bump_stop(f, 100.0, threshold_n=1.0)["bump_impacts"], 2)

    def test_endstop_and_current(self):
        d = np.array([0.0, 0.0149, 0.015, -0.015, -0.02, 0.03, 0.0])
        self.assertAlmostEqual(metrics.endstop_time_s(d, 10.0), 0.4, places=12)
        i = np.array([0.0, 1.99, 1.995, 2.0, 1.0])
        c = metrics.current_stats(i, 10.0)
        self.assertAlmostEqual(c["current_mean_a"], 6.985 / 5, places=12)
        self.assertAlmostEqual(c["saturation_time_s"], 0.2, places=12)

    def test_comfort_scale(self):
        self.assertEqual(metrics.comfort_reaction(0.2), "not uncomfortable")
        self.assertEqual(metrics.comfort_reaction(0.4), "a little uncomfortable")
        self.assertEqual(metrics.comfort_reaction(3.0), "extremely uncomfortable")
        self.assertEqual(metrics.comfort_reaction(math.nan), "n/a")


if __name__ == "__main__":
    unittest.main()
