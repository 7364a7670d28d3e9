#!/usr/bin/env bash
# The system test (ctest label `system`): fuzzynavd.service under a real systemd.
# Builds the .deb (and a newer one for the upgrade), boots systemd in a systemd-nspawn
# container whose root is a throw-away overlay of this machine's root (tmpfs upper layer: the
# host is never written; its installed libraries satisfy the package's dependencies), with a
# private network (loopback only), installs the package with dpkg -i inside, and runs
# system_test_inner.sh there, which checks the unit for real (see its header).
# Exit 0 pass, 1 fail, 77 skip: only where a container cannot boot (not root, no
# systemd-nspawn, no overlayfs, or the boot itself fails), with the reason.
# Usage: system_test.sh BUILD_DIR PROBE_BINARY   (FUZZYNAV_SYSTEST_DEB=FILE: that package, no cpack)
set -euo pipefail
build=$(cd "$1" && pwd)
probe=$2
here=$(cd "$(dirname "$0")" && pwd)
started=$(date +%s)

skip() {
  echo "SKIP: $*"
  exit 77
}
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

work=$build/systest
root=$work/root
nspawn_pid=""

# Stops what this script started, also on failure: the container (SIGTERM = clean halt, then
# SIGKILL after 20 s), then the overlay and its tmpfs.
stop_container() {
  if [[ -n $nspawn_pid ]] && kill -0 "$nspawn_pid" 2>/dev/null; then
    kill -TERM "$nspawn_pid" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$nspawn_pid" 2>/dev/null || break; sleep 0.2; done
    if kill -0 "$nspawn_pid" 2>/dev/null; then
      echo "container did not halt within 20 s: SIGKILL" >&2
      kill -KILL "$nspawn_pid" 2>/dev/null || true
    fi
    wait "$nspawn_pid" 2>/dev/null || true
  fi
  nspawn_pid=""
  rm -f "$work/nspawn.pid"
  for m in "$root" "$work/up"; do
    if mountpoint -q "$m"; then umount "$m" || umount -l "$m" || true; fi
  done
}
trap stop_container EXIT

[[ $(id -u) -eq 0 ]] || skip "not root: systemd-nspawn needs root to boot the container"
command -v systemd-nspawn >/dev/null ||
  skip "systemd-nspawn not installed (Debian package systemd-container; deploy/install-deps.sh installs it)"
[[ -x /lib/systemd/systemd ]] || skip "no systemd on this machine to boot in the container (/lib/systemd/systemd)"
[[ -x $probe ]] || fail "probe $probe not built"

# A previous run killed before its trap (ctest's timeout kills with SIGKILL): stop its
# container, by the pid it recorded, and release its mounts.
if [[ -f $work/nspawn.pid ]]; then
  old=$(cat "$work/nspawn.pid")
  if [[ $old =~ ^[0-9]+$ && -r /proc/$old/cmdline ]] &&
    tr '\0' ' ' <"/proc/$old/cmdline" | grep -q "systemd-nspawn --directory=$root"; then
    echo "stopping the container of a previous run (pid $old)"
    kill -KILL "$old" || true
    sleep 1
  fi
fi
for m in "$root" "$work/up"; do
  if mountpoint -q "$m"; then umount "$m" || umount -l "$m"; fi
done
if mountpoint -q "$root" || mountpoint -q "$work/up"; then fail "$work still has mounts"; fi
rm -rf --one-file-system "$work"
mkdir -p "$work/share" "$work/up" "$root"
share=$work/share

# --- packages: the build's, and a newer one (same files, version +systest1, sim.yaml edited
# by the "maintainer", fuzzynavd.yaml not) ---
if [[ -n ${FUZZYNAV_SYSTEST_DEB:-} ]]; then  # debugging: test this package, skip cpack
  deb=$FUZZYNAV_SYSTEST_DEB
else
  (cd "$build" && cpack -G DEB -B "$work/pkg") >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; fail "cpack"; }
  deb=$(ls "$work"/pkg/fuzzynav_*.deb)
fi
version=$(dpkg-deb -f "$deb" Version)
newer_version="${version}+systest1"
dpkg --compare-versions "$newer_version" gt "$version" || fail "$newer_version is not newer than $version"
dpkg-deb -R "$deb" "$work/newer"
sed -i "s/^Version: .*/Version: $newer_version/" "$work/newer/DEBIAN/control"
echo "# fuzzynav system test: changed by the newer package" >>"$work/newer/etc/fuzzynav/sim.yaml"
if [[ -f $work/newer/DEBIAN/md5sums ]]; then
  (cd "$work/newer" && find . -path ./DEBIAN -prune -o -type f -printf '%P\n' | LC_ALL=C sort |
    xargs md5sum) >"$work/newer/DEBIAN/md5sums"
