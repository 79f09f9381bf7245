# SPDX-License-Identifier: Apache-2.0
"""Debian's stock kernel: resolve the package, download it, unpack the kernel and the CAN modules
into the cache, and unpack the ELF vmlinux from the bzImage for a PVH boot."""

import gzip
import io
import lzma
import os
import re
import struct
import shutil
import tempfile
import time

from .common import SetupError, log, run_quiet


def apt_update():
    cmd = ["apt-get", "update", "-q"]
    if os.geteuid() != 0:
        if not shutil.which("sudo"):
            raise SetupError("the apt package lists are missing and this user cannot run "
                             "`apt-get update` (not root, no sudo): run it once as root")
        cmd = ["sudo", "-n"] + cmd
    log("running %s (the apt lists lack the kernel package)" % " ".join(cmd))
    rc, out = run_quiet(cmd)
    if rc != 0:
        raise SetupError("%s failed:\n%s" % (" ".join(cmd), out))


def resolve_kernel_package():
    """linux-image-<abi>-amd64 that Debian's linux-image-amd64 currently depends on."""
    for attempt in (0, 1):
        rc, out = run_quiet(["apt-cache", "depends", "linux-image-amd64"])
        if rc == 127:
            raise SetupError("apt-cache not found: this host is not Debian-like; "
                             "pass --kernel-deb FILE (a Debian linux-image-*-amd64 .deb)")
        cands = re.findall(r"Depends:\s*<?(linux-image-[0-9][^\s>]*-amd64)>?\s*$", out, re.M)
        if rc == 0 and cands:
            return cands[0]
        if attempt == 0:
            apt_update()
    raise SetupError("cannot resolve the kernel package from `apt-cache depends "
                     "linux-image-amd64`:\n%s" % out)


def download_kernel_deb(pkg, dldir):
    for attempt in (0, 1):
        for f in os.listdir(dldir):
            os.unlink(os.path.join(dldir, f))
        rc, out = run_quiet(["apt-get", "download", "-q", pkg], cwd=dldir)
        debs = [f for f in os.listdir(dldir) if f.endswith(".deb")]
        if rc == 0 and debs:
            return os.path.join(dldir, debs[0])
        if attempt == 0:
            log("apt-get download %s failed, updating the lists and retrying:\n%s"
                % (pkg, out.strip()))
            apt_update()
    raise SetupError("apt-get download %s failed:\n%s" % (pkg, out))


def modules_dir(root):
    for base in ("lib/modules", "usr/lib/modules"):
        d = os.path.join(root, base)
        if os.path.isdir(d):
            vers = sorted(os.listdir(d))
            if vers:
                return os.path.join(d, vers[-1]), vers[-1]
    raise SetupError("no lib/modules/<version> in %s" % root)


