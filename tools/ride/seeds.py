# SPDX-License-Identifier: Apache-2.0
"""Road-seed sweeps for the ride report (tools/ride/README.md, "Road seeds").

`cabsusp-hil run --road-seed N` reseeds every ISO 8608 component of a road scenario (N = 0
keeps the file's seeds): another realisation of the same road spectrum. A result that
holds over several seeds was not tuned on one road. This module parses the road-seed list of
`--road-seeds`, tells which scenarios have anything to reseed, and aggregates the runs of
one (scenario, params, configuration) over the road seeds: the median and the worst.
"""

import math
import statistics
import tomllib

# cabsusp-hil takes 0..2^63-1; more seeds than this in one report is a typing error
MAX_SEED = 2 ** 63 - 1
MAX_SEEDS = 1000


class SeedListError(ValueError):
    pass


def parse_seed_list(text):
    """'1-10', '1,2,5', '1-3,7' -> [1, 2, ...] in the order given. SeedListError naming
    the bad item: empty items, non-integers, reversed ranges, repeats, seeds outside
    0..2^63-1 (0 = the file's own seeds), more than MAX_SEEDS seeds."""
    if text is None or not text.strip():
        raise SeedListError("empty seed list (e.g. 1-10 or 1,2,5)")
    seeds, seen = [], set()
    for item in text.split(","):
        item = item.strip()
        lo_hi = item.split("-")
        if len(lo_hi) > 2 or not all(p.strip().isascii() and p.strip().isdigit()
                                     for p in lo_hi):
            raise SeedListError(f"{item!r} is not a seed or a range A-B of non-negative "
                                "integers (e.g. 1-10 or 1,2,5)")
        lo, hi = int(lo_hi[0]), int(lo_hi[-1])
        if hi > MAX_SEED:
            raise SeedListError(f"{item!r}: a seed is at most 2^63-1")
        if hi < lo:
            raise SeedListError(f"{item!r}: the range is reversed")
        if len(seeds) + hi - lo + 1 > MAX_SEEDS:
            raise SeedListError(f"{text!r}: more than {MAX_SEEDS} seeds")
        for s in range(lo, hi + 1):
            if s in seen:
                raise SeedListError(f"{item!r}: seed {s} is given twice")
            seen.add(s)
            seeds.append(s)
    return seeds


def format_seed_list(seeds):
    """[1, 2, 3, 5] -> '1-3,5' (the inverse of parse_seed_list for a sorted list)."""
    out, i = [], 0
    while i < len(seeds):
        j = i
        while j + 1 < len(seeds) and seeds[j + 1] == seeds[j] + 1:
            j += 1
        out.append(str(seeds[i]) if j == i else f"{seeds[i]}-{seeds[j]}")
        i = j + 1
    return ",".join(out)


def has_iso_components(path):
    """True when the scenario file has [[road.iso8608]] components (what --road-seed
    reseeds). The file is checked by cabsusp-hil run --check first; a file this cannot
    read has nothing to reseed as far as the report is concerned."""
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except (OSError, ValueError):   # TOMLDecodeError, UnicodeDecodeError
        return False
    road = doc.get("road")
    return isinstance(road, dict) and bool(road.get("iso8608"))


def _numbers(values):
    return [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)
            and math.isfinite(v)]


def worst_of(values, better):
    """The worst of a metric over seeds: the largest for 'min' (smaller is better), the
    largest in magnitude for 'absmin' (a negative peak: closest to zero is better), None
    for a metric that is not ranked."""
    vals = _numbers(values)
    if not vals or better not in ("min", "absmin"):
        return None
    return max(vals) if better == "min" else max(vals, key=abs)


def aggregate(results, directions):
    """The runs of each (scenario, params, config) over their road seeds, in the order of
    the first run of each: [{"scenario", "params", "config", "seeds": [...],
    "median": {metric: value}, "worst": {metric: value}, "min": {...}, "max": {...}}].
    median/min/max of every numeric metric (a non-numeric one, e.g. the current source,
    from the first run); worst only for the metrics in `directions` (metric -> 'min' |
    'absmin'). `results`: dicts with scenario, params, config, road_seed, metrics."""
    groups = {}
    for r in results:
        groups.setdefault((r["scenario"], r["params"], r["config"]), []).append(r)
    out = []
    for (scen, params, config), rs in groups.items():
        keys = list(dict.fromkeys(k for r in rs for k in r["metrics"]))
        med, lo, hi, worst = {}, {}, {}, {}
        for k in keys:
            vals = [r["metrics"].get(k) for r in rs]
            nums = _numbers(vals)
            if nums and len(nums) == len([v for v in vals if v is not None]):
                med[k] = float(statistics.median(nums))
                lo[k], hi[k] = min(nums), max(nums)
            else:
                med[k] = lo[k] = hi[k] = next((v for v in vals if v is not None), None)
            if k in directions:
                w = worst_of(vals, directions[k])
                if w is not None:
                    worst[k] = w
        out.append({"scenario": scen, "params": params, "config": config,
                    "seeds": [r.get("road_seed") for r in rs],
                    "median": med, "worst": worst, "min": lo, "max": hi})
    return out
