#!/usr/bin/env bash
# One distributed run across several hosts: channel_shaper, slave_node and master_node each on the
# host the hosts file names, then the merged summary, the result table and the figures, as run.sh.
# Usage: launch_scripts/run_hosts.sh HOSTS.yaml [CONFIG] [--duration S] [--out DIR] [--set key=value ...]
#          [--lead S] [--max-clock-offset-ms X] [--build-dir DIR] [--no-plot]
#          [--arm simulated|external] [--secure] [--shm]
#          [--rt-priority P] [--shaper-rt-priority P] [--shaper-spin-us US] [--match-timeout S]
#          [--future-tolerance-ms MS]
#   HOSTS.yaml   which host runs master / slave / shaper and how to reach it (schema and example:
#                config/hosts/example.yaml; launch_scripts/lib/hosts_file.py)
#   CONFIG       experiment YAML inside this repository (default config/case1_sine.yaml); every host
#                reads it at the same path in its own checkout. With a pairs list (README "Many pairs"),
#                every pair's shaper/slave/master on the hosts of `roles`, or of the hosts file's `pairs`
#                entry for it; each pair's config is checked here and sent to its hosts
#   --out        run folder here (default runs/<config-name>-hosts-<timestamp>); it must not exist or be
#                empty (an earlier run's files are never reused)
#   --lead       seconds from the checks to the common start (default 10, + 1 per process after the first
#                three: pairs and --arm external start more)
#   --max-clock-offset-ms  overrides the hosts file's max_clock_offset_ms
#   --build-dir  this host's build (merge_summaries) and the hosts' default build_dir; relative to the
#                repository (default build)
#   --arm external  one fake_arm_driver per node (per pair), on the node's host (start_process.sh arm_master)
#   --secure     the secure DDS profile: make_security.sh writes OUT/security here (with pairs, one per
#                pair), and each process's host gets only the shared files and that process's own
#                identity, in its run folder (the CA keys stay here)
#   --shm        refused, naming why: shared memory joins processes of one host only (one RouDi per
#                host, and Cyclone 0.10 cannot tell hosts apart without a MAC address); use run.sh --shm
#   --rt-priority, --match-timeout, --future-tolerance-ms: passed to both nodes (start_master.sh --help);
#                --rt-priority to the arm drivers and the shaper's release thread too (as run.sh),
#                --future-tolerance-ms to the shaper too (the t_exp lead it accepts)
#   --shaper-rt-priority  runs every channel_shaper under `chrt -f P` on its host (all its threads
#                SCHED_FIFO P; start_process.sh --process-rt-priority), as run.sh
#   --shaper-spin-us  every shaper wakes US before each due time and spins to it (channel_shaper
#                --release-spin-us), as run.sh
# First every host is checked through its reach command (same git commit and uncommitted changes,
# same config, binaries built, the domain's UDP ports free) and its clock offset measured; nothing
# starts if any check fails or an offset may exceed the bound. Ctrl-C, SIGTERM or any process failing
# stops every process (each still writes its summary). Exit status as run.sh: 0 ok, 130 after an
# interrupt, 1 otherwise (also after a watchdog stop). A value-taking option may be given once (--set
# is repeatable), and its value may not start with --.
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
PROG=run_hosts.sh
# shellcheck source=lib/run_common.sh
source "${SCRIPT_DIR}/lib/run_common.sh"
# shellcheck source=lib/run_pairs.sh
source "${SCRIPT_DIR}/lib/run_pairs.sh"
usage() { sed -n '2,40p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

HOSTS=""
CONFIG=""
DURATION=""
OUT=""
BUILD_DIR=build
LEAD_S=""
MAX_OFFSET=""
DO_PLOT=1
RT_PRIORITY=0
SHAPER_RT=0
SHAPER_SPIN=0
ARM=simulated
SECURE=0
SETS=()
NODE_OPTS=()
TOLERANCE_OPTS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) value_once "$@"; DURATION=$2; shift 2 ;;
    --out) value_once "$@"; OUT=$2; shift 2 ;;
    --set) need_value "$@"; SETS+=("$2"); shift 2 ;;
    --lead) value_once "$@"; LEAD_S=$2; shift 2 ;;
    --max-clock-offset-ms) value_once "$@"; MAX_OFFSET=$2; shift 2 ;;
    --build-dir) value_once "$@"; BUILD_DIR=$2; shift 2 ;;
    --no-plot) DO_PLOT=0; shift ;;
    --arm) value_once "$@"; ARM=$2; shift 2 ;;
    --secure) SECURE=1; shift ;;
    --shm) die "--shm is for one host (run.sh --shm): Cyclone's shared memory joins only processes on the same host; across the hosts file's hosts every host would need its own RouDi, and Cyclone 0.10 tells hosts apart by an iceoryx address that is all zeros on an interface without a MAC address (lo here), so a hop between two hosts could be taken for a local one. Not supported" ;;
    --rt-priority) value_once "$@"; RT_PRIORITY=$2; shift 2 ;;
    --shaper-rt-priority) value_once "$@"; SHAPER_RT=$2; shift 2 ;;
    --shaper-spin-us) value_once "$@"; SHAPER_SPIN=$2; shift 2 ;;
    --match-timeout) value_once "$@"; NODE_OPTS+=("$1" "$2"); shift 2 ;;
    --future-tolerance-ms) value_once "$@"; NODE_OPTS+=("$1" "$2"); TOLERANCE_OPTS=("$1" "$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) usage >&2; die "unknown option '$1'" ;;
    *)
      if [[ -z "${HOSTS}" ]]; then HOSTS=$1
      elif [[ -z "${CONFIG}" ]]; then CONFIG=$1
      else die "only HOSTS.yaml and one CONFIG may be given (got '$1' too)"; fi
      shift ;;
  esac
