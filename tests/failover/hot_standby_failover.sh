#!/usr/bin/env bash
# Hot standby failover (issue 23): two fuzzynavd serve one simulated robot from the same inputs,
# the command topic under EXCLUSIVE ownership (primary dds.ownership_strength 20, standby 10);
# mid-episode the primary is SIGKILLed or SIGSTOPped, and the robot must carry on with the
# standby's commands. Per trial: fuzzynav-sim's episode JSON gives longest_command_gap_s (the
# longest time between two commands the robot received, measured as they arrive), stale_stops
# and the outcome. Prints one line per trial and a table per pairing and kill kind: p50/p99/max
# gap, reached and stale-stop counts. Loopback only (the QoS files' unicast discovery).
#
# Usage: hot_standby_failover.sh --bin DIR --src DIR --work DIR [--trials N]
#          [--pairings LIST] [--kinds kill,stop[,none]] [--domain D] [--kill-after S]
#          [--check-gap S] [--check-owner]
#   --pairings  comma list of PRIMARY/STANDBY/ROBOT backends (f = fastdds, c = cyclonedds) or
#               the names fastdds (f/f/f), cyclonedds (c/c/c), mixed_robot (f/f/c, c/c/f),
#               mixed_daemons (f/c/f, c/f/c); default: all of them
#   --kinds     kill: SIGKILL the primary, stop: SIGSTOP it (SIGCONT after the episode), none:
#               no failover (the baseline: the gap is then the daemons' control period)
#   --check-gap with it, exit 1 unless every trial reached its goal with no stale stop and a
#               longest gap <= S (the ctest mode)
#   --check-owner  before and after the kill, fuzzynav-ctl status must name the daemon that
#               owns the robot (primary, then standby)
# Domain D only (default 217; ctest runs it on 214: tests/support/domain_ids.hpp kHotStandby).
# Every process started here is stopped on exit.
set -euo pipefail

bin="" src="" work="" trials=20 kinds="kill,stop" domain=217 kill_after=3 check_gap="" check_owner=0
pairings="fastdds,cyclonedds,mixed_robot,mixed_daemons"
while [[ $# -gt 0 ]]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --src) src=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --trials) trials=$2; shift 2 ;;
    --pairings) pairings=$2; shift 2 ;;
    --kinds) kinds=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --kill-after) kill_after=$2; shift 2 ;;
    --check-gap) check_gap=$2; shift 2 ;;
    --check-owner) check_owner=1; shift ;;
    *) echo "hot_standby_failover: unknown argument $1" >&2; exit 64 ;;
  esac
done
[[ -n $bin && -n $src && -n $work ]] || { echo "usage: see the header of $0" >&2; exit 64; }
[[ $trials =~ ^[0-9]+$ && $trials -ge 1 && $trials -le 1000 ]] || { echo "--trials 1..1000" >&2; exit 64; }
rm -rf "$work"
mkdir -p "$work"

pids=()
fail_prefix=hot_standby_failover
# shellcheck source=tests/failover/lib.sh
source "$(dirname "$0")/lib.sh"
trap cleanup EXIT

# expand the pairing names into P/S/R triples
triples=()
IFS=, read -ra names <<<"$pairings"
for n in "${names[@]}"; do
  case $n in
    fastdds) triples+=(f/f/f) ;;
    cyclonedds) triples+=(c/c/c) ;;
    mixed_robot) triples+=(f/f/c c/c/f) ;;
    mixed_daemons) triples+=(f/c/f c/f/c) ;;
    [fc]/[fc]/[fc]) triples+=("$n") ;;
    *) fail "pairing '$n'" ;;
  esac
done

world="$work/failover_world.txt"
write_failover_world "$world"

