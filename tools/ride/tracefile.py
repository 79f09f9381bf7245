# SPDX-License-Identifier: Apache-2.0
"""Trace files (CSV or NumPy .npy): read, validate, and hand out columns by name.

CSV (what `cabsusp-plant run --out F.csv` writes): one header line of comma-separated
column names, then one line per sample of comma-separated numbers, all the same width.
Lines starting with '#' before the header and blank lines are skipped.
NPY (`--out F.npy`, `cabsusp-hil run --trace-format npy`; a path ending in .npy): a
one-dimensional structured array, one numeric field per column, named as in the CSV.
A CSV file is UTF-8 (`FILE:LINE: not UTF-8` otherwise).
Either way column `t_s` (time, s) is required and must increase with a uniform step
(within 1 %); every value must be a finite number. Errors are `TraceError`s whose text is
`FILE: what` or `FILE:LINE: what` (CSV: LINE counts from 1, the header included; NPY:
`FILE: row N: what`, N from 0), naming the column.
"""

import math
import os
from dataclasses import dataclass, field

import numpy as np

TIME_COLUMN = "t_s"
STEP_TOLERANCE = 0.01  # allowed deviation of one time step from the mean step, fraction


class TraceError(Exception):
    """A trace file that cannot be used; str() is 'FILE: what' or 'FILE:LINE: what'."""

    def __init__(self, path, what, line=None):
        self.path = str(path)
        self.what = what
        self.line = line
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {what}")


@dataclass
class Trace:
    """A validated trace: column names in file order, data as an (n, m) float array."""

    path: str
    names: tuple
    data: np.ndarray = field(repr=False)
    fs_hz: float

    def has(self, name):
        return name in self.names

    def __getitem__(self, name):
        try:
            return self.data[:, self.names.index(name)]
        except ValueError:
            raise TraceError(self.path, f"missing column {name}") from None

    @property
    def t_s(self):
        return self[TIME_COLUMN]

    @property
    def n_samples(self):
        return self.data.shape[0]

    @property
    def duration_s(self):
        """Time covered: n samples of 1/fs each."""
        return self.n_samples / self.fs_hz

    def require(self, *names):
        """TraceError naming the first of `names` the trace lacks."""
        for name in names:
            if name not in self.names:
                raise TraceError(self.path, f"missing column {name}")


def _header(path, lines):
    """(line number, names) of the header: the first line not blank or '#'."""
    for number, line in enumerate(lines, start=1):
        text = line.strip()
        if text and not text.startswith("#"):
            names = [n.strip() for n in text.split(",")]
            for i, name in enumerate(names):
                if not name:
                    raise TraceError(path, f"header: column {i + 1} has no name", number)
            seen = set()
            for name in names:
                if name in seen:
                    raise TraceError(path, f"header: column {name} appears twice", number)
                seen.add(name)
            return number, tuple(names)
    raise TraceError(path, "empty file (no header line)")


def _locate_bad_cell(path, lines, header_line, names):
    """Raise the TraceError for the first malformed data line (after loadtxt failed)."""
    for number in range(header_line + 1, len(lines) + 1):
        text = lines[number - 1].strip()
        if not text or text.startswith("#"):
            continue
        cells = text.split(",")
        if len(cells) != len(names):
            raise TraceError(path, f"{len(cells)} fields, the header has {len(names)}",
                             number)
        for name, cell in zip(names, cells):
            try:
                value = float(cell)
            except ValueError:
                raise TraceError(path, f"column {name}: not a number: {cell.strip()!r}",
                                 number) from None
            if not math.isfinite(value):
                raise TraceError(path, f"column {name}: not finite: {cell.strip()!r}",
                                 number)
    raise TraceError(path, "malformed data")  # loadtxt refused what we cannot find


def _data_line_numbers(lines, header_line):
    return [n for n in range(header_line + 1, len(lines) + 1)
            if lines[n - 1].strip() and not lines[n - 1].lstrip().startswith("#")]


