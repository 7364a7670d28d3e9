#!/usr/bin/env bash
# Closed-loop demo over DDS on this machine: starts fuzzynavd and the live view fuzzynav-viz
# (its address printed: open it in a browser, or connect Foxglove), drives the simulated robot
# of fuzzynav-sim --link dds through a demo world, prints the outcome and the daemon's status,
# writes out/demo.svg (and out/demo.json), then stops both (SIGTERM: stop, exit 0).
#   bash deploy/closed-loop-demo.sh [extra fuzzynav-sim run options]
# Environment: BIN (default build/release/bin), WORLD (default config/worlds/corridor_bend.txt),
# CONFIG (default config/fuzzynavd.yaml), VIZ_LISTEN (default 127.0.0.1:8765; "off": no viewer).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BIN:-build/release/bin}
world=${WORLD:-config/worlds/corridor_bend.txt}
config=${CONFIG:-config/fuzzynavd.yaml}
mkdir -p out
log=out/fuzzynavd.log

"$bin/fuzzynavd" --config "$config" >"$log" 2>&1 &
daemon=$!
viz=""
stop_daemon() {
  for p in $viz $daemon; do
    if kill -0 "$p" 2>/dev/null; then
      kill -TERM "$p"
      wait "$p" || true
    fi
  done
}
trap stop_daemon EXIT

for _ in $(seq 100); do  # up to 10 s for the first control cycle
  grep -q "ready: first control cycle" "$log" && break
  kill -0 "$daemon" 2>/dev/null || { echo "demo: fuzzynavd exited:"; cat "$log"; exit 1; }
  sleep 0.1
done
grep -q "ready: first control cycle" "$log" || { echo "demo: fuzzynavd not ready:"; cat "$log"; exit 1; }
echo "demo: fuzzynavd running (pid $daemon, log $log)"

listen=${VIZ_LISTEN:-127.0.0.1:8765}
if [[ $listen != off && -x $bin/fuzzynav-viz ]]; then
  "$bin/fuzzynav-viz" --config "$config" --listen "$listen" >out/fuzzynav-viz.log 2>&1 &
  viz=$!
  for _ in $(seq 50); do
    grep -q "page http://" out/fuzzynav-viz.log && break
    kill -0 "$viz" 2>/dev/null || break
    sleep 0.1
  done
  if grep -q "page http://" out/fuzzynav-viz.log; then
    echo "demo: live view: $(grep -o "page http://[^ ]*" out/fuzzynav-viz.log | cut -d' ' -f2)" \
      "(Foxglove: $(grep -o "ws://[^ ]*" out/fuzzynav-viz.log | head -1))"
  else
    echo "demo: fuzzynav-viz did not start (out/fuzzynav-viz.log): $(tail -1 out/fuzzynav-viz.log)"
    viz=""
  fi
fi

echo "demo: fuzzynav-sim --link dds on $world"
"$bin/fuzzynav-sim" run --world "$world" --link dds --svg out/demo.svg --json out/demo.json "$@"
echo "demo: the daemon's view of the robot:"
"$bin/fuzzynav-ctl" --config "$config" status || true

trap - EXIT
if [[ -n $viz ]]; then
  kill -TERM "$viz"
  wait "$viz" || true
fi
kill -TERM "$daemon"
rc=0
wait "$daemon" || rc=$?
echo "demo: fuzzynavd stopped (exit $rc); picture written to out/demo.svg"
exit "$rc"
