# SPDX-License-Identifier: Apache-2.0
"""The document's sections in order (names for --only, titles) and running one of them."""
from ..command import MeasurementError
from ..markdown import Section, failed
from . import host, loop, m4, machine, matrix, plant, size, sweep, vm

MODULES = {"machine": machine, "m4": m4, "host": host, "size": size, "plant": plant,
           "loop": loop, "vm": vm, "matrix": matrix, "sweep": sweep}
SECTIONS = tuple(MODULES)
SECTION_TITLES = {name: mod.TITLE for name, mod in MODULES.items()}


def measure_section(ctx, name):
    """Run one section; a failure of the whole section becomes its body."""
    try:
        return MODULES[name].measure(ctx)
    except MeasurementError as e:
        return Section(SECTION_TITLES[name], [failed(str(e))], [f"{name}: {e}"])
    except (OSError, ValueError, KeyError, IndexError) as e:   # a bug here, not a figure
        reason = f"tools/bench/run: {type(e).__name__} in section {name}: {e}"
        return Section(SECTION_TITLES[name], [failed(reason)], [reason])
