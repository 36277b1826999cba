#!/usr/bin/env bash
# Installs beatsync's build and run dependencies from Debian's archive (Debian 12).
# Idempotent: does nothing (and needs no network) when every package is already installed.
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake g++ make pkg-config git
  # DDS: Fast DDS 2.9, its CDR library, the IDL code generator and the CLI (shm clean)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # algorithms
  libeigen3-dev libopencv-dev libceres-dev
  # config, command lines, logs, recordings, JSON reports
  libyaml-cpp-dev libcli11-dev libspdlog-dev libsqlite3-dev sqlite3 nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # the stacks of a node or a test that hangs (the launcher's start-up report, HangWatch)
  gdb
  # fuzzing the parsers (libFuzzer comes with clang's runtime)
  clang libclang-rt-14-dev
  # plots
  python3 python3-matplotlib python3-numpy
  # network-namespace test hosts and link faults
  iproute2 nftables procps
  # DDS-Security keystores (deploy/security/make-keystore.sh)
  openssl
  # the console (beatsync-console): HTTP and WebSocket server; its page tested in headless Chromium
  libwebsocketpp-dev libasio-dev chromium
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
