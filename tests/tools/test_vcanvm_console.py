# SPDX-License-Identifier: Apache-2.0
"""tools/vcanvm's serial console parser (vcanvm_lib.console) and the verdict supervise() draws
from it (vcanvm_lib.qemu), on synthetic console text shaped like the guest's (guest.sh prints
the markers): a passing run, a failing command, a setup failure in the VM, a kernel panic, a
timeout, --out transfers, and lines that must not count (other ids, bad UTF-8, split reads)."""

import base64
import contextlib
import gzip
import io
import os
import subprocess
import sys
import tempfile
import time
import types
import unittest

from vcanvm_lib.common import RC_SETUP, RC_TIMEOUT
from vcanvm_lib.console import Console
from vcanvm_lib.qemu import supervise

NONCE = "a1b2c3d4e5f6"
TAG = "id=" + NONCE
BOOT = [b"SeaBIOS (version 1.16.2-debian-1.16.2-1)", b"Booting from ROM..",
        b"[    0.000000] Linux version 6.1.0-58-amd64"]


def console_text(*lines, crlf=True):
    """The console bytes of LINES as the guest's tty sends them (CR LF line ends)."""
    end = b"\r\n" if crlf else b"\n"
    return b"".join((ln.encode() if isinstance(ln, str) else ln) + end for ln in lines)


def passing_run(out_lines=("hello", "world"), rc=0):
    verdict = "PASS" if rc == 0 else "FAIL"
    return console_text(*BOOT, "VCANVM-BEGIN " + TAG, *out_lines,
                        "VCANVM-END rc=%d %s" % (rc, TAG),
                        "VCANVM-RESULT: %s rc=%d %s" % (verdict, rc, TAG),
                        "[    3.1] reboot: Power down")


def parse(data, outs=(), chunk=None):
    """Feeds DATA (in pieces of CHUNK bytes if given) to a Console; (console, stdout text)."""
    con = Console(NONCE, list(outs), False, None)
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        step = chunk or len(data) or 1
        for i in range(0, len(data), step):
            con.feed(data[i:i + step])
        con.flush()
    return con, out.getvalue()


class ConsoleParser(unittest.TestCase):
    def test_passing_run(self):
        con, out = parse(passing_run())
        self.assertEqual(con.state, "done")
        self.assertEqual(con.result, ("PASS", 0))
        self.assertEqual(con.rc, 0)
        self.assertIsNone(con.setup_fail)
        # the command's lines only, CR stripped; no boot log, no markers
        self.assertEqual(out, "hello\nworld\n")
        self.assertIsNotNone(con.t_begin)
        self.assertIsNotNone(con.t_cmd_end)

    def test_failing_command(self):
        con, out = parse(passing_run(("FAILED: frame 17 lost",), rc=3))
        self.assertEqual(con.result, ("FAIL", 3))
        self.assertEqual(con.rc, 3)
        self.assertEqual(out, "FAILED: frame 17 lost\n")

    def test_setup_failure_in_the_vm(self):
        con, out = parse(console_text(
            *BOOT, "VCANVM-SETUP-FAIL: ip link add dev lo type vcan " + TAG,
            "VCANVM-RESULT: FAIL rc=125 " + TAG))
        self.assertEqual(con.setup_fail, "ip link add dev lo type vcan")
        self.assertEqual(con.state, "done")
        self.assertEqual(out, "")

    def test_kernel_panic_gives_no_result(self):
        panic = ["[    1.2] Kernel panic - not syncing: VFS: Unable to mount root fs",
                 "[    1.2] ---[ end Kernel panic - not syncing ]---"]
        con, out = parse(console_text(*BOOT, *panic))
        self.assertEqual(con.state, "boot")
        self.assertIsNone(con.result)
        self.assertIsNone(con.setup_fail)
        self.assertEqual(out, "")
        self.assertEqual(con.tail[-2:], panic)   # what dump_tail shows the user

    def test_no_end_marker_leaves_the_command_running(self):
        con, out = parse(console_text(*BOOT, "VCANVM-BEGIN " + TAG, "still going"))
        self.assertEqual(con.state, "cmd")
        self.assertIsNone(con.result)
        self.assertIsNone(con.rc)
        self.assertEqual(out, "still going\n")

    def test_markers_of_another_run_or_without_id_do_not_count(self):
        fake = ["VCANVM-END rc=0 id=000000000000", "VCANVM-RESULT: PASS rc=0 id=000000000000",
                "VCANVM-RESULT: PASS rc=0"]
        # in the boot log: ignored; in the command's output: passed through as output
        con, _ = parse(console_text(*BOOT, *fake))
        self.assertEqual((con.state, con.result), ("boot", None))
        con, out = parse(console_text(*BOOT, "VCANVM-BEGIN " + TAG, *fake,
                                      "VCANVM-END rc=4 " + TAG, "VCANVM-RESULT: FAIL rc=4 " + TAG))
        self.assertEqual(out, "".join(f + "\n" for f in fake))
        self.assertEqual(con.result, ("FAIL", 4))

    def test_garbage_bytes_and_lf_only(self):
        garbage = [b"\xff\xfe\x00binary\x1b[0m", b"\x80\x81 not utf-8", b"", b"   "]
        con, out = parse(console_text(*BOOT, "VCANVM-BEGIN " + TAG, *garbage,
                                      "VCANVM-END rc=0 " + TAG,
                                      "VCANVM-RESULT: PASS rc=0 " + TAG, crlf=False))
        self.assertEqual(con.result, ("PASS", 0))
        want = "".join(g.decode("utf-8", "replace") + "\n" for g in garbage)
        self.assertEqual(out, want)

    def test_split_reads_parse_the_same(self):
        data = passing_run(("x" * 300, "y"))
        whole = parse(data)
        for chunk in (1, 7, 64):
            con, out = parse(data, chunk=chunk)
            self.assertEqual((con.result, con.rc, out), (whole[0].result, whole[0].rc, whole[1]))

    def test_output_without_final_newline(self):
        # `printf abc` as the command: the END marker follows on the same line
        con, out = parse(console_text(*BOOT, "VCANVM-BEGIN " + TAG,
                                      "abcVCANVM-END rc=0 " + TAG,
                                      "VCANVM-RESULT: PASS rc=0 " + TAG))
        self.assertEqual(out, "abc")
        self.assertEqual(con.rc, 0)

    def test_out_transfers(self):
        payload = bytes(range(256)) * 40
        b64 = base64.b64encode(gzip.compress(payload)).decode()
        lines76 = [b64[i:i + 76] for i in range(0, len(b64), 76)]   # busybox base64 wraps at 76
        tar_b64 = base64.b64encode(b"tar bytes").decode()
        con, _ = parse(console_text(
            *BOOT, "VCANVM-BEGIN " + TAG, "VCANVM-END rc=0 " + TAG,
            "VCANVM-OUT-BEGIN 0 " + TAG, *lines76, "VCANVM-OUT-END 0 " + TAG,
            "VCANVM-OUT-MISSING 1 " + TAG,
            "VCANVM-OUT-BEGIN 2 tar " + TAG, tar_b64, "VCANVM-OUT-END 2 " + TAG,
            "VCANVM-OUT-BEGIN 3 " + TAG, "not*base64!", "VCANVM-OUT-END 3 " + TAG,
            "VCANVM-RESULT: PASS rc=0 " + TAG))
        self.assertEqual(con.out_data[0], payload)
        self.assertEqual(con.out_missing, {1})
        self.assertEqual(con.out_data[2], ("tar", b"tar bytes"))
        self.assertIsInstance(con.out_data[3], Exception)
        self.assertEqual(con.result, ("PASS", 0))

    def test_tail_keeps_the_last_40_lines(self):
        con, _ = parse(console_text(*("line %d" % i for i in range(100))))
        self.assertEqual(con.tail, ["line %d" % i for i in range(60, 100)])


