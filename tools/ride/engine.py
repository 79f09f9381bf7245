# SPDX-License-Identifier: Apache-2.0
"""The run engine of tools/ride-report and tools/ride-sweep: closed-loop runs as
dask.distributed tasks (tools/ride/README.md "Sweeps").

By default a LocalCluster of one single-threaded worker process per core; with
`scheduler` (tcp://HOST:PORT) or `scheduler_file` the same tasks go to an existing
cluster (e.g. one started by dask-jobqueue). A task runs `cabsusp-hil run` in a scratch
directory of its worker, reads the trace there, applies a post-processing function
(module level, so that it pickles by reference) and returns its result, not the trace;
with `keep_dir` the trace and the bus log are moved there (a path the worker can write:
the client's own on a LocalCluster, a shared filesystem on a cluster). The scratch
directory is removed when the task ends; it lies in the worker's local directory, which
dask removes when a worker is torn down mid-task, and cabsusp-hil gets SIGKILL when its
worker dies (Linux: PR_SET_PDEATHSIG), so a lost worker leaves neither behind.

A run that fails (non-zero exit, timeout, unreadable trace, or its worker lost more often
than the scheduler allows) comes back as a result with `returncode` != 0 and `error`; the
engine submits it again up to `retries` times and reports the last attempt. A worker that
dies mid-task costs nothing finished: results live on the client, and the scheduler
reruns the lost task on another worker.
"""

import ctypes
import ctypes.util
import logging
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import uuid

from .tracefile import read_trace

TRACE_FILES = ("trace.npy", "bus.log")


# The most workers a LocalCluster is given: more than a few per core only compete for
# the cores (each run is one cabsusp-hil process), and a typo such as --jobs 1000 would
# start a thousand Python processes
MAX_JOBS_PER_CORE = 4


def max_jobs():
    return MAX_JOBS_PER_CORE * (os.cpu_count() or 1)


def jobs_error(jobs):
    """What is wrong with --jobs N, or None."""
    if jobs < 1:
        return "--jobs must be at least 1"
    if jobs > max_jobs():
        return (f"--jobs {jobs}: at most {max_jobs()} ({MAX_JOBS_PER_CORE} per core of "
                f"{os.cpu_count() or 1})")
    return None


class EngineError(Exception):
    """The cluster could not be reached or started (a usage error for the tools)."""


PR_SET_PDEATHSIG = 1   # linux/prctl.h


def _die_with_parent():
    """preexec_fn of cabsusp-hil: SIGKILL when the worker that started it dies (Linux); a
    no-op where prctl is missing."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        pass


def _scratch_parent():
    """The worker's local directory (dask purges it when the worker is torn down), or the
    system's temporary directory outside a worker."""
    try:
        from distributed import get_worker
        return get_worker().local_directory
    except (ImportError, ValueError):
        return None


def execute(cmd, timeout_s, keep_dir, post, post_arg):
    """Worker side: cmd (cabsusp-hil run ..., without --out/--trace-format) in a scratch
    directory; returns {"returncode", "error", "stderr", "summary", "wall_s", "cmd",
    "worker", "data": post(trace, post_arg)}."""
    scratch = tempfile.mkdtemp(prefix="cabsusp-run-", dir=_scratch_parent())
    full = list(cmd) + ["--out", scratch, "--trace-format", "npy"]
    res = {"cmd": full, "worker": f"{socket.gethostname()}:{os.getpid()}", "error": "",
           "stderr": "", "summary": ""}
    t0 = time.monotonic()
    try:
        try:
            p = subprocess.run(full, capture_output=True, text=True, errors="replace",
                               timeout=timeout_s,
                               preexec_fn=_die_with_parent if sys.platform == "linux"
                               else None)
            res.update(returncode=p.returncode, stderr=p.stderr, summary=p.stdout.strip())
            if p.returncode != 0:
                last = [l for l in p.stderr.splitlines() if l.strip()]
                res["error"] = f"exit {p.returncode}: {last[-1] if last else 'no message'}"
        except subprocess.TimeoutExpired as e:   # the child is killed by subprocess.run
            res.update(returncode=-1, error=f"timeout after {timeout_s:g} s",
                       stderr=(e.stderr or b"").decode(errors="replace")
                       if isinstance(e.stderr, bytes) else (e.stderr or ""))
        res["wall_s"] = time.monotonic() - t0
        if res["returncode"] == 0:
            try:
                res["data"] = post(read_trace(os.path.join(scratch, "trace.npy")), post_arg)
            except Exception as e:  # a trace the metrics cannot read is a failed run
                res["returncode"] = -1
                res["error"] = f"metrics: {e}"
                res["stderr"] += f"\nmetrics: {e}"
        if keep_dir:
            os.makedirs(keep_dir, exist_ok=True)
            for f in TRACE_FILES:
                src = os.path.join(scratch, f)
                if os.path.exists(src):
                    shutil.move(src, os.path.join(keep_dir, f))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    return res


