#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang into their own build directory and runs
# each for a bounded time on its seed corpus. Exits 0 when no target found a crash, a leak,
# undefined behaviour or a timeout; the reproducer of a finding is left in WORK/<target>/.
# Usage: tests/fuzz/run_fuzz.sh [--seconds N] [--build-dir DIR] [--work DIR] [--jobs N] [TARGET...]
#   --seconds    run time per target (default 20)
#   --build-dir  clang build directory (default <repo>/build-fuzz)
#   --work       corpora and findings (default <build-dir>/work); the seed corpora are copied in
#   TARGET       fuzz_config, fuzz_csv, fuzz_sample_check (default: all three)
set -euo pipefail
SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/../.." && pwd -P)
SECONDS_PER=20
BUILD_DIR="${REPO_ROOT}/build-fuzz"
WORK=""
JOBS=2
TARGETS=()
die() { echo "run_fuzz.sh: $*" >&2; exit 1; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) [[ $# -ge 2 ]] || die "--seconds needs a value"; SECONDS_PER=$2; shift 2 ;;
    --build-dir) [[ $# -ge 2 ]] || die "--build-dir needs a value"; BUILD_DIR=$2; shift 2 ;;
    --work) [[ $# -ge 2 ]] || die "--work needs a value"; WORK=$2; shift 2 ;;
    --jobs) [[ $# -ge 2 ]] || die "--jobs needs a value"; JOBS=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    fuzz_config|fuzz_csv|fuzz_sample_check) TARGETS+=("$1"); shift ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "${SECONDS_PER}" =~ ^[1-9][0-9]*$ ]] || die "--seconds must be a positive integer, got '${SECONDS_PER}'"
[[ "${JOBS}" =~ ^[1-9][0-9]*$ ]] || die "--jobs must be a positive integer, got '${JOBS}'"
[[ ${#TARGETS[@]} -gt 0 ]] || TARGETS=(fuzz_config fuzz_csv fuzz_sample_check)
command -v clang++ > /dev/null || die "clang++ not found (launch_scripts/setup.sh installs clang and libclang-rt-14-dev)"
mkdir -p -- "${BUILD_DIR}"
BUILD_DIR=$(cd -- "${BUILD_DIR}" && pwd -P)  # absolute: the targets run inside their work folder
WORK=${WORK:-${BUILD_DIR}/work}
mkdir -p -- "${WORK}"
WORK=$(cd -- "${WORK}" && pwd -P)

GEN=()
command -v ninja > /dev/null && GEN=(-G Ninja)
LAUNCHER=()
command -v ccache > /dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if [[ ! -f "${BUILD_DIR}/CMakeCache.txt" ]]; then
  CXX=clang++ cmake -S "${SCRIPT_DIR}" -B "${BUILD_DIR}" "${GEN[@]}" "${LAUNCHER[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
fi
cmake --build "${BUILD_DIR}" -j "${JOBS}" --target "${TARGETS[@]}"

status=0
for t in "${TARGETS[@]}"; do
  seed_dir="${SCRIPT_DIR}/seeds/${t#fuzz_}"
  corpus="${WORK}/${t}/corpus"
  mkdir -p "${corpus}" "${WORK}/${t}/findings"
  [[ -d "${seed_dir}" ]] && cp -n "${seed_dir}"/* "${corpus}/" 2> /dev/null || true
  [[ "${t}" == fuzz_config ]] && cp -n "${REPO_ROOT}"/config/*.yaml "${corpus}/" 2> /dev/null || true
  log="${WORK}/${t}/fuzz.log"
  echo "run_fuzz.sh: ${t} for ${SECONDS_PER} s (log ${log})"
  rc=0
  # Run inside the work directory: config paths the fuzzer invents resolve there.
  (cd "${WORK}/${t}" && "${BUILD_DIR}/${t}" -max_total_time="${SECONDS_PER}" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="${WORK}/${t}/findings/" "${corpus}") > "${log}" 2>&1 || rc=$?
  grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)|^#[0-9]+ +DONE' "${log}" | sed "s/^/  ${t}: /" || true
  if [[ ${rc} -ne 0 ]]; then
    echo "run_fuzz.sh: ${t} FOUND A PROBLEM (exit ${rc}); reproducer in ${WORK}/${t}/findings/, last lines:" >&2
    tail -n 30 "${log}" >&2
    status=1
  fi
done
exit ${status}
