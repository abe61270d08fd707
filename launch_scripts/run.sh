#!/usr/bin/env bash
# One distributed run on this host: channel_shaper + slave_node + master_node (and, with
# --arm external, one fake_arm_driver per side), a common start ~3 s ahead, one progress line,
# then the merged summary (DIR/summary.json), the result table and the figures (DIR/plots).
# Usage: launch_scripts/run.sh [CONFIG] [--duration S] [--out DIR] [--set key=value ...]
#                              [--arm simulated|external] [--build-dir DIR] [--no-build] [--no-plot] [--secure] [--shm]
#                              [--rt-priority P] [--shaper-rt-priority P] [--shaper-spin-us US]
#                              [--cpus MASTER/SLAVE/SHAPER]
#   CONFIG       experiment YAML (default config/case1_sine.yaml); with a top-level `pairs` list, one
#                shaper + slave + master (+ the two arm drivers with --arm external) per pair, every
#                option below applying to each pair (README "Many pairs"; launch_scripts/lib/pairs.py)
#   --out        run folder (default runs/<config-name>-<timestamp>): master/ slave/ shaper/, logs; it
#                must not exist or be empty (an earlier run's files are never reused)
#   --set        config override for every process, repeatable (e.g. --set dds.domain=7)
#   --secure     the secure DDS profile: make_security.sh writes DIR/security (keys, certificates,
#                governance, permissions), every process runs with security.enabled on it (with pairs:
#                DIR/pairs/<pair>/security per pair: the run's CAs, the pair's own identities and
#                permissions naming only its topic prefix)
#   --build-dir  where the binaries are (default build/); --no-build: do not (re)build first
#   --shaper-rt-priority  runs every channel_shaper under `chrt -f P` (all its threads SCHED_FIFO P; needs root)
#   --shaper-spin-us  every channel_shaper wakes US before each due time and spins to it (its
#                --release-spin-us: the host's wake-up latency paid before the release, not after)
#   --cpus       pins every thread of each process to CPUs (`taskset -c`; an arm driver with its node), e.g.
#                0/1/- : master on CPU 0, slave on 1, the shaper unpinned ('-'); lists as taskset's (0-1, 0,2)
#   --shm        Cyclone's shared-memory transport (iceoryx): starts iox-roudi (launch_scripts/roudi.sh),
#                renders DIR/cyclonedds-shm.xml, runs the shaper's raw readers KEEP_LAST 256 (so all four
#                hops can use it; a shaper stall over 256 periods is counted as raw_reader.missing),
#                stops RouDi at the end; DIR/summary.json "transport" (per pair with pairs) says which
#                hops really used it (tools/transport_report; the others fell back to UDP)
# CYCLONEDDS_URI defaults to config/cyclonedds/loopback.xml. Ctrl-C stops all processes (their
# summaries are still written and merged; with pairs, any process failing stops them too). Exit
# status: 0 if every process exited 0 and the message counts add up; 130 after Ctrl-C/SIGTERM; 1 otherwise
# (also when the watchdog stopped processes still running 30 s after the planned end).
# A value-taking option may be given once (--set is repeatable), and its value may not start with --.
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)

CONFIG=""
DURATION=""
OUT=""
ARM=simulated
BUILD_DIR="${REPO_ROOT}/build"
DO_BUILD=1
DO_PLOT=1
SETS=()
RT_PRIORITY=0
SHAPER_RT=0
SHAPER_SPIN=0
SECURE=0
SHM=0
CPUS=""
START_LEAD_NS=3000000000

