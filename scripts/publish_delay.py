#!/usr/bin/env python3
"""How long each sample of a topic took from its acquisition to its write, from a recording.

stamp_published_ns - stamp_acquired_ns per sample (both the writer's own clock): for
robot/state, the robot's tick to the moment its state went to Fast DDS (through the
HandoffWriter's thread). Read-only on the recording.

  scripts/publish_delay.py runs/bowthorpe2016-us-*/recording.sqlite
  scripts/publish_delay.py REC --topic motion/predicted
"""
import argparse
import sqlite3
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recordings", nargs="+", help="beatsync recordings (SQLite)")
    ap.add_argument("--topic", default="robot/state", help="topic (default: %(default)s)")
    args = ap.parse_args()
    table = args.topic.replace("/", "_")
    for path in args.recordings:
        try:
            db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
            rows = db.execute(f"SELECT stamp_published_ns - stamp_acquired_ns FROM {table}").fetchall()
        except sqlite3.Error as e:
            sys.exit(f"publish_delay.py: {path}: {e}")
        d = sorted(r[0] / 1e3 for r in rows)
        if not d:
            sys.exit(f"publish_delay.py: {path}: no {args.topic} samples")
        n = len(d)
        print(f"{path}: {args.topic} {n} samples, acquired -> published us: p50 {d[n // 2]:.0f}  "
              f"p99 {d[min(n - 1, int(0.99 * n))]:.0f}  max {d[-1]:.0f}")


if __name__ == "__main__":
    main()
