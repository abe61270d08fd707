#!/usr/bin/env bash
# How many 1 kHz master/slave pairs this host holds: for each pair count N, the bare loop
# (build/bench/bare_loop, the nodes' FixedRateLoop with no work) and then, in the same invocation,
# N pairs (launch_scripts/run.sh with a pairs list: one shaper + slave + master per pair, simulated
# arms, smooth 0-0.5 s delays both ways, seeds 1..N); then one row per N: the nodes' late ticks
# (median and worst node) and their ratio to the bare loop's, CPU per process and in total, the
# shapers' release error p50 / p99, counts; and the largest N that holds the target (every node
# <= 0.1 % late ticks and every shaper's release error p50 <= 50 us; bench/lib/pairs_table.py).
# Usage: bench/pairs.sh [--pairs 1,2,3,4,6,8] [--duration S] [--rate HZ] [--rt-priority P]
#                       [--shaper-rt-priority P] [--shaper-spin-us US] [--build-dir DIR] [--domain N] [--out DIR]
#   --pairs        comma-separated pair counts, each 1..16 (default 1,2,3,4,6,8)
#   --duration     seconds per measurement, bare loop and run alike (default 20)
#   --rate         Hz of the loops (default 1000)
#   --rt-priority  SCHED_FIFO priority for the bare loop and the nodes (default 0: normal)
#   --shaper-rt-priority  SCHED_FIFO priority for the shapers (run.sh: chrt -f P; default 0: normal)
#   --shaper-spin-us  the shapers wake US before each due time and spin to it (run.sh --shaper-spin-us; default 0)
#   --domain       DDS domain id for the runs (default 0)
#   --out          folder for DIR/<N>/ (config, run folder, bare loop JSON) (default runs/pairs-bench-<timestamp>)
# The binaries must be built (launch_scripts/build.sh). Exit status: 0 if every bare loop and run
# succeeded; 1 on a usage error; 2 if a measurement failed (the rows measured are still printed).
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
COUNTS=1,2,3,4,6,8
DURATION=20
RATE=1000
RT_PRIORITY=0
SHAPER_RT=0
SHAPER_SPIN=0
BUILD_DIR="${REPO_ROOT}/build"
DOMAIN=0
OUT=""

usage() { sed -n '9,18p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "pairs.sh: usage error: $*" >&2; exit 1; }
need_value() { [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value"; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --pairs) need_value "$@"; COUNTS=$2; shift 2 ;;
    --duration) need_value "$@"; DURATION=$2; shift 2 ;;
    --rate) need_value "$@"; RATE=$2; shift 2 ;;
    --rt-priority) need_value "$@"; RT_PRIORITY=$2; shift 2 ;;
    --shaper-rt-priority) need_value "$@"; SHAPER_RT=$2; shift 2 ;;
    --shaper-spin-us) need_value "$@"; SHAPER_SPIN=$2; shift 2 ;;
    --build-dir) need_value "$@"; BUILD_DIR=$2; shift 2 ;;
    --domain) need_value "$@"; DOMAIN=$2; shift 2 ;;
    --out) need_value "$@"; OUT=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done

