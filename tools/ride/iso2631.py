# SPDX-License-Identifier: Apache-2.0
"""ISO 2631-1:1997 frequency weightings Wk (vertical) and Wd (horizontal).

Built from the standard's definition (ISO 2631-1:1997 Annex A, Table A.2; the same
parameters are in ISO 8041), not from a fitted polynomial. With s = j*2*pi*f and
w_i = 2*pi*f_i, the weighting is the product of four second-order factors:

    band-limiting high-pass  Hh(s) = s^2 / (s^2 + w1 s/Q1 + w1^2)
    band-limiting low-pass   Hl(s) = w2^2 / (s^2 + w2 s/Q2 + w2^2)
    a-v transition           Ht(s) = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
    upward step              Hs(s) = (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2)

    W(s) = K * Hh * Hl * Ht * Hs

Hs is written as the ratio of monic polynomials: gain 1 at high frequency and
(f5/f6)^2 (0.500 for Wk) at low frequency, which is what the standard's Table 3 lists
(Wk at 1 Hz = 0.482). Wd has no upward step (f5 = f6 = infinity, Hs = 1).

    weighting  f1    Q1     f2   Q2     f3    f4    Q4    f5    Q5    f6    Q6    K
    Wk         0.4   1/√2   100  1/√2   12.5  12.5  0.63  2.37  0.91  3.35  0.91  1
    Wd         0.4   1/√2   100  1/√2   2.0   2.0   0.63  ∞     -     ∞     -     1

Digital filters (`digital_sos`, scipy.signal sos layout, run by `weight` with sosfilt).
Two methods, both per analog factor:

  "matched" (default)  poles by the matched z-transform z = exp(s/fs); each numerator
      chosen so the biquad's magnitude matches the analog factor's: at DC, the factor's
      own frequency and fs/2 (M. Vicanek, "Matched second order digital filters", 2016),
      for the a-v transition by least squares on the relative error over 0.01 Hz-fs/5,
      and for the high-pass with the double zero kept exactly at z = 1; plus one sample
      of delay (the minimum-phase biquads lead the analog phase by about one sample).
      At fs = 1000 Hz against the analog weighting (tests/ride/test_iso2631.py):
      magnitude within 0.03 % from 0.1 to 80 Hz, 0.06 % to 100 Hz, 0.7 % to 200 Hz,
      about +26 % just below fs/2 (where the analog Wk is 0.0010); phase within 2
      degrees to 80 Hz, 6 degrees to 200 Hz.
  "bilinear"  bilinear transform of each factor prewarped at its characteristic
      frequency (w1, w2, w4, sqrt(w5 w6)). At fs = 1000 Hz: magnitude within 0.8 % to
      63 Hz, 1.4 % at 80 Hz, -3.3 % at 100 Hz, -30 % at 200 Hz and 0 at fs/2 (the
      bilinear map sends s = infinity to z = -1); phase within 1.2 degrees to 100 Hz.

Sample rates must be above 2 * f2 = 200 Hz (the 100 Hz band limit must exist below
fs/2); the accuracy above holds for fs >= 1000 Hz ("matched" at 500 Hz: 0.3 % to
100 Hz). Our traces are 1 kHz.

All functions are pure; nothing here keeps state between calls.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

_TWO_PI = 2.0 * math.pi
_BUTTERWORTH_Q = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class Weighting:
    """Parameters of one ISO 2631-1 frequency weighting (Annex A, Table A.2).

    Frequencies in Hz; f5_hz/f6_hz None means no upward step (infinite in the table).
    """

    name: str
    f1_hz: float
    q1: float
    f2_hz: float
    q2: float
    f3_hz: float
    f4_hz: float
    q4: float
    f5_hz: float | None
    q5: float | None
    f6_hz: float | None
    q6: float | None
    k: float = 1.0


WK = Weighting("Wk", 0.4, _BUTTERWORTH_Q, 100.0, _BUTTERWORTH_Q,
               12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91)
WD = Weighting("Wd", 0.4, _BUTTERWORTH_Q, 100.0, _BUTTERWORTH_Q,
               2.0, 2.0, 0.63, None, None, None, None)

WEIGHTINGS = {"Wk": WK, "Wd": WD}


def get(weighting):
    """Weighting by object or by name ("Wk", "Wd"); ValueError for an unknown name."""
    if isinstance(weighting, Weighting):
        return weighting
    try:
        return WEIGHTINGS[weighting]
    except KeyError:
        raise ValueError(f"unknown weighting {weighting!r} (known: "
                         f"{', '.join(sorted(WEIGHTINGS))})") from None


def analog_sections(weighting):
    """The weighting's analog factors as [(b, a, w_prewarp_radps), ...].

    b and a are polynomial coefficients in s, highest power first, each of degree <= 2;
    w_prewarp_radps is the frequency at which `digital_sos` prewarps that factor.
    The gain K is folded into the first factor.
    """
    w = get(weighting)
    w1 = _TWO_PI * w.f1_hz
    w2 = _TWO_PI * w.f2_hz
    w3 = _TWO_PI * w.f3_hz
    w4 = _TWO_PI * w.f4_hz
    sections = [
        ([w.k, 0.0, 0.0], [1.0, w1 / w.q1, w1 * w1], w1),          # high-pass
        ([0.0, 0.0, w2 * w2], [1.0, w2 / w.q2, w2 * w2], w2),      # low-pass
        # a-v transition, multiplied through by w4^2 to make the denominator monic
        ([0.0, w4 * w4 / w3, w4 * w4], [1.0, w4 / w.q4, w4 * w4], w4),
    ]
    if w.f5_hz is not None:
        w5 = _TWO_PI * w.f5_hz
        w6 = _TWO_PI * w.f6_hz
        sections.append(([1.0, w5 / w.q5, w5 * w5], [1.0, w6 / w.q6, w6 * w6],
                         math.sqrt(w5 * w6)))
    return sections


def analog_tf(weighting):
    """The whole weighting as one transfer function (b, a) in s, highest power first."""
    b = np.array([1.0])
    a = np.array([1.0])
    for bs, as_, _ in analog_sections(weighting):
        b = np.polymul(b, bs)
        a = np.polymul(a, as_)
    return np.trim_zeros(b, "f"), a


def magnitude(weighting, f_hz):
    """|W(j 2 pi f)| of the analog weighting at frequencies f_hz (scalar or array)."""
    return np.abs(analog_response(weighting, f_hz))


def _check_fs(w, fs_hz):
    if not (math.isfinite(fs_hz) and fs_hz > 2.0 * w.f2_hz):
        raise ValueError(f"{w.name}: sample rate {fs_hz} Hz must be above "
                         f"{2.0 * w.f2_hz:g} Hz (twice the {w.f2_hz:g} Hz band limit)")


METHODS = ("matched", "bilinear")

# The a-v transition's numerator is fitted on a log grid from _FIT_LO_HZ to
# _FIT_HI_FRACTION * fs (200 Hz at 1 kHz).
_FIT_LO_HZ = 0.01
_FIT_HI_FRACTION = 0.2
_FIT_POINTS = 400


def _phi(omega):
    """Basis of |B(e^jw)|^2 for a real 2nd-order polynomial B(z) = b0 + b1/z + b2/z^2:

    |B|^2 = (b0+b1+b2)^2 phi0 + (b0-b1+b2)^2 phi1 - 4 b0 b2 phi2, with
    phi1 = sin^2(w/2), phi0 = 1 - phi1, phi2 = 4 phi0 phi1.
    """
    phi1 = np.sin(np.asarray(omega, dtype=float) / 2.0) ** 2
    phi0 = 1.0 - phi1
    return np.stack([phi0, phi1, 4.0 * phi0 * phi1], axis=-1)


def _poly_z_mag2(c, omega):
    """|c0 + c1 e^-jw + c2 e^-2jw|^2."""
    e = np.exp(-1j * np.asarray(omega, dtype=float))
    return np.abs(c[0] + c[1] * e + c[2] * e * e) ** 2


def _numerator_from_mag2(big_b, name):
    """Minimum-phase b0, b1, b2 whose |B|^2 has the coefficients big_b in the _phi basis."""
    r0 = math.sqrt(max(big_b[0], 0.0))    # |b0 + b1 + b2|, the gain at DC
    r1 = math.sqrt(max(big_b[1], 0.0))    # |b0 - b1 + b2|, the gain at fs/2
    half = 0.5 * (r0 + r1)                # b0 + b2
    b1 = 0.5 * (r0 - r1)
    disc = half * half + big_b[2]         # (b0 - b2)^2
    if disc < 0.0:
        if disc < -1e-9 * half * half:
            raise RuntimeError(f"{name}: no real numerator for the matched section")
        disc = 0.0
    b0 = 0.5 * (half + math.sqrt(disc))   # the larger root: zeros inside |z| <= 1
    return np.array([b0, b1, half - b0])


def _analog_mag2(bs, as_, f_hz):
    s = 1j * _TWO_PI * np.asarray(f_hz, dtype=float)
    return np.abs(np.polyval(bs, s) / np.polyval(as_, s)) ** 2


def _matched_section(bs, as_, w0, fs_hz, fit, name):
    """One analog factor as a digital biquad with the analog magnitude.

    Poles by the matched z-transform, z = exp(s/fs) (exact pole positions); the
    numerator's |B|^2 is linear in three coefficients (_phi), found either by matching
    the analog |H|^2 at DC, at w0 and at fs/2 (M. Vicanek, "Matched second order
    digital filters", 2016) or, with fit=True, by least squares on the relative error
    over a log grid (used for the a-v transition, whose 1/f slope the three-point
    match follows only to ~1 % at 80 Hz).
    """
    a = np.real(np.poly(np.exp(np.roots(as_) / fs_hz)))
    if fit:
        f = np.logspace(math.log10(_FIT_LO_HZ), math.log10(_FIT_HI_FRACTION * fs_hz),
                        _FIT_POINTS)
    else:
        f = np.array([0.0, w0 / _TWO_PI, fs_hz / 2.0])
    omega = _TWO_PI * f / fs_hz
    target = _analog_mag2(bs, as_, f) * _poly_z_mag2(a, omega)
    m = _phi(omega)
    if fit:
        big_b, *_ = np.linalg.lstsq(m / target[:, None], np.ones_like(target), rcond=None)
    else:
        big_b = np.linalg.solve(m, target)
    b = _numerator_from_mag2(big_b, name)
    return np.concatenate([b, a])


def _highpass_section(bs, as_, w0, fs_hz):
    """The band-limiting high-pass: matched poles, the double zero exactly at z = 1
    (so the weighted signal has no DC), gain matching the analog at w0."""
    a = np.real(np.poly(np.exp(np.roots(as_) / fs_hz)))
    omega0 = w0 / fs_hz
    unit = np.array([1.0, -2.0, 1.0])
    g = math.sqrt(_analog_mag2(bs, as_, w0 / _TWO_PI)
                  * _poly_z_mag2(a, omega0) / _poly_z_mag2(unit, omega0))
    return np.concatenate([g * unit, a])


def _bilinear_section(bs, as_, w0, fs_hz):
    # s = c (z - 1)/(z + 1) with c = w0 / tan(w0 / (2 fs)): exact at w0.
    c = w0 / math.tan(w0 / (2.0 * fs_hz))
    bz, az = signal.bilinear(bs, as_, fs=c / 2.0)
    bz = np.concatenate([np.zeros(3 - len(bz)), bz])
    az = np.concatenate([np.zeros(3 - len(az)), az])
    return np.concatenate([bz / az[0], az / az[0]])


def digital_sos(weighting, fs_hz, method="matched"):
    """Second-order sections (n x 6, scipy.signal sos layout) of the weighting at fs_hz.

    method "matched" (default): magnitude-matched biquads, within 0.03 % of the analog
    weighting up to 80 Hz at 1 kHz; "bilinear": per-factor prewarped bilinear
    transform, within 1 % only up to 63 Hz at 1 kHz (module docstring).
    ValueError if fs_hz <= 2*f2 or the method is unknown.
    """
    w = get(weighting)
    _check_fs(w, fs_hz)
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r} (known: {', '.join(METHODS)})")
    rows = []
    for i, (bs, as_, w0) in enumerate(analog_sections(w)):
        if method == "bilinear":
            rows.append(_bilinear_section(bs, as_, w0, fs_hz))
        elif i == 0:
            rows.append(_highpass_section(bs, as_, w0, fs_hz))
        else:
            rows.append(_matched_section(bs, as_, w0, fs_hz, fit=(i == 2),
                                         name=f"{w.name} section {i}"))
    if method == "matched":
        # Minimum-phase sections with the analog magnitude up to fs/2 lead the analog
        # phase by about one sample (the analog keeps lagging beyond fs/2); one sample
        # of delay brings the phase within 2 degrees of the analog up to 80 Hz at 1 kHz.
        rows.append(np.array([0.0, 1.0, 0.0, 1.0, 0.0, 0.0]))
    return np.array(rows)


def digital_response(weighting, fs_hz, f_hz, method="matched"):
    """Complex response of the digital weighting at frequencies f_hz (array)."""
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    _, h = signal.sosfreqz(digital_sos(weighting, fs_hz, method), worN=f, fs=fs_hz)
    return h


def analog_response(weighting, f_hz):
    """Complex response W(j 2 pi f) of the analog weighting at frequencies f_hz."""
    s = 1j * _TWO_PI * np.asarray(f_hz, dtype=float)
    h = np.ones_like(s)
    for bs, as_, _ in analog_sections(weighting):
        h = h * np.polyval(bs, s) / np.polyval(as_, s)
    return h


def digital_magnitude(weighting, fs_hz, f_hz, method="matched"):
    """|W(e^{j 2 pi f / fs})| of the digital weighting at frequencies f_hz."""
    h = digital_response(weighting, fs_hz, f_hz, method)
    mag = np.abs(h)
    return mag if np.ndim(f_hz) else float(mag[0])


def weight(x, fs_hz, weighting, method="matched"):
    """Frequency-weighted copy of the signal x (causal, like a weighting meter).

    The filter starts in the steady state for a constant input equal to x[0], so a DC
    offset does not ring through the 0.4 Hz high-pass at the start of the record.
    """
    x = np.asarray(x, dtype=float)
    sos = digital_sos(weighting, fs_hz, method)
    if x.size == 0:
        return x.copy()
    zi = signal.sosfilt_zi(sos) * x[0]
    y, _ = signal.sosfilt(sos, x, zi=zi)
    return y
