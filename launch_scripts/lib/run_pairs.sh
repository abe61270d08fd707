# shellcheck shell=bash
# The pairs list of run.sh and run_hosts.sh (several master/slave pairs in one run; README "Many
# pairs"); sourced after lib/run_common.sh. A pair's processes are named pairs/<pair>/<role>; its
# folder is OUT/pairs/<pair>/ (config.yaml, master/ slave/ shaper/, their logs, summary.json,
# result.txt, plots/). The caller sets REPO_ROOT, SCRIPT_DIR, PROG, OUT, CONFIG, SETS, DURATION.

# pairs_plan CHECK_BIN: PAIR_NAMES / PAIR_CONFIGS / PAIR_PREFIXES from CONFIG's pairs list (empty without one: a
# config with no top-level `pairs:` line is not read here at all). Exits 1, nothing started, when
# a pair is refused (lib/pairs.py names the pair and the key).
pairs_plan() {
  local check_bin=$1 plan s args=()
  PAIR_NAMES=()
  PAIR_CONFIGS=()
  PAIR_PREFIXES=()
  grep -q '^pairs[[:space:]]*:' "${CONFIG}" || return 0
  [[ -x "${check_bin}" ]] || die "missing ${check_bin}: it checks every pair's config before the start (build first)"
  args=(plan "${CONFIG}" --out "${OUT}" --check-bin "${check_bin}")
  for s in "${SETS[@]}"; do args+=(--set "$s"); done
  [[ -z "${DURATION}" ]] || args+=(--duration "${DURATION}")
  plan=$(TELEOP_PROG=${PROG} /usr/bin/python3 "${SCRIPT_DIR}/lib/pairs.py" "${args[@]}") || exit 1
  eval "${plan}"
  echo "${PROG}: ${#PAIR_NAMES[@]} pairs (${PAIR_NAMES[*]}), every config checked: ${OUT}/pairs/<pair>/config.yaml"
}

# pair_status PAIR ROLE: the node's status.txt as the progress line reads it (run_hosts.sh redefines it).
pair_status() { printf '%s' "${OUT}/pairs/$1/$2/status.txt"; }

# pairs_progress_line: elapsed/total, pairs whose nodes still run, e_ps per pair, overruns summed.
pairs_progress_line() {
  local p line="" over_m=0 over_s=0 v running=0 j
  for p in "${PAIR_NAMES[@]}"; do
    line+=" | ${p} $(status_value "$(pair_status "${p}" slave)" e_ps)"
    v=$(status_value "$(pair_status "${p}" master)" overruns); [[ "$v" =~ ^[0-9]+$ ]] && over_m=$((over_m + v))
    v=$(status_value "$(pair_status "${p}" slave)" overruns); [[ "$v" =~ ^[0-9]+$ ]] && over_s=$((over_s + v))
  done
  for j in "${!NAMES[@]}"; do [[ "${NAMES[$j]}" != */master ]] || ! alive "${PIDS[$j]}" || running=$((running + 1)); done
  printf '  t %s/%s s | %d/%d pairs running | e_ps%s | overruns m %d s %d' \
    "$(elapsed_s)" "${TOTAL:-?}" "${running}" "${#PAIR_NAMES[@]}" "${line}" "${over_m}" "${over_s}"
}

# merge_pairs MERGE_BIN WALL [EXTRA MERGE OPTIONS...]: every pair's OUT/pairs/<pair>/summary.json
# (merge_summaries' table in its result.txt). MERGE_OK=1 when every pair merged with counts ok.
merge_pairs() {
  local merge_bin=$1 wall=$2 p all=1
  shift 2
  for p in "${PAIR_NAMES[@]}"; do
    MERGE_DIR="${OUT}/pairs/${p}" MERGE_PREFIX="pairs/${p}/" merge_run "${merge_bin}" "${wall}" "$@" \
      > "${OUT}/pairs/${p}/result.txt"
    [[ ${MERGE_OK} -eq 1 ]] || all=0
  done
  MERGE_OK=${all}
}

# finish_pairs DO_PLOT WALL INTERRUPTED: figures per pair (OUT/pairs/<pair>/plots), the one table
# (tools/pairs_table: a row per pair, OUT/summary.json), the closing line and the exit status as
# plot_and_finish: 130 after an interrupt, 1 if a process failed, the watchdog stopped them or a pair
# did not merge, else 0.
finish_pairs() {
  local do_plot=$1 wall=$2 interrupted=$3 p d plotted=0 trc=0
  if [[ ${do_plot} -eq 1 ]]; then
    for p in "${PAIR_NAMES[@]}"; do
      d="${OUT}/pairs/${p}"
      [[ -f "${d}/master/telemetry.csv" && -f "${d}/slave/telemetry.csv" ]] || continue
      if "${REPO_ROOT}/tools/plot_run" "${d}" > "${d}/plot.log" 2>&1; then plotted=$((plotted + 1))
      else echo "${PROG}: pair ${p}: plotting failed (see ${d}/plot.log)" >&2; fi
    done
    echo "${PROG}: figures of ${plotted} pair(s) in ${OUT}/pairs/<pair>/plots/"
  fi
  "${REPO_ROOT}/tools/pairs_table" "${OUT}" --launch-wall-s "${wall}" || trc=$?
  [[ ${trc} -le 3 ]] || echo "${PROG}: tools/pairs_table failed (status ${trc})" >&2
  echo "${PROG}: summary ${OUT}/summary.json; per pair ${OUT}/pairs/<pair>/ (summary.json, result.txt, logs); wall ${wall} s"
  if [[ ${interrupted} -eq 1 ]]; then exit 130; fi
  watchdog_failed
  if [[ ${FAILED} -ne 0 || ${MERGE_OK} -ne 1 || ${trc} -ne 0 ]]; then exit 1; fi
  exit 0
}

# pairs_security: with --secure, DIR/pairs/<pair>/security for every pair: one identity CA and one
# permissions CA for the run (made in the first pair's folder, their keys and certificates copied
# into the others), each pair its own identities (subject OU=<pair>: make_security.sh --unit) and
# permissions naming only its topic prefix. So the pairs authenticate each other (no failing
# handshakes between them) but cannot use each other's topics, nor one pair's key another's
# permissions. Exits 1 naming the pair when make_security.sh fails.
pairs_security() {
  local i d first="${OUT}/pairs/${PAIR_NAMES[0]}/security"
  for i in "${!PAIR_NAMES[@]}"; do
    d="${OUT}/pairs/${PAIR_NAMES[$i]}/security"
    if [[ ${i} -gt 0 ]]; then
      mkdir -p -m 700 -- "${d}/ca"
      cp -p -- "${first}/ca/identity_ca_key.pem" "${first}/ca/permissions_ca_key.pem" "${d}/ca/"
      cp -p -- "${first}/identity_ca.pem" "${first}/permissions_ca.pem" "${d}/"
    fi
    "${SCRIPT_DIR}/make_security.sh" --out "${d}" --prefix "${PAIR_PREFIXES[$i]}" --unit "${PAIR_NAMES[$i]}" \
      > "${d}.log" || die "pair ${PAIR_NAMES[$i]}: make_security.sh failed (see ${d}.log)"
  done
}
