#!/usr/bin/env bash
# ctest ros2_wire_foxglove (label integration, issue 19): fuzzynavd in the ROS 2 profile
# (config/fuzzynavd-ros2.yaml) fed and read by implementations nobody here wrote. The inputs are
# ROS 2 Jazzy messages encoded by @foxglove/rosmsg2-serialization from the definitions of
# @foxglove/rosmsg-msgs-common; fuzzynav-ros2-raw (tests/tools/ros2_raw.cpp, Fast DDS, no types
# compiled in) writes those bytes under the ROS 2 topic and type names and captures what the
# daemon writes; check_ros2.mjs decodes and checks every captured sample.
#
# Runs, each a fresh daemon on DDS domain 192 (tests/support/domain_ids.hpp, kRos2Wire): every
# backend of BACKENDS (fastdds, cyclonedds: the Cyclone daemon against the Fast DDS tool is the
# cross-vendor case), each with sensor_msgs/LaserScan and with sensor_msgs/Range as the sensor
# input. A run: odometry and the sensor stream at 20 Hz for 6 s, the goal (reliable) 1.5 s
# after both streams matched the daemon's readers, its cancel (the goal at NaN) 2.5 s later; the inputs stop, the daemon reports them stale,
# and is stopped with SIGINT. rt/robot1/cmd_vel and rt/diagnostics are captured throughout.
#
# Usage: ros2_wire_e2e.sh SOURCE_DIR BINARY_DIR WORK_DIR [FUZZYNAVD [RAW_TOOL [BACKENDS]]]
#   SOURCE_DIR: the repository; BINARY_DIR: the build folder (the tools default to its bin/);
#   WORK_DIR: the pinned packages of package-lock.json (kept: `npm ci --offline` from npm's
#   cache when it has them, else `npm ci`; nothing reinstalled while the lock file is
#   unchanged) and the runs' files (runs/, cleared each time); BACKENDS: e.g. fastdds,cyclonedds.
set -euo pipefail
src=$1 bin=$2 work=$3
daemon_bin=${4:-$bin/bin/fuzzynavd}
raw=${5:-$bin/bin/fuzzynav-ros2-raw}
IFS=, read -r -a backends <<<"${6:-fastdds,cyclonedds}"
here=$src/tests/ros2_wire
domain=192
ns=robot1
qos=$src/config/qos/fastdds_profiles.xml
t_start=$SECONDS

