# SPDX-License-Identifier: Apache-2.0
"""Markdown: cells, tables, sections, other tools' Markdown checked over two runs."""
import re

from .command import run_cmd
from .figures import repeat


def code(text):
    return f"`{text}`"


def failed(reason):
    return f"failed: {reason}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |" for row in rows]
    return lines


class Section:
    """One heading of the document: Markdown lines and the reasons of its failures."""

    def __init__(self, title, body=None, failures=None):
        self.title = title
        self.body = body or []
        self.failures = failures or []


def split_row(line):
    return line.strip().strip("|").split("|")


def add_command_column(lines, shown):
    """Append a command column to every Markdown table in lines."""
    res, in_table = [], False
    for line in lines:
        is_row = line.lstrip().startswith("|")
        if is_row and not in_table:
            res.append(line.rstrip() + " command |")
            in_table = True
            continue
        if is_row and re.match(r"^\s*\|[\s:|-]+\|\s*$", line):
            res.append(line.rstrip() + "---|")
            continue
        if is_row:
            res.append(line.rstrip() + f" {shown} |")
            continue
        in_table = False
        res.append(line)
    return res


def merge_runs(a, b):
    """Two outputs of a deterministic tool: a's lines, with 'x / y (runs differ)' in every
    table cell where b differs (both whole if their shapes differ)."""
    la, lb = a.splitlines(), b.splitlines()
    if len(la) != len(lb):
        return la + ["", "Second run (differs):", ""] + lb
    res = []
    for x, y in zip(la, lb):
        if x == y:
            res.append(x)
        elif x.lstrip().startswith("|") and len(split_row(x)) == len(split_row(y)):
            cells = [c if c == d else f" {c.strip()} / {d.strip()} (runs differ) "
                     for c, d in zip(split_row(x), split_row(y))]
            res.append("|" + "|".join(cells) + "|")
        else:
            res += [x, f"{y} (second run)"]
    return res


def demote_headings(lines, levels=1):
    res, fenced = [], False
    for line in lines:
        if line.startswith("```"):
            fenced = not fenced
        res.append("#" * levels + line if not fenced and line.startswith("#") else line)
    return res


def deterministic_markdown(ctx, label, argv):
    """Run a Markdown-printing tool twice; its lines with a command column, and a note."""
    shown = code(ctx.show(argv))
    a, b = repeat(f"{label} (deterministic: 2 runs)", 2, lambda: run_cmd(ctx, argv)[0])
    note = "Two runs gave " + ("the same output." if a == b else "different output (both shown).")
    return add_command_column(merge_runs(a.rstrip(), b.rstrip()), shown), note
