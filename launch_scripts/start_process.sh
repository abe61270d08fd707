#!/usr/bin/env bash
# One process of a multi-host run (used by start_master.sh, start_slave.sh, start_shaper.sh, and
# by run_hosts.sh --arm external for arm_master / arm_slave, the fake_arm_driver of each side):
# renders a unicast Cyclone DDS config for this host with make_cyclonedds_xml.sh, then execs the
# binary with it. Every host gets the same CONFIG, --set overrides and --start-at-ns.
# Usage: start_process.sh master|slave|shaper|arm_master|arm_slave [CONFIG] --start-at-ns N --peer ADDR [--peer ADDR ...]
#          --iface NAME|ADDR [--out DIR] [--duration S] [--set key=value ...] [--build-dir DIR]
#          [--dds-xml FILE] [--join] [--shm]
#          [--rt-priority P] [--process-rt-priority P] [--future-tolerance-ms MS]
#          nodes only: [--arm simulated|external] [--match-timeout S]
#                      [--log-level L]      shaper only: [--grace S] [--release-spin-us US]
#   CONFIG         experiment YAML (default config/case1_sine.yaml)
#   --start-at-ns  the common start, CLOCK_REALTIME ns, identical on all hosts (clocks synchronised)
#   --peer         another host running a process of this run (IPv4 or hostname), repeatable
#   --iface        this host's interface (eth0) or address (10.0.0.1)
#   --out          run folder on this host (default runs/<config>-<kind>-<timestamp>); the process
#                  writes DIR/<kind>/ (which must not exist or be empty) and DIR/cyclonedds-<kind>.xml
#   --build-dir    where the binaries are (default build/)
#   --dds-xml      use this Cyclone XML instead of rendering one (then --peer/--iface are not needed)
#   --shm          render with Cyclone's shared-memory transport for the processes on this host (needs
#                  a RouDi running here: launch_scripts/roudi.sh start --dir D, and stop it after them)
#   --rt-priority  the process's loop (a node's, a driver's) or release thread (the shaper's) with
#                  SCHED_FIFO P, and Cyclone's receive thread with SCHED_FIFO P-1 (as run.sh does)
#   --process-rt-priority  runs the whole process under `chrt -f P`: every thread SCHED_FIFO P (run.sh's
#                  --shaper-rt-priority for the shaper, which otherwise starves beside real-time nodes)
#   the other options go to the binary unchanged (master_node --help, channel_shaper --help,
#   fake_arm_driver --help; an arm driver gets --side from its kind)
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
PROG=start_process.sh
# shellcheck source=lib/run_common.sh
source "${SCRIPT_DIR}/lib/run_common.sh"
# shellcheck source=lib/rcvbuf.sh
source "${SCRIPT_DIR}/lib/rcvbuf.sh"
usage() { sed -n '2,23p' "${SCRIPT_DIR}/start_process.sh" | sed 's/^# \{0,1\}//'; }

KIND=${1:-}
case "${KIND}" in
  master|slave|shaper) PROG="start_${KIND}.sh"; shift ;;
  arm_master|arm_slave) PROG="start_process.sh ${KIND}"; shift ;;
  -h|--help) usage; exit 0 ;;
  *) usage >&2; die "first argument must be master, slave, shaper, arm_master or arm_slave (got '${KIND}')" ;;
esac

CONFIG=""
START=""
IFACE=""
OUT=""
DURATION=""
ARM=simulated
BUILD_DIR="${REPO_ROOT}/build"
DDS_XML=""
SHM=0
PEERS=()
SETS=()
PASS=()  # options passed to the binary unchanged
RT_PRIORITY=0
PROCESS_RT=0
node_only() { [[ "${KIND}" == master || "${KIND}" == slave ]] || die "$1 is a node option: the ${KIND} process has no $1"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --start-at-ns) value_once "$@"; START=$2; shift 2 ;;
    --peer) need_value "$@"; PEERS+=("$2"); shift 2 ;;
    --iface) value_once "$@"; IFACE=$2; shift 2 ;;
    --out) value_once "$@"; OUT=$2; shift 2 ;;
    --duration) value_once "$@"; DURATION=$2; shift 2 ;;
    --set) need_value "$@"; SETS+=("$2"); shift 2 ;;
    --arm) node_only "$1"; value_once "$@"; ARM=$2; shift 2 ;;
    --build-dir) value_once "$@"; BUILD_DIR=$2; shift 2 ;;
    --dds-xml) value_once "$@"; DDS_XML=$2; shift 2 ;;
    --shm) SHM=1; shift ;;
    --match-timeout|--log-level) node_only "$1"; value_once "$@"; PASS+=("$1" "$2"); shift 2 ;;
    --future-tolerance-ms) [[ "${KIND}" != arm_* ]] || die "$1 is an option of the nodes and the shaper"
                           value_once "$@"; PASS+=("$1" "$2"); shift 2 ;;
    --rt-priority) value_once "$@"; RT_PRIORITY=$2; shift 2 ;;
    --process-rt-priority) value_once "$@"; PROCESS_RT=$2; shift 2 ;;
    --grace|--release-spin-us) [[ "${KIND}" == shaper ]] || die "$1 is a channel_shaper option"; value_once "$@"; PASS+=("$1" "$2"); shift 2 ;;
    --join) PASS+=("$1"); shift ;;
    -h|--help) usage; exit 0 ;;
    -*) usage >&2; die "unknown option '$1'" ;;
    *) [[ -z "${CONFIG}" ]] || die "only one CONFIG may be given"; CONFIG=$1; shift ;;
  esac
