#!/bin/sh
# hosts_sandbox.sh [--unbridged] N CMD [ARGS...]
# Runs CMD inside a private network and mount namespace that holds N "hosts": network
# namespaces ridanet-h0 .. ridanet-h(N-1), each with eth0 = 10.77.0.(K+1)/24 on a veth whose
# other end (hK-sw, in the sandbox) is a port of bridge br0 — or, with --unbridged, is left
# unbridged for a test's own wire between them. IPv6 is off everywhere, no host has a route
# beyond 10.77.0.0/24, no interface has multicast on, and the sandbox itself has only lo, br0 and the ports: nothing can reach
# the machine's real interfaces. /run/netns is a private tmpfs, so names never clash with the
# machine's or another test's. Fails (never skips) when the sandbox cannot be made.
exec unshare -n -m --propagation private -- sh -c '
set -e
unbridged=0
if [ "$1" = --unbridged ]; then unbridged=1; shift; fi
n=$1; shift
# IPv6 off, and no IGMP reports for link-local groups (the bridge, which has no address, sent
# them from 0.0.0.0 when it came up).
off6() { for f in /proc/sys/net/ipv6/conf/all/disable_ipv6 /proc/sys/net/ipv6/conf/default/disable_ipv6; do
  [ -w "$f" ] && echo 1 > "$f"; done; echo 0 > /proc/sys/net/ipv4/igmp_link_local_mcast_reports; true; }
mkdir -p /run/netns
mount -t tmpfs -o mode=0755 ridanet-netns /run/netns || { echo "hosts_sandbox: cannot mount /run/netns" >&2; exit 97; }
# The sandbox namespace must outlive its last process (a launcher that enters a host
# namespace leaves it empty, and the kernel would then delete every veth with an end here).
touch /run/netns/ridanet-sandbox
mount --bind /proc/self/ns/net /run/netns/ridanet-sandbox
ip link set lo up
off6
if [ $unbridged = 0 ]; then ip link add br0 type bridge; ip link set br0 multicast off up; fi
k=0
while [ $k -lt $n ]; do
  ns=ridanet-h$k
  ip netns add $ns
  # Inside the host: IPv6 off before its interface arrives (no link-local chatter), lo up.
  ip netns exec $ns sh -c "for f in /proc/sys/net/ipv6/conf/*/disable_ipv6; do [ -w \$f ] && echo 1 > \$f; done; echo 0 > /proc/sys/net/ipv4/igmp_link_local_mcast_reports; ip link set lo up"
  ip link add h$k-sw type veth peer name h$k-eth
  ip link set h$k-eth netns $ns
  ip netns exec $ns ip link set h$k-eth name eth0
  ip netns exec $ns ip addr add 10.77.0.$((k+1))/24 dev eth0
  # No multicast at all: DDS is unicast here, and the kernel would send IGMP reports.
  ip netns exec $ns ip link set eth0 multicast off up
  if [ $unbridged = 0 ]; then ip link set h$k-sw master br0; fi
  ip link set h$k-sw multicast off up
  k=$((k+1))
done
exec "$@"
' hosts_sandbox "$@"
