# SPDX-License-Identifier: Apache-2.0
"""tools/vcanvm's kernel-module load order (vcanvm_lib.modules): dependencies before the module
that needs them, each module once, a missing required module or a dependency cycle a
SetupError naming the chain, a missing optional module left out. The module tree is synthetic:
.ko files holding only the .modinfo strings the scan reads (name=, depends=), as in Debian's
image package, which has no modules.dep."""

import lzma
import os
import sys
import tempfile
import unittest

from vcanvm_lib import modules
from vcanvm_lib.common import SetupError


def modinfo(name, depends):
    """The bytes of a .ko as far as the scan looks: NUL-separated .modinfo strings."""
    return (b"\x7fELF\x02\x01\x01\0" + b"license=GPL\0depends=" + depends.encode() + b"\0"
            + b"retpoline=Y\0name=" + name.encode() + b"\0vermagic=6.1.0-58-amd64 SMP\0")


class Tree:
    """A temporary KMODS directory with the modules {relative path: (name, depends)}."""

    def __init__(self, mods):
        self.tmp = tempfile.TemporaryDirectory()
        self.kmods = self.tmp.name
        for rel, (name, deps) in mods.items():
            path = os.path.join(self.kmods, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            data = modinfo(name, deps)
            with open(path, "wb") as f:
                f.write(lzma.compress(data) if rel.endswith(".xz") else data)

    def __enter__(self):
        return self.kmods

    def __exit__(self, *exc):
        self.tmp.cleanup()


# Debian 12's CAN modules (linux-image-6.1.0-58-amd64) with their dependencies as its .modinfo
# gives them; plain .ko there, can-raw compressed here to take the .ko.xz path
DEBIAN_CAN = {
    "kernel/drivers/net/can/dev/can-dev.ko": ("can_dev", ""),
    "kernel/drivers/net/can/vcan.ko": ("vcan", "can-dev"),
    "kernel/drivers/net/can/vxcan.ko": ("vxcan", "can-dev"),
    "kernel/net/can/can.ko": ("can", ""),
    "kernel/net/can/can-raw.ko.xz": ("can_raw", "can"),
    "kernel/net/can/can-bcm.ko": ("can_bcm", "can"),
    "kernel/net/can/can-gw.ko": ("can_gw", "can"),
    "kernel/net/can/can-isotp.ko": ("can_isotp", "can"),
    "kernel/net/can/j1939/can-j1939.ko": ("can_j1939", "can"),
}


class ModuleOrder(unittest.TestCase):
    def test_debian_can_set(self):
        with Tree(DEBIAN_CAN) as kmods:
            order = modules.module_order(kmods)
        self.assertEqual(order, [
            ("required", "kernel/drivers/net/can/dev/can-dev.ko"),
            ("required", "kernel/net/can/can.ko"),
            ("required", "kernel/net/can/can-raw.ko.xz"),     # read through lzma
            ("required", "kernel/drivers/net/can/vcan.ko"),
            ("optional", "kernel/net/can/can-bcm.ko"),
            ("optional", "kernel/net/can/can-gw.ko"),
            ("optional", "kernel/net/can/can-isotp.ko"),
            ("optional", "kernel/net/can/j1939/can-j1939.ko"),
            ("optional", "kernel/drivers/net/can/vxcan.ko"),   # can-dev already loaded
        ])

    def test_scan_reads_modinfo_and_the_file_name_without_one(self):
        with Tree({"kernel/a/x_y.ko": ("x_y", "p_q,r")}) as kmods:
            with open(os.path.join(kmods, "kernel/a/plain_mod.ko.xz"), "wb") as f:
                f.write(lzma.compress(b"\x7fELF no modinfo here"))
            with open(os.path.join(kmods, "kernel/a/README"), "wb") as f:
                f.write(b"name=not_a_module\0")
            names, deps = modules.scan_modules(kmods)
        self.assertEqual(names, {"x-y": "kernel/a/x_y.ko", "plain-mod": "kernel/a/plain_mod.ko.xz"})
        self.assertEqual(deps, {"kernel/a/x_y.ko": ["p-q", "r"], "kernel/a/plain_mod.ko.xz": []})

    def test_dependencies_first_each_once(self):
        # a needs b and c, b needs d and c, c needs d: d c b a; e needs a (all there already)
        names = {n: n + ".ko" for n in "abcde"}
        deps = {"a.ko": ["b", "c"], "b.ko": ["d", "c"], "c.ko": ["d"], "d.ko": [], "e.ko": ["a"]}
        order = modules.load_order(names, deps, ["a"], ["e"], "K")
        self.assertEqual(order, [("required", "d.ko"), ("required", "c.ko"),
                                 ("required", "b.ko"), ("required", "a.ko"), ("optional", "e.ko")])

    def test_missing_required_module_names_the_chain(self):
        names = {"a": "a.ko", "b": "b.ko"}
        deps = {"a.ko": ["b"], "b.ko": ["gone"]}
        with self.assertRaises(SetupError) as cm:
            modules.load_order(names, deps, ["a"], [], "/cache/kernel/X/modules")
        self.assertEqual(str(cm.exception), "module gone (needed by b <- a) not in the kernel "
                                            "cache /cache/kernel/X/modules")
        with self.assertRaises(SetupError) as cm:
            modules.load_order(names, deps, ["vcan"], [], "K")
        self.assertEqual(str(cm.exception), "module vcan (needed by vcanvm) not in the kernel cache K")

    def test_missing_vcan_in_a_tree(self):
        tree = {k: v for k, v in DEBIAN_CAN.items() if v[0] != "vcan"}
        with Tree(tree) as kmods, self.assertRaises(SetupError) as cm:
            modules.module_order(kmods)
        self.assertIn("module vcan (needed by vcanvm)", str(cm.exception))

    def test_missing_optional_module_is_left_out(self):
        names = {"a": "a.ko", "o": "o.ko", "p": "p.ko"}
        deps = {"a.ko": [], "o.ko": ["gone"], "p.ko": ["a"]}
        order = modules.load_order(names, deps, ["a"], ["o", "absent", "p"], "K")
        self.assertEqual(order, [("required", "a.ko"), ("optional", "p.ko")])

    def test_cycle_is_an_error_naming_it(self):
        names = {n: n + ".ko" for n in "xabc"}
        deps = {"x.ko": ["a"], "a.ko": ["b"], "b.ko": ["c"], "c.ko": ["a"]}
        with self.assertRaises(SetupError) as cm:
            modules.load_order(names, deps, ["x"], [], "K")
        self.assertEqual(str(cm.exception), "module dependency cycle a -> b -> c -> a in the "
                                            "kernel cache K")
        with self.assertRaises(SetupError) as cm:   # a module that needs itself
            modules.load_order({"s": "s.ko"}, {"s.ko": ["s"]}, ["s"], [], "K")
        self.assertIn("cycle s -> s", str(cm.exception))
        # an optional module in a cycle is left out; the required ones still load
        order = modules.load_order({"r": "r.ko", "a": "a.ko", "b": "b.ko"},
                                   {"r.ko": [], "a.ko": ["b"], "b.ko": ["a"]}, ["r"], ["a"], "K")
        self.assertEqual(order, [("required", "r.ko")])


if __name__ == "__main__":
    sys.exit(unittest.main())
