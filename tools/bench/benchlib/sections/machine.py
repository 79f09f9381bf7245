# SPDX-License-Identifier: Apache-2.0
"""Section 1, machine: CPU, cores, memory, kernel, Debian, git HEAD, compilers, load average."""
import datetime
import os
import platform

from ..command import MeasurementError, first_line_of, run_cmd
from ..markdown import Section, code, failed, table

TITLE = "1. Machine"


def cpu_model():
    with open("/proc/cpuinfo", encoding="utf-8") as f:
        for line in f:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    raise MeasurementError("/proc/cpuinfo: no 'model name' line")


def mem_total_gib():
    with open("/proc/meminfo", encoding="utf-8") as f:
        for line in f:
            if line.startswith("MemTotal:"):
                return f"{int(line.split()[1]) / 1024 ** 2:.1f} GiB"
    raise MeasurementError("/proc/meminfo: no MemTotal line")


def git_head(ctx):
    head = first_line_of(ctx, ["git", "rev-parse", "--short", "HEAD"])
    out, _, _ = run_cmd(ctx, ["git", "--no-optional-locks", "status", "--porcelain",
                              "--untracked-files=no"])  # not BENCHMARKS.md itself
    return head + (" dirty" if out.strip() else "")


def read_text(path):
    with open(path, encoding="utf-8") as f:
        return f.read().strip()


def load_1min():
    return f"{os.getloadavg()[0]:.2f}"


def machine_facts(ctx):
    """(what, how to get it, command shown) of the Machine table, in order."""
    return [
        ("CPU", cpu_model, "grep -m1 'model name' /proc/cpuinfo"),
        ("cores", lambda: f"{os.cpu_count()} (os.cpu_count), "
                          f"{first_line_of(ctx, ['nproc'])} (nproc)", "nproc"),
        ("memory", mem_total_gib, "grep MemTotal /proc/meminfo"),
        ("kernel", lambda: first_line_of(ctx, ["uname", "-r"]), "uname -r"),
        ("Debian", lambda: read_text("/etc/debian_version"), "cat /etc/debian_version"),
        ("date", lambda: datetime.datetime.now(datetime.timezone.utc)
         .strftime("%Y-%m-%d %H:%M:%S UTC"), "date -u"),
        ("git HEAD", lambda: git_head(ctx),
         "git rev-parse --short HEAD; git status --porcelain --untracked-files=no"),
        ("gcc", lambda: first_line_of(ctx, ["gcc", "--version"]), "gcc --version"),
        ("arm-none-eabi-gcc", lambda: first_line_of(ctx, ["arm-none-eabi-gcc", "--version"]),
         "arm-none-eabi-gcc --version"),
        ("qemu-system-arm", lambda: first_line_of(ctx, ["qemu-system-arm", "--version"]),
         "qemu-system-arm --version"),
        ("valgrind", lambda: first_line_of(ctx, ["valgrind", "--version"]), "valgrind --version"),
        ("python3", platform.python_version, "python3 --version"),
        ("load average, 1 min, at start", load_1min, "cat /proc/loadavg"),
    ]


def measure(ctx):
    rows, failures = [], []
    for what, get, shown in machine_facts(ctx):
        try:
            value = get()
        except (MeasurementError, OSError) as e:
            value = failed(str(e))
            failures.append(f"{what}: {e}")
        rows.append([what, value, code(shown)])
    return MachineSection(rows, failures)


class MachineSection(Section):
    """The Machine table; its last row (load average at the end) is added by finish()."""

    def __init__(self, rows, failures):
        super().__init__(TITLE, failures=failures)
        self.rows = rows
        self.end_rows = [["load average, 1 min, at end", "(still running)",
                          code("cat /proc/loadavg")], ]
        self.refresh()

    def finish(self, bench_wall_s):
        self.end_rows = [["load average, 1 min, at end", load_1min(), code("cat /proc/loadavg")],
                         ["this bench run, wall", f"{bench_wall_s:.0f} s",
                          code("tools/bench/run (time.monotonic)")]]
        self.refresh()

    def refresh(self):
        self.body = table(["what", "value", "command"], self.rows + self.end_rows)
