#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""cabsusp-ctl --input law against a double-precision model of the controller
(firmware/include/hsac.h, docs/CONTROLLER.md), written here independently of the
firmware: each output row (i_L_mA,i_R_mA,bsky_L,bsky_R) must match within the modules'
stated bounds (off/on exact, sa 0.5 mA, nj 1 mA; hsac 3 mA + 2.5e-3 of the current +
0.6 mm/s of V_o over V_o, plus the ceiling's c_ref / (2 K_F) + 1.65 mA and, near its
ramp, 0.0135 of its lift) and b_sky within 1 N*s/m + 1e-5 relative (hsac 2e-3). Checks
the CLI's wiring (columns, sides, options) as much as the laws.

usage: ctl_reference.py CTL VECTORS_CSV MODE BSKY VO
"""
import math
import subprocess
import sys


def interp(xs, ys, v):
    if v <= xs[0]:
        return ys[0]
    if v >= xs[-1]:
        return ys[-1]
    for i in range(1, len(xs)):
        if v < xs[i]:
            return ys[i - 1] + (v - xs[i - 1]) / (xs[i] - xs[i - 1]) * (ys[i] - ys[i - 1])
    return ys[-1]


T83 = ([-13, -6.5, -1.3, 1.3, 6.5, 13], [20, 5, 1, 1, 5, 20])
T84 = ([0, 1, 2, 3, 10], [1, 1.5, 2, 2.3, 3])
KF = 1200.0
TOL_MA = {"off": 0.0, "on": 0.0, "sa": 0.5 + 1e-9, "nj": 1.0}
W_REF = 2 * math.pi * 3.5          # frequency factor's reference, rad/s
LOOKAHEAD_S = 0.025                # endstop prediction
NEAR_M, ZONE_M = 0.012, 0.015      # the schedule acts from 12 mm, fully at 15 mm
RATTLE = dict(m=926.0, k=33000.0, xlim=0.025, smin=0.001)
# Passive-force ceiling (ceiling.h): c_ref |v| / K_F, lifted from f_slow 0.7 to 0.9; the
# rattle term capped inside 8 mm of predicted travel; f_slow a mean over 64 steps of f, of
# 0.2 while <v^2> < (5 mm/s)^2, from 1.0.
C_REF, CEIL_LO, CEIL_HI, CEIL_INNER_M = 5800.0, 0.7, 0.9, 0.008
# The ends of the travel (hsac.h): on the 25 mm stops while moving into them, the stop's
# need (not modelled here: law_road.csv never reaches the stops; tests/firmware/test_hsac.c
# checks it); at least the passive current C_REF |v| / K_F while d_pred >= 10 mm and
# extending.
STOP_UM, EXT_FLOOR_UM = 25000, 10000
# The bump event (bump_event.h): z_f += 5 ms v_f - z_f / 60, v_f = v_abs - v_rel; an event
# where |z_f| >= 20 mm with |v_f| >= 0.15 m/s, held 100 steps; then, off the stop, at least
# 1.5 x the passive current (rounded down), 2 A while |z_f| >= 28 mm (beyond the stops).
# The firmware's z_f is within 30 nm of this.
EVENT_Z_M, EVENT_VF_MPS, EVENT_HOLD, EVENT_BAND_M = 0.020, 0.15, 100, 30e-9
EVENT_BEYOND_M = 0.028


def round_half_away(x):
    return math.floor(x + 0.5) if x >= 0 else -math.floor(-x + 0.5)


class Side:
    def __init__(self):
        self.window = [0.0] * 1000
        self.k = 0
        self.prev_abs = 0.0
        self.edges = []
        self.m = 1.0
        self.ms_v = 0.0
        self.ms_a = 0.0
        self.v_prev = None
        self.f_slow = 1.0
        self.zf = 0.0
        self.hold = 0
        self.undecided = 0

    def vpred(self, vrel):
        """The stroke's velocity 50 ms ahead where it speeds up (hsac.h), else vrel."""
        prev, self.v_prev = self.v_prev, vrel
        if prev is None:
            return vrel
        vp = vrel + 10 * (vrel - prev)
        if (vrel > 0 and prev > 0 and vp > vrel) or (vrel < 0 and prev < 0 and vp < vrel):
            return min(max(vp, -4.194304), 4.194304)
        return vrel

    def freq(self, vabs_umps, acc_umps2):
        """Frequency factor: sqrt(<a^2>/<v^2>) / w_ref over 2^10-step means, in [0.2, 1]."""
        v = min(max(vabs_umps, -4194304.0), 4194304.0)
        a = min(max(acc_umps2, -16777216.0), 16777216.0)
        self.ms_v += (v * v - self.ms_v) / 1024.0
        self.ms_a += (a * a - self.ms_a) / 1024.0
        if self.ms_v <= 0.0:
            return 1.0
        return min(max(math.sqrt(self.ms_a / self.ms_v) / W_REF, 0.2), 1.0)

    def ceiling(self, f, vrel):
        """The ceiling's current (A) after this step's f (call after freq)."""
        self.f_slow += ((f if self.ms_v >= 25e6 else 0.2) - self.f_slow) / 64.0
        w = min(max((self.f_slow - CEIL_LO) / (CEIL_HI - CEIL_LO), 0.0), 1.0)
        cap = min(C_REF * abs(vrel) / KF, 2.0)
        return cap + (2.0 - cap) * w

    def bump_event(self, vabs_umps, vrel_umps):
        """Whether the bump event holds this step; self.undecided > 0 for the steps an
        event decided within the firmware's bound of the 20 mm threshold may still hold."""
        vf = min(max((vabs_umps - vrel_umps) * 1e-6, -4.194304), 4.194304)
        self.zf += 0.005 * vf - self.zf / 60.0
        fast = abs(vf) >= EVENT_VF_MPS
        edge = fast and abs(abs(self.zf) - EVENT_Z_M) <= EVENT_BAND_M
        self.undecided = EVENT_HOLD + 1 if edge else max(self.undecided - 1, 0)
        if fast and abs(self.zf) >= EVENT_Z_M:
            self.hold = EVENT_HOLD
        active = self.hold > 0
        if active and abs(abs(self.zf) - EVENT_BEYOND_M) <= EVENT_BAND_M:
            self.undecided = max(self.undecided, 1)   # beyond the stops: either way
        self.hold = max(self.hold - 1, 0)
        return active

    def slew(self, target):
        """The slewed multiplier: steps floor(m / 128) up, floor(m / 1024) down (Q16)."""
        target = min(max(target, 1.0), 60.0)
        rise = math.floor(self.m * 65536 / 128) / 65536
        fall = math.floor(self.m * 65536 / 1024) / 65536
        if target > self.m:
            self.m += min(target - self.m, rise)
        else:
            self.m -= min(self.m - target, fall)
        return self.m

    def bsky(self, d_um):
        """Marcu's Tables 8.3 x 8.4: the multiplier m_mean * m_peak."""
        d = d_um * 1e-6
        self.window[self.k % 1000] = d
        pos = sum(max(x, 0.0) for x in self.window) / 1000
        neg = sum(min(x, 0.0) for x in self.window) / 1000
        m_mean = max(interp(*T83, pos * 1e3), interp(*T83, neg * 1e3))
        if abs(d) > 0.010 and self.prev_abs <= 0.010:
            self.edges.append(self.k)
        self.prev_abs = abs(d)
        self.edges = [e for e in self.edges if self.k - e < 200]
        self.k += 1
        return m_mean * interp(*T84, len(self.edges))


