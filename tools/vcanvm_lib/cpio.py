# SPDX-License-Identifier: Apache-2.0
"""cpio (newc) writer: the initramfs archives are written here, so no cpio tool is needed."""

import gzip
import io
import stat


class Cpio:
    def __init__(self, ino_base=1):
        self.buf = io.BytesIO()
        self.ino = ino_base
        self.dirs = set()
        self.names = set()

    def _entry(self, name, mode, data=b"", nlink=1, rdev=(0, 0)):
        name = name.lstrip("/")
        nameb = name.encode() + b"\0"
        hdr = "070701" + "".join("%08X" % v for v in (
            self.ino, mode, 0, 0, nlink, 0, len(data), 0, 0, rdev[0], rdev[1], len(nameb), 0))
        self.ino += 1
        out = self.buf
        out.write(hdr.encode())
        out.write(nameb)
        out.write(b"\0" * ((4 - (110 + len(nameb)) % 4) % 4))
        out.write(data)
        out.write(b"\0" * ((4 - len(data) % 4) % 4))

    def _parents(self, path):
        parts = path.strip("/").split("/")[:-1]
        cur = ""
        for p in parts:
            cur += "/" + p
            if cur not in self.dirs:
                self.dirs.add(cur)
                self._entry(cur, stat.S_IFDIR | 0o755, nlink=2)

    def add_dir(self, path, mode=0o755):
        path = "/" + path.strip("/")
        self._parents(path)
        if path not in self.dirs:
            self.dirs.add(path)
            self._entry(path, stat.S_IFDIR | mode, nlink=2)

    def add_file(self, path, data, mode=0o644):
        path = "/" + path.strip("/")
        self._parents(path)
        self.names.add(path)
        self._entry(path, stat.S_IFREG | (mode & 0o7777), data)

    def add_symlink(self, path, target):
        path = "/" + path.strip("/")
        self._parents(path)
        self.names.add(path)
        self._entry(path, stat.S_IFLNK | 0o777, target.encode())

    def add_chardev(self, path, major, minor, mode=0o600):
        path = "/" + path.strip("/")
        self._parents(path)
        self._entry(path, stat.S_IFCHR | mode, rdev=(major, minor))

    def finish(self, level=6):
        self._entry("TRAILER!!!", 0, nlink=1)
        raw = self.buf.getvalue()
        raw += b"\0" * ((512 - len(raw) % 512) % 512)
        return gzip.compress(raw, compresslevel=level, mtime=0)
