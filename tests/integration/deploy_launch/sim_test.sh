#!/usr/bin/env bash
# The whole simulated robot through the launcher, as `./egomi up --sim` runs it: every unit of
# the shipped `sim` role (deploy/roles/sim.role) with the shipped deploy/config/sim.yaml becomes
# ready; every unit's section passes --check-config; `egomi_status --once` lists every DDS
# service ACTIVE and the live table shows them LOST after the stop; SIGINT stops all of it with
# exit 0, no process left, no Fast DDS file and no gripper pty link left in /dev/shm.
# Usage: sim_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
bin=$(cd "$1/bin" && pwd)
src=$(cd "$2" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source-path=SCRIPTDIR source=launch_helpers.bash
source "$here/launch_helpers.bash"
work=$(mktemp -d /tmp/egomi-launch-sim.XXXXXX)
trap 'cleanup_launchers; rm -rf "$work"' EXIT
lease_domain
lock_dev_shm
# One simulated robot per host (fixed buses, links and ports: docs/deploy.md): other tests that
# start the sim role outside this ctest run take the same lock.
exec {sim_fd}>/tmp/egomi-sim-robot.lock
flock "$sim_fd"
shm_before=$(fastdds_files)
expected="arm_driver camera_svc capture_vr gripper_left gripper_right gripper_sim_left gripper_sim_right ik_svc
motor_sim_arm_left motor_sim_arm_right motor_sim_neck motor_sim_torso neck_driver policy_gateway recorder sparks_svc"

"$bin/egomi_launch" --sim --share "$src/deploy" --domain "$DOMAIN" --log-dir "$work/run" --quiet >"$work/out" 2>&1 &
launcher=$!
launcher_pids+=("$launcher")
if ! wait_up 120 "$work/run" "$launcher"; then
  cat "$work/out"
  fail "the sim role did not come up (within 120 s)"
  exit 1
fi
grep -q "up: 17 processes ready in .* (role sim, domain $DOMAIN)" "$work/out" || fail "no 'up: 17 processes ready' line"
json_get "$work/run" "len(j['units']) == 17 and all(x['state'] == 'ready' for x in j['units'])" ||
  fail "not every unit ready: $(cat "$work/run/launch.json")"

# Every unit's section of sim.yaml passes its executable's --check-config, with the unit's own
# arguments (as launch.json records them; the replay server takes no config).
while IFS= read -r line; do
  read -r -a argv <<<"$line"
  out=$("${argv[@]}" --check-config 2>&1) || fail "sim.yaml fails --check-config for: $line: $out"
done < <(json_get "$work/run" "'\\n'.join(' '.join(x['argv']) for x in j['units'] if 'replay_server' not in x['name'])")

# egomi_status --once as a user runs it: every service ACTIVE (discovery of 16 participants on a
# loaded 2-core machine can take longer than one collection, so up to four).
missing=$expected
for _ in 1 2 3 4; do
  "$bin/egomi_status" --once --domain "$DOMAIN" --config "$src/deploy/config/sim.yaml" \
    --log-level warn >"$work/status.txt" 2>&1 || fail "egomi_status --once failed: $(cat "$work/status.txt")"
  missing=""
  for s in $expected; do
    awk -v s="$s" '$1 == s && $4 == "ACTIVE" {found = 1} END {exit !found}' "$work/status.txt" || missing+=" $s"
  done
  [[ -z $missing ]] && break
done
[[ -z $missing ]] || { cat "$work/status.txt"; fail "egomi_status does not list as ACTIVE:$missing"; }
head -1 "$work/status.txt" | grep -q '^SERVICE  *HOST  *PID  *STATE  *UPTIME' || fail "egomi_status table has no header"
cat "$work/status.txt"

last_table() { awk '/^SERVICE/ {t = ""} {t = t $0 "\n"} END {printf "%s", t}' "$work/live.txt"; }
# The live table (not a tty: one table per second) keeps the services listed as LOST once the
# stack is gone.
"$bin/egomi_status" --domain "$DOMAIN" --stale-s 2 --log-level warn >"$work/live.txt" 2>&1 &
live=$!
wait_for 15 bash -c "[[ \$(grep -c '^SERVICE' '$work/live.txt') -ge 2 ]]" || fail "egomi_status (live) printed fewer than 2 tables"
live_all_active() {  # the live table lists every expected service ACTIVE
  [[ $(printf '%b' "$(last_table)" | awk '$4 == "ACTIVE"' | wc -l) -ge $(wc -w <<<"$expected") ]]
}
wait_for 15 live_all_active || echo "note: the live table did not reach every service within 15 s"

seen_live=$(awk '$4 == "ACTIVE" {print $1}' "$work/live.txt" | sort -u)
[[ -n $seen_live ]] || fail "egomi_status (live) listed no ACTIVE service"

pids=$(launch_pids "$work/run")
kill -INT "$launcher"
rc=0
wait_for 90 bash -c "! kill -0 $launcher 2>/dev/null" || fail "SIGINT did not stop the sim role within 90 s"
wait "$launcher" || rc=$?
[[ $rc == 0 ]] || { tail -30 "$work/out"; fail "SIGINT: expected exit 0, got $rc"; }
grep -q 'stopped cleanly' "$work/out" || fail "no 'stopped cleanly' line"
# shellcheck disable=SC2086
alive $pids && fail "processes left after SIGINT"
[[ -e /dev/shm/egomi-sim-gripper-left || -e /dev/shm/egomi-sim-gripper-right ]] && fail "gripper pty links left in /dev/shm"
last_table_lost() {  # every service the live tool showed ACTIVE is still listed, as LOST
  local last s
  last=$(printf '%b' "$(last_table)")
  for s in $seen_live; do
    awk -v s="$s" '$1 == s && $4 == "LOST" {f = 1} END {exit !f}' <<<"$last" || return 1
  done
}
wait_for 10 last_table_lost || fail "egomi_status (live) does not keep every stopped service listed as LOST: $(printf '%b' "$(last_table)")"
kill -INT "$live"
rc=0
wait_for 10 bash -c "! kill -0 $live 2>/dev/null" || fail "egomi_status did not stop on SIGINT"
wait "$live" || rc=$?
[[ $rc == 0 ]] || fail "egomi_status: exit $rc after SIGINT"

shm_after=$(fastdds_files)
[[ $shm_before == "$shm_after" ]] || fail "Fast DDS files left in /dev/shm: $(comm -13 <(echo "$shm_before") <(echo "$shm_after") | tr '\n' ' ')"

if ((failures > 0)); then echo "$failures check(s) failed"; exit 1; fi
echo "sim role: 17 units ready, 16 services ACTIVE on health, clean stop: ok"
