#!/usr/bin/env bash
# Timing of the distributed runtime on this host: channel_shaper + slave_node + master_node at
# 1 kHz for ~60 s (launch_scripts/run.sh, simulated arms), then each process's period and
# wake-up lateness statistics, overruns, stalls and CPU use, read from their summaries.
# Usage: bench/node_timing.sh [--duration S] [--arm simulated|external] [--rt-priority P] [--out DIR]
#                             [--build-dir DIR] [--no-build] [CONFIG]
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
DURATION=60
ARM=simulated
OUT=""
CONFIG="${REPO_ROOT}/config/case1_sine.yaml"
RUN_ARGS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --duration) DURATION=$2; shift 2 ;;
    --arm) ARM=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --build-dir) RUN_ARGS+=(--build-dir "$2"); shift 2 ;;
    --no-build) RUN_ARGS+=(--no-build); shift ;;
    --rt-priority) RUN_ARGS+=(--rt-priority "$2"); shift 2 ;;
    -h|--help) sed -n '2,6p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "node_timing.sh: unknown option '$1'" >&2; exit 2 ;;
    *) CONFIG=$1; shift ;;
  esac
done
[[ -n "${OUT}" ]] || OUT="${REPO_ROOT}/runs/node_timing-$(date +%Y%m%d-%H%M%S)"

rc=0
"${REPO_ROOT}/launch_scripts/run.sh" "${CONFIG}" --duration "${DURATION}" --out "${OUT}" --arm "${ARM}" --no-plot \
  --set run.rate_hz=1000 "${RUN_ARGS[@]}" > "${OUT}.run.log" 2>&1 || rc=$?
[[ -f "${OUT}/summary.json" ]] || { echo "node_timing.sh: run failed (status ${rc}), see ${OUT}.run.log" >&2; exit 1; }

/usr/bin/python3 - "${OUT}" "${rc}" <<'PY'
import json, os, sys
out, rc = sys.argv[1], int(sys.argv[2])
m = json.load(open(os.path.join(out, "summary.json")))
print(f"node timing: {m['t_end_s']:.0f} s at {m['rate_hz']:.0f} Hz ({out}; run.sh status {rc})")
print(f"{'process':<8} {'ticks':>6} {'period us: median':>18} {'p99':>6} {'p99.9':>7} {'max':>7}  "
      f"{'lateness us: median':>20} {'p99':>6} {'max':>7}  {'overruns':>8} {'late':>5} {'stalls>10ms':>11} "
      f"{'cpu %':>6} {'loop cpu %':>10} {'allocs':>6}")
for side in ("master", "slave"):
    t = m[side]["timing"]
    p, l = t["period_us"], t["lateness_us"]
    print(f"{side:<8} {t['ticks']:>6} {p['median']:>18.0f} {p['p99']:>6.0f} {p['p99_9']:>7.0f} {p['max']:>7.0f}  "
          f"{l['median']:>20.0f} {l['p99']:>6.0f} {l['max']:>7.0f}  {t['overruns']:>8} {t['late_wakeups']:>5} "
          f"{t['stalls_over_10ms']:>11} {t['cpu_percent']:>6.1f} {t['loop_thread_cpu_percent']:>10.1f} "
          f"{t['loop_heap_allocations'] + t.get('loop_malloc_calls', 0):>6}")
sh = m["shaper"]
proc = sh.get("process") or {}
wall = proc.get("wall_s") or 0
cpu = 100.0 * (proc.get("cpu_user_s", 0) + proc.get("cpu_system_s", 0)) / wall if wall else float("nan")
for d in ("fwd", "bwd"):
    r = sh[d]["release_error_us"]
    print(f"shaper {d}: release error median {r['median']:.0f} us, p99 {r['p99']:.0f} us, max {r['max']:.0f} us; "
          f"{sh[d]['released']} released")
print(f"shaper: cpu {cpu:.1f} % over {wall:.1f} s (incl. the start wait and grace), peak RSS {proc.get('vm_hwm_kb')} kB")
print(f"start skew {m['start_skew_us']:.0f} us; counts {'ok' if m['counts_check']['ok'] else 'MISMATCH'}; "
      f"e_ps rms {m['e_ps_rms']}")
PY
exit "${rc}"
