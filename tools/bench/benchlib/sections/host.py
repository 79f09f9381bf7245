# SPDX-License-Identifier: Apache-2.0
"""Section 3, host: host instructions per step, tools/bench/ecu-instructions (callgrind)."""
import os

from ..command import ROOT, need_file
from ..inputs import ADC_VECTORS
from ..markdown import Section, deterministic_markdown

TITLE = "3. Host instructions per step (callgrind)"


def measure(ctx):
    need_file(os.path.join(ctx.build, "tools", "ctl", "cabsusp-ctl"), "cabsusp-ctl")
    argv = [os.path.join(ROOT, "tools", "bench", "ecu-instructions"), ctx.build]
    lines, note = deterministic_markdown(ctx, "host ecu-instructions", argv)
    return Section(TITLE, lines + ["", "Instructions counted by callgrind on the host build "
                                   f"(x86-64) over `{ADC_VECTORS}`. " + note])
