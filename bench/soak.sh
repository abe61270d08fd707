#!/usr/bin/env bash
# Soak run (not in CI): the three processes (launch_scripts/run.sh) for a long time while this
# script samples each process's resident memory (VmRSS) and the nodes' overrun counters every
# --every seconds into OUT/soak.csv, then prints per process: RSS at the start, at the end, the
# peak and the growth per 10 minutes, plus overruns, late ticks and the run's result table. The run's
# own folder is OUT/run (run.sh wants a fresh one), its output OUT/run.log.
# Usage: bench/soak.sh [--duration S (default 600)] [--every S (default 5)] [--out DIR]
#                      [--arm simulated|external] [--build-dir DIR] [--no-build] [--set k=v ...] [CONFIG]
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
die() { echo "soak.sh: $*" >&2; exit 1; }
need_value() { [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value"; }

DURATION=600
EVERY=5
OUT=""
CONFIG="${REPO_ROOT}/config/case1_sine.yaml"
RUN_ARGS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) need_value "$@"; DURATION=$2; shift 2 ;;
    --every) need_value "$@"; EVERY=$2; shift 2 ;;
    --out) need_value "$@"; OUT=$2; shift 2 ;;
    --arm) need_value "$@"; RUN_ARGS+=(--arm "$2"); shift 2 ;;
    --build-dir) need_value "$@"; RUN_ARGS+=(--build-dir "$2"); shift 2 ;;
    --no-build) RUN_ARGS+=(--no-build); shift ;;
    --set) need_value "$@"; RUN_ARGS+=(--set "$2"); shift 2 ;;
    -h|--help) sed -n '2,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) CONFIG=$1; shift ;;
  esac
done
[[ "${DURATION}" =~ ^[0-9]+$ && ${DURATION} -ge 10 ]] || die "--duration must be a whole number of seconds >= 10, got '${DURATION}'"
[[ "${EVERY}" =~ ^[0-9]+$ && ${EVERY} -ge 1 ]] || die "--every must be a whole number of seconds >= 1, got '${EVERY}'"
[[ -n "${OUT}" ]] || OUT="${REPO_ROOT}/runs/soak-$(date +%Y%m%d-%H%M%S)"
mkdir -p -- "${OUT}"
OUT=$(cd -- "${OUT}" && pwd -P)

RUN="${OUT}/run"
"${REPO_ROOT}/launch_scripts/run.sh" "${CONFIG}" --duration "${DURATION}" --out "${RUN}" --no-plot \
  "${RUN_ARGS[@]}" > "${OUT}/run.log" 2>&1 &
RUN_PID=$!
trap 'kill -TERM ${RUN_PID} 2>/dev/null || true' INT TERM

# The PID of the process whose --out is RUN/<name> (run.sh starts each with that argument).
pid_of() { pgrep -f -- "--out ${RUN}/$1( |$)" | head -n 1 || true; }
rss_kb() { [[ -n "$1" && -r "/proc/$1/status" ]] && awk '/^VmRSS:/{print $2}' "/proc/$1/status" || echo ""; }
status_value() {  # status_value FILE KEY: KEY=value from a node's status.txt
  [[ -f "$1" ]] && sed -n "s/.*\(^\| \)$2=\([^ ]*\).*/\2/p" "$1" | head -n 1 || true
}

echo "t_s,master_rss_kb,slave_rss_kb,shaper_rss_kb,master_overruns,slave_overruns" > "${OUT}/soak.csv"
t0=$(date +%s)
echo "soak.sh: ${DURATION} s run in ${OUT}, sampling every ${EVERY} s (log: ${OUT}/run.log)"
while kill -0 "${RUN_PID}" 2>/dev/null; do
  now=$(( $(date +%s) - t0 ))
  m=$(pid_of master); s=$(pid_of slave); sh=$(pid_of shaper)
  if [[ -n "$m$s$sh" ]]; then
    echo "${now},$(rss_kb "$m"),$(rss_kb "$s"),$(rss_kb "$sh"),$(status_value "${RUN}/master/status.txt" overruns),$(status_value "${RUN}/slave/status.txt" overruns)" >> "${OUT}/soak.csv"
  fi
  sleep "${EVERY}"
done
rc=0
wait "${RUN_PID}" || rc=$?

/usr/bin/python3 - "${OUT}" "${rc}" <<'PY'
import csv, json, os, sys
out, rc = sys.argv[1], int(sys.argv[2])
rows = list(csv.DictReader(open(os.path.join(out, "soak.csv"))))
print(f"soak: run.sh exit status {rc}; {len(rows)} samples in {out}/soak.csv")
for p in ("master", "slave", "shaper"):
    pts = [(float(r["t_s"]), float(r[f"{p}_rss_kb"])) for r in rows if r[f"{p}_rss_kb"]]
    if len(pts) < 3:
        print(f"  {p:<7} too few samples")
        continue
    # Growth: least-squares slope over the second half (after start-up allocations settled).
    half = pts[len(pts) // 2:]
    n = len(half)
    mt = sum(t for t, _ in half) / n
    mv = sum(v for _, v in half) / n
    den = sum((t - mt) ** 2 for t, _ in half)
    slope = sum((t - mt) * (v - mv) for t, v in half) / den if den > 0 else 0.0
    print(f"  {p:<7} RSS start {pts[0][1] / 1024:7.1f} MiB  end {pts[-1][1] / 1024:7.1f} MiB  "
          f"peak {max(v for _, v in pts) / 1024:7.1f} MiB  growth (second half) {slope * 600 / 1024:+.2f} MiB per 10 min")
path = os.path.join(out, "run", "summary.json")
if os.path.isfile(path):
    s = json.load(open(path))
    for side in ("master", "slave"):
        t = (s.get(side) or {}).get("timing") or {}
        if t:
            print(f"  {side:<7} ticks {t.get('ticks')}  overruns {t.get('overruns')}  late wake-ups {t.get('late_wakeups')}  "
                  f"stalls > 10 ms {t.get('stalls_over_10ms')}  cpu {t.get('cpu_percent', float('nan')):.1f} %  "
                  f"loop allocations {t.get('loop_heap_allocations')}")
    print(f"  e_pm rms {s.get('e_pm_rms')}  e_ps rms {s.get('e_ps_rms')}  counts "
          f"{'ok' if (s.get('counts_check') or {}).get('ok') else 'MISMATCH'}")
PY
exit "${rc}"
