# SPDX-License-Identifier: Apache-2.0
"""The serial console parser: boot log, command output, --out transfers, the result line."""

import base64
import gzip
import re
import sys
import time


class Console:
    """Parses the serial console: boot log, command output, output files, the result line."""

    def __init__(self, nonce, outs, verbose, transcript):
        self.nonce = nonce
        self.outs = outs
        self.verbose = verbose
        self.transcript = transcript
        self.state = "boot"
        self.tail = []
        self.rc = None
        self.result = None
        self.setup_fail = None
        self.out_idx = None
        self.out_tar = False
        self.out_lines = []
        self.out_data = {}
        self.out_missing = set()
        self.t_begin = None
        self.t_cmd_end = None
        self.pending = b""

    def _tail(self, line):
        self.tail.append(line)
        if len(self.tail) > 40:
            del self.tail[0]

    def feed(self, data):
        if self.transcript:
            self.transcript.write(data)
        self.pending += data
        while b"\n" in self.pending:
            raw, self.pending = self.pending.split(b"\n", 1)
            self.line(raw.decode("utf-8", "replace").rstrip("\r"))

    def flush(self):
        if self.pending:
            raw, self.pending = self.pending, b""
            self.line(raw.decode("utf-8", "replace").rstrip("\r"), partial=True)

    def line(self, line, partial=False):
        tag = "id=" + self.nonce
        self._tail(line)
        if self.state == "boot":
            if self.verbose:
                sys.stderr.write("[vm] " + line + "\n")
            if line.startswith("VCANVM-SETUP-FAIL:") and line.endswith(tag):
                self.setup_fail = line[len("VCANVM-SETUP-FAIL:"):-len(tag)].strip()
            elif line.startswith("VCANVM-RESULT:") and line.endswith(tag):
                self.state = "done"
            elif line == "VCANVM-BEGIN " + tag:
                self.state = "cmd"
                self.t_begin = time.monotonic()
            return
        if self.state == "cmd":
            m = re.search(r"VCANVM-END rc=(\d+) " + re.escape(tag) + "$", line)
            if m:
                pre = line[:m.start()]
                if pre:
                    sys.stdout.write(pre)
                sys.stdout.flush()
                self.rc = int(m.group(1))
                self.t_cmd_end = time.monotonic()
                self.state = "post"
                return
            sys.stdout.write(line + ("" if partial else "\n"))
            sys.stdout.flush()
            return
        if self.state == "post":
            m = re.match(r"VCANVM-OUT-BEGIN (\d+) (tar )?" + re.escape(tag) + "$", line)
            if m:
                self.out_idx = int(m.group(1))
                self.out_tar = bool(m.group(2))
                self.out_lines = []
                self.state = "out"
                return
            m = re.match(r"VCANVM-OUT-MISSING (\d+) " + re.escape(tag) + "$", line)
            if m:
                self.out_missing.add(int(m.group(1)))
                return
            m = re.match(r"VCANVM-RESULT: (PASS|FAIL) rc=(\d+) " + re.escape(tag) + "$", line)
            if m:
                self.result = (m.group(1), int(m.group(2)))
                self.state = "done"
            elif self.verbose:
                sys.stderr.write("[vm] " + line + "\n")
            return
        if self.state == "out":
            if line == "VCANVM-OUT-END %d %s" % (self.out_idx, tag):
                try:
                    raw = base64.b64decode("".join(self.out_lines), validate=True)
                    self.out_data[self.out_idx] = (
                        ("tar", raw) if self.out_tar else gzip.decompress(raw))
                except Exception as e:  # noqa: BLE001 - any decode error is a setup failure
                    self.out_data[self.out_idx] = e
                self.state = "post"
            else:
                self.out_lines.append(line.strip())
            return
        if self.verbose:
            sys.stderr.write("[vm] " + line + "\n")
