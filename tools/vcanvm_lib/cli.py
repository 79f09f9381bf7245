# SPDX-License-Identifier: Apache-2.0
"""vcanvm's command line: the options, native or VM, the exit status (see tools/vcanvm.md)."""

import argparse
import os
import re
import signal
import time

from .cache import prepare_cache
from .common import RC_SETUP, SetupError, log, run_quiet
from .guestfs import guest_abs
from .native import native_probe, run_native
from .qemu import run_vm


def parse_args(argv):
    if "--" in argv:
        k = argv.index("--")
        opts, command = argv[:k], argv[k + 1:]
    else:
        opts, command = argv, []
    default_cache = os.path.join(os.environ.get("XDG_CACHE_HOME") or
                                 os.path.join(os.path.expanduser("~"), ".cache"),
                                 "cabsusp-vcanvm")
    ap = argparse.ArgumentParser(
        prog="vcanvm", usage="%(prog)s [options] -- COMMAND [ARGS...]",
        description="Run COMMAND with SocketCAN (vcan0, vcan1) in a small qemu VM booting "
                    "Debian's stock kernel. Exit status: COMMAND's, 124 on timeout, 125 on "
                    "VM/setup failure.")
    ap.add_argument("--cache", default=default_cache,
                    help="cache directory for the kernel and the base image (default %s)"
                         % default_cache)
    ap.add_argument("--timeout", type=float, default=300,
                    help="seconds for boot + command + power-off (default 300)")
    ap.add_argument("--file", action="append", default=[], metavar="HOST[:GUEST]",
                    help="copy a file or directory into the VM (default guest path "
                         "/work/bin/NAME, on PATH, for a file, /work/NAME for a directory; "
                         "relative guest paths are under /work); "
                         "ELF binaries get their shared libraries and loader")
    ap.add_argument("--out", action="append", default=[], metavar="GUEST:HOST",
                    help="bring a file or directory back from the VM (relative guest paths "
                         "are under /work); sent gzip+base64 over the serial console")
    ap.add_argument("--env", action="append", default=[], metavar="NAME=VALUE",
                    help="set an environment variable for COMMAND")
    ap.add_argument("--native-ok", action="store_true",
                    help="if the host kernel has AF_CAN and vcan, run COMMAND on the host")
    ap.add_argument("--mem", type=int, default=256, help="guest RAM in MiB (default 256)")
    ap.add_argument("--txqueuelen", type=int, default=1000,
                    help="txqueuelen of the vcan interfaces (default 1000)")
    ap.add_argument("--ifaces", default="vcan0,vcan1",
                    help="comma-separated vcan interfaces to create (default vcan0,vcan1)")
    ap.add_argument("--accel", choices=("auto", "tcg", "kvm"),
                    default=os.environ.get("VCANVM_ACCEL", "auto"),
                    help="auto: KVM only if kvm_intel/kvm_amd is loaded, else TCG")
    ap.add_argument("--qemu", default="qemu-system-x86_64", help=argparse.SUPPRESS)
    ap.add_argument("--kernel-deb", metavar="FILE",
                    help="use this linux-image-*-amd64 .deb instead of apt-get download")
    ap.add_argument("--bzimage", action="store_true",
                    help="boot the compressed bzImage instead of the unpacked vmlinux (PVH)")
    ap.add_argument("--prepare", action="store_true",
                    help="only fetch the kernel and build the base image")
    ap.add_argument("--console-log", metavar="FILE", help="write the whole serial console here")
    ap.add_argument("-v", "--verbose", action="store_true", help="show the boot log on stderr")
    args = ap.parse_args(opts)
    args.ifaces = [i for i in args.ifaces.split(",") if i]
    env = []
    for e in args.env:
        if "=" not in e or not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", e.split("=", 1)[0]):
            ap.error("--env %s: expected NAME=VALUE" % e)
        env.append(tuple(e.split("=", 1)))
    args.env = env
    outs = []
    for o in args.out:
        if ":" not in o:
            ap.error("--out %s: expected GUESTPATH:HOSTPATH" % o)
        g, h = o.split(":", 1)
        outs.append((guest_abs(g), os.path.abspath(h)))
    if not command and not args.prepare:
        ap.error("no COMMAND (put it after --)")
    for i in args.ifaces:
        if not re.match(r"^[A-Za-z0-9_.-]{1,15}$", i):
            ap.error("--ifaces: bad interface name %r" % i)
    return args, command, outs


def main(argv):
    args, command, outs = parse_args(argv)
    cache = os.path.abspath(args.cache)
    try:
        if args.native_ok:
            ok, created, why = native_probe(args.ifaces, args.txqueuelen)
            try:
                if ok and not command:
                    log("native mode: the host kernel has SocketCAN and %s; nothing to prepare"
                        % ", ".join(args.ifaces))
                    return 0
                if ok:
                    return run_native(args, command, outs)
            finally:
                for i in created:
                    run_quiet(["ip", "link", "del", "dev", i])
            if args.verbose:
                log("not native (%s): using the VM" % why)
        if args.prepare:
            t0 = time.monotonic()
            abi, base = prepare_cache(cache, args.kernel_deb)
            log("cache ready in %s: kernel %s, %s (%.1f s)"
                % (cache, abi, os.path.basename(base), time.monotonic() - t0))
            if not command:
                return 0
        return run_vm(args, command, outs, cache)
    except SetupError as e:
        log("setup failure: %s" % e)
        return RC_SETUP
    except KeyboardInterrupt:
        log("interrupted")
        return 130
    except Terminated as e:
        log("terminated by signal %d" % e.signum)
        return 128 + e.signum


class Terminated(Exception):
    def __init__(self, signum):
        Exception.__init__(self, signum)
        self.signum = signum


def on_signal(signum, frame):
    raise Terminated(signum)


def run(argv):
    """The entry point of tools/vcanvm: SIGTERM/SIGHUP end the run (and qemu) cleanly."""
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGHUP, on_signal)
    return main(argv)
