#!/usr/bin/env bash
# egomi-guest.sh: run our test binaries inside a QEMU guest that boots Debian's stock
# kernel (which has CAN, unlike some hosts), against a vcan0 interface.
#
#   egomi-guest.sh prepare --cache DIR
#       Download Debian's linux-image package (once), extract an uncompressed vmlinux and
#       the CAN modules, build the base initramfs (busybox + modules + /init), choose KVM
#       or TCG, and boot it once as a self-test. Idempotent and cheap once cached.
#   egomi-guest.sh run --cache DIR [--timeout S] [--memory MB] [--file PATH]... -- CMD [ARG]...
#       Pack CMD (and --file paths, at their host paths) with their libraries (ldd) into a
#       per-run archive, boot the guest, run CMD with EGOMI_REQUIRE_CAN=1 and exit with its
#       exit status. Serial console output goes to stdout.
#
# Exit status: CMD's status (0 = pass); 1 for any harness, QEMU or guest failure (a guest
# that reports nothing is a failure); 77 only when EGOMI_SKIP_QEMU=1 (explicit skip).
# Environment: EGOMI_SKIP_QEMU=1 skip; EGOMI_QEMU_ACCEL=kvm|tcg force the accelerator;
# EGOMI_QEMU_KERNEL_DEB=/path/linux-image-*.deb use that package instead of downloading;
# EGOMI_QEMU_VERBOSE=1 show the kernel's boot messages.
# Design and measured numbers: docs/qemu.md.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
QEMU=qemu-system-x86_64
# Modules the guest loads, in dependency order (modprobe resolves them through the
# modules.dep we generate; the order is for the log). vcan needs can-dev.
GUEST_MODULES=(can-dev vcan can can-raw can-bcm)
# Bump when the layout of the base image changes (part of the cache key).
BASE_FORMAT=1
SKIP_RC=77

say() { printf '[egomi-guest] %s\n' "$*" >&2; }
fail() { printf '[egomi-guest] FAILURE: %s\n' "$*" >&2; exit 1; }

skip_banner() {
  {
    echo "[egomi-guest] ################################################################"
    echo "[egomi-guest] # SKIPPED: QEMU guest test NOT RUN because EGOMI_SKIP_QEMU=1    #"
    echo "[egomi-guest] # (./egomi test --skip-qemu). SocketCAN code was NOT exercised. #"
    echo "[egomi-guest] ################################################################"
  } >&2
}

