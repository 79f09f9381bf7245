# SPDX-License-Identifier: Apache-2.0
"""tests/plant/test_road_coherence.py — left/right coherence of the ISO 8608 road tracks.

plant/src/road.cpp generates the right track per spectral line as rho(n) (left line) +
sqrt(1 - rho^2) (an independent line), rho = x K1(x), x = 2 pi n B (the isotropic surface,
plant/MODEL.md "Road"). Here: the closed form against the integral of the isotropic 2-D
spectrum (scipy quad), then profiles of 10.7 km (`cabsusp-plant road` on a 600 s, 40 mph
scenario) per seed: the Welch-averaged magnitude-squared coherence against rho^2 from
scipy.special.k1, both tracks' PSD against Gd(n), `independent` at ~0 and `identical` at 1.

Tolerances (Bendat & Piersol, Random Data, 4th ed., sec. 9.2.3): with n_d independent
averages the coherence estimate has bias (1 - g^2)^2 / n_d and standard deviation
sqrt(2) g (1 - g^2) / sqrt(n_d); for g = 0 it is Beta(1, n_d - 1), P(> x) = (1 - x)^(n_d - 1).
n_d is taken as the number of disjoint Hann segments (Welch's 50 % overlap is worth ~1.9 of
them, so this overstates bias and spread). A bin passes within bias + 4 sd + 6 / n_d; the
bins where rho^2 >= 0.05 must also agree on average (their mean deviation in sd).
Needs CABSUSP_PLANT (the ctest registration sets it).
"""

import os
import subprocess
import tempfile
import unittest

import numpy as np
from scipy import integrate, signal, special

PLANT = os.environ.get("CABSUSP_PLANT")
FS = 40.0            # nodes per metre (25 mm grid)
NPERSEG = 8192       # 204.8 m segments: bins of 0.0049 cycles/m
B_M = 1.9            # track width of the shipped road scenarios
GD_N0_C = 256e-6     # ISO 8608 class C, m^3 at n0 = 0.1 cycles/m


def rho(n, b=B_M):
    x = 2.0 * np.pi * np.asarray(n, dtype=float) * b
    return np.where(x > 0.0, x * special.k1(np.where(x > 0.0, x, 1.0)), 1.0)  # x K1(x) -> 1


def scenario(tracks, seed):
    width = "track_width_m = 1.9\n" if tracks == "isotropic" else ""
    return (f'name = "coherence"\nduration_s = 600.0\n[input]\nkind = "road"\n'
            f'tractor = "tractor-class8"\nspeed_mph = 40.0\n[[road.iso8608]]\nclass = "C"\n'
            f'seed = {seed}\ntracks = "{tracks}"\n{width}'
            f"n_min_cycles_per_m = 0.02\nn_max_cycles_per_m = 3.0\n")


