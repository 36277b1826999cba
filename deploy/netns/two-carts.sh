#!/usr/bin/env bash
# Two test hosts on one machine: the imaging cart and the robot cart as two network namespaces
# joined by a veth pair (the cart link), each with a shared-memory folder of its own, as two
# machines have. The link's addresses (10.42.0.1 imaging, 10.42.0.2 robot, the ones the
# imaging_cart and robot_cart profiles of config/dds/participants.xml name) exist only inside
# the two namespaces: no packet of a cart leaves them.
#
#   two-carts.sh check                 exit 0 if namespaces can be made here, else say why (exit 77)
#   two-carts.sh up                    make the namespaces, the link and the nftables table
#   two-carts.sh down                  remove them (also what a failed run left)
#   two-carts.sh exec CART CMD [ARG]   run CMD on a cart (imaging or robot); CMD replaces the
#                                      shell, so its pid is the one the caller started
#   two-carts.sh loss PERCENT          drop PERCENT % of the packets each way (0: none)
#   two-carts.sh partition on|off      drop every packet each way, or stop dropping
#   two-carts.sh delay MS [JITTER_MS]  delay every packet each way (tc netem), or 'delay off';
#                                      exit 77 with the reason where the kernel has no netem
#   two-carts.sh stats                 packets and bytes each cart sent over the link
#
# BEATSYNC_NETNS_PREFIX (default beatsync) names the namespaces PREFIX-imaging and
# PREFIX-robot, so that concurrent tests each make their own pair.
set -euo pipefail

PREFIX="${BEATSYNC_NETNS_PREFIX:-beatsync}"
NS_IMAGING="${PREFIX}-imaging"
NS_ROBOT="${PREFIX}-robot"
ADDR_IMAGING=10.42.0.1
ADDR_ROBOT=10.42.0.2
LINK_IMAGING=cart0   # the link's end in the imaging namespace
LINK_ROBOT=cart0     # ... in the robot namespace (each namespace has its own interface names)
SHM_ROOT="/run/beatsync-netns/${PREFIX}"

die() { echo "two-carts.sh: $*" >&2; exit 1; }

namespace_of() {
  case "$1" in
    imaging) echo "$NS_IMAGING" ;;
    robot) echo "$NS_ROBOT" ;;
    *) die "unknown cart '$1' (imaging or robot)" ;;
  esac
}

check() {
  [ "$(id -u)" -eq 0 ] || { echo "two-carts.sh: network namespaces need root (running as uid $(id -u))" >&2; return 77; }
  command -v ip >/dev/null || { echo "two-carts.sh: 'ip' (iproute2) is not installed" >&2; return 77; }
  command -v nft >/dev/null || { echo "two-carts.sh: 'nft' (nftables) is not installed" >&2; return 77; }
  command -v nsenter >/dev/null || { echo "two-carts.sh: 'nsenter' (util-linux) is not installed" >&2; return 77; }
  local probe="${PREFIX}-probe$$"
  if ! ip netns add "$probe" 2>/dev/null; then
    echo "two-carts.sh: cannot create a network namespace here (no CAP_SYS_ADMIN in this container?)" >&2
    return 77
  fi
  ip netns delete "$probe"
}

down() {
  local ns
  for ns in "$NS_IMAGING" "$NS_ROBOT"; do
    if ip netns list | awk '{print $1}' | grep -qx "$ns"; then
      # Whatever still runs in the namespace goes with it.
      local pids
      pids="$(ip netns pids "$ns" 2>/dev/null || true)"
      [ -n "$pids" ] && kill -KILL $pids 2>/dev/null || true
      ip netns delete "$ns"
    fi
  done
  local cart
  for cart in imaging robot; do
    mountpoint -q "$SHM_ROOT/$cart" 2>/dev/null && umount "$SHM_ROOT/$cart"
  done
  rm -rf "$SHM_ROOT"
  return 0
}

up() {
  check || exit $?
  down
  ip netns add "$NS_IMAGING"
  ip netns add "$NS_ROBOT"
  # Both ends are made inside the namespaces: the link never exists in this host's namespace.
  ip link add "$LINK_IMAGING" netns "$NS_IMAGING" type veth peer name "$LINK_ROBOT" netns "$NS_ROBOT"
  ip -n "$NS_IMAGING" addr add "$ADDR_IMAGING/24" dev "$LINK_IMAGING"
  ip -n "$NS_ROBOT" addr add "$ADDR_ROBOT/24" dev "$LINK_ROBOT"
  local ns
  for ns in "$NS_IMAGING" "$NS_ROBOT"; do
    ip -n "$ns" link set lo up
    ip -n "$ns" link set cart0 up
    # Each cart drops what the faults ask for, on what it receives from the link.
    ip netns exec "$ns" nft -f - <<EOF
table inet beatsync {
  chain link_faults {
    type filter hook input priority 0; policy accept;
  }
}
EOF
  done
  # Each cart's shared memory: a tmpfs of its own, as on a machine of its own.
  local cart
  for cart in imaging robot; do
    mkdir -p "$SHM_ROOT/$cart"
    mount -t tmpfs -o size=2g,mode=1777 "beatsync-shm-$cart" "$SHM_ROOT/$cart"
  done
  # Fast DDS leaves out an interface that is not running: wait for the link's carrier.
  local tries=0
  until [ "$(ip netns exec "$NS_IMAGING" cat /sys/class/net/cart0/operstate)" = up ] &&
        [ "$(ip netns exec "$NS_ROBOT" cat /sys/class/net/cart0/operstate)" = up ]; do
    tries=$((tries + 1))
    [ $tries -le 100 ] || die "the cart link did not come up in 5 s"
    sleep 0.05
  done
  echo "two-carts.sh: $NS_IMAGING ($ADDR_IMAGING) <-> $NS_ROBOT ($ADDR_ROBOT)" >&2
}

