# SPDX-License-Identifier: Apache-2.0
"""Ride metrics: plain statistics, ISO 2631-1:1997 evaluation values, Welch PSD, and
the per-run metrics of a cabsusp trace (docs/design.md §8, Marcu's (2009) Tables 7.5-7.7).

Signal functions take a 1-D array and, where time matters, its sample rate fs_hz;
units follow the input (m/s^2 in, m/s^2 out; VDV in m/s^1.75). Clauses refer to
ISO 2631-1:1997. `run_metrics(trace)` returns a nested dict of plain floats, ints and
strings (NaN where a value is undefined, e.g. the crest factor of an all-zero signal);
`flatten` turns it into one row for a CSV.
"""

import math

import numpy as np
from scipy import signal

from . import iso2631
from .tracefile import Trace, TraceError, read_trace

# --- plain statistics --------------------------------------------------------------


def rms(x):
    """Root mean square, sqrt(mean(x^2)) (the mean is not removed)."""
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        raise ValueError("rms of an empty signal")
    return float(math.sqrt(np.mean(x * x)))


def peak_pos(x):
    """Largest value (Marcu's 'Peak+')."""
    return float(np.max(x))


def peak_neg(x):
    """Smallest value (Marcu's 'Peak-'; negative for a signal that goes below 0)."""
    return float(np.min(x))


def crest_factor(x):
    """max|x| / rms(x) (§6.2.1, on the frequency-weighted acceleration); NaN if rms is 0."""
    r = rms(x)
    return float(np.max(np.abs(x)) / r) if r > 0.0 else math.nan


# --- ISO 2631-1 evaluation -----------------------------------------------------------

RUNNING_RMS_TAU_S = 1.0   # integration time of the running r.m.s. for MTVV (§6.3.1)
MTVV_RATIO_LIMIT = 1.5    # §6.3.3: above this the basic method may underestimate
VDV_RATIO_LIMIT = 1.75    # §6.3.3


def weighted(x, fs_hz, weighting, method="matched"):
    """The frequency-weighted signal a_w(t) (iso2631.weight)."""
    return iso2631.weight(x, fs_hz, weighting, method)


def weighted_rms(x, fs_hz, weighting, settle_s=0.0, method="matched"):
    """Weighted r.m.s. acceleration a_w (§6.1): rms of the weighted signal.

    settle_s: the first settle_s seconds are filtered but left out of the average (for
    records that start abruptly; the weighting's 0.4 Hz high-pass settles in ~5 s).
    """
    aw = weighted(x, fs_hz, weighting, method)
    skip = int(round(settle_s * fs_hz))
    if skip >= aw.size:
        raise ValueError(f"settle_s {settle_s} s leaves nothing of a "
                         f"{aw.size / fs_hz:g} s record")
    return rms(aw[skip:])


def running_rms(x, fs_hz, tau_s=RUNNING_RMS_TAU_S, method="linear"):
    """Running r.m.s. of x (§6.3.1), one value per sample.

    method "linear" (eq. 2): sqrt of the mean of x^2 over the last tau_s seconds
    (N = round(tau_s * fs) samples); defined from sample N-1 on, so the result has
    len(x) - N + 1 values. ValueError if the record is shorter than tau_s.
    method "exponential" (eq. 3): sqrt of x^2 through a first-order low-pass of time
    constant tau_s, starting from 0; len(x) values.
    """
    x = np.asarray(x, dtype=float)
    if method == "linear":
        n = int(round(tau_s * fs_hz))
        if n < 1:
            raise ValueError(f"tau_s {tau_s} s is less than one sample at {fs_hz} Hz")
        if x.size < n:
            raise ValueError(f"record of {x.size / fs_hz:g} s is shorter than the "
                             f"{tau_s:g} s running r.m.s. window")
        c = np.concatenate([[0.0], np.cumsum(x * x)])
        ms = (c[n:] - c[:-n]) / n
        return np.sqrt(np.maximum(ms, 0.0))
    if method == "exponential":
        alpha = math.exp(-1.0 / (tau_s * fs_hz))
        ms = signal.lfilter([1.0 - alpha], [1.0, -alpha], x * x)
        return np.sqrt(np.maximum(ms, 0.0))
    raise ValueError(f"unknown running r.m.s. method {method!r} (linear, exponential)")


