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
cleanup() {
  for p in "${pids[@]}"; do
    kill -CONT "$p" 2>/dev/null || true
    kill -KILL "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT
fail() { echo "hot_standby_failover: FAIL: $*" >&2; exit 1; }

backend_of() { case $1 in f) echo fastdds ;; c) echo cyclonedds ;; *) fail "backend '$1' (f or c)" ;; esac; }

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

# A straight 6 m run past a few posts: about 10 s at the planner's speed, the kill comes early.
world="$work/failover_world.txt"
cat >"$world" <<'EOF'
# hot standby failover benchmark: open ground, posts off the straight line
bounds -1 -4 8 4
start 0 0 0
goal 6 0
goal_tolerance 0.5
timeout 60
circle 2.5 1.6 0.3
circle 4.5 -1.7 0.3
EOF

# daemon_config NAME BACKEND STRENGTH
daemon_config() {
  cat >"$work/$1.yaml" <<EOF
loop:
  period_s: 0.05
planner:
  config: $src/config/planner.yaml
dds:
  backend: $2
  domain_id: $domain
  participant_name: fuzzynavd-$1
  ownership_strength: $3
  fastdds_profiles: $src/config/qos/fastdds_profiles.xml
  cyclonedds_config: $src/config/qos/cyclonedds.xml
EOF
}

# robot_config BACKEND: the robot's dds section, asking for exclusive ownership of the commands
robot_config() {
  cat >"$work/robot.yaml" <<EOF
dds:
  backend: $1
  domain_id: $domain
  command_ownership: exclusive
  fastdds_profiles: $src/config/qos/fastdds_profiles.xml
  cyclonedds_config: $src/config/qos/cyclonedds.xml
EOF
}

# start_daemon NAME: sets $started to its pid once its first control cycle ran (not in a
# subshell: the pid must reach the cleanup list)
start_daemon() {
  local name=$1 pid
  "$bin/fuzzynavd" --config "$work/$name.yaml" >"$work/$name.log" 2>&1 &
  pid=$!
  disown "$pid"  # no job notice when it is killed; stop_pid and cleanup end it
  pids+=("$pid")
  for _ in $(seq 150); do
    if grep -q "ready: first control cycle" "$work/$name.log"; then
      started=$pid
      return 0
    fi
    kill -0 "$pid" 2>/dev/null || { cat "$work/$name.log" >&2; fail "fuzzynavd $name exited"; }
    sleep 0.1
  done
  cat "$work/$name.log" >&2
  fail "fuzzynavd $name not ready in 15 s"
}

stop_pid() {
  kill -CONT "$1" 2>/dev/null || true
  kill -TERM "$1" 2>/dev/null || true
  for _ in $(seq 50); do
    kill -0 "$1" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$1" 2>/dev/null || true
}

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
      rm -f "$json"
      timeout 120 "$bin/fuzzynav-sim" --config "$src/config/sim.yaml" run --world "$world" \
        --link dds --dds-config "$work/robot.yaml" --robot-id ho_bot --json "$json" \
        >"$work/sim.out" 2>"$work/sim.err" &
      sim=$!
      pids+=("$sim")
      # the episode clock starts once the sim has discovered the daemons
      for _ in $(seq 100); do
        grep -q "dds link:" "$work/sim.err" 2>/dev/null && break
        sleep 0.1
      done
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
awk -F'\t' 'NR > 1 { k = $1 "\t" $2; n[k]++; g[k, n[k]] = $5; if ($4 == "reached") r[k]++; s[k] += $6 }
  END {
    for (k in n) {
      m = n[k]
      for (i = 1; i <= m; i++) v[i] = g[k, i]
      for (i = 2; i <= m; i++) { x = v[i]; j = i - 1; while (j >= 1 && v[j] > x) { v[j + 1] = v[j]; j-- } v[j + 1] = x }
      p50 = v[int((m * 50 + 99) / 100)]; p99 = v[int((m * 99 + 99) / 100)]
      split(k, kk, "\t")
      printf "%-32s  %-4s  %6d  %10.1f  %10.1f  %10.1f  %7d  %11d\n", kk[1], kk[2], m, p50 * 1000, p99 * 1000, v[m] * 1000, r[k] + 0, s[k]
    }
  }' "$results" | sort
echo "load: $(uptime)"

if [[ -n $check_gap ]]; then
  bad=$(awk -F'\t' -v max="$check_gap" 'NR > 1 && ($4 != "reached" || $5 > max || $6 > 0)' "$results")
  [[ -z $bad ]] || fail "trials over the bound (gap <= $check_gap s, reached, no stale stop):
$bad"
  echo "hot_standby_failover: every trial reached its goal, longest gap <= $check_gap s, no stale stop"
fi
