#!/usr/bin/env bash
# Hot standby across hosts (issue 23): the primary fuzzynavd, the standby and the robot
# (fuzzynav-sim) each in a network namespace of their own, joined by veth pairs to a bridge in
# a fourth namespace, on 10.213.23.0/24: a subnet that exists only inside these namespaces, the
# test's own hosts and no other target. Each host's DDS files, made in the work folder from
# config/qos/, bind to its veth address and name the other two hosts as peers (Fast DDS: UDPv4
# whitelisting that address, initial peers, no shared memory; Cyclone DDS: its NetworkInterface,
# Peers, no multicast), so discovery, the commands and the failover cross real interfaces.
# Per pairing the primary is SIGKILLed mid-episode; with --check-gap the robot must reach its
# goal with no stale stop and no command gap over the bound. Checked on the way: each host
# namespace holds only lo and its veth, and its one IPv4 route is the subnet's; the root
# namespace has no address in the subnet; every host's veth carried packets both ways during
# each episode (counters of `ip -s link`).
#
# Usage: netns_hosts.sh --bin DIR --src DIR --work DIR [--pairings LIST] [--trials N]
#          [--domain D] [--kill-after S] [--check-gap S]
#   --pairings  comma list of PRIMARY/STANDBY/ROBOT backends (f = fastdds, c = cyclonedds);
#               default f/f/f,c/c/c,c/c/f
#   --domain    the first pairing's DDS domain; the next pairings count up from it. Default 10:
#               ctest netns_hosts_failover (tests/support/domain_ids.hpp kNetnsHosts, 10-15)
# Needs root (CAP_SYS_ADMIN, CAP_NET_ADMIN): exits 77, ctest's SKIP, with a message when
# `ip netns add` (or a veth pair or bridge) is not permitted here. Every namespace (and with it
# every veth and the bridge) made here is removed on exit, after failures too, and every process
# started in them is stopped.
set -euo pipefail

bin="" src="" work="" trials=1 domain=10 kill_after=3 check_gap="" pairings="f/f/f,c/c/c,c/c/f"
while [[ $# -gt 0 ]]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --src) src=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --pairings) pairings=$2; shift 2 ;;
    --trials) trials=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --kill-after) kill_after=$2; shift 2 ;;
    --check-gap) check_gap=$2; shift 2 ;;
    *) echo "netns_hosts: unknown argument $1" >&2; exit 64 ;;
  esac
done
[[ -n $bin && -n $src && -n $work ]] || { echo "usage: see the header of $0" >&2; exit 64; }
[[ $trials =~ ^[0-9]+$ && $trials -ge 1 && $trials -le 100 ]] || { echo "--trials 1..100" >&2; exit 64; }
rm -rf "$work"
mkdir -p "$work"

pids=()
here="$(dirname "${BASH_SOURCE[0]}")"
# shellcheck source=tests/failover/lib.sh
source "$here/lib.sh"
# shellcheck source=tests/failover/netns_lib.sh
source "$here/netns_lib.sh"
fail() { echo "netns_hosts: FAIL: $*" >&2; exit 1; }
skip() { echo "netns_hosts: SKIP: $*" >&2; exit 77; }
trap 'cleanup; netns_cleanup' EXIT
trap 'exit 130' INT TERM

# The hosts: name, address. Interface veth0 in each; its peer, named after the host, on bridge
# br0 in the bridge namespace.
subnet=10.213.23
declare -A addr=([d1]=$subnet.1 [d2]=$subnet.2 [r]=$subnet.3)
hosts=(d1 d2 r)
ns_prefix="fzn$$"
netns_remove_stale fzn
if ip -4 -o addr show | grep -q " inet $subnet\."; then
  fail "the root namespace has an address in $subnet.0/24: the test's subnet must exist only in its namespaces"