def mtvv(x, fs_hz, tau_s=RUNNING_RMS_TAU_S, method="linear"):
    """Maximum transient vibration value (§6.3.1 eq. 4): the maximum of running_rms."""
    return float(np.max(running_rms(x, fs_hz, tau_s, method)))


def vdv(x, fs_hz):
    """Fourth-power vibration dose value (§6.3.2 eq. 5), (integral of x^4 dt)^(1/4).

    The integral is the sum of x^4 / fs (rectangle rule). Unit: (input unit) s^(1/4),
    m/s^1.75 for an acceleration in m/s^2.
    """
    x = np.asarray(x, dtype=float)
    return float((np.sum(x ** 4) / fs_hz) ** 0.25)


def iso2631_values(x, fs_hz, weighting, method="matched"):
    """The §6 evaluation of one acceleration channel, from the unweighted signal x.

    Returns dict: wrms_mps2 (a_w, §6.1), crest_factor (§6.2.1), mtvv_mps2 (§6.3.1,
    linear 1 s; NaN if the record is shorter than 1 s), vdv_mps175 (§6.3.2),
    mtvv_ratio = MTVV/a_w and vdv_ratio = VDV/(a_w T^(1/4)) (§6.3.3; the standard's
    limits are MTVV_RATIO_LIMIT and VDV_RATIO_LIMIT), T = len(x)/fs.
    """
    aw = weighted(x, fs_hz, weighting, method)
    a = rms(aw)
    duration_s = aw.size / fs_hz
    try:
        m = mtvv(aw, fs_hz)
    except ValueError:
        m = math.nan
    v = vdv(aw, fs_hz)
    return {
        "weighting": iso2631.get(weighting).name,
        "wrms_mps2": a,
        "crest_factor": crest_factor(aw),
        "mtvv_mps2": m,
        "vdv_mps175": v,
        "mtvv_ratio": m / a if a > 0.0 else math.nan,
        "vdv_ratio": v / (a * duration_s ** 0.25) if a > 0.0 else math.nan,
    }


# Annex C (C.2.3): approximate indications of likely reactions to a_w (or a_v) in public
# transport; the standard's ranges overlap, the upper bound of each is used here.
COMFORT_SCALE = (
    (0.315, "not uncomfortable"),
    (0.63, "a little uncomfortable"),
    (1.0, "fairly uncomfortable"),
    (1.6, "uncomfortable"),
    (2.5, "very uncomfortable"),
    (math.inf, "extremely uncomfortable"),
)


def comfort_reaction(aw_mps2):
    """Annex C likely comfort reaction for a weighted r.m.s. value (overlaps resolved
    upward: 0.5-1 'fairly' starts where 'a little' ends at 0.63, etc.)."""
    if not aw_mps2 >= 0.0:
        return "n/a"
    for upper, label in COMFORT_SCALE:
        if aw_mps2 < upper:
            return label
    return COMFORT_SCALE[-1][1]


# --- power spectral density ------------------------------------------------------------

PSD_SEGMENT_S = 4.096  # Welch segment: 4096 samples at 1 kHz, 0.244 Hz resolution
PSD_MIN_SAMPLES = 8    # the shortest record welch_psd takes (a shorter one has no spectrum)


def welch_psd(x, fs_hz, segment_s=PSD_SEGMENT_S):
    """One-sided power spectral density by Welch's method (scipy.signal.welch).

    Hann window, segments of round(segment_s * fs) samples (the whole record if
    shorter), 50 % overlap, each segment's mean removed, averaged periodograms.
    Returns (f_hz, psd) with psd in (unit)^2/Hz, e.g. (m/s^2)^2/Hz; the sum of
    psd * df over all bins equals the mean square of the (per-segment de-meaned,
    window-power-normalised) signal, so `psd_power` gives the variance.
    """
    x = np.asarray(x, dtype=float)
    nperseg = min(x.size, int(round(segment_s * fs_hz)))
    if nperseg < PSD_MIN_SAMPLES:
        raise ValueError(f"record of {x.size} samples is too short for a PSD")
    f, p = signal.welch(x, fs=fs_hz, window="hann", nperseg=nperseg,
                        noverlap=nperseg // 2, detrend="constant",
                        return_onesided=True, scaling="density", average="mean")
    return f, p


