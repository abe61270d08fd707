#!/usr/bin/env bash
# Makes the files of the secure DDS profile (DDS Security: authentication, access control,
# encryption) with openssl: an identity CA, a permissions CA, one identity (key + certificate) and
# one signed permissions document per process, and the signed governance document.
# Usage: launch_scripts/make_security.sh --out DIR [--prefix teleop] [--domain N] [--unit NAME]
#   --out     folder to write (created; mode 700). Give it to the processes as security.dir.
#   --prefix  dds.topic_prefix of the runs the permissions are for (default teleop)
#   --domain  the only DDS domain the governance and permissions cover (default: all, 0..230;
#             DDS Security's domain ids stop at 230: Cyclone 0.10's parser refuses higher ones)
#   --unit    the identities' subjects get OU=NAME (O=teleop, OU=NAME, CN=master): with a pairs list
#             every pair's folder holds the same CAs (copied into it before) and its own unit, so the
#             pairs authenticate each other but a pair's key cannot be used with another's permissions
# Idempotent: existing CA and identity keys are kept; the XML documents are rewritten and signed
# again only when their content changes. The CA keys are in DIR/ca/: keep that folder off the hosts
# that run the processes (a host needs identity_ca.pem, permissions_ca.pem, governance.p7s and its
# own <identity>_{key,cert}.pem and <identity>_permissions.p7s).
# Identities: master, slave, shaper, arm_master, arm_slave (the fake_arm_driver of each side).
set -euo pipefail

OUT=""
PREFIX=teleop
DOMAIN=""
UNIT=""
die() { echo "make_security.sh: $*" >&2; exit 1; }
usage() { sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
need_value() {  # a value, not an option name in its place
  [[ $# -ge 2 && -n "$2" ]] || die "option $1 needs a value"
  [[ "$2" != --* ]] || die "option $1 needs a value, got the option '$2' (a value may not start with --)"
}
declare -A SEEN_OPTIONS=()
value_once() { need_value "$@"; [[ -z "${SEEN_OPTIONS[$1]+x}" ]] || die "$1 given twice (give it once)"; SEEN_OPTIONS[$1]=1; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) value_once "$@"; OUT=$2; shift 2 ;;
    --prefix) value_once "$@"; PREFIX=$2; shift 2 ;;
    --domain) value_once "$@"; DOMAIN=$2; shift 2 ;;
    --unit) value_once "$@"; UNIT=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
done
[[ -n "${OUT}" ]] || die "--out DIR is required"
# The same rule as dds.topic_prefix (config/README.md): letters, digits, '_', '/'.
[[ "${PREFIX}" =~ ^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$ ]] ||
  die "--prefix '${PREFIX}' is not a valid topic prefix (letters, digits, '_', '/'; not starting with a digit)"
[[ -z "${UNIT}" || "${UNIT}" =~ ^[A-Za-z0-9][A-Za-z0-9._-]*$ ]] ||
  die "--unit '${UNIT}' must be a name of letters, digits, '.', '_', '-'"
if [[ -n "${DOMAIN}" ]]; then
  [[ "${DOMAIN}" =~ ^(0|[1-9][0-9]{0,2})$ && ${DOMAIN} -le 230 ]] ||
    die "--domain must be 0..230 (DDS Security's domain ids; Cyclone refuses higher ones), got '${DOMAIN}'"
  DOMAIN_XML="<id>${DOMAIN}</id>"
else
  DOMAIN_XML="<id_range><min>0</min><max>230</max></id_range>"
fi
command -v openssl > /dev/null || die "openssl not found (launch_scripts/setup.sh installs it)"

umask 077
mkdir -p -- "${OUT}/ca"
OUT=$(cd -- "${OUT}" && pwd -P)
cd -- "${OUT}"

ORG="/O=teleop"
SUBJECT_PREFIX="${ORG}${UNIT:+/OU=${UNIT}}"  # the identities'; the CAs' subjects are ORG's
IDENTITIES=(master slave shaper arm_master arm_slave)

# Each identity's topics: "pub:SUFFIX" or "sub:SUFFIX", SUFFIX after "<prefix>/". Default DENY.
# The data channel's topics of every controller.type (node_common/include/teleop/node/topics.hpp):
# forward master_state (arc, hashemzadeh, tdpa) or wave_fwd (wave); backward env_estimate (arc),
# slave_state (hashemzadeh, tdpa) or wave_bwd (wave).
FWD_TOPICS=(master_state wave_fwd)
BWD_TOPICS=(env_estimate slave_state wave_bwd)
channel_topics() {  # channel_topics RAW_ACCESS DELAYED_ACCESS TOPIC...
  local raw=$1 delayed=$2 t
  shift 2
  for t in "$@"; do
    [[ -z "${raw}" ]] || printf '%s:%s ' "${raw}" "${t}"
    [[ -z "${delayed}" ]] || printf '%s:%s_delayed ' "${delayed}" "${t}"
  done
}
topics_of() {
  case "$1" in
    master) echo "$(channel_topics pub '' "${FWD_TOPICS[@]}")$(channel_topics '' sub "${BWD_TOPICS[@]}")pub:master/arm_command sub:master/arm_state" ;;
    slave) echo "$(channel_topics pub '' "${BWD_TOPICS[@]}")$(channel_topics '' sub "${FWD_TOPICS[@]}")pub:slave/arm_command sub:slave/arm_state" ;;
    shaper) echo "$(channel_topics sub pub "${FWD_TOPICS[@]}" "${BWD_TOPICS[@]}")" | sed 's/ $//' ;;
    arm_master) echo "sub:master/arm_command pub:master/arm_state" ;;
    arm_slave) echo "sub:slave/arm_command pub:slave/arm_state" ;;
  esac
}

