#!/usr/bin/env bash
# The simulated robot split over three hosts (network namespaces, netns.bash) with multicast
# blocked between them and discovery through two discovery servers (robot, gpu):
#   robot: motor and gripper simulators, the three drivers, ik_svc (the hardware is wired here)
#   gpu:   the replay policy server and the policy gateway
#   rig:   the simulated cameras, sparks_svc and the recorder
# Each host's share is started with `egomi_launch --role <its units> --config <sim config with
# the discovery-server profile>`, as `./egomi up --role` would. Checked end to end: camera
# frames from rig and state/ee from robot reach the gateway on gpu (it sends observations
# and receives chunks: its health counts them), target/ee from gpu reaches robot, ik_svc's
# joint commands reach the drivers and state/ee moves; then robot's discovery server is
# killed and `egomi_status --once`, started afterwards on each host, still lists the services
# of all three hosts. Then every launcher stops cleanly.
# Usage: stack_test.sh BIN_DIR SOURCE_DIR. Exit 77 (ctest: skipped) when not root or a tool
# is missing, with the reason.
set -euo pipefail
bin_dir=$(cd "$1" && pwd)
src_dir=$(cd "$2" && pwd)
share_dir="$src_dir/deploy"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

fail() {
  echo "FAILED: $*"
  local f
  for f in "$MH_WORK"/*.log "$MH_WORK"/*/*.log; do
    [[ -f $f ]] && { echo "--- ${f#"$MH_WORK"/}"; tail -n 6 "$f"; }
  done
  exit 1
}
source "$here/netns.bash"
mh_require
command -v fastdds >/dev/null || mh_skip "fastdds missing (Debian package fastdds-tools)"
for exe in egomi_launch egomi_status egomi_topic; do
  [[ -x $bin_dir/$exe ]] || fail "$bin_dir/$exe not built"
done
[[ -f $share_dir/config/sim.yaml ]] || fail "$share_dir/config/sim.yaml missing"

MH_WORK=$(mktemp -d /tmp/egomi-multihost-stack.XXXXXX)
trap 'mh_cleanup; rm -rf "$MH_WORK"' EXIT
mh_lease_domain
source "$here/profiles.bash"
profiles=$(mh_write_profiles "$src_dir" "$MH_WORK/site.xml")
mh_make_hosts
mh_block_multicast
echo "hosts: robot ${MH_ADDR[robot]}, gpu ${MH_ADDR[gpu]}, rig ${MH_ADDR[rig]} (netns $MH_TAG-*), multicast dropped, DDS domain $MH_DOMAIN"

# ---- the discovery servers ----------------------------------------------------------------------
mh_spawn robot ds0 fastdds discovery -i 0 -l "${MH_ADDR[robot]}" -p 11811; ds0=$MH_SPAWNED
mh_spawn gpu ds1 fastdds discovery -i 1 -l "${MH_ADDR[gpu]}" -p 11811
listening() { mh_on "$1" ss -Hlun "sport = :11811" | grep -q ":11811"; }
mh_wait 20 "discovery server 0 on robot" listening robot
mh_wait 20 "discovery server 1 on gpu" listening gpu

# ---- the config of the split: the shipped simulation, discovering through the servers ------------
# Cameras at 15 fps instead of 30 (sparks follows): this machine runs all three hosts on its
# own few cores, and every frame to the gateway crosses the bridge as ~2.7 MB of UDP
# fragments. The recorder's control socket and episodes go to this test's folder (/tmp is
# the machine's, not the simulated host's).
config="$MH_WORK/multihost.yaml"
sed -e "s|^    participant_profile: egomi.localhost\$|    participant_profile: egomi.ds.client\\n    profiles_file: $profiles|" \
    -e 's|\(source: sim, width: [0-9]*, height: [0-9]*, fps: \)30}|\115}|' \
    -e 's|^  rate_hz: 30 |  rate_hz: 15 |' \
    -e "s|^  output_dir: episodes\$|  output_dir: $MH_WORK/episodes\\n  control_socket: $MH_WORK/recorder.sock|" \
    "$share_dir/config/sim.yaml" > "$config"