def psd_power(f_hz, psd, f_lo_hz=None, f_hi_hz=None):
    """Integral of a one-sided PSD (sum of psd * df) over bins with f_lo <= f <= f_hi
    (all bins by default): the mean square in that band, (unit)^2."""
    f_hz = np.asarray(f_hz, dtype=float)
    psd = np.asarray(psd, dtype=float)
    df = f_hz[1] - f_hz[0]
    keep = np.ones(f_hz.shape, dtype=bool)
    if f_lo_hz is not None:
        keep &= f_hz >= f_lo_hz
    if f_hi_hz is not None:
        keep &= f_hz <= f_hi_hz
    return float(np.sum(psd[keep]) * df)


def psd_peak_hz(f_hz, psd, f_lo_hz=0.5, f_hi_hz=30.0):
    """Frequency of the largest PSD bin in [f_lo, f_hi] (the cab's dominant motion)."""
    f_hz = np.asarray(f_hz, dtype=float)
    keep = (f_hz >= f_lo_hz) & (f_hz <= f_hi_hz)
    if not np.any(keep):
        return math.nan
    return float(f_hz[keep][np.argmax(np.asarray(psd)[keep])])


# --- events ----------------------------------------------------------------------------

ENDSTOP_ZONE_M = 0.015   # Marcu (2009) §8.3, docs/design.md §5.4: Zone 2 from 15 mm
I_SAT_A = 1.995          # a damper current at or above this counts as saturated (2 A max)


def count_rising_edges(active):
    """Number of False->True transitions in a boolean array; True at index 0 counts."""
    a = np.asarray(active, dtype=bool)
    if a.size == 0:
        return 0
    return int(a[0]) + int(np.count_nonzero(a[1:] & ~a[:-1]))


def bump_stop(force_n, fs_hz, threshold_n=0.0):
    """Bump-stop contacts of one side: impacts = rising edges of |force| > threshold_n
    (a contact already on at the first sample counts as one), peak |force|, N, and the
    time in contact, s."""
    f = np.abs(np.asarray(force_n, dtype=float))
    contact = f > threshold_n
    return {
        "bump_impacts": count_rising_edges(contact),
        "bump_peak_force_n": float(np.max(f)) if f.size else 0.0,
        "bump_contact_time_s": float(np.count_nonzero(contact) / fs_hz),
    }


def time_at_or_above(x, level, fs_hz):
    """Time (s) for which x >= level: count of such samples / fs."""
    return float(np.count_nonzero(np.asarray(x) >= level) / fs_hz)


def endstop_time_s(d_m, fs_hz, zone_m=ENDSTOP_ZONE_M):
    """Time (s) in the endstop zone, |d| >= zone_m."""
    return time_at_or_above(np.abs(np.asarray(d_m, dtype=float)), zone_m, fs_hz)


def current_stats(i_a, fs_hz, i_sat_a=I_SAT_A):
    """Mean current, A, and time at saturation (i >= i_sat_a), s."""
    i = np.asarray(i_a, dtype=float)
    return {"current_mean_a": float(np.mean(i)),
            "saturation_time_s": time_at_or_above(i, i_sat_a, fs_hz)}


# --- one run ---------------------------------------------------------------------------

SIDES = ("L", "R")
# Acceleration channels and their weighting (§6.4: Wk vertical, Wd horizontal). The rear
# cab corners are vertical; the B-post columns are optional.
ACCEL_CHANNELS = (
    ("a_L_mps2", "Wk", True),
    ("a_R_mps2", "Wk", True),
    ("a_bpost_x_mps2", "Wd", False),
    ("a_bpost_y_mps2", "Wd", False),
    ("a_bpost_z_mps2", "Wk", False),
)
DISPLACEMENT_CHANNELS = ("d_L_m", "d_R_m")
BUMP_COLUMNS = {"L": "f_bump_L_N", "R": "f_bump_R_N"}
CURRENT_COLUMNS = {"L": "i_L_A", "R": "i_R_A"}            # A
CMD_CURRENT_COLUMNS = {"L": "i_cmd_L_mA", "R": "i_cmd_R_mA"}  # mA
BPOST_AXES = ("a_bpost_x_mps2", "a_bpost_y_mps2", "a_bpost_z_mps2")

REQUIRED_COLUMNS = tuple(n for n, _, req in ACCEL_CHANNELS if req) + \
    DISPLACEMENT_CHANNELS + tuple(BUMP_COLUMNS[s] for s in SIDES)


