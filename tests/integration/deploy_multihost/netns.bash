# Three simulated hosts for the multi-host tests (sourced by *_test.sh here): network
# namespaces robot, gpu and rig (10.77.0.1/2/3 on 10.77.0.0/24) joined by a bridge that lives
# in a fourth namespace, with multicast dropped by nftables in each host and a private
# /dev/shm per host (shared by that host's processes, invisible to the others), so the only
# way between hosts is unicast UDP over the bridge. Every namespace, process and mount made
# here is removed by mh_cleanup, which the tests run from an EXIT trap.
# Needs root, ip (iproute2), nft (nftables), unshare and nsenter (util-linux).

# shellcheck source=../../support/shell_helpers.bash
source "$(dirname "${BASH_SOURCE[0]}")/../../support/shell_helpers.bash"

MH_HOSTS=(robot gpu rig)
declare -A MH_ADDR=([robot]=10.77.0.1 [gpu]=10.77.0.2 [rig]=10.77.0.3)
declare -A MH_HOLDER=()    # host -> pid of the process that holds its mount namespace
declare -a MH_PIDS=()      # every process started on a host, stopped by mh_cleanup
declare -a MH_NETNS=()     # every namespace made, deleted by mh_cleanup
MH_TAG="egomi-$$"

mh_skip() { echo "SKIPPED: $*"; exit 77; }