make_ca() {  # make_ca NAME CN: DIR/ca/NAME_key.pem and DIR/NAME.pem, kept when present
  [[ -s "ca/$1_key.pem" ]] || openssl genrsa -out "ca/$1_key.pem" 2048 2> /dev/null
  [[ -s "$1.pem" ]] || openssl req -x509 -new -key "ca/$1_key.pem" -out "$1.pem" -days 3650 -subj "${ORG}/CN=$2"
}
make_ca identity_ca "teleop Identity CA"
make_ca permissions_ca "teleop Permissions CA"

make_identity() {  # make_identity NAME: NAME_key.pem, NAME_cert.pem signed by the identity CA
  local n=$1
  [[ -s "${n}_key.pem" ]] || openssl genrsa -out "${n}_key.pem" 2048 2> /dev/null
  if [[ ! -s "${n}_cert.pem" ]] ||
     ! openssl verify -CAfile identity_ca.pem "${n}_cert.pem" > /dev/null 2>&1 ||
     [[ "$(openssl x509 -noout -pubkey -in "${n}_cert.pem")" != "$(openssl pkey -pubout -in "${n}_key.pem")" ]] ||
     [[ "$(openssl x509 -noout -subject -nameopt compat -in "${n}_cert.pem" | sed 's/^subject=//')" != "${SUBJECT_PREFIX}/CN=${n}" ]]; then
    openssl req -new -key "${n}_key.pem" -out "ca/${n}.csr" -subj "${SUBJECT_PREFIX}/CN=${n}"
    openssl x509 -req -CA identity_ca.pem -CAkey ca/identity_ca_key.pem -CAcreateserial -CAserial ca/identity_ca.srl \
      -days 3650 -in "ca/${n}.csr" -out "${n}_cert.pem" 2> /dev/null
  fi
}

# sign_if_changed NAME XML: NAME.xml and NAME.p7s (S/MIME signed by the permissions CA).
sign_if_changed() {
  local name=$1 xml=$2
  if [[ -s "${name}.p7s" && -f "${name}.xml" ]] && [[ "$(< "${name}.xml")" == "${xml}" ]] &&
     openssl smime -verify -in "${name}.p7s" -CAfile permissions_ca.pem -out /dev/null 2> /dev/null; then
    return
  fi
  printf '%s\n' "${xml}" > "${name}.xml"
  openssl smime -sign -in "${name}.xml" -text -out "${name}.p7s" -signer permissions_ca.pem \
    -inkey ca/permissions_ca_key.pem
}

# Governance: no unauthenticated participants, join access control, protected (encrypted) discovery
# and liveliness, every topic access-controlled with encrypted data and metadata.
GOVERNANCE=$(cat << EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>${DOMAIN_XML}</domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
)
sign_if_changed governance "${GOVERNANCE}"

# Permissions are valid as long as the identity CA certificate (deterministic, so idempotent).
iso_date() { date -u -d "$(openssl x509 -noout "-$1" -in identity_ca.pem | cut -d= -f2)" +%Y-%m-%dT%H:%M:%S; }
NOT_BEFORE=$(iso_date startdate)
NOT_AFTER=$(iso_date enddate)

permissions_xml() {  # permissions_xml NAME: one grant for NAME's certificate subject
  local n=$1 subject rules="" kind suffix t
  subject=$(openssl x509 -noout -subject -nameopt RFC2253 -in "${n}_cert.pem" | sed 's/^subject=//')
  for t in $(topics_of "${n}"); do
    kind=${t%%:*}
    suffix=${t#*:}
    [[ ${kind} == pub ]] && kind=publish || kind=subscribe
    rules+="        <${kind}><topics><topic>${PREFIX}/${suffix}</topic></topics></${kind}>"$'\n'
  done
  cat << EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${n}">
      <subject_name>${subject}</subject_name>
      <validity><not_before>${NOT_BEFORE}</not_before><not_after>${NOT_AFTER}</not_after></validity>
      <allow_rule>
        <domains>${DOMAIN_XML}</domains>
${rules%$'\n'}
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

for n in "${IDENTITIES[@]}"; do
  make_identity "${n}"
  sign_if_changed "${n}_permissions" "$(permissions_xml "${n}")"
done
rm -f ca/*.csr
echo "make_security.sh: ${OUT} (prefix '${PREFIX}', domain ${DOMAIN:-0..230}; identities ${IDENTITIES[*]}${UNIT:+ in unit ${UNIT}})"
