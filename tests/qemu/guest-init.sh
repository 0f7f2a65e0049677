#!/bin/busybox sh
# /init of the QEMU test guest (see egomi-guest.sh, docs/qemu.md). PID 1, busybox only:
# mount the pseudo file systems, load the CAN modules, bring up vcan0, run /egomi/cmd with
# /egomi/env, and report its exit status to the host through QEMU's isa-debug-exit port
# (0xf4): the byte written is status+1, so QEMU exits with 2*status+3 and a guest that
# reports nothing (QEMU exit 0) or QEMU's own failure (exit 1) can never read as a pass.
/bin/busybox mkdir -p /proc /sys /dev /tmp /run /root /sbin /usr/bin /usr/sbin
/bin/busybox --install -s
export PATH=/sbin:/usr/sbin:/bin:/usr/bin HOME=/root TMPDIR=/tmp
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev

log() { echo "[guest] $*"; }

report() {  # STATUS: 0..126 (larger values are clamped), then power off
  status=$1
  [ "$status" -gt 126 ] && status=126
  byte=$((status + 1))
  # busybox has no outb: /dev/port maps file offset N to I/O port N (0xf4 = 244).
  # shellcheck disable=SC2059  # the format is the octal escape of the byte
  printf "\\$(printf %03o "$byte")" | dd of=/dev/port bs=1 seek=244 count=1 2>/dev/null
  # Only reached if the device is missing: QEMU then exits 0, which the host counts as a
  # failure.
  log "could not write to the isa-debug-exit port"
  poweroff -f
}

setup_failed() { log "SETUP FAILED: $*"; report 125; }

log "kernel $(uname -r), up $(cut -d' ' -f1 /proc/uptime) s"
modprobe -a can-dev vcan can can-raw can-bcm || setup_failed "modprobe of the CAN modules"
ip link set lo up || setup_failed "ip link set lo up"
ip link add dev vcan0 type vcan || setup_failed "ip link add dev vcan0 type vcan"
ip link set vcan0 up || setup_failed "ip link set vcan0 up"
log "modules $(lsmod | awk 'NR > 1 { printf "%s ", $1 }'); vcan0 up"

[ -f /egomi/cmd ] || setup_failed "no /egomi/cmd in the initramfs"
# shellcheck disable=SC1091  # written by egomi-guest.sh into the per-run archive
[ -f /egomi/env ] && . /egomi/env
log "running: $(tail -n 1 /egomi/cmd)"
sh /egomi/cmd
status=$?
log "exit status $status, up $(cut -d' ' -f1 /proc/uptime) s"
report "$status"
