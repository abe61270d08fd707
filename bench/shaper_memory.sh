#!/usr/bin/env bash
# Peak memory of channel_shaper holding long delays: a constant delay (default 200 s) in both
# directions, fed at 1 kHz in both directions by dds_feed for --seconds (default 210 s, so the
# delay lines fill to ~200 000 samples each and the first samples are released). Reports VmHWM
# (from the shaper's summary.json and sampled from /proc while it runs) and the in-flight counts.
# Usage: bench/shaper_memory.sh [--build-dir DIR] [--seconds S] [--delay D] [--rate HZ]
#                               [--domain N] [--out DIR] [--dds-config FILE]
#   --build-dir  build tree with channel_shaper/channel_shaper and bench/dds/dds_feed (default: <repo>/build)
#   --seconds    how long to feed (a shorter run, e.g. 30, fills the lines to rate*seconds samples)
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
REPO_ROOT=$(cd -- "${SCRIPT_DIR}/.." && pwd -P)
BUILD_DIR="${REPO_ROOT}/build"
SECONDS_FEED=210
DELAY=200
RATE=1000
DOMAIN=211
OUT=/tmp/shaper_memory
DDS_CONFIG="${REPO_ROOT}/config/cyclonedds/loopback.xml"

usage() { sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "shaper_memory.sh: $*" >&2; exit 2; }
need_value() { [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) need_value "$@"; BUILD_DIR=$2; shift 2 ;;
    --seconds) need_value "$@"; SECONDS_FEED=$2; shift 2 ;;
    --delay) need_value "$@"; DELAY=$2; shift 2 ;;
    --rate) need_value "$@"; RATE=$2; shift 2 ;;
    --domain) need_value "$@"; DOMAIN=$2; shift 2 ;;
    --out) need_value "$@"; OUT=$2; shift 2 ;;
    --dds-config) need_value "$@"; DDS_CONFIG=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done
num_re='^[0-9]+([.][0-9]+)?$'
for v in "${SECONDS_FEED}" "${DELAY}" "${RATE}"; do [[ "$v" =~ ${num_re} ]] || die "'$v' is not a non-negative number"; done
[[ "${DOMAIN}" =~ ^[0-9]+$ ]] || die "--domain must be an integer"

SHAPER="${BUILD_DIR}/channel_shaper/channel_shaper"
FEED="${BUILD_DIR}/bench/dds/dds_feed"
[[ -x "${SHAPER}" ]] || die "${SHAPER} not built"
[[ -x "${FEED}" ]] || die "${FEED} not built (bench/dds must be added to the build)"
[[ -r "${DDS_CONFIG}" ]] || die "--dds-config ${DDS_CONFIG} not readable"
DDS_CONFIG=$(cd -- "$(dirname -- "${DDS_CONFIG}")" && pwd -P)/$(basename -- "${DDS_CONFIG}")
export CYCLONEDDS_URI="file://${DDS_CONFIG}"
mkdir -p -- "${OUT}"

cat > "${OUT}/memory.yaml" << YAML
run:
  name: shaper_memory
  rate_hz: ${RATE}
channel:
  forward: {process: constant, value_s: ${DELAY}, loss: 0.0}
  backward: {process: constant, value_s: ${DELAY}, loss: 0.0}
dds:
  domain: ${DOMAIN}
  topic_prefix: shaper_memory
YAML

START_NS=$(date +%s%N)
RUN_S=$(awk -v s="${SECONDS_FEED}" 'BEGIN { print s + 5 }')  # feed start-up and match slack
"${SHAPER}" --config "${OUT}/memory.yaml" --out "${OUT}/shaper" --start-at-ns "${START_NS}" \
  --duration "${RUN_S}" --grace 0.5 2> "${OUT}/shaper.log" &
SHAPER_PID=$!
cleanup() { kill -TERM "${SHAPER_PID}" 2> /dev/null || true; }
trap cleanup EXIT

"${FEED}" --domain "${DOMAIN}" --prefix shaper_memory --rate "${RATE}" --seconds "${SECONDS_FEED}" \
  --start-at-ns "${START_NS}" 2> "${OUT}/feed.log" &
FEED_PID=$!
echo "shaper pid ${SHAPER_PID}, feeding both directions at ${RATE} Hz for ${SECONDS_FEED} s, delay ${DELAY} s"
while kill -0 "${FEED_PID}" 2> /dev/null; do
  sleep 10
  if [[ -r "/proc/${SHAPER_PID}/status" ]]; then
    rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/${SHAPER_PID}/status" 2> /dev/null) || break  # it just exited
    hwm=$(awk '/^VmHWM:/ { print $2 }' "/proc/${SHAPER_PID}/status" 2> /dev/null) || break
    echo "  t=$(( ($(date +%s%N) - START_NS) / 1000000000 )) s  VmRSS ${rss} kB  VmHWM ${hwm} kB"
  fi
done
feed_rc=0
wait "${FEED_PID}" || feed_rc=$?
shaper_rc=0
wait "${SHAPER_PID}" || shaper_rc=$?
trap - EXIT
[[ ${shaper_rc} -eq 0 ]] || { cat "${OUT}/shaper.log" >&2; die "channel_shaper failed (${shaper_rc})"; }
# A feed that could not write every sample (e.g. write timeouts at 10 kHz) still leaves a shaper
# summary worth reading: print it, then exit 2.
[[ ${feed_rc} -eq 0 ]] || { tail -3 "${OUT}/feed.log" >&2; echo "shaper_memory.sh: dds_feed failed (${feed_rc})" >&2; }

/usr/bin/python3 - "${OUT}/shaper/summary.json" << 'PY'
import json, sys
s = json.load(open(sys.argv[1]))
p = s["process"]
for d in ("fwd", "bwd"):
    x = s[d]
    print(f"{d}: received {x['received']}, released {x['released']}, in flight at end {x['in_flight_at_end']}, "
          f"overflow {x['overflow']}, capacity {x['capacity']}, release error median {x['release_error_us']['median']} us")
    if "memory" in x:
        mem = x["memory"]
        print(f"  {mem['bytes_per_held_sample']} B per held sample (line {mem['line_bytes_per_sample']} + pool "
              f"{mem['pool_bytes_per_slot']}), {mem['reserved_mb']:.0f} MB at full occupancy")
print(f"VmHWM {p['vm_hwm_kb']} kB ({p['vm_hwm_kb'] / 1024:.1f} MiB), CPU {p['cpu_user_s'] + p['cpu_system_s']:.1f} s "
      f"over {p['wall_s']:.1f} s wall; delays.csv records {s['csv']['records']} (dropped {s['csv']['dropped']})")
PY
exit $(( feed_rc == 0 ? 0 : 2 ))
