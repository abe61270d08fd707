#!/usr/bin/env bash
# Installs the Debian packages the project needs; idempotent (does nothing when all are present).
# Usage: launch_scripts/setup.sh   (works from any directory; installs only when run as root)
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libcli11-dev nlohmann-json3-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools iceoryx openssl
  liburdfdom-dev liborocos-kdl-dev libkdl-parser-dev
  python3 python3-matplotlib python3-numpy python3-yaml
  clang libclang-rt-14-dev
  valgrind
)

# Prints the packages of PACKAGES that dpkg does not report as "install ok installed".
missing_packages() {
  local pkg status
  for pkg in "${PACKAGES[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "${pkg}" 2>/dev/null || true)
    if [[ "${status}" != "install ok installed" ]]; then
      printf '%s\n' "${pkg}"
    fi
  done
}

mapfile -t MISSING < <(missing_packages)

if [[ ${#MISSING[@]} -eq 0 ]]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [[ "$(id -u)" -ne 0 ]]; then
  echo "setup: ${#MISSING[@]} of ${#PACKAGES[@]} required packages are missing: ${MISSING[*]}" >&2
  echo "setup: not running as root; install them with:" >&2
  echo "  sudo apt-get install -y --no-install-recommends ${MISSING[*]}" >&2
  echo "setup: (run 'sudo apt-get update' first if apt cannot find them)" >&2
  exit 1
fi

LOG=$(mktemp /tmp/teleop-setup.XXXXXX.log)
echo "setup: installing ${#MISSING[@]} missing packages: ${MISSING[*]} (log: ${LOG})"

run_logged() {
  "$@" >>"${LOG}" 2>&1
}

apt_update() {
  run_logged apt-get update -qq
}

apt_install() {
  run_logged env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${MISSING[@]}"
}

fail() {
  echo "setup: $1; last lines of ${LOG}:" >&2
  tail -n 30 "${LOG}" >&2
  exit 1
}

# Refresh the package lists only when they are empty or when an install attempt fails.
if ! compgen -G '/var/lib/apt/lists/*_Packages*' >/dev/null; then
  apt_update || fail "apt-get update failed"
fi
if ! apt_install; then
  echo "setup: install failed, refreshing package lists and retrying" >&2
  apt_update || fail "apt-get update failed"
  apt_install || fail "apt-get install failed"
fi

mapfile -t STILL_MISSING < <(missing_packages)
if [[ ${#STILL_MISSING[@]} -ne 0 ]]; then
  fail "still missing after install: ${STILL_MISSING[*]}"
fi
rm -f "${LOG}"
echo "setup: installed ${MISSING[*]}; all ${#PACKAGES[@]} packages present"
