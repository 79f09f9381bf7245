# SPDX-License-Identifier: Apache-2.0
"""The two initramfs archives: the cached base (busybox, the CAN modules, /init from guest.sh)
and the per-run overlay (the --files, the command, its environment, the --out list)."""

import hashlib
import os
import re
import shlex
import shutil
import subprocess
import time

from .common import SetupError, log
from .cpio import Cpio
from .elf import elf_interp
from .modules import module_order, read_module

BASE_FORMAT = "vcanvm-base-3"          # bump when the base image layout changes
# The guest's /init, packed into the base image as it is.
GUEST_SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "guest.sh")


def read_guest_script():
    try:
        with open(GUEST_SCRIPT, encoding="utf-8") as f:
            return f.read()
    except OSError as e:
        raise SetupError("cannot read the guest init script: %s" % e)


def find_busybox():
    for cand in (shutil.which("busybox"), "/bin/busybox", "/usr/bin/busybox"):
        if cand and os.path.isfile(cand):
            is_elf, interp = elf_interp(cand)
            if is_elf and interp is None:
                return os.path.realpath(cand)
    raise SetupError("no statically linked busybox found: install the Debian package "
                     "busybox-static (tools/deps/install)")


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def ensure_base(cache, abi):
    kdir = os.path.join(cache, "kernel", abi)
    kmods = os.path.join(kdir, "modules")
    busybox = find_busybox()
    order = module_order(kmods)
    init_script = read_guest_script()
    key = hashlib.sha256()
    for part in (BASE_FORMAT, init_script, abi, sha256_file(busybox), repr(order)):
        key.update(part.encode())
    name = "base-%s-%s.cpio.gz" % (abi, key.hexdigest()[:16])
    path = os.path.join(cache, name)
    if os.path.isfile(path):
        return path
    t0 = time.monotonic()
    c = Cpio(ino_base=1)
    for d in ("bin", "sbin", "usr/bin", "usr/sbin", "usr/local/bin", "etc", "proc", "sys",
              "dev", "run", "var", "root", "work", "work/bin", "vcanvm", "lib/modules/vcanvm"):
        c.add_dir(d)
    c.add_dir("tmp", 0o1777)
    c.add_chardev("dev/console", 5, 1)
    c.add_chardev("dev/null", 1, 3, 0o666)
    with open(busybox, "rb") as f:
        c.add_file("bin/busybox", f.read(), 0o755)
    r = subprocess.run([busybox, "--list-full"], stdout=subprocess.PIPE, text=True)
    applets = r.stdout.split() if r.returncode == 0 else []
    if "bin/sh" not in applets:
        raise SetupError("%s --list-full gives no bin/sh" % busybox)
    for a in applets:
        if a != "bin/busybox":
            c.add_symlink(a, "/bin/busybox")
    c.add_file("etc/passwd", b"root:x:0:0:root:/work:/bin/sh\n")
    c.add_file("etc/group", b"root:x:0:\n")
    c.add_file("etc/hosts", b"127.0.0.1 localhost vcanvm\n")
    lines = []
    for i, (kind, mod) in enumerate(order):
        base = re.sub(r"\.(xz|gz|zst)$", "", os.path.basename(mod))
        fname = "%02d-%s" % (i, base)
        c.add_file("lib/modules/vcanvm/" + fname, read_module(os.path.join(kmods, mod)))
        lines.append("%s %s\n" % (kind, fname))
    c.add_file("lib/modules/vcanvm/order", "".join(lines).encode())
    c.add_file("init", init_script.encode(), 0o755)
    data = c.finish(level=6)
    tmp = path + ".tmp%d" % os.getpid()
    with open(tmp, "wb") as f:
        f.write(data)
    os.rename(tmp, path)
    for old in os.listdir(cache):
        if old.startswith("base-") and old.endswith(".cpio.gz") and old != name:
            try:
                os.unlink(os.path.join(cache, old))
            except OSError:
                pass
    log("base initramfs built: %s (%d KiB, %d modules, %.1f s)"
        % (name, len(data) // 1024, len(order), time.monotonic() - t0))
    return path


def sh_quote_words(words):
    return " ".join(shlex.quote(w) for w in words)


def build_overlay(files, command, outs, env, ifaces, txqlen, nonce, watchdog):
    c = Cpio(ino_base=1 << 20)
    for guest, host in sorted(files.items()):
        st = os.stat(host)
        with open(host, "rb") as f:
            c.add_file(guest, f.read(), st.st_mode & 0o777)
    envtxt = "VCANVM_ID=%s\nVCANVM_IFACES=%s\nVCANVM_TXQLEN=%d\nVCANVM_WATCHDOG=%d\n" % (
        nonce, shlex.quote(" ".join(ifaces)), txqlen, watchdog)
    c.add_file("vcanvm/env", envtxt.encode())
    run = ["#!/bin/sh", "export VCANVM=vm VCANVM_IFACES=%s" % shlex.quote(" ".join(ifaces))]
    for k, v in env:
        run.append("export %s=%s" % (k, shlex.quote(v)))
    run.append("exec " + sh_quote_words(command))
    c.add_file("vcanvm/run.sh", ("\n".join(run) + "\n").encode(), 0o755)
    c.add_file("vcanvm/outs", "".join(g + "\n" for g, _ in outs).encode())
    return c.finish(level=1)
