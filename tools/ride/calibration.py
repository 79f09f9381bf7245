# SPDX-License-Identifier: Apache-2.0
"""The model's calibration table (`tools/ride-report --calibration`, plant/MODEL.md "Route
calibration"): the stock damper on `route` over road seeds against the stock rows of
Marcu (2009) Table 7.6 (rear-cab RMS acceleration) and Table 7.7 (RMS relative
displacement), per side and as the L/R mean, with the ratio ours/measured and the verdict
against the tolerances in marcu_figures.toml [calibration] (L/R mean 15 %, each side 35 %,
on the median over the road seeds). Peaks are listed beside the measured ones for their order
of magnitude, without a verdict.

Per seed the L/R mean is (L + R)/2 of that run; its row gives the median, min and max of
that per-seed mean, so every row is one statistic of one per-seed quantity.
"""

import csv
import math
import os
import statistics

from .seeds import format_seed_list

FILES = ("calibration.md", "calibration.csv")

# quantity: (label, Marcu table key, our metric prefix, channel L, channel R, our key,
#            scale ours -> printed unit, scale measured -> printed unit, unit)
QUANTITIES = [
    ("rear-cab RMS acceleration", "table_7_6", "accel", "a_L_mps2", "a_R_mps2", "rms_mps2",
     1.0, 1.0, "m/s²"),
    ("RMS relative displacement", "table_7_7", "displacement", "d_L_m", "d_R_m", "rms_m",
     1e3, 10.0, "mm"),   # Table 7.7 is in cm
]
PEAKS = [
    ("rear-cab peak acceleration", "table_7_6", "accel", "a_L_mps2", "a_R_mps2",
     ("peak_pos_mps2", "peak_neg_mps2"), 1.0, 1.0, "m/s²"),
    ("peak relative displacement", "table_7_7", "displacement", "d_L_m", "d_R_m",
     ("peak_pos_m", "peak_neg_m"), 1e3, 10.0, "mm"),
]


def _stats(values):
    return statistics.median(values), min(values), max(values)


def table(results, figures):
    """Rows [{quantity, table, side, unit, measured, median, min, max, ratio,
    tolerance_pct, ok}] for L, R and the L/R mean of each quantity. `results`: the
    calibration runs (one per road seed, metrics flattened); `figures`: marcu_figures.toml."""
    cal = figures["calibration"]
    runs = [r for r in results if r["scenario"] == cal["scenario"]
            and r["params"] == cal["params"] and r["config"] == cal["config"]]
    if not runs:
        raise ValueError(f"no {cal['config']} run of {cal['scenario']} on {cal['params']}")
    rows = []
    for label, tkey, pre, ch_l, ch_r, key, sc, sc_meas, unit in QUANTITIES:
        t = figures[tkey]
        meas = {s: t[ch][cal["config"]][0] * sc_meas for s, ch in (("L", ch_l), ("R", ch_r))}
        ours = {s: [r["metrics"][f"{pre}.{ch}.{key}"] * sc for r in runs]
                for s, ch in (("L", ch_l), ("R", ch_r))}
        meas["L/R mean"] = 0.5 * (meas["L"] + meas["R"])
        ours["L/R mean"] = [0.5 * (a + b) for a, b in zip(ours["L"], ours["R"])]
        for side in ("L", "R", "L/R mean"):
            med, lo, hi = _stats(ours[side])
            tol = cal["mean_tolerance_pct"] if side == "L/R mean" else cal["side_tolerance_pct"]
            ratio = med / meas[side] if meas[side] else math.nan   # no figure: no verdict
            rows.append({"quantity": label, "table": "Table " + tkey[6:].replace("_", "."),
                         "side": side, "unit": unit, "measured": meas[side], "median": med,
                         "min": lo, "max": hi, "ratio": ratio, "tolerance_pct": tol,
                         "ok": abs(ratio - 1.0) <= tol / 100.0})
    return rows


