#!/usr/bin/env bash
# The wall and CPU time of a whole teleop_sim process (startup, config, the loop, telemetry,
# summary): medians of N runs, the fixed cost (a 10 ms run) and the rest per step, optionally
# against a baseline binary in the same invocation (runs interleaved), and with --baseline a
# check that both write the same telemetry.csv, config.yaml and summary.json (wall_s, realtime_factor out);
# when they differ, tools/compare_runs.py says by how much, and only --check-only stops (exit 3).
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
# run BIN OUT [DURATION [--set k=v ...]]: DURATION defaults to --duration's.
run() {
  local rc=0 bin=$1 out=$2 duration=${3:-${DURATION}}
  shift 2
  [[ $# -gt 0 ]] && shift
  rm -rf "${out}"
  { TIMEFORMAT='%3R %3U %3S'; time "${bin}" --config "${CONFIG}" --duration "${duration}" "${SETS[@]}" "$@" --quiet \
      --out "${out}" >/dev/null 2>"${out}.err"; } 2>"${out}.time" || rc=$?
  if [[ ${rc} -ne 0 && ${rc} -ne 3 ]]; then
    echo "sim_wall.sh: ${bin} failed (exit ${rc}): $(head -c 300 "${out}.err")" >&2
    exit 2
  fi
  tail -n 1 "${out}.time" | awk '{printf "%d %d\n", $1 * 1e6, ($2 + $3) * 1e6}'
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
    # How far apart (rounding level or not) and whether the events match: tools/compare_runs.py.
    /usr/bin/python3 "${REPO_ROOT}/tools/compare_runs.py" "${WORK}/sim" "${WORK}/base" >"${WORK}/compare.txt" || true
    if [[ $(wc -l <"${WORK}/compare.txt") -le 14 ]]; then
      cat "${WORK}/compare.txt"
    else
      head -n 12 "${WORK}/compare.txt"; echo "  ..."; tail -n 2 "${WORK}/compare.txt"
    fi
    [[ ${CHECK_ONLY} -eq 1 ]] && exit 3
    echo "(timing goes on; --check-only exits 3 here)"
  fi
fi
[[ ${CHECK_ONLY} -eq 1 ]] && exit 0

median_of() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
median() { sort -n | awk '{v[NR] = $1} END {m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "median %.1f ms, min %.1f, max %.1f", m / 1000, v[1] / 1000, v[NR] / 1000}'; }
# report NAME TAG: wall and CPU medians of the runs, the fixed cost (a 10 ms run: startup, config,
# setup, files, exit) and the rest per control step.
report() {
  local f="${WORK}/$2.us" fixed="${WORK}/$2.fixed.us" steps
  steps=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["steps"])' "${WORK}/$2/summary.json")
  echo "$1: wall $(cut -d' ' -f1 <"${f}" | median); CPU $(cut -d' ' -f2 <"${f}" | median) ($(wc -l <"${f}") runs)"
  local w0 w1 c0 c1
  w1=$(cut -d' ' -f1 <"${f}" | median_of); c1=$(cut -d' ' -f2 <"${f}" | median_of)
  w0=$(cut -d' ' -f1 <"${fixed}" | median_of); c0=$(cut -d' ' -f2 <"${fixed}" | median_of)
  awk -v w0="${w0}" -v w1="${w1}" -v c0="${c0}" -v c1="${c1}" -v n="${steps}" 'BEGIN {
    printf "  fixed cost (a 10 ms run): wall %.1f ms, CPU %.1f ms; the rest per step (%d steps): wall %.3f us, CPU %.3f us\n",
           w0 / 1000, c0 / 1000, n, (w1 - w0) / n, (c1 - c0) / n }'
}
for tag in sim base; do : >"${WORK}/${tag}.us"; : >"${WORK}/${tag}.fixed.us"; done
for ((i = 0; i < RUNS; ++i)); do
  run "${SIM}" "${WORK}/sim" >>"${WORK}/sim.us"
  [[ -n "${BASE}" ]] && run "${BASE}" "${WORK}/base" >>"${WORK}/base.us"
done
for ((i = 0; i < RUNS; ++i)); do
  run "${SIM}" "${WORK}/sim_fixed" 0.01 --set run.window_s=0.01 >>"${WORK}/sim.fixed.us"
  [[ -n "${BASE}" ]] && run "${BASE}" "${WORK}/base_fixed" 0.01 --set run.window_s=0.01 >>"${WORK}/base.fixed.us"
done
echo "load: $(uptime | sed 's/.*load average/load average/') ($(nproc) CPUs)"
report "${SIM}" sim
if [[ -n "${BASE}" ]]; then report "${BASE}" base; fi
exit 0
