#!/usr/bin/env bash
# ctest replay_e2e (label replay, issue 20): fuzzynav-sim run --record, then fuzzynav-replay over
# the file: with the recorded configuration (exit 0, bit-identical), with a changed
# planner.yaml (command.turn_slowdown; exit 0, differences reported, --report and --svg
# written), with the shipped rules folder (exit 0, nothing differs), over a file cut after its
# last complete chunk (exit 0, every cycle), and a corrupted, a cut and a missing file (exit 2,
# "FILE: what").
# Usage: replay_e2e.sh SOURCE_DIR WORK_DIR FUZZYNAV_SIM FUZZYNAV_REPLAY
set -euo pipefail
src=$1 work=$2 sim=$3 replay=$4
rm -rf "$work"
mkdir -p "$work/changed"
fail() { echo "replay_e2e: FAIL: $*" >&2; exit 1; }

# expect CODE CMD...: runs CMD, output to $work/out, and checks its exit code.
expect() {
  local want=$1 rc=0
  shift
  timeout 60 "$@" >"$work/out" 2>&1 || rc=$?
  cat "$work/out"
  [[ $rc == "$want" ]] || fail "exit $rc, not $want: $*"
}

expect 0 "$sim" --config "$src/config/sim.yaml" run --world "$src/config/worlds/open_field.txt" \
  --record "$work/run.mcap"
[[ -s $work/run.mcap ]] || fail "no recording written"

expect 0 "$replay" "$work/run.mcap"
grep -q "every command bit-identical" "$work/out" || fail "no bit-identical summary"

cp -r "$src/config/rules" "$work/changed/"
sed -e 's/^\(  turn_slowdown:\).*/\1 0.3/' "$src/config/planner.yaml" >"$work/changed/planner.yaml"
grep -q "^  turn_slowdown: 0.3" "$work/changed/planner.yaml" || fail "planner.yaml not changed"
expect 0 "$replay" "$work/run.mcap" --planner-config "$work/changed/planner.yaml" \
  --report "$work/report.md" --svg "$work/report.svg"
grep -Eq ": [1-9][0-9]* differ, max \|delta linear\| [0-9.e-]+ m/s" "$work/out" ||
  fail "no differences reported with a changed command.turn_slowdown"
grep -q "differing cycles" "$work/report.md" || fail "no Markdown report"
grep -q "<polyline" "$work/report.svg" || fail "no SVG traces"

expect 0 "$replay" "$work/run.mcap" --rules "$src/config/rules"
grep -q ": 0 differ" "$work/out" || fail "the shipped rules should change nothing"

size=$(stat -c %s "$work/run.mcap")
cp "$work/run.mcap" "$work/corrupt.mcap"
printf '\xff\xff\xff\xff\xff\xff\xff\xff' |
  dd of="$work/corrupt.mcap" bs=1 seek=$((size * 3 / 4)) conv=notrunc status=none
expect 2 "$replay" "$work/corrupt.mcap"
grep -q "^$work/corrupt.mcap: " "$work/out" || fail "no 'FILE: what' for the corrupted file"

head -c $((size / 2)) "$work/run.mcap" >"$work/cut.mcap"
expect 2 "$replay" "$work/cut.mcap"
grep -q "^$work/cut.mcap: .*truncated" "$work/out" || fail "no 'FILE: ... truncated' for the cut file"

# Cut where a killed writer leaves it, after the last complete chunk and its message indexes
# (before DataEnd, 13 bytes, at the footer's summary_start): every cycle replays, the summary
# says the file ends early.
summary_start=$(od -An -t u8 -j $((size - 28)) -N 8 "$work/run.mcap" | tr -d ' ')
head -c $((summary_start - 13)) "$work/run.mcap" >"$work/killed.mcap"
expect 0 "$replay" "$work/killed.mcap"
grep -q "every command bit-identical (the file ends early: 1 complete chunk(s)" "$work/out" ||
  fail "the file cut after its chunk should replay with a note"

expect 2 "$replay" "$work/missing.mcap"
echo "replay_e2e: ok"
