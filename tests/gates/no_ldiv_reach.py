#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""no_ldiv_reach.py — gate_no_ldiv: no 64-bit division is reachable from the 200 Hz tick.

    no_ldiv_reach.py --objdump arm-none-eabi-objdump --elf ELF
                     [--root SysTick_Handler]... [--via ecu_tick]...
    no_ldiv_reach.py --disasm FILE [--root ...] [--via ...]...   (objdump -d text)

Disassembles the Cortex-M4 image (`objdump -d`), builds its call graph and walks it from
--root (default SysTick_Handler, the interrupt that runs the ECU task; given more than
once, from each: a tick path entered in more than one place); every --via function
(default ecu_tick) must be reached, or the walk is not the one meant.

Edges: the direct branches that leave a function (bl, blx, b/b.w tail calls to another
symbol); a long-branch veneer (a function named X_veneer) leads to X and to the function
its literal word holds. An indirect branch (blx/bx through a register other than lr,
`ldr pc, [...]`, `mov pc, rX`, `ldm rX, {..., pc}` and any other write to pc except a
return: pop, `ldr pc, [sp], #4`, `ldm sp!, {..., pc}`) is taken as a call to every
address-taken function: a function whose Thumb address (odd) is stored as a word in the
image outside the vector table (a literal pool in .text, as hal_target_port_make's stores of the
HAL port's operations, or a data section). The vector table is left out: its handlers are
entered by the hardware, not by a call through a pointer.

Fails (exit 1) if a 64-bit division helper is reachable: a function whose name contains
__aeabi_uldivmod, __aeabi_ldivmod, libgcc's __udivmoddi4 / __divmoddi4 behind them or
__udivdi3 / __umoddi3 / __divdi3 / __moddi3 (so their veneers count too), naming the call
path; or if an indirect branch is reachable and no function is address-taken (the walk
would be incomplete). Prints the number of reachable functions otherwise.
Exit 2: bad usage, a missing file, or a root or --via name not in the image.
"""
import argparse
import collections
import re
import subprocess
import sys

FORBIDDEN = ("__aeabi_uldivmod", "__aeabi_ldivmod", "__udivmoddi4", "__divmoddi4",
             "__udivdi3", "__umoddi3", "__divdi3", "__moddi3")
VECTOR_SECTIONS = (".isr_vector", ".vectors")
FUNC = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
TARGET = re.compile(r"<([^>+]+)(?:\+0x[0-9a-f]+)?>")
REG = re.compile(r"^(r\d+|ip|sl|fp|sb)$")
WORD = re.compile(r"^\.word\s+0x([0-9a-f]+)")
SECTION = re.compile(r"^Disassembly of section (\S+):$")
COND = r"(?:eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?"
REG_BRANCH = re.compile(r"^(?:blx|bx)" + COND + r"(?:\.[nw])?$")
PC_DEST = re.compile(r"^pc\s*,")
RETURN_LDR = re.compile(r"^pc\s*,\s*\[sp\]\s*,\s*#4$")


def writes_pc(mnem, ops):
    """'indirect', 'return' or None for an instruction other than a b* branch."""
    base = mnem.split(".")[0]
    if base.startswith("pop"):
        return "return" if re.search(r"\bpc\b", ops) else None
    if base.startswith("ldm"):
        if re.search(r"\{[^}]*\bpc\b", ops):
            return "return" if re.match(r"^sp!?\s*,", ops) else "indirect"
        return None
    if PC_DEST.match(ops):
        if base.startswith("ldr") and RETURN_LDR.match(ops):
            return "return"
        if base in ("cmp", "cmn", "tst", "teq", "str", "strd", "push", "stm"):
            return None
        return "indirect"
    return None


def parse(text):
    """{function: direct callees}, {function: has an indirect branch}, {function: start
    address}, set of odd words stored outside the vector table."""
    calls = collections.defaultdict(set)
    indirect = collections.defaultdict(bool)
    start = {}
    words = set()
    veneer_words = collections.defaultdict(set)
    cur = None
    section = None
    for line in text.splitlines():
        m = SECTION.match(line)
        if m:
            section = m.group(1)
            continue
        m = FUNC.match(line)
        if m:
            cur = m.group(2)
            start[cur] = int(m.group(1), 16)
            calls[cur]
            continue
        parts = line.split("\t")
        if cur is None or len(parts) < 3 or not parts[0].strip().endswith(":"):
            continue
        mnem = parts[2].strip()
        ops = parts[3].strip() if len(parts) > 3 else ""
        w = WORD.match(mnem + " " + ops)
        if w:
            value = int(w.group(1), 16)
            if cur.endswith("_veneer"):
                veneer_words[cur].add(value & ~1)
            elif section not in VECTOR_SECTIONS and (value & 1):
                words.add(value & ~1)
            continue
        if cur.endswith("_veneer"):
            continue   # resolved below from its name and its literal word
        if mnem.startswith("b") and not mnem.startswith(("bic", "bfi", "bfc", "bkpt")):
            if REG_BRANCH.match(mnem) and REG.match(ops):
                indirect[cur] = True
                continue
            t = TARGET.search(ops)
            if t and t.group(1) != cur:
                calls[cur].add(t.group(1))
            continue
        if writes_pc(mnem, ops) == "indirect":
            indirect[cur] = True
    by_addr = {a: f for f, a in start.items()}
    for v in [f for f in calls if f.endswith("_veneer")]:
        target = v[: -len("_veneer")]
        if target in calls:
            calls[v].add(target)
        calls[v].update(by_addr[a] for a in veneer_words[v] if a in by_addr)
    taken = sorted({by_addr[a] for a in words if a in by_addr})
    return calls, indirect, taken


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--elf")
    src.add_argument("--disasm")
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--root", action="append", default=None)
    ap.add_argument("--via", action="append", default=None)
    a = ap.parse_args()
    via = a.via if a.via is not None else ["ecu_tick"]
    roots = a.root if a.root is not None else ["SysTick_Handler"]
    name = a.elf or a.disasm
    try:
        if a.elf:
            text = subprocess.run([a.objdump, "-d", a.elf], check=True, capture_output=True,
                                  text=True).stdout
        else:
            with open(a.disasm, encoding="utf-8") as f:
                text = f.read()
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"no_ldiv_reach: {name}: cannot disassemble: {e}", file=sys.stderr)
        return 2
    calls, indirect, taken = parse(text)
    for fn in roots + via:
        if fn not in calls:
            print(f"no_ldiv_reach: {name}: no function '{fn}'", file=sys.stderr)
            return 2
    # Breadth first: the path found to each function is a shortest one.
    parent = {r: None for r in roots}
    queue = collections.deque(roots)
    failures = []
    while queue:
        f = queue.popleft()
        callees = set(calls.get(f, ()))
        if indirect[f]:
            if not taken:
                failures.append(f"{f}: indirect branch, but no address-taken function found")
            callees.update(taken)
        for c in sorted(callees):
            if c not in parent:
                parent[c] = f
                queue.append(c)

    def path(fn):
        p = [fn]
        while parent[p[-1]] is not None:
            p.append(parent[p[-1]])
        return " -> ".join(reversed(p))

    for fn in via:
        if fn not in parent:
            failures.append(f"{fn} not reachable from {', '.join(roots)}")
    for fn in sorted(parent, key=lambda f: (path(f).count(" -> "), f)):
        if any(bad in fn for bad in FORBIDDEN):
            failures.append(f"{fn} reachable: {path(fn)}")
    for msg in failures:
        print(f"no_ldiv_reach: {name}: {msg}", file=sys.stderr)
    if failures:
        return 1
    print(f"no_ldiv_reach: {len(parent)} functions reachable from {', '.join(roots)}, no 64-bit "
          f"division among them (an indirect branch counts as a call to each of the "
          f"{len(taken)} address-taken functions: {', '.join(taken)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
