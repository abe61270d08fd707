#!/usr/bin/env bash
# Timing of the three processes at higher rates against this host's own jitter: for each rate, the
# bare loop (build/bench/bare_loop, the nodes' FixedRateLoop with no work) and then, in the same
# invocation, channel_shaper + slave_node + master_node (launch_scripts/run.sh, simulated arms) at
# that rate; then one row per rate: period, late ticks per node and their ratio to the bare loop's
# (target <= 1.5), CPU per process, the shaper's release error, the share of the nodes' samples the
# shaper received and the host's UDP receive-buffer drops during the run (bench/lib/rates_table.py).
# Usage: bench/rates.sh [--rates 1000,2000,4000,10000] [--duration S] [--rt-priority P[,P...]]
#                       [--build-dir DIR] [--domain N] [--out DIR] [--shm] [--cpus MASTER/SLAVE/SHAPER]
#   --rates        comma-separated Hz, each 1..10000 (the nodes' limit, config_limits kMaxNodeRateHz)
#   --duration     seconds per measurement, bare loop and run alike (default 20)
#   --rt-priority  SCHED_FIFO priorities for the bare loop and every process, e.g. 0,40 (0: normal; default 0)
#   --domain       DDS domain id for the runs (default 0)
#   --out          folder for DIR/p<prio>/<rate>/ (run folders) and DIR/p<prio>/bare_<rate>.json (default runs/rates-<timestamp>)
#   --shm          the runs over Cyclone's shared memory (run.sh --shm: iceoryx, needs iox-roudi)
#   --cpus         run.sh --cpus: each process's threads pinned (e.g. 0/1/-); the bare loop stays unpinned
# The binaries must be built (launch_scripts/build.sh). Exit status: 0 if every bare loop and run
# succeeded; 1 on a usage error; 2 if a measurement failed (the rows measured are still printed).
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
RATES=1000,2000,4000,10000
DURATION=20
RT_PRIORITY=0
BUILD_DIR="${REPO_ROOT}/build"
DOMAIN=0
OUT=""
SHM=()
CPUS=()

