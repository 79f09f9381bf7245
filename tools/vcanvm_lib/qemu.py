# SPDX-License-Identifier: Apache-2.0
"""The VM run: the qemu command line, starting qemu, supervising it (console, timeout) and the
verdict with the --out files."""

import io
import os
import secrets
import select
import shlex
import shutil
import signal
import subprocess
import sys
import tarfile
import tempfile
import time

from .cache import prepare_cache
from .common import PROG, RC_SETUP, RC_TIMEOUT, SetupError, log
from .console import Console
from .guestfs import collect_files
from .initramfs import build_overlay


def kvm_usable():
    if not (os.path.isdir("/sys/module/kvm_intel") or os.path.isdir("/sys/module/kvm_amd")):
        return False
    return os.access("/dev/kvm", os.R_OK | os.W_OK)


def qemu_cmd(args, kernel, initrd):
    qemu = shutil.which(args.qemu)
    if not qemu:
        raise SetupError("%s not found: install the Debian package qemu-system-x86 "
                         "(tools/deps/install)" % args.qemu)
    accel = args.accel
    if accel == "auto":
        accel = "kvm" if kvm_usable() else "tcg"
    cmd = [qemu, "-nodefaults", "-no-user-config", "-display", "none", "-monitor", "none",
           "-serial", "stdio", "-no-reboot", "-m", "%dM" % args.mem, "-smp", "1",
           "-kernel", kernel, "-initrd", initrd,
           "-append", "console=ttyS0 quiet loglevel=1 panic=-1 mitigations=off "
                      "8250.nr_uarts=1 i8042.noaux i8042.nokbd i8042.nopnp"]
    if accel == "kvm":
        cmd += ["-accel", "kvm", "-cpu", "host"]
    else:
        cmd += ["-accel", "tcg", "-cpu", "max"]
    return cmd, accel


def run_vm(args, command, outs, cache):
    t0 = time.monotonic()
    abi, base = prepare_cache(cache, args.kernel_deb)
    kboot = os.path.join(cache, "kernel", abi, "boot")
    kernel = os.path.join(kboot, "vmlinux-" + abi)
    if args.bzimage or not os.path.isfile(kernel):
        kernel = os.path.join(kboot, "vmlinuz-" + abi)
    files = collect_files(args.file)
    nonce = secrets.token_hex(6)
    overlay = build_overlay(files, command, outs, args.env, args.ifaces, args.txqueuelen, nonce,
                            int(args.timeout) + 30)
    with tempfile.TemporaryDirectory(prefix="vcanvm-run-") as tmp:
        initrd = os.path.join(tmp, "initrd.cpio.gz")
        with open(initrd, "wb") as f, open(base, "rb") as b:
            shutil.copyfileobj(b, f)
            f.write(overlay)
        cmd, accel = qemu_cmd(args, kernel, initrd)
        transcript = open(args.console_log, "wb") if args.console_log else None
        con = Console(nonce, outs, args.verbose, transcript)
        t_boot = time.monotonic()
        if args.verbose:
            log("accel=%s kernel=%s overlay=%d KiB files=%d" % (
                accel, abi, len(overlay) // 1024, len(files)))
            log(" ".join(shlex.quote(c) for c in cmd))
        try:
            p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, preexec_fn=die_with_parent)
        except OSError as e:
            raise SetupError("cannot start %s: %s" % (cmd[0], e))
        try:
            return supervise(args, p, con, t0, t_boot, accel, outs, transcript)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()


def die_with_parent():
    """preexec_fn: qemu gets SIGKILL when vcanvm dies (Linux prctl PR_SET_PDEATHSIG)."""
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)
    except Exception:  # noqa: BLE001 - best effort
        pass


