# SPDX-License-Identifier: Apache-2.0
"""ELF inspection: the program interpreter of a binary and the shared libraries it needs."""

import re
import struct
import subprocess

from .common import SetupError


def elf_interp(path):
    """Returns (is_elf, interpreter path or None)."""
    try:
        with open(path, "rb") as f:
            head = f.read(64)
            if len(head) < 64 or head[:4] != b"\x7fELF":
                return False, None
            is64 = head[4] == 2
            little = head[5] == 1
            end = "<" if little else ">"
            if is64:
                phoff, = struct.unpack(end + "Q", head[32:40])
                phentsize, phnum = struct.unpack(end + "HH", head[54:58])
            else:
                phoff, = struct.unpack(end + "I", head[28:32])
                phentsize, phnum = struct.unpack(end + "HH", head[42:46])
            for i in range(phnum):
                f.seek(phoff + i * phentsize)
                ph = f.read(phentsize)
                ptype, = struct.unpack(end + "I", ph[:4])
                if ptype == 3:  # PT_INTERP
                    if is64:
                        off, = struct.unpack(end + "Q", ph[8:16])
                        size, = struct.unpack(end + "Q", ph[32:40])
                    else:
                        off, = struct.unpack(end + "I", ph[4:8])
                        size, = struct.unpack(end + "I", ph[16:20])
                    f.seek(off)
                    return True, f.read(size).rstrip(b"\0").decode()
            return True, None
    except OSError:
        return False, None


def shared_libs(path):
    """Absolute paths of the shared libraries (and loader) a dynamic ELF file needs, via ldd."""
    is_elf, interp = elf_interp(path)
    if not is_elf:
        return []
    try:
        r = subprocess.run(["ldd", path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise SetupError("ldd %s: %s" % (path, e))
    out = r.stdout
    if "not a dynamic executable" in out or "statically linked" in out:
        return []
    if r.returncode != 0:
        raise SetupError("ldd %s failed:\n%s" % (path, out))
    libs = []
    for line in out.splitlines():
        line = line.strip()
        if "=> not found" in line:
            raise SetupError("%s: shared library not found on the host: %s" % (path, line))
        m = re.match(r"^\S+\s+=>\s+(/\S+)\s+\(0x", line) or re.match(r"^(/\S+)\s+\(0x", line)
        if m:
            libs.append(m.group(1))
    if interp and interp not in libs:
        libs.append(interp)
    return libs