fi
netns_make_bridge "$ns_prefix-br"
for h in "${hosts[@]}"; do
  others=()
  for o in "${hosts[@]}"; do [[ $o == "$h" ]] || others+=("${addr[$o]}"); done
  netns_make_host "$ns_prefix-$h" "${addr[$h]}/24" "$ns_prefix-br" "$h"
  netns_check_isolated "$ns_prefix-$h" "$subnet.0/24"
  host_qos "$work/hosts/$h" "${addr[$h]}" "${others[@]}"
done
echo "netns_hosts: hosts $(for h in "${hosts[@]}"; do printf '%s=%s ' "$ns_prefix-$h" "${addr[$h]}"; done)on bridge $ns_prefix-br"

world="$work/failover_world.txt"
write_failover_world "$world"
results="$work/results.tsv"
printf 'pairing\ttrial\toutcome\tgap_s\tstale_stops\tveth_packets_rx_tx(d1,d2,r)\n' >"$results"
IFS=, read -ra triples <<<"$pairings"
first_domain=$domain
for i in "${!triples[@]}"; do
  triple=${triples[$i]}
  [[ $triple =~ ^[fc]/[fc]/[fc]$ ]] || fail "pairing '$triple' (P/S/R of f and c)"
  IFS=/ read -r p s r <<<"$triple"
  domain=$((first_domain + i))
  for trial in $(seq "$trials"); do
    q="$work/hosts"
    daemon_config primary "$(backend_of "$p")" 20 "" "$q/d1/fastdds_profiles.xml" "$q/d1/cyclonedds.xml"
    daemon_config standby "$(backend_of "$s")" 10 "" "$q/d2/fastdds_profiles.xml" "$q/d2/cyclonedds.xml"
    robot_config "$(backend_of "$r")" "" "$q/r/fastdds_profiles.xml" "$q/r/cyclonedds.xml"
    declare -A before=()
    for h in "${hosts[@]}"; do before[$h]=$(veth_packets "$ns_prefix-$h"); done
    start_daemon primary ip netns exec "$ns_prefix-d1"
    primary=$started
    start_daemon standby ip netns exec "$ns_prefix-d2"
    standby=$started
    json="$work/episode.json"
    start_robot "$world" "$json" ip netns exec "$ns_prefix-r"
    sleep "$kill_after"
    kill -KILL "$primary"
    sim_rc=0
    wait "$sim" || sim_rc=$?
    stop_pid "$standby"
    pids=()
    if [[ $sim_rc != 0 || ! -s $json ]]; then
      cat "$work/sim.err" "$work/primary.log" "$work/standby.log" >&2
      fail "$triple trial $trial: fuzzynav-sim exit $sim_rc"
    fi
    # Every host's veth carried the episode both ways (the primary's alone, before the kill:
    # about 20 commands a second out, 40 sonar and pose samples in).
    counts=""
    for h in "${hosts[@]}"; do
      after=$(veth_packets "$ns_prefix-$h")
      read -r rx0 tx0 <<<"${before[$h]}"
      read -r rx1 tx1 <<<"$after"
      (( rx1 - rx0 >= 40 && tx1 - tx0 >= 40 )) ||
        fail "$triple: host $h's veth0 carried $((rx1 - rx0)) packets in, $((tx1 - tx0)) out"
      counts+="$((rx1 - rx0))/$((tx1 - tx0)) "
    done
    line=$(jq -r '[.outcome, .longest_command_gap_s, .stale_stops] | @tsv' "$json")
    printf '%s\t%s\t%s\t%s\n' "$triple" "$trial" "$line" "${counts% }" | tee -a "$results"
  done
done
echo "load: $(uptime)"

if [[ -n $check_gap ]]; then
  bad=$(awk -F'\t' -v max="$check_gap" 'NR > 1 && ($3 != "reached" || $4 > max || $5 > 0)' "$results")
  [[ -z $bad ]] || fail "episodes over the bound (gap <= $check_gap s, reached, no stale stop):
$bad"
  echo "netns_hosts: every episode reached its goal across the hosts, longest gap <= $check_gap s, no stale stop"
fi
