# SPDX-License-Identifier: Apache-2.0
"""ride-metrics — the per-run ride metrics of one trace CSV.

    tools/ride-metrics TRACE.csv [--json | --markdown]      (default --markdown)

Prints metrics.run_metrics(TRACE) as Markdown tables (accelerations, relative
displacement, dampers) or as JSON (the nested dict; NaN as null).
Exit status: 0 printed, 1 the output could not be written (stdout closed, a full
device, a closed pipe: `ride-metrics: stdout: what` on stderr), 2 bad usage
or bad input (message `FILE: what` or `FILE:LINE: what` on stderr). Reads only.
"""

import json
import math
import sys

from . import metrics
from .report import Parser, write_stdout
from .tracefile import TraceError, read_trace


def _clean(value):
    """NaN/inf -> None for JSON, recursively."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _num(value, fmt):
    if isinstance(value, float) and not math.isfinite(value):
        return "–"
    return format(value, fmt)


def _mm(value_m):
    text = f"{1e3 * value_m:.2f}"
    return "0.00" if text == "-0.00" else text


def to_markdown(m):
    """The metrics dict as Markdown text."""
    out = [f"# Ride metrics: {m['file']}", "",
           f"{m['n_samples']} samples at {m['fs_hz']:g} Hz, {m['duration_s']:.3f} s. "
           "Peaks and RMS of the raw signals (Marcu 2009 Tables 7.5-7.7); a_w, crest factor, "
           "MTVV (1 s, linear) and VDV of the ISO 2631-1 weighted signal.", "",
           "## Acceleration", "",
           "| channel | RMS m/s² | peak+ m/s² | peak− m/s² | weighting | a_w m/s² | crest "
           "| MTVV m/s² | VDV m/s^1.75 | MTVV/a_w | VDV/(a_w T^¼) | PSD peak Hz | comfort "
           "(Annex C) |",
           "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    for name, a in m["accel"].items():
        out.append(
            f"| {name} | {_num(a['rms_mps2'], '.3f')} | {_num(a['peak_pos_mps2'], '.2f')} "
            f"| {_num(a['peak_neg_mps2'], '.2f')} | {a['weighting']} "
            f"| {_num(a['wrms_mps2'], '.3f')} | {_num(a['crest_factor'], '.2f')} "
            f"| {_num(a['mtvv_mps2'], '.3f')} | {_num(a['vdv_mps175'], '.3f')} "
            f"| {_num(a['mtvv_ratio'], '.2f')} | {_num(a['vdv_ratio'], '.2f')} "
            f"| {_num(a['psd_peak_hz'], '.2f')} | {a['comfort']} |")
    if "bpost_total" in m:
        t = m["bpost_total"]
        out += ["", f"B-post vibration total value a_v (k = 1): "
                    f"{_num(t['av_mps2'], '.3f')} m/s² ({t['comfort']})."]
    out += ["", "## Relative displacement", "",
            "| channel | mean mm | RMS mm | peak+ mm | peak− mm |",
            "|---|---:|---:|---:|---:|"]
    for name, d in m["displacement"].items():
        out.append(f"| {name} | {_mm(d['mean_m'])} | {_mm(d['rms_m'])} "
                   f"| {_mm(d['peak_pos_m'])} | {_mm(d['peak_neg_m'])} |")
    out += ["", "## Dampers", "",
            f"Endstop zone |d| ≥ {1e3 * metrics.ENDSTOP_ZONE_M:g} mm; saturation "
            f"i ≥ {metrics.I_SAT_A:g} A.", "",
            "| side | bump impacts | peak bump force N | bump contact s | endstop zone s "
            "| mean current A | saturated s | current from |",
            "|---|---:|---:|---:|---:|---:|---:|---|"]
    for side, d in m["dampers"].items():
        out.append(f"| {side} | {d['bump_impacts']} | {d['bump_peak_force_n']:.0f} "
                   f"| {d['bump_contact_time_s']:.3f} | {d['endstop_time_s']:.3f} "
                   f"| {d['current_mean_a']:.3f} | {d['saturation_time_s']:.3f} "
                   f"| {d['current_source']} |")
    return "\n".join(out) + "\n"


def main(argv=None, prog="ride-metrics"):
    parser = Parser(
        prog=prog, description="Ride metrics (ISO 2631-1, Marcu 2009 Tables 7.5-7.7) of a "
                               "cabsusp trace CSV.",
        epilog="Exit status: 0 ok, 1 the output could not be written (stdout closed, a full "
               "device, a closed pipe), 2 bad usage or bad input (FILE:LINE: what).")
    parser.add_argument("trace", metavar="TRACE.csv", help="trace from cabsusp-plant run "
                                                           "--out (or the HIL)")
    fmt = parser.add_mutually_exclusive_group()
    fmt.add_argument("--json", dest="fmt", action="store_const", const="json",
                     help="print the metrics as JSON")
    fmt.add_argument("--markdown", dest="fmt", action="store_const", const="markdown",
                     help="print Markdown tables (the default)")
    args = parser.parse_args(argv)
    try:
        m = metrics.run_metrics(read_trace(args.trace))
    except TraceError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return 2
    except ValueError as e:  # a trace too short for a metric
        print(f"{prog}: {args.trace}: {e}", file=sys.stderr)
        return 2
    text = (json.dumps(_clean(m), indent=2, allow_nan=False) + "\n" if args.fmt == "json"
            else to_markdown(m))
    return 0 if write_stdout(prog, text) else 1