grep -q '^    participant_profile: egomi.ds.client$' "$config" ||
  fail "could not set common.dds.participant_profile in a copy of $share_dir/config/sim.yaml"
(($(grep -c 'fps: 15}' "$config") == 3)) || fail "could not set the three cameras to 15 fps in $config"
grep -q "^  control_socket: $MH_WORK/recorder.sock\$" "$config" || fail "could not set the recorder's control_socket in $config"
grep -q '^topic_echo:' "$config" || echo 'topic_echo: {}' >> "$config"   # egomi_topic's section

# The units of each host: deploy/roles/robot.role plus the simulators its hardware would be,
# the replay server (standing in for the policy server) with the gateway, the capture side.
cat > "$MH_WORK/robot.role" <<'EOF'
egomi_motor_sim@torso.service
egomi_motor_sim@arm_left.service
egomi_motor_sim@arm_right.service
egomi_motor_sim@neck.service
egomi_gripper_sim@left.service
egomi_gripper_sim@right.service
egomi_arm_driver.service
egomi_neck_driver.service
egomi_gripper_driver@left.service
egomi_gripper_driver@right.service
egomi_ik_svc.service
EOF
printf '%s\n' egomi_replay_server.service egomi_policy_gateway.service > "$MH_WORK/gpu.role"
printf '%s\n' egomi_camera_svc.service egomi_sparks_svc.service egomi_recorder_svc.service > "$MH_WORK/rig.role"

declare -A launcher=()
for host in robot rig gpu; do
  mkdir -p "$MH_WORK/$host"
  mh_spawn "$host" "launch-$host" "$bin_dir/egomi_launch" --role "$MH_WORK/$host.role" \
    --config "$config" --share "$share_dir" --bin-dir "$bin_dir" --domain "$MH_DOMAIN" \
    --quiet --log-dir "$MH_WORK/$host"
  launcher[$host]=$MH_SPAWNED
done
# Up: launch.json says so; a launcher that exits meanwhile (a unit failed) fails at once.
is_up() {
  kill -0 "${launcher[$1]}" 2>/dev/null || fail "egomi_launch on $1 exited during start-up"
  grep -q '"phase": "up"' "$MH_WORK/$1/launch.json" 2>/dev/null
}
t0=$SECONDS
for host in robot rig gpu; do
  deadline=$((SECONDS + 120))
  until is_up "$host"; do
    ((SECONDS < deadline)) || fail "timed out after 120 s waiting for every unit of $host to be ready"
    sleep 0.2
  done
done
echo "1. egomi_launch up on robot (11 units), gpu (2) and rig (3) in $((SECONDS - t0)) s"

# on HOST TOOL ARGS...: an EgoMI tool on HOST with the split's config.
on() {
  local host=$1 tool=$2; shift 2
  mh_on "$host" "$bin_dir/$tool" --config "$config" --domain "$MH_DOMAIN" --log-level warn "$@"
}
# The latest health line of SERVICE seen by `egomi_topic echo health` on HOST.
health_of() {  # HOST SERVICE DURATION_S
  on "$1" egomi_topic echo health --duration-s "$3" | grep "^\[health\] $2@" | tail -n 1 || true
}
# The value of a health error counter NAME in a health line (0 when absent).
counter() {  # LINE NAME
  sed -n "s/.* | $2=\([0-9]*\).*/\1/p" <<<"$1" | head -n 1 | grep . || echo 0
}

# robot's health topic from now on: the drivers' lifecycle, reported in step 3.
mh_spawn robot health-robot "$bin_dir/egomi_topic" --config "$config" --domain "$MH_DOMAIN" \
  --log-level warn echo health

# ---- 2. the gateway on gpu gets images (rig) and state (robot) and the policy answers ---------
gateway_answered() {
  local line; line=$(health_of gpu policy_gateway 2)
  [[ -n $line ]] && (($(counter "$line" chunks_received) > 0))
}
mh_wait 90 "the gateway on gpu receiving chunks (it sends observations only with images from rig and state/ee from robot)" gateway_answered
line=$(health_of gpu policy_gateway 2)
echo "2. gateway on gpu: chunks_received=$(counter "$line" chunks_received) (observations with rig's images and robot's state/ee went to the replay server)"
heads=$(on gpu egomi_topic echo camera/head --duration-s 2 | grep -c '^\[camera/head\]' || true)
((heads > 0)) || fail "no camera/head frame from rig seen on gpu in 2 s"
echo "   camera/head from rig seen on gpu: $heads frames in 2 s"

