#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""no_float.py — gate_no_float: no floating point in the firmware, in source or in object.

    no_float.py --nm arm-none-eabi-nm --elf ELF [--lib LIB.a]... --src DIR...

Fails (exit 1) if
  - the Cortex-M4 ELF or a library defines or references a soft-float helper:
    __aeabi_f*, __aeabi_d*, __aeabi_[u]{i,l}2{f,d}, or libgcc's generic soft-fp names
    (__addsf3, __muldf3, __floatsisf, __fixdfsi, __extendsfdf2, ...);
  - a C source or header under a DIR has a `float` or `double` token outside comments,
    string and character literals (also catches `long double`, casts, declarations).
Exit 2: bad usage or a missing file (a missing ELF is a failure, not a pass).
"""
import argparse
import os
import re
import subprocess
import sys

FLOAT_SYM = re.compile(
    r"^(__aeabi_[fd]\w*|__aeabi_u?[il]2[fd]"
    r"|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord|pow[i]?)[sdtx]f[23]"
    r"|__(float|fix)\w*[sdtx]f\w*|__(extend|trunc)[sdtx]f[sdtx]f2)$")
WORD = re.compile(r"\b(float|double)\b")


def strip_c(text):
    """Source with comments, string and char literals blanked; newlines kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--lib", action="append", default=[])
    ap.add_argument("--src", action="append", default=[], required=True)
    a = ap.parse_args()
    bad = 0
    for path in [a.elf] + a.lib:
        if not os.path.exists(path):
            print("no_float: %s: not built (build the Cortex-M4 tree first: cmake -S . -B "
                  "build/m4 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake && "
                  "ninja -C build/m4; or set CABSUSP_M4_BUILD_DIR)" % path)
            return 2
        proc = subprocess.run([a.nm, "-A", path], capture_output=True, text=True)
        if proc.returncode != 0:
            print("no_float: %s -A %s: %s" % (a.nm, path, proc.stderr.strip()))
            return 2
        hits = []
        for line in proc.stdout.splitlines():
            f = line.split()
            if f and FLOAT_SYM.match(f[-1]):
                hits.append(line)
        for h in hits:
            print("%s: soft-float helper: %s" % (path, h))
        bad += len(hits)
        print("no_float: %s: %s" % (path, "%d soft-float symbols" % len(hits) if hits
                                    else "no soft-float helper"))
    nfiles = 0
    for d in a.src:
        for dirpath, _, names in os.walk(d):
            for name in sorted(names):
                if not name.endswith((".c", ".h")):
                    continue
                p = os.path.join(dirpath, name)
                nfiles += 1
                text = strip_c(open(p, encoding="utf-8", errors="replace").read())
                for ln, line in enumerate(text.splitlines(), 1):
                    for m in WORD.finditer(line):
                        print("%s:%d: `%s` token" % (p, ln, m.group(1)))
                        bad += 1
    print("no_float: %d C files under %s scanned" % (nfiles, ", ".join(a.src)))
    if bad:
        print("no_float: FAIL, %d floating-point uses" % bad)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
