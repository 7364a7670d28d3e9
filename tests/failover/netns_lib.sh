# shellcheck shell=bash disable=SC2154  # sourced: the caller sets src
# Network namespaces as test hosts, sourced by tests/failover/netns_hosts.sh: a bridge
# namespace, host namespaces joined to its bridge by veth pairs, their checks and packet
# counters, and each host's DDS files. The caller defines fail MESSAGE and skip MESSAGE (exit 77)
# and runs netns_cleanup on exit: it stops what still runs in the namespaces made here and
# deletes them (their veths and the bridge go with them).

made_netns=()
netns_cleanup() {
  local ns p
  for ns in "${made_netns[@]}"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do
      kill -KILL "$p" 2>/dev/null || true
    done
    ip netns del "$ns" 2>/dev/null || echo "netns: could not delete namespace $ns" >&2
  done
  made_netns=()
}

# netns_remove_stale PREFIX: deletes the namespaces PREFIX<pid>-* of runs that are gone (a run
# killed outright, e.g. by a ctest timeout, cannot clean up); those of live runs stay
netns_remove_stale() {
  local ns pid p
  for ns in $(ip netns list 2>/dev/null | awk '{ print $1 }' | grep -E "^$1[0-9]+-" || true); do
    pid=${ns#"$1"}
    pid=${pid%%-*}
    kill -0 "$pid" 2>/dev/null && continue
    for p in $(ip netns pids "$ns" 2>/dev/null); do
      kill -KILL "$p" 2>/dev/null || true
    done
    ip netns del "$ns" 2>/dev/null && echo "netns: deleted $ns, left by a run that is gone" >&2
  done
  return 0
}

# netns_add NS: a new namespace with lo up; skip when namespaces are not permitted here
netns_add() {
  local err
  if ip netns list | awk '{ print $1 }' | grep -qx -- "$1"; then
    fail "namespace $1 exists already"
  fi
  err=$(ip netns add "$1" 2>&1) ||
    skip "ip netns add is not permitted here ($err); the test needs root (CAP_SYS_ADMIN, CAP_NET_ADMIN)"
  made_netns+=("$1")
  ip -n "$1" link set lo up
}

# netns_make_bridge NS: a namespace holding bridge br0, up
netns_make_bridge() {
  local err
  netns_add "$1"
  err=$(ip -n "$1" link add br0 type bridge 2>&1) || skip "no bridge here ($err)"
  ip -n "$1" link set br0 up
}

# netns_make_host NS CIDR BRIDGE_NS PORT: a namespace whose veth0 has address CIDR, its veth
# peer PORT a port of br0 in BRIDGE_NS
netns_make_host() {
  local ns=$1 cidr=$2 bridge_ns=$3 port=$4 err
  netns_add "$ns"
  err=$(ip -n "$ns" link add veth0 type veth peer name "$port" netns "$bridge_ns" 2>&1) ||
    skip "no veth pair here ($err)"
  ip -n "$bridge_ns" link set "$port" master br0 up
  ip -n "$ns" addr add "$cidr" dev veth0
  ip -n "$ns" link set veth0 up
}

# netns_check_isolated NS SUBNET: NS holds lo and veth0 only, and its one IPv4 route is SUBNET
# on veth0 (no default route: nothing outside the subnet is reachable from it)
netns_check_isolated() {
  local links routes
  links=$(ip -n "$1" -j link show | jq -r '[.[].ifname] | sort | join(" ")')
  [[ $links == "lo veth0" ]] || fail "namespace $1 has the links '$links', not lo and veth0 alone"
  routes=$(ip -n "$1" -4 -j route show table all |
    jq -r '[.[] | select(.type != "local" and .type != "broadcast") | "\(.dst) \(.dev)"] | join(", ")')
  [[ $routes == "$2 veth0" ]] || fail "namespace $1's IPv4 routes are '$routes', not $2 on veth0 alone"
}

# veth_packets NS: "RX TX", the packets veth0 of NS received and sent so far
veth_packets() {
  ip -n "$1" -s -j link show dev veth0 | jq -r '.[0].stats64 | "\(.rx.packets) \(.tx.packets)"'
}

# host_qos DIR ADDRESS PEER...: DIR/fastdds_profiles.xml and DIR/cyclonedds.xml, the shipped
# config/qos/ files bound to ADDRESS with PEERs as the discovery peers instead of 127.0.0.1.
# Fast DDS: the UDPv4 transport whitelists ADDRESS, the initial peers are the PEERs, and the
# shared-memory transport is left out; Cyclone DDS: NetworkInterface ADDRESS, Peers the PEERs
# (multicast is off in the shipped file). Fails when the shipped files no longer have the
# loopback settings to replace.
host_qos() {
  local dir=$1 address=$2 peer fastdds_peers="" cyclone_peers=""
  shift 2
  mkdir -p "$dir"
  for peer in "$@"; do
    fastdds_peers+="            <locator><udpv4><address>$peer</address></udpv4></locator>\n"
    cyclone_peers+="          <Peer address=\"$peer\"/>\n"
  done
  awk -v address="$address" -v peers="$fastdds_peers" '
    /<initialPeersList>/ { print; printf "%s", peers; skip = 1; next }
    /<\/initialPeersList>/ { skip = 0 }
    skip { next }
    /<interfaceWhiteList>/ { whitelist = 1 }
    /<\/interfaceWhiteList>/ { whitelist = 0 }
    whitelist { sub(/<address>127\.0\.0\.1<\/address>/, "<address>" address "</address>") }
    /<userTransports>/ { user = 1 }
    /<\/userTransports>/ { user = 0 }
    user && /<transport_id>fuzzynav_shm<\/transport_id>/ { next }
    { print }' "$src/config/qos/fastdds_profiles.xml" >"$dir/fastdds_profiles.xml"
  awk -v address="$address" -v peers="$cyclone_peers" '
    /<Peers>/ { print; printf "%s", peers; skip = 1; next }
    /<\/Peers>/ { skip = 0 }
    skip { next }
    { sub(/<NetworkInterface address="127\.0\.0\.1"\/>/, "<NetworkInterface address=\"" address "\"/>"); print }' \
    "$src/config/qos/cyclonedds.xml" >"$dir/cyclonedds.xml"
  local f="$dir/fastdds_profiles.xml" c="$dir/cyclonedds.xml"
  grep -q "<address>127\.0\.0\.1</address>" "$f" && fail "$f: a 127.0.0.1 address is left"
  grep -q 'address="127\.0\.0\.1"' "$c" && fail "$c: a 127.0.0.1 address is left"
  [[ $(grep -c "<address>$address</address>" "$f") == 1 ]] || fail "$f: no whitelist of $address"
  grep -A3 "<userTransports>" "$f" | grep -q fuzzynav_shm && fail "$f: shared memory is left"
  grep -q "<NetworkInterface address=\"$address\"/>" "$c" || fail "$c: no NetworkInterface $address"
  grep -q "<AllowMulticast>false</AllowMulticast>" "$c" || fail "$c: multicast is not off"
  for peer in "$@"; do
    grep -q "<address>$peer</address>" "$f" || fail "$f: no initial peer $peer"
    grep -q "<Peer address=\"$peer\"/>" "$c" || fail "$c: no peer $peer"
  done
}
