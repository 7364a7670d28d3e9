#!/usr/bin/env bash
# Fast DDS Discovery Server (dds.fastdds_discovery_servers, server/README "Discovery Server"):
# fuzzynavd, fuzzynav-sim and fuzzynav-ctl as CLIENTS of a `fastdds discovery` server on
# 127.0.0.1 find each other through it, and through nothing else.
#  1. The server is not running: the daemon starts, but the robot finds no daemon (fuzzynav-sim
#     gives up after its 10 s discovery wait) and the daemon never hears of the robot.
#  2. The server starts; the same daemon reaches it, a robot episode on
#     config/worlds/open_field.txt reaches its goal, and fuzzynav-ctl (the operator role, the
#     same dds section) shows the daemon's status of the robot.
# Without the key the clients would find each other by the profile's initial peers on loopback
# at once, so step 1 fails if the participants are not clients of the server.
#
# Usage: discovery_server.sh --bin DIR --src DIR --work DIR [--domain D] [--port P]
#   DDS domain D (default 16: ctest discovery_server, tests/support/domain_ids.hpp
#   kDiscoveryServer) and the server's UDP port P on 127.0.0.1 (default 11816). Exits 77,
#   ctest's SKIP, without the fastdds tool (Debian's fastdds-tools: deploy/install-deps.sh).
# Every process started here is stopped on exit.
set -euo pipefail

bin="" src="" work="" domain=16 port=11816
while [[ $# -gt 0 ]]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --src) src=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    *) echo "discovery_server: unknown argument $1" >&2; exit 64 ;;
  esac
done
[[ -n $bin && -n $src && -n $work ]] || { echo "usage: see the header of $0" >&2; exit 64; }
[[ $port =~ ^[0-9]+$ && $port -ge 1024 && $port -le 65535 ]] || { echo "--port 1024..65535" >&2; exit 64; }
rm -rf "$work"
mkdir -p "$work"

pids=()
# shellcheck source=tests/failover/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/../failover/lib.sh"
fail() { echo "discovery_server: FAIL: $*" >&2; exit 1; }
server=""
stop_all() {
  # The server's own process group (setsid below): the fastdds tool and the server it runs.
  [[ -z $server ]] || kill -TERM -- "-$server" 2>/dev/null || true
  cleanup
}
trap stop_all EXIT
trap 'exit 130' INT TERM

command -v fastdds >/dev/null ||
  { echo "discovery_server: SKIP: no fastdds command (apt-get install fastdds-tools)" >&2; exit 77; }
listening() { [[ -n $(ss -Hlun "( sport = :$port )") ]]; }
! listening || fail "UDP port $port is already in use here (--port P)"

dds_section() {
  cat <<EOF
dds:
  backend: fastdds
  domain_id: $domain
  fastdds_profiles: $src/config/qos/fastdds_profiles.xml
  fastdds_discovery_servers: ["127.0.0.1:$port"]
EOF
}
{
  printf 'loop:\n  period_s: 0.05\nplanner:\n  config: %s\n' "$src/config/planner.yaml"
  dds_section
  echo "  participant_name: fuzzynavd-ds"
} >"$work/daemon.yaml"
dds_section >"$work/robot.yaml"
world="$src/config/worlds/open_field.txt"

start_daemon daemon
daemon=$started

echo "discovery_server: 1. no server on 127.0.0.1:$port"
start_robot "$world" "$work/episode1.json"
sim_rc=0
wait "$sim" || sim_rc=$?
if [[ $sim_rc == 0 ]] || ! grep -q "no fuzzynavd discovered" "$work/sim.err"; then
  cat "$work/sim.err" >&2
  fail "without the Discovery Server the robot still found the daemon (fuzzynav-sim exit $sim_rc)"
fi
if grep -q "robot ho_bot: robot appeared" "$work/daemon.log"; then
  fail "without the Discovery Server the daemon still heard the robot"
fi
kill -0 "$daemon" 2>/dev/null || fail "fuzzynavd exited"
echo "discovery_server: no match: $(grep "no fuzzynavd discovered" "$work/sim.err")"

echo "discovery_server: 2. fastdds discovery -i 0 -l 127.0.0.1 -p $port"
setsid fastdds discovery -i 0 -l 127.0.0.1 -p "$port" >"$work/server.log" 2>&1 &
server=$!
for _ in $(seq 100); do
  listening && break
  kill -0 "$server" 2>/dev/null || { cat "$work/server.log" >&2; fail "fastdds discovery exited"; }
  sleep 0.1
done
listening || { cat "$work/server.log" >&2; fail "fastdds discovery not listening on port $port in 10 s"; }
start_robot "$world" "$work/episode2.json"
status=$(timeout 30 "$bin/fuzzynav-ctl" --config "$work/robot.yaml" --timeout 15 status ho_bot \
  --json 2>"$work/ctl.err") || { cat "$work/ctl.err" >&2; fail "fuzzynav-ctl: no status of ho_bot"; }
echo "$status" | jq -s -e 'any(.[]; .service_name == "fuzzynavd-ds")' >/dev/null ||
  fail "fuzzynav-ctl status does not name fuzzynavd-ds: $status"
sim_rc=0
wait "$sim" || sim_rc=$?
if [[ $sim_rc != 0 ]] || ! jq -e '.outcome == "reached"' "$work/episode2.json" >/dev/null; then
  cat "$work/sim.err" "$work/daemon.log" >&2
  fail "through the Discovery Server: fuzzynav-sim exit $sim_rc, outcome $(jq -r .outcome "$work/episode2.json" 2>/dev/null)"
fi
grep -q "robot ho_bot: robot appeared" "$work/daemon.log" || fail "the daemon's log has no robot ho_bot"
stop_pid "$daemon"
echo "discovery_server: through the server: $(jq -c '{outcome, time_s, longest_command_gap_s}' "$work/episode2.json")"
echo "discovery_server: ok"
