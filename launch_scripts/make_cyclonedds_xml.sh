#!/usr/bin/env bash
# Renders config/cyclonedds/unicast_template.xml for one host of a multi-host run.
# Usage: launch_scripts/make_cyclonedds_xml.sh --iface NAME_OR_ADDR --peer ADDR [--peer ADDR ...]
#                                               [--out FILE] [--no-self] [--template FILE] [--shm]
#   --iface   this host's interface name (eth0) or IPv4 address (10.0.0.1)
#   --peer    another host (IPv4 address or hostname, optional :port); repeat per host
# Exit status 1 on a bad command line (also an option given twice, except --peer).
#   --out     output file (default: stdout); use it with CYCLONEDDS_URI=file://FILE
#   --no-self do not add this host's own address as a peer. By default it is added, because with
#             multicast off, processes on the same host only find each other through it (checked
#             with Cyclone 0.10.2: with only remote peers two local processes never matched).
#   --shm     also enable Cyclone's shared-memory transport (iceoryx; needs iox-roudi on the host,
#             launch_scripts/roudi.sh); same-host only: for one host use --iface lo --peer 127.0.0.1 --no-self
set -euo pipefail

SCRIPT_DIR=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd -P)
TEMPLATE="${SCRIPT_DIR}/../config/cyclonedds/unicast_template.xml"
IFACE=""
OUT=""
SELF=1
SHM=0
PEERS=()

usage() { sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
# Exit 1 on a bad command line, as the other launch scripts (README "Exit codes").
die() { echo "make_cyclonedds_xml.sh: $*" >&2; exit 1; }
need_value() {
  [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value"
  [[ "$2" != --* ]] || die "option $1 needs a value, got the option '$2' (a value may not start with --)"
}
declare -A SEEN_OPTIONS=()
value_once() {  # an option that may be given once (--peer is repeatable)
  need_value "$@"
  [[ -z "${SEEN_OPTIONS[$1]+x}" ]] || die "$1 given twice (give it once)"
  SEEN_OPTIONS[$1]=1
}
# valid_ipv4 TEXT: four decimal octets 0..255 (no leading zeros: 010 would be read as octal by some resolvers).
valid_ipv4() {
  local IFS=. o octets
  [[ "$1" =~ ^[0-9]{1,3}(\.[0-9]{1,3}){3}$ ]] || return 1
  read -r -a octets <<< "$1"
  for o in "${octets[@]}"; do [[ "${o}" =~ ^(0|[1-9][0-9]*)$ ]] && (( o <= 255 )) || return 1; done
}
# valid_host TEXT: a host name (labels of 1-63 letters, digits and inner hyphens, 253 characters at
# most, not all digits and dots: that must be an IPv4 address).
valid_host() {
  local IFS=. label labels
  [[ ${#1} -le 253 && "$1" =~ ^[A-Za-z0-9.-]+$ && ! "$1" =~ ^[0-9.]+$ ]] || return 1
  [[ "$1" != .* && "$1" != *. && "$1" != *..* ]] || return 1
  read -r -a labels <<< "$1"
  for label in "${labels[@]}"; do
    [[ ${#label} -le 63 && "${label}" =~ ^[A-Za-z0-9]([A-Za-z0-9-]*[A-Za-z0-9])?$ ]] || return 1
  done
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --iface) value_once "$@"; IFACE=$2; shift 2 ;;
    --peer) need_value "$@"; PEERS+=("$2"); shift 2 ;;
    --out) value_once "$@"; OUT=$2; shift 2 ;;
    --template) value_once "$@"; TEMPLATE=$2; shift 2 ;;
    --no-self) SELF=0; shift ;;
    --shm) SHM=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done

[[ -n "${IFACE}" ]] || die "--iface is required"
[[ ${#PEERS[@]} -gt 0 ]] || die "at least one --peer is required (for one host use config/cyclonedds/loopback.xml)"
[[ -r "${TEMPLATE}" ]] || die "template '${TEMPLATE}' not readable"

if [[ "${IFACE}" =~ ^[0-9.]+$ ]]; then
  valid_ipv4 "${IFACE}" || die "--iface '${IFACE}' is not a valid IPv4 address (four numbers 0..255)"
  IFACE_ATTR="address=\"${IFACE}\""
  SELF_ADDR=${IFACE}
else
  [[ "${IFACE}" =~ ^[A-Za-z0-9_.:@-]{1,15}$ ]] || die "--iface '${IFACE}' is neither an IPv4 address nor an interface name"
  IFACE_ATTR="name=\"${IFACE}\""
  SELF_ADDR=""
  if [[ ${SELF} -eq 1 ]]; then
    command -v ip > /dev/null || die "'ip' not found: give --iface as an address, or use --no-self"
    SELF_ADDR=$(ip -4 -o addr show dev "${IFACE}" 2> /dev/null | awk '{split($4, a, "/"); print a[1]; exit}' || true)
    [[ -n "${SELF_ADDR}" ]] || die "interface '${IFACE}' has no IPv4 address (give --iface as an address, or --no-self)"
  fi
fi

PEER_XML=""
add_peer() {
  PEER_XML+="        <Peer Address=\"$1\"/>"$'\n'
}
for p in "${PEERS[@]}"; do
  host=${p%:*} port=""
  [[ "${p}" != *:* ]] || port=${p##*:}
  if [[ -n "${port}" || "${p}" == *: ]] && ! { [[ "${port}" =~ ^[1-9][0-9]{0,4}$ ]] && (( port <= 65535 )); }; then
    die "--peer '${p}': the port must be 1..65535"
  fi
  valid_ipv4 "${host}" || valid_host "${host}" ||
    die "--peer '${p}' is not a valid IPv4 address (four numbers 0..255) or host name (optionally :port)"
  add_peer "${p}"
done
if [[ ${SELF} -eq 1 ]]; then
  add_peer "${SELF_ADDR}"
fi
PEER_XML=${PEER_XML%$'\n'}

# Shared memory (Cyclone 0.10 SharedMemory element): only samples of fixed-size types whose writer
# and reader QoS allow it (KEEP_LAST, volatile or transient-local, automatic liveliness, no
# deadline) use it; the others stay on UDP (tools/transport_report tells which).
SHM_XML=""
[[ ${SHM} -eq 0 ]] || SHM_XML="    <SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel></SharedMemory>"
rendered=$(IFACE_ATTR="${IFACE_ATTR}" PEER_XML="${PEER_XML}" SHM_XML="${SHM_XML}" awk '
  { gsub(/@IFACE@/, ENVIRON["IFACE_ATTR"]) }
  /@PEERS@/ { print ENVIRON["PEER_XML"]; next }
  /<\/Domain>/ && ENVIRON["SHM_XML"] != "" { print ENVIRON["SHM_XML"] }
  { print }' "${TEMPLATE}")
if grep -q '@[A-Z]*@' <<< "${rendered}"; then die "template '${TEMPLATE}' has placeholders left after rendering"; fi

if [[ -n "${OUT}" ]]; then
  mkdir -p -- "$(dirname -- "${OUT}")"
  printf '%s\n' "${rendered}" > "${OUT}"
else
  printf '%s\n' "${rendered}"
fi
