#!/usr/bin/env python3
"""How long discovery took in a recorded run, as the recorder saw it.

The recorder starts last; every node writes `health`, so its health reader matching one writer
per node means it has discovered every node, and each topic's reader reaching its final number
of matched writers means every writer of that topic was found. Prints, per topic, the time from
the recorder's start to its last match before the run's epoch (the streams' start), and the
largest: the run's discovery time.

    scripts/discovery_time.py runs/RUN/recording.sqlite [--json]
"""
import argparse
import json
import sqlite3
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recording")
    ap.add_argument("--json", action="store_true", help="print JSON instead of a table")
    a = ap.parse_args()
    try:
        db = sqlite3.connect(f"file:{a.recording}?mode=ro", uri=True)
        run = dict(db.execute("SELECT key, value FROM run"))
        rows = db.execute(
            "SELECT topic, system_ns, matched_count FROM events WHERE side = 'reader' AND kind = 'matched' ORDER BY system_ns"
        ).fetchall()
    except sqlite3.Error as e:
        sys.exit(f"discovery_time.py: {a.recording}: {e}")
    for key in ("started_ns", "epoch_ns"):
        if key not in run:
            sys.exit(f"discovery_time.py: {a.recording}: the run table has no '{key}'")
    started, epoch = int(run["started_ns"]), int(run["epoch_ns"])
    topics = {}
    for topic, t, matched in rows:
        if t > epoch:
            continue  # a later match is a restart, not discovery
        best = topics.get(topic)
        if best is None or matched >= best[0]:
            topics[topic] = (matched, t)
    if not topics:
        sys.exit(f"discovery_time.py: {a.recording}: no reader matched before the epoch")
    out = {topic: {"writers": m, "s": (t - started) / 1e9} for topic, (m, t) in sorted(topics.items())}
    worst = max(out.items(), key=lambda kv: kv[1]["s"])
    summary = {"recording": a.recording, "dds_profile": run.get("dds_profile", ""), "topics": out,
               "discovery_s": worst[1]["s"], "last_topic": worst[0],
               "nodes_seen": out.get("health", {}).get("writers", 0)}
    if a.json:
        print(json.dumps(summary, indent=2))
        return
    print(f"{a.recording} ({summary['dds_profile']}): recorder start to each topic's last match")
    for topic, v in out.items():
        print(f"  {topic:18s} {v['writers']:3d} writers  {v['s']:7.3f} s")
    print(f"discovery {summary['discovery_s']:.3f} s (last: {summary['last_topic']}); "
          f"{summary['nodes_seen']} nodes' health")


if __name__ == "__main__":
    main()
