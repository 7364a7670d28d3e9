# shellcheck shell=bash disable=SC2154  # bin, src, work, domain, fail_prefix: set by the caller
# Shared by the failover scripts (hot_standby_failover.sh, fleet_shards.sh, netns_hosts.sh) and
# tests/discovery_server/discovery_server.sh; sourced, not run. The caller sets bin (the
# executables), src (the source tree: config/), work (a scratch folder), domain (the DDS domain
# id), pids=() (every process started, for cleanup) and fail_prefix (the script's name in
# messages), or defines its own fail MESSAGE, and traps cleanup on EXIT. A command prefix (e.g.
# `ip netns exec NS`) runs a process elsewhere; its pid stays the process's own as long as the
# prefix execs it.

# SIGTERM first: a `timeout` wrapper passes it on to its child (a SIGKILL would leave the child
# running); SIGKILL to whatever still runs 2 s later.
cleanup() {
  local p alive
  for p in "${pids[@]}"; do
    kill -CONT "$p" 2>/dev/null || true
    kill -TERM "$p" 2>/dev/null || true
  done
  for _ in $(seq 20); do
    alive=0
    for p in "${pids[@]}"; do
      if kill -0 "$p" 2>/dev/null; then alive=1; fi
    done
    [[ $alive == 1 ]] || break
    sleep 0.1
  done
  for p in "${pids[@]}"; do
    kill -KILL "$p" 2>/dev/null || true
  done
}
fail() { echo "$fail_prefix: FAIL: $*" >&2; exit 1; }

backend_of() { case $1 in f) echo fastdds ;; c) echo cyclonedds ;; *) fail "backend '$1' (f or c)" ;; esac; }

# write_failover_world PATH: a straight 6 m run past a few posts, about 10 s at the planner's
# speed (a kill 3 s in comes early).
write_failover_world() {
  cat >"$1" <<'WORLD'
# hot standby failover benchmark: open ground, posts off the straight line
bounds -1 -4 8 4
start 0 0 0
goal 6 0
goal_tolerance 0.5
timeout 60
circle 2.5 1.6 0.3
circle 4.5 -1.7 0.3
WORLD
}

# daemon_config NAME BACKEND STRENGTH [YAML [FASTDDS_XML CYCLONE_XML]]: writes $work/NAME.yaml;
# YAML (more top-level sections, e.g. a robots: share) is appended; the QoS files are the
# shipped ones unless given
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
  fastdds_profiles: ${5:-$src/config/qos/fastdds_profiles.xml}
  cyclonedds_config: ${6:-$src/config/qos/cyclonedds.xml}
${4:-}
EOF
}

# robot_config BACKEND [PATH [FASTDDS_XML CYCLONE_XML]]: the robot's dds section (default
# $work/robot.yaml), asking for exclusive ownership of the commands
robot_config() {
  cat >"${2:-$work/robot.yaml}" <<EOF
dds:
  backend: $1
  domain_id: $domain
  command_ownership: exclusive
  fastdds_profiles: ${3:-$src/config/qos/fastdds_profiles.xml}
  cyclonedds_config: ${4:-$src/config/qos/cyclonedds.xml}
EOF
}

# launch_daemon NAME [PREFIX...]: starts fuzzynavd on $work/NAME.yaml, logging to
# $work/NAME.log, and sets $started to its pid (call it directly, not in a subshell: the pid
# must reach pids)
launch_daemon() {
  local name=$1
  shift
  "$@" "$bin/fuzzynavd" --config "$work/$name.yaml" >"$work/$name.log" 2>&1 &
  started=$!
  disown "$started"  # no job notice when it is killed; stop_pid and cleanup end it
  pids+=("$started")
}

# await_ready NAME PID: returns once the daemon's first control cycle ran (15 s at most)
await_ready() {
  for _ in $(seq 150); do
    grep -q "ready: first control cycle" "$work/$1.log" && return 0
    kill -0 "$2" 2>/dev/null || { cat "$work/$1.log" >&2; fail "fuzzynavd $1 exited"; }
    sleep 0.1
  done
  cat "$work/$1.log" >&2
  fail "fuzzynavd $1 not ready in 15 s"
}

# start_daemon NAME [PREFIX...]: launch_daemon, then await_ready; $started is its pid
start_daemon() {
  launch_daemon "$@"
  await_ready "$1" "$started"
}

# start_robot WORLD JSON [PREFIX...]: fuzzynav-sim as robot ho_bot over DDS ($work/robot.yaml),
# its episode JSON to JSON; sets $sim to its pid once its DDS link is up (the episode clock
# starts when it has discovered the daemons)
start_robot() {
  local world=$1 json=$2
  shift 2
  rm -f "$json"
  "$@" timeout 120 "$bin/fuzzynav-sim" --config "$src/config/sim.yaml" run --world "$world" \
    --link dds --dds-config "$work/robot.yaml" --robot-id ho_bot --json "$json" \
    >"$work/sim.out" 2>"$work/sim.err" &
  sim=$!
  pids+=("$sim")
  for _ in $(seq 100); do
    grep -q "dds link:" "$work/sim.err" 2>/dev/null && break
    sleep 0.1
  done
}

# stop_pid PID: SIGTERM (after a SIGCONT), SIGKILL if it still runs 5 s later
stop_pid() {
  kill -CONT "$1" 2>/dev/null || true
  kill -TERM "$1" 2>/dev/null || true
  for _ in $(seq 50); do
    kill -0 "$1" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$1" 2>/dev/null || true
}

# gap_summary: reads lines GROUP<TAB>GAP_S<TAB>REACHED (0 or 1)<TAB>STALE_STOPS and prints one
# line per group, sorted: the group, its count, the nearest-rank p50 and p99 and the max of its
# gaps in ms, how many reached their goal, and its stale stops
gap_summary() {
  awk -F'\t' '{ n[$1]++; g[$1, n[$1]] = $2; r[$1] += $3; s[$1] += $4 }
    END {
      for (k in n) {
        m = n[k]
        for (i = 1; i <= m; i++) v[i] = g[k, i]
        for (i = 2; i <= m; i++) { x = v[i]; j = i - 1; while (j >= 1 && v[j] > x) { v[j + 1] = v[j]; j-- } v[j + 1] = x }
        p50 = v[int((m * 50 + 99) / 100)]; p99 = v[int((m * 99 + 99) / 100)]
        printf "%s  %6d  %10.1f  %10.1f  %10.1f  %7d  %11d\n", k, m, p50 * 1000, p99 * 1000, v[m] * 1000, r[k], s[k]
      }
    }' | sort
}
