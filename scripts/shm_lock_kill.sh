#!/usr/bin/env bash
# A process killed while it holds the lock of one of its Fast DDS shared-memory ports: how long
# the writers that deliver to it wait. Three beatsync-ping processes on one domain: `pub` at
# 1 kHz, `watcher` and `victim` subscribed. The victim is killed twice over, in two rounds:
#   plain: SIGKILL at a random moment (it most likely holds no lock);
#   held:  stopped under gdb the moment one of its threads has taken the lock of one of its
#          /dev/shm/fastrtps_port* segments (pthread_mutex_timedlock returned 0), then killed.
#   controller: the victim on the controllers' profile (single_host_controller: UDP alone, no
#          shared memory), stopped for 2 s and then killed; it must map no port segment.
# The watcher's largest one-way latency shows how long pub's writes waited. Fast DDS 2.9 takes
# these locks with a timeout compiled into the library (1000 ms,
# BOOST_INTERPROCESS_TIMEOUT_WHEN_LOCKING_DURATION_MS in its thirdparty/boost/include/boostconfig.hpp).
#
#   scripts/shm_lock_kill.sh [DOMAIN]     (needs gdb; run alone on the machine)
set -euo pipefail
domain=${1:-150}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/bin
command -v gdb >/dev/null || { echo "shm_lock_kill.sh: needs gdb (apt-get install gdb)" >&2; exit 2; }
[[ -x $bin/beatsync-ping ]] || { echo "shm_lock_kill.sh: no $bin/beatsync-ping: build first" >&2; exit 2; }
export BEATSYNC_CONFIG_DIR=$root/config
work=$(mktemp -d /tmp/shm-lock-kill.XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT

round() {  # round NAME
  local name=$1 dir=$work/$1
  mkdir -p "$dir"
  local profile=()
  [[ $name == controller ]] && profile=(--dds-profile single_host_controller)
  "$bin/beatsync-ping" --name victim --domain "$domain" --duration 60 "${profile[@]}" sub >"$dir/victim.log" 2>&1 &
  local victim=$!
  "$bin/beatsync-ping" --name watcher --domain "$domain" --duration 20 sub >"$dir/watcher.log" 2>&1 &
  local watcher=$!
  sleep 1
  "$bin/beatsync-ping" --name pub --domain "$domain" --duration 15 --set rate_hz=1000 pub >"$dir/pub.log" 2>&1 &
  sleep 5
  if [[ $name == held ]]; then
    # The victim's own port segments' address ranges: a lock inside one of them is a port's.
    local cond
    cond=$(grep fastrtps_port "/proc/$victim/maps" | awk '{split($1, a, "-"); printf "($rdi >= 0x%s && $rdi < 0x%s) || ", a[1], a[2]}')
    cond=${cond% || }
    timeout 30 gdb -p "$victim" -batch -ex "set pagination off" -ex "break pthread_mutex_timedlock if $cond" \
      -ex continue -ex "disable 1" -ex "set scheduler-locking on" -ex finish -ex kill >"$dir/gdb.log" 2>&1 || true
    grep -q "Value returned is \$1 = 0" "$dir/gdb.log" || { echo "shm_lock_kill.sh: the victim never took a port's lock (see $dir/gdb.log)" >&2; exit 1; }
  elif [[ $name == controller ]]; then
    if grep -q fastrtps_port "/proc/$victim/maps"; then
      echo "shm_lock_kill.sh: the victim on single_host_controller maps a shared-memory port" >&2; exit 1
    fi
    kill -STOP "$victim"; sleep 2; kill -9 "$victim"
  else
    kill -9 "$victim"
  fi
  wait "$watcher" || true
  kill "$victim" 2>/dev/null || true
  local max
  max=$(grep -o "max [0-9.]* us" "$dir/watcher.log" | awk '{print $2}')
  printf "%-6s victim killed %s: watcher's largest one-way latency %s ms\n" "$name" \
    "$(case $name in held) echo 'holding its port lock' ;; controller) echo 'on the controllers profile, after 2 s stopped' ;; *) echo 'at a random moment' ;; esac)" "$(awk -v m="$max" 'BEGIN {printf "%.1f", m / 1000}')"
}

round plain
round held
round controller
echo "logs: $work"