done
[[ -n "${HOSTS}" ]] || { usage >&2; die "HOSTS.yaml is required"; }
[[ -f "${HOSTS}" ]] || die "hosts file '${HOSTS}' not found"
check_duration "${DURATION}"
check_rt_priority "${RT_PRIORITY}"
check_rt_priority "${SHAPER_RT}" --shaper-rt-priority
# Integers as decimal (10#: bash arithmetic would read a leading zero as octal, 08 an error); from
# here on in their plain form, as the processes get them.
RT_PRIORITY=$((10#${RT_PRIORITY}))
SHAPER_RT=$((10#${SHAPER_RT}))
if ! [[ "${SHAPER_SPIN}" =~ ^0*[0-9]{1,4}$ ]] || (( 10#${SHAPER_SPIN} > 1000 )); then
  die "--shaper-spin-us must be 0..1000 (us; channel_shaper --release-spin-us), got '${SHAPER_SPIN}'"
fi
SHAPER_SPIN=$((10#${SHAPER_SPIN}))
case "${ARM}" in simulated|external) ;; *) die "--arm must be simulated or external, got '${ARM}'" ;; esac
ARM_OPTS=()
SHAPER_OPTS=("${TOLERANCE_OPTS[@]}")
[[ ${RT_PRIORITY} -eq 0 ]] || { NODE_OPTS+=(--rt-priority "${RT_PRIORITY}"); ARM_OPTS+=(--rt-priority "${RT_PRIORITY}")
                                SHAPER_OPTS+=(--rt-priority "${RT_PRIORITY}"); }
[[ ${SHAPER_RT} -eq 0 ]] || SHAPER_OPTS+=(--process-rt-priority "${SHAPER_RT}")
[[ ${SHAPER_SPIN} -eq 0 ]] || SHAPER_OPTS+=(--release-spin-us "${SHAPER_SPIN}")
NODE_OPTS+=(--arm "${ARM}")
if [[ -n "${LEAD_S}" ]]; then
  [[ "${LEAD_S}" =~ ^0*[0-9]{1,9}([.][0-9]+)?$ ]] ||
    die "--lead must be a decimal number of s (at least 2, up to 9 digits before the point), got '${LEAD_S}'"
  (( 10#${LEAD_S%.*} >= 2 )) || die "--lead must be at least 2 s, got '${LEAD_S}'"
fi
resolve_config "${CONFIG}"
# A fresh run folder here: nothing of an earlier run may be read as this one's (lib/run_common.sh).
[[ -n "${OUT}" ]] || OUT="${REPO_ROOT}/runs/${NAME}-hosts-$(date +%Y%m%d-%H%M%S)"
fresh_out "${OUT}"
LOCAL_BUILD=${BUILD_DIR}
[[ "${LOCAL_BUILD}" == /* ]] || LOCAL_BUILD="${REPO_ROOT}/${LOCAL_BUILD}"
MERGE_BIN="${LOCAL_BUILD}/tools/merge_summaries"
[[ -x "${MERGE_BIN}" ]] || die "missing ${MERGE_BIN} (launch_scripts/build.sh --target merge_summaries, or --build-dir)"

mkdir -p -- "${OUT}"
OUT=$(cd -- "${OUT}" && pwd -P)
RUNID="$(basename -- "${OUT}")-$(date +%Y%m%d-%H%M%S)-$$"  # the folder on each host, under its runs_dir
pairs_plan "${LOCAL_BUILD}/master_node/master_node"
# Process start through a reach command took 0.7-7 s on this loaded 2-vCPU VM (netns); with pairs
# and arm drivers several start at once: 10 s, and 1 s per process after the first three (two pairs
# with external arms, 10 processes, took over 15 s to start here).
PER_PAIR=3
[[ "${ARM}" == simulated ]] || PER_PAIR=5
N_PROCS=$(( (${#PAIR_NAMES[@]} > 0 ? ${#PAIR_NAMES[@]} : 1) * PER_PAIR ))
[[ -n "${LEAD_S}" ]] || LEAD_S=$(( 10 + N_PROCS - 3 ))

# The hosts file, checked by the helper: per role HOST_/REACH_/ADDR_/IFACE_/REPO_/BUILD_/RUNS_/PEERS_
# (with pairs, per pair index i too: HOST_master_0, ...), and DOMAIN, TOTAL, CONFIG_REL.
HELPER=("/usr/bin/python3" "${SCRIPT_DIR}/lib/hosts_file.py")
HARGS=("${HOSTS}" --repo "${REPO_ROOT}" --config "${CONFIG}" --build-dir "${BUILD_DIR}")
for s in "${SETS[@]}"; do HARGS+=(--set "$s"); done
[[ -z "${DURATION}" ]] || HARGS+=(--duration "${DURATION}")
[[ -z "${MAX_OFFSET}" ]] || HARGS+=(--max-clock-offset-ms "${MAX_OFFSET}")
[[ "${ARM}" == simulated ]] || HARGS+=(--arm external)  # the check: fake_arm_driver built on the nodes' hosts
! pairs_mode || HARGS+=(--pairs-json "${OUT}/pairs.json")
PLAN=$("${HELPER[@]}" plan "${HARGS[@]}") || exit 1
eval "${PLAN}"
ROLES=(shaper slave master)
# One unit per process: its role (whose plan variables place it: an arm driver runs on its node's
# host), its kind (the process: shaper, slave, master, arm_slave, arm_master), the suffix of its plan
# variables, its name (a pair's: pairs/P/KIND), its folder under RUNID on its host and here under OUT.
U_ROLE=() U_KIND=() U_SFX=() U_NAME=() U_SUB=() U_PAIR=()
add_unit() {  # add_unit ROLE KIND SFX PAIR
  U_ROLE+=("$1"); U_KIND+=("$2"); U_SFX+=("$3"); U_PAIR+=("$4")
  if [[ -n "$4" ]]; then U_NAME+=("pairs/$4/$2"); U_SUB+=("/pairs/$4"); else U_NAME+=("$2"); U_SUB+=(""); fi
}
add_units() {  # add_units SFX PAIR: the processes of one pair (or of the run)
  local role
  for role in "${ROLES[@]}"; do
    add_unit "${role}" "${role}" "$1" "$2"
    [[ "${ARM}" == simulated || "${role}" == shaper ]] || add_unit "${role}" "arm_${role}" "$1" "$2"
  done
}
if pairs_mode; then
  for i in "${!PAIR_NAMES[@]}"; do add_units "_${i}" "${PAIR_NAMES[$i]}"; done
else
  add_units "" ""
fi

echo "${PROG}: ${NAME} on ${HOST_NAMES[*]} (master ${HOST_master}, slave ${HOST_slave}, shaper ${HOST_shaper}$(
  pairs_mode && echo "; ${#PAIR_NAMES[@]} pairs, placed by roles and the hosts file's pairs")$(
  [[ "${ARM}" == simulated ]] || echo "; external arms on the nodes' hosts")$(
  [[ ${SECURE} -eq 0 ]] || echo "; secure DDS profile")) -> ${OUT}"
echo "${PROG}: checking the hosts: git commit, ${CONFIG_REL}, binaries, UDP ports of domain ${DOMAIN}, clocks"
"${HELPER[@]}" check "${HARGS[@]}" --out "${OUT}/hosts.json" || exit 1

remote_dir() { local -n runs="RUNS_${U_ROLE[$1]}${U_SFX[$1]}"; printf '%s' "${runs}/${RUNID}${U_SUB[$1]}"; }  # of unit $1
pid_file() { printf '%s' "$(remote_dir "$1")/${U_KIND[$1]}.pid"; }  # where unit $1's host keeps its pid
q() { printf '%q' "$1"; }
# on UNIT SCRIPT: runs SCRIPT with bash on the unit's host through its reach command (script on stdin).
on() { local -n reach="REACH_${U_ROLE[$1]}${U_SFX[$1]}"; "${reach[@]}" bash -s <<< "$2"; }

# U_TEXT[u]: a pair's config as its process's host reads it (lib/pairs.py render: relative paths
# against that host's checkout), rendered before the common start is fixed.
U_TEXT=()
declare -A RENDERED  # pair|repo -> text
for u in "${!U_ROLE[@]}"; do
  U_TEXT+=("")
  [[ -n "${U_PAIR[$u]}" ]] || continue
  repo_var="REPO_${U_ROLE[$u]}${U_SFX[$u]}"
  key="${U_PAIR[$u]}|${!repo_var}"
  if [[ -z "${RENDERED[${key}]+x}" ]]; then
    RENDERED[${key}]=$(/usr/bin/python3 "${SCRIPT_DIR}/lib/pairs.py" render "${CONFIG}" --pair "${U_PAIR[$u]}" \
      --config-dir "${!repo_var}/$(dirname -- "${CONFIG_REL}")") || die "pair ${U_PAIR[$u]}: cannot render its config"
  fi
  U_TEXT[$u]=${RENDERED[${key}]}
done

# --secure: the files here (one folder per pair: a pair's identities and permissions its own), then
# to each process's host only what that process needs (security_files.cpp: the shared files and
# its own identity), in <run folder>/security_<process> there, before the common start is fixed.
U_SECURITY=()
SET_ARGS=()
for s in "${SETS[@]}"; do SET_ARGS+=(--set "$s"); done
if [[ ${SECURE} -eq 1 ]]; then
  command -v base64 > /dev/null || die "--secure needs base64 here (coreutils) to send the certificates"
  if pairs_mode; then
    pairs_security  # lib/run_pairs.sh: OUT/pairs/<pair>/security, the run's CAs, the pair's identities
  else
    prefix=$(/usr/bin/python3 "${SCRIPT_DIR}/lib/pairs.py" prefix "${CONFIG}" "${SET_ARGS[@]}") ||
      die "cannot read dds.topic_prefix of ${CONFIG}"
    "${SCRIPT_DIR}/make_security.sh" --out "${OUT}/security" --prefix "${prefix}" > "${OUT}/security.log" ||
      die "make_security.sh failed (see ${OUT}/security.log)"
  fi
  for u in "${!U_ROLE[@]}"; do
    local_sec="${OUT}${U_SUB[$u]}/security"
    k=${U_KIND[$u]}
    dir=$(remote_dir "$u")
    payload=$(tar cf - -C "${local_sec}" identity_ca.pem permissions_ca.pem governance.p7s \
                "${k}_cert.pem" "${k}_key.pem" "${k}_permissions.p7s" | base64 -w 0) ||
      die "cannot pack the security files of ${U_NAME[$u]}"
    on "$u" "umask 077 && mkdir -p $(q "${dir}/security_${k}") && echo $(q "${payload}") | base64 -d | tar xf - -C $(q "${dir}/security_${k}")" ||
      die "could not send the security files of ${U_NAME[$u]} to its host"
    U_SECURITY[$u]="${dir}/security_${k}"
  done
  echo "${PROG}: secure DDS profile: certificates made in ${OUT}$(pairs_mode && echo "/pairs/<pair>")/security, each host got its processes' identities"
fi

START=$(awk -v n="$(date +%s%N)" -v l="${LEAD_S}" 'BEGIN{printf "%.0f", n + l * 1e9}')
T0=$(date +%s%N)
echo "${PROG}: common start at ${START} ns (in ${LEAD_S} s); folders on the hosts: <runs_dir>/${RUNID}"

NAMES=()
PIDS=()
MONITORS=()
# The process of unit U: its start script on its host; its pid (the start scripts exec the binary)
# in DIR/ROLE.pid there, its output in OUT/NAME.log here. A pair's process gets the pair's config
# (lib/pairs.py render, relative paths against that host's checkout), written to DIR/config.yaml.
launch_unit() {
  local u=$1 role=${U_ROLE[$1]} kind=${U_KIND[$1]} dir config=${CONFIG_REL} script=""
  dir=$(remote_dir "$u")
  local -n peers="PEERS_${role}${U_SFX[$u]}" repo="REPO_${role}${U_SFX[$u]}" iface="IFACE_${role}${U_SFX[$u]}" \
           build="BUILD_${role}${U_SFX[$u]}"
  if [[ -n "${U_PAIR[$u]}" ]]; then
    config="${dir}/config.yaml"
    # Written to a file of its own, then renamed: a pair's other process on this host may be reading it.
    script="mkdir -p $(q "${dir}") && cat > $(q "${config}.${kind}") <<'TELEOP_PAIR_CONFIG_END' && mv -f $(q "${config}.${kind}") $(q "${config}")
${U_TEXT[$u]}
TELEOP_PAIR_CONFIG_END
"
  fi
  local args=("launch_scripts/start_process.sh" "${kind}" "${config}" --start-at-ns "${START}" --iface "${iface}"
              --out "${dir}" --build-dir "${build}") p s
  for p in "${peers[@]}"; do args+=(--peer "$p"); done
  for s in "${SETS[@]}"; do args+=(--set "$s"); done
  [[ -z "${U_SECURITY[$u]:-}" ]] || args+=(--set security.enabled=true --set "security.dir=${U_SECURITY[$u]}")
  [[ -z "${DURATION}" ]] || args+=(--duration "${DURATION}")
  case "${kind}" in
    master|slave) args+=("${NODE_OPTS[@]}") ;;
    arm_*) args+=("${ARM_OPTS[@]}") ;;
    shaper) args+=("${SHAPER_OPTS[@]}") ;;
  esac
  script+="cd $(q "${repo}") && mkdir -p $(q "${dir}") && echo \$\$ > $(q "$(pid_file "$u")") && exec"
  for p in "${args[@]}"; do script+=" $(q "$p")"; done
  mkdir -p -- "$(dirname -- "${OUT}/${U_NAME[$u]}")"
  on "$u" "${script}" > "${OUT}/${U_NAME[$u]}.log" 2>&1 &
  NAMES+=("${U_NAME[$u]}")
  PIDS+=("$!")
}
# A node's status.txt, once a second while it runs, into OUT/<its folder>/.ROLE.status (the progress line).
monitor_status() {
  local u=$1 role=${U_ROLE[$1]} dir
  dir=$(remote_dir "$u")
  local script="p=$(q "$(pid_file "$u")"); f=$(q "${dir}/${role}/status.txt")
for i in \$(seq 200); do [ -s \"\$p\" ] && break; sleep 0.1; done
pid=\$(cat \"\$p\" 2>/dev/null) || exit 0
while kill -0 \"\$pid\" 2>/dev/null; do [ -f \"\$f\" ] && cat \"\$f\"; echo; sleep 1; done"
  local status="${OUT}${U_SUB[$u]}/.${role}.status"
  (on "$u" "${script}" 2> /dev/null | while IFS= read -r line; do
     [[ -z "${line}" ]] || printf '%s\n' "${line}" > "${status}"
   done) &
  MONITORS+=("$!")
}
pair_status() { printf '%s' "${OUT}/pairs/$1/.$2.status"; }

INTERRUPTED=0
stop_all() {  # SIGTERM to every process, on its host (through the reach command: works for ssh too)
  local u stoppers=()
  for u in "${!U_ROLE[@]}"; do
    on "$u" "kill -TERM \$(cat $(q "$(pid_file "$u")") 2>/dev/null) 2>/dev/null; true" \
      > /dev/null 2>&1 &
    stoppers+=("$!")
  done
  wait "${stoppers[@]}" 2> /dev/null || true
}
on_signal() {
  INTERRUPTED=1
  echo "" >&2
  echo "${PROG}: interrupted: stopping ${NAMES[*]}" >&2
  stop_all
}
trap on_signal INT TERM

for u in "${!U_ROLE[@]}"; do launch_unit "$u"; done
for u in "${!U_ROLE[@]}"; do [[ "${U_KIND[$u]}" != master && "${U_KIND[$u]}" != slave ]] || monitor_status "$u"; done

STOP_ON_FAILURE=1 watch_run "${OUT}/.master.status" "${OUT}/.slave.status"
wait_all
wait "${MONITORS[@]}" 2> /dev/null || true  # they end with their node
trap - INT TERM

# Bring the folders home: tar over the reach command's pipe (ssh and netns alike).
for u in "${!U_ROLE[@]}"; do
  kind=${U_KIND[$u]}
  dir=$(remote_dir "$u")
  host_var="HOST_${U_ROLE[$u]}${U_SFX[$u]}"
  if ! on "$u" "cd $(q "${dir}") && tar cf - ${kind} cyclonedds-${kind}.xml" | tar xf - -C "${OUT}${U_SUB[$u]}"; then
    echo "${PROG}: could not collect ${dir}/${kind} from host ${!host_var}" >&2
  fi
done
WALL=$(awk -v a="${T0}" -v b="$(date +%s%N)" 'BEGIN{printf "%.3f", (b - a) / 1e9}')
if pairs_mode; then
  merge_pairs "${MERGE_BIN}" "${WALL}" --hosts "${OUT}/hosts.json"
  finish_pairs "${DO_PLOT}" "${WALL}" "${INTERRUPTED}"
fi
merge_run "${MERGE_BIN}" "${WALL}" --hosts "${OUT}/hosts.json"
plot_and_finish "${DO_PLOT}" "${WALL}" "${INTERRUPTED}"
