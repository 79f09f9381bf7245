#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""no_ldiv_reach.py — gate_no_ldiv: no 64-bit division is reachable from the ECU task.

    no_ldiv_reach.py --objdump arm-none-eabi-objdump --elf ELF [--root ecu_tick]
                     [--indirect FUNC]...
    no_ldiv_reach.py --disasm FILE [--root ...] [--indirect FUNC]...   (objdump -d text)

Disassembles the Cortex-M4 image (`objdump -d`), builds its call graph from the direct
branches that leave a function (bl, blx, and b/b.w tail calls to another symbol) and walks
it from --root (default ecu_tick). An indirect call (blx/bx through a register other than
lr) is taken as a call to every --indirect FUNC (the HAL port's operations); one in a
reachable function with no --indirect given is a failure (the walk would be incomplete).
Fails (exit 1) if a 64-bit division helper (__aeabi_uldivmod, __aeabi_ldivmod, or libgcc's
__udivmoddi4 / __divmoddi4 behind them) is reachable, naming the call path; prints the
number of reachable functions otherwise.
Exit 2: bad usage, a missing file, or a root or --indirect name not in the image.
"""
import argparse
import collections
import re
import subprocess
import sys

FORBIDDEN = ("__aeabi_uldivmod", "__aeabi_ldivmod", "__udivmoddi4", "__divmoddi4")
FUNC = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
TARGET = re.compile(r"<([^>+]+)(?:\+0x[0-9a-f]+)?>")
REG = re.compile(r"^(r\d+|ip|sl|fp|sb)$")


def parse(text):
    """{function: set of direct callees}, {function: has an indirect call}."""
    calls = collections.defaultdict(set)
    indirect = collections.defaultdict(bool)
    cur = None
    for line in text.splitlines():
        m = FUNC.match(line)
        if m:
            cur = m.group(1)
            calls[cur]
            continue
        parts = line.split("\t")
        if cur is None or len(parts) < 3 or not parts[0].strip().endswith(":"):
            continue
        mnem = parts[2].strip()
        ops = parts[3].strip() if len(parts) > 3 else ""
        if not mnem.startswith("b") or mnem.startswith("bic") or mnem.startswith("bfi") \
                or mnem.startswith("bfc") or mnem.startswith("bkpt"):
            continue
        if mnem in ("blx", "bx") and REG.match(ops):
            indirect[cur] = True
            continue
        t = TARGET.search(ops)
        if t and t.group(1) != cur:
            calls[cur].add(t.group(1))
    return calls, indirect


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--elf")
    src.add_argument("--disasm")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--root", default="ecu_tick")
    ap.add_argument("--indirect", action="append", default=[])
    a = ap.parse_args()
    try:
        if a.elf:
            text = subprocess.run([a.objdump, "-d", a.elf], check=True, capture_output=True,
                                  text=True).stdout
        else:
            with open(a.disasm, encoding="utf-8") as f:
                text = f.read()
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"no_ldiv_reach: {a.elf or a.disasm}: cannot disassemble: {e}", file=sys.stderr)
        return 2
    calls, indirect = parse(text)
    for name in [a.root] + a.indirect:
        if name not in calls:
            print(f"no_ldiv_reach: {a.elf or a.disasm}: no function '{name}'", file=sys.stderr)
            return 2
    # Breadth first: the path found to each function is a shortest one.
    parent = {a.root: None}
    queue = collections.deque([a.root])
    failures = []
    while queue:
        f = queue.popleft()
        callees = set(calls.get(f, ()))
        if indirect[f]:
            if not a.indirect:
                failures.append(f"{f}: indirect call, no --indirect targets given")
            callees.update(a.indirect)
        for c in sorted(callees):
            if c not in parent:
                parent[c] = f
                queue.append(c)
    for bad in FORBIDDEN:
        if bad in parent:
            path = [bad]
            while parent[path[-1]] is not None:
                path.append(parent[path[-1]])
            failures.append(f"{bad} reachable: " + " -> ".join(reversed(path)))
    for msg in failures:
        print(f"no_ldiv_reach: {a.elf or a.disasm}: {msg}", file=sys.stderr)
    if failures:
        return 1
    print(f"no_ldiv_reach: {len(parent)} functions reachable from {a.root}, "
          f"no 64-bit division among them")
    return 0


if __name__ == "__main__":
    sys.exit(main())
