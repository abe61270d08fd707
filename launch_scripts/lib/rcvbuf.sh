# shellcheck shell=bash
# The UDP receive buffer Cyclone asks for (config/cyclonedds/*.xml: Internal/SocketReceiveBufferSize
# max) against this host's kernel cap, net.core.rmem_max; sourced by run.sh and start_process.sh.
# The kernel silently caps SO_RCVBUF at rmem_max and Cyclone (min="default") goes on with what it got,
# logging that only in its own trace: this says it on stderr instead, with the fix.

# rcvbuf_request_bytes URI: the last SocketReceiveBufferSize max="..." of the CYCLONEDDS_URI-style
# list URI (file://F entries and inline XML, comma-separated) in bytes; empty when none sets it.
rcvbuf_request_bytes() {
  local part text val="" v parts=()
  IFS=, read -r -a parts <<< "$1"
  for part in "${parts[@]}"; do
    if [[ "${part}" == file://* ]]; then
      text=$(cat -- "${part#file://}" 2> /dev/null) || continue
    else
      text=${part}
    fi
    v=$(grep -o 'SocketReceiveBufferSize[^>]*max="[^"]*"' <<< "${text}" | tail -n 1 | sed 's/.*max="\([^"]*\)"/\1/')
    [[ -z "${v}" ]] || val=${v}
  done
  [[ -n "${val}" && "${val}" != default ]] || return 0
  awk -v s="${val}" 'BEGIN {
    if (!match(s, /^[0-9]+/)) exit 1
    n = substr(s, 1, RLENGTH) + 0; u = substr(s, RLENGTH + 1)
    f["B"] = 1; f["kB"] = 1024; f["KiB"] = 1024; f["MB"] = 1048576; f["MiB"] = 1048576; f["GB"] = 1073741824; f["GiB"] = 1073741824
    if (!(u in f)) exit 1
    printf "%d\n", n * f[u] }'
}

# rcvbuf_check PROG URI: a warning on stderr when net.core.rmem_max is below the size URI asks for.
rcvbuf_check() {
  local prog=$1 want have
  want=$(rcvbuf_request_bytes "$2") || { echo "${prog}: warning: cannot read SocketReceiveBufferSize max in the Cyclone config ($2)" >&2; return 0; }
  [[ -n "${want}" ]] || return 0
  have=$(cat /proc/sys/net/core/rmem_max 2> /dev/null) || return 0
  if (( have < want )); then
    echo "${prog}: warning: net.core.rmem_max is ${have} bytes, below the ${want}-byte UDP receive buffer the Cyclone" \
         "config asks for: the kernel caps every DDS socket at ${have} (x2), and at high rates a stall of the" \
         "receiving process drops datagrams (netstat -su: receive buffer errors). Raise it on this host:" \
         "sysctl -w net.core.rmem_max=${want}" >&2
  fi
}