need_tools() {
  local t missing=()
  for t in "$@"; do command -v "$t" >/dev/null 2>&1 || missing+=("$t"); done
  ((${#missing[@]} == 0)) ||
    fail "missing tools: ${missing[*]} (./egomi setup installs deploy/debian-packages.txt:" \
      "qemu-system-x86 busybox-static cpio kmod xz-utils zstd)"
}

# ---- kernel ------------------------------------------------------------------------------

# Resolve the package behind Debian's linux-image-amd64 metapackage, e.g.
# linux-image-6.1.0-58-amd64. Prints nothing and fails when apt does not know it.
resolve_kernel_pkg() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    awk '$1 == "Depends:" && $2 ~ /^linux-image-[0-9]/ { print $2; found = 1; exit }
         END { exit !found }'
}

# Download the current kernel package into DIR; fails (with apt's output in DIR/apt.log).
download_kernel() {  # DIR
  local dir=$1 pkg
  pkg=$(resolve_kernel_pkg) || { echo "apt-cache cannot resolve linux-image-amd64" >"$dir/apt.log"; return 1; }
  say "downloading Debian's $pkg (apt-get download, ~70 MB, once per build dir)"
  (cd "$dir" && timeout 600 apt-get download "$pkg") >"$dir/apt.log" 2>&1 || return 1
  local debs=("$dir"/linux-image-*.deb)
  [[ -f ${debs[0]} ]]
}

# Uncompressed vmlinux out of a bzImage: find each compression magic the kernel build may
# have used, decompress from there and keep the first result that is an ELF file. (Our own
# extractor: the decompressors complain about the trailing bytes after the stream; the ELF
# check is what counts.)
extract_vmlinux() {  # VMLINUZ OUT
  local in=$1 out=$2 name magic off tool
  local -a specs=(
    "xz|\xfd\x37\x7a\x58\x5a\x00|xz -dc --single-stream"
    "zstd|\x28\xb5\x2f\xfd|zstd -dcq"
    "gzip|\x1f\x8b\x08|gzip -dc"
    "lz4|\x02\x21\x4c\x18|lz4 -dc"
    "bzip2|BZh|bzip2 -dc"
  )
  local spec
  for spec in "${specs[@]}"; do
    IFS='|' read -r name magic tool <<<"$spec"
    command -v "${tool%% *}" >/dev/null 2>&1 || continue
    while read -r off; do
      [[ -n $off ]] || continue
      tail -c "+$((off + 1))" "$in" | $tool >"$out" 2>/dev/null || true
      if [[ $(head -c 4 "$out" | od -An -tx1 | tr -d ' \n') == 7f454c46 ]]; then
        say "vmlinux extracted ($name stream at offset $off, $(($(stat -c %s "$out") / 1048576)) MiB)"
        return 0
      fi
    done < <(LC_ALL=C grep -obUaP "$magic" "$in" | cut -d: -f1 | head -n 8)
  done
  rm -f "$out"
  return 1
}

fetch_kernel() {  # CACHE -> CACHE/kernel/{version,vmlinux,modules/}
  local cache=$1 work deb ver
  need_tools dpkg-deb depmod
  work=$(mktemp -d "$cache/.kernel-tmp.XXXXXX")
  CLEAN_PATHS+=("$work")
  if [[ -n ${EGOMI_QEMU_KERNEL_DEB:-} ]]; then
    deb=$EGOMI_QEMU_KERNEL_DEB
    [[ -f $deb ]] || fail "EGOMI_QEMU_KERNEL_DEB=$deb: no such file"
  else
    need_tools apt-get apt-cache
    if ! download_kernel "$work"; then
      # Stale or missing package lists are the common cause: refresh once where we can.
      if [[ $(id -u) -eq 0 ]]; then
        say "kernel download failed ($(tail -n 1 "$work/apt.log")); running apt-get update, retrying"
        timeout 300 apt-get update -qq >"$work/update.log" 2>&1 || cat "$work/update.log" >&2
      fi
      if ! download_kernel "$work"; then
        cat "$work/apt.log" >&2
        fail "downloading Debian's kernel package (linux-image-amd64) failed: apt cannot reach" \
          "the Debian mirror or has no package lists (run 'apt-get update'). Offline: set" \
          "EGOMI_QEMU_KERNEL_DEB=/path/to/linux-image-*.deb"
      fi
    fi
    local debs=("$work"/linux-image-*.deb)
    deb=${debs[0]}
  fi
  dpkg-deb -x "$deb" "$work/root" || fail "dpkg-deb -x $deb failed"
  local vers=("$work"/root/lib/modules/*)
  ver=$(basename "${vers[0]}")
  [[ -d ${vers[0]} && -f $work/root/boot/vmlinuz-$ver ]] || fail "$deb holds no kernel (boot/vmlinuz-*)"
  mkdir -p "$work/kernel/modules/lib/modules/$ver"
  extract_vmlinux "$work/root/boot/vmlinuz-$ver" "$work/kernel/vmlinux" ||
    fail "could not extract an ELF vmlinux from vmlinuz-$ver (no known compression magic)"
  # Only the modules the guest needs, then modules.dep for them (the package ships none).
  local m src
  for m in "${GUEST_MODULES[@]}"; do
    src=$(find "$work/root/lib/modules/$ver/kernel" -name "$m.ko*" | head -n 1)
    [[ -n $src ]] || fail "module $m not found in $deb"
    mkdir -p "$work/kernel/modules/lib/modules/$ver/$(dirname "${src#"$work/root/lib/modules/$ver/"}")"
    cp "$src" "$work/kernel/modules/lib/modules/$ver/${src#"$work/root/lib/modules/$ver/"}"
  done
  cp "$work/root/lib/modules/$ver"/modules.{builtin,builtin.modinfo,order} \
    "$work/kernel/modules/lib/modules/$ver/"
  depmod -b "$work/kernel/modules" "$ver" || fail "depmod -b failed"
  echo "$ver" >"$work/kernel/version"
  basename "$deb" >"$work/kernel/package"
  rm -rf "$cache/kernel"
  mv "$work/kernel" "$cache/kernel"
  rm -rf "$work"
  say "kernel $ver cached in $cache/kernel"
}

# ---- images ------------------------------------------------------------------------------

base_key() {
  local bb
  bb=$(command -v busybox)
  { echo "format $BASE_FORMAT"; echo "${GUEST_MODULES[*]}"; cat "$HERE/guest-init.sh";
    sha256sum "$bb"; cat "$1/kernel/version"; } | sha256sum | cut -d' ' -f1
}

build_base() {  # CACHE -> CACHE/base.cpio
  local cache=$1 stage bb
  bb=$(command -v busybox)
  ldd "$bb" >/dev/null 2>&1 && fail "$bb is dynamically linked: install busybox-static"
  stage=$(mktemp -d "$cache/.base-tmp.XXXXXX")
  CLEAN_PATHS+=("$stage" "$stage.cpio")
  mkdir -p "$stage"/{bin,sbin,usr/bin,usr/sbin,proc,sys,dev,tmp,run,root,etc,egomi}
  cp "$bb" "$stage/bin/busybox"
  ln -s busybox "$stage/bin/sh"
  cp "$HERE/guest-init.sh" "$stage/init"
  chmod 0755 "$stage/init"
  cp -a "$cache/kernel/modules/lib" "$stage/"
  (cd "$stage" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc -R 0:0 --quiet) \
    >"$stage.cpio" || fail "cpio of the base image failed"
  mv "$stage.cpio" "$cache/base.cpio"
  rm -rf "$stage"
}

# Quote for the guest's POSIX sh (busybox ash): '...' with ' as '\''.
shq() { local s=${1//\'/\'\\\'\'}; printf "'%s'" "$s"; }

add_path() {  # STAGE PATH: copy PATH (file or directory) to the same absolute path in STAGE
  local stage=$1 p=$2
  mkdir -p "$stage$(dirname "$p")"
  cp -a -L "$p" "$stage$p" 2>/dev/null || cp -r -L "$p" "$stage$(dirname "$p")/" ||
    fail "cannot copy $p into the guest image"
}

# The per-run archive: the command (as a script for the guest's sh), environment, the
# binaries at their host paths and every library ldd lists (plus the loader).
build_run_archive() {  # OUT CWD FILE... -- ARGV...
  local out=$1 cwd=$2; shift 2
  local stage files=() argv=() f lib
  stage=$(mktemp -d "$(dirname "$out")/stage.XXXXXX")  # inside RUN_TMP: cleaned on any exit
  mkdir -p "$stage/egomi"
  while [[ $1 != -- ]]; do files+=("$1"); shift; done; shift
  argv=("$@")
  local -A dirs=()
  for f in "${files[@]}"; do
    add_path "$stage" "$f"
    [[ -f $f ]] || continue
    [[ $(head -c 4 "$f" | od -An -tx1 | tr -d ' \n') == 7f454c46 ]] || continue
    local lddout
    lddout=$(ldd "$f" 2>&1) || {
      grep -q 'not a dynamic executable' <<<"$lddout" && continue
      fail "ldd $f: $lddout"
    }
    if grep -q 'not found' <<<"$lddout"; then
      fail "libraries of $f not found on the host: $(grep 'not found' <<<"$lddout" | tr '\n' ' ')"
    fi
    while read -r lib; do
      [[ -n $lib && -e $lib ]] || continue
      [[ -e $stage$lib ]] || add_path "$stage" "$lib"
      dirs[$(dirname "$lib")]=1
    done < <(awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }' <<<"$lddout")
  done
  local ldpath
  ldpath=$(IFS=:; echo "${!dirs[*]}")
  {
    echo "# generated by egomi-guest.sh"
    echo "export EGOMI_REQUIRE_CAN=1"
    # The guest's stdout is the serial console, a tty: no colour codes in ctest's log.
    echo "export GTEST_COLOR=no"
    [[ -n $ldpath ]] && echo "export LD_LIBRARY_PATH=$(shq "$ldpath")"
    # The caller's test knobs travel along (gtest filters, our own EGOMI_* settings).
    local v
    while read -r v; do
      case $v in EGOMI_SKIP_QEMU|EGOMI_QEMU_*|EGOMI_REQUIRE_CAN|EGOMI_BUILD_DIR) continue ;; esac
      echo "export $v=$(shq "${!v}")"
    done < <(compgen -e | grep -E '^(GTEST_|EGOMI_)' || true)
  } >"$stage/egomi/env"
  {
    echo "mkdir -p $(shq "$cwd") && cd $(shq "$cwd")"
    local a line=""
    for a in "${argv[@]}"; do line+="$(shq "$a") "; done
    echo "$line"
  } >"$stage/egomi/cmd"
  (cd "$stage" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc -R 0:0 --quiet) >"$out" ||
    fail "cpio of the run archive failed"
  rm -rf "$stage"
}

# ---- boot --------------------------------------------------------------------------------

QEMU_PID=""
RUN_TMP=""
CLEAN_PATHS=()
cleanup() {
  if [[ -n $QEMU_PID ]] && kill -0 "$QEMU_PID" 2>/dev/null; then
    kill -TERM "$QEMU_PID" 2>/dev/null || true
    sleep 1
    kill -KILL "$QEMU_PID" 2>/dev/null || true
  fi
  [[ -n $RUN_TMP ]] && rm -rf "$RUN_TMP"
  ((${#CLEAN_PATHS[@]} == 0)) || rm -rf "${CLEAN_PATHS[@]}"
  return 0
}
trap cleanup EXIT
trap 'say "interrupted"; exit 1' INT TERM HUP

# Boot the guest with base + run archives; sets GUEST_RC (command's exit status, or empty
# when the guest reported nothing) and GUEST_WHY.
boot() {  # CACHE ACCEL RUN_CPIO TIMEOUT MEMORY
  local cache=$1 accel=$2 runcpio=$3 timeout_s=$4 mem=$5
  local initrd=${runcpio%.cpio}.initrd
  cat "$cache/base.cpio" "$runcpio" >"$initrd"
  # shellcheck disable=SC2054  # the commas are QEMU's
  local -a args=(-nodefaults -no-user-config -M pc -m "$mem" -smp 1
    -display none -monitor none -serial stdio -nic none -no-reboot
    -device isa-debug-exit,iobase=0xf4,iosize=0x04
    -kernel "$cache/kernel/vmlinux" -initrd "$initrd")
  local append="console=ttyS0 panic=-1 rdinit=/init mitigations=off"
  [[ ${EGOMI_QEMU_VERBOSE:-0} == 1 ]] || append+=" quiet loglevel=3"
  if [[ $accel == kvm ]]; then args+=(-accel kvm -cpu host); else args+=(-accel tcg); fi
  local start=$SECONDS rc=0
  timeout -k 5 "$timeout_s" "$QEMU" "${args[@]}" -append "$append" </dev/null &
  QEMU_PID=$!
  wait "$QEMU_PID" || rc=$?
  QEMU_PID=""
  local took=$((SECONDS - start))
  GUEST_RC="" GUEST_WHY=""
  if (( (rc == 124 || rc == 137) && took >= timeout_s )); then
    GUEST_WHY="guest timed out after ${timeout_s} s (QEMU killed)"
  elif ((rc == 0)); then
    GUEST_WHY="guest stopped without reporting a result (crash, panic or poweroff before report)"
  elif ((rc == 1)); then
    GUEST_WHY="QEMU failed (exit 1) before the guest reported"
  elif ((rc % 2 == 1)); then
    GUEST_RC=$(( (rc >> 1) - 1 ))
  else
    GUEST_WHY="QEMU exited with unexpected status $rc"
  fi
  BOOT_SECONDS=$took
}

choose_accel() {  # CACHE -> CACHE/accel
  local cache=$1
  if [[ -n ${EGOMI_QEMU_ACCEL:-} ]]; then
    [[ $EGOMI_QEMU_ACCEL == kvm || $EGOMI_QEMU_ACCEL == tcg ]] ||
      fail "EGOMI_QEMU_ACCEL must be kvm or tcg"
    echo "$EGOMI_QEMU_ACCEL" >"$cache/accel"
    return
  fi
  local accel=tcg why
  if ! grep -qwE 'vmx|svm' /proc/cpuinfo; then
    why="no vmx/svm flag in /proc/cpuinfo"
  elif [[ ! -r /dev/kvm || ! -w /dev/kvm ]]; then
    why="/dev/kvm not usable"
  else
    # KVM only where it really works: a short boot must succeed.
    local probe
    probe=$(mktemp -d "${TMPDIR:-/tmp}/egomi-guest-probe.XXXXXX")
    RUN_TMP=$probe
    build_run_archive "$probe/run.cpio" / -- sh -c 'ip link show vcan0 >/dev/null'
    boot "$cache" kvm "$probe/run.cpio" 20 256 >"$cache/kvm-probe.log" 2>&1
    rm -rf "$probe"; RUN_TMP=""
    if [[ $GUEST_RC == 0 ]]; then accel=kvm; why="KVM probe boot succeeded";
    else why="KVM probe boot failed (${GUEST_WHY:-exit $GUEST_RC}; $cache/kvm-probe.log)"; fi
  fi
  say "accelerator: $accel ($why)"
  echo "$accel" >"$cache/accel"
}

# ---- commands ----------------------------------------------------------------------------

cmd_prepare() {  # CACHE
  local cache=$1
  need_tools "$QEMU" busybox cpio timeout flock
  mkdir -p "$cache"
  exec 9>"$cache/.lock"
  flock -w 900 9 || fail "timed out waiting for $cache/.lock"
  rm -rf "$cache"/.kernel-tmp.* "$cache"/.base-tmp.*  # left by an interrupted prepare
  [[ -f $cache/kernel/vmlinux && -f $cache/kernel/version ]] || fetch_kernel "$cache"
  local key
  key=$(base_key "$cache")
  if [[ ! -f $cache/base.cpio || $(cat "$cache/base.key" 2>/dev/null) != "$key" ]]; then
    rm -f "$cache/base.key" "$cache/accel"
    build_base "$cache"
    choose_accel "$cache"
    # Self-test: the base image boots, loads the modules and brings up vcan0.
    local t
    t=$(mktemp -d "${TMPDIR:-/tmp}/egomi-guest-selftest.XXXXXX")
    RUN_TMP=$t
    # shellcheck disable=SC2016  # expanded by the guest's sh
    build_run_archive "$t/run.cpio" / -- sh -c \
      'ip link show vcan0 && test "$(cat /sys/class/net/vcan0/type)" = 280'  # ARPHRD_CAN
    boot "$cache" "$(cat "$cache/accel")" "$t/run.cpio" 60 256
    rm -rf "$t"; RUN_TMP=""
    [[ $GUEST_RC == 0 ]] || fail "base image self-test boot failed: ${GUEST_WHY:-exit $GUEST_RC}"
    say "base image ready: kernel $(cat "$cache/kernel/version"), $(cat "$cache/accel")," \
      "self-test boot ${BOOT_SECONDS} s"
    echo "$key" >"$cache/base.key"
  fi
  exec 9>&-
}

cmd_run() {
  local cache="" timeout_s=100 mem=512 files=()
  while (($#)); do
    case $1 in
      --cache) cache=$2; shift 2 ;;
      --timeout) timeout_s=$2; shift 2 ;;
      --memory) mem=$2; shift 2 ;;
      --file) files+=("$(realpath -e "$2")") || fail "--file $2: no such path"; shift 2 ;;
      --) shift; break ;;
      *) fail "run: unknown option $1 (usage: run --cache DIR [--timeout S] -- CMD...)" ;;
    esac
  done
  [[ -n $cache ]] || fail "run: --cache DIR is required"
  (($# > 0)) || fail "run: no command given"
  if [[ ${EGOMI_SKIP_QEMU:-0} == 1 ]]; then skip_banner; exit "$SKIP_RC"; fi
  cmd_prepare "$cache"
  local exe=$1
  if [[ $exe == */* ]]; then exe=$(realpath -e "$exe") || fail "$1: no such file";
  else exe=$(command -v "$exe") || fail "$1: not found in PATH"; exe=$(realpath -e "$exe"); fi
  local argv=("$exe" "${@:2}")
  RUN_TMP=$(mktemp -d "${TMPDIR:-/tmp}/egomi-guest.XXXXXX")
  build_run_archive "$RUN_TMP/run.cpio" "$PWD" "$exe" "${files[@]}" -- "${argv[@]}"
  local accel
  accel=$(cat "$cache/accel")
  say "booting kernel $(cat "$cache/kernel/version") ($accel) for: ${argv[*]}"
  boot "$cache" "$accel" "$RUN_TMP/run.cpio" "$timeout_s" "$mem"
  rm -rf "$RUN_TMP"; RUN_TMP=""
  if [[ -z $GUEST_RC ]]; then fail "$GUEST_WHY"; fi
  say "guest command exited $GUEST_RC (boot + run ${BOOT_SECONDS} s, $accel)"
  if ((GUEST_RC == SKIP_RC)); then
    fail "the command exited 77 (skip) inside the guest, where CAN is required: counted as failure"
  fi
  exit "$GUEST_RC"
}

case ${1:-} in
  prepare)
    shift
    [[ ${1:-} == --cache && -n ${2:-} ]] || fail "usage: $0 prepare --cache DIR"
    if [[ ${EGOMI_SKIP_QEMU:-0} == 1 ]]; then skip_banner; exit "$SKIP_RC"; fi
    cmd_prepare "$2" ;;
  run) shift; cmd_run "$@" ;;
  -h|--help|help) sed -n '2,/^set -euo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//' ;;
  *) fail "usage: $0 prepare --cache DIR | run --cache DIR [--timeout S] -- CMD [ARG]..." ;;
esac
