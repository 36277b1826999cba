#!/usr/bin/env python3
"""Per-hop p99 of several runs' intervals pooled, set against a baseline's.

Each FILE is a `beatsync-live --json ... --json-hop-samples` summary. One run's p99 is its 1 %
slowest intervals, which the host's stalls in that run move by more than the costs the scripts
measure (docs/results.md, "Console"); pooling every round's intervals weighs the rounds alike.

  scripts/pooled_hops.py --runs open open1.json open2.json --runs secure secure1.json secure2.json

The first --runs is the baseline; the others are printed with their ratio to it. A file that is
missing, is not JSON, or has no hop intervals is named on stderr and left out.
"""
import argparse
import json
import sys


def p99(values):
    values = sorted(values)
    return values[min(len(values) - 1, int(0.99 * len(values)))] if values else None


def intervals(paths):
    """hop -> every interval of the runs in `paths`, ms; and how many runs had any."""
    pooled, used = {}, 0
    for path in paths:
        try:
            with open(path) as f:
                summary = json.load(f)
        except (OSError, ValueError) as e:
            print(f"pooled_hops.py: {path}: left out ({e})", file=sys.stderr)
            continue
        hops = [h for h in summary.get("hops", []) if "samples_ms" in h]
        if not hops:
            print(f"pooled_hops.py: {path}: left out (no hop intervals: run beatsync-live with --json-hop-samples)",
                  file=sys.stderr)
            continue
        used += 1
        for h in hops:
            pooled.setdefault(h["hop"], []).extend(h["samples_ms"])
    return pooled, used


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", nargs="+", action="append", required=True, metavar=("LABEL", "FILE"),
                        help="a label, then the summaries of its runs (the first --runs is the baseline)")
    args = parser.parse_args()
    sets = []
    for entry in args.runs:
        if len(entry) < 2:
            parser.error(f"--runs {entry[0]}: give the label, then at least one summary file")
        pooled, used = intervals(entry[1:])
        sets.append((entry[0], pooled, used))
    base_label, base, base_used = sets[0]
    if not base:
        sys.exit(f"pooled_hops.py: no hop intervals in the baseline '{base_label}'")
    header = f"  {'hop p99, ms':14s}{base_label + f' ({base_used})':>18s}"
    for label, _, used in sets[1:]:
        header += f"{label + f' ({used})':>18s}{'ratio':>8s}"
    print(header)
    for hop, values in base.items():
        b = p99(values)
        line = f"  {hop:14s}{b:18.3f}"
        for _, pooled, _ in sets[1:]:
            v = p99(pooled.get(hop, []))
            line += f"{v:18.3f}{v / b:8.2f}" if v is not None and b else f"{'-':>18s}{'-':>8s}"
        print(line + f"   ({len(values)} intervals in the baseline)")


if __name__ == "__main__":
    main()
