#!/usr/bin/env bash
# What DDS-Security costs: the open system and the secure one, one after the other, on the same
# scenario, seed and duration, both at normal scheduling (single-host-normal-scheduling.yaml and
# single-host-secure.yaml, which runs so). Prints tracking, per-hop and per-topic latency,
# deadline misses, CPU per node and discovery time side by side (docs/results.md, "Security").
#
#   scripts/security_cost.sh OUT_DIR [DURATION_S] [ROUNDS] [KEYSTORE_OPTION ...]
# KEYSTORE_OPTION: make-keystore.sh init's --rtps, --command, --frames, --others KIND. With
# ROUNDS > 1 it runs the pair that often and says, per round, which streams did not flow; the
# table is the first round in which every stream flowed in both.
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
    --output-dir "$out/open$round" --json "$out/open$round.json" --no-plots >"$out/open$round.log" 2>&1 || true
  build/bin/beatsync-live --manifest deploy/manifests/single-host-secure.yaml --var "KEYSTORE=$out/keystore" \
    --duration "$duration" --output-dir "$out/secure$round" --json "$out/secure$round.json" --no-plots \
    >"$out/secure$round.log" 2>&1 || true
  for run in open secure; do
    scripts/discovery_time.py "$out/$run$round/recording.sqlite" --json >"$out/$run$round-discovery.json" 2>/dev/null || true
  done
  rm -f "$out"/*"$round"/recording.sqlite
done
python3 - "$out" "$(cat "$out/keystore.txt")" "$rounds" <<'PY'
import json, os, sys
out, keystore, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
loop = ["us/frame", "us/poi", "ecg/samples", "ecg/wave", "heart/state", "motion/predicted", "surgeon/command",
        "haptic/feedback", "robot/state", "robot/command", "safety/mode", "sim/truth", "health"]
def load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None
chosen = None
for i in range(1, rounds + 1):
    pair = {k: load(f"{out}/{k}{i}.json") for k in ("open", "secure")}
    silent = {k: (["no summary"] if v is None else [t["topic"] for t in v["topics"] if t["topic"] in loop and t["samples"] == 0])
              for k, v in pair.items()}
    mae = {k: ("-" if v is None else f"{v['tracking']['mae_mm']:.3f}") for k, v in pair.items()}
    print(f"round {i}: MAE open {mae['open']} secure {mae['secure']} mm; streams that did not flow: open {silent['open'] or 'none'}, secure {silent['secure'] or 'none'}")
    if chosen is None and not silent["open"] and not silent["secure"]:
        chosen = i
if chosen is None:
    sys.exit("security_cost.sh: no round in which every stream flowed in both runs")
r = {k: load(f"{out}/{k}{chosen}.json") for k in ("open", "secure")}
d = {k: load(f"{out}/{k}{chosen}-discovery.json") for k in ("open", "secure")}
o, s = r["open"], r["secure"]
print(f"round {chosen}:")
print(f"security cost, {o['scenario']} seed {o['seed']}, {o['duration_s']:.0f} s each")
print(keystore)
print(f"{'':28s}{'open':>12s}{'secure':>12s}{'ratio':>8s}")
def row(name, a, b, fmt="{:12.3f}"):
    ratio = f"{b / a:8.2f}" if a else "       -"
    print(f"{name:28s}" + fmt.format(a) + fmt.format(b) + ratio)
row("tracking MAE, mm", o["tracking"]["mae_mm"], s["tracking"]["mae_mm"])
row("tracking RMS, mm", o["tracking"]["rms_mm"], s["tracking"]["rms_mm"])
for ho, hs in zip(o["hops"], s["hops"]):
    row(f"hop {ho['hop']} p99, ms", ho["p99_ms"], hs["p99_ms"])
for to, ts in zip(o["topics"], s["topics"]):
    if to["samples"] and ts["samples"]:
        row(f"{to['topic']} p99, ms", to["transport_p99_ms"], ts["transport_p99_ms"])
row("deadline misses", o["deadline_misses_unexplained"], s["deadline_misses_unexplained"], "{:12d}")
row("samples lost", o["samples_lost"], s["samples_lost"], "{:12d}")
cpu = lambda x: sum(v["mean"] for v in x["cpu_percent"].values())
row("CPU, all nodes, % of a core", cpu(o), cpu(s), "{:12.1f}")
for n in sorted(o["cpu_percent"]):
    row(f"  {n}", o["cpu_percent"][n]["mean"], s["cpu_percent"].get(n, {"mean": 0})["mean"], "{:12.1f}")
disc = lambda x: x["discovery_s"]
row("discovery, s", disc(d["open"]), disc(d["secure"]))
print(f"nodes died: open {o['nodes_died']}, secure {s['nodes_died']}")
PY
