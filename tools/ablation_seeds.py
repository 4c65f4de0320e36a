#!/usr/bin/python3
"""The seed table of models/gprnet.md ("Several seeds"): GPRNet and its ablations, each trained
with several seeds, scored in one `gprmap eval complete --json` run whose networks are named
VARIANT_sSEED (gprnet_s1, no_tnet_s1, ...). Per variant: the mean, standard deviation, best and
worst over its seeds of each metric; then each ablation against the full model seed by seed (the
same seed draws the same training patches for every variant), with the number of seeds in which
the full model is the better.

usage: tools/ablation_seeds.py EVAL.json...   (one table per file, e.g. one per threshold)
"""
import json
import math
import re
import sys
from collections import defaultdict

METRICS = [("cd_l2", "CD", False), ("pred_gt", "pred-GT", False), ("gt_pred", "GT-pred", False),
           ("f_score", "F", True), ("miou", "mIoU", True)]
SEEDED = re.compile(r"^(?P<variant>.+)_s(?P<seed>\d+)$")


def fail(message):
    sys.exit(f"ablation_seeds: {message}")


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            report = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    if not isinstance(report.get("methods"), dict) or "threshold_m" not in report:
        fail(f"{path}: not a `gprmap eval complete --json` report (no methods or threshold_m)")
    return report


def by_variant(report):
    """{variant: {seed: metrics}}; unseeded methods (primitives, sparse) under seed None."""
    table = defaultdict(dict)
    for name, metrics in report["methods"].items():
        m = SEEDED.match(name)
        if m:
            table[m["variant"]][int(m["seed"])] = metrics
        else:
            table[name][None] = metrics
    return table


def summary(values):
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    mean = sum(values) / len(values)
    if len(values) == 1:
        return f"{mean:.3f}" if mean < 10 else f"{mean:.0f}"
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))
    fmt = (lambda x: f"{x:.3f}") if mean < 10 else (lambda x: f"{x:.0f}")
    return f"{fmt(mean)} ± {fmt(sd)} ({fmt(min(values))}-{fmt(max(values))})"


def print_table(path, report):
    table = by_variant(report)
    print(f"## {path}: threshold {report['threshold_m']} m, {report.get('examples', '?')} examples")
    print("| method | seeds | " + " | ".join(label for _, label, _ in METRICS) + " |")
    print("|---|---|" + "---|" * len(METRICS))
    for variant in sorted(table, key=lambda v: (v != "gprnet", None in table[v], v)):
        runs = table[variant]
        seeds = ",".join(str(s) for s in sorted(s for s in runs if s is not None)) or "-"
        cells = [summary([runs[s].get(key) for s in runs]) for key, _, _ in METRICS]
        print(f"| {variant} | {seeds} | " + " | ".join(cells) + " |")
    full = table.get("gprnet", {})
    print()
    print("Seed by seed against gprnet (full model better in k of n seeds; mean difference):")
    for variant in sorted(v for v in table if v != "gprnet" and None not in table[v]):
        shared = sorted(set(full) & set(table[variant]))
        if not shared:
            continue
        parts = []
        for key, label, higher_better in METRICS:
            pairs = [(full[s].get(key), table[variant][s].get(key)) for s in shared]
            pairs = [(a, b) for a, b in pairs if a is not None and b is not None]
            if not pairs:
                continue
            better = sum(1 for a, b in pairs if (a > b if higher_better else a < b))
            diff = sum(a - b for a, b in pairs) / len(pairs)
            diff_text = f"{diff:+.3f}" if higher_better else f"{diff:+.0f}"
            parts.append(f"{label} {better}/{len(pairs)} ({diff_text})")
        print(f"- {variant}: " + ", ".join(parts))
    print()


def main(paths):
    if not paths:
        fail("usage: tools/ablation_seeds.py EVAL.json...")
    for path in paths:
        print_table(path, load(path))


if __name__ == "__main__":
    main(sys.argv[1:])
