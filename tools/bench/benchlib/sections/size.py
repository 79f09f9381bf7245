# SPDX-License-Identifier: Apache-2.0
"""Section 4, size: flash, RAM and stack of the Cortex-M4 image, tools/size-report."""
import os

from ..command import ROOT, need_file
from ..markdown import Section, demote_headings, deterministic_markdown

TITLE = "4. Flash, RAM, stack (Cortex-M4 image)"


def measure(ctx):
    need_file(os.path.join(ctx.m4, "hal", "target", "cabsusp-target.elf"), "cabsusp-target.elf")
    argv = [os.path.join(ROOT, "tools", "size-report"), ctx.m4]
    lines, note = deterministic_markdown(ctx, "size size-report", argv)
    return Section(TITLE, demote_headings(lines) + ["", note])
