# SPDX-License-Identifier: Apache-2.0
"""cabsusp ride metrics (docs/design.md §8): ISO 2631-1 weightings and evaluation
values, Welch PSD, and the per-run metrics of a trace CSV. See tools/ride/README.md.

    from ride import iso2631, metrics, tracefile
    m = metrics.run_metrics("trace.csv")      # nested dict; metrics.flatten(m) for CSV
"""

from . import iso2631, metrics, tracefile  # noqa: F401
from .metrics import run_metrics, flatten  # noqa: F401
from .tracefile import Trace, TraceError, read_trace  # noqa: F401
