#!/usr/bin/env bash
# Starts and stops iceoryx's RouDi daemon (iox-roudi, Debian package iceoryx), which Cyclone DDS's
# shared-memory transport needs on the host (one RouDi per host, shared by every process on it).
# Usage: launch_scripts/roudi.sh start --dir DIR [--config FILE]
#        launch_scripts/roudi.sh stop --dir DIR
#        launch_scripts/roudi.sh status
#   start   runs iox-roudi in the background with FILE (default config/iceoryx/roudi.toml), waits
#           until it reports ready (10 s at most), writes DIR/roudi.pid and DIR/roudi.log
#   stop    SIGTERM to the RouDi in DIR/roudi.pid (only that process), waits 5 s, then SIGKILL.
#           Stop it only after its clients exited: RouDi sends SIGTERM to the processes still attached.
#   status  prints whether a RouDi runs on this host (it holds /tmp/iox-unique-roudi.lock)
# Exit status: 0 done (status: running), 1 usage error, 2 iox-roudi missing or failed to start
# (status: not running), 4 start: another RouDi already runs on this host (stop it first).
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
CONFIG="${SCRIPT_DIR}/../config/iceoryx/roudi.toml"
LOCK=/tmp/iox-unique-roudi.lock  # iceoryx 2.0's single-RouDi file lock
DIR=""

usage() { sed -n '2,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "roudi.sh: $2" >&2; exit "$1"; }
need_value() {  # a value, not an option name in its place
  [[ $# -ge 2 && -n "$2" ]] || die 1 "option $1 needs a value"
  [[ "$2" != --* ]] || die 1 "option $1 needs a value, got the option '$2' (a value may not start with --)"
}
declare -A SEEN_OPTIONS=()
value_once() { need_value "$@"; [[ -z "${SEEN_OPTIONS[$1]+x}" ]] || die 1 "$1 given twice (give it once)"; SEEN_OPTIONS[$1]=1; }

running() { [[ -e "${LOCK}" ]] && ! flock -n "${LOCK}" true 2> /dev/null; }

ACTION=${1:-}
[[ $# -gt 0 ]] && shift
while [[ $# -gt 0 ]]; do
  case "$1" in
    --dir) value_once "$@"; DIR=$2; shift 2 ;;
    --config) value_once "$@"; CONFIG=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die 1 "unknown argument '$1'" ;;
  esac
done

case "${ACTION}" in
  status)
    if running; then echo "roudi.sh: a RouDi is running on this host"; exit 0; fi
    echo "roudi.sh: no RouDi is running on this host"; exit 2 ;;
  start)
    [[ -n "${DIR}" ]] || die 1 "start needs --dir DIR"
    command -v iox-roudi > /dev/null || die 2 "iox-roudi not found (apt-get install iceoryx, or launch_scripts/setup.sh)"
    [[ -r "${CONFIG}" ]] || die 1 "--config '${CONFIG}' not readable"
    running && die 4 "another RouDi already runs on this host (it holds ${LOCK}); stop it first"
    mkdir -p -- "${DIR}"
    # setsid: RouDi gets its own session, so a Ctrl-C in the terminal reaches only the run script,
    # which stops RouDi after the processes that use it.
    setsid iox-roudi --config-file "${CONFIG}" --log-level warning > "${DIR}/roudi.log" 2>&1 < /dev/null &
    pid=$!
    echo "${pid}" > "${DIR}/roudi.pid"
    for _ in $(seq 100); do
      grep -q "RouDi is ready for clients" "${DIR}/roudi.log" 2> /dev/null && exit 0
      kill -0 "${pid}" 2> /dev/null || break
      sleep 0.1
    done
    kill -TERM "${pid}" 2> /dev/null || true
    rm -f -- "${DIR}/roudi.pid"
    die 2 "iox-roudi did not become ready; last lines of ${DIR}/roudi.log: $(tail -n 5 "${DIR}/roudi.log" | tr '\n' ' ')" ;;
  stop)
    [[ -n "${DIR}" ]] || die 1 "stop needs --dir DIR"
    [[ -f "${DIR}/roudi.pid" ]] || exit 0
    pid=$(< "${DIR}/roudi.pid")
    [[ "${pid}" =~ ^[0-9]+$ ]] || die 2 "${DIR}/roudi.pid does not hold a pid"
    # Only if that pid is still an iox-roudi (it may have exited and the pid been reused).
    if [[ "$(cat "/proc/${pid}/comm" 2> /dev/null || true)" == iox-roudi ]]; then
      kill -TERM "${pid}" 2> /dev/null || true
      for _ in $(seq 50); do kill -0 "${pid}" 2> /dev/null || break; sleep 0.1; done
      kill -0 "${pid}" 2> /dev/null && kill -KILL "${pid}" 2> /dev/null || true
    fi
    rm -f -- "${DIR}/roudi.pid"
    exit 0 ;;
  -h|--help) usage; exit 0 ;;
  *) usage >&2; die 1 "first argument must be start, stop or status (got '${ACTION}')" ;;
esac