def clip(i):
    return min(max(i, 0.0), 2.0)


def rattle(dp, vrel):
    """Rattle-space current, A: m v^2 / (2 s) - k (x_lim + x) / 2 over K_F."""
    if vrel == 0.0:
        return 0.0
    x = min(max(dp if vrel > 0 else -dp, -1.0), RATTLE["xlim"])
    s = RATTLE["xlim"] - x
    if s < RATTLE["smin"]:
        return 2.0
    v = min(abs(vrel), 1.4)
    return clip((RATTLE["m"] * v * v / (2 * s) - RATTLE["k"] * (RATTLE["xlim"] + x) / 2) / KF)


def eq82(d, vrel):
    return clip(2.0 * (8750 * d * d - 2.0)) if abs(d) >= 0.015 and d * vrel > 0 else 0.0


def current(mode, bsky, vo, d, vrel, vabs):
    on = vabs * vrel > 0
    if mode == "off":
        return 0.0
    if mode == "on":
        return 1.0
    if mode == "sa":
        return clip(bsky * abs(vabs) / KF) if on else 0.0
    nj = clip(bsky * abs(vabs) * math.tanh(abs(vrel) / vo) / KF) if on else 0.0
    if mode == "nj":
        return nj
    return max(nj, eq82(d, vrel))


