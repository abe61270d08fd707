#!/usr/bin/env bash
# with_outside_config.sh COMMAND...: runs COMMAND with every argument @OUTSIDE_CONFIG@ replaced by a
# fresh config file outside any repository (mktemp under $TMPDIR, else /tmp), removed afterwards;
# exits with COMMAND's status. A fixed path there would clash between users and outlive the test.
set -u
cfg=$(mktemp "${TMPDIR:-/tmp}/teleop_cli_outside_XXXXXX.yaml") || exit 2
trap 'rm -f "${cfg}"' EXIT
printf '{}\n' > "${cfg}"
args=()
for a in "$@"; do
  if [[ ${a} == @OUTSIDE_CONFIG@ ]]; then args+=("${cfg}"); else args+=("${a}"); fi
done
"${args[@]}"
