# SPDX-License-Identifier: Apache-2.0
"""tools/vcanvm's cpio writer (vcanvm_lib.cpio): the gzip'd newc archive read back by a reader
written here from the format (header "070701" and 13 eight-digit hex fields, name and data
each padded to 4 bytes, "TRAILER!!!" last) and unpacked by busybox's cpio (busybox-static is
a vcanvm dependency)."""

import gzip
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest

from vcanvm_lib.cpio import Cpio

FIELDS = ("ino", "mode", "uid", "gid", "nlink", "mtime", "filesize", "devmajor", "devminor",
          "rdevmajor", "rdevminor", "namesize", "check")


def read_newc(raw):
    """[(name, {field: value}, data)] of a newc archive up to and including the trailer."""
    out, pos = [], 0
    while True:
        if raw[pos:pos + 6] != b"070701":
            raise ValueError("bad magic at %d" % pos)
        hdr = {f: int(raw[pos + 6 + 8 * i:pos + 14 + 8 * i], 16) for i, f in enumerate(FIELDS)}
        name_end = pos + 110 + hdr["namesize"]
        name = raw[pos + 110:name_end]
        if not name.endswith(b"\0"):
            raise ValueError("name not NUL-terminated at %d" % pos)
        data_at = (name_end + 3) // 4 * 4
        data = raw[data_at:data_at + hdr["filesize"]]
        out.append((name[:-1].decode(), hdr, data))
        pos = (data_at + hdr["filesize"] + 3) // 4 * 4
        if name == b"TRAILER!!!\0":
            return out, pos


def sample(ino_base=1):
    c = Cpio(ino_base=ino_base)
    c.add_dir("bin")
    c.add_dir("tmp", 0o1777)
    c.add_chardev("dev/console", 5, 1)
    c.add_file("/usr/lib/x/libq.so", b"12345", 0o755)     # parents usr, usr/lib, usr/lib/x
    c.add_file("usr/lib/x/empty", b"")
    c.add_symlink("bin/sh", "/bin/busybox")
    c.add_file("etc/hosts", b"127.0.0.1 localhost\n")
    return c


class CpioWriter(unittest.TestCase):
    def test_entries_read_back(self):
        gz = sample(ino_base=100).finish()
        raw = gzip.decompress(gz)
        entries, end = read_newc(raw)
        names = [e[0] for e in entries]
        self.assertEqual(names, ["bin", "tmp", "dev", "dev/console", "usr", "usr/lib", "usr/lib/x",
                                 "usr/lib/x/libq.so", "usr/lib/x/empty", "bin/sh", "etc",
                                 "etc/hosts", "TRAILER!!!"])
        by = {n: (h, d) for n, h, d in entries}
        self.assertEqual([h["ino"] for _, h, _ in entries], list(range(100, 113)))
        self.assertEqual(by["bin"][0]["mode"], stat.S_IFDIR | 0o755)
        self.assertEqual(by["bin"][0]["nlink"], 2)
        self.assertEqual(by["tmp"][0]["mode"], stat.S_IFDIR | 0o1777)
        h = by["dev/console"][0]
        self.assertEqual((h["mode"], h["rdevmajor"], h["rdevminor"]), (stat.S_IFCHR | 0o600, 5, 1))
        self.assertEqual(by["usr/lib/x/libq.so"], (by["usr/lib/x/libq.so"][0], b"12345"))
        self.assertEqual(by["usr/lib/x/libq.so"][0]["mode"], stat.S_IFREG | 0o755)
        self.assertEqual(by["usr/lib/x/empty"][0]["filesize"], 0)
        self.assertEqual(by["usr/lib/x/empty"][0]["mode"], stat.S_IFREG | 0o644)
        self.assertEqual(by["bin/sh"][0]["mode"], stat.S_IFLNK | 0o777)
        self.assertEqual(by["bin/sh"][1], b"/bin/busybox")
        self.assertEqual(by["etc/hosts"][1], b"127.0.0.1 localhost\n")
        for n, h, _ in entries:   # owner root, no time stamps: the same inputs, the same bytes
            self.assertEqual((h["uid"], h["gid"], h["mtime"], h["check"]), (0, 0, 0, 0), n)
        # padded with NULs to a 512-byte block, nothing after it
        self.assertEqual(len(raw) % 512, 0)
        self.assertEqual(raw[end:], b"\0" * (len(raw) - end))

    def test_deterministic_and_concatenable(self):
        a, b = sample().finish(level=6), sample().finish(level=6)
        self.assertEqual(a, b)
        self.assertEqual(a[4:8], b"\0\0\0\0")            # gzip MTIME 0
        self.assertEqual(sample().finish(level=1), sample().finish(level=1))
        # base + overlay: the kernel reads concatenated gzip members in order
        over = Cpio(ino_base=1 << 20)
        over.add_file("vcanvm/run.sh", b"#!/bin/sh\n", 0o755)
        raw = gzip.decompress(a + over.finish(level=1))
        first, end = read_newc(raw)
        rest = raw[end:].lstrip(b"\0")
        second, _ = read_newc(rest)
        self.assertEqual([e[0] for e in second], ["vcanvm", "vcanvm/run.sh", "TRAILER!!!"])
        self.assertEqual(second[0][1]["ino"], 1 << 20)

    def test_parent_directories_once(self):
        c = Cpio()
        c.add_file("a/b/one", b"1")
        c.add_file("a/b/two", b"2")
        c.add_dir("a/b")
        entries, _ = read_newc(gzip.decompress(c.finish()))
        self.assertEqual([e[0] for e in entries], ["a", "a/b", "a/b/one", "a/b/two", "TRAILER!!!"])

    def test_busybox_cpio_unpacks_it(self):
        busybox = shutil.which("busybox")
        self.assertIsNotNone(busybox, "busybox not found (Debian package busybox-static)")
        c = Cpio()
        c.add_file("bin/tool", b"\x7fELF\x00\xff" * 3, 0o755)
        c.add_file("etc/passwd", b"root:x:0:0:root:/work:/bin/sh\n")
        c.add_symlink("bin/sh", "tool")
        c.add_dir("work/bin")
        with tempfile.TemporaryDirectory() as tmp:
            r = subprocess.run([busybox, "cpio", "-i", "-d"], input=gzip.decompress(c.finish()),
                               cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            self.assertEqual(r.returncode, 0, r.stderr.decode())
            with open(os.path.join(tmp, "bin/tool"), "rb") as f:
                self.assertEqual(f.read(), b"\x7fELF\x00\xff" * 3)
            self.assertEqual(stat.S_IMODE(os.stat(os.path.join(tmp, "bin/tool")).st_mode), 0o755)
            with open(os.path.join(tmp, "etc/passwd"), "rb") as f:
                self.assertEqual(f.read(), b"root:x:0:0:root:/work:/bin/sh\n")
            self.assertEqual(os.readlink(os.path.join(tmp, "bin/sh")), "tool")
            self.assertTrue(os.path.isdir(os.path.join(tmp, "work/bin")))


if __name__ == "__main__":
    sys.exit(unittest.main())
