#!/usr/bin/env bash
# The multi-host DDS profiles (deploy/dds, docs/multi_host.md) on three network namespaces
# robot / gpu / rig joined by a bridge, each with its own /dev/shm (netns.bash):
#   1. egomi.lan (multicast discovery) discovers across hosts while multicast flows;
#   2. with multicast dropped by nftables, egomi.lan no longer discovers (and the drops are
#      counted): the blocking is real;
#   3. egomi.ds.client through two discovery servers (robot and gpu): samples cross hosts,
#      images too; SIGKILL one server and a participant started afterwards still discovers
#      through the other, and the same the other way round;
#   4. egomi.peers (static unicast peers) discovers across hosts and binds no multicast port;
#   5. processes on one host find each other through their private /dev/shm.
# The profiles file is written by `./egomi dds-profiles` (deploy/dds/commands.bash).
# Usage: discovery_test.sh BIN_DIR SOURCE_DIR. Exit 77 (ctest: skipped) when not root or a
# tool is missing, with the reason.
set -euo pipefail
bin_dir=$(cd "$1" && pwd)
src_dir=$(cd "$2" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

fail() {
  echo "FAILED: $*"
  local f
  for f in "$MH_WORK"/*.log; do [[ -f $f ]] && { echo "--- $(basename "$f")"; tail -n 5 "$f"; }; done
  exit 1
}
source "$here/netns.bash"
mh_require
[[ -x $bin_dir/egomi_test_peer ]] || fail "$bin_dir/egomi_test_peer not built"
command -v fastdds >/dev/null || mh_skip "fastdds missing (Debian package fastdds-tools)"

MH_WORK=$(mktemp -d /tmp/egomi-multihost.XXXXXX)
trap 'mh_cleanup; rm -rf "$MH_WORK"' EXIT
mh_lease_domain
source "$here/profiles.bash"
profiles=$(mh_write_profiles "$src_dir" "$MH_WORK/site.xml")
mh_make_hosts
echo "hosts: robot ${MH_ADDR[robot]}, gpu ${MH_ADDR[gpu]}, rig ${MH_ADDR[rig]} (netns $MH_TAG-*), DDS domain $MH_DOMAIN"

# peer HOST NAME PROFILE publish|check TYPE TOPIC [ARGS...]: egomi_test_peer on HOST.
peer() {
  local host=$1 name=$2 profile=$3 mode=$4 type=$5 topic=$6; shift 6
  mh_spawn "$host" "$name" "$bin_dir/egomi_test_peer" --domain "$MH_DOMAIN" --log-level warn \
    --dds-profiles "$profiles" --dds-profile "$profile" "--$mode" "$type" --topic "$topic" "$@"
}
received() { grep -q '^intact ' "$MH_WORK/$1.log"; }        # NAME: a checker got a good sample
count() { grep -c '^intact ' "$MH_WORK/$1.log" || true; }   # NAME: how many
no_corrupt() { ! grep -q '^corrupt ' "$MH_WORK/$1.log"; }

# ---- 1. egomi.lan with multicast flowing ------------------------------------------------------
peer robot lan_pub egomi.lan publish EeState mh/lan --rate-hz 20; lan_pub=$MH_SPAWNED
peer gpu lan_check egomi.lan check EeState mh/lan; lan_check=$MH_SPAWNED
t0=$SECONDS
mh_wait 30 "egomi.lan: gpu receiving from robot over multicast discovery" received lan_check
lan_s=$((SECONDS - t0))
echo "1. egomi.lan across hosts with multicast: discovered in ${lan_s} s: ok"
mh_stop "$lan_check"; mh_stop "$lan_pub"

# ---- 2. multicast blocked: egomi.lan is cut off -----------------------------------------------
mh_block_multicast
peer robot lan_pub2 egomi.lan publish EeState mh/lan2 --rate-hz 20; lan_pub2=$MH_SPAWNED
peer gpu lan_check2 egomi.lan check EeState mh/lan2; lan_check2=$MH_SPAWNED
# Simple discovery announces at start and then every few seconds; watch for 10 s (and at
# least five times what it took with multicast flowing).
window_s=$((lan_s * 5 > 10 ? lan_s * 5 : 10))
mh_never "$window_s" "egomi.lan discovered across hosts although multicast is blocked" received lan_check2
drops_robot=$(mh_multicast_drops robot); drops_gpu=$(mh_multicast_drops gpu)
((drops_robot > 0 && drops_gpu > 0)) ||
  fail "no multicast packet was dropped (robot $drops_robot, gpu $drops_gpu): the participants did not try multicast"
echo "2. multicast blocked: egomi.lan found nothing in ${window_s} s; nftables dropped $drops_robot (robot) and $drops_gpu (gpu) multicast packets: ok"
mh_stop "$lan_check2"; mh_stop "$lan_pub2"

# ---- 3. two discovery servers -----------------------------------------------------------------
mh_spawn robot ds0 fastdds discovery -i 0 -l "${MH_ADDR[robot]}" -p 11811; ds0=$MH_SPAWNED
mh_spawn gpu ds1 fastdds discovery -i 1 -l "${MH_ADDR[gpu]}" -p 11811; ds1=$MH_SPAWNED
listening() { mh_on "$1" ss -Hlun "sport = :11811" | grep -q ":11811"; }  # binds 0.0.0.0
mh_wait 20 "discovery server 0 listening on ${MH_ADDR[robot]}:11811" listening robot
mh_wait 20 "discovery server 1 listening on ${MH_ADDR[gpu]}:11811" listening gpu

peer robot ds_pub egomi.ds.client publish EeState mh/ds --rate-hz 20
peer rig ds_check egomi.ds.client check EeState mh/ds; ds_check=$MH_SPAWNED
peer gpu ds_check_gpu egomi.ds.client check EeState mh/ds
mh_wait 30 "egomi.ds.client: rig receiving from robot through the discovery servers" received ds_check
mh_wait 30 "egomi.ds.client: gpu receiving from robot through the discovery servers" received ds_check_gpu
peer rig img_pub egomi.ds.client publish ImageVga mh/image --qos image --rate-hz 10
peer gpu img_check egomi.ds.client check ImageVga mh/image --qos image
mh_wait 30 "a VGA image from rig reaching gpu (UDP, data-sharing impossible across hosts)" received img_check
echo "3a. discovery servers: robot -> rig, robot -> gpu, images rig -> gpu: ok"

mh_stop "$ds0" KILL
ds0_killed_s=$SECONDS
before=$(count ds_check)
peer rig ds_late1 egomi.ds.client check EeState mh/ds; ds_late1=$MH_SPAWNED
mh_wait 30 "a participant started after server 0 died discovering through server 1" received ds_late1
more() { (($(count ds_check) > before + 10)); }
mh_wait 10 "the running checker still receiving after server 0 died" more
echo "3b. server 0 (robot) killed: a new participant on rig discovered robot's publisher through server 1; the old one kept receiving: ok"
mh_stop "$ds_late1"

# A server that comes back before its clients' lease on it (20 s, the server's default
# leaseDuration) has run out is taken for the old one: the clients do not announce themselves
# again and it stays empty (docs/multi_host.md). Restart it once the lease is over.
lease_s=20
until ((SECONDS - ds0_killed_s > lease_s + 2)); do sleep 0.5; done
mh_spawn robot ds0b fastdds discovery -i 0 -l "${MH_ADDR[robot]}" -p 11811
mh_wait 20 "discovery server 0 listening again" listening robot
mh_stop "$ds1" KILL
peer rig ds_late2 egomi.ds.client check EeState mh/ds; ds_late2_pid=$MH_SPAWNED
mh_wait 40 "a participant started after server 1 died discovering through the restarted server 0" received ds_late2
echo "3c. server 0 restarted, server 1 (gpu) killed: a new participant on rig discovered through server 0: ok"
for n in ds_check ds_check_gpu img_check ds_late2; do no_corrupt "$n" || fail "$n received corrupt samples"; done

# ---- 4. static peers --------------------------------------------------------------------------
peer robot sp_pub egomi.peers publish EeState mh/peers --rate-hz 20
peer rig sp_check egomi.peers check EeState mh/peers; sp_check=$MH_SPAWNED
mh_wait 30 "egomi.peers: rig receiving from robot through unicast initial peers" received sp_check
multicast_port=$((7400 + 250 * MH_DOMAIN))   # RTPS: PB + DG * domain + d0
for p in "$sp_check" "$ds_late2_pid"; do
  ! mh_on rig ss -Hlunp "sport = :$multicast_port" | grep -q "pid=$p," ||
    fail "a participant on rig (pid $p) listens on the multicast discovery port $multicast_port"
done
echo "4. static peers: robot -> rig; neither an egomi.peers nor an egomi.ds.client participant listens on the multicast port $multicast_port: ok"

# ---- 5. one host: shared memory inside it ----------------------------------------------------
peer robot shm_check egomi.ds.client check EeState mh/ds
mh_wait 30 "a second participant on robot receiving from robot's publisher" received shm_check
segments=$(mh_on robot sh -c 'ls /dev/shm | grep -c "^fastrtps_" || true')
((segments > 0)) || fail "no Fast DDS segment in robot's private /dev/shm"
echo "5. same host: robot's participants share their private /dev/shm ($segments Fast DDS files there): ok"
echo "multi-host discovery test passed"
