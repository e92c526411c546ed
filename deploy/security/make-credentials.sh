#!/usr/bin/env bash
# Makes everything DDS Security needs for a Pursuit lab, with openssl, into DIR:
#   ca.pem, ca.key             one certificate authority, for identities and for permissions
#   <identity>/cert.pem, key.pem   a certificate (CN=<identity>) and key per identity
#   governance.p7s             the domain's rules, signed: only authenticated participants join,
#                              discovery, liveliness and data are encrypted (AES-GCM), and every
#                              topic is access-controlled
#   permissions.p7s            the grants, signed: the Pursuit services and commands may publish and
#                              subscribe every topic; pursuit-observer may only read service status
# Then run every command and service with
#   PURSUIT_DDS_PROFILE=secure PURSUIT_SECURITY_DIR=DIR
# and each uses the identity named after its participant (pursuit-simulator, pursuit-coordinator,
# ...; override with PURSUIT_IDENTITY). Copy DIR to every host; ca.key need not leave this one.
#
# usage: deploy/security/make-credentials.sh DIR [--days N]
set -euo pipefail

if [ $# -lt 1 ] || [ "$1" = "--help" ] || [ "$1" = "-h" ]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
  [ $# -ge 1 ] && exit 0 || exit 2
fi
dir="$1"
days=3650
if [ "${2:-}" = "--days" ]; then days="${3:?--days needs a number}"; fi

readonly kServices=(pursuit-simulator pursuit-perception pursuit-learner pursuit-evaluator
  pursuit-coordinator pursuit-eval pursuit-probe pursuit-status)
readonly kObserver=pursuit-observer
readonly kSubjectBase="/C=XX/O=Pursuit Lab"

mkdir -p "$dir"
cd "$dir"
umask 077

if [ ! -f ca.pem ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out ca.key 2>/dev/null
  openssl req -x509 -new -key ca.key -sha256 -days "$days" -subj "$kSubjectBase/CN=Pursuit CA" \
    -out ca.pem 2>/dev/null
fi

for id in "${kServices[@]}" "$kObserver"; do
  mkdir -p "$id"
  [ -f "$id/cert.pem" ] && continue
  openssl ecparam -name prime256v1 -genkey -noout -out "$id/key.pem" 2>/dev/null
  openssl req -new -key "$id/key.pem" -subj "$kSubjectBase/CN=$id" -out "$id/request.csr" \
    2>/dev/null
  openssl x509 -req -in "$id/request.csr" -CA ca.pem -CAkey ca.key -CAcreateserial \
    -days "$days" -sha256 -out "$id/cert.pem" 2>/dev/null
  rm -f "$id/request.csr"
done

cat > governance.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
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
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML

# grant IDENTITY RULES: IDENTITY may do RULES (publish/subscribe elements) on every domain.
grant() {
  cat <<XML
    <grant name="$1">
      <subject_name>CN=$1, O=Pursuit Lab, C=XX</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-12-31T23:59:59</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        $2
      </allow_rule>
      <default>DENY</default>
    </grant>
XML
}
# Simulators publish frames in a partition named after them: the services need partition '*'.
every_topic='<publish><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></subscribe>'
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
  echo '  <permissions>'
  for id in "${kServices[@]}"; do grant "$id" "$every_topic"; done
  grant "$kObserver" '<subscribe><topics><topic>pursuit/service_status</topic></topics></subscribe>'
  echo '  </permissions>'
  echo '</dds>'
} > permissions.xml

for doc in governance permissions; do
  openssl smime -sign -in "$doc.xml" -text -out "$doc.p7s" -signer ca.pem -inkey ca.key
done
echo "DDS Security credentials in $(pwd): ${#kServices[@]} services + $kObserver"