fi
mkdir -p "$share/old" "$share/new"
dpkg-deb -b "$work/newer" "$share/new/fuzzynav_${newer_version}_amd64.deb" >/dev/null
cp "$deb" "$share/old/"
cp "$probe" "$share/fuzzynav-systest-probe"
cp "$here/system_test_inner.sh" "$share/"
echo "packages: $(basename "$deb"), fuzzynav_${newer_version}_amd64.deb"

# --- the container: an overlay of / (tmpfs upper layer), booted to a small target ---
grep -qw overlay /proc/filesystems || modprobe overlay 2>/dev/null || true
grep -qw overlay /proc/filesystems || skip "no overlayfs in this kernel: no throw-away root to boot"
mount -t tmpfs -o mode=0755,size=4G fuzzynav-systest "$work/up" ||
  skip "cannot mount a tmpfs (no CAP_SYS_ADMIN here?)"
mkdir -p "$work/up/upper" "$work/up/work"
mount -t overlay fuzzynav-systest -o "lowerdir=/,upperdir=$work/up/upper,workdir=$work/up/work" "$root" ||
  skip "cannot mount an overlay of / on $root"
# Own machine id and journal; the target pulls in basic.target only (no host services).
systemd-id128 new >"$root/etc/machine-id"
cat >"$root/etc/systemd/system/fuzzynav-systest.target" <<'EOF'
[Unit]
Description=fuzzynav system test
Requires=basic.target
After=basic.target
AllowIsolate=yes
EOF
# The host's own fuzzynav (if any) must not be what is tested.
rm -f "$root"/etc/systemd/system/*.wants/fuzzynavd*.service

# CAP_IPC_LOCK: without it nspawn's own seccomp filter refuses mlock*/mlockall to the whole
# container (EPERM), which would hide what the unit's filter does.
systemd-nspawn --directory="$root" --machine=fuzzynav-systest --register=no --keep-unit \
  --private-network --capability=CAP_IPC_LOCK --console=passive --bind="$share:/systest" \
  --boot -- systemd.unit=fuzzynav-systest.target systemd.firstboot=off systemd.mask=timers.target \
  </dev/null >"$work/nspawn.log" 2>&1 &
nspawn_pid=$!
echo "$nspawn_pid" >"$work/nspawn.pid"
leader=""
for _ in $(seq 150); do
  leader=$(pgrep -P "$nspawn_pid" -x systemd || true)
  [[ -n $leader ]] && break
  kill -0 "$nspawn_pid" 2>/dev/null || break
  sleep 0.2
done
boot_failed() {
  tail -n 30 "$work/nspawn.log" >&2 || true
  skip "the container did not boot: $*"
}
[[ -n $leader ]] || boot_failed "no systemd in it after 30 s (systemd-nspawn log above)"
in_container() {
  nsenter --target "$leader" --all -- /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin \
    LANG=C.UTF-8 HOME=/root "$@"
}
# PID 1's private bus socket first (systemctl cannot even wait before it exists), then boot-up.
for _ in $(seq 150); do
  in_container test -S /run/systemd/private 2>/dev/null && break
  kill -0 "$nspawn_pid" 2>/dev/null || break
  sleep 0.2
done
state=$(in_container timeout 60 systemctl is-system-running --wait 2>&1 || true)
case $state in
  running) ;;
  degraded) in_container systemctl --failed --no-pager || true ;;
  *) boot_failed "systemctl is-system-running: $state" ;;
esac
echo "container: booted ($state) in $(($(date +%s) - started)) s since the test started"

# From here on the service is what is tested: every problem is a failure.
rc=0
in_container timeout 420 bash /systest/system_test_inner.sh || rc=$?
if ((rc != 0)); then
  echo "--- container journal (last 60 lines) ---" >&2
  in_container journalctl -b --no-pager -n 60 >&2 || true
  ((rc == 124)) && echo "FAIL: system_test_inner.sh exceeded 420 s" >&2
  exit 1
fi
stop_container
echo "system test: $(($(date +%s) - started)) s in all"
