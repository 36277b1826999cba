#!/usr/bin/env python3
"""The largest gap in each stream around chosen run times, from a recording.

For each time T (run time, s) and each topic, the longest interval between two consecutive
samples the writers published (stamp_published_ns) from T - before to T + after: what a drill's
action (a restart, a kill) did to the streams the loop needs. Read-only on the recording.

  scripts/stream_gaps.py runs/drill-restart-backup/recording.sqlite --at 10 20 30
  scripts/stream_gaps.py REC --at 12.5 --topics us/frame us/poi --before 0.2 --after 1
"""
import argparse
import sqlite3
import sys

DEFAULT_TOPICS = ["us/frame", "us/poi", "motion/predicted", "robot/command", "surgeon/command", "robot/state"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recording", help="a beatsync recording (SQLite)")
    ap.add_argument("--at", type=float, nargs="+", required=True, help="run times, s")
    ap.add_argument("--topics", nargs="+", default=DEFAULT_TOPICS, help="topics (default: %(default)s)")
    ap.add_argument("--before", type=float, default=0.5, help="window start before each time, s")
    ap.add_argument("--after", type=float, default=2.5, help="window end after each time, s")
    args = ap.parse_args()
    try:
        db = sqlite3.connect(f"file:{args.recording}?mode=ro", uri=True)
        run = dict(db.execute("select key, value from run"))
    except sqlite3.Error as e:
        sys.exit(f"{args.recording}: not a beatsync recording ({e})")
    if "epoch_ns" not in run:
        sys.exit(f"{args.recording}: table run has no epoch_ns")
    epoch = int(run["epoch_ns"])
    tables = {r[0] for r in db.execute("select name from sqlite_master where type = 'table'")}
    for topic in args.topics:
        if topic.replace("/", "_") not in tables:
            sys.exit(f"{args.recording}: no table {topic.replace('/', '_')} (topic {topic})")
    print("| t s | " + " | ".join(args.topics) + " |")
    print("|---|" + "---|" * len(args.topics))
    for t in args.at:
        lo, hi = epoch + int((t - args.before) * 1e9), epoch + int((t + args.after) * 1e9)
        cells = []
        for topic in args.topics:
            table = topic.replace("/", "_")
            stamps = [r[0] for r in db.execute(
                f'select stamp_published_ns from "{table}" where stamp_published_ns between ? and ? '
                "order by stamp_published_ns", (lo, hi))]
            gaps = [b - a for a, b in zip(stamps, stamps[1:])]
            cells.append(f"{max(gaps) / 1e6:.0f} ms" if gaps else "none")
        print(f"| {t:g} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