def peak_rows(results, figures):
    """Peaks beside the measured ones (order of magnitude only): per side the measured
    peak+ / peak−, ours median and the extreme over the road seeds."""
    cal = figures["calibration"]
    runs = [r for r in results if r["scenario"] == cal["scenario"]
            and r["params"] == cal["params"] and r["config"] == cal["config"]]
    rows = []
    for label, tkey, pre, ch_l, ch_r, (kp, kn), sc, sc_meas, unit in PEAKS:
        t = figures[tkey]
        for side, ch in (("L", ch_l), ("R", ch_r)):
            _, mp, mn = t[ch][cal["config"]]
            pos = [r["metrics"][f"{pre}.{ch}.{kp}"] * sc for r in runs]
            neg = [r["metrics"][f"{pre}.{ch}.{kn}"] * sc for r in runs]
            rows.append({"quantity": label, "side": side, "unit": unit,
                         "measured_pos": mp * sc_meas, "median_pos": statistics.median(pos),
                         "max_pos": max(pos), "measured_neg": mn * sc_meas,
                         "median_neg": statistics.median(neg), "min_neg": min(neg)})
    return rows


def markdown(rows, peaks, figures, seeds_text, n_runs):
    cal = figures["calibration"]
    out = [f"# Calibration: {cal['config']} on `{cal['scenario']}` ({cal['params']}) "
           f"against Marcu (2009) {cal['source']}", "",
           f"{n_runs} runs, road seeds {seeds_text} (`cabsusp-hil run --road-seed`). "
           f"Criteria on the median over the seeds: the L/R mean within "
           f"{cal['mean_tolerance_pct']:g} %, each side within {cal['side_tolerance_pct']:g} %. "
           "The L/R mean row: median, min, max over the seeds of each run's (L + R)/2.", "",
           "| quantity | side | measured | ours median | min | max | ratio | criterion "
           "| verdict |",
           "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        nd = 3 if r["unit"] == "m/s²" else 2
        out.append(f"| {r['quantity']} ({r['unit']}, {r['table']}) | {r['side']} "
                   f"| {r['measured']:.{nd}f} | {r['median']:.{nd}f} | {r['min']:.{nd}f} "
                   f"| {r['max']:.{nd}f} | {r['ratio']:.2f} | ±{r['tolerance_pct']:g} % "
                   f"| {'ok' if r['ok'] else 'FAIL'} |")
    out += ["", "Peaks (order of magnitude only; the measured run is a longer road with its "
            "own events, ours the calibrated roughness alone):", "",
            "| quantity | side | measured peak+ | ours median | ours max | measured peak− "
            "| ours median | ours min |",
            "|---|---|---:|---:|---:|---:|---:|---:|"]
    for p in peaks:
        out.append(f"| {p['quantity']} ({p['unit']}) | {p['side']} | {p['measured_pos']:.2f} "
                   f"| {p['median_pos']:.2f} | {p['max_pos']:.2f} | {p['measured_neg']:.2f} "
                   f"| {p['median_neg']:.2f} | {p['min_neg']:.2f} |")
    verdict = all(r["ok"] for r in rows)
    out += ["", f"Verdict: {'every criterion holds' if verdict else 'a criterion FAILS'}."]
    return out


def write(out_dir, results, figures):
    """calibration.md and calibration.csv into out_dir; returns the Markdown lines."""
    rows = table(results, figures)
    peaks = peak_rows(results, figures)
    cal = figures["calibration"]
    sd = sorted(r["road_seed"] for r in results if r["road_seed"] is not None
                and r["scenario"] == cal["scenario"])
    lines = markdown(rows, peaks, figures, format_seed_list(sd) or "(the file's)", len(results))
    with open(os.path.join(out_dir, FILES[0]), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out_dir, FILES[1]), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["quantity", "table", "side", "unit", "measured", "median", "min", "max",
                    "ratio", "tolerance_pct", "ok"])
        for r in rows:
            w.writerow([r["quantity"], r["table"], r["side"], r["unit"], f"{r['measured']:.6g}",
                        f"{r['median']:.6g}", f"{r['min']:.6g}", f"{r['max']:.6g}",
                        f"{r['ratio']:.6g}", f"{r['tolerance_pct']:g}", int(r["ok"])])
    return lines