def dask_setup(worker):
    """Preload of the LocalCluster's workers: Ctrl-C reaches the whole process group; the
    client decides (it stops and closes the cluster), its workers do not die on it."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _lost(key, exc):
    """The result of a task the cluster could not finish (e.g. KilledWorker)."""
    return {"returncode": -2, "error": f"task lost: {type(exc).__name__}: {exc}",
            "stderr": f"{type(exc).__name__}: {exc}", "summary": "", "wall_s": 0.0,
            "cmd": [], "worker": ""}


def add_arguments(ap):
    """The engine's options on a tool's argparse parser."""
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                    help="workers of the LocalCluster (default: one per core; at most "
                    f"{MAX_JOBS_PER_CORE} per core)")
    ap.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                    help="run on this existing dask.distributed scheduler instead of a "
                    "LocalCluster (its workers need this checkout at the same path and "
                    "the built cabsusp-hil; tools/ride/README.md \"Sweeps\")")
    ap.add_argument("--scheduler-file", metavar="FILE",
                    help="the same, the scheduler named by a scheduler file "
                    "(dask scheduler --scheduler-file FILE)")


class Engine:
    """with Engine(...) as eng: for key, res in eng.run(tasks): ...

    workers: LocalCluster size (default os.cpu_count()); scheduler / scheduler_file: an
    existing cluster instead (workers is then ignored)."""

    def __init__(self, workers=None, scheduler=None, scheduler_file=None):
        if scheduler and scheduler_file:
            raise EngineError("--scheduler and --scheduler-file: give one")
        if scheduler_file and not os.path.isfile(scheduler_file):
            raise EngineError(f"--scheduler-file {scheduler_file}: no such file")
        self.workers = workers or os.cpu_count() or 1
        self.scheduler = scheduler
        self.scheduler_file = scheduler_file
        self.cluster = None
        self.client = None

    def __enter__(self):
        return self if self.client is not None else self.start()

    def start(self):
        from dask.distributed import Client, LocalCluster
        try:
            if self.scheduler or self.scheduler_file:
                self.client = Client(address=self.scheduler,
                                     scheduler_file=self.scheduler_file, timeout="20s")
            else:
                # one process per run at a time: cabsusp-hil is the work, the worker only
                # waits for it and computes the metrics
                self.cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                            processes=True, dashboard_address=":0",
                                            silence_logs=logging.ERROR,
                                            preload=["ride.engine"])
                self.client = Client(self.cluster)
        except (OSError, TimeoutError, ValueError, RuntimeError) as e:
            self.close()
            where = self.scheduler or self.scheduler_file or "LocalCluster"
            raise EngineError(f"cannot reach the cluster ({where}): {e}") from None
        except BaseException:   # a signal mid-start: no half-started cluster left behind
            self.close()
            raise
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        for thing in (self.client, self.cluster):
            if thing is not None:
                try:
                    thing.close()
                except Exception:  # closing after a signal: nothing more to save
                    pass
        self.client = self.cluster = None

    def describe(self):
        n = len(self.client.scheduler_info().get("workers", {}))
        where = self.scheduler or self.scheduler_file or "LocalCluster"
        return f"{where}, {n} workers"

    def run(self, tasks, retries=1):
        """tasks: [(key, cmd, timeout_s, keep_dir, post, post_arg)] with unique keys.
        Yields (key, result) as runs finish, result["attempts"] the number of tries."""
        from dask.distributed import as_completed
        pending = {}
        batch = uuid.uuid4().hex   # keys unique on a scheduler other clients share too

        def submit(task, attempt):
            key, cmd, timeout_s, keep_dir, post, post_arg = task
            fut = self.client.submit(execute, cmd, timeout_s, keep_dir, post, post_arg,
                                     key=f"run-{key}-try{attempt}-{batch}", pure=False)
            pending[fut.key] = (task, attempt)
            return fut

        ac = as_completed([submit(t, 1) for t in tasks])
        for fut in ac:
            task, attempt = pending.pop(fut.key)
            try:
                res = fut.result()
            except Exception as e:   # the scheduler gave the task up (KilledWorker, ...)
                res = _lost(task[0], e)
            fut.release()
            res["attempts"] = attempt
            if res["returncode"] != 0 and attempt <= retries:
                ac.add(submit(task, attempt + 1))
                continue
            yield task[0], res

    def map(self, fn, items):
        """fn(item) for every item on the cluster, in order (figures and the like)."""
        futs = self.client.map(fn, items, pure=False)
        try:
            return self.client.gather(futs)
        finally:
            for f in futs:
                f.release()