PROG=run.sh
# shellcheck source=lib/run_common.sh
source "${SCRIPT_DIR}/lib/run_common.sh"
# shellcheck source=lib/run_pairs.sh
source "${SCRIPT_DIR}/lib/run_pairs.sh"
# shellcheck source=lib/rcvbuf.sh
source "${SCRIPT_DIR}/lib/rcvbuf.sh"
usage() { sed -n '2,34p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) value_once "$@"; DURATION=$2; shift 2 ;;
    --out) value_once "$@"; OUT=$2; shift 2 ;;
    --set) need_value "$@"; SETS+=("$2"); shift 2 ;;
    --arm) value_once "$@"; ARM=$2; shift 2 ;;
    --rt-priority) value_once "$@"; RT_PRIORITY=$2; shift 2 ;;
    --shaper-rt-priority) value_once "$@"; SHAPER_RT=$2; shift 2 ;;
    --shaper-spin-us) value_once "$@"; SHAPER_SPIN=$2; shift 2 ;;
    --cpus) value_once "$@"; CPUS=$2; shift 2 ;;
    --build-dir) value_once "$@"; BUILD_DIR=$2; shift 2 ;;
    --no-build) DO_BUILD=0; shift ;;
    --no-plot) DO_PLOT=0; shift ;;
    --secure) SECURE=1; shift ;;
    --shm) SHM=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) usage >&2; die "unknown option '$1'" ;;
    *) [[ -z "${CONFIG}" ]] || die "only one CONFIG may be given (got '${CONFIG}' and '$1')"; CONFIG=$1; shift ;;
  esac
done

case "${ARM}" in simulated|external) ;; *) die "--arm must be simulated or external, got '${ARM}'" ;; esac
# Samples over shared memory bypass DDS Security's access control and encryption (Cyclone 0.10 hands
# them to iceoryx unencrypted, to any process of the host): refused rather than a "secure" run that is not.
[[ ${SHM} -eq 0 || ${SECURE} -eq 0 ]] || die "--shm and --secure cannot be combined (shared memory bypasses DDS Security)"
check_rt_priority "${RT_PRIORITY}"
check_rt_priority "${SHAPER_RT}" --shaper-rt-priority
[[ "${SHAPER_SPIN}" =~ ^(0|[1-9][0-9]{0,3})$ && ${SHAPER_SPIN} -le 1000 ]] ||
  die "--shaper-spin-us must be 0..1000 (us; channel_shaper --release-spin-us), got '${SHAPER_SPIN}'"
cpu_pins "${CPUS}"  # lib/run_common.sh: MASTER_PIN, SLAVE_PIN, SHAPER_PIN (taskset prefixes)
SHAPER_PREFIX=("${SHAPER_PIN[@]}")
[[ ${SHAPER_RT} -eq 0 ]] || SHAPER_PREFIX+=(chrt -f "${SHAPER_RT}")
check_duration "${DURATION}"
resolve_config "${CONFIG}"
# A fresh run folder: nothing of an earlier run may be read as this one's (lib/run_common.sh).
[[ -n "${OUT}" ]] || OUT="${REPO_ROOT}/runs/${NAME}-$(date +%Y%m%d-%H%M%S)"
fresh_out "${OUT}"

mkdir -p -- "${BUILD_DIR}"
BUILD_DIR=$(cd -- "${BUILD_DIR}" && pwd -P)
TARGETS=(master_node slave_node channel_shaper fake_arm_driver merge_summaries)
if [[ ${DO_BUILD} -eq 1 ]]; then
  if [[ -x "${SCRIPT_DIR}/build.sh" ]]; then
    build_args=(--build-dir "${BUILD_DIR}")
    for t in "${TARGETS[@]}"; do build_args+=(--target "$t"); done
    "${SCRIPT_DIR}/build.sh" "${build_args[@]}"
  else
    [[ -f "${BUILD_DIR}/build.ninja" || -f "${BUILD_DIR}/Makefile" ]] ||
      cmake -S "${REPO_ROOT}" -B "${BUILD_DIR}" -DCMAKE_BUILD_TYPE=Release
    cmake --build "${BUILD_DIR}" -j "$(nproc)" --target "${TARGETS[@]}"
  fi
