#!/usr/bin/env bash
# What the console's page costs the browser: the simulator and the console alone (no loop),
# the page open in headless Chromium for SECONDS (beatsync-console-probe --page, no stalled
# client), then Chromium's CPU and the page's own script time (docs/results.md, "Console").
#
#   scripts/page_cost.sh OUT_DIR [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: page_cost.sh OUT_DIR [SECONDS]}"
seconds="${2:-15}"
[ ! -e "$out" ] || { echo "page_cost.sh: '$out' exists; give a new folder" >&2; exit 1; }
mkdir -p "$out"
export BEATSYNC_DOMAIN="${BEATSYNC_DOMAIN:-173}"
port=18766
build/bin/beatsync-simulator --scenario bowthorpe2016-us --scenario-duration 3600 >"$out/simulator.log" 2>&1 &
sim=$!
build/bin/beatsync-console --set "port=$port" >"$out/console.log" 2>&1 &
con=$!
status=0
build/bin/beatsync-console-probe --port "$port" --stalled 0 --page --seconds "$seconds" \
  --chromium-profile "$out/chromium" >"$out/probe.json" 2>"$out/probe.log" || status=$?
kill -INT "$con" "$sim" 2>/dev/null || true
wait "$con" "$sim" 2>/dev/null || true
[ "$status" -eq 0 ] || { echo "page_cost.sh: the probe failed (exit $status); see $out/probe.log" >&2; exit 1; }
python3 - "$out/probe.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
for key, what in [("page_update_hz", "page redraws with new data, Hz"), ("page_message_hz", "messages to the page, /s"),
                  ("chromium_cpu_percent", "Chromium's processes, % of a core"),
                  ("page_handle_ms_per_s", "the page's message handler, ms/s"),
                  ("page_redraw_ms_per_s", "the page's redraws, ms/s")]:
    v = p.get(key) or {}
    print(f"{what:40s} mean {v.get('mean', 0):7.1f}  median {v.get('median', 0):7.1f}  "
          f"min {v.get('min', 0):7.1f}  max {v.get('max', 0):7.1f}")
PY
