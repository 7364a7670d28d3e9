#!/usr/bin/env bash
# ctest daemon_record_e2e (label replay, issue 20): fuzzynavd's record: section end to end, over
# DDS on loopback (domains 181 and 182: tests/support/domain_ids.hpp, kDaemonRecording).
#  1. Fast DDS daemon recording robots rec1 and rec3 (record.robots): fuzzynav-sim drives rec1
#     and rec2 at once on open_field, then the configuration is reloaded (SIGHUP, a new
#     robot.max_linear_mps) and rec3 drives; SIGTERM. Checks: a file per configuration, the
#     status's records_dropped 0 (fuzzynav-ctl), and fuzzynav-replay over the files in order:
#     exit 0, every command bit-identical, 2 robots (rec2 was not recorded).
#  2. Cyclone DDS daemon SIGKILLed while rec1 drives: the file it leaves replays (exit 0, "ends
#     early") up to its last complete chunk.
# The files stay in WORK_DIR/fastdds and WORK_DIR/killed for the independent readers
# (tests/mcap_readers, FIXTURES_SETUP mcap_daemon_recording).
# Usage: daemon_record_e2e.sh SOURCE_DIR WORK_DIR FUZZYNAVD FUZZYNAV_SIM FUZZYNAV_REPLAY FUZZYNAV_CTL
set -euo pipefail
src=$1 work=$2 daemon_bin=$3 sim=$4 replay=$5 ctl=$6
rm -rf "$work"
mkdir -p "$work"
fail() { echo "daemon_record_e2e: FAIL: $*" >&2; exit 1; }
pids=()
cleanup() {
  for p in "${pids[@]}"; do
    kill -KILL "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT

# config NAME BACKEND DOMAIN MAX_LINEAR: a fuzzynavd.yaml in WORK_DIR with absolute paths.
config() {
  local name=$1 backend=$2 domain=$3 max_linear=$4
  cat >"$work/$name.yaml" <<EOF
loop:
  period_s: 0.05
planner:
  config: $src/config/planner.yaml
robot:
  max_linear_mps: $max_linear
dds:
  backend: $backend
  domain_id: $domain
  fastdds_profiles: $src/config/qos/fastdds_profiles.xml
  cyclonedds_config: $src/config/qos/cyclonedds.xml
record:
  enabled: true
  directory: $name
  robots: [rec1, rec3]
  flush_period_s: 0.2
  max_file_age_s: 3600
EOF
}

# start NAME: runs fuzzynavd on WORK_DIR/NAME.yaml, waits for its first cycle.
start() {
  local name=$1
  "$daemon_bin" --config "$work/$name.yaml" >"$work/$name.log" 2>&1 &
  daemon=$!
  pids+=("$daemon")
  for _ in $(seq 150); do
    grep -q "ready: first control cycle" "$work/$name.log" && return 0
    kill -0 "$daemon" 2>/dev/null || { cat "$work/$name.log"; fail "fuzzynavd exited"; }
    sleep 0.1
  done
  cat "$work/$name.log"
  fail "fuzzynavd not ready in 15 s"
}

# drive NAME ROBOT [extra]: one episode of fuzzynav-sim over DDS (exit 0: goal reached).
drive() {
  local name=$1 robot=$2
  shift 2
  timeout 120 "$sim" --config "$src/config/sim.yaml" run \
    --world "$src/config/worlds/open_field.txt" --link dds --dds-config "$work/$name.yaml" \
    --robot-id "$robot" --json "$work/$name-$robot.json" "$@" >"$work/$name-$robot.out" 2>&1
}

# --- 1. Fast DDS: two robots at once, a reload, a third robot; SIGTERM -----------------------
config fastdds fastdds 181 0.5
start fastdds
drive fastdds rec1 & d1=$!
drive fastdds rec2 & d2=$!
wait "$d1" || { cat "$work/fastdds-rec1.out"; fail "rec1 did not reach its goal"; }
wait "$d2" || { cat "$work/fastdds-rec2.out"; fail "rec2 did not reach its goal"; }
"$ctl" --config "$work/fastdds.yaml" status --json >"$work/status.json" 2>&1 ||
  { cat "$work/status.json"; fail "fuzzynav-ctl status"; }
grep -q '"robot_id":"rec1".*"records_dropped":0,' "$work/status.json" ||
  { cat "$work/status.json"; fail "rec1's status: records_dropped is not 0"; }
config fastdds fastdds 181 0.45
kill -HUP "$daemon"
for _ in $(seq 100); do
  grep -q "reload: .* applied" "$work/fastdds.log" && break
  sleep 0.1
done
grep -q "reload: .* applied" "$work/fastdds.log" || { cat "$work/fastdds.log"; fail "no reload"; }
drive fastdds rec3 || { cat "$work/fastdds-rec3.out"; fail "rec3 did not reach its goal"; }
kill -TERM "$daemon"
wait "$daemon" || { cat "$work/fastdds.log"; fail "fuzzynavd did not stop cleanly"; }
grep -q "recording: [1-9][0-9]* cycles in 2 file(s), [0-9]* bytes; 0 dropped (queue full), 0 lost" \
  "$work/fastdds.log" || { grep recording "$work/fastdds.log"; fail "the daemon's recording summary"; }
mapfile -t files < <(ls "$work"/fastdds/fuzzynavd-*.mcap)
((${#files[@]} == 2)) || fail "${#files[@]} files, not 2 (one per configuration)"
timeout 120 "$replay" "${files[@]}" >"$work/replay.out" 2>&1 || { cat "$work/replay.out"; fail "replay"; }
cat "$work/replay.out"
grep -q "cycles of 2 robot(s) replayed with the recorded configuration, every command bit-identical" \
  "$work/replay.out" || fail "not bit-identical over 2 robots"
grep -q "mid-run" "$work/replay.out" && fail "a robot recorded from mid-run"
# The second file alone starts after the reload: every robot in it got a fresh state.
timeout 60 "$replay" "${files[1]}" >"$work/replay2.out" 2>&1 || { cat "$work/replay2.out"; fail "replay of the second file"; }
grep -q "bit-identical" "$work/replay2.out" || fail "the file after the reload alone"

# --- 2. Cyclone DDS daemon, SIGKILLed mid-episode ----------------------------------------------
config killed cyclonedds 182 0.5
start killed
drive killed rec1 & d1=$!
pids+=("$d1")
sleep 4
kill -KILL "$daemon"
wait "$daemon" 2>/dev/null || true
kill -TERM "$d1" 2>/dev/null || true
wait "$d1" 2>/dev/null || true
mapfile -t killed < <(ls "$work"/killed/fuzzynavd-*.mcap)
((${#killed[@]} == 1)) || fail "${#killed[@]} files of the killed daemon, not 1"
timeout 60 "$replay" "${killed[0]}" >"$work/replay-killed.out" 2>&1 ||
  { cat "$work/replay-killed.out"; fail "replay of the killed daemon's file"; }
cat "$work/replay-killed.out"
grep -Eq "^.*: [1-9][0-9]* cycles of 1 robot\(s\) .*bit-identical.*\(the file ends early: [1-9][0-9]* complete chunk" \
  "$work/replay-killed.out" || fail "the killed daemon's file should replay up to its last chunk"
echo "daemon_record_e2e: ok"
