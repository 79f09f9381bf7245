#!/usr/bin/env python3
"""cabsusp-ctl --input law against a double-precision model of DESIGN.md §4, written
here independently of the firmware: each output row (i_L_mA,i_R_mA,bsky_L,bsky_R) must
match within the modules' stated bounds (off/on exact, sa 0.5 mA, nj 1 mA, hsac 1.1 mA)
and b_sky within 1 N*s/m + 1e-5 relative. Checks the CLI's wiring (columns, sides,
options) as much as the laws.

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
TOL_MA = {"off": 0.0, "on": 0.0, "sa": 0.5 + 1e-9, "nj": 1.0, "hsac": 1.1}


class Side:
    def __init__(self):
        self.window = [0.0] * 1000
        self.k = 0
        self.prev_abs = 0.0
        self.edges = []

    def bsky(self, d_um, nominal):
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
        return nominal * m_mean * interp(*T84, len(self.edges))


def clip(i):
    return min(max(i, 0.0), 2.0)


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
    es = clip(2.0 * (8750 * d * d - 2.0)) if abs(d) >= 0.015 and d * vrel > 0 else 0.0
    return max(nj, es)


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
    for n, (inp, got) in enumerate(zip(rows, out[1:]), start=2):
        v_int = [int(x) for x in inp.split(",")]
        v = [x * 1e-6 for x in v_int]
        g = [int(x) for x in got.split(",")]
        for s in (0, 1):
            d, vrel, vabs = v[3 * s:3 * s + 3]
            sched = sides[s].bsky(v_int[3 * s], bsky)
            b = sched if mode == "hsac" else bsky
            want_ma = 1000 * current(mode, b, vo_mps, d, vrel, vabs)
            if abs(g[s] - want_ma) > TOL_MA[mode] or abs(g[2 + s] - b) > 1.0 + 1e-5 * b:
                bad += 1
                if bad <= 5:
                    print(f"input line {n} side {'LR'[s]}: got {g[s]} mA b_sky {g[2 + s]}, "
                          f"want {want_ma:.2f} mA b_sky {b:.1f}")
    print(f"{mode}: {len(rows)} rows, {bad} outside the bound")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