# owner_is ROBOT_BACKEND DAEMON: fuzzynav-ctl status says DAEMON owns robot ho_bot
owner_is() {
  local out
  out=$(timeout 20 "$bin/fuzzynav-ctl" --config "$work/robot.yaml" --backend "$1" --timeout 5 \
    status ho_bot --json 2>>"$work/ctl.err") || return 1
  echo "$out" >>"$work/ctl.out"
  echo "$out" | jq -s -e --arg d "fuzzynavd-$2" \
    'any(.[]; .service_name == $d and .owner == "owner")' >/dev/null
}

results="$work/results.tsv"
printf 'pairing\tkind\ttrial\toutcome\tgap_s\tstale_stops\tcommands_missing\n' >"$results"
IFS=, read -ra kind_list <<<"$kinds"
for triple in "${triples[@]}"; do
  IFS=/ read -r p s r <<<"$triple"
  pb=$(backend_of "$p") sb=$(backend_of "$s") rb=$(backend_of "$r")
  for kind in "${kind_list[@]}"; do
    [[ $kind == kill || $kind == stop || $kind == none ]] || fail "kind '$kind' (kill, stop, none)"
    for trial in $(seq "$trials"); do
      daemon_config primary "$pb" 20
      daemon_config standby "$sb" 10
      robot_config "$rb"
      start_daemon primary
      primary=$started
      start_daemon standby
      standby=$started
      json="$work/episode.json"
      start_robot "$world" "$json"  # returns once the sim has discovered the daemons
      if [[ $check_owner == 1 ]]; then
        owner_is "$rb" primary || fail "$triple: fuzzynav-ctl does not name the primary as owner"
      else
        sleep "$kill_after"
      fi
      case $kind in
        kill) kill -KILL "$primary" ;;
        stop) kill -STOP "$primary" ;;
      esac
      if [[ $check_owner == 1 && $kind != none ]]; then
        sleep 2  # the stopped primary's last status ages past fuzzynav-ctl's 1.5 s
        owner_is "$rb" standby || fail "$triple $kind: fuzzynav-ctl does not name the standby as owner"
      fi
      sim_rc=0
      wait "$sim" || sim_rc=$?
      stop_pid "$primary"
      stop_pid "$standby"
      pids=()
      if [[ $sim_rc != 0 || ! -s $json ]]; then
        cat "$work/sim.err" >&2
        fail "$triple $kind trial $trial: fuzzynav-sim exit $sim_rc"
      fi
      line=$(jq -r '[.outcome, .longest_command_gap_s, .stale_stops, .commands_missing] | @tsv' "$json")
      printf '%s\t%s\t%s\t%s\n' "$triple" "$kind" "$trial" "$line" | tee -a "$results"
      # A trial that did not fail over (not reached, or a gap over 1 s) keeps its logs.
      if jq -e '.outcome != "reached" or .longest_command_gap_s > 1' "$json" >/dev/null; then
        keep="$work/failed_${triple//\//}_${kind}_$trial"
        mkdir -p "$keep"
        cp "$work"/*.log "$work"/*.yaml "$work"/sim.* "$json" "$keep"/
      fi
    done
  done
done

# Summary: nearest-rank percentiles of the gap per pairing and kind.
echo
echo "pairing (primary/standby/robot)  kind  trials  gap_p50_ms  gap_p99_ms  gap_max_ms  reached  stale_stops"
awk -F'\t' 'NR > 1 { printf "%-32s  %-4s\t%s\t%d\t%s\n", $1, $2, $5, $4 == "reached", $6 }' \
  "$results" | gap_summary
echo "load: $(uptime)"

if [[ -n $check_gap ]]; then
  bad=$(awk -F'\t' -v max="$check_gap" 'NR > 1 && ($4 != "reached" || $5 > max || $6 > 0)' "$results")
  [[ -z $bad ]] || fail "trials over the bound (gap <= $check_gap s, reached, no stale stop):
$bad"
  echo "hot_standby_failover: every trial reached its goal, longest gap <= $check_gap s, no stale stop"
fi
