#!/usr/bin/env bash
# The long failover benchmark of docs/results.md: deploy/drills/benchmark/long.yaml (every node
# but the recorder killed and restarted five times, then each node-assisted fault), the faults
# alone (faults.yaml), the safety monitor restarted ten times (restart-monitor.yaml) and the
# arrhythmia episodes (deploy/drills/arrhythmia.yaml and deploy/drills/benchmark/mitdb*.yaml),
# each a drill run live; then one table per criterion over all of them (scripts/drill_summary.py).
# About 25 minutes. Exit code 1 if a drill's verdict is FAIL.
#   scripts/drill_benchmark.sh runs/drill-benchmark
set -uo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/drill-benchmark}
mkdir -p "$out"
export BEATSYNC_CONFIG_DIR="$PWD/config"
status=0
for script in deploy/drills/benchmark/long.yaml deploy/drills/benchmark/faults.yaml deploy/drills/benchmark/restart-monitor.yaml \
    deploy/drills/arrhythmia.yaml deploy/drills/benchmark/mitdb*.yaml; do
  name=$(basename "$script" .yaml)
  echo "drill_benchmark: $name" >&2
  build/bin/beatsync-drill "$script" --output-dir "$out/$name" > "$out/$name.log" 2>&1 || status=1
  grep -m1 '^# Drill' "$out/$name/report.md" >&2 || { echo "drill_benchmark: $name wrote no report (see $out/$name.log)" >&2; status=1; }
done
python3 scripts/drill_summary.py "$out"/*/report.json | tee "$out/summary.md"
exit $status