def supervise(args, p, con, t0, t_boot, accel, outs, transcript):
    deadline = t_boot + args.timeout
    timed_out = False
    fds = {p.stdout.fileno(): "out", p.stderr.fileno(): "err"}
    qemu_err = b""
    while fds:
        left = deadline - time.monotonic()
        if left <= 0:
            timed_out = True
            break
        ready, _, _ = select.select(list(fds), [], [], min(left, 1.0))
        for fd in ready:
            chunk = os.read(fd, 65536)
            if not chunk:
                del fds[fd]
            elif fds[fd] == "out":
                con.feed(chunk)
            else:
                qemu_err += chunk
        if con.state == "done":
            break
    if timed_out or con.state == "done":
        # The guest powers off right after the result line; give it a moment, then kill.
        try:
            p.wait(timeout=0 if timed_out else 10)
        except subprocess.TimeoutExpired:
            pass
        if p.poll() is None:
            p.terminate()
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
    qrc = p.wait()
    con.flush()
    if transcript:
        transcript.close()
    t_end = time.monotonic()

    if timed_out:
        where = ("the command was still running" if con.state in ("cmd",)
                 else "the VM had not started the command (boot too slow or hung?)"
                 if con.state == "boot" else "after the command ended (state %s)" % con.state)
        log("TIMEOUT after %d s: %s" % (args.timeout, where))
        if con.state == "boot":
            dump_tail(con)
        return RC_TIMEOUT
    if con.setup_fail:
        log("VM setup failed: %s" % con.setup_fail)
        dump_tail(con)
        return RC_SETUP
    if con.result is None:
        log("the VM ended without a result line (qemu exit %d, console state %s)"
            % (qrc, con.state))
        if qemu_err:
            log("qemu stderr:\n" + qemu_err.decode("utf-8", "replace").rstrip())
        dump_tail(con)
        return RC_SETUP
    verdict, rc = con.result
    t_begin = con.t_begin or t_end
    log("%s rc=%d (%s, boot %.1f s, command %.1f s, total %.1f s)" % (
        "VCANVM-RESULT: " + verdict, rc, accel, t_begin - t_boot,
        (con.t_cmd_end or t_end) - t_begin, t_end - t0))
    bad_out = False
    for i, (g, h) in enumerate(outs):
        if i in con.out_missing:
            log("--out %s: no such file in the VM" % g)
            bad_out = True
        elif i not in con.out_data:
            log("--out %s: not received" % g)
            bad_out = True
        elif isinstance(con.out_data[i], Exception):
            log("--out %s: cannot decode the console transfer: %s" % (g, con.out_data[i]))
            bad_out = True
        elif isinstance(con.out_data[i], tuple):
            try:
                extract_tar(con.out_data[i][1], h)
            except (OSError, tarfile.TarError, ValueError) as e:
                log("--out %s: cannot unpack the directory into %s: %s" % (g, h, e))
                bad_out = True
        else:
            os.makedirs(os.path.dirname(os.path.abspath(h)), exist_ok=True)
            with open(h, "wb") as f:
                f.write(con.out_data[i])
    if bad_out and rc == 0:
        return RC_SETUP
    return rc


def extract_tar(data, dest):
    """Unpacks a guest directory (tar.gz) into dest: regular files and directories only."""
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tf:
        members = []
        for m in tf.getmembers():
            name = os.path.normpath(m.name)
            if name == ".":
                continue
            if name.startswith("/") or name == ".." or name.startswith("../"):
                raise ValueError("unsafe name %r" % m.name)
            if not (m.isfile() or m.isdir()):
                continue
            members.append(m)
        os.makedirs(dest, exist_ok=True)
        for m in members:
            target = os.path.join(dest, os.path.normpath(m.name))
            if m.isdir():
                os.makedirs(target, exist_ok=True)
            else:
                os.makedirs(os.path.dirname(target), exist_ok=True)
                with tf.extractfile(m) as src, open(target, "wb") as f:
                    shutil.copyfileobj(src, f)
                os.chmod(target, m.mode & 0o755 | 0o600)


def dump_tail(con):
    if con.tail:
        sys.stderr.write("%s: last console lines:\n" % PROG)
        for line in con.tail[-25:]:
            sys.stderr.write("  | " + line + "\n")
