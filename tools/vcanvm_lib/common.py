# SPDX-License-Identifier: Apache-2.0
"""vcanvm's shared pieces: the exit statuses, the setup error, the stderr log and a quiet
subprocess runner."""

import subprocess
import sys

PROG = "vcanvm"
RC_TIMEOUT = 124
RC_SETUP = 125


class SetupError(Exception):
    """VM or setup failure: reported with exit status 125."""


def log(msg):
    sys.stderr.write("%s: %s\n" % (PROG, msg))
    sys.stderr.flush()


def run_quiet(cmd, cwd=None, timeout=900):
    try:
        r = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=timeout)
    except FileNotFoundError:
        return 127, "%s: command not found" % cmd[0]
    except subprocess.TimeoutExpired:
        return 124, "%s: timed out after %d s" % (" ".join(cmd), timeout)
    return r.returncode, r.stdout
