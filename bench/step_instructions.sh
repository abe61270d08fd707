#!/usr/bin/env bash
# Instructions per closed-loop step (callgrind, a fixed count: STEPS ClosedLoopSim::step calls after
# WARMUP), for this build and optionally a baseline build; instruction counts do not drift with the
# VM's speed, so they decide where wall-time medians cannot. --top K prints the K heaviest functions
# (self cost per step).
# Usage: bench/step_instructions.sh [--build-dir B] [--baseline-build-dir B0] [--config FILE]
#                                   [--warmup W] [--steps K] [--top K] [--set key=value]...
#   defaults: --build-dir build, --config config/case1_sine.yaml, --warmup 2000, --steps 5000
set -euo pipefail

REPO_ROOT=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")/.." && pwd -P)
BUILD="${REPO_ROOT}/build"
BASE=""
CONFIG="${REPO_ROOT}/config/case1_sine.yaml"
WARMUP=2000
STEPS=5000
TOP=0
SETS=()

usage() { sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
need_value() {
  if [[ $# -lt 2 || -z "$2" ]]; then
    echo "step_instructions.sh: option $1 needs a value" >&2
    exit 1
  fi
}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) need_value "$@"; BUILD=$2; shift 2 ;;
    --baseline-build-dir) need_value "$@"; BASE=$2; shift 2 ;;
    --config) need_value "$@"; CONFIG=$2; shift 2 ;;
    --warmup) need_value "$@"; WARMUP=$2; shift 2 ;;
    --steps) need_value "$@"; STEPS=$2; shift 2 ;;
    --top) need_value "$@"; TOP=$2; shift 2 ;;
    --set) need_value "$@"; SETS+=(--set "$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "step_instructions.sh: unknown argument '$1'" >&2; usage >&2; exit 1 ;;
  esac
done
for v in WARMUP STEPS TOP; do
  if ! [[ "${!v}" =~ ^[0-9]+$ ]]; then
    echo "step_instructions.sh: --${v,,}: must be a non-negative integer (got '${!v}')" >&2
    exit 1
  fi
done
if [[ "${STEPS}" -eq 0 ]]; then
  echo "step_instructions.sh: --steps: must be positive" >&2
  exit 1
fi
command -v valgrind >/dev/null || { echo "step_instructions.sh: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
[[ -r "${CONFIG}" ]] || { echo "step_instructions.sh: cannot read config ${CONFIG}" >&2; exit 1; }

WORK=$(mktemp -d /tmp/step_instructions.XXXXXX)
trap 'rm -rf "${WORK}"' EXIT

# count BUILD TAG: prints "instructions per step" for that build's bench/step_count.
count() {
  local bin="$1/bench/step_count" out="${WORK}/$2.cg"
  [[ -x "${bin}" ]] || { echo "step_instructions.sh: not built: ${bin} (build the target step_count)" >&2; exit 1; }
  valgrind --tool=callgrind --toggle-collect='*run_steps*' --callgrind-out-file="${out}" \
    "${bin}" "${CONFIG}" "${WARMUP}" "${STEPS}" "${SETS[@]}" >"${WORK}/$2.log" 2>&1 \
    || { echo "step_instructions.sh: ${bin} failed:" >&2; tail -n 5 "${WORK}/$2.log" >&2; exit 2; }
  local total
  total=$(callgrind_annotate "${out}" 2>/dev/null | awk '/PROGRAM TOTALS/ && !done {gsub(",", "", $1); print $1; done = 1}')
  awk -v t="${total}" -v n="${STEPS}" -v b="$1" 'BEGIN {printf "%s: %.0f instructions per step (%d steps after the warm-up)\n", b, t / n, n}'
  if [[ "${TOP}" -gt 0 ]]; then
    callgrind_annotate --inclusive=no "${out}" 2>/dev/null | awk -v n="${STEPS}" -v k="${TOP}" '
      seen && $1 ~ /^[0-9,]+$/ && shown < k { c = $1; gsub(",", "", c); line = $0;
        sub(/^ *[0-9,]+ *\( *[0-9.]+%\) */, "", line); sub(/^\?\?\?:/, "", line); sub(/\(.*/, "", line);
        printf "  %7.0f  %s\n", c / n, substr(line, 1, 110); ++shown }
      /file:function/ { seen = 1 }'
  fi
}
echo "config: $(basename "${CONFIG}") ${SETS[*]:-}; warm-up ${WARMUP} steps, counted ${STEPS}"
count "${BUILD}" sim
[[ -n "${BASE}" ]] && count "${BASE}" base
exit 0