def unpack_kernel(deb, kroot_parent):
    """dpkg-deb -x the image package, keep vmlinuz, the CAN modules and the module indexes."""
    stage = tempfile.mkdtemp(prefix="unpack-", dir=kroot_parent)
    try:
        rc, out = run_quiet(["dpkg-deb", "-x", deb, stage])
        if rc != 0:
            raise SetupError("dpkg-deb -x %s failed:\n%s" % (deb, out))
        moddir, abi = modules_dir(stage)
        vmlinuz = os.path.join(stage, "boot", "vmlinuz-" + abi)
        if not os.path.isfile(vmlinuz):
            raise SetupError("no boot/vmlinuz-%s in %s" % (abi, deb))
        final = os.path.join(kroot_parent, abi)
        keep = os.path.join(kroot_parent, "keep-" + os.path.basename(stage))
        os.makedirs(os.path.join(keep, "boot"))
        shutil.copy2(vmlinuz, os.path.join(keep, "boot"))
        cfg = os.path.join(stage, "boot", "config-" + abi)
        if os.path.isfile(cfg):
            shutil.copy2(cfg, os.path.join(keep, "boot"))
        kmods = os.path.join(keep, "modules")
        os.makedirs(kmods)
        for f in os.listdir(moddir):
            if f.startswith("modules.") and os.path.isfile(os.path.join(moddir, f)):
                shutil.copy2(os.path.join(moddir, f), kmods)
        for sub in ("kernel/net/can", "kernel/drivers/net/can"):
            src = os.path.join(moddir, sub)
            if os.path.isdir(src):
                shutil.copytree(src, os.path.join(kmods, sub))
        rc, ver = run_quiet(["dpkg-deb", "-f", deb, "Package", "Version"])
        with open(os.path.join(keep, "PACKAGE"), "w") as f:
            f.write(ver)
        with open(os.path.join(keep, "ABI"), "w") as f:
            f.write(abi + "\n")
        if os.path.exists(final):
            shutil.rmtree(final)
        os.rename(keep, final)
        return abi
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def extract_vmlinux(kdir, abi):
    """Unpacks the ELF vmlinux from the bzImage so qemu can boot it through its PVH entry.

    Debian's bzImage is XZ-compressed and its decompressor takes ~5 s under TCG; qemu loads
    the uncompressed ELF directly (CONFIG_PVH=y), which cuts a boot from ~6 s to ~2 s.
    Returns the path, or None when the kernel is not suitable (then the bzImage is booted)."""
    out = os.path.join(kdir, "boot", "vmlinux-" + abi)
    if os.path.isfile(out):
        return out
    cfg = os.path.join(kdir, "boot", "config-" + abi)
    try:
        with open(cfg) as f:
            if "CONFIG_PVH=y" not in f.read().split("\n"):
                return None
        with open(os.path.join(kdir, "boot", "vmlinuz-" + abi), "rb") as f:
            bz = f.read()
        if bz[0x202:0x206] != b"HdrS":
            return None
        setup_sects = bz[0x1f1] or 4
        off, length = struct.unpack("<II", bz[0x248:0x250])
        pm = (setup_sects + 1) * 512
        payload = bz[pm + off:pm + off + length]
        if payload[:6] == b"\xfd7zXZ\x00":
            elf = lzma.LZMADecompressor(format=lzma.FORMAT_XZ).decompress(payload)
        elif payload[:2] == b"\x1f\x8b":
            elf = gzip.GzipFile(fileobj=io.BytesIO(payload)).read()
        else:
            return None
    except (OSError, lzma.LZMAError, EOFError, ValueError):
        return None
    if elf[:4] != b"\x7fELF":
        return None
    tmp = out + ".tmp%d" % os.getpid()
    with open(tmp, "wb") as f:
        f.write(elf)
    os.rename(tmp, out)
    return out


def cached_kernels(kroot):
    if not os.path.isdir(kroot):
        return []
    out = []
    for d in os.listdir(kroot):
        if os.path.isfile(os.path.join(kroot, d, "ABI")):
            out.append(d)
    def key(v):
        return [int(x) if x.isdigit() else x for x in re.split(r"[.-]", v)]
    return sorted(out, key=key)


def ensure_kernel(cache, kernel_deb=None):
    kroot = os.path.join(cache, "kernel")
    os.makedirs(kroot, exist_ok=True)
    if kernel_deb:
        rc, out = run_quiet(["dpkg-deb", "-f", kernel_deb, "Package"])
        if rc != 0:
            raise SetupError("--kernel-deb %s: not a Debian package:\n%s" % (kernel_deb, out))
        m = re.match(r"linux-image-(\S+?)(-unsigned)?$", out.strip())
        abi = m.group(1) if m else None
        if abi and abi in cached_kernels(kroot):
            return abi
        log("unpacking %s" % kernel_deb)
        return unpack_kernel(kernel_deb, kroot)
    have = cached_kernels(kroot)
    if have:
        return have[-1]
    t0 = time.monotonic()
    pkg = resolve_kernel_package()
    log("first run: downloading %s with apt-get download into %s" % (pkg, kroot))
    dldir = tempfile.mkdtemp(prefix="dl-", dir=kroot)
    try:
        deb = download_kernel_deb(pkg, dldir)
        t1 = time.monotonic()
        abi = unpack_kernel(deb, kroot)
    finally:
        shutil.rmtree(dldir, ignore_errors=True)
    log("kernel %s cached (download %.1f s, unpack %.1f s)"
        % (abi, t1 - t0, time.monotonic() - t1))
    return abi
