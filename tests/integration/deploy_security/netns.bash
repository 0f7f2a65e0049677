# Helpers of the deploy_security tests (sourced): hosts as network namespaces that the test
# creates itself, each with its own private /dev/shm (so no sample can cross through shared
# memory), joined by a bridge in a namespace of its own, addresses 10.77.0.x/24; processes
# started in them and everything torn down by sec_cleanup (call it from an EXIT trap).
# Nothing here touches the host's interfaces or its /dev/shm.

# shellcheck source=../../support/shell_helpers.bash
source "$(dirname "${BASH_SOURCE[0]}")/../../support/shell_helpers.bash"

SEC_TAG="es$$"          # unique per run: namespace names
SEC_BRIDGE_NS=""
declare -a SEC_NETNS=() SEC_PIDS=()
declare -A SEC_HOLDER=()

sec_fail() {
  echo "FAILED: $*"
  local f
  for f in "${SEC_WORK:-/nonexistent}"/*.log; do
    [[ -f $f ]] || continue
    echo "--- ${f##*/} (last 15 lines)"
    tail -n 15 "$f"
  done
  exit 1
}
sec_skip() { echo "SKIPPED: $*"; exit 77; }

# sec_wait_for TIMEOUT_S WHAT CMD...: poll CMD every 0.2 s until it succeeds or time is up.
sec_wait_for() {
  local timeout_s=$1 what=$2
  shift 2
  egomi_wait_for "$timeout_s" "$@" || sec_fail "timed out after ${timeout_s} s waiting for: $what"
}

sec_require_tools() {
  [[ $(id -u) -eq 0 ]] || sec_skip "network namespaces need root (running as uid $(id -u))"
  local t
  for t in ip nsenter unshare flock openssl "$@"; do
    command -v "$t" >/dev/null || sec_skip "$t missing"
  done
}

# A DDS domain id no other test holds: the same flock files as tests/support DomainLease.
sec_lease_domain() { egomi_lease_domain SEC_DOMAIN || sec_fail "no free DDS domain id in [100, 200]"; }

# The switch: a namespace holding only a bridge.
sec_bridge() {
  SEC_BRIDGE_NS="$SEC_TAG-br"
  ip netns add "$SEC_BRIDGE_NS" || sec_fail "ip netns add $SEC_BRIDGE_NS"
  SEC_NETNS+=("$SEC_BRIDGE_NS")
  ip -n "$SEC_BRIDGE_NS" link add br0 type bridge mcast_snooping 0
  ip -n "$SEC_BRIDGE_NS" link set br0 up
}

# sec_host NAME ADDR: a namespace with lo, eth0 (ADDR/24) on the bridge, multicast routed to
# eth0, and a holder process whose mount namespace has a private tmpfs on /dev/shm.
sec_host() {
  local name=$1 addr=$2 ns="$SEC_TAG-$1" port="p${#SEC_NETNS[@]}"
  ip netns add "$ns" || sec_fail "ip netns add $ns"
  SEC_NETNS+=("$ns")
  ip -n "$ns" link set lo up
  ip -n "$ns" link set lo multicast on
  ip -n "$SEC_BRIDGE_NS" link add "$port" type veth peer name eth0 netns "$ns"
  ip -n "$SEC_BRIDGE_NS" link set "$port" master br0 up
  ip -n "$ns" addr add "$addr/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
  ip netns exec "$ns" unshare -m --propagation private \
    sh -c 'mount -t tmpfs -o size=1g,mode=1777 egomi-test-shm /dev/shm && exec sleep 100000' &
  SEC_HOLDER[$name]=$!
  sec_wait_for 10 "private /dev/shm of $name" \
    nsenter -t "${SEC_HOLDER[$name]}" -m -- grep -q '^egomi-test-shm /dev/shm ' /proc/self/mounts
}

# sec_start HOST LOG CMD...: run CMD in HOST's network and mount namespaces, in the background;
# its pid (nsenter execs CMD, so it is CMD's) is in SEC_LAST_PID and cleaned up at exit.
sec_start() {
  local host=$1 log=$2
  shift 2
  nsenter -t "${SEC_HOLDER[$host]}" -m -n -- "$@" >"$SEC_WORK/$log" 2>&1 &
  SEC_LAST_PID=$!
  SEC_PIDS+=("$SEC_LAST_PID")
}

# sec_run HOST CMD...: run CMD there in the foreground.
sec_run() {
  local host=$1
  shift
  nsenter -t "${SEC_HOLDER[$host]}" -m -n -- "$@"
}

# sec_stop PID [TIMEOUT_S]: SIGTERM, then SIGKILL after TIMEOUT_S (default 10); returns the
# process's exit status (137 when it needed SIGKILL).
sec_stop() {
  local pid=$1 timeout_s=${2:-10} i rc=0
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < timeout_s * 10; ++i)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || rc=$?
  return "$rc"
}

sec_alive() { kill -0 "$1" 2>/dev/null; }

# sec_traps: clean up on every exit, also on SIGTERM/SIGINT/SIGHUP (ctest's timeout, Ctrl-C).
sec_traps() {
  trap sec_cleanup EXIT
  trap 'exit 143' TERM INT HUP
}

sec_cleanup() {
  local pid ns
  for pid in "${SEC_PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${SEC_PIDS[@]}"; do sec_stop "$pid" 5 || true; done
  for pid in "${SEC_HOLDER[@]}"; do sec_stop "$pid" 2 || true; done
  for ns in "${SEC_NETNS[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  [[ -n ${SEC_WORK:-} && -d $SEC_WORK ]] && rm -rf "$SEC_WORK"
  return 0
}

# sec_count FILE REGEX: matching lines of FILE (0 when none or no file).
sec_count() {
  local n
  n=$(grep -cE "$2" "$SEC_WORK/$1" 2>/dev/null) || true
  echo "${n:-0}"
}

# ./egomi security ..., as an operator runs it.
sec_egomi_security() { EGOMI_BUILD_DIR=${SEC_BUILD_DIR:-$SEC_SRC/build} "$SEC_SRC/egomi" security "$@"; }
