#!/usr/bin/env bash
# What DDS-Security costs: the open system, the secure one, and the secure one with the session-key
# memo off (BEATSYNC_SESSION_KEY_MEMO=off: every decoded message derives its key, as Fast DDS
# 2.9.1 does by itself), one after the other, on the same scenario, seed and duration, all at
# normal scheduling (single-host-normal-scheduling.yaml and single-host-secure.yaml, which runs
# so). Prints tracking, per-hop and per-topic latency, deadline misses, CPU per node and discovery
# time side by side, per round and over the rounds, and every round's hop intervals pooled
# (scripts/pooled_hops.py; docs/results.md, "Security").
#
#   scripts/security_cost.sh OUT_DIR [DURATION_S] [ROUNDS] [KEYSTORE_OPTION ...]
# KEYSTORE_OPTION: make-keystore.sh init's --rtps, --command, --frames, --others KIND. With
# ROUNDS > 1 it runs the three that often and says, per round, which streams did not flow; the
# table is the first round in which every stream flowed in all three, the summary every such round.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: security_cost.sh OUT_DIR [DURATION_S] [--frames KIND]}"
duration="${2:-30}"
rounds="${3:-1}"
shift 3 || shift $#
keystore_options=("$@")
[ ! -e "$out" ] || { echo "security_cost.sh: '$out' exists; give a new folder" >&2; exit 1; }
mkdir -p "$out"
deploy/security/make-keystore.sh init "$out/keystore" "${keystore_options[@]}" >"$out/keystore.txt"
for round in $(seq 1 "$rounds"); do
  build/bin/beatsync-live --manifest deploy/manifests/single-host-normal-scheduling.yaml --duration "$duration" \
    --output-dir "$out/open$round" --json "$out/open$round.json" --json-hop-samples --no-plots >"$out/open$round.log" 2>&1 || true
  build/bin/beatsync-live --manifest deploy/manifests/single-host-secure.yaml --var "KEYSTORE=$out/keystore" \
    --duration "$duration" --output-dir "$out/secure$round" --json "$out/secure$round.json" --json-hop-samples --no-plots \
    >"$out/secure$round.log" 2>&1 || true
  BEATSYNC_SESSION_KEY_MEMO=off build/bin/beatsync-live --manifest deploy/manifests/single-host-secure.yaml \
    --var "KEYSTORE=$out/keystore" --duration "$duration" --output-dir "$out/nomemo$round" \
    --json "$out/nomemo$round.json" --json-hop-samples --no-plots >"$out/nomemo$round.log" 2>&1 || true
  for run in open secure nomemo; do
    scripts/discovery_time.py "$out/$run$round/recording.sqlite" --json >"$out/$run$round-discovery.json" 2>/dev/null || true
  done
  rm -f "$out"/*"$round"/recording.sqlite
done
python3 - "$out" "$(cat "$out/keystore.txt")" "$rounds" <<'PY'
import json, statistics, sys
out, keystore, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
runs = ("open", "secure", "nomemo")
loop = ["us/frame", "us/poi", "ecg/samples", "ecg/wave", "heart/state", "motion/predicted", "surgeon/command",
        "haptic/feedback", "robot/state", "robot/command", "safety/mode", "sim/truth", "health"]
def load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None
cpu = lambda x: sum(v["mean"] for v in x["cpu_percent"].values())
hop = lambda x: {h["hop"]: h["p99_ms"] for h in x["hops"]}
flowed = []
for i in range(1, rounds + 1):
    r = {k: load(f"{out}/{k}{i}.json") for k in runs}
    silent = {k: (["no summary"] if v is None else [t["topic"] for t in v["topics"] if t["topic"] in loop and t["samples"] == 0])
              for k, v in r.items()}
    mae = {k: ("-" if v is None else f"{v['tracking']['mae_mm']:.3f}") for k, v in r.items()}
    line = f"round {i}: MAE open {mae['open']} secure {mae['secure']} memo off {mae['nomemo']} mm"
    if all(v is not None for v in r.values()):
        line += f"; CPU {cpu(r['open']):.0f} / {cpu(r['secure']):.0f} / {cpu(r['nomemo']):.0f} %"
        for k in ("secure", "nomemo"):
            ratios = {h: hop(r[k])[h] / p for h, p in hop(r["open"]).items() if p and h in hop(r[k])}
            worst = max(ratios, key=ratios.get) if ratios else None
            if worst:
                line += f"; {'secure' if k == 'secure' else 'memo off'} worst hop {worst} {ratios[worst]:.2f}x"
    print(line + f"; streams that did not flow: " + ", ".join(f"{k} {silent[k] or 'none'}" for k in runs))
    if not any(silent.values()):
        flowed.append((i, r))
if not flowed:
    sys.exit("security_cost.sh: no round in which every stream flowed in all three runs")
print(f"over the {len(flowed)} round(s) in which every stream flowed (secure / open, memo off / open):")
for k, name in (("secure", "secure"), ("nomemo", "memo off")):
    mae = [r[k]["tracking"]["mae_mm"] / r["open"]["tracking"]["mae_mm"] for _, r in flowed]
    c = [cpu(r[k]) / cpu(r["open"]) for _, r in flowed]
    print(f"  {name:8s}: MAE ratio mean {statistics.mean(mae):.3f} (per round {', '.join(f'{x:.2f}' for x in mae)}); "
          f"CPU ratio mean {statistics.mean(c):.2f}")
    for h in hop(flowed[0][1]["open"]):
        q = [hop(r[k]).get(h, float("nan")) / hop(r["open"])[h] for _, r in flowed if hop(r["open"]).get(h)]
        print(f"    hop {h} p99 ratio: median {statistics.median(q):.2f}, worst {max(q):.2f}")
chosen, r = flowed[0]
d = {k: load(f"{out}/{k}{chosen}-discovery.json") for k in runs}
o, s, n = r["open"], r["secure"], r["nomemo"]
print(f"round {chosen}:")
print(f"security cost, {o['scenario']} seed {o['seed']}, {o['duration_s']:.0f} s each")
print(keystore)
print(f"{'':28s}{'open':>12s}{'secure':>12s}{'ratio':>8s}{'memo off':>12s}{'ratio':>8s}")
def row(name, a, b, c, fmt="{:12.3f}"):
    ratio = lambda x: f"{x / a:8.2f}" if a else "       -"
    print(f"{name:28s}" + fmt.format(a) + fmt.format(b) + ratio(b) + fmt.format(c) + ratio(c))
row("tracking MAE, mm", o["tracking"]["mae_mm"], s["tracking"]["mae_mm"], n["tracking"]["mae_mm"])
row("tracking RMS, mm", o["tracking"]["rms_mm"], s["tracking"]["rms_mm"], n["tracking"]["rms_mm"])
for h, p in hop(o).items():
    row(f"hop {h} p99, ms", p, hop(s).get(h, float("nan")), hop(n).get(h, float("nan")))
by_topic = lambda x: {t["topic"]: t for t in x["topics"] if t["samples"]}
for t, to in by_topic(o).items():
    if t in by_topic(s) and t in by_topic(n):
        row(f"{t} p99, ms", to["transport_p99_ms"], by_topic(s)[t]["transport_p99_ms"], by_topic(n)[t]["transport_p99_ms"])
row("deadline misses", o["deadline_misses_unexplained"], s["deadline_misses_unexplained"], n["deadline_misses_unexplained"], "{:12d}")
row("samples lost", o["samples_lost"], s["samples_lost"], n["samples_lost"], "{:12d}")
row("CPU, all nodes, % of a core", cpu(o), cpu(s), cpu(n), "{:12.1f}")
for node in sorted(o["cpu_percent"]):
    row(f"  {node}", o["cpu_percent"][node]["mean"], s["cpu_percent"].get(node, {"mean": 0})["mean"],
        n["cpu_percent"].get(node, {"mean": 0})["mean"], "{:12.1f}")
disc = lambda x: x["discovery_s"] if x else float("nan")
row("discovery, s", disc(d["open"]), disc(d["secure"]), disc(d["nomemo"]))
print(f"nodes died: open {o['nodes_died']}, secure {s['nodes_died']}, memo off {n['nodes_died']}")
PY
echo "every round's hop intervals pooled (scripts/pooled_hops.py):"
open_runs=() secure_runs=() nomemo_runs=()
for round in $(seq 1 "$rounds"); do
  open_runs+=("$out/open$round.json"); secure_runs+=("$out/secure$round.json"); nomemo_runs+=("$out/nomemo$round.json")
done
scripts/pooled_hops.py --runs open "${open_runs[@]}" --runs secure "${secure_runs[@]}" --runs "memo off" "${nomemo_runs[@]}" || true
