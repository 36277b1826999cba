#!/usr/bin/env python3
"""Runs beatsync-bench MODE over seeds and scenarios and prints markdown tables for
docs/results.md: mean over the seeds of every metric per row, and the ratio of our best row
to the best paper row in the same run.

  scripts/bench_tables.py predict            # open-loop prediction, seeds 1..5, 3 scenarios
  scripts/bench_tables.py track --seeds 1 2  # closed-loop tracking
  scripts/bench_tables.py track --model-oracle --scenarios bebek2007-ecg  # with the causal bound
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, "build", "bin", "beatsync-bench")
SCENARIOS = ["bowthorpe2016-us", "bowthorpe-multirate", "bebek2007-ecg"]


def run(mode, scenario, seed, extra=()):
    out = subprocess.run([BENCH, mode, "--scenario", scenario, "--seed", str(seed), "--json", "-", *extra],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def fmt(values):
    m = statistics.mean(values)
    if len(values) > 1:
        return f"{m:.3f} ± {statistics.stdev(values):.3f}"
    return f"{m:.3f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["predict", "track"])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--scenarios", nargs="+", default=SCENARIOS)
    ap.add_argument("--metric", default="rms_mm", help="metric for the ours/best-paper ratio")
    ap.add_argument("--model-oracle", action="store_true",
                    help="track: also our rows with the model oracle's estimate (the causal bound)")
    args = ap.parse_args()
    extra = ["--model-oracle"] if args.model_oracle and args.mode == "track" else []
    for scenario in args.scenarios:
        runs = [run(args.mode, scenario, s, extra) for s in args.seeds]
        rows = [r["method"] for r in runs[0]["rows"]]
        print(f"\n#### {scenario} (seeds {', '.join(map(str, args.seeds))})\n")
        if args.mode == "predict":
            print("| method | paper's | MAE mm | ISE mm² | peak mm | RMS mm | RMS at horizon mm |")
            print("|---|---|---|---|---|---|---|")
        else:
            print("| method | paper's | MAE mm | ISE mm² | peak mm | RMS mm | paper MAE / ISE / peak / RMS |")
            print("|---|---|---|---|---|---|---|")
        for i, name in enumerate(rows):
            rs = [run_["rows"][i] for run_ in runs]
            kind = ("floor" if rs[0].get("exact_reference")
                    else ("bound" if rs[0].get("oracle_knows_breathing", True) else "model") if rs[0].get("model_oracle")
                    else "yes" if rs[0]["paper_method"] else "ours")
            cells = [fmt([r[k] for r in rs]) for k in ("mae_mm", "ise_mm2", "peak_mm", "rms_mm")]
            if args.mode == "predict":
                last = fmt([r["horizon"]["rms_mm"] for r in rs])
            else:
                p = rs[0].get("paper")
                last = " / ".join("-" if (p is None or p[k] is None) else f"{p[k]:g}"
                                  for k in ("mae_mm", "ise_mm2", "peak_mm", "rms_mm")) if p else "-"
            print(f"| {name} | {kind} | " + " | ".join(cells) + f" | {last} |")
        # Per seed: our best row against the best paper row (exact reference left out).
        def own(run_):
            return [r[args.metric] for r in run_["rows"] if not r["paper_method"] and not r.get("model_oracle")]

        ratios = []
        for run_ in runs:
            paper = [r[args.metric] for r in run_["rows"] if r["paper_method"] and not r.get("exact_reference")]
            ours = own(run_)
            ratios.append(min(ours) / min(paper))
        print(f"\nours / best paper row ({args.metric}), per seed: " +
              ", ".join(f"{x:.2f}" for x in ratios) + f"; worst {max(ratios):.2f}")
        if args.mode == "track":
            floors = [[r for r in run_["rows"] if r.get("exact_reference")] for run_ in runs]
            if floors[0]:
                over = [min(own(run_)) / f[0][args.metric] for run_, f in zip(runs, floors)]
                print(f"ours / exact-reference floor ({args.metric}), per seed: " + ", ".join(f"{x:.2f}" for x in over))
            for name in [r["method"] for r in runs[0]["rows"] if r.get("model_oracle")]:
                bound = [next(r[args.metric] for r in run_["rows"] if r["method"] == name) for run_ in runs]
                print(f"ours / {name} ({args.metric}), per seed: " +
                      ", ".join(f"{min(own(run_)) / b:.2f}" for run_, b in zip(runs, bound)))
                if floors[0]:
                    print(f"{name} / exact-reference floor ({args.metric}), per seed: " +
                          ", ".join(f"{b / f[0][args.metric]:.2f}" for b, f in zip(bound, floors)))


if __name__ == "__main__":
    sys.exit(main())