usage() { sed -n '8,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "rates.sh: usage error: $*" >&2; exit 1; }
need_value() { [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value"; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --rates) need_value "$@"; RATES=$2; shift 2 ;;
    --duration) need_value "$@"; DURATION=$2; shift 2 ;;
    --rt-priority) need_value "$@"; RT_PRIORITY=$2; shift 2 ;;
    --build-dir) need_value "$@"; BUILD_DIR=$2; shift 2 ;;
    --domain) need_value "$@"; DOMAIN=$2; shift 2 ;;
    --out) need_value "$@"; OUT=$2; shift 2 ;;
    --shm) SHM=(--shm); shift ;;
    --cpus) need_value "$@"; CPUS=(--cpus "$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done

[[ "${RATES}" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--rates must be comma-separated whole Hz, got '${RATES}'"
IFS=, read -r -a RATE_LIST <<< "${RATES}"
for r in "${RATE_LIST[@]}"; do
  [[ $((10#$r)) -ge 1 && $((10#$r)) -le 10000 ]] || die "--rates: ${r} Hz is outside 1..10000 (the nodes' limit)"
done
[[ "${DURATION}" =~ ^[0-9]+([.][0-9]+)?$ ]] && awk -v d="${DURATION}" 'BEGIN{exit !(d > 0)}' ||
  die "--duration must be a positive number of seconds, got '${DURATION}'"
[[ "${RT_PRIORITY}" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "--rt-priority must be comma-separated 0..98, got '${RT_PRIORITY}'"
IFS=, read -r -a PRIO_LIST <<< "${RT_PRIORITY}"
for p in "${PRIO_LIST[@]}"; do
  [[ $((10#$p)) -le 98 ]] || die "--rt-priority: ${p} is outside 0..98"
done
[[ "${DOMAIN}" =~ ^[0-9]+$ && ${DOMAIN} -le 232 ]] || die "--domain must be 0..232, got '${DOMAIN}'"
BARE="${BUILD_DIR}/bench/bare_loop"
[[ -x "${BARE}" ]] || { echo "rates.sh: ${BARE} not found: build first (launch_scripts/build.sh)" >&2; exit 2; }
[[ -n "${OUT}" ]] || OUT="${REPO_ROOT}/runs/rates-$(date +%Y%m%d-%H%M%S)"
mkdir -p -- "${OUT}"
WINDOW=$(awk -v d="${DURATION}" 'BEGIN{print d / 2}')

echo "rates.sh: ${RATES} Hz, ${DURATION} s each, rt-priority ${RT_PRIORITY}, domain ${DOMAIN}$([[ ${#SHM[@]} -eq 0 ]] || echo ", shared memory")$([[ ${#CPUS[@]} -eq 0 ]] || echo ", CPUs ${CPUS[1]}"); $(nproc) CPUs," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg) at the start; ${OUT}"
# The host's UDP counters (/proc/net/snmp: InDatagrams OutDatagrams RcvbufErrors), before and after
# each run: RcvbufErrors counts datagrams the kernel dropped for a full socket receive buffer (any
# process on the host: other jobs' too).
udp_counters() { awk '$1 == "Udp:" && $2 ~ /^[0-9]+$/ {print $2, $5, $6}' /proc/net/snmp; }
udp_delta() {
  awk -v a="$1" -v b="$2" 'BEGIN { split(a, x, " "); split(b, y, " ");
    printf "{\"in_datagrams\": %d, \"out_datagrams\": %d, \"rcvbuf_errors\": %d}\n", y[1] - x[1], y[2] - x[2], y[3] - x[3] }'
}
status=0
ROWS=()
for p in "${PRIO_LIST[@]}"; do
  mkdir -p -- "${OUT}/p${p}"
  for r in "${RATE_LIST[@]}"; do
    dir="${OUT}/p${p}"
    echo "rates.sh: ${r} Hz, rt-priority ${p}: bare loop" >&2
    if ! "${BARE}" --rate "${r}" --duration "${DURATION}" --rt-priority "${p}" --json > "${dir}/bare_${r}.json"; then
      echo "rates.sh: ${r} Hz, rt-priority ${p}: bare_loop failed" >&2; status=2; continue
    fi
    echo "rates.sh: ${r} Hz, rt-priority ${p}: three processes (log ${dir}/${r}.run.log)" >&2
    rc=0
    udp0=$(udp_counters)
    "${REPO_ROOT}/launch_scripts/run.sh" --no-build --no-plot --build-dir "${BUILD_DIR}" --rt-priority "${p}" "${SHM[@]}" "${CPUS[@]}" \
      --set "run.rate_hz=${r}" --set run.telemetry_rate_hz=100 --set "run.duration_s=${DURATION}" \
      --set "run.window_s=${WINDOW}" --set "dds.domain=${DOMAIN}" --out "${dir}/${r}" > "${dir}/${r}.run.log" 2>&1 || rc=$?
    udp_delta "${udp0}" "$(udp_counters)" > "${dir}/${r}/udp_counters.json" || true
    if [[ ! -f "${dir}/${r}/summary.json" ]]; then
      echo "rates.sh: ${r} Hz: run.sh failed (status ${rc}), no summary; see ${dir}/${r}.run.log" >&2; status=2; continue
    fi
    [[ ${rc} -eq 0 ]] || { echo "rates.sh: ${r} Hz: run.sh status ${rc} (row printed; see ${dir}/${r}.run.log)" >&2; status=2; }
    ROWS+=("${dir}/bare_${r}.json" "${dir}/${r}/summary.json")
  done
done
echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
[[ ${#ROWS[@]} -eq 0 ]] || /usr/bin/python3 "${SCRIPT_DIR}/lib/rates_table.py" "${ROWS[@]}"
exit "${status}"
