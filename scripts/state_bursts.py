#!/usr/bin/env python3
"""The robot's states that came under half a control period after the one before (a tick a
host stall held up, served with the next one), and what the controller commanded next.

For each such pair while a controller held robot/command and the robot was not retracting:
the largest |command| from 100 to 40 ms before it (before the stall), the largest |command| and the largest step
between two commands in the 80 ms after it. A law that takes each state for one period swings
its command to the input limit there (controller/state_cadence.hpp).

  scripts/state_bursts.py RECORDING.sqlite [RECORDING.sqlite ...] [--writer controller-primary]
      [--period-ms 10] [--after-s 5] [--limit-a 2.95] [--list]
"""
import argparse
import sqlite3
import sys


def bursts(path, writer, period_ns, after_s):
    try:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        tables = {r[0] for r in db.execute("select name from sqlite_master where type='table'")}
    except sqlite3.Error as e:
        sys.exit(f"state_bursts: {path}: {e}")
    for t in ("robot_state", "robot_command"):
        if t not in tables:
            sys.exit(f"state_bursts: {path}: no table '{t}' (was the robot in the run?)")
    states = db.execute("select stamp_acquired_ns, retracting, command_source from robot_state "
                        "order by stamp_acquired_ns").fetchall()
    if not states:
        sys.exit(f"state_bursts: {path}: table 'robot_state' is empty")
    commands = db.execute("select stamp_acquired_ns, current_a from robot_command where source_id = ? "
                          "order by stamp_acquired_ns", (writer,)).fetchall()
    if not commands:
        sys.exit(f"state_bursts: {path}: no robot_command sample from '{writer}'")
    t0 = states[0][0]
    out = []
    for a, b in zip(states, states[1:]):
        if b[0] - a[0] >= period_ns / 2 or a[1] or a[2] != writer or a[0] - t0 < after_s * 1e9:
            continue
        before = [u for t, u in commands if a[0] - 100e6 <= t < a[0] - 40e6]  # before the stall
        after = [u for t, u in commands if a[0] - 1e6 <= t <= a[0] + 80e6]
        if not before or not after:
            continue
        step = max((abs(y - x) for x, y in zip(after, after[1:])), default=0.0)
        out.append(((a[0] - t0) * 1e-9, max(map(abs, before)), max(map(abs, after)), step))
    return len(states), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("recordings", nargs="+")
    ap.add_argument("--writer", default="controller-primary", help="the controller whose commands are read")
    ap.add_argument("--period-ms", type=float, default=10.0, help="the control period, ms")
    ap.add_argument("--after-s", type=float, default=5.0, help="leave out the first seconds (the approach), s")
    ap.add_argument("--limit-a", type=float, default=2.95, help="a command at least this large counts as at the limit, A")
    ap.add_argument("--list", action="store_true", help="one line per pair as well")
    o = ap.parse_args()
    if o.period_ms <= 0:
        sys.exit("state_bursts: --period-ms must be > 0")
    print("| recording | states | pairs under half a period | at the limit within 80 ms | median step after, A | largest step after, A |")
    print("|---|---|---|---|---|---|")
    for path in o.recordings:
        n, pairs = bursts(path, o.writer, o.period_ms * 1e6, o.after_s)
        at_limit = sum(1 for p in pairs if p[2] >= o.limit_a)
        steps = sorted(p[3] for p in pairs)
        median = f"{steps[len(steps) // 2]:.2f}" if steps else "-"
        largest = f"{steps[-1]:.2f}" if steps else "-"
        print(f"| {path} | {n} | {len(pairs)} | {at_limit} | {median} | {largest} |")
        if o.list:
            for t, b, a, s in pairs:
                print(f"|   t = {t:.3f} s | | max |u| before {b:.2f} A | after {a:.2f} A | step {s:.2f} A | |")


if __name__ == "__main__":
    main()