[[ "${COUNTS}" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--pairs must be comma-separated counts, got '${COUNTS}'"
IFS=, read -r -a COUNT_LIST <<< "${COUNTS}"
for n in "${COUNT_LIST[@]}"; do
  [[ $((10#$n)) -ge 1 && $((10#$n)) -le 16 ]] || die "--pairs: ${n} is outside 1..16"
done
[[ "${DURATION}" =~ ^[0-9]+([.][0-9]+)?$ ]] && awk -v d="${DURATION}" 'BEGIN{exit !(d >= 2)}' ||
  die "--duration must be a number of seconds >= 2, got '${DURATION}'"
[[ "${RATE}" =~ ^[0-9]+$ && ${RATE} -ge 1 && ${RATE} -le 10000 ]] || die "--rate must be 1..10000 Hz, got '${RATE}'"
[[ "${RT_PRIORITY}" =~ ^[0-9]+$ && ${RT_PRIORITY} -le 98 ]] || die "--rt-priority must be 0..98, got '${RT_PRIORITY}'"
[[ "${SHAPER_RT}" =~ ^[0-9]+$ && ${SHAPER_RT} -le 98 ]] || die "--shaper-rt-priority must be 0..98, got '${SHAPER_RT}'"
[[ "${SHAPER_SPIN}" =~ ^[0-9]+$ && ${SHAPER_SPIN} -le 1000 ]] || die "--shaper-spin-us must be 0..1000, got '${SHAPER_SPIN}'"
[[ "${DOMAIN}" =~ ^[0-9]+$ && ${DOMAIN} -le 232 ]] || die "--domain must be 0..232, got '${DOMAIN}'"
BARE="${BUILD_DIR}/bench/bare_loop"
[[ -x "${BARE}" ]] || { echo "pairs.sh: ${BARE} not found: build first (launch_scripts/build.sh)" >&2; exit 2; }
[[ -n "${OUT}" ]] || OUT="${REPO_ROOT}/runs/pairs-bench-$(date +%Y%m%d-%H%M%S)"
mkdir -p -- "${OUT}"
OUT=$(cd -- "${OUT}" && pwd -P)
WINDOW=$(awk -v d="${DURATION}" 'BEGIN{print d / 2}')

# write_config N FILE: N pairs on the base below, each its own prefix and seed.
write_config() {
  local n=$1 i
  {
    echo "# bench/pairs.sh: ${n} pairs at ${RATE} Hz, smooth 0-0.5 s delays both ways"
    echo "run: {name: pairs_bench_${n}, rate_hz: ${RATE}, telemetry_rate_hz: 100, window_s: ${WINDOW}}"
    echo "channel:"
    echo "  forward: {process: smooth, max_s: 0.5}"
    echo "  backward: {process: smooth, max_s: 0.5}"
    echo "pairs:"
    for ((i = 1; i <= n; i++)); do
      echo "  - {name: p${i}, dds: {topic_prefix: bench_pairs_${i}}, run: {seed: ${i}}}"
    done
  } > "$2"
}

echo "pairs.sh: ${COUNTS} pairs at ${RATE} Hz, ${DURATION} s each, rt-priority ${RT_PRIORITY} (shapers ${SHAPER_RT}, spin ${SHAPER_SPIN} us), domain ${DOMAIN};" \
     "$(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start; ${OUT}"
status=0
ROWS=()
for n in "${COUNT_LIST[@]}"; do
  mkdir -p -- "${OUT}/${n}"
  echo "pairs.sh: ${n} pairs: bare loop (load average $(cut -d' ' -f1 /proc/loadavg))" >&2
  if ! "${BARE}" --rate "${RATE}" --duration "${DURATION}" --rt-priority "${RT_PRIORITY}" --json > "${OUT}/${n}/bare.json"; then
    echo "pairs.sh: ${n} pairs: bare_loop failed" >&2; status=2; continue
  fi
  write_config "${n}" "${OUT}/${n}/pairs.yaml"
  echo "pairs.sh: ${n} pairs: $((3 * n)) processes (log ${OUT}/${n}/run.log)" >&2
  rc=0
  "${REPO_ROOT}/launch_scripts/run.sh" "${OUT}/${n}/pairs.yaml" --no-build --no-plot --build-dir "${BUILD_DIR}" \
    --rt-priority "${RT_PRIORITY}" --shaper-rt-priority "${SHAPER_RT}" --shaper-spin-us "${SHAPER_SPIN}" --duration "${DURATION}" --set "dds.domain=${DOMAIN}" --out "${OUT}/${n}/run" \
    > "${OUT}/${n}/run.log" 2>&1 || rc=$?
  if [[ ! -f "${OUT}/${n}/run/summary.json" ]]; then
    echo "pairs.sh: ${n} pairs: run.sh failed (status ${rc}), no summary; see ${OUT}/${n}/run.log" >&2; status=2; continue
  fi
  [[ ${rc} -eq 0 ]] || { echo "pairs.sh: ${n} pairs: run.sh status ${rc} (row printed; see ${OUT}/${n}/run.log)" >&2; status=2; }
  ROWS+=("${OUT}/${n}/bare.json" "${OUT}/${n}/run")
done
echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
[[ ${#ROWS[@]} -eq 0 ]] || /usr/bin/python3 "${SCRIPT_DIR}/lib/pairs_table.py" "${ROWS[@]}"
exit "${status}"
