#!/usr/bin/env bash
# A fleet split among daemons (issue 23, server/README "Fleets"): 3 shards share one DDS domain,
# each served by a primary and a standby fuzzynavd (dds.ownership_strength 20 and 10, the
# command topic under EXCLUSIVE ownership) with the same share of the robots (robots.shard:
# the robot id's 32-bit FNV-1a hash mod 3, or robots.serve: the same robots as lists). A fleet
# of fuzzynav-sim robots (2 per shard by default) drives the failover world; mid-episode one
# shard's primary is SIGKILLed. Checks, per trial:
#   - every robot reaches its goal, with no stale stop and a longest command gap <= --check-gap
#     (the killed shard's robots fail over to their standby; the others never notice);
#   - fuzzynav-ctl status (--watch, all along) names each robot's shard primary as its owner
#     before the kill; from 2 s after it, the killed shard's standby and the other shards'
#     primaries, and it hears nothing more of the killed primary;
#   - every status of the run (fuzzynav-ctl status --watch, all along) comes from a daemon of
#     the robot's own shard, and both daemons of each shard served each of its robots: no
#     daemon serves (and so commands) another shard's robot;
#   - every daemon still running at the end ignored samples of the other shards' robots.
# Prints one line per robot and trial and a summary (gaps of the killed shard's robots and of
# the others). Loopback only (the QoS files' unicast discovery). Every process started here is
# stopped on exit.
#
# Usage: fleet_shards.sh --bin DIR --src DIR --work DIR [--trials N] [--split hash|list]
#          [--backends mixed|fastdds|cyclonedds] [--robots-per-shard N] [--kill-shard K]
#          [--kill-after S] [--domain D] [--check-gap S]
#   --split     hash: robots.shard {count: 3, index: i} (default); list: robots.serve lists
#   --backends  mixed (default): shard 0 daemons f/f, shard 1 c/c, shard 2 f/c (primary/standby),
#               robots alternately f and c (f = fastdds, c = cyclonedds); or one backend for all
#   --kill-shard  the shard whose primary is killed (default: trial t kills shard (t-1) mod 3)
#   --kill-after  seconds from the robots' link to the kill, at least (default 3)
#   --check-gap with it, exit 1 unless every check above holds and every gap is <= S
# Domain D only (default 25; ctest runs it on 20: tests/support/domain_ids.hpp kFleetShards).
set -euo pipefail

bin="" src="" work="" trials=1 split=hash backends=mixed per_shard=2 kill_shard="" kill_after=3
domain=25 check_gap=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --src) src=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --trials) trials=$2; shift 2 ;;
    --split) split=$2; shift 2 ;;
    --backends) backends=$2; shift 2 ;;
    --robots-per-shard) per_shard=$2; shift 2 ;;
    --kill-shard) kill_shard=$2; shift 2 ;;
    --kill-after) kill_after=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --check-gap) check_gap=$2; shift 2 ;;
    *) echo "fleet_shards: unknown argument $1" >&2; exit 64 ;;
  esac
done
[[ -n $bin && -n $src && -n $work ]] || { echo "usage: see the header of $0" >&2; exit 64; }
[[ $trials =~ ^[0-9]+$ && $trials -ge 1 && $trials -le 100 ]] || { echo "--trials 1..100" >&2; exit 64; }
[[ $per_shard =~ ^[0-9]+$ && $per_shard -ge 1 && $per_shard -le 4 ]] ||
  { echo "--robots-per-shard 1..4" >&2; exit 64; }
[[ $split == hash || $split == list ]] || { echo "--split hash or list" >&2; exit 64; }
[[ -z $kill_shard || $kill_shard =~ ^[0-2]$ ]] || { echo "--kill-shard 0..2" >&2; exit 64; }
bin=$(realpath "$bin") src=$(realpath "$src")  # the configs written below name them
rm -rf "$work"
mkdir -p "$work"

pids=()
fail_prefix=fleet_shards
# shellcheck source=tests/failover/lib.sh
source "$(dirname "$0")/lib.sh"
trap cleanup EXIT

shards=3
export LC_ALL=C  # the hash below reads bytes

