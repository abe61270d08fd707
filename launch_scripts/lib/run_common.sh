# shellcheck shell=bash
# Shell pieces shared by run.sh (one host) and run_hosts.sh (several hosts); sourced, not run.
# The caller sets PROG (its name for messages), REPO_ROOT, and for the run functions the arrays
# NAMES / PIDS (one entry per launched process), OUT, START (ns) and TOTAL (s, may be empty); with a
# pairs list, PAIR_NAMES (lib/run_pairs.sh: a process is then named pairs/<pair>/<role>).

# pairs_mode: true when the run has a pairs list (PAIR_NAMES set by lib/run_pairs.sh's pairs_plan).
pairs_mode() { [[ -n "${PAIR_NAMES[*]+x}" && ${#PAIR_NAMES[@]} -gt 0 ]]; }

die() { echo "${PROG}: $*" >&2; exit 1; }
# need_value OPT [VALUE...] ("$@" of the option loop): refuses a missing or empty value, and an
# option name in its place (`--out --no-plot` would make a folder named --no-plot).
need_value() {
  [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value"
  [[ "$2" != --* ]] || die "option $1 needs a value, got the option '$2' (a value may not start with --)"
}
# once OPT: refuses a value-taking option given a second time (the last would silently win);
# --set, --peer are repeatable and do not call it.
declare -A SEEN_OPTIONS=()
once() {
  [[ -z "${SEEN_OPTIONS[$1]+x}" ]] || die "$1 given twice (give it once)"
  SEEN_OPTIONS[$1]=1
}
value_once() { need_value "$@"; once "$1"; }  # the value of an option that may be given once

# fresh_out DIR OPTION: refuses a DIR that exists and is not empty: what a previous run left there
# (its config.yaml, summaries) would be read as this run's. Called before anything starts.
fresh_out() {
  local d=$1 opt=${2:---out}
  [[ -e "${d}" || -L "${d}" ]] || return 0
  [[ -d "${d}" ]] || die "${opt} '${d}' exists and is not a folder: choose another folder"
  [[ -z "$(ls -A -- "${d}" 2> /dev/null)" ]] ||
    die "${opt} '${d}' exists and is not empty (a previous run's files would be taken for this run's): choose another folder or remove it"
}

# resolve_config [CONFIG]: sets CONFIG (absolute; default config/case1_sine.yaml, else as given
# relative to the current directory, else relative to the repository) and NAME (its base name).
resolve_config() {
  CONFIG=${1:-${REPO_ROOT}/config/case1_sine.yaml}
  if [[ ! -f "${CONFIG}" && -f "${REPO_ROOT}/${CONFIG}" ]]; then CONFIG="${REPO_ROOT}/${CONFIG}"; fi
  [[ -f "${CONFIG}" ]] || die "config '${CONFIG}' not found"
  CONFIG=$(cd -- "$(dirname -- "${CONFIG}")" && pwd -P)/$(basename -- "${CONFIG}")
  NAME=$(basename -- "${CONFIG}")
  NAME=${NAME%.yaml}
  NAME=${NAME%.yml}
}

check_duration() {  # empty: not given; else digits with an optional fraction, not zero (0, 0.0, 00)
  if [[ -n "$1" ]] && { ! [[ "$1" =~ ^[0-9]+([.][0-9]+)?$ ]] || [[ "$1" =~ ^0+([.]0+)?$ ]]; }; then
    die "--duration must be a positive number of seconds, got '$1'"
  fi
}
check_rt_priority() {  # check_rt_priority VALUE [OPTION]: OPTION (default --rt-priority) names it in the error
  # Decimal without a leading zero: bash reads 08 as octal (an error, not this message) in -le and -eq.
  [[ "$1" =~ ^(0|[1-9][0-9]?)$ && $1 -le 98 ]] || die "${2:---rt-priority} must be 0..98, got '$1'"
}

# cpu_pins SPEC: MASTER_PIN, SLAVE_PIN, SHAPER_PIN, the `taskset -c LIST` prefix of each process
# (empty: unpinned) from SPEC = MASTER/SLAVE/SHAPER, each a CPU list (0, 0-1, 0,2) or '-'; empty
# SPEC: none pinned. A CPU this host does not have is refused. Pinning a node's threads (loop,
# publisher, Cyclone's) to one CPU saves it the cross-CPU wake-ups of every tick (docs/benchmarks.md, the three processes at 1-10 kHz).
cpu_pins() {
  MASTER_PIN=(); SLAVE_PIN=(); SHAPER_PIN=()
  [[ -n "$1" ]] || return 0
  local parts=() i n c ncpu
  IFS=/ read -r -a parts <<< "$1"
  [[ ${#parts[@]} -eq 3 ]] || die "--cpus must be MASTER/SLAVE/SHAPER (e.g. 0/1/-), got '$1'"
  ncpu=$(nproc)
  for i in 0 1 2; do
    [[ "${parts[$i]}" != - ]] || continue
    [[ "${parts[$i]}" =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] ||
      die "--cpus: '${parts[$i]}' is not a CPU list (0, 0-1, 0,2) nor '-'"
    for n in $(tr ',-' '  ' <<< "${parts[$i]}"); do
      (( 10#$n < ncpu )) || die "--cpus: CPU ${n} does not exist (this host has ${ncpu}: 0-$((ncpu - 1)))"
    done
    c=(taskset -c "${parts[$i]}")
    case $i in 0) MASTER_PIN=("${c[@]}") ;; 1) SLAVE_PIN=("${c[@]}") ;; 2) SHAPER_PIN=("${c[@]}") ;; esac
  done
}

# rt_cyclone_fragment P: the CYCLONEDDS_URI fragment that runs Cyclone's receive thread with
# SCHED_FIFO P-1. It runs the listeners that hand samples to the loops; one thread for all sockets
# so the priority applies (notes on Cyclone 0.10: recvUC cannot be named).
rt_cyclone_fragment() {
  local recv_prio=$(( $1 > 1 ? $1 - 1 : 1 ))
  printf '%s' "<Threads><Thread Name=\"recv\"><Scheduling><Class>realtime</Class><Priority>${recv_prio}</Priority></Scheduling></Thread></Threads><Internal><MultipleReceiveThreads>false</MultipleReceiveThreads></Internal>"
}

# status_value FILE KEY: key=value from a node's status.txt (written about once a second).
status_value() {
  local file=$1 key=$2
  [[ -f "${file}" ]] || { echo "-"; return; }
  local line
  line=$(< "${file}") || { echo "-"; return; }
  local v
  v=$(sed -n "s/.*\(^\| \)${key}=\([^ ]*\).*/\2/p" <<< "${line}")
  echo "${v:--}"
}
alive() { kill -0 "$1" 2> /dev/null; }

# run_total: TOTAL from the master's resolved config (OUT/master/config.yaml; with pairs, the first
# pair's) when not given.
run_total() {
  local f="${OUT}/master/config.yaml"
  ! pairs_mode || f="${OUT}/pairs/${PAIR_NAMES[0]}/master/config.yaml"
  if [[ -z "${TOTAL}" && -f "${f}" ]]; then
    TOTAL=$(awk '/^run:/{r=1; next} /^[^ ]/{r=0} r && $1=="duration_s:"{print $2; exit}' "${f}")
  fi
}

# progress_line MASTER_STATUS SLAVE_STATUS: elapsed/total, e_ps, theta_ext_hat, delays, overruns
# (with pairs: lib/run_pairs.sh's pairs_progress_line, one e_ps per pair).
progress_line() {
  if pairs_mode; then pairs_progress_line; return; fi
  local ms=$1 ss=$2 elapsed
  elapsed=$(elapsed_s)
  printf '  t %s/%s s | e_ps %s | theta_ext_hat %s | eff delay fwd %s bwd %s s | overruns m %s s %s' \
    "${elapsed}" "${TOTAL:-?}" "$(status_value "${ss}" e_ps)" "$(status_value "${ss}" theta_ext_hat)" \
    "$(status_value "${ss}" eff_fwd)" "$(status_value "${ms}" eff_bwd)" \
    "$(status_value "${ms}" overruns)" "$(status_value "${ss}" overruns)"
}
elapsed_s() { awk -v n="$(date +%s%N)" -v s="${START}" 'BEGIN{printf "%.1f", (n - s) / 1e9}'; }

# watch_run MASTER_STATUS SLAVE_STATUS: one progress line (a refreshed line on a terminal, else one
# line every 5 s) until both nodes ended. Calls stop_all (the caller's) 30 s after the planned end
# (the watchdog: sets WATCHDOG_STOPPED=1, and the launcher exits 1), and, with STOP_ON_FAILURE=1, as
# soon as any process exited with a non-zero status.
watch_run() {
  local ms=$1 ss=$2 tty=0 last_print=0 now_s limit_ns i rc
  declare -gA CODE
  WATCHDOG_STOPPED=0
  [[ -t 1 ]] && tty=1
  node_alive() {
    local j
    for j in "${!NAMES[@]}"; do
      case "${NAMES[$j]}" in master|slave|*/master|*/slave) alive "${PIDS[$j]}" && return 0 ;; esac
    done
    return 1
  }
  while node_alive; do
    run_total
    if [[ ${tty} -eq 1 ]]; then
      printf '\r%s\033[K' "$(progress_line "${ms}" "${ss}")"
    else
      now_s=$(date +%s)
      if (( now_s - last_print >= 5 )); then
        progress_line "${ms}" "${ss}"; echo
        last_print=${now_s}
      fi
    fi
    if [[ ${STOP_ON_FAILURE:-0} -eq 1 && -z "${STOPPING:-}" ]]; then
      for i in "${!PIDS[@]}"; do
        if [[ -n "${CODE[${NAMES[$i]}]:-}" ]] || alive "${PIDS[$i]}"; then continue; fi
        rc=0
        wait "${PIDS[$i]}" 2> /dev/null || rc=$?
        CODE[${NAMES[$i]}]=${rc}  # reaped here: wait_all takes it from CODE
        [[ ${rc} -ne 0 ]] || continue
        echo "" >&2
        echo "${PROG}: ${NAMES[$i]} exited with status ${rc}: stopping the others" >&2
        STOPPING=1
        stop_all
        break
      done
    fi
    # Watchdog: a process still running long after the planned end is stopped.
    if [[ -n "${TOTAL}" ]]; then
      limit_ns=$(awk -v s="${START}" -v d="${TOTAL}" 'BEGIN{printf "%.0f", s + (d + 30) * 1e9}')
      if (( $(date +%s%N) > limit_ns )); then
        echo "" >&2
        echo "${PROG}: processes still running 30 s after the planned end (${TOTAL} s): stopping them" >&2
        WATCHDOG_STOPPED=1  # plot_and_finish / finish_pairs: the run failed
        stop_all
        break
      fi
    fi
    sleep 0.5
  done
  if [[ ${tty} -eq 1 ]]; then printf '\r%s\033[K\n' "$(progress_line "${ms}" "${ss}")"; fi
  return 0
}

# wait_all: waits for every process not reaped by watch_run yet (the shaper releases for its grace
# period after the nodes end); sets CODE[name], and FAILED=1 (printing the end of the log) if any
# status is non-zero.
wait_all() {
  local i rc
  declare -gA CODE
  FAILED=0
  for i in "${!PIDS[@]}"; do
    rc=0
    if [[ -n "${CODE[${NAMES[$i]}]:-}" ]]; then
      rc=${CODE[${NAMES[$i]}]}
    else
      wait "${PIDS[$i]}" || rc=$?
    fi
    # A trap during `wait` returns >128 before the child ended: wait again for its real status.
    while [[ ${rc} -gt 128 ]] && alive "${PIDS[$i]}"; do
      rc=0
      wait "${PIDS[$i]}" || rc=$?
    done
    CODE[${NAMES[$i]}]=${rc}
    if [[ ${rc} -ne 0 ]]; then
      FAILED=1
      echo "${PROG}: ${NAMES[$i]} exited with status ${rc}; last lines of ${OUT}/${NAMES[$i]}.log:" >&2
      tail -n 5 "${OUT}/${NAMES[$i]}.log" | sed 's/^/    /' >&2
    fi
  done
}

# merge_run MERGE_BIN WALL [EXTRA MERGE OPTIONS...]: OUT/summary.json from the three summaries with
# the exit codes (CODE) and the launch wall time; prints the result table. Sets MERGE_OK=1 on success.
# merge_summaries gets this run's START (--start-at-ns: a summary of another run is refused) and,
# after an interrupt (INTERRUPTED=1), --interrupted (a node stopped by the signal before its planned
# steps is then not a failed count).
# MERGE_DIR=D MERGE_PREFIX=P (one pair): merges D/ instead, with the processes named P<name>.
merge_run() {
  local merge_bin=$1 wall=$2 n mrc=0 dir=${MERGE_DIR:-${OUT}} prefix=${MERGE_PREFIX:-}
  local who=${prefix:+${prefix%/}: }
  shift 2
  MERGE_OK=0
  if [[ ! -f "${dir}/master/summary.json" || ! -f "${dir}/slave/summary.json" || ! -f "${dir}/shaper/summary.json" ]]; then
    echo "${PROG}: ${who}not all summaries were written; nothing merged" >&2
    return 0
  fi
  local args=(--master "${dir}/master/summary.json" --slave "${dir}/slave/summary.json"
              --shaper "${dir}/shaper/summary.json" --out "${dir}/summary.json" --launch-wall-s "${wall}"
              --start-at-ns "${START}" "$@")
  [[ ${INTERRUPTED:-0} -eq 0 ]] || args+=(--interrupted)
  [[ -f "${dir}/shaper/delays.csv" ]] && args+=(--delays "${dir}/shaper/delays.csv")
  for n in "${NAMES[@]}"; do
    [[ "${n}" != "${prefix}"* || "${n#"${prefix}"}" == */* ]] || args+=(--exit-code "${n#"${prefix}"}=${CODE[$n]}")
  done
  "${merge_bin}" "${args[@]}" || mrc=$?
  case ${mrc} in
    0) MERGE_OK=1 ;;
    3) echo "${PROG}: ${who}the counts do not add up: messages, or a node's steps short of its plan (counts_check in ${dir}/summary.json)" >&2 ;;
    *) echo "${PROG}: ${who}merge_summaries failed (status ${mrc})" >&2 ;;
  esac
}

# watchdog_failed: exits 1, saying so, when the watchdog stopped the processes (the run did not end
# as planned, whatever the processes' own statuses).
watchdog_failed() {
  [[ ${WATCHDOG_STOPPED:-0} -eq 1 ]] || return 0
  echo "${PROG}: FAILED: the watchdog stopped processes still running 30 s after the planned end of ${TOTAL} s" >&2
  exit 1
}

# plot_and_finish DO_PLOT WALL INTERRUPTED: the figures (tools/plot_run), the closing line, and the
# exit status: 130 after an interrupt, 1 if a process failed, the watchdog stopped them or the merge
# did not succeed, else 0.
plot_and_finish() {
  local do_plot=$1 wall=$2 interrupted=$3
  if [[ ${do_plot} -eq 1 && -f "${OUT}/master/telemetry.csv" && -f "${OUT}/slave/telemetry.csv" ]]; then
    if "${REPO_ROOT}/tools/plot_run" "${OUT}" > "${OUT}/plot.log" 2>&1; then
      echo "${PROG}: figures in ${OUT}/plots/"
    else
      echo "${PROG}: plotting failed (see ${OUT}/plot.log)" >&2
    fi
  fi
  if [[ ${MERGE_OK} -eq 1 || -f "${OUT}/summary.json" ]]; then
    echo "${PROG}: summary ${OUT}/summary.json; logs ${OUT}/*.log; wall ${wall} s"
  else
    echo "${PROG}: no summary (nothing merged); logs ${OUT}/*.log; wall ${wall} s"
  fi
  if [[ ${interrupted} -eq 1 ]]; then exit 130; fi
  watchdog_failed
  if [[ ${FAILED} -ne 0 || ${MERGE_OK} -ne 1 ]]; then exit 1; fi
  exit 0
}