def check_columns(trace):
    """TraceError naming the first column run_metrics needs and the trace lacks."""
    trace.require(*REQUIRED_COLUMNS)
    for side in SIDES:
        if not (trace.has(CMD_CURRENT_COLUMNS[side]) or trace.has(CURRENT_COLUMNS[side])):
            raise TraceError(trace.path, f"missing column {CURRENT_COLUMNS[side]} "
                                         f"(or {CMD_CURRENT_COLUMNS[side]})")


def accel_metrics(x, fs_hz, weighting):
    """Marcu's RMS/peak+/peak- plus the ISO 2631-1 values and the PSD peak."""
    out = {"rms_mps2": rms(x), "peak_pos_mps2": peak_pos(x), "peak_neg_mps2": peak_neg(x)}
    out.update(iso2631_values(x, fs_hz, weighting))
    f, p = welch_psd(x, fs_hz)
    out["psd_peak_hz"] = psd_peak_hz(f, p)
    out["comfort"] = comfort_reaction(out["wrms_mps2"])
    return out


def displacement_metrics(d_m, fs_hz):
    """Mean (the static offset, e.g. a light sleeper), RMS, peak+ and peak-, m."""
    return {"mean_m": float(np.mean(d_m)), "rms_m": rms(d_m),
            "peak_pos_m": peak_pos(d_m), "peak_neg_m": peak_neg(d_m)}


def damper_metrics(trace, side):
    """Bump stop, endstop zone and current of one damper ('L' or 'R')."""
    fs = trace.fs_hz
    out = bump_stop(trace[BUMP_COLUMNS[side]], fs)
    out["endstop_time_s"] = endstop_time_s(trace[f"d_{side}_m"], fs)
    cmd, act = CMD_CURRENT_COLUMNS[side], CURRENT_COLUMNS[side]
    # The commanded current (the controller's decision) when the trace has it; the
    # plant's coil current as well when both are there.
    if trace.has(cmd):
        out.update(current_stats(trace[cmd] / 1000.0, fs))
        out["current_source"] = cmd
        if trace.has(act):
            coil = current_stats(trace[act], fs)
            out["coil_current_mean_a"] = coil["current_mean_a"]
            out["coil_saturation_time_s"] = coil["saturation_time_s"]
    else:
        out.update(current_stats(trace[act], fs))
        out["current_source"] = act
    return out


def run_metrics(trace):
    """Per-run metrics of a Trace (or a path to one) as a nested dict:

        file, fs_hz, n_samples, duration_s
        accel[<column>]        rms/peak_pos/peak_neg _mps2, weighting, wrms_mps2,
                               crest_factor, mtvv_mps2, vdv_mps175, mtvv_ratio,
                               vdv_ratio, psd_peak_hz, comfort
        bpost_total            a_v = sqrt(sum of a_w^2) of x, y, z (§6.5, k = 1,
                               comfort), when all three B-post columns are present
        displacement[<column>] mean_m, rms_m, peak_pos_m, peak_neg_m
        dampers[L|R]           bump_impacts, bump_peak_force_n, bump_contact_time_s,
                               endstop_time_s, current_mean_a, saturation_time_s,
                               current_source (+ coil_* when both currents exist)

    TraceError if a required column is missing.
    """
    if not isinstance(trace, Trace):
        trace = read_trace(trace)
    check_columns(trace)
    fs = trace.fs_hz
    out = {"file": trace.path, "fs_hz": fs, "n_samples": trace.n_samples,
           "duration_s": trace.duration_s, "accel": {}, "displacement": {},
           "dampers": {}}
    for name, weighting, _ in ACCEL_CHANNELS:
        if trace.has(name):
            out["accel"][name] = accel_metrics(trace[name], fs, weighting)
    if all(trace.has(n) for n in BPOST_AXES):
        av = math.sqrt(sum(out["accel"][n]["wrms_mps2"] ** 2 for n in BPOST_AXES))
        out["bpost_total"] = {"av_mps2": av, "comfort": comfort_reaction(av)}
    for name in DISPLACEMENT_CHANNELS:
        out["displacement"][name] = displacement_metrics(trace[name], fs)
    for side in SIDES:
        out["dampers"][side] = damper_metrics(trace, side)
    return out


def flatten(metrics, prefix=""):
    """Nested metrics -> {'accel.a_L_mps2.rms_mps2': value, ...} (one CSV row)."""
    flat = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, name + "."))
        else:
            flat[name] = value
    return flat
