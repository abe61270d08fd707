#!/usr/bin/env bash
# The wall and CPU time of a whole teleop_sim process (startup, config, the loop, telemetry,
# summary), medians of N runs, optionally against a baseline binary in the same invocation (runs interleaved),
# and with --baseline a check that both write the same telemetry.csv, config.yaml and summary.json
# (wall_s and realtime_factor left out).
# Usage: bench/sim_wall.sh [--sim BIN] [--baseline BIN] [--runs N] [--duration S] [--config FILE]
#                          [--set key=value]... [--check-only]
#   defaults: --sim build/sim/teleop_sim, --runs 10, --duration 60, --config config/case1_sine.yaml
set -euo pipefail

REPO_ROOT=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd -P)
SIM="${REPO_ROOT}/build/sim/teleop_sim"
BASE=""
RUNS=10
DURATION=60
CONFIG="${REPO_ROOT}/config/case1_sine.yaml"
SETS=()
CHECK_ONLY=0

usage() { sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
need_value() {
  if [[ $# -lt 2 || -z "$2" ]]; then
    echo "sim_wall.sh: option $1 needs a value" >&2
    exit 1
  fi
}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --sim) need_value "$@"; SIM=$2; shift 2 ;;
    --baseline) need_value "$@"; BASE=$2; shift 2 ;;
    --runs) need_value "$@"; RUNS=$2; shift 2 ;;
    --duration) need_value "$@"; DURATION=$2; shift 2 ;;
    --config) need_value "$@"; CONFIG=$2; shift 2 ;;
    --set) need_value "$@"; SETS+=(--set "$2"); shift 2 ;;
    --check-only) CHECK_ONLY=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "sim_wall.sh: unknown argument '$1'" >&2; usage >&2; exit 1 ;;
  esac
done
if ! [[ "${RUNS}" =~ ^[1-9][0-9]*$ ]]; then
  echo "sim_wall.sh: --runs: must be a positive integer (got '${RUNS}')" >&2
  exit 1
fi
for bin in "${SIM}" ${BASE:+"${BASE}"}; do
  if [[ ! -x "${bin}" ]]; then
    echo "sim_wall.sh: not an executable: ${bin}" >&2
    exit 1
  fi
done
if [[ ! -r "${CONFIG}" ]]; then
  echo "sim_wall.sh: cannot read config ${CONFIG}" >&2
  exit 1
fi

WORK=$(mktemp -d /tmp/sim_wall.XXXXXX)
trap 'rm -rf "${WORK}"' EXIT

# run BIN OUT: one process; prints its wall and CPU (user + sys) time in microseconds (the
# simulator's own exit status 3, a fault, is accepted: the figure is the process's time).
run() {
  local rc=0
  rm -rf "$2"
  { TIMEFORMAT='%3R %3U %3S'; time "$1" --config "${CONFIG}" --duration "${DURATION}" "${SETS[@]}" --quiet \
      --out "$2" >/dev/null 2>"$2.err"; } 2>"$2.time" || rc=$?
  if [[ ${rc} -ne 0 && ${rc} -ne 3 ]]; then
    echo "sim_wall.sh: $1 failed (exit ${rc}): $(head -c 300 "$2.err")" >&2
    exit 2
  fi
  tail -n 1 "$2.time" | awk '{printf "%d %d\n", $1 * 1e6, ($2 + $3) * 1e6}'
}

# same DIR_A DIR_B: telemetry.csv byte for byte, summary.json without the timing fields.
same() {
  cmp -s "$1/telemetry.csv" "$2/telemetry.csv" || { echo "telemetry.csv differs"; return 1; }
  cmp -s "$1/config.yaml" "$2/config.yaml" || { echo "config.yaml differs"; return 1; }
  /usr/bin/python3 - "$1/summary.json" "$2/summary.json" <<'EOF' || return 1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for d in (a, b):
    for k in ("wall_s", "realtime_factor"):
        d.pop(k, None)
if a != b:
    keys = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    print("summary.json differs in: " + ", ".join(keys))
    sys.exit(1)
EOF
}

if [[ -n "${BASE}" ]]; then
  run "${SIM}" "${WORK}/sim" >/dev/null
  run "${BASE}" "${WORK}/base" >/dev/null
  if same "${WORK}/sim" "${WORK}/base"; then
    echo "outputs: identical to the baseline ($(basename "${CONFIG}") ${SETS[*]:-} ${DURATION} s)"
  else
    echo "outputs: DIFFERENT from the baseline ($(basename "${CONFIG}") ${SETS[*]:-} ${DURATION} s)"
    exit 3
  fi
fi
[[ ${CHECK_ONLY} -eq 1 ]] && exit 0

median() { sort -n | awk '{v[NR] = $1} END {m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "median %.1f ms, min %.1f, max %.1f", m / 1000, v[1] / 1000, v[NR] / 1000}'; }
report() {  # report NAME FILE: wall and CPU medians of the runs in FILE
  echo "$1: wall $(cut -d' ' -f1 <"$2" | median); CPU $(cut -d' ' -f2 <"$2" | median) ($(wc -l <"$2") runs)"
}
: >"${WORK}/sim.us"
: >"${WORK}/base.us"
for ((i = 0; i < RUNS; ++i)); do
  run "${SIM}" "${WORK}/sim" >>"${WORK}/sim.us"
  [[ -n "${BASE}" ]] && run "${BASE}" "${WORK}/base" >>"${WORK}/base.us"
done
echo "load: $(uptime | sed 's/.*load average/load average/') ($(nproc) CPUs)"
report "${SIM}" "${WORK}/sim.us"
[[ -n "${BASE}" ]] && report "${BASE}" "${WORK}/base.us"
exit 0
