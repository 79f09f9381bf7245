# SPDX-License-Identifier: Apache-2.0
"""Running the measured commands: the run's context, timeouts, errors and summary lines."""
import os
import shlex
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
TIMEOUT_SHORT_S = 300          # any one host command


class MeasurementError(Exception):
    """A figure that could not be measured; str(e) is the reason shown in the document."""


class Ctx:
    """Paths and options of one bench run."""

    def __init__(self, args, tmp):
        self.build = args.build
        self.m4 = args.m4
        self.runs = args.runs
        self.matrix_runs = args.matrix_runs
        self.sweep_runs = args.sweep_runs
        self.vm_runs = args.vm_runs
        self.skip_vm = args.skip_vm
        self.skip_matrix = args.skip_matrix
        self.vm_cache = args.vm_cache or os.path.join(args.build, "vcanvm-cache")
        self.tmp = tmp

    def show(self, argv, stdin=None, env=None):
        """The command as a reader would type it from the repository root."""
        text = " ".join(f"{k}={v}" for k, v in (env or {}).items())
        text = (text + " " if text else "") + shlex.join(argv)
        if stdin:
            text += " < " + shlex.quote(stdin)
        text = text.replace(self.tmp, "$TMP")
        return text.replace(ROOT + "/", "")


def progress(text):
    sys.stderr.write(f"bench: {text}\n")
    sys.stderr.flush()


def last_line(text):
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1].strip() if lines else "(no output)"


def run_cmd(ctx, argv, timeout_s=TIMEOUT_SHORT_S, stdin=None, env=None):
    """Run argv from the repository root; (stdout, stderr, wall_s). A non-zero exit status,
    a timeout or a missing program raises MeasurementError naming the command."""
    shown = ctx.show(argv, stdin, env)
    full_env = dict(os.environ, **(env or {}))
    stdin_f = open(os.path.join(ROOT, stdin), "rb") if stdin else subprocess.DEVNULL
    t0 = time.monotonic()
    try:
        proc = subprocess.Popen(argv, cwd=ROOT, env=full_env, stdin=stdin_f, text=True,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                start_new_session=True)
    except OSError as e:
        raise MeasurementError(f"`{shown}`: cannot run {argv[0]}: {e.strerror}") from None
    finally:
        if stdin:
            stdin_f.close()
    try:
        out, err = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        stop_group(proc)
        raise MeasurementError(f"`{shown}` took longer than {timeout_s} s") from None
    except BaseException:
        stop_group(proc)
        raise
    wall_s = time.monotonic() - t0
    if proc.returncode != 0:
        raise MeasurementError(f"`{shown}` exited with {proc.returncode}: "
                               f"{last_line(err or out)}")
    return out, err, wall_s


def stop_group(proc):
    """End the process group this script started for proc (TERM, then KILL)."""
    for sig, wait_s in ((signal.SIGTERM, 10), (signal.SIGKILL, 10)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.communicate(timeout=wait_s)
            break
        except subprocess.TimeoutExpired:
            continue


def first_line_of(ctx, argv):
    out, _, _ = run_cmd(ctx, argv)
    return out.strip().splitlines()[0] if out.strip() else "(no output)"


def rel(path):
    """path as shown in the document: relative to the repository root when inside it."""
    return os.path.relpath(path, ROOT) if path.startswith(ROOT + "/") else path


def need_file(path, what):
    if not os.path.isfile(path):
        raise MeasurementError(f"{rel(path)}: {what} not built (run make build)")
    return path


def key_values(line, where):
    """{key: value} of a `k=v k=v ...` summary line; MeasurementError if none."""
    kv = dict(tok.split("=", 1) for tok in line.split() if "=" in tok)
    if not kv:
        raise MeasurementError(f"{where}: no key=value summary in {line!r}")
    return kv


def number(kv, key, where, kind=float):
    if key not in kv:
        raise MeasurementError(f"{where}: no {key}= in the summary line")
    try:
        return kind(kv[key])
    except ValueError:
        raise MeasurementError(f"{where}: {key}={kv[key]!r} is not a number") from None