fail() { echo "ros2_wire: FAIL: $*" >&2; exit 1; }
pids=()
cleanup() {
  for p in "${pids[@]}"; do
    kill -KILL "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT

# shellcheck source=../tools/pinned_node.sh
source "$src/tests/tools/pinned_node.sh"
require_node ros2_wire
for f in "$daemon_bin" "$raw"; do
  [[ -x $f ]] || fail "$f is not built"
done
"$daemon_bin" --help | grep -q -- --backend || fail "fuzzynavd has no --backend"

# --- the independent libraries, pinned -------------------------------------------------------
install_pinned ros2_wire "$here" "$work/node"

runs=$work/runs
rm -rf "$runs"
mkdir -p "$runs"

# --- the daemon's configuration: config/fuzzynavd-ros2.yaml on domain 192 -----------------------
# Beside links to the rest of config/, so its relative paths (QoS files, planner.yaml and its
# rule bases) resolve as they do in the source tree.
cfg=$runs/config
mkdir -p "$cfg"
for f in "$src"/config/*; do
  [[ $(basename "$f") == fuzzynavd-ros2.yaml ]] || ln -s "$f" "$cfg/"
done
yaml=$cfg/fuzzynavd-ros2.yaml
sed -E "s/^( *domain_id:) *[0-9]+/\1 $domain/" "$src/config/fuzzynavd-ros2.yaml" >"$yaml"
grep -Eq "^ *domain_id: $domain( |$)" "$yaml" || fail "config/fuzzynavd-ros2.yaml: no dds.domain_id"
grep -Eq "^ *profile: ros2( |$)" "$yaml" || fail "config/fuzzynavd-ros2.yaml: not the ros2 profile"

# --- the inputs, encoded by @foxglove ---------------------------------------------------------
in=$runs/inputs
node "$work/node/check_ros2.mjs" encode --out "$in" --idl "$src/idl/ros2_msgs.idl" ||
  fail "encoding the inputs"
ranges=()
for i in $(seq -w 0 15); do ranges+=(--file "$in/range_$i.cdr"); done

# raw_write NAME TOPIC TYPE QOS ARGS...: fuzzynav-ros2-raw write in the background (pid in $!),
# its output in the run's folder.
raw_write() {
  local name=$1 topic=$2 type=$3 q=$4
  shift 4
  "$raw" write --qos-file "$qos" --domain $domain --topic "$topic" --type "$type" "$q" \
    --wait-match-s 15 "$@" >"$rundir/$name.log" 2>&1 &
  pids+=($!)
}

# run NAME BACKEND SENSOR: one daemon, fed and read as the header says.
run() {
  local name=$1 backend=$2 sensor=$3
  rundir=$runs/$name
  mkdir -p "$rundir"
  local t0=$SECONDS
  "$daemon_bin" --config "$yaml" --backend "$backend" >"$rundir/fuzzynavd.log" 2>&1 &
  local daemon=$!
  pids+=("$daemon")
  local ready=0
  for _ in $(seq 150); do
    grep -q "ready: first control cycle" "$rundir/fuzzynavd.log" && { ready=1; break; }
    kill -0 "$daemon" 2>/dev/null || { cat "$rundir/fuzzynavd.log"; fail "$name: fuzzynavd exited"; }
    sleep 0.1
  done
  ((ready)) || { cat "$rundir/fuzzynavd.log"; fail "$name: fuzzynavd not ready in 15 s"; }

  # Readers first: they read on until 2 s without a sample, i.e. until the daemon stopped.
  "$raw" read --qos-file "$qos" --domain $domain --topic "rt/$ns/cmd_vel" \
    --type geometry_msgs::msg::dds_::Twist_ --reliable --count 40 --until-idle-s 2 \
    --timeout-s 60 --out "$rundir/cmd_vel" >"$rundir/read-cmd_vel.log" 2>&1 &
  local read_cmd=$!
  pids+=("$read_cmd")
  "$raw" read --qos-file "$qos" --domain $domain --topic rt/diagnostics \
    --type diagnostic_msgs::msg::dds_::DiagnosticArray_ --reliable --count 6 --until-idle-s 2 \
    --timeout-s 60 --out "$rundir/diagnostics" >"$rundir/read-diagnostics.log" 2>&1 &
  local read_diag=$!
  pids+=("$read_diag")

  raw_write odom "rt/$ns/odom" nav_msgs::msg::dds_::Odometry_ --best-effort \
    --file "$in/odom.cdr" --count 120 --period-ms 50
  local w_odom=$!
  if [[ $sensor == scan ]]; then
    raw_write scan "rt/$ns/scan" sensor_msgs::msg::dds_::LaserScan_ --best-effort \
      --file "$in/scan.cdr" --count 120 --period-ms 50
  else
    raw_write range "rt/$ns/range" sensor_msgs::msg::dds_::Range_ --best-effort \
      "${ranges[@]}" --count 120 --period-ms 50
  fi
  local w_sensor=$!
  # The goal goes 1.5 s after both input streams flow (on a loaded machine the writers may
  # match seconds after they start; a goal before the inputs would see no active state).
  local flowing=0
  for _ in $(seq 200); do
    grep -q "a reader matched after" "$rundir/odom.log" 2>/dev/null &&
      grep -q "a reader matched after" "$rundir/$sensor.log" 2>/dev/null && { flowing=1; break; }
    sleep 0.1
  done
  ((flowing)) || { cat "$rundir/odom.log" "$rundir/$sensor.log"; fail "$name: the inputs matched no reader in 20 s"; }
  sleep 1.5
  raw_write goal "rt/$ns/goal_pose" geometry_msgs::msg::dds_::PoseStamped_ --reliable \
    --file "$in/goal.cdr" --count 1
  local w_goal=$!
  wait "$w_goal" || { cat "$rundir/goal.log"; fail "$name: writing the goal"; }
  sleep 2.5
  raw_write cancel "rt/$ns/goal_pose" geometry_msgs::msg::dds_::PoseStamped_ --reliable \
    --file "$in/cancel.cdr" --count 1
  local w_cancel=$!
  wait "$w_cancel" || { cat "$rundir/cancel.log"; fail "$name: writing the cancel"; }
  wait "$w_odom" || { cat "$rundir/odom.log"; fail "$name: writing odometry"; }
  wait "$w_sensor" || { cat "$rundir/$sensor.log"; fail "$name: writing $sensor"; }
  sleep 2  # the inputs are stale after 0.5 s; a status (2 Hz) reports it

  kill -INT "$daemon"
  local stopped=0
  for _ in $(seq 100); do
    kill -0 "$daemon" 2>/dev/null || { stopped=1; break; }
    sleep 0.1
  done
  ((stopped)) || { cat "$rundir/fuzzynavd.log"; fail "$name: fuzzynavd runs 10 s after SIGINT"; }
  wait "$daemon" || { cat "$rundir/fuzzynavd.log"; fail "$name: fuzzynavd exited non-zero on SIGINT"; }
  wait "$read_cmd" || { cat "$rundir/read-cmd_vel.log"; fail "$name: reading cmd_vel"; }
  wait "$read_diag" || { cat "$rundir/read-diagnostics.log"; fail "$name: reading diagnostics"; }
  local twists diagnostics
  twists=$(find "$rundir/cmd_vel" -name '*.cdr' | wc -l)
  diagnostics=$(find "$rundir/diagnostics" -name '*.cdr' | wc -l)
  echo "ros2_wire: $name: $twists Twist on rt/$ns/cmd_vel and $diagnostics DiagnosticArray on" \
    "rt/diagnostics captured ($((SECONDS - t0)) s)"
  checks+=(--run "$name=$rundir")
  pids=()  # all waited for
}

checks=()
for backend in "${backends[@]}"; do
  for sensor in scan range; do
    run "$backend-$sensor" "$backend" "$sensor"
  done
done

# --- decode and check everything the daemons wrote --------------------------------------------
node "$work/node/check_ros2.mjs" check --inputs "$in" "${checks[@]}" || fail "check_ros2.mjs"
cat <<EOF
ros2_wire: ok ($((SECONDS - t_start)) s). Checked with @foxglove/rosmsg2-serialization and the Jazzy
  definitions of @foxglove/rosmsg-msgs-common (equal to idl/ros2_msgs.idl, struct by struct):
  fuzzynavd (${backends[*]}) took LaserScan (base_scan) or Range (sonar_0..15), Odometry and
  PoseStamped (a goal, then the goal at NaN: a cancel) from a participant of no compiled types;
  every Twist and DiagnosticArray it wrote decodes, re-encodes to the same bytes (padding aside),
  has its fields in range (Twist: linear.y/z and angular.x/y 0), the status keys of kKeys in
  order with values of their types, the level of its state and no sample lost; and the daemon
  drove toward the goal, took the cancel, reported the stopped inputs stale and ended on a stop.
EOF
