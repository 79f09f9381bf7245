# SPDX-License-Identifier: Apache-2.0
"""The kernel modules the guest loads, in load order (dependencies first)."""

import gzip
import lzma
import os
import re
import subprocess

from .common import SetupError

REQUIRED_MODULES = ["can-dev", "can", "can-raw", "vcan"]
OPTIONAL_MODULES = ["can-bcm", "can-gw", "can-isotp", "can-j1939", "vxcan"]


def read_module(path):
    with open(path, "rb") as f:
        data = f.read()
    if path.endswith(".xz"):
        return lzma.decompress(data)
    if path.endswith(".gz"):
        return gzip.decompress(data)
    if path.endswith(".zst"):
        r = subprocess.run(["zstd", "-dc", path], stdout=subprocess.PIPE)
        if r.returncode != 0:
            raise SetupError("zstd -dc %s failed (install zstd)" % path)
        return r.stdout
    return data


def module_order(kmods):
    """[(required|optional, relative path)] in load order, dependencies first, of the CAN
    modules in the kernel cache's modules directory KMODS."""
    names, deps = scan_modules(kmods)
    return load_order(names, deps, REQUIRED_MODULES, OPTIONAL_MODULES, kmods)


def scan_modules(kmods):
    """({module name: relative path}, {relative path: [names it depends on]}) of the .ko files
    under KMODS/kernel; names with "-" for "_", as modprobe treats them.

    Debian's image package ships no modules.dep (depmod runs at install time), so the
    dependencies come from each module's .modinfo "depends=" string."""
    names = {}
    deps = {}
    for dp, dns, fns in os.walk(os.path.join(kmods, "kernel")):
        for fn in fns:
            if not re.search(r"\.ko(\.(xz|gz|zst))?$", fn):
                continue
            rel = os.path.relpath(os.path.join(dp, fn), kmods)
            data = read_module(os.path.join(kmods, rel))
            m = re.search(rb"(?:^|\0)name=([^\0]+)\0", data)
            name = (m.group(1).decode() if m else re.sub(r"\.ko.*$", "", fn)).replace("_", "-")
            m = re.search(rb"(?:^|\0)depends=([^\0]*)\0", data)
            names[name] = rel
            deps[rel] = [d.replace("_", "-") for d in
                         (m.group(1).decode().split(",") if m and m.group(1) else [])]
    return names, deps


def load_order(names, deps, required, optional, where):
    """[(required|optional, path)]: each module after its dependencies, each once. A required
    module that is missing (or needs a missing one) or a dependency cycle is a SetupError
    naming the chain; an optional one is left out with what it alone needed."""
    order = []
    seen = set()

    def visit(name, kind, chain):
        if name not in names:
            raise SetupError("module %s (needed by %s) not in the kernel cache %s"
                             % (name, " <- ".join(chain) or "vcanvm", where))
        if name in chain:
            cycle = list(reversed(chain[:chain.index(name) + 1])) + [name]
            raise SetupError("module dependency cycle %s in the kernel cache %s"
                             % (" -> ".join(cycle), where))
        rel = names[name]
        if rel in seen:
            return
        seen.add(rel)
        for d in deps[rel]:
            visit(d, kind, [name] + chain)
        order.append((kind, rel))

    for n in required:
        visit(n, "required", [])
    for n in optional:
        try:
            visit(n, "optional", [])
        except SetupError:
            pass
    return order