def _read_npy(path, required):
    """(names, data, row labels) of the .npy trace at `path`; TraceError if unusable."""
    try:
        arr = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError) as e:
        raise TraceError(path, f"cannot read as .npy: {getattr(e, 'strerror', None) or e}") from None
    names = arr.dtype.names
    if not names or arr.ndim != 1:
        raise TraceError(path, f"not a trace: a one-dimensional array of named fields expected, "
                               f"got dtype {arr.dtype} shape {arr.shape}")
    for name in (TIME_COLUMN,) + tuple(required):
        if name not in names:
            raise TraceError(path, f"missing column {name}")
    for name in names:
        if arr.dtype[name].kind not in "fiu" or arr.dtype[name].shape:
            raise TraceError(path, f"column {name}: not a number field ({arr.dtype[name]})")
    if arr.size == 0:
        raise TraceError(path, "no rows")
    data = np.empty((arr.size, len(names)))
    for i, name in enumerate(names):
        data[:, i] = arr[name]
    bad = ~np.isfinite(data)
    if bad.any():
        row, col = (int(v[0]) for v in np.nonzero(bad))
        raise TraceError(path, f"row {row}: column {names[col]}: not finite: "
                               f"{float(data[row, col])!r}")
    return tuple(names), data, None


def read_trace(path, required=()):
    """Read and validate the trace at `path` (.npy by extension, else CSV); TraceError if
    unusable.

    `required`: column names that must be present besides t_s (checked in order, the
    first missing one is named). Returns a Trace with fs_hz = 1 / (mean time step).
    """
    path = os.fspath(path)
    if path.endswith(".npy"):
        names, data, numbers = _read_npy(path, required)
        return _checked_time(path, names, data, numbers)
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise TraceError(path, f"cannot read: {e.strerror}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise TraceError(path, f"not UTF-8 (byte 0x{raw[e.start]:02X})",
                         raw.count(b"\n", 0, e.start) + 1) from None
    lines = text.splitlines()
    header_line, names = _header(path, lines)
    for name in (TIME_COLUMN,) + tuple(required):
        if name not in names:
            raise TraceError(path, f"missing column {name}", header_line)

    numbers = _data_line_numbers(lines, header_line)
    body = [lines[n - 1] for n in numbers]
    if not body:
        raise TraceError(path, "no data lines after the header")
    try:
        data = np.loadtxt(body, delimiter=",", ndmin=2, dtype=float, comments=None)
    except ValueError:
        _locate_bad_cell(path, lines, header_line, names)
    if data.shape[1] != len(names):
        _locate_bad_cell(path, lines, header_line, names)
    if not np.all(np.isfinite(data)):
        _locate_bad_cell(path, lines, header_line, names)

    return _checked_time(path, names, data, numbers)


def _checked_time(path, names, data, numbers):
    """The Trace, once t_s increases at a uniform step. numbers: each data row's CSV line
    number (errors name it), or None for a .npy file (errors name the row)."""
    def where(k):
        return (numbers[k], "") if numbers is not None else (None, f"row {k}: ")

    t = data[:, names.index(TIME_COLUMN)]
    if t.size < 2:
        raise TraceError(path, "fewer than 2 samples: no sample rate")
    steps = np.diff(t)
    if np.any(steps <= 0.0):
        k = int(np.argmax(steps <= 0.0))
        line, row = where(k + 1)
        raise TraceError(path, f"{row}column {TIME_COLUMN}: time does not increase "
                               f"({t[k]:g} then {t[k + 1]:g})", line)
    dt = (t[-1] - t[0]) / (t.size - 1)
    dev = np.abs(steps - dt)
    if np.any(dev > STEP_TOLERANCE * dt):
        k = int(np.argmax(dev))
        line, row = where(k + 1)
        raise TraceError(path, f"{row}column {TIME_COLUMN}: non-uniform sampling (step "
                               f"{steps[k]:g} s, mean {dt:g} s)", line)
    return Trace(path=path, names=names, data=data, fs_hz=1.0 / dt)