fi
MASTER_BIN="${BUILD_DIR}/master_node/master_node"
SLAVE_BIN="${BUILD_DIR}/slave_node/slave_node"
SHAPER_BIN="${BUILD_DIR}/channel_shaper/channel_shaper"
ARM_BIN="${BUILD_DIR}/fake_arm_driver/fake_arm_driver"
MERGE_BIN="${BUILD_DIR}/tools/merge_summaries"
for b in "${MASTER_BIN}" "${SLAVE_BIN}" "${SHAPER_BIN}" "${MERGE_BIN}"; do
  [[ -x "$b" ]] || die "missing binary $b (build first, or give --build-dir)"
done
[[ "${ARM}" != external || -x "${ARM_BIN}" ]] || die "missing binary ${ARM_BIN}"

mkdir -p -- "${OUT}"
OUT=$(cd -- "${OUT}" && pwd -P)
pairs_plan "${MASTER_BIN}"
if pairs_mode; then
  # ~0.3 s of process start each on 2 vCPUs (3 per pair, 5 with the arm drivers), and margin.
  per_pair=3
  [[ "${ARM}" != external ]] || per_pair=5
  START_LEAD_NS=$(( (2 + (${#PAIR_NAMES[@]} * per_pair + 2) / 3) * 1000000000 ))
  STOP_ON_FAILURE=1
fi
SHAPER_OPTS=()
# Cyclone 0.10 puts only KEEP_LAST readers on shared memory; 256 is iceoryx's largest queue.
[[ ${SHM} -eq 0 ]] || SHAPER_OPTS=(--raw-keep-last 256)
[[ ${SHAPER_SPIN} -eq 0 ]] || SHAPER_OPTS+=(--release-spin-us "${SHAPER_SPIN}")
if [[ ${SHM} -eq 1 ]]; then
  command -v iox-roudi > /dev/null || die "--shm needs iox-roudi (Debian package iceoryx: launch_scripts/setup.sh)"
  if [[ -n "${CYCLONEDDS_URI:-}" ]]; then
    CYCLONEDDS_URI+=",<SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel></SharedMemory>"
  else
    "${SCRIPT_DIR}/make_cyclonedds_xml.sh" --iface lo --peer 127.0.0.1 --no-self --shm --out "${OUT}/cyclonedds-shm.xml"
    CYCLONEDDS_URI="file://${OUT}/cyclonedds-shm.xml"
  fi
fi
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://${REPO_ROOT}/config/cyclonedds/loopback.xml}"
NODE_RT=()
if [[ ${RT_PRIORITY} -gt 0 ]]; then
  NODE_RT=(--rt-priority "${RT_PRIORITY}")
  CYCLONEDDS_URI+=",$(rt_cyclone_fragment "${RT_PRIORITY}")"  # Cyclone's receive thread real-time too
fi
rcvbuf_check "${PROG}" "${CYCLONEDDS_URI}"  # the UDP receive buffer asked for against net.core.rmem_max

if [[ ${SECURE} -eq 1 ]] && pairs_mode; then
  pairs_security  # lib/run_pairs.sh: one folder per pair, its identities and permissions its own
elif [[ ${SECURE} -eq 1 ]]; then
  # The permissions name the topics, so they need the run's dds.topic_prefix as the processes will
  # read it: the config file's after the --set overrides, applied as the loader does (in order, a map
  # value such as --set 'dds={topic_prefix: p}' merged into the section; lib/pairs.py prefix).
  SET_ARGS=()
  for s in "${SETS[@]}"; do SET_ARGS+=(--set "$s"); done
  PREFIX=$(/usr/bin/python3 "${SCRIPT_DIR}/lib/pairs.py" prefix "${CONFIG}" "${SET_ARGS[@]}") ||
    die "cannot read dds.topic_prefix of ${CONFIG} after the --set overrides (see above)"
  "${SCRIPT_DIR}/make_security.sh" --out "${OUT}/security" --prefix "${PREFIX}" > "${OUT}/security.log"
  SETS+=("security.enabled=true" "security.dir=${OUT}/security")
fi

ARGS=(--config "${CONFIG}")
for s in "${SETS[@]}"; do ARGS+=(--set "$s"); done
[[ -z "${DURATION}" ]] || ARGS+=(--duration "${DURATION}")

if [[ ${SHM} -eq 1 ]]; then
  # RouDi before the common start is fixed (it takes 1-3 s here; the processes wait for it);
  # stopped on every way out, after the processes it serves.
  mkdir -p -- "${OUT}/dds_trace"
  trap '"${SCRIPT_DIR}/roudi.sh" stop --dir "${OUT}/roudi" || true' EXIT
  rrc=0
  "${SCRIPT_DIR}/roudi.sh" start --dir "${OUT}/roudi" || rrc=$?
  [[ ${rrc} -eq 0 ]] || die "--shm: RouDi did not start (roudi.sh status ${rrc}; see above)"
  echo "run.sh: iox-roudi started (pid $(< "${OUT}/roudi/roudi.pid"), log ${OUT}/roudi/roudi.log)"
fi

START=$(( $(date +%s%N) + START_LEAD_NS ))
T0=$(date +%s%N)
echo "run.sh: ${NAME} (${ARM} arms$([[ ${SECURE} -eq 0 ]] || echo ", secure DDS profile")$([[ ${SHM} -eq 0 ]] || echo ", shared memory")) -> ${OUT}"
echo "run.sh: CYCLONEDDS_URI=${CYCLONEDDS_URI}; common start at ${START} ns (in $(( START_LEAD_NS / 1000000000 )) s)"

NAMES=()
PIDS=()
launch() {  # launch NAME COMMAND...: background process, output in OUT/NAME.log
  local name=$1; shift
  local uri=${CYCLONEDDS_URI}
  # --shm: each process traces its endpoints (QoS) and their iceoryx attachment for transport_report.
  if [[ ${SHM} -eq 1 ]]; then
    mkdir -p -- "$(dirname -- "${OUT}/dds_trace/${name}.log")"
    uri+=",<Tracing><Category>shm,discovery</Category><OutputFile>${OUT}/dds_trace/${name}.log</OutputFile></Tracing>"
  fi
  CYCLONEDDS_URI=${uri} "$@" > "${OUT}/${name}.log" 2>&1 &
  NAMES+=("${name}")
  PIDS+=("$!")
}

INTERRUPTED=0
stop_all() {
  local i
  for i in "${!PIDS[@]}"; do
    kill -TERM "${PIDS[$i]}" 2> /dev/null || true
  done
}
on_signal() {
  INTERRUPTED=1
  echo "" >&2
  echo "run.sh: interrupted: stopping ${NAMES[*]}" >&2
  stop_all
}
trap on_signal INT TERM

# transport_into DIR TRACE_DIR: which transport carried each hop, into DIR/summary.json ("transport").
transport_into() {
  local dir=$1 traces=$2 args=()
  [[ -f "${dir}/summary.json" ]] && args=(--summary "${dir}/summary.json")
  if [[ ${SHM} -eq 1 ]]; then
    "${REPO_ROOT}/tools/transport_report" "${traces}" "${args[@]}" ||
      echo "run.sh: transport_report failed for ${dir}: which hops used shared memory is unknown" >&2
  else
    "${REPO_ROOT}/tools/transport_report" --shm-off "${args[@]}" > /dev/null ||
      echo "run.sh: transport_report failed: ${dir}/summary.json has no transport section" >&2
  fi
}

if pairs_mode; then
  for i in "${!PAIR_NAMES[@]}"; do
    p=${PAIR_NAMES[$i]}
    PARGS=(--config "${PAIR_CONFIGS[$i]}" "${ARGS[@]:2}")  # ARGS without the base --config
    [[ ${SECURE} -eq 0 ]] || PARGS+=(--set security.enabled=true --set "security.dir=${OUT}/pairs/${p}/security")
    launch "pairs/${p}/shaper" "${SHAPER_PREFIX[@]}" "${SHAPER_BIN}" "${PARGS[@]}" --out "${OUT}/pairs/${p}/shaper" --start-at-ns "${START}" \
      "${SHAPER_OPTS[@]}" "${NODE_RT[@]}"
    if [[ "${ARM}" == external ]]; then
      for side in slave master; do
        pin=("${SLAVE_PIN[@]}")
        [[ ${side} == slave ]] || pin=("${MASTER_PIN[@]}")
        launch "pairs/${p}/arm_${side}" "${pin[@]}" "${ARM_BIN}" "${PARGS[@]}" --side "${side}" --out "${OUT}/pairs/${p}/arm_${side}" \
          --start-at-ns "${START}" "${NODE_RT[@]}"
      done
    fi
    launch "pairs/${p}/slave" "${SLAVE_PIN[@]}" "${SLAVE_BIN}" "${PARGS[@]}" --out "${OUT}/pairs/${p}/slave" --start-at-ns "${START}" \
      --arm "${ARM}" "${NODE_RT[@]}"
    launch "pairs/${p}/master" "${MASTER_PIN[@]}" "${MASTER_BIN}" "${PARGS[@]}" --out "${OUT}/pairs/${p}/master" --start-at-ns "${START}" \
      --arm "${ARM}" "${NODE_RT[@]}"
  done
  TOTAL="${DURATION}"
  watch_run "" ""
  wait_all
  trap - INT TERM
  [[ ${SHM} -eq 0 ]] || "${SCRIPT_DIR}/roudi.sh" stop --dir "${OUT}/roudi" || true
  WALL=$(awk -v a="${T0}" -v b="$(date +%s%N)" 'BEGIN{printf "%.3f", (b - a) / 1e9}')
  merge_pairs "${MERGE_BIN}" "${WALL}"
  for p in "${PAIR_NAMES[@]}"; do transport_into "${OUT}/pairs/${p}" "${OUT}/dds_trace/pairs/${p}"; done
  finish_pairs "${DO_PLOT}" "${WALL}" "${INTERRUPTED}"
fi

launch shaper "${SHAPER_PREFIX[@]}" "${SHAPER_BIN}" "${ARGS[@]}" --out "${OUT}/shaper" --start-at-ns "${START}" \
  "${SHAPER_OPTS[@]}" "${NODE_RT[@]}"
if [[ "${ARM}" == external ]]; then
  launch arm_slave "${SLAVE_PIN[@]}" "${ARM_BIN}" "${ARGS[@]}" --side slave --out "${OUT}/arm_slave" --start-at-ns "${START}" "${NODE_RT[@]}"
  launch arm_master "${MASTER_PIN[@]}" "${ARM_BIN}" "${ARGS[@]}" --side master --out "${OUT}/arm_master" --start-at-ns "${START}" "${NODE_RT[@]}"
fi
launch slave "${SLAVE_PIN[@]}" "${SLAVE_BIN}" "${ARGS[@]}" --out "${OUT}/slave" --start-at-ns "${START}" --arm "${ARM}" "${NODE_RT[@]}"
launch master "${MASTER_PIN[@]}" "${MASTER_BIN}" "${ARGS[@]}" --out "${OUT}/master" --start-at-ns "${START}" --arm "${ARM}" "${NODE_RT[@]}"

TOTAL="${DURATION}"
watch_run "${OUT}/master/status.txt" "${OUT}/slave/status.txt"
wait_all
trap - INT TERM
[[ ${SHM} -eq 0 ]] || "${SCRIPT_DIR}/roudi.sh" stop --dir "${OUT}/roudi" || true
WALL=$(awk -v a="${T0}" -v b="$(date +%s%N)" 'BEGIN{printf "%.3f", (b - a) / 1e9}')
merge_run "${MERGE_BIN}" "${WALL}"

transport_into "${OUT}" "${OUT}/dds_trace"

plot_and_finish "${DO_PLOT}" "${WALL}" "${INTERRUPTED}"
