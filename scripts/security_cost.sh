#!/usr/bin/env bash
# What DDS-Security costs: the open system and the secure one, one after the other, on the same
# scenario, seed and duration, both at normal scheduling (single-host-normal-scheduling.yaml and
# single-host-secure.yaml, which runs so). Prints tracking, per-hop and per-topic latency,
# deadline misses, CPU per node and discovery time side by side (docs/results.md, "Security").
#
#   scripts/security_cost.sh OUT_DIR [DURATION_S] [KEYSTORE_OPTION ...]
# KEYSTORE_OPTION: make-keystore.sh init's --frames KIND / --others KIND.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: security_cost.sh OUT_DIR [DURATION_S] [--frames KIND]}"
duration="${2:-30}"
shift 2 || shift $#
keystore_options=("$@")
[ ! -e "$out" ] || { echo "security_cost.sh: '$out' exists; give a new folder" >&2; exit 1; }
mkdir -p "$out"
deploy/security/make-keystore.sh init "$out/keystore" "${keystore_options[@]}" >"$out/keystore.txt"
build/bin/beatsync-live --manifest deploy/manifests/single-host-normal-scheduling.yaml --duration "$duration" \
  --output-dir "$out/open" --json "$out/open.json" --no-plots >"$out/open.log" 2>&1
build/bin/beatsync-live --manifest deploy/manifests/single-host-secure.yaml --var "KEYSTORE=$out/keystore" \
  --duration "$duration" --output-dir "$out/secure" --json "$out/secure.json" --no-plots >"$out/secure.log" 2>&1
for run in open secure; do
  scripts/discovery_time.py "$out/$run/recording.sqlite" --json >"$out/$run-discovery.json"
done
python3 - "$out" "$(cat "$out/keystore.txt")" <<'PY'
import json, sys
out, keystore = sys.argv[1], sys.argv[2]
r = {k: json.load(open(f"{out}/{k}.json")) for k in ("open", "secure")}
d = {k: json.load(open(f"{out}/{k}-discovery.json")) for k in ("open", "secure")}
o, s = r["open"], r["secure"]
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
