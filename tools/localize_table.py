#!/usr/bin/python3
"""The per-soil table of models/netvlad.md ("Over many scenes") from `gprmap eval localize --json`
reports of single scenes (models/netvlad_eval/): recall@1 per method as the mean over the scenes
given (the worst scene beside it), and the NetVLAD-only / correlation-only splits summed with
McNemar's exact two-sided p.

usage: tools/localize_table.py REPORT.json...
"""
import json
import math
import sys
from collections import defaultdict

SOILS = ["dry_sand", "wet_sand", "dry_clay", "wet_clay", "loamy_sand", "wet_loamy_sand"]


def mcnemar_p(a, b):
    n, k = a + b, min(a, b)
    if n == 0:
        return 1.0
    logs = [math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1) - n * math.log(2)
            for i in range(k + 1)]
    top = max(logs)
    return min(1.0, 2.0 * math.exp(top) * sum(math.exp(x - top) for x in logs))


def cell(scenes, method):
    values = [(r["methods"][method]["recall_at_1"], seed) for seed, r in scenes.items()]
    worst = min(values)
    return f"{sum(v for v, _ in values) / len(values):.3f} ({worst[0]:.3f}, s{worst[1]})"


def main(paths):
    by_soil = defaultdict(dict)
    for path in paths:
        try:
            report = json.load(open(path))
            by_soil[report["soil"]][report["seed"]] = report
        except (OSError, ValueError, KeyError) as e:
            sys.exit(f"{path}: not an eval localize report ({e})")
    print("| soil | scenes (seeds) | NetVLAD | correlation | split, p | NetVLAD sequence | "
          "correlation sequence | NetVLAD sequence median |")
    print("|---|---|---|---|---|---|---|---|")
    for soil in SOILS:
        scenes = by_soil.get(soil)
        if not scenes:
            continue
        pairs = [r["paired"]["netvlad_vs_correlation"] for r in scenes.values()]
        a = sum(p["first_only"] for p in pairs)
        b = sum(p["second_only"] for p in pairs)
        median = max(r["methods"]["netvlad_sequence"]["median_error_cm"] for r in scenes.values())
        seeds = ",".join(str(s) for s in sorted(scenes))
        print(f"| {soil} | {len(scenes)} ({seeds}) | {cell(scenes, 'netvlad')} | "
              f"{cell(scenes, 'correlation')} | {a} / {b}, {mcnemar_p(a, b):.2g} | "
              f"{cell(scenes, 'netvlad_sequence')} | {cell(scenes, 'sequence')} | "
              f"<= {median:.2f} cm |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
