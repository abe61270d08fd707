#!/usr/bin/env bash
# One-way latency at zero delay, loopback UDP against Cyclone's shared memory (iceoryx), direct
# (dds_feed -> reader) and through channel_shaper at T = 0, with build/bench/dds/dds_latency_bench.
# Usage: bench/shm_latency.sh [--build-dir DIR] [--samples N] [--rate HZ] [--domain D] [--out DIR]
#   Three runs: UDP with the shaper's KEEP_ALL reader QoS (the project's default), UDP and SHM
#   with KEEP_LAST 256 (shared memory takes KEEP_LAST only) on the feed, the reader and the
#   shaper's raw reader (channel_shaper --raw-keep-last 256, as run.sh --shm runs it), so through
#   the shaper both hops (feed -> shaper -> reader) use shared memory in the SHM run. The column
#   "net thread" counts samples handed over by Cyclone's network receive threads (0 = all by SHM).
# Needs iox-roudi (Debian package iceoryx); starts and stops its own RouDi (launch_scripts/roudi.sh).
# Exit status: 0 done, 1 usage, 2 a run failed, 4 another RouDi runs on this host.
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
BUILD_DIR="${REPO_ROOT}/build"
SAMPLES=10000
RATE=1000
DOMAIN=216
OUT=/tmp/shm_latency

usage() { sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "shm_latency.sh: $2" >&2; exit "$1"; }
need_value() { [[ $# -ge 2 && -n "$2" ]] || die 1 "option $1 needs a value"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) need_value "$@"; BUILD_DIR=$2; shift 2 ;;
    --samples) need_value "$@"; SAMPLES=$2; shift 2 ;;
    --rate) need_value "$@"; RATE=$2; shift 2 ;;
    --domain) need_value "$@"; DOMAIN=$2; shift 2 ;;
    --out) need_value "$@"; OUT=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die 1 "unknown argument '$1'" ;;
  esac
done
BENCH="${BUILD_DIR}/bench/dds/dds_latency_bench"
[[ -x "${BENCH}" ]] || die 1 "missing ${BENCH} (build first, or give --build-dir)"
mkdir -p -- "${OUT}"
OUT=$(cd -- "${OUT}" && pwd -P)

"${REPO_ROOT}/launch_scripts/make_cyclonedds_xml.sh" --iface lo --peer 127.0.0.1 --no-self --shm --out "${OUT}/shm.xml"
trap '"${REPO_ROOT}/launch_scripts/roudi.sh" stop --dir "${OUT}/roudi" || true' EXIT
rc=0
"${REPO_ROOT}/launch_scripts/roudi.sh" start --dir "${OUT}/roudi" || rc=$?
[[ ${rc} -eq 0 ]] || exit "${rc}"

run() {  # run LABEL XML KEEP_LAST
  echo "== $1 (machine: $(nproc) vCPU $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg))"
  "${BENCH}" --samples "${SAMPLES}" --rate "${RATE}" --domain "${DOMAIN}" --dds-config "$2" --keep-last "$3" \
    --out "${OUT}/$4" --json "${OUT}/$4.json" || die 2 "dds_latency_bench failed ($1)"
}
run "loopback UDP, KEEP_ALL (the shaper's reader QoS)" "${REPO_ROOT}/config/cyclonedds/loopback.xml" 0 udp_keep_all
run "loopback UDP, KEEP_LAST 256" "${REPO_ROOT}/config/cyclonedds/loopback.xml" 256 udp_keep_last
run "shared memory, KEEP_LAST 256" "${OUT}/shm.xml" 256 shm_keep_last
echo "shm_latency.sh: results in ${OUT}/*.json"
