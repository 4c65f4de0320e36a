#!/usr/bin/python3
"""The tables of models/netvlad.md ("Doubtful answers") from `gprmap eval localize --json` reports
(one soil's, pooled over its seeds, or a single scene's): per method, how many right, near (wrong,
within 0.25 m of the truth) and far answers the localizer flagged as doubtful, and how many of each
fall below every margin and score threshold the report lists, summed over the reports given.

usage: tools/localize_doubts.py [--thresholds] REPORT.json...
"""
import json
import sys

KINDS = ("right", "near", "far")


def add(total, doubts):
    for kind in KINDS:
        mine, theirs = total.setdefault(kind, None), doubts[kind]
        if mine is None:
            total[kind] = json.loads(json.dumps(theirs))
            continue
        mine["count"] += theirs["count"]
        mine["flagged"] += theirs["flagged"]
        for key in ("margin_below", "score_below"):
            mine[key] = [a + b for a, b in zip(mine[key], theirs[key])]


def share(n, of):
    return f"{n} of {of} ({100.0 * n / of:.1f} %)" if of else f"{n} of 0"


def main(argv):
    thresholds = "--thresholds" in argv
    files = [a for a in argv if a != "--thresholds"]
    if not files:
        sys.exit(__doc__.strip())
    methods, axes = {}, {}
    for path in files:
        report = json.load(open(path))
        for name, method in report["methods"].items():
            doubts = method["doubts"]
            axes[name] = (doubts["margin_thresholds"], doubts["score_thresholds"])
            add(methods.setdefault(name, {}), doubts)
    print("| method | right answers flagged | near flagged | far flagged | far among the unflagged |")
    print("|---|---|---|---|---|")
    for name, t in sorted(methods.items()):
        total = sum(t[k]["count"] for k in KINDS)
        unflagged = total - sum(t[k]["flagged"] for k in KINDS)
        far_unflagged = t["far"]["count"] - t["far"]["flagged"]
        print(f"| {name} | {share(t['right']['flagged'], t['right']['count'])} | "
              f"{t['near']['flagged']} of {t['near']['count']} | "
              f"{share(t['far']['flagged'], t['far']['count'])} | "
              f"{share(far_unflagged, unflagged)}; {100.0 * t['far']['count'] / total:.1f} % of all |")
    if not thresholds:
        return
    for name, t in sorted(methods.items()):
        margins, scores = axes[name]
        print(f"\n{name}: share of right / near / far answers below each threshold")
        for key, values in (("margin", margins), ("score", scores)):
            for i, value in enumerate(values):
                row = " / ".join(
                    f"{t[k][key + '_below'][i] / t[k]['count']:.3f}" if t[k]["count"] else "-"
                    for k in KINDS)
                print(f"  {key} < {value:<6} {row}")


if __name__ == "__main__":
    main(sys.argv[1:])