# Exits 77 naming what is missing; returns when the test can run.
mh_require() {
  [[ $(id -u) -eq 0 ]] || mh_skip "network namespaces, nftables and tmpfs mounts need root (running as uid $(id -u))"
  local tool package
  for tool in ip:iproute2 nft:nftables unshare:util-linux nsenter:util-linux; do
    package=${tool#*:}; tool=${tool%%:*}
    command -v "$tool" >/dev/null || mh_skip "$tool missing (Debian package $package)"
  done
  ip netns add "$MH_TAG-probe" 2>/dev/null || mh_skip "cannot create a network namespace here (ip netns add failed)"
  ip netns del "$MH_TAG-probe"
}

# The DDS domain id: the first free one of the test range, held (flock) until the test exits,
# like DomainLease in tests/support/dds_harness.hpp.
mh_lease_domain() { egomi_lease_domain MH_DOMAIN || { echo "FAILED: no free DDS domain id in 100..200"; exit 1; }; }

# mh_wait TIMEOUT_S WHAT CMD...: poll CMD every 0.2 s until it succeeds; fail after TIMEOUT_S.
mh_wait() {
  local timeout_s=$1 what=$2; shift 2
  egomi_wait_for "$timeout_s" "$@" || fail "timed out after ${timeout_s} s waiting for: $what"
}

# mh_never TIME_S WHAT CMD...: CMD must keep failing for TIME_S (a bounded negative check).
mh_never() {
  local time_s=$1 what=$2; shift 2
  local deadline=$((SECONDS + time_s))
  while ((SECONDS < deadline)); do
    if "$@" >/dev/null 2>&1; then fail "$what"; fi
    sleep 0.2
  done
}

mh_netns() { echo "$MH_TAG-$1"; }

# The namespaces, the bridge, the addresses, the multicast drop and the private /dev/shm.
mh_make_hosts() {
  local lan host ns
  lan=$(mh_netns lan)
  ip netns add "$lan"; MH_NETNS+=("$lan")
  ip -n "$lan" link set lo up
  ip -n "$lan" link add br0 type bridge
  ip -n "$lan" link set br0 up
  for host in "${MH_HOSTS[@]}"; do
    ns=$(mh_netns "$host")
    ip netns add "$ns"; MH_NETNS+=("$ns")
    ip -n "$ns" link set lo up
    ip -n "$lan" link add "p-$host" type veth peer name eth0 netns "$ns"
    ip -n "$lan" link set "p-$host" master br0 up
    ip -n "$ns" addr add "${MH_ADDR[$host]}/24" dev eth0
    ip -n "$ns" link set eth0 up
    mh_make_holder "$host"
  done
}

# A sleeping process in the host's network namespace with its own mount namespace (a fresh
# tmpfs on /dev/shm) and UTS namespace (host name robot, gpu or rig, which the health topic
# reports): every process of the host joins them (mh_on), so they share memory with each
# other and with no other host. The tmpfs goes away with the last process in it.
mh_make_holder() {  # HOST
  local host=$1 pid_file="$MH_WORK/holder-$1.pid"
  ip netns exec "$(mh_netns "$host")" unshare --mount --uts --propagation private \
    sh -c "echo $host > /proc/sys/kernel/hostname && mount -t tmpfs -o size=1g,mode=1777 tmpfs /dev/shm && echo \$\$ > '$pid_file' && exec sleep infinity" \
    </dev/null >/dev/null 2>"$MH_WORK/holder-$host.err" &
  MH_PIDS+=($!)
  mh_wait 10 "the /dev/shm holder of $host" test -s "$pid_file"
  MH_HOLDER[$host]=$(cat "$pid_file")
}

# mh_on HOST CMD...: run CMD in the host's network, mount and UTS namespaces (foreground).
mh_on() {
  local host=$1; shift
  nsenter -t "${MH_HOLDER[$host]}" -n -m -u -- "$@"
}

# mh_spawn HOST NAME CMD...: start CMD on HOST in the background, output in $MH_WORK/NAME.log,
# as the leader of its own process group (setsid), so that stopping it stops whatever it
# started too; its pid is in MH_SPAWNED and mh_cleanup stops it.
mh_spawn() {
  local host=$1 name=$2; shift 2
  setsid nsenter -t "${MH_HOLDER[$host]}" -n -m -u -- "$@" </dev/null >"$MH_WORK/$name.log" 2>&1 &
  MH_SPAWNED=$!
  MH_PIDS+=("$MH_SPAWNED")
}

# mh_stop PID [SIGNAL]: signal a process started by mh_spawn and its group, and reap it
# (SIGKILL to the group after 10 s). stderr off: no "Killed" job notice from bash.
mh_stop() {
  local pid=$1 signal=${2:-TERM} _
  kill -"$signal" -- "-$pid" || kill -"$signal" "$pid" || return 0
  for _ in $(seq 1 50); do kill -0 "$pid" || break; sleep 0.2; done
  kill -KILL -- "-$pid" || true
  wait "$pid" || true
} 2>/dev/null

# Multicast off between hosts: in every host nftables drops each IPv4 packet to 224.0.0.0/4
# that would leave or enter through eth0 (the link to the bridge), counted so that the test
# can show the drops happened. Multicast on lo stays: the userspace CAN bus of the motor
# simulators (udp: buses, services/can/udp_bus.hpp) is multicast inside one host.
mh_block_multicast() {
  local host
  for host in "${MH_HOSTS[@]}"; do
    ip netns exec "$(mh_netns "$host")" nft -f - <<'NFT'
table ip egomi_no_multicast {
  chain input { type filter hook input priority 0; policy accept; iifname "eth0" ip daddr 224.0.0.0/4 counter drop; }
  chain output { type filter hook output priority 0; policy accept; oifname "eth0" ip daddr 224.0.0.0/4 counter drop; }
}
NFT
  done
}

# The number of multicast packets dropped so far in HOST (input + output).
mh_multicast_drops() {  # HOST
  ip netns exec "$(mh_netns "$1")" nft list table ip egomi_no_multicast |
    awk '/counter packets/ { for (i = 1; i <= NF; i++) if ($i == "packets") n += $(i + 1) } END { print n + 0 }'
}

mh_cleanup() {  # stderr off: no "Killed" job notices
  local pid ns _
  for pid in "${MH_PIDS[@]}"; do kill -TERM -- "-$pid" 2>/dev/null || kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${MH_PIDS[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL -- "-$pid" 2>/dev/null || true
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  for ns in "${MH_NETNS[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
} 2>/dev/null
