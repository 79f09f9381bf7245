# SPDX-License-Identifier: Apache-2.0
"""Repeated measurements and their figures: median (min–max), deterministic counts, ABBA order."""
import statistics

from .command import MeasurementError, progress


def repeat(label, runs, measure, describe=None):
    """[measure() for each of runs runs], with progress (describe(result) after each run);
    a failing run raises MeasurementError naming the run and the figures before it."""
    results = []
    for k in range(1, runs + 1):
        progress(f"{label} run {k}/{runs} ...")
        try:
            results.append(measure())
        except MeasurementError as e:
            before = f" (runs before it: {[describe(r) for r in results]})" \
                if results and describe else ""
            raise MeasurementError(f"run {k}/{runs}: {e}{before}") from None
        if describe:
            progress(f"{label} run {k}/{runs}: {describe(results[-1])}")
    return results


def spread(values, digits=1):
    """'median (min–max)' of timed figures, or the one value."""
    med = statistics.median(values)
    if len(values) == 1:
        return f"{med:.{digits}f}"
    return f"{med:.{digits}f} ({min(values):.{digits}f}–{max(values):.{digits}f})"


def median_of(values, digits=1):
    return f"{statistics.median(values):.{digits}f}"


def same_value(values):
    """A deterministic count: the value if every run gave it, else all the values seen."""
    seen = list(dict.fromkeys(values))
    if len(seen) == 1:
        return str(seen[0])
    return " / ".join(str(v) for v in seen) + " (runs differ)"


def abba(a, b):
    """One round of two modes in the order a, b, b, a: a load that drifts through the round
    weighs on both alike."""
    return (a, b, b, a)
