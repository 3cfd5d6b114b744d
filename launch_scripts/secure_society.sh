#!/usr/bin/env bash
# Makes the DDS-Security files of a society (docs/security.md), with openssl:
#   secure_society.sh --out DIR [--robot NAME]... [--days N] [--domains "0-232"]
# DIR/ca.pem            the society's certificate authority (identities and permissions)
# DIR/ca_key.pem        its private key (mode 600: keep it off the robots)
# DIR/governance.p7s    authenticated discovery, encrypted and signed tick topics, signed by the CA
# DIR/<identity>/       cert.pem, key.pem (mode 600), permissions.xml and its signed form
#                       permissions.p7s, for each identity:
#   bridge     writes frames, the manifest and episode results (physics_node, servo_bridge)
#   evolver    writes chromosomes and episode starts (evolver_node)
#   operator   writes emergency stops (emergency_stop)
#   ihu_<dev>  writes only its own output and readiness (ihu_node --device <dev>), one per device
#              of every robot given (default aibo_ers7)
# Every identity may read every topic of the society. Run a node with `--secure DIR` (or
# IHU_SECURE=DIR); it picks its identity from its role. Re-running with the same DIR keeps the CA
# and every identity that exists and adds what is missing.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
out="" robots=() days=3650 domains="0-232"
while [ $# -gt 0 ]; do
  case $1 in
    --out) ihu_value "$@"; out=$2; shift 2 ;;
    --robot) ihu_value "$@"; robots+=("$2"); shift 2 ;;
    --days) ihu_value "$@"; days=$2; shift 2 ;;
    --domains) ihu_value "$@"; domains=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "secure_society.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { echo "secure_society.sh: --out: needs a directory" >&2; exit 2; }
[[ $days =~ ^[1-9][0-9]{0,4}$ ]] || { echo "secure_society.sh: --days: must be a whole number of days in [1, 99999] (value '$days')" >&2; exit 2; }
[[ $domains =~ ^([0-9]{1,3})-([0-9]{1,3})$ ]] && [ "${BASH_REMATCH[1]}" -le "${BASH_REMATCH[2]}" ] &&
  [ "${BASH_REMATCH[2]}" -le 232 ] ||
  { echo "secure_society.sh: --domains: must be a range 'LO-HI' of DDS domain ids in [0, 232] (value '$domains')" >&2; exit 2; }
domain_lo=${BASH_REMATCH[1]} domain_hi=${BASH_REMATCH[2]}
command -v openssl >/dev/null || { echo "secure_society.sh: needs openssl (./launch_scripts/bootstrap.sh)" >&2; exit 2; }
[ ${#robots[@]} -gt 0 ] || robots=(aibo_ers7)
ihu_need_binaries
# every device of every robot, validated by the project's own loader before anything is written
devices=()
for r in "${robots[@]}"; do
  list=$("$IHU_BIN/physics_node" --list-devices --robot "$r") || exit 2
  while read -r d; do [ -n "$d" ] && devices+=("$d"); done <<<"$list"
done
mapfile -t devices < <(printf '%s\n' "${devices[@]}" | sort -u)

mkdir -p "$out"
umask 077
sign() {  # sign IN.xml OUT.p7s: an S/MIME signature by the CA, as DDS-Security reads it
  openssl smime -sign -in "$1" -text -out "$2" -signer "$out/ca.pem" -inkey "$out/ca_key.pem" 2>/dev/null
}
if [ ! -f "$out/ca.pem" ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca_key.pem"
  openssl req -x509 -new -key "$out/ca_key.pem" -sha256 -days "$days" -out "$out/ca.pem" \
    -subj "/O=IHU society/CN=IHU society CA" 2>/dev/null
fi
# valid from a day ago: a robot whose clock is a little behind the machine that made the files
now=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)
until=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

# Governance: nobody joins unauthenticated; discovery, liveliness and every topic's data and
# metadata are encrypted and signed (AES-GCM-GMAC); every reader and writer needs a grant.
cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$domain_lo</min><max>$domain_hi</max></id_range></domains>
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
sign "$out/governance.xml" "$out/governance.p7s"

# topic grants: TOPIC@PARTITION pairs (the partitions are dds/dds_fabric.cpp's partition_of)
grant() {  # one criteria element per pair: a criteria holds one topics and one partitions list
  local kind=$1 tp
  shift
  for tp in "$@"; do
    echo "        <$kind>"
    echo "          <topics><topic>${tp%@*}</topic></topics>"
    echo "          <partitions><partition>${tp#*@}</partition></partitions>"
    echo "        </$kind>"
  done
}
identity() {  # identity NAME PUBLISH-GRANTS...
  local name=$1
  shift
  local dir=$out/$name
  mkdir -p "$dir"
  if [ ! -f "$dir/cert.pem" ]; then
    openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
    openssl req -new -key "$dir/key.pem" -out "$dir/cert.csr" -subj "/O=IHU society/CN=$name" 2>/dev/null
    openssl x509 -req -in "$dir/cert.csr" -CA "$out/ca.pem" -CAkey "$out/ca_key.pem" -CAcreateserial \
      -sha256 -days "$days" -out "$dir/cert.pem" 2>/dev/null
    rm -f "$dir/cert.csr"
  fi
  local subject
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
    echo '  <permissions>'
    echo "    <grant name=\"$name\">"
    echo "      <subject_name>$subject</subject_name>"
    echo "      <validity><not_before>$now</not_before><not_after>$until</not_after></validity>"
    echo '      <allow_rule>'
    echo "        <domains><id_range><min>$domain_lo</min><max>$domain_hi</max></id_range></domains>"
    grant publish "$@"
    grant subscribe "ihu/*@ihu_*"
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } >"$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 644 "$dir/cert.pem" "$dir/permissions.xml" "$dir/permissions.p7s"
}
identity bridge "ihu/manifest@ihu_*_announce" "ihu/frame@ihu_*" "ihu/episode_result@ihu_*"
identity evolver "ihu/chromosome@ihu_*" "ihu/episode_start@ihu_*"
identity operator "ihu/emergency_stop@ihu_*_stop"
for d in "${devices[@]}"; do
  # an IHU's writers are in its own partition, ihu_<pool>_<robot>_s<K>_<device>
  identity "ihu_$d" "ihu/output@ihu_*_s*_$d" "ihu/ready@ihu_*_s*_$d"
done
chmod 644 "$out/ca.pem" "$out/governance.xml" "$out/governance.p7s"
echo "secure_society.sh: $out: CA, governance and $((3 + ${#devices[@]})) identities (bridge, evolver, operator, ${#devices[@]} IHUs), valid $days days, domains $domains"
