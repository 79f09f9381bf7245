# SPDX-License-Identifier: Apache-2.0
"""The Markdown document (BENCHMARKS.md): its text from the sections, and its atomic write."""
import os

from .sections import SECTION_TITLES


def document(argv_shown, sections, pending):
    lines = ["# cabsusp benchmarks", "",
             f"Written by `{argv_shown}`. Figures are measurements, never pass/fail: timed "
             "figures are medians with their min–max; counts are deterministic and checked "
             "by a second run. Each row names its command (from the repository root; `$TMP` "
             "is a temporary directory).", ""]
    for s in sections:
        lines += [f"## {s.title}", ""] + s.body + [""]
    for name in pending:
        lines += [f"## {SECTION_TITLES[name]}", "", "(not measured yet, or the bench run "
                  "stopped before this section)", ""]
    return "\n".join(lines).rstrip() + "\n"


def write_out(path, text):
    if not path:
        return
    tmp = path + ".part"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
