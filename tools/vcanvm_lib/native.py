# SPDX-License-Identifier: Apache-2.0
"""Native mode: the host kernel has SocketCAN and vcan, so COMMAND runs on the host."""

import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time

from .common import RC_SETUP, RC_TIMEOUT, SetupError, log, run_quiet
from .guestfs import GUEST_WORK, guest_abs, parse_file_spec


def native_probe(ifaces, txqlen):
    """Returns (ok, created interfaces, reason)."""
    if not hasattr(socket, "AF_CAN"):
        return False, [], "this Python has no AF_CAN"
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        s.close()
    except OSError as e:
        return False, [], "socket(AF_CAN) fails: %s" % e
    created = []
    for i in ifaces:
        sysd = "/sys/class/net/" + i
        if not os.path.isdir(sysd):
            if os.geteuid() != 0:
                return False, created, "%s does not exist and this user cannot create it" % i
            run_quiet(["modprobe", "vcan"])
            rc, out = run_quiet(["ip", "link", "add", "dev", i, "type", "vcan"])
            if rc != 0:
                return False, created, "ip link add dev %s type vcan: %s" % (i, out.strip())
            created.append(i)
        try:
            with open(sysd + "/tx_queue_len") as f:
                cur = int(f.read())
            if cur < txqlen and os.geteuid() == 0:
                with open(sysd + "/tx_queue_len", "w") as f:
                    f.write("%d\n" % txqlen)
        except OSError:
            pass
        if os.geteuid() == 0:
            run_quiet(["ip", "link", "set", "dev", i, "up"])
        with open(sysd + "/operstate") as f:
            state = f.read().strip()
        with open(sysd + "/flags") as f:
            up = int(f.read(), 16) & 1
        if not up:
            return False, created, "%s is down (operstate %s)" % (i, state)
    return True, created, ""


def run_native(args, command, outs):
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="vcanvm-native-") as root:
        work = os.path.join(root, "work")
        os.makedirs(os.path.join(work, "bin"))

        def host_of(guest):
            g = guest_abs(guest)
            if g != GUEST_WORK and not g.startswith(GUEST_WORK + "/"):
                raise SetupError("native mode: guest path %s is outside %s; use a path "
                                 "relative to the working directory" % (guest, GUEST_WORK))
            return os.path.join(work, os.path.relpath(g, GUEST_WORK))

        for spec in args.file:
            host, guest = parse_file_spec(spec)
            dst = host_of(guest)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            if os.path.isdir(host):
                shutil.copytree(host, dst)
            else:
                shutil.copy2(host, dst)
        env = dict(os.environ)
        env["PATH"] = os.path.join(work, "bin") + os.pathsep + env.get("PATH", "")
        env["VCANVM"] = "native"
        env["VCANVM_IFACES"] = " ".join(args.ifaces)
        for k, v in args.env:
            env[k] = v
        log("native mode: the host kernel has SocketCAN and %s" % ", ".join(args.ifaces))
        try:
            p = subprocess.Popen(command, cwd=work, env=env, stdin=subprocess.DEVNULL,
                                 start_new_session=True)
        except OSError as e:
            log("cannot run %s: %s" % (command[0], e))
            return 127
        try:
            rc = p.wait(timeout=max(1, args.timeout - (time.monotonic() - t0)))
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            log("TIMEOUT after %d s: the command was still running" % args.timeout)
            return RC_TIMEOUT
        if rc < 0:
            rc = 128 - rc
        bad_out = False
        for g, h in outs:
            src = host_of(g)
            if os.path.isfile(src):
                os.makedirs(os.path.dirname(os.path.abspath(h)), exist_ok=True)
                shutil.copyfile(src, h)
            elif os.path.isdir(src):
                shutil.copytree(src, h, dirs_exist_ok=True)
            else:
                log("--out %s: no such file" % g)
                bad_out = True
        log("%s rc=%d (native, total %.1f s)" % (
            "VCANVM-RESULT: " + ("PASS" if rc == 0 else "FAIL"), rc, time.monotonic() - t0))
        if bad_out and rc == 0:
            return RC_SETUP
        return rc