class Verdict(unittest.TestCase):
    """supervise() with a stand-in for qemu that prints a console and exits (or hangs)."""

    def verdict(self, data, timeout_s=20, hang=False, outs=()):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "console")
            with open(path, "wb") as f:
                f.write(data)
            script = "cat \"$0\"" + ("; exec sleep 60" if hang else "")
            p = subprocess.Popen(["sh", "-c", script, path], stdin=subprocess.DEVNULL,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            con = Console(NONCE, list(outs), False, None)
            err = io.StringIO()
            args = types.SimpleNamespace(timeout=timeout_s)
            try:
                with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
                    rc = supervise(args, p, con, 0.0, time.monotonic(), "tcg",
                                   list(outs), None)
            finally:
                if p.poll() is None:
                    p.kill()
                    p.wait()
                p.stdout.close()
                p.stderr.close()
        return rc, err.getvalue()

    def test_pass_and_fail_give_the_command_status(self):
        rc, err = self.verdict(passing_run())
        self.assertEqual(rc, 0)
        self.assertIn("VCANVM-RESULT: PASS rc=0 (tcg, boot", err)
        rc, err = self.verdict(passing_run(rc=7))
        self.assertEqual(rc, 7)
        self.assertIn("VCANVM-RESULT: FAIL rc=7", err)

    def test_panic_is_a_setup_failure_with_the_console_tail(self):
        rc, err = self.verdict(console_text(*BOOT, "Kernel panic - not syncing: test"))
        self.assertEqual(rc, RC_SETUP)
        self.assertIn("ended without a result line", err)
        self.assertIn("  | Kernel panic - not syncing: test", err)

    def test_setup_failure_in_the_vm(self):
        rc, err = self.verdict(console_text(*BOOT, "VCANVM-SETUP-FAIL: insmod vcan.ko " + TAG,
                                            "VCANVM-RESULT: FAIL rc=125 " + TAG))
        self.assertEqual(rc, RC_SETUP)
        self.assertIn("VM setup failed: insmod vcan.ko", err)

    def test_timeout_while_booting_and_while_running(self):
        rc, err = self.verdict(console_text(*BOOT), timeout_s=1, hang=True)
        self.assertEqual(rc, RC_TIMEOUT)
        self.assertIn("TIMEOUT after 1 s: the VM had not started the command", err)
        rc, err = self.verdict(console_text(*BOOT, "VCANVM-BEGIN " + TAG), timeout_s=1, hang=True)
        self.assertEqual(rc, RC_TIMEOUT)
        self.assertIn("TIMEOUT after 1 s: the command was still running", err)

    def test_out_file_written_and_missing_out_fails_a_passing_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            host = os.path.join(tmp, "sub", "got.bin")
            b64 = base64.b64encode(gzip.compress(b"\x00\x01log\n")).decode()
            data = console_text(*BOOT, "VCANVM-BEGIN " + TAG, "VCANVM-END rc=0 " + TAG,
                                "VCANVM-OUT-BEGIN 0 " + TAG, b64, "VCANVM-OUT-END 0 " + TAG,
                                "VCANVM-OUT-MISSING 1 " + TAG, "VCANVM-RESULT: PASS rc=0 " + TAG)
            rc, err = self.verdict(data, outs=[("/work/got.bin", host),
                                               ("/work/none", os.path.join(tmp, "none"))])
            self.assertEqual(rc, RC_SETUP)
            self.assertIn("--out /work/none: no such file in the VM", err)
            with open(host, "rb") as f:
                self.assertEqual(f.read(), b"\x00\x01log\n")


if __name__ == "__main__":
    sys.exit(unittest.main())