# ---- 3. target/ee from gpu reaches robot; joint commands reach the drivers; state/ee moves -------
targets=$(on robot egomi_topic echo target/ee --duration-s 2 | grep -c '^\[target/ee\]' || true)
((targets >= 10)) || fail "only $targets target/ee samples from gpu's gateway reached robot in 2 s (25 Hz expected)"
commands=$(on robot egomi_topic echo joints/arm_left/command joints/neck/command --duration-s 2 | grep -c '^\[joints/' || true)
((commands >= 10)) || fail "only $commands joint commands from ik_svc seen on robot in 2 s"
# The simulated motors hold still while damped and move only under applied commands, so
# ik_svc's forward kinematics of the measured joints (state/ee) changing shows the drivers
# applying the commands that gpu's targets turned into.
poses() { on gpu egomi_topic echo state/ee --duration-s 1.5 | grep '^\[state/ee\]' | sed 's/.* L/L/' || true; }
first=$(poses | head -n 1)
moved() { local now; now=$(poses | tail -n 1); [[ -n $now && $now != "$first" ]]; }
[[ -n $first ]] || fail "no state/ee from robot's ik_svc seen on gpu"
mh_wait 20 "state/ee (robot) seen on gpu to change while the policy drives the robot" moved
echo "3. target/ee gpu -> robot: $targets samples in 2 s; ik_svc's joint commands on robot: $commands in 2 s;"
echo "   the drivers apply them: state/ee seen on gpu moves (was $first)"
# The drivers' last lifecycle on the health topic, for the record (a driver reports its worst
# chain; on a busy machine a scheduling stall can latch a chain into ERROR, lost motor).
for d in arm_driver neck_driver; do
  state=$(grep "^\[health\] $d@robot " "$MH_WORK/health-robot.log" | tail -n 1 | awk '{print $4}' || true)
  echo "   $d: ${state:-no health seen}"
done

# ---- 4. robot's discovery server dies; egomi_status on each host still lists every service --------
# Each egomi_status is a participant started after the kill: it can only discover through
# the server on gpu.
mh_stop "$ds0" KILL
# A row of the table: SERVICE HOST PID STATE ...; a service silent for --stale-s shows LOST.
listed() {  # TABLE SERVICE HOST
  awk -v s="$2" -v h="$3" '$1 == s && $2 == h && $4 != "LOST" { found = 1 } END { exit !found }' <<<"$1"
}
for host in robot gpu rig; do
  table=$(on "$host" egomi_status --once --wait-s 3) || fail "egomi_status --once on $host failed: $table"
  for svc in arm_driver:robot neck_driver:robot ik_svc:robot gripper_left:robot gripper_right:robot \
             motor_sim_torso:robot policy_gateway:gpu camera_svc:rig sparks_svc:rig recorder:rig; do
    listed "$table" "${svc%%:*}" "${svc##*:}" ||
      { echo "$table"; fail "egomi_status --once on $host does not list ${svc%%:*} on host ${svc##*:} (or shows it LOST)"; }
  done
done
echo "4. discovery server 0 (robot) killed; egomi_status --once started afterwards on robot, gpu and rig each lists the services of all three hosts; on rig:"
sed 's/^/   /' <<<"$table" | cut -c1-110

# ---- 5. a clean stop of every host -----------------------------------------------------------------
for host in gpu rig robot; do
  pid=${launcher[$host]}
  kill -TERM "$pid"
  stopped() { ! kill -0 "$pid" 2>/dev/null; }
  mh_wait 40 "egomi_launch on $host to stop" stopped
  rc=0; wait "$pid" || rc=$?
  ((rc == 0)) || fail "egomi_launch on $host exited with status $rc on SIGTERM (an unclean stop)"
done
echo "5. every host stopped cleanly (egomi_launch exit 0)"
echo "multi-host stack test passed"
