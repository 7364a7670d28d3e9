# shellcheck shell=bash disable=SC2154,SC2034  # sourced: the caller sets bin, src, work, domain
# Shared pieces of the failover scripts (issue 23), sourced: the episode world, the daemons' and
# the robot's configs, starting a daemon or the robot and stopping a process. The caller sets
# bin, src, work and domain, defines fail MESSAGE (prints and exits 1), and runs
# failover_cleanup on exit: every process started here goes on the pids list, which it ends.
# A command prefix (e.g. `ip netns exec NS`) runs a process elsewhere; its pid stays the
# process's own as long as the prefix execs it.

pids=()
failover_cleanup() {
  local p
  for p in "${pids[@]}"; do
    kill -CONT "$p" 2>/dev/null || true
    kill -KILL "$p" 2>/dev/null || true
  done
}

backend_of() { case $1 in f) echo fastdds ;; c) echo cyclonedds ;; *) fail "backend '$1' (f or c)" ;; esac; }

# failover_world FILE: a straight 6 m run past a few posts, about 10 s at the planner's speed;
# the kill comes early.
failover_world() {
  cat >"$1" <<'EOF'
# hot standby failover benchmark: open ground, posts off the straight line
bounds -1 -4 8 4
start 0 0 0
goal 6 0
goal_tolerance 0.5
timeout 60
circle 2.5 1.6 0.3
circle 4.5 -1.7 0.3
EOF
}

# daemon_config NAME BACKEND STRENGTH [FASTDDS_XML CYCLONE_XML]: $work/NAME.yaml, the QoS files
# the shipped ones unless given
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
  fastdds_profiles: ${4:-$src/config/qos/fastdds_profiles.xml}
  cyclonedds_config: ${5:-$src/config/qos/cyclonedds.xml}
EOF
}

# robot_config BACKEND [FASTDDS_XML CYCLONE_XML]: $work/robot.yaml, the robot's dds section,
# asking for exclusive ownership of the commands
robot_config() {
  cat >"$work/robot.yaml" <<EOF
dds:
  backend: $1
  domain_id: $domain
  command_ownership: exclusive
  fastdds_profiles: ${2:-$src/config/qos/fastdds_profiles.xml}
  cyclonedds_config: ${3:-$src/config/qos/cyclonedds.xml}
EOF
}

# start_daemon NAME [PREFIX...]: fuzzynavd with $work/NAME.yaml; sets $started to its pid once
# its first control cycle ran (not in a subshell: the pid must reach the cleanup list)
start_daemon() {
  local name=$1 pid
  shift
  "$@" "$bin/fuzzynavd" --config "$work/$name.yaml" >"$work/$name.log" 2>&1 &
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

stop_pid() {
  kill -CONT "$1" 2>/dev/null || true
  kill -TERM "$1" 2>/dev/null || true
  for _ in $(seq 50); do
    kill -0 "$1" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$1" 2>/dev/null || true
}
