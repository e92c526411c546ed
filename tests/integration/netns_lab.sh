#!/usr/bin/env bash
# A lab of "hosts" on one Linux machine: each host is a network namespace with its own network
# stack (loopback and one eth0), joined by veth links to a bridge in a switch namespace. Processes
# on different hosts reach each other only over UDP/IP through the bridge; /dev/shm and the file
# system stay shared, so DDS profiles used here must not use shared memory (deploy/dds/udp.xml).
# Needs root (CAP_SYS_ADMIN and CAP_NET_ADMIN) and iproute2. Used by multihost_test.cpp.
#
#   netns_lab.sh up PREFIX SUBNET HOST...  hosts PREFIX-HOST at SUBNET.1, .2, ... (SUBNET: 10.77.0)
#   netns_lab.sh multicast PREFIX on|off   let multicast cross the switch, or drop all of it
#   netns_lab.sh cut PREFIX HOST           take HOST's link down at the switch
#   netns_lab.sh down PREFIX               remove every namespace of the lab
#   netns_lab.sh exec PREFIX HOST CMD...   run CMD on HOST
set -euo pipefail

sw() { echo "$1-switch"; }

case "${1:-}" in
  up)
    prefix="$2" subnet="$3"
    shift 3
    ip netns add "$(sw "$prefix")"
    ip -n "$(sw "$prefix")" link add br0 type bridge
    # No IGMP snooping: multicast is flooded to every port whose mcast_flood is on (see below).
    ip -n "$(sw "$prefix")" link set br0 type bridge mcast_snooping 0
    ip -n "$(sw "$prefix")" link set br0 up
    index=0
    for host in "$@"; do
      index=$((index + 1))
      ns="$prefix-$host"
      ip netns add "$ns"
      ip -n "$ns" link set lo up
      ip link add "pl$$-$index" type veth peer name "ph$$-$index"
      ip link set "pl$$-$index" netns "$(sw "$prefix")"
      ip -n "$(sw "$prefix")" link set "pl$$-$index" name "port-$host" master br0 up
      ip link set "ph$$-$index" netns "$ns"
      ip -n "$ns" link set "ph$$-$index" name eth0 up
      ip -n "$ns" addr add "$subnet.$index/24" dev eth0
      # Multicast (DDS discovery) leaves by eth0.
      ip -n "$ns" route add 224.0.0.0/4 dev eth0
    done
    ;;
  multicast)
    prefix="$2" state="$3"
    for port in $(ip -n "$(sw "$prefix")" -o link show master br0 | awk -F': ' '{print $2}' | cut -d@ -f1); do
      bridge -n "$(sw "$prefix")" link set dev "$port" mcast_flood "$state"
    done
    ;;
  cut)
    ip -n "$(sw "$2")" link set "port-$3" down
    ;;
  down)
    for ns in $(ip netns list | awk '{print $1}' | grep "^$2-" || true); do
      ip netns pids "$ns" | xargs -r kill -9 2>/dev/null || true
      ip netns del "$ns"
    done
    ;;
  exec)
    prefix="$2" host="$3"
    shift 3
    exec ip netns exec "$prefix-$host" "$@"
    ;;
  *)
    sed -n '2,14p' "$0" >&2
    exit 2
    ;;
esac
