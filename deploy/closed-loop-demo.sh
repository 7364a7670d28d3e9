#!/usr/bin/env bash
# Closed-loop demo over DDS on this machine: starts fuzzynavd, drives the simulated robot of
# fuzzynav-sim --link dds through a demo world, prints the outcome and the daemon's status,
# writes out/demo.svg (and out/demo.json), then stops the daemon (SIGTERM: stop, exit 0).
#   bash deploy/closed-loop-demo.sh [extra fuzzynav-sim run options]
# Environment: BIN (default build/release/bin), WORLD (default config/worlds/corridor_bend.txt),
# CONFIG (default config/fuzzynavd.yaml).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BIN:-build/release/bin}
world=${WORLD:-config/worlds/corridor_bend.txt}
config=${CONFIG:-config/fuzzynavd.yaml}
mkdir -p out
log=out/fuzzynavd.log

"$bin/fuzzynavd" --config "$config" >"$log" 2>&1 &
daemon=$!
stop_daemon() {
  if kill -0 "$daemon" 2>/dev/null; then
    kill -TERM "$daemon"
    wait "$daemon" || true
  fi
}
trap stop_daemon EXIT

for _ in $(seq 100); do  # up to 10 s for the first control cycle
  grep -q "ready: first control cycle" "$log" && break
  kill -0 "$daemon" 2>/dev/null || { echo "demo: fuzzynavd exited:"; cat "$log"; exit 1; }
  sleep 0.1
done
grep -q "ready: first control cycle" "$log" || { echo "demo: fuzzynavd not ready:"; cat "$log"; exit 1; }
echo "demo: fuzzynavd running (pid $daemon, log $log)"

echo "demo: fuzzynav-sim --link dds on $world"
"$bin/fuzzynav-sim" run --world "$world" --link dds --svg out/demo.svg --json out/demo.json "$@"
echo "demo: the daemon's view of the robot:"
"$bin/fuzzynav-ctl" --config "$config" status || true

trap - EXIT
kill -TERM "$daemon"
rc=0
wait "$daemon" || rc=$?
echo "demo: fuzzynavd stopped (exit $rc); picture written to out/demo.svg"
exit "$rc"
