#!/usr/bin/env bash
# The demo across three hosts: network namespaces "camera" (fabl_replay), "perception" (fabl_dds_node) and
# "robot" (fabl_baxter_bridge), each with one interface on a virtual LAN (a bridge in a fourth namespace,
# 10.77.0.0/24). Nothing but the namespaces' own addresses is ever used, and they are always torn down.
# Fast DDS's shared-memory transport is left out, so that everything crosses the LAN.
# Usage: multi_host.sh subnet             ordinary discovery: multicast on the LAN
#        multi_host.sh discovery_server   a Fast DDS discovery server on the perception host
#                                         (ROS_DISCOVERY_SERVER), multicast off on every interface
# Exit 0: the serving-drinks task completed in order; 77: skipped (not root, or no namespaces here).
set -uo pipefail
mode=${1:-subnet}
case "$mode" in subnet|discovery_server) ;; *) echo "multi_host: unknown mode '$mode'" >&2; exit 2;; esac
root=$(cd "$(dirname "$0")/.." && pwd)
if [ "$(id -u)" != 0 ]; then echo "multi_host: skipped: making network namespaces needs root"; exit 77; fi
if ! command -v ip > /dev/null; then echo "multi_host: skipped: no ip command (Debian: iproute2)"; exit 77; fi

tag="fm$$"                       # short: namespace and interface names
lan="${tag}lan"
hosts=(camera perception robot)
work=$(mktemp -d)
server_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2> /dev/null
  for h in "${hosts[@]}"; do ip netns del "${tag}$h" 2> /dev/null; done
  ip netns del "$lan" 2> /dev/null
  rm -rf "$work"
}
trap cleanup EXIT
if ! ip netns add "$lan" 2> "$work/err"; then
  echo "multi_host: skipped: cannot make a network namespace here ($(cat "$work/err"))"
  exit 77
fi
set -e
ip -n "$lan" link set lo up
ip -n "$lan" link add br0 type bridge
ip -n "$lan" link set br0 up
i=1
for h in "${hosts[@]}"; do
  ns="${tag}$h"
  ip netns add "$ns"
  ip -n "$ns" link add eth0 type veth peer name "p$i" netns "$lan"
  ip -n "$lan" link set "p$i" master br0 up
  ip -n "$ns" addr add "10.77.0.$i/24" dev eth0
  ip -n "$ns" link set lo up
  ip -n "$ns" link set eth0 up
  if [ "$mode" = subnet ]; then
    ip -n "$ns" route add 224.0.0.0/4 dev eth0     # discovery's multicast goes out on the LAN
  else
    ip -n "$ns" link set eth0 multicast off
    ip -n "$ns" link set lo multicast off
  fi
  i=$((i + 1))
done
set +e
echo "multi_host: hosts camera 10.77.0.1, perception 10.77.0.2, robot 10.77.0.3 ($mode)"

# UDP only: processes of one machine would otherwise meet through shared memory, not the LAN.
cat > "$work/udp_only.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor><transport_id>udp_only</transport_id><type>UDPv4</type></transport_descriptor>
    </transport_descriptors>
    <participant profile_name="udp_only" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>udp_only</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
XML
export FASTRTPS_DEFAULT_PROFILES_FILE="$work/udp_only.xml"
unset ROS_LOCALHOST_ONLY ROS_AUTOMATIC_DISCOVERY_RANGE ROS_STATIC_PEERS ROS_DISCOVERY_SERVER
export ROS_DOMAIN_ID=7
if [ "$mode" = discovery_server ]; then
  ip netns exec "${tag}perception" fast-discovery-server -i 0 -l 10.77.0.2 -p 11811 > "$work/server.log" 2>&1 &
  server_pid=$!
  export ROS_DISCOVERY_SERVER="10.77.0.2:11811"
  sleep 1
fi

FABL_DEMO_NO_BUILD=1 FABL_DEMO_NETWORK=hosts \
  FABL_DEMO_CAMERA="ip netns exec ${tag}camera" FABL_DEMO_PERCEPTION="ip netns exec ${tag}perception" \
  FABL_DEMO_ROBOT="ip netns exec ${tag}robot" bash "$root/scripts/run_demo.sh"
rc=$?

# What each host received on its LAN interface: the chain ran across it.
for h in "${hosts[@]}"; do
  packets=$(ip -n "${tag}$h" -s -j link show eth0 | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)[0]["stats64"]["rx"]["packets"])')
  echo "multi_host: $h received $packets packets on its LAN interface"
  if [ "${packets:-0}" -lt 100 ]; then echo "multi_host: FAILED: $h took no real part" >&2; rc=1; fi
done
[ -n "$server_pid" ] && echo "multi_host: discovery server: $(head -c 300 "$work/server.log" | tr "\n" " ")"
[ $rc = 0 ] && echo "multi_host: the task completed across three hosts ($mode)" || echo "multi_host: FAILED ($mode, exit $rc)" >&2
exit $rc