def spectra(pairs):
    """Welch auto and cross spectra averaged over (z_L, z_R) pairs, and the disjoint count."""
    pxx = pyy = pxy = 0.0
    n_d = 0
    kw = dict(fs=FS, window="hann", nperseg=NPERSEG, noverlap=NPERSEG // 2)
    for zl, zr in pairs:
        f, a = signal.welch(zl, **kw)
        _, b = signal.welch(zr, **kw)
        _, c = signal.csd(zl, zr, **kw)
        pxx, pyy, pxy = pxx + a, pyy + b, pxy + c
        n_d += zl.size // NPERSEG
    k = len(pairs)
    return f, pxx / k, pyy / k, pxy / k, n_d


@unittest.skipUnless(PLANT and os.access(PLANT, os.X_OK), "CABSUSP_PLANT not set")
class TrackCoherence(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def tracks(self, tracks, seed):
        """z_L, z_R on the nodes past the 10 m taper, as cabsusp-plant road writes them."""
        toml = os.path.join(self.tmp.name, f"{tracks}-{seed}.toml")
        csv = os.path.join(self.tmp.name, f"{tracks}-{seed}.csv")
        with open(toml, "w") as f:
            f.write(scenario(tracks, seed))
        p = subprocess.run([PLANT, "road", "--scenario", toml, "--out", csv],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        d = np.loadtxt(csv, delimiter=",", skiprows=1)
        os.remove(csv)
        keep = (d[:, 0] >= 20.0) & (d[:, 0] <= d[-1, 0] - 2.0)
        self.assertGreater(keep.sum() / FS, 10000.0)  # > 10 km of road
        return d[keep, 1], d[keep, 2]

    def spectra(self, tracks, seeds):
        return spectra([self.tracks(tracks, seed) for seed in seeds])

    def test_closed_form_is_the_isotropic_integral(self):
        # G2(k) ~ k^-3 for w = 2: rho = int cos(2 pi m B) (n^2 + m^2)^-3/2 dm / (2 / n^2).
        for b in (0.5, 1.9, 4.0):
            for n in (0.005, 0.02, 0.05, 0.1, 0.3):
                cross, _ = integrate.quad(lambda m: (n * n + m * m) ** -1.5, 0.0, np.inf,
                                          weight="cos", wvar=2.0 * np.pi * b)
                self.assertAlmostEqual(2.0 * cross / (2.0 / n ** 2), float(rho(n, b)), places=9)

    def test_isotropic_coherence_is_rho_squared(self):
        f, pxx, pyy, pxy, n_d = self.spectra("isotropic", (11, 12, 13))
        g2 = np.abs(pxy) ** 2 / (pxx * pyy)
        sel = (f >= 0.04) & (f <= 0.6)
        want = rho(f[sel]) ** 2
        g = np.sqrt(want)
        tol = (1 - want) ** 2 / n_d + 4.0 * np.sqrt(2.0) * g * (1 - want) / np.sqrt(n_d) + 6.0 / n_d
        dev = g2[sel] - want
        worst = np.argmax(np.abs(dev) / tol)
        print(f"\nisotropic, n_d = {n_d}: {sel.sum()} bins 0.04..0.6 cycles/m, worst |dev|/tol "
              f"{abs(dev[worst]) / tol[worst]:.2f} at {f[sel][worst]:.4f} cycles/m "
              f"(coherence {g2[sel][worst]:.3f}, rho^2 {want[worst]:.3f})")
        for n in (0.05, 0.084, 0.15, 0.3):
            i = np.argmin(np.abs(f - n))
            print(f"  n {f[i]:.4f}: coherence {g2[i]:.3f}, rho^2 {rho(f[i]) ** 2:.3f}")
        self.assertTrue(np.all(np.abs(dev) <= tol))
        # Together: where rho^2 >= 0.05 the deviations less the bias, in units of their sd,
        # average to 0 within 4 / sqrt(bins / 2) (neighbouring Hann bins are correlated).
        # A track width 20 % off moves this mean by ~2; no single bin shows that.
        use = want >= 0.05
        z = (dev[use] - (1 - want[use]) ** 2 / n_d) / (np.sqrt(2.0) * g[use] * (1 - want[use]) / np.sqrt(n_d))
        print(f"  {use.sum()} bins with rho^2 >= 0.05: mean deviation {z.mean():+.2f} sd "
              f"(bound {4.0 / np.sqrt(use.sum() / 2):.2f})")
        self.assertLess(abs(z.mean()), 4.0 / np.sqrt(use.sum() / 2))
        # Real and in phase where coherent: the co-spectrum carries it, the quad-spectrum not.
        strong = sel & (rho(f) ** 2 > 0.2)
        self.assertTrue(np.all(pxy.real[strong] > 0.0))
        self.assertLess(np.max(np.abs(pxy.imag[strong]) / np.abs(pxy[strong])), 0.5)
        # Both tracks carry Gd(n) = Gd(n0) (n / n0)^-2, per octave band within 4 sd + 2 %
        # (the relative sd of a Welch PSD is 1 / sqrt(n_d) per bin; 2 %: Hann leakage on the
        # n^-2 slope).
        lo = 0.04
        while lo * 2 <= 2.56 + 1e-9:
            band = (f >= lo) & (f < 2 * lo)
            m = band.sum()
            for name, p in (("L", pxx), ("R", pyy)):
                ratio = np.mean(p[band] / (GD_N0_C * (f[band] / 0.1) ** -2.0))
                print(f"  {name} octave [{lo:.2f}, {2 * lo:.2f}): PSD / Gd {ratio:.4f}")
                self.assertLess(abs(ratio - 1.0), 0.02 + 4.0 / np.sqrt(n_d * m),
                                f"{name} octave from {lo}: PSD / Gd = {ratio:.4f}")
            lo *= 2

    def test_independent_tracks_are_incoherent(self):
        f, pxx, pyy, pxy, n_d = self.spectra("independent", (21, 22))
        g2 = np.abs(pxy) ** 2 / (pxx * pyy)
        sel = (f >= 0.025) & (f <= 2.9)
        print(f"\nindependent, n_d = {n_d}: mean coherence {g2[sel].mean():.4f}, "
              f"largest {g2[sel].max():.4f} over {sel.sum()} bins")
        # Beta(1, n_d - 1): 12 / n_d is exceeded with probability e^-12 per bin.
        self.assertTrue(np.all(g2[sel] < 12.0 / n_d))
        self.assertLess(g2[sel].mean(), 2.0 / n_d)

    def test_identical_tracks_are_coherent(self):
        zl, zr = self.tracks("identical", 31)
        self.assertTrue(np.array_equal(zl, zr))
        f, pxx, pyy, pxy, _ = spectra([(zl, zr)])
        sel = (f >= 0.025) & (f <= 2.9)
        g2 = np.abs(pxy) ** 2 / (pxx * pyy)
        self.assertLess(np.max(np.abs(g2[sel] - 1.0)), 1e-9)


if __name__ == "__main__":
    unittest.main()
