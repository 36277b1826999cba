#!/usr/bin/env bash
# What the console costs the loop and what it gives: the system alone, then the system with the
# console (deploy/manifests/console.yaml), its page open in headless Chromium and a client that
# subscribed to every channel and stopped reading (beatsync-console-probe), one after the other
# on the same scenario, seed and duration, ROUNDS times. Prints the control hops' p99 and the
# deadline misses side by side, and the page's redraw rate (docs/results.md, "Console").
# With MEMORY_MINUTES > 0 it then runs the simulator and the console alone that long with a
# stalled client and prints the console's memory over the run. With PAGE "no-page" the rounds
# run the console and the stalled client without the page (no browser on this host).
#
#   scripts/console_cost.sh OUT_DIR [DURATION_S] [ROUNDS] [MEMORY_MINUTES] [PAGE: page | no-page]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: console_cost.sh OUT_DIR [DURATION_S] [ROUNDS] [MEMORY_MINUTES] [page | no-page]}"
duration="${2:-30}"
rounds="${3:-1}"
memory_minutes="${4:-0}"
page_mode="${5:-page}"
case "$page_mode" in
  page) page=(--page --chromium-profile "$out/chromium") ;;
  no-page) page=() ;;
  *) echo "console_cost.sh: PAGE must be 'page' or 'no-page', not '$page_mode'" >&2; exit 1 ;;
esac
[ ! -e "$out" ] || { echo "console_cost.sh: '$out' exists; give a new folder" >&2; exit 1; }
mkdir -p "$out"
port=18765
probe_s=$((duration - 18))
[ "$probe_s" -ge 5 ] || { echo "console_cost.sh: DURATION_S must be at least 23" >&2; exit 1; }
for round in $(seq 1 "$rounds"); do
  build/bin/beatsync-live --duration "$duration" --output-dir "$out/alone$round" --json "$out/alone$round.json" \
    --json-hop-samples --no-plots --no-bench >"$out/alone$round.log" 2>&1 || true
  build/bin/beatsync-live --manifest deploy/manifests/single-host.yaml --manifest deploy/manifests/console.yaml \
    --var "CONSOLE_PORT=$port" --duration "$duration" --output-dir "$out/console$round" --json "$out/console$round.json" \
    --json-hop-samples --no-plots --no-bench >"$out/console$round.log" 2>&1 &
  live=$!
  # The probe once the system is up (with Chromium started before it, imaging fell behind for
  # most of the run in 3 of 5 rounds: docs/results.md, "Console"); the page is measured from
  # about 12 s in to 6 s before the end.
  sleep 4
  build/bin/beatsync-console-probe --port "$port" --stalled 1 "${page[@]}" --seconds "$probe_s" --wait 20 \
    >"$out/probe$round.json" 2>"$out/probe$round.log" || true
  wait "$live" || true
  rm -f "$out"/*"$round"/recording.sqlite*
done
if [ "$memory_minutes" -gt 0 ]; then
  export BEATSYNC_DOMAIN=171
  build/bin/beatsync-simulator --scenario bowthorpe2016-us --scenario-duration 7200 >"$out/memory-simulator.log" 2>&1 &
  sim=$!
  build/bin/beatsync-console --set "port=$port" >"$out/memory-console.log" 2>&1 &
  con=$!
  build/bin/beatsync-console-probe --port "$port" --stalled 1 --seconds $((memory_minutes * 60)) \
    >"$out/memory-probe.json" 2>"$out/memory-probe.log" || true
  kill -INT "$con" "$sim" 2>/dev/null || true
  wait "$con" "$sim" 2>/dev/null || true
fi
python3 - "$out" "$rounds" "$memory_minutes" "$page_mode" <<'PY'
import json, sys
out, rounds, memory_minutes, page = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4] == "page"
def load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None
for i in range(1, rounds + 1):
    a, c, p = load(f"{out}/alone{i}.json"), load(f"{out}/console{i}.json"), load(f"{out}/probe{i}.json")
    print(f"round {i}:")
    if a is None or c is None:
        print(f"  no summary: alone {'ok' if a else 'missing'}, with console {'ok' if c else 'missing'}")
        continue
    print(f"  {'':34s}{'alone':>10s}{'console':>10s}{'ratio':>8s}")
    def row(name, x, y, fmt="{:10.3f}"):
        ratio = f"{y / x:8.2f}" if x else "       -"
        print(f"  {name:34s}" + fmt.format(x) + fmt.format(y) + ratio)
    row("tracking MAE, mm", a["tracking"]["mae_mm"], c["tracking"]["mae_mm"])
    for ha, hc in zip(a["hops"], c["hops"]):
        row(f"hop {ha['hop']} p99, ms", ha["p99_ms"], hc["p99_ms"])
    row("deadline misses (not in stalls)", a["deadline_misses_unexplained"], c["deadline_misses_unexplained"], "{:10d}")
    row("samples lost", a["samples_lost"], c["samples_lost"], "{:10d}")
    cpu = lambda x: sum(v["mean"] for v in x["cpu_percent"].values())
    row("CPU, all nodes, % of a core", cpu(a), cpu(c), "{:10.1f}")
    if p is None:
        print("  probe: no result (see probe log)")
    elif not page:
        print(f"  no page (no-page); console: {json.dumps(p.get('console'))}")
    else:
        u = p.get("page_update_hz") or {}
        print(f"  page redraws with new data: mean {u.get('mean', 0):.1f} Hz, median {u.get('median', 0):.1f}, "
              f"lowest 1-s window {u.get('min', 0):.1f} over {u.get('samples', 0)} s; "
              f"{(p.get('page_message_hz') or {}).get('mean', 0):.0f} messages/s")
        g = lambda k: (p.get(k) or {}).get('mean', 0)
        print(f"  Chromium's processes: {g('chromium_cpu_percent'):.1f} % of a core (the page's script: "
              f"{g('page_handle_ms_per_s'):.1f} ms/s on messages, {g('page_redraw_ms_per_s'):.1f} ms/s redrawing)")
        print(f"  console: {json.dumps(p.get('console'))}")
if memory_minutes:
    m = load(f"{out}/memory-probe.json")
    if m is None or not m.get("console_rss_kb"):
        print("memory: no result (see memory-probe.log)")
    else:
        r = m["console_rss_kb"]
        print(f"memory, {memory_minutes} min with a stalled client: console RSS first {m['console_rss_kb_first'] / 1024:.1f} MiB, "
              f"last {m['console_rss_kb_last'] / 1024:.1f}, max {r['max'] / 1024:.1f}; {json.dumps(m.get('console'))}")
PY
if [ "$rounds" -gt 0 ]; then
  echo "every round's hop intervals pooled (scripts/pooled_hops.py):"
  alone=() console=()
  for round in $(seq 1 "$rounds"); do alone+=("$out/alone$round.json"); console+=("$out/console$round.json"); done
  scripts/pooled_hops.py --runs alone "${alone[@]}" --runs console "${console[@]}" || true
fi
