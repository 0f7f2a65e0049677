#!/usr/bin/env bash
# Real systemd: boots a debootstrapped Debian 12 with `systemd-nspawn --boot`, installs role
# `demo` (egomi_demo_source) with `./egomi install-systemd`, and checks what the units promise:
# READY=1 makes the unit active, it runs as the `egomi` system user, `fastdds shm clean` runs
# before it, DDS samples reach another process, `kill -9` is restarted (Restart=on-failure), a
# hung process (SIGSTOP) is killed by the watchdog and restarted, and a stop is clean; then the
# arm driver's unit (role robot) gives its control threads SCHED_FIFO with CAP_SYS_NICE alone.
# Usage: nspawn_test.sh BUILD_DIR SOURCE_DIR. Exit 77 (ctest: skipped) only when a
# prerequisite is missing, with the reason; the root file system is cached in BUILD_DIR.
set -euo pipefail
build_dir=$(cd "$1" && pwd)
src_dir=$(cd "$2" && pwd)
unit=egomi_demo_source.service

skip() { echo "SKIPPED: $*"; exit 77; }
fail() {
  echo "FAILED: $*"
  if [[ -n ${leader:-} ]]; then  # what systemd in the container saw
    nsenter -t "$leader" -a -- systemctl status --no-pager -l "$unit" 2>&1 | tail -n 20 || true
    nsenter -t "$leader" -a -- journalctl -b --no-pager -o short-monotonic -u "$unit" 2>&1 | tail -n 40 || true
  fi
  exit 1
}

[[ $(id -u) -eq 0 ]] || skip "systemd-nspawn and debootstrap need root (running as uid $(id -u))"
command -v systemd-nspawn >/dev/null || skip "systemd-nspawn missing (Debian package systemd-container)"
command -v debootstrap >/dev/null || skip "debootstrap missing (Debian package debootstrap)"
command -v nsenter >/dev/null || skip "nsenter missing (Debian package util-linux)"
[[ -x $build_dir/bin/egomi_demo_source ]] || fail "$build_dir/bin/egomi_demo_source not built"

work=$(mktemp -d /tmp/egomi-nspawn-test.XXXXXX)
machine="egomi-test-$$"
nspawn_pid=""
leader=""
cleanup() {
  if [[ -n $nspawn_pid ]] && kill -0 "$nspawn_pid" 2>/dev/null; then
    [[ -n $leader ]] && nsenter -t "$leader" -a -- systemctl poweroff >/dev/null 2>&1 || true
    for _ in $(seq 1 100); do kill -0 "$nspawn_pid" 2>/dev/null || break; sleep 0.2; done
    kill -TERM "$nspawn_pid" 2>/dev/null || true
    for _ in $(seq 1 50); do kill -0 "$nspawn_pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$nspawn_pid" 2>/dev/null || true
    wait "$nspawn_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
  rmdir "/run/systemd/nspawn/propagate/$machine" 2>/dev/null || true
}
trap cleanup EXIT

# wait_for TIMEOUT_S WHAT CMD...: poll CMD every 0.2 s until it succeeds or the time is up.
wait_for() {
  local timeout_s=$1 what=$2; shift 2
  local deadline=$((SECONDS + timeout_s))
  until "$@" >/dev/null 2>&1; do
    ((SECONDS < deadline)) || fail "timed out after ${timeout_s} s waiting for: $what"
    sleep 0.2
  done
}

# 1. The executables, installed like on a host (cmake --install), to find their libraries.
prefix_tmp="$work/prefix"
cmake --install "$build_dir" --prefix "$prefix_tmp" >/dev/null
packages="systemd,systemd-sysv,dbus,fastdds-tools"
libs=$(ldd "$prefix_tmp/bin/egomi_demo_source" "$prefix_tmp/bin/egomi_arm_driver" | awk '$3 ~ /^\// {print $3}' | while read -r lib; do
  dpkg -S "$(readlink -f "$lib")" 2>/dev/null || dpkg -S "$lib" 2>/dev/null || true
done | cut -d: -f1 | sort -u | tr '\n' ',')
packages="$packages,${libs%,}"

