#!/usr/bin/env bash
# Builds the .deb, extracts it into a temporary root and checks what a systemd install would
# run: the unit's ExecStart, config path and user exist in the package, the unit passes
# `systemd-analyze verify` and scores <= 2.0 in `systemd-analyze security`, and the installed
# daemon with the installed config closes the loop with the installed simulator on loopback.
set -euo pipefail
build=$1
root=$(mktemp -d /tmp/fuzzynav-pkg.XXXXXX)
daemon_pid=""
cleanup() {
  if [[ -n $daemon_pid ]]; then kill -TERM "$daemon_pid" 2>/dev/null || true; wait "$daemon_pid" 2>/dev/null || true; fi
  rm -rf "$root"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cd "$build"
cpack -G DEB -B "$root/pkg" >"$root/cpack.log" 2>&1 || { cat "$root/cpack.log"; fail "cpack"; }
deb=$(ls "$root"/pkg/fuzzynav_*.deb)
echo "package: $(basename "$deb")"
depends=$(dpkg-deb -f "$deb" Depends)
echo "depends: $depends"
for lib in libfastrtps libfuzzylite libyaml-cpp libsystemd0 systemd; do
  [[ $depends == *"$lib"* ]] || fail "Depends lacks $lib"
done
dpkg-deb -x "$deb" "$root/fs"
dpkg-deb -e "$deb" "$root/control"
fs=$root/fs

unit=$fs/usr/lib/systemd/system/fuzzynavd.service
[[ -f $unit ]] || fail "no unit in the package"
exec_start=$(sed -n 's/^ExecStart=//p' "$unit")
binary=${exec_start%% *}
config=$(sed -n 's/.*--config \([^ ]*\).*/\1/p' <<<"$exec_start")
user=$(sed -n 's/^User=//p' "$unit")
[[ -x $fs$binary ]] || fail "ExecStart binary $binary is not in the package"
[[ -f $fs$config ]] || fail "ExecStart config $config is not in the package"
grep -qE "^u ${user} " "$fs/usr/lib/sysusers.d/fuzzynav.conf" || fail "unit user $user not created by sysusers"
grep -qx "$config" "$root/control/conffiles" || fail "$config is not a conffile"
for tool in fuzzynavd fuzzynav-ctl fuzzynav-viz fuzzynav-sim fuzzynav-replay fuzzynav-fis; do
  [[ -x $fs/usr/bin/$tool ]] || fail "$tool missing from the package"
done
echo "unit: ExecStart=$binary --config $config, User=$user: consistent with the package"

# The development PKI script ships too, and works from the installed layout (templates from
# the installed config, output to the folder given).
pki_script=$fs/usr/share/fuzzynav/pki/make-dev-pki.sh
[[ -x $pki_script ]] || fail "make-dev-pki.sh missing from the package"
FUZZYNAV_PKI_TEMPLATES=$fs/etc/fuzzynav/security "$pki_script" "$root/pki" >"$root/pki.log" 2>&1 ||
  { cat "$root/pki.log"; fail "installed make-dev-pki.sh failed"; }
for f in identity_ca.pem fuzzynavd/cert.pem fuzzynavd/permissions.p7s robot1/key.pem governance.p7s; do
  [[ -s $root/pki/$f ]] || { ls -R "$root/pki"; fail "installed make-dev-pki.sh did not write $f"; }
done
echo "pki: installed make-dev-pki.sh wrote a development PKI"

# systemd's own verdicts on the units as packaged. `verify` resolves ExecStart on the host, so
# it checks a copy whose package paths point into the extracted root.
mkdir -p "$root/verify"
for u in fuzzynavd.service fuzzynavd@.service; do
  sed -e "s|$binary|$fs$binary|g" -e "s|/etc/fuzzynav|$fs/etc/fuzzynav|g" \
    "$fs/usr/lib/systemd/system/$u" >"$root/verify/$u"
done
systemd-analyze verify "$root/verify/fuzzynavd.service" "$root/verify/fuzzynavd@.service" \
  >"$root/verify.log" 2>&1 || true
# Without a running systemd, verify may only complain that it cannot reach the bus.
if grep -v -e "^$" -e "connect to bus" -e "Failed to start transient" "$root/verify.log" | grep -q .; then
  cat "$root/verify.log"
  fail "systemd-analyze verify reported problems"
fi
echo "systemd-analyze verify: clean"
for u in fuzzynavd.service fuzzynavd@.service; do
  exposure=$(systemd-analyze security --offline=yes "$fs/usr/lib/systemd/system/$u" 2>/dev/null |
             sed -n 's/.*Overall exposure level for .*: \([0-9.]*\).*/\1/p')
  echo "exposure $u: $exposure"
  awk -v e="$exposure" 'BEGIN { exit !(e != "" && e <= 2.0) }' || fail "exposure of $u is $exposure > 2.0"
done

# The installed daemon, the installed config, the installed simulator: one episode on loopback.
"$fs$binary" --config "$fs$config" --check || fail "installed config does not validate"
"$fs$binary" --config "$fs$config" >"$root/daemon.log" 2>&1 &
daemon_pid=$!
world=$fs/etc/fuzzynav/worlds/open_field.txt
timeout 120 "$fs/usr/bin/fuzzynav-sim" --config "$fs/etc/fuzzynav/sim.yaml" run --world "$world" \
  --link dds --daemon-config "$fs$config" --robot-id pkg-test --json "$root/episode.json" | tee "$root/sim.log" ||
  { cat "$root/daemon.log"; fail "fuzzynav-sim over DDS failed"; }
grep -q '"outcome": *"reached"' "$root/episode.json" || { cat "$root/episode.json" "$root/daemon.log"; fail "episode did not reach the goal"; }
kill -TERM "$daemon_pid"
wait "$daemon_pid" || fail "daemon did not exit 0 on SIGTERM"
daemon_pid=""
echo "PASS: package layout, unit, security exposure and installed closed loop"
