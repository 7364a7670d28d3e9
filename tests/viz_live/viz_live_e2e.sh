#!/usr/bin/env bash
# ctest viz_live (label integration, issue 21): fuzzynav-viz checked by clients nobody here
# wrote, while a simulated episode runs over DDS: fuzzynavd (mode navigator, the shipped
# planner.yaml) drives fuzzynav-sim's robot through config/worlds/cluttered_room.txt, and
# fuzzynav-viz (another process, another vendor when both are built) serves what it sees.
#   1. check_foxglove.mjs: @foxglove/ws-protocol's FoxgloveClient subscribes to every channel
#      and decodes every message (ROS 2 CDR by @foxglove/rosmsg2-serialization from the
#      advertised ros2msg schemas; JSON checked against its advertised JSON schema's required
#      fields), then 50 clients at once, then bad input (malformed JSON, unknown op, unknown
#      channel, a binary frame, an oversized frame) on a raw WebSocket;
#   2. check_page.mjs: Debian's Chromium (puppeteer-core) opens the built-in page, waits for the
#      robot's row and its state, checks that the world canvas changes between two frames and
#      that the page fetched nothing but its own server, and saves a screenshot (WORK_DIR/
#      page.png, the test's artifact).
# DDS domain 193 (tests/support/domain_ids.hpp, kVizLive); the viewer listens on 127.0.0.1 at a
# free port it prints.
#
# Usage: viz_live_e2e.sh SOURCE_DIR BINARY_DIR WORK_DIR [BACKENDS]
#   BINARY_DIR/bin holds fuzzynavd, fuzzynav-sim and fuzzynav-viz; WORK_DIR: the pinned npm
#   packages (`npm ci --offline` from npm's cache when it has them, else `npm ci`; nothing
#   reinstalled while the lock file is unchanged) and the run's files; BACKENDS: the built ones,
#   e.g. fastdds,cyclonedds (the daemon and robot take the first, the viewer the last).
set -euo pipefail
src=$1 bin=$2/bin work=$3
IFS=, read -r -a backends <<<"${4:-fastdds,cyclonedds}"
here=$src/tests/viz_live
domain=193
world=$src/config/worlds/cluttered_room.txt
t_start=$SECONDS

fail() { echo "viz_live: FAIL: $*" >&2; exit 1; }
pids=()
cleanup() {
  for p in "${pids[@]}"; do
    kill -TERM "$p" 2>/dev/null || true
  done
  sleep 0.5
  for p in "${pids[@]}"; do
    kill -KILL "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT

# shellcheck source=../tools/pinned_node.sh
source "$src/tests/tools/pinned_node.sh"
require_node viz_live
chromium=$(command -v chromium || true)
[[ -n $chromium ]] || fail "chromium not found (deploy/install-deps.sh installs Debian's)"
for b in fuzzynavd fuzzynav-sim fuzzynav-viz; do
  [[ -x $bin/$b ]] || fail "$bin/$b is not built"
done

# --- the independent clients, pinned ----------------------------------------------------------
install_pinned viz_live "$here" "$work/node"
echo "viz_live: $("$chromium" --version 2>/dev/null | head -1)"

run=$work/run
rm -rf "$run"
mkdir -p "$run"

# --- configuration: config/fuzzynavd.yaml on domain 193 ----------------------------------------
# Beside links to the rest of config/, so that its relative paths resolve as in the source tree.
cfg=$run/config
mkdir -p "$cfg"
for f in "$src"/config/*; do
  [[ $(basename "$f") == fuzzynavd.yaml ]] || ln -s "$f" "$cfg/"
done
yaml=$cfg/fuzzynavd.yaml
sed -E "s/^( *domain_id:) *[0-9]+/\1 $domain/" "$src/config/fuzzynavd.yaml" >"$yaml"
grep -Eq "^ *domain_id: $domain( |$)" "$yaml" || fail "config/fuzzynavd.yaml: no dds.domain_id"

# wait_for FILE PATTERN SECONDS PID WHAT
wait_for() {
  local file=$1 pattern=$2 seconds=$3 pid=$4 what=$5
  for _ in $(seq $((seconds * 10))); do
    grep -q -- "$pattern" "$file" 2>/dev/null && return 0
    kill -0 "$pid" 2>/dev/null || { cat "$file"; fail "$what exited"; }
    sleep 0.1
  done
  cat "$file"
  fail "$what: no '$pattern' within $seconds s"
}

robot_backend=${backends[0]}
viz_backend=${backends[${#backends[@]} - 1]}
"$bin/fuzzynavd" --config "$yaml" --backend "$robot_backend" >"$run/fuzzynavd.log" 2>&1 &
daemon=$!
pids+=("$daemon")
wait_for "$run/fuzzynavd.log" "ready: first control cycle" 15 "$daemon" fuzzynavd

"$bin/fuzzynav-viz" --config "$yaml" --backend "$viz_backend" --listen 127.0.0.1:0 \
  >"$run/fuzzynav-viz.log" 2>&1 &
viz=$!
pids+=("$viz")
wait_for "$run/fuzzynav-viz.log" "page http://" 15 "$viz" fuzzynav-viz
url=$(grep -o "page http://[^ ]*" "$run/fuzzynav-viz.log" | head -1 | cut -d' ' -f2)
ws=$(grep -o "Foxglove ws://[^ ]*" "$run/fuzzynav-viz.log" | head -1 | cut -d' ' -f2)
echo "viz_live: fuzzynav-viz ($viz_backend) at $url, daemon and robot on $robot_backend"

# The episode (about 30 s of driving in real time): both checks run while the robot drives.
"$bin/fuzzynav-sim" run --world "$world" --link dds --backend "$robot_backend" \
  --daemon-config "$yaml" --robot-id robot1 --seed 1 --json "$run/episode.json" \
  >"$run/sim.log" 2>&1 &
sim=$!
pids+=("$sim")

# Both checks at once, while the robot drives.
node "$work/node/check_foxglove.mjs" --url "$ws" --robot robot1 --timeout-s 60 \
  >"$run/check_foxglove.log" 2>&1 &
check_ws=$!
node "$work/node/check_page.mjs" --url "$url" --robot robot1 --chromium "$chromium" \
  --screenshot "$work/page.png" --timeout-s 60 >"$run/check_page.log" 2>&1 &
check_page=$!
pids+=("$check_ws" "$check_page")
rc_ws=0 rc_page=0
wait "$check_ws" || rc_ws=$?
wait "$check_page" || rc_page=$?
cat "$run/check_foxglove.log" "$run/check_page.log"
if ((rc_ws != 0 || rc_page != 0)); then
  tail -20 "$run/fuzzynav-viz.log"
  fail "client checks: check_foxglove exit $rc_ws, check_page exit $rc_page"
fi

# The episode goes on to its end; the viewer and the daemon then stop cleanly.
if ! wait "$sim"; then
  cat "$run/sim.log"
  fail "fuzzynav-sim failed"
fi
echo "viz_live: episode: $(tail -1 "$run/sim.log")"
kill -TERM "$viz"
wait "$viz" || fail "fuzzynav-viz exited $? on SIGTERM"
kill -TERM "$daemon"
wait "$daemon" || fail "fuzzynavd exited $? on SIGTERM"
pids=()
grep "stopped;" "$run/fuzzynav-viz.log" || fail "fuzzynav-viz printed no statistics"
echo "viz_live: PASS in $((SECONDS - t_start)) s (screenshot $work/page.png)"