# 2. The root file system, cached per package list (debootstrap takes ~2 min, a copy seconds).
cache="$build_dir/deploy_systemd"
mirror=${EGOMI_DEBIAN_MIRROR:-http://deb.debian.org/debian}
mkdir -p "$cache"
if [[ ! -x $cache/rootfs/usr/lib/systemd/systemd || "$(cat "$cache/rootfs.packages" 2>/dev/null)" != "$packages" ]]; then
  echo "debootstrap bookworm ($mirror) into $cache/rootfs with: $packages"
  rm -rf "$cache/rootfs" "$cache/rootfs.new" "$cache/rootfs.packages"
  if ! debootstrap --variant=minbase --include="$packages" bookworm "$cache/rootfs.new" "$mirror" \
      >"$cache/debootstrap.log" 2>&1; then
    tail -n 5 "$cache/debootstrap.log"
    rm -rf "$cache/rootfs.new"
    grep -qiE 'resolve|connect|download|Failed getting release' "$cache/debootstrap.log" &&
      skip "debootstrap cannot reach the Debian mirror $mirror (set EGOMI_DEBIAN_MIRROR)"
    fail "debootstrap failed (log: $cache/debootstrap.log)"
  fi
  mv "$cache/rootfs.new" "$cache/rootfs"
  echo "$packages" > "$cache/rootfs.packages"
fi
root="$work/root"
cp -a --reflink=auto "$cache/rootfs" "$root"

# 3. Install exactly as on a host: executables under /opt/egomi, then install-systemd.
cp -a "$prefix_tmp" "$root/opt/egomi"
"$src_dir/egomi" install-systemd --role demo --root "$root" --prefix /opt/egomi 2>"$work/install.log" ||
  { cat "$work/install.log"; fail "install-systemd --role demo failed"; }

# 4. Boot. --keep-unit and --register=no: no systemd (nor D-Bus) on the host to ask for a
#    scope or a machine registration. --private-network: the container's DDS stays inside.
systemd-nspawn -D "$root" -M "$machine" --boot --register=no --keep-unit --private-network \
  --console=pipe >"$work/nspawn.log" 2>&1 </dev/null &
nspawn_pid=$!
find_leader() {
  leader=$(pgrep -P "$nspawn_pid" -x systemd || true)
  [[ -n $leader ]]
}
wait_for 30 "the container's systemd (PID 1) to start" find_leader
ct() { nsenter -t "$leader" -a -- "$@"; }
booted() { [[ $(ct systemctl is-system-running 2>/dev/null) =~ ^(running|degraded)$ ]]; }
wait_for 120 "the container to finish booting" booted
echo "container booted: systemd $(ct systemctl --version | head -n 1 | awk '{print $2}')"

prop() { ct systemctl show -p "$1" --value "$unit"; }
active() { [[ $(prop ActiveState) == active && $(prop SubState) == running ]]; }
wait_for 60 "$unit active (READY=1 received)" active

# 5. What the unit promises.
pid1=$(prop MainPID)
owner=$(ct stat -c %U "/proc/$pid1")
[[ $owner == egomi ]] || fail "$unit runs as '$owner', not the egomi system user"
uid=$(ct id -u egomi)
((uid < 1000)) || fail "egomi has uid $uid: not a system user (logind's RemoveIPC would apply)"
pre=$(prop ExecStartPre)
[[ $pre == *"/usr/bin/fastdds"* && $pre =~ code=exited\ \;\ status=0[[:space:]] ]] || fail "ExecStartPre (fastdds shm clean) did not succeed: $pre"
[[ $(prop WatchdogUSec) == 3s ]] || fail "WatchdogUSec is $(prop WatchdogUSec), not 3s"
echo "active as user egomi (uid $uid), pid $pid1; fastdds shm clean ran: ok"

samples=$(ct runuser -u egomi -- /opt/egomi/bin/egomi_topic --config /etc/egomi/demo.yaml \
  --log-level warn echo state/ee --duration-s 8 | grep -c '^\[state/ee\]' || true)
((samples >= 5)) || fail "only $samples state/ee samples from the service reached egomi_topic in 8 s"
echo "DDS from the hardened service to another process: $samples state/ee samples in 8 s: ok"

# 6. kill -9: Restart=on-failure brings it back.
ct systemctl kill --kill-who=main --signal=SIGKILL "$unit"  # kill -9 of the main process
restarted_from() { [[ $(prop NRestarts) == "$1" ]] && active && [[ $(prop MainPID) != "$2" ]]; }
wait_for 30 "a restart after kill -9" restarted_from 1 "$pid1"
pid2=$(prop MainPID)
echo "kill -9 of pid $pid1: restarted as pid $pid2: ok"

# 7. A hung process: SIGSTOP stops every thread, the watchdog pings stop, systemd kills it.
stop_s=$SECONDS
ct systemctl kill --kill-who=main --signal=SIGSTOP "$unit"
wait_for 60 "the watchdog to restart the stopped service" restarted_from 2 "$pid2"
elapsed_s=$((SECONDS - stop_s))
((elapsed_s >= 2)) || fail "restarted ${elapsed_s} s after SIGSTOP: faster than WatchdogSec=3s"
ct journalctl -u "$unit" -o cat --no-pager | grep -q 'Watchdog timeout' ||
  fail "no 'Watchdog timeout' in the journal of $unit"
echo "SIGSTOP of pid $pid2: watchdog timeout, restarted as pid $(prop MainPID) after ${elapsed_s} s: ok"

# 8. A stop through egomi.target is clean (exit 0), and no Fast DDS segment is left behind: the
#    killed instances' segments were removed by the next ExecStartPre. (Port files, fastrtps_port*,
#    may stay: a writer re-creates a departed reader's port file; `fastdds shm clean` takes them.)
ct systemctl stop egomi.target
inactive() { [[ $(prop ActiveState) == inactive ]]; }
wait_for 30 "$unit to stop with egomi.target" inactive
[[ $(prop ExecMainStatus) == 0 ]] || fail "$unit exited with status $(prop ExecMainStatus) on stop"
left=$(ct find /dev/shm -name 'fastrtps_*' ! -name 'fastrtps_port*')
[[ -z $left ]] || fail "Fast DDS segments left in /dev/shm after the stop: $left"
echo "stop via egomi.target: exit 0, no Fast DDS segment left in /dev/shm: ok"
# 9. A motor driver under its hardened unit (role robot; only the arm driver is started): it
#    becomes ready on the shipped config's udp: buses (no motors answer), runs as egomi with
#    CAP_SYS_NICE as its only capability, and its control threads got SCHED_FIFO.
"$src_dir/egomi" install-systemd --role robot --root "$root" --prefix /opt/egomi 2>"$work/install-robot.log" ||
  { cat "$work/install-robot.log"; fail "install-systemd --role robot failed"; }
ct systemctl daemon-reload
unit=egomi_arm_driver.service
ct systemctl start --no-block "$unit"
wait_for 60 "$unit active (READY=1 received)" active
pid=$(prop MainPID)
[[ $(ct stat -c %U "/proc/$pid") == egomi ]] || fail "$unit does not run as egomi"
cap_eff=$(ct sed -n 's/^CapEff:[[:space:]]*//p' "/proc/$pid/status")
[[ $cap_eff == 0000000000800000 ]] || fail "$unit has capabilities $cap_eff, expected CAP_SYS_NICE (0000000000800000) only"
fifo=$(ct sh -c "for t in /proc/$pid/task/*; do sed 's/.*) //' \$t/stat | cut -d' ' -f39; done" | grep -cx 1 || true)
((fifo > 0)) || fail "no SCHED_FIFO thread in $unit (CAP_SYS_NICE, LimitRTPRIO)"
echo "arm driver under its unit: active, user egomi, CAP_SYS_NICE only, $fifo SCHED_FIFO control threads: ok"
ct systemctl stop egomi.target
wait_for 30 "$unit to stop with egomi.target" inactive
[[ $(prop ExecMainStatus) == 0 ]] || fail "$unit exited with status $(prop ExecMainStatus) on stop"
echo "real systemd test passed"