done

check_rt_priority "${RT_PRIORITY}"
check_rt_priority "${PROCESS_RT}" --process-rt-priority
[[ "${START}" =~ ^[0-9]+$ ]] || die "--start-at-ns N is required (CLOCK_REALTIME ns, e.g. \$(( \$(date +%s%N) + 30000000000 )) for 30 s ahead)"
now=$(date +%s%N)
(( START > now )) || echo "${PROG}: warning: the start time lies $(( (now - START) / 1000000 )) ms in the past" >&2
case "${ARM}" in simulated|external) ;; *) die "--arm must be simulated or external" ;; esac
[[ ${RT_PRIORITY} -eq 0 ]] || PASS+=(--rt-priority "${RT_PRIORITY}")
PREFIX=()
[[ ${PROCESS_RT} -eq 0 ]] || PREFIX=(chrt -f "${PROCESS_RT}")
resolve_config "${CONFIG}"

case "${KIND}" in
  master) BIN="${BUILD_DIR}/master_node/master_node" ;;
  slave) BIN="${BUILD_DIR}/slave_node/slave_node" ;;
  shaper) BIN="${BUILD_DIR}/channel_shaper/channel_shaper" ;;
  arm_*) BIN="${BUILD_DIR}/fake_arm_driver/fake_arm_driver" ;;
esac
[[ -x "${BIN}" ]] || die "missing binary ${BIN} (build with launch_scripts/build.sh, or give --build-dir)"

[[ -n "${OUT}" ]] || OUT="${REPO_ROOT}/runs/${NAME}-${KIND}-$(date +%Y%m%d-%H%M%S)"
# This process's own folder must be fresh (DIR itself is shared: the processes of one host, a pid
# file, a pair's config.yaml): an earlier run's summary there would be merged as this run's.
fresh_out "${OUT}/${KIND}" "the ${KIND} folder of --out"
mkdir -p -- "${OUT}"
OUT=$(cd -- "${OUT}" && pwd -P)

if [[ -z "${DDS_XML}" ]]; then
  [[ -n "${IFACE}" ]] || die "--iface NAME|ADDR is required (or --dds-xml FILE)"
  [[ ${#PEERS[@]} -gt 0 ]] || die "at least one --peer ADDR is required (or --dds-xml FILE)"
  DDS_XML="${OUT}/cyclonedds-${KIND}.xml"
  xml_args=(--iface "${IFACE}" --out "${DDS_XML}")
  [[ ${SHM} -eq 0 ]] || xml_args+=(--shm)
  for p in "${PEERS[@]}"; do xml_args+=(--peer "$p"); done
  "${SCRIPT_DIR}/make_cyclonedds_xml.sh" "${xml_args[@]}"
fi
[[ -f "${DDS_XML}" ]] || die "Cyclone config '${DDS_XML}' not found"
# Without a RouDi, Cyclone with shared memory on waits for one forever ("RouDi not found - waiting").
if [[ ${SHM} -eq 1 ]] && ! "${SCRIPT_DIR}/roudi.sh" status > /dev/null; then
  die "--shm: no RouDi runs on this host (start one: launch_scripts/roudi.sh start --dir DIR)"
fi
DDS_XML=$(cd -- "$(dirname -- "${DDS_XML}")" && pwd -P)/$(basename -- "${DDS_XML}")
export CYCLONEDDS_URI="file://${DDS_XML}"
[[ ${RT_PRIORITY} -eq 0 ]] || CYCLONEDDS_URI+=",$(rt_cyclone_fragment "${RT_PRIORITY}")"
rcvbuf_check "${PROG}" "${CYCLONEDDS_URI}"  # this host's net.core.rmem_max against the buffer asked for

ARGS=(--config "${CONFIG}" --out "${OUT}/${KIND}" --start-at-ns "${START}")
for s in "${SETS[@]}"; do ARGS+=(--set "$s"); done
[[ -z "${DURATION}" ]] || ARGS+=(--duration "${DURATION}")
case "${KIND}" in
  master|slave) ARGS+=(--arm "${ARM}") ;;
  arm_*) ARGS+=(--side "${KIND#arm_}") ;;
esac
ARGS+=("${PASS[@]}")
[[ ${PROCESS_RT} -eq 0 ]] || echo "${PROG}: every thread of ${KIND} SCHED_FIFO ${PROCESS_RT} (chrt -f ${PROCESS_RT})" >&2
echo "${PROG}: CYCLONEDDS_URI=${CYCLONEDDS_URI}; start in $(( (START - now) / 1000000 )) ms; output ${OUT}/${KIND}" >&2
exec "${PREFIX[@]}" "${BIN}" "${ARGS[@]}"
