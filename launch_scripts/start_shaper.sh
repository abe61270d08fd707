#!/usr/bin/env bash
# The shaper process of a multi-host run: renders a unicast Cyclone DDS config for this host and
# execs the binary (launch_scripts/start_process.sh shaper --help; example: launch_scripts/README.md).
# Usage: start_shaper.sh [CONFIG] --start-at-ns N --peer ADDR [--peer ADDR ...] --iface NAME|ADDR [--out DIR]
#                        [--duration S] [--set key=value ...] [--build-dir DIR] [--dds-xml FILE] [--grace S] [--join]
#                        [--future-tolerance-ms MS] [--rt-priority P] [--release-spin-us US]
set -euo pipefail
exec "$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)/start_process.sh" shaper "$@"
