#!/usr/bin/env bash
# Installs missing dependencies (setup.sh), then configures (Ninja) and builds the whole project.
# Usage: launch_scripts/build.sh [--type Release|Debug] [--build-dir DIR] [--jobs N] [--target T]...
#   --build-dir defaults to <repo>/build; a relative DIR is taken relative to the current directory.
#   Reconfigures only when the build directory is not configured yet or the build type changed;
#   otherwise Ninja re-runs CMake by itself when a CMakeLists.txt or a globbed source list changes.
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)

BUILD_TYPE=Release
BUILD_DIR="${REPO_ROOT}/build"
JOBS=$(nproc)
TARGETS=()

usage() {
  sed -n '2,6p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

need_value() {
  if [[ $# -lt 2 || -z "$2" ]]; then
    echo "build.sh: option $1 needs a value" >&2
    exit 2
  fi
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --type) need_value "$@"; BUILD_TYPE=$2; shift 2 ;;
    --type=*) BUILD_TYPE=${1#*=}; shift ;;
    --build-dir) need_value "$@"; BUILD_DIR=$2; shift 2 ;;
    --build-dir=*) BUILD_DIR=${1#*=}; shift ;;
    --jobs|-j) need_value "$@"; JOBS=$2; shift 2 ;;
    --target) need_value "$@"; TARGETS+=("$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "build.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

case "${BUILD_TYPE}" in
  Release|Debug) ;;
  *) echo "build.sh: --type must be Release or Debug, got '${BUILD_TYPE}'" >&2; exit 2 ;;
esac
if ! [[ "${JOBS}" =~ ^[1-9][0-9]*$ ]]; then
  echo "build.sh: --jobs must be a positive integer, got '${JOBS}'" >&2
  exit 2
fi

"${SCRIPT_DIR}/setup.sh"

mkdir -p -- "${BUILD_DIR}"
BUILD_DIR=$(cd -- "${BUILD_DIR}" && pwd -P)
CACHE="${BUILD_DIR}/CMakeCache.txt"

# Reads VAR's value from the CMake cache (empty when absent).
cache_value() {
  sed -n "s/^$1:[A-Z]*=//p" "${CACHE}" 2>/dev/null | head -n 1
}

configure=0
if [[ ! -f "${CACHE}" ]]; then
  configure=1
else
  generator=$(cache_value CMAKE_GENERATOR)
  if [[ "${generator}" != "Ninja" ]]; then
    echo "build.sh: ${BUILD_DIR} was configured with generator '${generator}', not Ninja;" \
         "remove it or choose another --build-dir" >&2
    exit 1
  fi
  source_dir=$(cache_value CMAKE_HOME_DIRECTORY)
  if [[ "${source_dir}" != "${REPO_ROOT}" ]]; then
    echo "build.sh: ${BUILD_DIR} belongs to source tree '${source_dir}', not ${REPO_ROOT};" \
         "remove it or choose another --build-dir" >&2
    exit 1
  fi
  # A failed earlier configure leaves a cache but no build.ninja.
  if [[ "$(cache_value CMAKE_BUILD_TYPE)" != "${BUILD_TYPE}" || ! -f "${BUILD_DIR}/build.ninja" ]]; then
    configure=1
  fi
fi

if [[ ${configure} -eq 1 ]]; then
  echo "build.sh: configuring ${BUILD_DIR} (${BUILD_TYPE})"
  cmake -S "${REPO_ROOT}" -B "${BUILD_DIR}" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE}"
fi

build_cmd=(cmake --build "${BUILD_DIR}" -j "${JOBS}")
if [[ ${#TARGETS[@]} -gt 0 ]]; then
  build_cmd+=(--target "${TARGETS[@]}")
fi
"${build_cmd[@]}"
echo "build.sh: build finished in ${BUILD_DIR} (${BUILD_TYPE})"
