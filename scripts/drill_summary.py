#!/usr/bin/env python3
"""One table over drill reports (beatsync-drill's report.json): per criterion and kind of step,
how many were judged, passed, failed (and failed inside a measured host stall), and the
values' median and worst against the limit.

  scripts/drill_summary.py runs/drill-benchmark/*/report.json
"""
import json
import statistics
import sys


def kind(step):
    # "kill imaging at 8.00 s" -> "kill imaging"; "freeze_frames by simulator at ..." -> "freeze_frames";
    # "clock_step +50.0 ms of motion-predictor at ..." -> "clock_step +50.0 ms of motion-predictor"
    head = step.split(" at ")[0]
    suffix = " (ownership back)" if "(ownership back)" in step else ""
    suffix = suffix or (" (after)" if "(after" in step else "")
    if head.startswith(("freeze_frames", "corrupt_frames", "arrhythmia")):
        return head.split(" by ")[0] + suffix
    return head + suffix


def main(paths):
    if not paths:
        sys.exit("drill_summary: no report.json given")
    rows = {}
    verdicts = []
    for p in paths:
        try:
            r = json.load(open(p))
        except (OSError, json.JSONDecodeError) as e:
            sys.exit(f"drill_summary: {p}: {e}")
        verdicts.append((r.get("drill", p), r.get("verdict", "?"), r.get("failed", 0), r.get("failed_in_host_stalls", 0),
                         len(r.get("criteria", [])), r.get("host_stalls", 0)))
        for c in r.get("criteria", []):
            key = (kind(c["step"]), c["criterion"], c.get("unit", ""))
            rows.setdefault(key, []).append(c)
    print("| drill | verdict | criteria | failed | failed in host stalls | host stalls |")
    print("|---|---|---|---|---|---|")
    for d, v, f, fs, n, hs in verdicts:
        print(f"| {d} | {v} | {n} | {f} | {fs} | {hs} |")
    print()
    print("| step | criterion | judged | passed | failed | in host stalls | median | worst | limit | unit |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (k, name, unit), cs in sorted(rows.items()):
        vals = [c["value"] for c in cs if c.get("value") is not None]
        lims = [c["limit"] for c in cs if c.get("limit") is not None]
        passed = sum(1 for c in cs if c["pass"])
        stalled = sum(1 for c in cs if not c["pass"] and c.get("in_host_stall"))
        failed = len(cs) - passed - stalled
        med = f"{statistics.median(vals):.3f}" if vals else "-"
        worst = f"{max(vals):.3f}" if vals else "-"
        lim = f"{min(lims):.3f}" if lims else "-"
        print(f"| {k} | {name} | {len(cs)} | {passed} | {failed} | {stalled} | {med} | {worst} | {lim} | {unit} |")


if __name__ == "__main__":
    main(sys.argv[1:])