def main():
    ctl, vectors, mode, bsky, vo = sys.argv[1:6]
    bsky, vo_mps = float(bsky), float(vo) * 1e-3
    with open(vectors) as f:
        text = f.read()
    run = subprocess.run([ctl, "--input", "law", "--mode", mode, "--bsky", str(int(bsky)),
                          "--vo", vo], input=text, capture_output=True, text=True, check=False)
    if run.returncode != 0:
        print(f"cabsusp-ctl exited {run.returncode}: {run.stderr}")
        return 1
    out = run.stdout.splitlines()
    rows = text.splitlines()[1:]
    if out[0] != "i_L_mA,i_R_mA,bsky_L,bsky_R" or len(out) - 1 != len(rows):
        print(f"bad output shape: header {out[0]!r}, {len(out) - 1} rows for {len(rows)}")
        return 1
    sides = [Side(), Side()]
    bad = 0
    events = undecided = 0
    for n, (inp, got) in enumerate(zip(rows, out[1:]), start=2):
        v_int = [int(x) for x in inp.split(",")]
        v = [x * 1e-6 for x in v_int]
        g = [int(x) for x in got.split(",")]
        for s in (0, 1):
            d, vrel, vabs, _ = v[4 * s:4 * s + 4]
            m = sides[s].slew(sides[s].bsky(v_int[4 * s]))
            f = sides[s].freq(v_int[4 * s + 2], v_int[4 * s + 3])
            vr = sides[s].vpred(vrel)
            cap = sides[s].ceiling(f, vrel)
            event = sides[s].bump_event(v_int[4 * s + 2], v_int[4 * s + 1])
            b, tol_b = bsky, 1.0 + 1e-5 * bsky
            if mode == "hsac":
                dp = d + vrel * LOOKAHEAD_S
                w = min(max((abs(dp) - NEAR_M) / (ZONE_M - NEAR_M), 0.0), 1.0)
                vo_eff = min(vo_mps / max(f, 0.25), 10.0)
                b = bsky * (1.0 + (m - 1.0) * w) * f
                tol_b = 1.0 + 2e-3 * b
                i_rattle = rattle(d, vr)            # from the measured d (hsac.h)
                if abs(dp) < CEIL_INNER_M:
                    i_rattle = min(i_rattle, cap)
                cap_nj = cap + (2.0 - cap) * w      # lifted near the stops, as the schedule
                # the boundaries in integer um, as the firmware has them (25000e-6 < 0.025);
                # law_road.csv never reaches the stops (tests/firmware/test_hsac.c does)
                d_um, v_umps = v_int[4 * s], v_int[4 * s + 1]
                dp_um = d_um + round_half_away(v_umps * 25 / 1000)
                if abs(d_um) >= STOP_UM and d * vrel > 0:
                    print(f"input line {n} side {'LR'[s]}: on the stop, which this model "
                          "leaves to tests/firmware/test_hsac.c")
                    return 1
                else:
                    i_pass = min(C_REF * abs(vrel) / KF, 2.0)
                    i_es = max(min(eq82(dp, vrel), i_pass), i_rattle)  # Eq. 8.2 up to I_pass
                    if dp_um >= EXT_FLOOR_UM and vrel > 0:   # a free-running extension
                        i_es = max(i_es, i_pass)
                    if event:                       # the frame's excursion: follow it
                        i_ev = (2.0 if abs(sides[s].zf) >= EVENT_BEYOND_M
                                else min(math.floor(1.5 * min(1000 * C_REF * abs(vrel) / KF,
                                                              2000.0)), 2000.0) / 1000.0)
                        i_es = max(i_es, i_ev)
                        events += 1
                want_ma = 1000 * max(min(current("nj", b, vo_eff, d, vrel, vabs), cap_nj), i_es)
                tol = 3.0 + want_ma * (2.5e-3 + 0.6e-3 / vo_eff)
                # the ceiling's bounds (ceiling.h): the cap within c_ref / (2 K_F) + 0.5 mA
                # plus 1 for its truncations; near its ramp, f_slow's 2.7e-3 over the 0.2
                tol += C_REF / (2 * KF) + 1.65
                if event:                           # 1.5 x the passive bound, the floor
                    tol += 1.5 * (C_REF / (2 * KF) + 0.5) + 1.0
                if CEIL_LO - 2.7e-3 < sides[s].f_slow < CEIL_HI + 2.7e-3:
                    tol += 0.0135 * (2000 - min(1000 * C_REF * abs(vrel) / KF, 2000))
            else:
                want_ma = 1000 * current(mode, b, vo_mps, d, vrel, vabs)
                tol = TOL_MA[mode]
            if mode == "hsac" and sides[s].undecided > 0:
                undecided += 1
            elif abs(g[s] - want_ma) > tol or abs(g[2 + s] - b) > tol_b:
                bad += 1
                if bad <= 5:
                    print(f"input line {n} side {'LR'[s]}: got {g[s]} mA b_sky {g[2 + s]}, "
                          f"want {want_ma:.2f} mA b_sky {b:.1f}")
    print(f"{mode}: {len(rows)} rows, {bad} outside the bound"
          + (f"; bump event on {events} side-steps, {undecided} undecided" if mode == "hsac"
             else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
