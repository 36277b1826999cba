#!/usr/bin/env python3
"""The timeline of a drill (beatsync-drill): the safety mode and its reason, the tool's distance
past the tissue (tool - true POI), the tracking error, and the drill's steps with what the
monitor detected.

usage: plot_drill.py RECORDING REPORT_JSON OUT_PNG
"""
import argparse
import bisect
import json
import sqlite3

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MODE_COLOURS = {"TRACKING": "#cfe8cf", "FEEDBACK_ONLY": "#fde9b5", "RETRACT": "#f7c6c6", "ESTOP": "#d08080"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("recording")
    ap.add_argument("report")
    ap.add_argument("out")
    a = ap.parse_args()
    with open(a.report) as f:
        report = json.load(f)
    db = sqlite3.connect(a.recording)
    epoch = int(db.execute("SELECT value FROM run WHERE key = 'epoch_ns'").fetchone()[0])
    s = lambda ns: (ns - epoch) * 1e-9  # noqa: E731
    truth = db.execute("SELECT stamp_acquired_ns, poi_m FROM sim_truth ORDER BY 1").fetchall()
    tt = [s(r[0]) for r in truth]
    tp = [r[1] for r in truth]
    surgeon = db.execute("SELECT stamp_acquired_ns, offset_m FROM surgeon_command ORDER BY 1").fetchall()
    st = [s(r[0]) for r in surgeon]
    t, past, err = [], [], []
    for ns, y in db.execute("SELECT stamp_acquired_ns, position_m FROM robot_state ORDER BY 1"):
        x = s(ns)
        i = bisect.bisect_left(tt, x)
        if i <= 0 or i >= len(tt) or x < 0:
            continue
        f = (x - tt[i - 1]) / (tt[i] - tt[i - 1]) if tt[i] > tt[i - 1] else 0.0
        poi = tp[i - 1] + f * (tp[i] - tp[i - 1])
        k = max(0, bisect.bisect_right(st, x) - 1)
        t.append(x)
        past.append(1e3 * (y - poi))
        err.append(1e3 * ((y - poi) - surgeon[k][1]) if surgeon else 0.0)
    changes = report.get("safety_changes", [])
    end = report.get("duration_s", t[-1] if t else 1.0)

    fig, ax = plt.subplots(3, 1, figsize=(12, 8), sharex=True, gridspec_kw={"height_ratios": [1, 2, 2]})
    for i, c in enumerate(changes):
        t0 = max(c["t_s"], 0.0)
        t1 = changes[i + 1]["t_s"] if i + 1 < len(changes) else end
        if t1 <= 0:
            continue
        ax[0].axvspan(t0, t1, color=MODE_COLOURS.get(c["mode"], "#dddddd"))
        if c["t_s"] >= 0 and c["mode"] != "TRACKING":
            ax[0].text(t0, 0.5, " " + c["mode"] + ": " + c["reason"][:60], fontsize=7, va="center", rotation=0)
    ax[0].set_yticks([])
    ax[0].set_ylabel("mode")
    ax[0].set_title("drill %s: %s" % (report.get("drill", "?"), report.get("verdict", "?")))
    ax[1].plot(t, past, lw=0.8, color="tab:red", label="tool - true POI (> 0: past the tissue)")
    ax[1].axhline(0.0, color="k", lw=0.8)
    ax[1].set_ylabel("mm")
    ax[1].legend(loc="lower left", fontsize=8)
    ax[2].plot(t, err, lw=0.8, label="tracking error")
    ax[2].set_ylabel("mm")
    ax[2].set_xlabel("run time, s")
    ax[2].legend(loc="lower left", fontsize=8)
    for step in report.get("steps", []):
        for axis in ax:
            axis.axvline(step["t_s"], color="tab:purple", lw=1.0, ls="--")
            if step.get("duration_s", 0) > 0:  # a fault's span
                axis.axvspan(step["t_s"], step["t_s"] + step["duration_s"], color="tab:purple", alpha=0.12)
        label = " %s %s" % (step["action"], step["node"])
        if step.get("topic"):
            label += " " + step["topic"]
        if step.get("step_ms"):
            label += " %+g ms" % step["step_ms"]
        ax[1].text(step["t_s"], ax[1].get_ylim()[1], label, fontsize=8, color="tab:purple", va="top")
    for c in report.get("criteria", []):
        if c["criterion"] in ("detection", "rhythm_detected") and c["value"] is not None:
            for ch in changes:
                if ch["mode"] != "TRACKING" and ch["reason"] and ch["reason"] in c["detail"]:
                    ax[0].plot([ch["t_s"]], [0.2], marker="v", color="k")
                    break
    ax[2].set_xlim(0, end)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
