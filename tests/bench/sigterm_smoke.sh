#!/usr/bin/env bash
# A stop ends fuzzynav-bench: SIGTERM a few seconds into an e2e run with a fleet row, then the
# tool must exit on its own (status 0, its report printed) within the bound, and leave no
# process of its run (daemon, pong, fleet) behind. Usage: sigterm_smoke.sh BENCH [ARGS...]
set -u
bench=$1
shift
work=$(mktemp -d /tmp/fuzzynav_bench_sigterm.XXXXXX)
trap 'rm -rf "$work"' EXIT
after_s=6   # into the run: whichever path runs then (the log's last lines say which)
bound_s=45  # the tool's own stop watchdog ends it 30 s after the request at the latest
start=$(date +%s)
# --preserve-status: the tool's own exit status, not timeout's; -k: a hung tool is killed (137).
timeout --preserve-status -k "$bound_s" -s TERM "$after_s" "$bench" "$@" --work-dir "$work" \
  >"$work/out.txt" 2>&1
rc=$?
elapsed=$(($(date +%s) - start))
tail -n 5 "$work/out.txt"
left=$(pgrep -f -- "$work" || true)
if [ -n "$left" ]; then
  echo "FAIL: processes of the run still alive after the stop: $left"
  for pid in $left; do kill -KILL "$pid" 2>/dev/null || true; done
  exit 1
fi
if [ "$rc" -ne 0 ]; then
  echo "FAIL: exit status $rc after SIGTERM (137: it had to be killed), ${elapsed} s"
  exit 1
fi
echo "stopped cleanly ${elapsed} s after the start (SIGTERM at ${after_s} s)"
