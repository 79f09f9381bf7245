# SPDX-License-Identifier: Apache-2.0
"""Section 2, m4: Cortex-M4 instructions per step, ecu-cycles.elf under qemu -icount shift=0."""
import os
import re

from ..command import ROOT, MeasurementError, need_file, run_cmd
from ..figures import repeat, same_value
from ..inputs import ADC_VECTORS
from ..markdown import Section, code, table

TITLE = "2. Cortex-M4 instructions per step (qemu-system-arm -icount shift=0)"
ECU_CYCLES_HEAD = re.compile(r"^ecu-cycles: resolution_insn=(\d+) samples=(\d+) "
                             r"control_steps=(\d+)$")
ECU_CYCLES_STEP = re.compile(r"^(sample_step|control_step|tick) median=(\d+) worst=(\d+) "
                             r"mean=(\d+(?:\.\d+)?)$")
M4_STEPS = (("sample_step", "1 kHz sample step (6 channels)"),
            ("control_step", "200 Hz control step (both sides)"),
            ("tick", "tick (one 1 kHz SysTick period: sample + control when due)"))


def parse_ecu_cycles(text, where):
    """{'head': (resolution, samples, control_steps), step: (median, worst, mean)}."""
    lines = [ln.strip() for ln in text.strip().splitlines() if ln.strip()]
    m = ECU_CYCLES_HEAD.match(lines[0]) if lines else None
    if not m:
        raise MeasurementError(f"{where}: first line is not 'ecu-cycles: resolution_insn=... "
                               f"samples=... control_steps=...': {lines[:1]}")
    res = {"head": tuple(int(g) for g in m.groups())}
    for ln in lines[1:]:
        s = ECU_CYCLES_STEP.match(ln)
        if s:
            res[s.group(1)] = (int(s.group(2)), int(s.group(3)), s.group(4))
    missing = [k for k, _ in M4_STEPS if k not in res]
    if missing:
        raise MeasurementError(f"{where}: no line for {', '.join(missing)}")
    return res


def measure(ctx):
    elf = need_file(os.path.join(ctx.m4, "tools", "bench", "ecu-cycles.elf"), "ecu-cycles.elf")
    argv = [os.path.join(ROOT, "tools", "qemu-m4-run"), elf]
    env = {"QEMU_M4_ICOUNT": "1"}
    shown = code(ctx.show(argv, ADC_VECTORS, env))
    where = ctx.show(argv)

    def run_once():
        out, _, _ = run_cmd(ctx, argv, stdin=ADC_VECTORS, env=env)
        return parse_ecu_cycles(out, where)

    first, second = repeat("m4 ecu-cycles (deterministic: 2 runs)", 2, run_once)
    resolution, samples, control_steps = first["head"]
    rows = []
    for key, label in M4_STEPS:
        a, b = first[key], second[key]
        rows.append([label] + [same_value([x, y]) for x, y in zip(a, b)]
                    + [f"{resolution} instructions", shown])
    body = table(["step", "median", "worst", "mean", "resolution", "command"], rows)
    body += ["", f"Instructions, {samples} samples and {control_steps} control steps of "
             f"`{ADC_VECTORS}`; two runs "
             + ("gave the same counts." if first == second else "differ (both shown)."),
             "Counts are per-step SysTick readings under `-icount shift=0` (1 instruction = "
             "1 ns, SysTick at 25 MHz = 40 instructions per count), so each figure is good to "
             f"one count ({resolution} instructions)."]
    return Section(TITLE, body)