# fnv1a32 ID: 32-bit FNV-1a of the id's bytes, as fuzzynavd's robots.shard computes it
# (server/transport/robot_share.hpp), written again here: the test checks the daemon's hash
# against this one, not against itself
fnv1a32() {
  local s=$1 h=2166136261 i c
  for ((i = 0; i < ${#s}; i++)); do
    printf -v c '%d' "'${s:i:1}"
    h=$(((h ^ c) * 16777619 & 0xFFFFFFFF))
  done
  echo "$h"
}

# The fleet: robot1, robot2, ... in order, each into its hash's shard until every shard has
# per_shard robots (robot1..robot6 fall 2, 0, 1, 2, 0, 1: two per shard).
robots=()
declare -A shard_of=()
count=(0 0 0)
for n in $(seq 1 200); do
  id=robot$n
  s=$(($(fnv1a32 "$id") % shards))
  if ((count[s] < per_shard)); then
    robots+=("$id")
    shard_of[$id]=$s
    count[s]=$((count[s] + 1))
  fi
  ((${#robots[@]} < shards * per_shard)) || break
done
((${#robots[@]} == shards * per_shard)) || fail "no ${per_shard} robot ids per shard among robot1..robot200"

# Backends: of each shard's primary and standby, and of the i-th robot.
case $backends in
  mixed) primary_b=(f c f) standby_b=(f c c) robot_b=(f c) ;;
  fastdds) primary_b=(f f f) standby_b=(f f f) robot_b=(f) ;;
  cyclonedds) primary_b=(c c c) standby_b=(c c c) robot_b=(c) ;;
  *) fail "--backends mixed, fastdds or cyclonedds" ;;
esac
backend_of_robot() { echo "${robot_b[$(($1 % ${#robot_b[@]}))]}"; }

# share_yaml SHARD: the robots: section of both daemons of the shard
share_yaml() {
  local ids=() id
  if [[ $split == hash ]]; then
    printf 'robots:\n  max_robots: 8\n  shard: {count: %d, index: %d}\n' "$shards" "$1"
  else
    for id in "${robots[@]}"; do
      [[ ${shard_of[$id]} == "$1" ]] && ids+=("$id")
    done
    printf 'robots:\n  max_robots: 8\n  serve: [%s]\n' "$(IFS=,; echo "${ids[*]}")"
  fi
}

world="$work/failover_world.txt"
write_failover_world "$world"
robot_config fastdds "$work/robot-f.yaml"
robot_config cyclonedds "$work/robot-c.yaml"
ctl_config="$work/robot-${robot_b[0]}.yaml"  # fuzzynav-ctl's dds section

# owners_named FILE JSON: in FILE (fuzzynav-ctl status --json rows), each robot of JSON
# ({"robot1": "fuzzynavd-s2-primary", ...}) has a status of that daemon judged its owner
owners_named() {
  jq -s -e --argjson want "$2" '. as $rows | all($want | to_entries[];
      .key as $r | .value as $d | any($rows[]; .robot_id == $r and .service_name == $d and .owner == "owner"))' \
    "$1" >/dev/null
}

results="$work/results.tsv"
printf 'trial\tkilled_shard\trobot\tshard\tbackend\toutcome\tgap_s\tstale_stops\tcommands_missing\n' >"$results"
for trial in $(seq "$trials"); do
  killed=${kill_shard:-$(((trial - 1) % shards))}
  # The daemons: s<i>-primary (strength 20) and s<i>-standby (10), both with shard i's share.
  declare -A daemon_pid=()
  for s in $(seq 0 $((shards - 1))); do
    daemon_config "s$s-primary" "$(backend_of "${primary_b[$s]}")" 20 "$(share_yaml "$s")"
    daemon_config "s$s-standby" "$(backend_of "${standby_b[$s]}")" 10 "$(share_yaml "$s")"
    for role in primary standby; do
      launch_daemon "s$s-$role"
      daemon_pid[s$s-$role]=$started
    done
  done
  for name in "${!daemon_pid[@]}"; do
    await_ready "$name" "${daemon_pid[$name]}"
    grep -q "serving shard \|serving robot" "$work/$name.log" || fail "$name: no share in its log"
  done

  # Every status of the run, with the daemon that sent it.
  timeout 90 "$bin/fuzzynav-ctl" --config "$ctl_config" --timeout 30 status --json --watch \
    >"$work/watch.jsonl" 2>"$work/watch.err" &
  watch=$!
  pids+=("$watch")

  declare -A sim_pid=()
  i=0
  for id in "${robots[@]}"; do
    b=$(backend_of_robot "$i")
    rm -f "$work/$id.json"
    timeout 60 "$bin/fuzzynav-sim" --config "$src/config/sim.yaml" run --world "$world" \
      --link dds --dds-config "$work/robot-$b.yaml" --robot-id "$id" --json "$work/$id.json" \
      >"$work/$id.out" 2>"$work/$id.err" &
    sim_pid[$id]=$!
    pids+=("$!")
    i=$((i + 1))
  done
  # the episode clocks start once each sim has discovered the daemons
  for id in "${robots[@]}"; do
    for _ in $(seq 100); do
      grep -q "dds link:" "$work/$id.err" 2>/dev/null && break
      sleep 0.1
    done
  done
  linked=$SECONDS

  want_before='{}' want_after='{}'
  for id in "${robots[@]}"; do
    s=${shard_of[$id]}
    after=primary
    [[ $s == "$killed" ]] && after=standby
    want_before=$(jq -c --arg r "$id" --arg d "fuzzynavd-s$s-primary" '.[$r] = $d' <<<"$want_before")
    want_after=$(jq -c --arg r "$id" --arg d "fuzzynavd-s$s-$after" '.[$r] = $d' <<<"$want_after")
  done
  while ((SECONDS - linked < kill_after)); do sleep 0.1; done
  for id in "${robots[@]}"; do
    [[ ${shard_of[$id]} != "$killed" ]] || kill -0 "${sim_pid[$id]}" 2>/dev/null ||
      fail "trial $trial: $id's episode ended before the kill (--kill-after $kill_after)"
  done
  # The owners come from the statuses the watch printed (each judged as it came): no fuzzynav-ctl
  # is started meanwhile, whose discovery by every participant would load the host.
  rows_before_kill=$(wc -l <"$work/watch.jsonl")
  kill -KILL "${daemon_pid[s$killed-primary]}"
  echo "trial $trial: SIGKILLed fuzzynavd-s$killed-primary"
  sleep 2  # the killed primary's last status ages past fuzzynav-ctl's 1.5 s
  rows_before_after=$(wc -l <"$work/watch.jsonl")

  for id in "${robots[@]}"; do
    rc=0
    wait "${sim_pid[$id]}" || rc=$?
    [[ $rc == 0 && -s $work/$id.json ]] || { cat "$work/$id.err" >&2; fail "trial $trial: fuzzynav-sim $id exit $rc"; }
  done
  sleep 1.5  # three more statuses of each robot and daemon, for the after-kill check below
  kill -TERM "$watch" 2>/dev/null || true
  wait "$watch" || true
  for name in "${!daemon_pid[@]}"; do
    kill -TERM "${daemon_pid[$name]}" 2>/dev/null || true  # all at once: they stop in parallel
  done
  for name in "${!daemon_pid[@]}"; do
    stop_pid "${daemon_pid[$name]}"
  done
  pids=()

  i=0
  for id in "${robots[@]}"; do
    line=$(jq -r '[.outcome, .longest_command_gap_s, .stale_stops, .commands_missing] | @tsv' "$work/$id.json")
    printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$trial" "$killed" "$id" "${shard_of[$id]}" \
      "$(backend_of_robot "$i")" "$line" | tee -a "$results"
    i=$((i + 1))
  done

  # Before the kill each robot's shard primary owned it; from 2 s after it, the killed shard's
  # standby and the other shards' primaries did, and the killed primary sent nothing. (The
  # watch keeps one status per robot: when both daemons of a shard send theirs within one poll,
  # one is missed, and a daemon missed for 1.5 s is judged silent. So a standby may now and then
  # be judged owner while its primary lives: the check asks for the right owner, not for no
  # other.)
  [[ -s $work/watch.jsonl ]] || fail "trial $trial: fuzzynav-ctl status --watch heard no status"
  head -n "$rows_before_kill" "$work/watch.jsonl" >"$work/watch_before_kill.jsonl"
  tail -n +"$((rows_before_after + 1))" "$work/watch.jsonl" >"$work/watch_after_kill.jsonl"
  owners_named "$work/watch_before_kill.jsonl" "$want_before" ||
    fail "trial $trial: fuzzynav-ctl status did not name each robot's shard primary its owner before the kill ($want_before)"
  owners_named "$work/watch_after_kill.jsonl" "$want_after" ||
    fail "trial $trial: fuzzynav-ctl status did not name the owners $want_after after the kill"
  ! jq -e -s --arg d "fuzzynavd-s$killed-primary" 'any(.[]; .service_name == $d)' \
    "$work/watch_after_kill.jsonl" >/dev/null || fail "trial $trial: a status of the killed primary 2 s after the kill"

  # No daemon served a robot of another shard, and both daemons of a shard served each robot.
  shard_map=$(for id in "${robots[@]}"; do printf '%s %s\n' "$id" "${shard_of[$id]}"; done |
    jq -R -s -c 'split("\n") | map(select(length > 0) | split(" ")) | map({(.[0]): .[1]}) | add')
  foreign=$(jq -r --argjson shard "$shard_map" \
    '(.robot_id) as $r | ($shard[$r] // "none") as $s
     | select(.service_name | test("^fuzzynavd-s" + $s + "-") | not)
     | "\($r) (shard \($s)) served by \(.service_name)"' \
    "$work/watch.jsonl" | sort -u)
  [[ -z $foreign ]] || fail "trial $trial: robots served by a daemon of another shard:
$foreign"
  for id in "${robots[@]}"; do
    for role in primary standby; do
      jq -e -s --arg r "$id" --arg d "fuzzynavd-s${shard_of[$id]}-$role" \
        'any(.[]; .robot_id == $r and .service_name == $d)' "$work/watch.jsonl" >/dev/null ||
        fail "trial $trial: no status of $id from fuzzynavd-s${shard_of[$id]}-$role"
    done
  done
  # The surviving daemons saw the other shards' robots and ignored them.
  for name in "${!daemon_pid[@]}"; do
    [[ $name == "s$killed-primary" ]] && continue
    ignored=$(sed -n 's/.*stopped after [0-9]* cycles; \([0-9]*\) samples of robots outside.*/\1/p' "$work/$name.log")
    [[ -n $ignored && $ignored -gt 0 ]] ||
      fail "trial $trial: $name ignored no sample of another shard's robot (log: $work/$name.log)"
  done
  if jq -e -s 'any(.[]; .outcome != "reached" or .longest_command_gap_s > 1)' "$work"/robot*.json >/dev/null; then
    keep="$work/failed_$trial"
    mkdir -p "$keep"
    cp "$work"/*.log "$work"/*.yaml "$work"/robot*.err "$work"/robot*.json "$work"/watch.jsonl "$keep"/
  fi
  unset daemon_pid sim_pid
done

# Summary: the killed shard's robots (the failover) and the others, nearest-rank percentiles.
echo
printf '%-20s  %6s  %10s  %10s  %10s  %7s  %11s\n' robots runs gap_p50_ms gap_p99_ms gap_max_ms \
  reached stale_stops
awk -F'\t' 'NR > 1 { printf "%-20s\t%s\t%d\t%s\n", ($2 == $4) ? "killed shard" : "other shards", $7,
                     $6 == "reached", $8 }' "$results" | gap_summary
echo "load: $(uptime)"

if [[ -n $check_gap ]]; then
  bad=$(awk -F'\t' -v max="$check_gap" 'NR > 1 && ($6 != "reached" || $7 > max || $8 > 0)' "$results")
  [[ -z $bad ]] || fail "robots over the bound (gap <= $check_gap s, reached, no stale stop):
$bad"
  echo "fleet_shards: every robot reached its goal, longest gap <= $check_gap s, no stale stop; each shard's robots served by their shard's daemons only"
fi
