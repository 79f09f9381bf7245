#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the golden-vector inputs of cabsusp-ctl (committed beside this script):

  law_road.csv  law-level rows at 200 Hz: a road-like motion of both rear corners
                (two sines, a slow lean, bursts reaching the endstop zone, opposite
                phase left/right; the cab's velocity and acceleration with a 1.2 Hz part),
                3000 steps = 15 s, so the 5 s window wraps.
  adc_road.csv  ADC-count rows at 1 kHz for the same kind of motion through the
                sensor chain of docs/design.md §4, 10000 samples = 10 s, with one rail
                fault burst on the left displacement channel.

usage: make_vectors.py OUT_DIR
"""
import math
import sys

G = 9.80665


def corner(t, side):
    sign = 1.0 if side == 0 else -1.0
    lean = 0.006 * math.sin(2 * math.pi * 0.05 * t) * sign
    burst = 0.012 if math.fmod(t, 7.0) < 1.5 else 0.004
    w1, w2 = 2 * math.pi * 3.7, 2 * math.pi * 1.3
    d = lean + sign * burst * math.sin(w1 * t) + 0.003 * math.sin(w2 * t)
    vrel = sign * burst * w1 * math.cos(w1 * t) + 0.003 * w2 * math.cos(w2 * t)
    w3 = 2 * math.pi * 1.2   # the cab on the road, so HSAC's frequency factor moves
    acc = (-0.4 * burst * w1 * w1 * math.sin(w1 * t - 1.0) + 0.1 * w3 * math.cos(w3 * t)) * sign
    vabs = (0.4 * burst * w1 * math.cos(w1 * t - 1.0) + 0.1 * math.sin(w3 * t)) * sign
    return d, vrel, vabs, acc


def counts(v_sensor):
    v_adc = max(-10.0, min(10.0, v_sensor)) / 4.0 + 2.5
    return max(0, min(65535, round(v_adc / 5.0 * 65536)))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    with open(f"{out}/law_road.csv", "w", newline="\n") as f:
        f.write("d_L_um,vrel_L_umps,vabs_L_umps,acc_L_umps2,"
                "d_R_um,vrel_R_umps,vabs_R_umps,acc_R_umps2\n")
        for k in range(3000):
            row = []
            for side in (0, 1):
                d, vrel, vabs, acc = corner(k / 200.0, side)
                row += [round(d * 1e6), round(vrel * 1e6), round(vabs * 1e6), round(acc * 1e6)]
            f.write(",".join(map(str, row)) + "\n")
    with open(f"{out}/adc_road.csv", "w", newline="\n") as f:
        f.write("llv,rlv,vrel_l,vrel_r,acc_l,acc_r\n")
        for k in range(10000):
            t = k / 1000.0
            dl, vl, _, al = corner(t, 0)
            dr, vr, _, ar = corner(t, 1)
            row = [counts(dl / 0.005), counts(dr / 0.005), counts(vl / 0.1), counts(vr / 0.1),
                   counts(al / (0.1 * G)), counts(ar / (0.1 * G))]
            if 4000 <= k < 4003:
                row[0] = 0   # a rail fault burst on the left LVDT
            f.write(",".join(map(str, row)) + "\n")


if __name__ == "__main__":
    main()
