#!/usr/bin/env python3
"""How far each measured POI was from the forecast the loop followed when it was taken.

For every valid us/poi of a recording received while the safety monitor said TRACKING: the
newest valid motion/predicted whose t0 is at most the measurement's acquisition (and at most
--max-forecast-age-s before it), read at the acquisition by linear interpolation in its
horizon; the error is measured - forecast. This is the comparison the monitor's forecast
watch makes (components/safety_monitor/include/beatsync/safety_monitor/forecast_watch.hpp),
on the recorded samples: the stamps of one recording are taken on one clock (two carts with
their clocks apart are compared without the monitor's offset correction). Read-only.

  scripts/forecast_error.py runs/*/recording.sqlite
  scripts/forecast_error.py REC --over 3.0       # also list the errors above 3 mm
"""
import argparse
import bisect
import sqlite3
import struct
import sys


def errors(path, max_age_s):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    forecasts = db.execute("SELECT t0_ns, dt_s, poi_m FROM motion_predicted WHERE valid = 1 AND dt_s > 0 "
                           "ORDER BY t0_ns").fetchall()
    t0s = [f[0] for f in forecasts]
    modes = db.execute("SELECT stamp_acquired_ns, mode FROM safety_mode ORDER BY stamp_acquired_ns").fetchall()
    mode_t = [m[0] for m in modes]
    epoch = dict(db.execute("SELECT key, value FROM run")).get("epoch_ns")
    epoch = int(epoch) if epoch else 0
    out = []
    for acquired, received, poi in db.execute("SELECT stamp_acquired_ns, reception_ns, poi_position_m FROM us_poi "
                                              "WHERE valid = 1 ORDER BY stamp_acquired_ns"):
        m = bisect.bisect_right(mode_t, received) - 1
        if m < 0 or modes[m][1] != "TRACKING":
            continue
        i = bisect.bisect_right(t0s, acquired) - 1
        if i < 0:
            continue
        t0, dt, blob = forecasts[i]
        offset = (acquired - t0) / 1e9
        values = struct.unpack(f"<{len(blob) // 8}d", blob)
        k = offset / dt
        if offset > max_age_s or k > len(values) - 1:
            continue
        j = int(k)
        forecast = values[j] if j + 1 >= len(values) else values[j] + (k - j) * (values[j + 1] - values[j])
        out.append(((acquired - epoch) / 1e9, (received - epoch) / 1e9, (poi - forecast) * 1e3))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recordings", nargs="+", help="beatsync recordings (SQLite)")
    ap.add_argument("--over", type=float, default=None, help="list the errors above this many mm")
    ap.add_argument("--max-forecast-age-s", type=float, default=0.05,
                    help="a forecast made longer before the acquisition is not compared (default: %(default)s)")
    args = ap.parse_args()
    print("| recording | judged | p99 mm | max mm | at t s (received) |")
    print("|---|---|---|---|---|")
    for path in args.recordings:
        try:
            e = errors(path, args.max_forecast_age_s)
        except (sqlite3.Error, struct.error) as x:
            sys.exit(f"forecast_error.py: {path}: {x}")
        if not e:
            print(f"| {path} | 0 | | | |")
            continue
        a = sorted(abs(x[2]) for x in e)
        worst = max(e, key=lambda x: abs(x[2]))
        print(f"| {path} | {len(a)} | {a[int(0.99 * (len(a) - 1))]:.2f} | {worst[2]:+.2f} | {worst[0]:.3f} ({worst[1]:.3f}) |")
        if args.over is not None:
            for t, r, x in e:
                if abs(x) > args.over:
                    print(f"|   acquired {t:.3f} s | received {r:.3f} s | | {x:+.2f} | |")


if __name__ == "__main__":
    main()
