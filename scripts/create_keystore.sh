#!/usr/bin/env bash
# A DDS-Security keystore laid out as sros2 lays it out (`ros2 security create_keystore`, `create_enclave`,
# `create_permission`), made with openssl alone: one CA (ECDSA P-256) that is both the identity and the
# permissions CA, a governance document, and one enclave per executable of this workspace, each with its
# certificate, key and permissions. Both documents are S/MIME-signed by the permissions CA, as sros2 does.
#
#   DIR/public/{ca.cert.pem,identity_ca.cert.pem,permissions_ca.cert.pem}
#   DIR/private/{ca.key.pem,identity_ca.key.pem,permissions_ca.key.pem}
#   DIR/enclaves/governance.{xml,p7s}
#   DIR/enclaves/fabl/<executable>/{cert.pem,key.pem,identity_ca.cert.pem,permissions_ca.cert.pem,
#                                   governance.p7s,permissions.xml,permissions.p7s}
#
# Governance: no unauthenticated participant may join; discovery, liveliness and every topic's data and
# metadata encrypted; read and write access controlled on every topic. Permissions (default DENY), in DDS
# topic names (ROS topic /x is rt/x; ros_discovery_info is ROS 2's graph topic, for everyone):
#   /fabl/fabl_dds_node, /fabl/fabl_baxter_bridge_recognizer  skeletons (or a tracker's /body_tracking_data,
#                              /tf) in; behaviours, statistics and RViz markers out
#   /fabl/fabl_baxter_bridge   behaviours, stop/reset commands and joint states in; Baxter's commands and status out
#   /fabl/fabl_replay, /fabl/tracker   skeletons (and the trackers' topics) out: the only senders of skeletons
#   /fabl/fabl_record          reads the skeletons, the trackers' topics and everything the node and bridge publish
#   /fabl/fabl_baxter_sim      Baxter's commands in; joint states out (the robot's side)
#   /fabl/operator, /fabl/panel   stop/reset out; status, behaviours and statistics in: the only senders of
#                              commands (an operator's console; a panel, or a test acting as one)
#   /fabl/observer             reads behaviours, statistics, markers and status; publishes nothing (displays, tests)
# Usage: scripts/create_keystore.sh DIR [--days N]   (DIR must not exist; N: validity, default 3650)
set -euo pipefail
dir=${1:?usage: scripts/create_keystore.sh DIR [--days N]}
days=3650
if [ "${2:-}" = "--days" ]; then days=${3:?--days needs a number}; fi
if [ -e "$dir" ]; then echo "create_keystore.sh: $dir exists; give a new folder" >&2; exit 1; fi
command -v openssl >/dev/null || { echo "create_keystore.sh: openssl not found (apt-get install openssl)" >&2; exit 1; }
mkdir -p "$dir/public" "$dir/private" "$dir/enclaves"
dir=$(cd "$dir" && pwd)
quiet() { "$@" > /dev/null 2>&1 || { echo "create_keystore.sh: failed: $*" >&2; "$@"; exit 1; }; }

# The CA: identity and permissions in one, as sros2's default keystore.
quiet openssl ecparam -name prime256v1 -genkey -noout -out "$dir/private/ca.key.pem"
quiet openssl req -new -x509 -sha256 -days "$days" -key "$dir/private/ca.key.pem" -out "$dir/public/ca.cert.pem" \
  -subj "/CN=fabl_keystore_ca"
for role in identity_ca permissions_ca; do
  ln -s ca.cert.pem "$dir/public/$role.cert.pem"
  ln -s ca.key.pem "$dir/private/$role.key.pem"
done

sign() {   # sign IN OUT: S/MIME, clear-signed, by the permissions CA
  quiet openssl smime -sign -text -in "$1" -out "$2" -signer "$dir/public/permissions_ca.cert.pem" \
    -inkey "$dir/private/permissions_ca.key.pem"
}

cat > "$dir/enclaves/governance.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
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
sign "$dir/enclaves/governance.xml" "$dir/enclaves/governance.p7s"

topics() {   # topics publish|subscribe NAME...: a <publish> or <subscribe> element
  local kind=$1; shift
  [ $# -gt 0 ] || return 0
  echo "          <$kind><topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics></$kind>"
}

enclave() {   # enclave NAME "PUBLISHED TOPICS" "SUBSCRIBED TOPICS"
  local name=$1 out="$dir/enclaves/fabl/$1"
  mkdir -p "$out"
  quiet openssl ecparam -name prime256v1 -genkey -noout -out "$out/key.pem"
  quiet openssl req -new -sha256 -key "$out/key.pem" -out "$out/req.pem" -subj "/CN=\\/fabl\\/$name"
  quiet openssl x509 -req -sha256 -days "$days" -in "$out/req.pem" -CA "$dir/public/identity_ca.cert.pem" \
    -CAkey "$dir/private/identity_ca.key.pem" -CAcreateserial -out "$out/cert.pem"
  rm -f "$out/req.pem"
  ln -s ../../../public/identity_ca.cert.pem "$out/identity_ca.cert.pem"
  ln -s ../../../public/permissions_ca.cert.pem "$out/permissions_ca.cert.pem"
  ln -s ../../governance.p7s "$out/governance.p7s"
  local subject
  subject=$(openssl x509 -in "$out/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  local from to
  from=$(date -u +%Y-%m-%dT%H:%M:%S)
  to=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  # shellcheck disable=SC2086
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"/fabl/$name\">"
    echo "      <subject_name>$subject</subject_name>"
    echo "      <validity><not_before>$from</not_before><not_after>$to</not_after></validity>"
    echo '      <allow_rule>'
    echo '        <domains><id_range><min>0</min><max>232</max></id_range></domains>'
    topics publish ros_discovery_info $2
    topics subscribe ros_discovery_info $3
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$out/permissions.xml"
  sign "$out/permissions.xml" "$out/permissions.p7s"
}

commands="rt/robot/limb/left/joint_command rt/robot/limb/right/joint_command"
commands="$commands rt/robot/end_effector/left_gripper/command rt/robot/end_effector/right_gripper/command"
recogniser_out="rt/fabl/behaviors rt/fabl/statistics rt/fabl/markers"
skeletons="rt/fabl/skeletons rt/body_tracking_data rt/tf"
enclave fabl_dds_node "$recogniser_out" "$skeletons"
enclave fabl_baxter_bridge_recognizer "$recogniser_out" "$skeletons"
enclave fabl_baxter_bridge "$commands rt/fabl/bridge/status" "rt/fabl/behaviors rt/fabl/bridge/command rt/robot/joint_states"
enclave fabl_replay "$skeletons" ""
enclave tracker "$skeletons" ""
enclave fabl_record "" "$skeletons $recogniser_out rt/fabl/bridge/status"
enclave fabl_baxter_sim "rt/robot/joint_states" "$commands"
enclave operator "rt/fabl/bridge/command" "rt/fabl/bridge/status $recogniser_out"
enclave panel "rt/fabl/bridge/command" "rt/fabl/bridge/status $recogniser_out"
enclave observer "" "$recogniser_out rt/fabl/bridge/status"
rm -f "$dir/public/"*.srl
echo "create_keystore.sh: keystore in $dir, enclaves: $(cd "$dir/enclaves" && find fabl -mindepth 1 -maxdepth 1 -type d | sed 's|^|/|' | sort | tr '\n' ' ')"
