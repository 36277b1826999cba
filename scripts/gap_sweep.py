#!/usr/bin/env python3
"""Both sides of the safety monitor's ride-through line: gaps of chosen lengths in one stream.

Runs beatsync-live (scenario bowthorpe2016-us) and, once it tracks, freezes one node (SIGSTOP,
then SIGCONT) for each gap length in turn, a few seconds apart: its stream falls silent for that
long. Then, from the run's recording, for each gap: what the monitor decided (rode through, or
retracted and when it tracked again) and the tracking error ((tool - POI) - surgeon offset,
against the simulator's truth) from the gap's start to 0.5 s after it, beside the error over the
run's unperturbed stretches.

  scripts/gap_sweep.py --node beatsync-motion-predictor --gaps 20 30 50 80 120 200 --out runs/gaps
  scripts/gap_sweep.py --monitor-set ride_through_s=0.3 ...   # the far side: what riding through would do
"""
import argparse
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time


def pids_of(program):
    out = subprocess.run(["pgrep", "-x", program[:15]], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--node", default="beatsync-motion-predictor", help="the program to freeze")
    ap.add_argument("--gaps", type=float, nargs="+", default=[20, 30, 50, 80, 120, 200], help="gap lengths, ms")
    ap.add_argument("--spacing", type=float, default=5.0, help="seconds between gaps")
    ap.add_argument("--first", type=float, default=10.0, help="seconds after the run starts to the first gap")
    ap.add_argument("--out", default="runs/gaps", help="output folder (recording, report)")
    ap.add_argument("--json", help="write the table as JSON here")
    ap.add_argument("--monitor-set", action="append", default=[],
                    help="a safety-monitor parameter for this run, key=value (repeatable), e.g. ride_through_s=0.3")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.makedirs(args.out, exist_ok=True)
    manifest = os.path.join(root, "deploy/manifests/single-host.yaml")
    if args.monitor_set:
        # The manifest with the monitor's arguments extended (the line "args: []" after its executable).
        text = open(manifest).read()
        anchor = "    executable: beatsync-safety-monitor\n    args: []"
        if anchor not in text:
            sys.exit(f"gap_sweep: {manifest}: no '{anchor.strip()}' to extend with --monitor-set")
        extra = ", ".join(f'--set, "{kv}"' for kv in args.monitor_set)
        text = text.replace(anchor, f"    executable: beatsync-safety-monitor\n    args: [{extra}]")
        manifest = os.path.join(args.out, "manifest.yaml")
        with open(manifest, "w") as f:
            f.write(text)
    duration = args.first + args.spacing * len(args.gaps) + 3
    env = dict(os.environ, BEATSYNC_CONFIG_DIR=os.path.join(root, "config"))
    live = subprocess.Popen([os.path.join(root, "build/bin/beatsync-live"), "--scenario", "bowthorpe2016-us",
                             "--duration", str(duration), "--manifest", manifest, "--output-dir", args.out, "--json", os.path.join(args.out, "summary.json")],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # The run's clock starts when the simulator does: wait for the node, then for the first gap.
    deadline = time.monotonic() + 30
    while not pids_of(args.node) and time.monotonic() < deadline:
        time.sleep(0.05)
    pids = pids_of(args.node)
    if not pids:
        live.kill()
        sys.exit(f"gap_sweep: {args.node} did not start")
    started = time.monotonic()
    frozen = []  # (wall seconds since the node started, requested gap ms)
    for i, gap in enumerate(args.gaps):
        time.sleep(max(0.0, started + args.first + i * args.spacing - time.monotonic()))
        t0 = time.monotonic()
        for p in pids:
            os.kill(p, signal.SIGSTOP)
        time.sleep(gap / 1e3)
        for p in pids:
            os.kill(p, signal.SIGCONT)
        frozen.append((t0 - started, gap, (time.monotonic() - t0) * 1e3))
    out, _ = live.communicate()
    if live.returncode != 0:
        print(out[-4000:])
        sys.exit(f"gap_sweep: beatsync-live exited {live.returncode}")
    db = sqlite3.connect(os.path.join(args.out, "recording.sqlite"))
    # The run's t = 0: the simulator's first truth sample.
    t0_ns = db.execute("SELECT min(stamp_acquired_ns) FROM sim_truth").fetchone()[0]
    # The node's start in run time: its first sample after launch is close enough to place the
    # gaps; each gap is then found exactly as the silence in its stream.
    topic_table = {"beatsync-motion-predictor": "motion_predicted", "beatsync-haptic-master": "surgeon_command",
                   "beatsync-imaging": "us_poi", "beatsync-ecg-detector": "ecg_wave"}[args.node]
    recv = [r[0] for r in db.execute(f"SELECT reception_ns FROM {topic_table} ORDER BY reception_ns")]
    silences = sorted(((b - a) / 1e6, (a - t0_ns) / 1e9) for a, b in zip(recv, recv[1:]))[::-1]
    modes = [((r[0] - t0_ns) / 1e9, r[1], r[2]) for r in
             db.execute("SELECT stamp_acquired_ns, mode, reason FROM safety_mode ORDER BY stamp_acquired_ns")]
    state = [((r[0] - t0_ns) / 1e9, r[1]) for r in db.execute("SELECT stamp_acquired_ns, position_m FROM robot_state")]
    truth = dict((round((r[0] - t0_ns) / 1e7), r[1]) for r in db.execute("SELECT stamp_acquired_ns, poi_m FROM sim_truth"))
    surgeon = [((r[0] - t0_ns) / 1e9, r[1]) for r in
               db.execute("SELECT stamp_acquired_ns, offset_m FROM surgeon_command ORDER BY stamp_acquired_ns")]

    def offset_at(t):
        lo, hi = 0, len(surgeon)
        while lo < hi:
            mid = (lo + hi) // 2
            if surgeon[mid][0] <= t:
                lo = mid + 1
            else:
                hi = mid
        return surgeon[max(0, lo - 1)][1]

    def errors(a, b):
        e = []
        for t, pos in state:
            if a <= t < b:
                k = int(round(t * 100))
                if k in truth:
                    e.append(1e3 * ((pos - truth[k]) - offset_at(t)))
        return e

    # The longest silences are the gaps (one per requested gap, matched in time order).
    found = sorted(silences[:len(args.gaps)], key=lambda s: s[1])
    rows = []
    for (wall, gap, held), (silence_ms, at) in zip(frozen, found):
        e = errors(at, at + silence_ms / 1e3 + 0.5)
        retract = [m for m in modes if at <= m[0] < at + 3 and m[1] == "RETRACT"]
        back = [m for m in modes if retract and m[0] > retract[0][0] and m[1] == "TRACKING"]
        rows.append({"gap_ms": gap, "node_frozen_ms": round(held, 1), "stream_silent_ms": round(silence_ms, 1),
                     "at_s": round(at, 3), "retracted": bool(retract),
                     "retract_reason": retract[0][2] if retract else "",
                     "tracking_again_s": round(back[0][0] - at, 3) if back else None,
                     "mae_mm": round(sum(abs(x) for x in e) / len(e), 3) if e else None,
                     "peak_mm": round(max(abs(x) for x in e), 3) if e else None})
    quiet = errors(5.0, found[0][1] - 0.5)
    print(f"gaps in {topic_table.replace('_', '/')} (freezing {args.node}); error against the truth, mm")
    print(f"{'gap ms':>7} {'silent ms':>9} {'at s':>7} | {'decision':<28} | {'MAE':>6} {'peak':>6}")
    for r in rows:
        what = (f"retract, TRACKING +{r['tracking_again_s']} s" if r["retracted"] and r["tracking_again_s"]
                else "retract" if r["retracted"] else "ridden through")
        print(f"{r['gap_ms']:7.0f} {r['stream_silent_ms']:9.1f} {r['at_s']:7.2f} | {what:<28} | {r['mae_mm']:6.3f} {r['peak_mm']:6.3f}")
    q = {"mae_mm": sum(abs(x) for x in quiet) / len(quiet), "peak_mm": max(abs(x) for x in quiet)}
    print(f"before the gaps (5 s to the first): MAE {q['mae_mm']:.3f}, peak {q['peak_mm']:.3f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"node": args.node, "rows": rows, "before_gaps": q}, f, indent=1)


if __name__ == "__main__":
    main()
