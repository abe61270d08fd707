#!/usr/bin/env bash
# Runs the whole test suite from nothing: installs missing Debian packages (setup.sh, as root),
# builds everything into build/ (build.sh), then runs CTest (unit, simulator, tools, DDS, end to end).
# Usage: launch_scripts/test.sh [--build-dir DIR] [extra ctest arguments, e.g. -L unit or -R ClosedLoop]
set -euo pipefail
SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
BUILD_DIR="${REPO_ROOT}/build"
if [[ "${1:-}" == "--build-dir" ]]; then
  BUILD_DIR=$2
  shift 2
fi
"${SCRIPT_DIR}/build.sh" --build-dir "${BUILD_DIR}"
cd "${BUILD_DIR}"
# The tests keep their scratch files under TMPDIR, a directory of this run's own, and must leave
# it empty: a file left there (a test that does not clean up after itself on a shared lab host's
# /tmp) is named and fails the run.
SCRATCH=$(mktemp -d "${TMPDIR:-/tmp}/teleop-tests.XXXXXX")
trap 'rm -rf "${SCRATCH}"; exit 130' INT TERM  # an interrupted run takes its scratch files with it
# The DDS and end-to-end tests use fixed domain ids (200-233) over loopback, so two suites on one
# host would read each other's samples: a second suite waits for the first (a lock file shared by
# every user of the host; ctest and the tests do not hold it, flock -o).
LOCK=${TELEOP_TEST_LOCK:-/run/lock/teleop-test-suite.lock}
[[ -n ${TELEOP_TEST_LOCK:-} || -d /run/lock ]] || LOCK=/tmp/teleop-test-suite.lock
lock=(flock -o "${LOCK}")
flock -n -E 75 "${LOCK}" true 2>/dev/null || case $? in
  75) echo "test.sh: another test suite runs on this host (it holds ${LOCK}); waiting for it" >&2 ;;
  *) echo "test.sh: warning: cannot use the lock file ${LOCK}; running without it" >&2
     lock=() ;;
esac
# Two tests at a time; how the end-to-end experiments share the host (two side by side, those
# whose checks depend on the host's timing alone): tests/cmake/host_sharing.cmake.
rc=0
TMPDIR="${SCRATCH}" "${lock[@]}" ctest --output-on-failure --timeout 600 -j2 "$@" || rc=$?
left=$(find "${SCRATCH}" -mindepth 1 -maxdepth 1 | sort)
if [[ -n ${left} ]]; then
  printf 'test.sh: the tests left %d entries in their temporary directory %s (kept for a look):\n%s\n' \
    "$(wc -l <<< "${left}")" "${SCRATCH}" "$(head -20 <<< "${left}")" >&2
  [[ ${rc} -ne 0 ]] || rc=1
else
  rmdir "${SCRATCH}"
fi
exit "${rc}"