run_on() {
  local cart="$1"
  shift
  [ $# -gt 0 ] || die "exec $cart: no command"
  local ns
  ns="$(namespace_of "$cart")"
  ip netns list | awk '{print $1}' | grep -qx "$ns" || die "namespace $ns does not exist (run 'two-carts.sh up' first)"
  # ip netns exec gives the command a mount namespace of its own; the cart's shared-memory
  # folder is bound over /dev/shm there, so the cart's processes share memory with each other
  # and with no process of the other cart (Fast DDS's shared-memory transport stays inside it).
  exec ip netns exec "$ns" /bin/sh -c 'mount --bind "$0" /dev/shm && exec "$@"' "$SHM_ROOT/$cart" "$@"
}

# Link faults change rules while the carts run: enter only the network namespace (nsenter),
# not a new mount namespace as 'ip netns exec' makes, whose set-up stalled the robot cart's
# nodes for some 60 ms in a drill.
in_net() { local ns="$1"; shift; nsenter --net="/run/netns/$ns" "$@"; }

set_rule() {
  local rule="$1" ns
  for ns in "$NS_IMAGING" "$NS_ROBOT"; do
    in_net "$ns" nft flush chain inet beatsync link_faults
    [ -n "$rule" ] && in_net "$ns" nft add rule inet beatsync link_faults iifname cart0 $rule
  done
  return 0
}

# Delay and jitter need the netem queueing discipline; a kernel without it (this one's) says
# "Specified qdisc kind is unknown", and that is a clear skip, not a failure.
set_delay() {
  local ns out
  for ns in "$NS_IMAGING" "$NS_ROBOT"; do
    in_net "$ns" tc qdisc del dev cart0 root 2>/dev/null || true
    [ "$1" = off ] && continue
    if ! out="$(in_net "$ns" tc qdisc add dev cart0 root netem delay "${1}ms" ${2:+"${2}ms"} 2>&1)"; then
      case "$out" in
        *"qdisc kind is unknown"*)
          echo "two-carts.sh: delay: this kernel has no tc netem (sch_netem): delay and jitter cannot be emulated here" >&2
          exit 77 ;;
        *) die "delay: tc qdisc add netem in $ns: $out" ;;
      esac
    fi
  done
}

stats() {
  local cart ns
  for cart in imaging robot; do
    ns="$(namespace_of "$cart")"
    echo "$cart tx_packets $(ip netns exec "$ns" cat /sys/class/net/cart0/statistics/tx_packets)" \
      "tx_bytes $(ip netns exec "$ns" cat /sys/class/net/cart0/statistics/tx_bytes)"
  done
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  check) check ;;
  up) up ;;
  down) down ;;
  exec) [ $# -ge 1 ] || die "exec: which cart (imaging or robot)?"; run_on "$@" ;;
  loss)
    [ $# -eq 1 ] && [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -le 100 ] || die "loss: a whole percent 0-100, got '${1:-}'"
    if [ "$1" -eq 0 ]; then set_rule ""; else set_rule "numgen random mod 100 < $1 drop"; fi ;;
  partition)
    case "${1:-}" in
      on) set_rule "drop" ;;
      off) set_rule "" ;;
      *) die "partition: on or off, got '${1:-}'" ;;
    esac ;;
  delay)
    if [ "${1:-}" = off ]; then set_delay off
    else
      [[ "${1:-}" =~ ^[0-9]+$ ]] && [ "$1" -le 10000 ] || die "delay: whole milliseconds 0-10000 (or off), got '${1:-}'"
      [ -z "${2:-}" ] || [[ "$2" =~ ^[0-9]+$ ]] || die "delay: jitter in whole milliseconds, got '$2'"
      set_delay "$1" "${2:-}"
    fi ;;
  stats) stats ;;
  *) die "usage: two-carts.sh check|up|down|exec CART CMD...|loss PERCENT|partition on|off|delay MS [JITTER_MS]|off|stats" ;;
esac
