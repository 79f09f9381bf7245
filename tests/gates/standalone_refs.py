#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""standalone_refs.py — gate_standalone: the repository stands alone.

No file may send its reader to a document the repository does not contain: a design card
outside it (DESIGN.md, a path into ../shared), "the seed" (an undefined name for Marcu
(2009); cite "Marcu (2009)" with chapter/table/equation, or docs/design.md §N), or an
issue number of a tracker the clone does not have ("issue 4"). Every tracked text file is
read (tests/gates/repo_files.py); each hit is printed as FILE:LINE: what: the line.

"the seeds" (random road seeds) and libFuzzer's "seed corpus" are other words and do not
match.

usage: standalone_refs.py [--root DIR]
exit status: 0 no hit, 1 hits (listed on stdout), 2 bad usage.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from repo_files import read_text, repo_files, run_gate  # noqa: E402

PATTERNS = [
    (re.compile(r"\.\./shared\b|\bshared/(?:seed|DESIGN|STYLE)"), "a path outside the repository"),
    (re.compile(r"\bDESIGN\.md\b|\bDESIGN §"), "the design card outside the repository (docs/design.md §N)"),
    (re.compile(r"\bthe seed\b(?!\s+corp)", re.IGNORECASE), '"the seed" (cite Marcu (2009) or docs/design.md)'),
    (re.compile(r"\b[Ii]ssue\s+#?[0-9]+"), "an issue number (say what is meant)"),
]

# The checker and its test name the patterns themselves.
SELF = {"tests/gates/standalone_refs.py", "tests/gates/test_source_gates.py"}


def scan(root):
    hits = []
    for rel in repo_files(root):
        if rel in SELF:
            continue
        lines = read_text(root, rel)
        if lines is None:
            continue
        for n, line in enumerate(lines, 1):
            for rx, what in PATTERNS:
                if rx.search(line):
                    hits.append(f"{rel}:{n}: {what}: {line.strip()}")
    return hits


def check(root):
    hits = scan(root)
    return hits, f"{len(hits)} reference(s) to documents outside the repository"


if __name__ == "__main__":
    sys.exit(run_gate(__doc__, check))
