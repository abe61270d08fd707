#!/usr/bin/env bash
# fake_build.sh DIR: a build folder of stand-ins for run.sh's programs (no DDS, nothing real runs),
# for launcher tests: master_node, slave_node and channel_shaper wait until SIGTERM, then write an
# empty summary.json into their --out and exit 0 (as the real ones do); merge_summaries writes its
# --out and exits 0. So a run of them never ends by itself: run.sh's watchdog has to stop it.
set -euo pipefail
dir=$1
mkdir -p "${dir}/master_node" "${dir}/slave_node" "${dir}/channel_shaper" "${dir}/tools"
node='#!/usr/bin/env bash
out=""
while [[ $# -gt 0 ]]; do [[ "$1" != --out ]] || out=$2; shift; done
mkdir -p -- "${out}"
trap '"'"'echo "{}" > "${out}/summary.json"; exit 0'"'"' TERM INT
while :; do sleep 0.1; done'
for b in master_node/master_node slave_node/slave_node channel_shaper/channel_shaper; do
  printf '%s\n' "${node}" > "${dir}/${b}"
done
cat > "${dir}/tools/merge_summaries" <<'MERGE'
#!/usr/bin/env bash
out=""
while [[ $# -gt 0 ]]; do [[ "$1" != --out ]] || out=$2; shift; done
echo '{}' > "${out}"
MERGE
chmod +x "${dir}"/*/*
