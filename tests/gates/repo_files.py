# SPDX-License-Identifier: Apache-2.0
"""repo_files.py — the files of the repository that the source gates read.

In a git checkout: the tracked files and the untracked ones git does not ignore (so a new
file is checked before it is committed). Elsewhere (a source tarball): every file below
the root except build/, report/, .git and __pycache__. Paths are relative, with '/'.
"""
import argparse
import os
import subprocess
import sys

WALK_SKIP = {"build", "report", ".git", "__pycache__"}


def repo_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others",
                              "--exclude-standard"], check=True, capture_output=True).stdout
        names = sorted({n for n in out.decode("utf-8", "surrogateescape").split("\0") if n})
        return [n for n in names if os.path.isfile(os.path.join(root, n))]
    except (OSError, subprocess.CalledProcessError):
        pass
    names = []
    for top, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in WALK_SKIP)
        for f in files:
            names.append(os.path.relpath(os.path.join(top, f), root).replace(os.sep, "/"))
    return sorted(names)


def read_text(root, rel):
    """The file's lines, or None for a binary file (a NUL byte)."""
    with open(os.path.join(root, rel), "rb") as f:
        data = f.read()
    if b"\0" in data:
        return None
    return data.decode("utf-8", "replace").splitlines()


def run_gate(doc, check, argv=None):
    """The source gates' command line: [--root DIR] (default: this checkout). check(root)
    returns (problems, summary); each problem is printed on its own line, then the summary.
    Exit status 0 no problem, 1 problems, 2 bad usage (a root that is not a directory)."""
    prog = doc.split(" ", 1)[0].removesuffix(".py")
    ap = argparse.ArgumentParser(prog=prog, description=doc.splitlines()[0])
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))), help="repository root (default: this checkout)")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.root):
        print(f"{prog}: {a.root}: not a directory", file=sys.stderr)
        return 2
    problems, summary = check(a.root)
    for line in problems:
        print(line)
    print(f"{prog}: {summary}")
    return 1 if problems else 0
