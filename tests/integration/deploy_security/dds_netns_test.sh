#!/usr/bin/env bash
# DDS Security across hosts: four network namespaces on one bridge (robot 10.77.0.1, gpu .2,
# rig .3, intruder .4), each with a private /dev/shm, files from `./egomi security init`.
# The authorised stack (robot: egomi_arm_driver on three egomi_motor_sim buses; rig:
# egomi_camera_svc with a simulated head camera; gpu: a camera/head reader) runs on profile
# egomi.secure, started one process after another, and intruders on the fourth host (there
# from before the stack), one without credentials (egomi.lan) and one with a self-made CA,
# try to read camera/head and to write joints/arm_left/command and
# system/estop. Checked: the authorised reader gets frames while the intruders get none, the
# driver evaluates no intruder command and ignores the intruder's e-stop while the same
# messages from an authorised writer reach it (counted on its health) and engage the e-stop;
# the intruder host does reach the others over plain DDS (control); a host's role limits what
# it may write (rig cannot create a joint command writer); missing key files stop a service
# instead of falling back to no security, with Fast DDS's reason in their log; the stack
# keeps running, nothing of it in the robot's /dev/shm (egomi.secure is UDP only), and stops
# cleanly.
# Usage: dds_netns_test.sh BIN_DIR SOURCE_DIR. Exit 77 (ctest: skipped) without root or tools.
set -euo pipefail
bin=$(cd "$1" && pwd)
SEC_SRC=$(cd "$2" && pwd)
source "$SEC_SRC/tests/integration/deploy_security/netns.bash"

sec_require_tools
for exe in egomi_motor_sim egomi_arm_driver egomi_camera_svc egomi_topic egomi_test_peer; do
  [[ -x $bin/$exe ]] || sec_fail "$bin/$exe not built"
done
SEC_WORK=$(mktemp -d /tmp/egomi-security-dds.XXXXXX)
sec_traps
sec_lease_domain
domain=$SEC_DOMAIN
echo "domain $domain, work $SEC_WORK"

# 1. Credentials: the deployment's, and an intruder's own CA with the same host names.
sec_egomi_security init --out "$SEC_WORK/sec" --hosts robot,gpu,rig --domain-id "$domain" --days 2 \
  >"$SEC_WORK/init.log" 2>&1 || sec_fail "security init"
sec_egomi_security init --out "$SEC_WORK/forged" --hosts robot,gpu --domain-id "$domain" --days 2 \
  >"$SEC_WORK/init_forged.log" 2>&1 || sec_fail "security init (forged)"
as() {  # IDENTITY_DIR: the environment a service of that host runs with
  echo "EGOMI_DDS_PROFILES=$1/egomi_profiles.xml"
}

# 2. Hosts.
sec_bridge
sec_host robot 10.77.0.1
sec_host gpu 10.77.0.2
sec_host rig 10.77.0.3
sec_host intruder 10.77.0.4

# 3. Configs: the shipped arm driver's (torso and both arms) on this run's own bus ports and
#    the secure profile, at 100 Hz with loose reply deadlines (this test shares two cores with
#    AES-GCM on every packet; the motor timing is checked elsewhere); one small head camera.
bus_port=$((43000 + domain))
sed -e 's/participant_profile: egomi.localhost/participant_profile: egomi.secure/' \
    -e "s/:43113\"/:$bus_port\"/" -e 's/estop_on_publisher_loss: true/estop_on_publisher_loss: false/' \
    -e 's/rate_hz: 250/rate_hz: 100/' -e 's/reply_timeout_s: .*/reply_timeout_s: 0.006/' \
    -e 's/motor_lost_s: .*/motor_lost_s: 1.0/' -e 's/motor_timeout_s: .*/motor_timeout_s: 1.0/' \
    "$SEC_SRC/deploy/config/arm_driver.yaml" >"$SEC_WORK/arm.yaml"
(($(grep -c "participant_profile: egomi.secure\|:$bus_port\"" "$SEC_WORK/arm.yaml") == 4)) ||
  sec_fail "arm.yaml: the shipped config no longer has one profile line and three udp buses on port 43113"
cat >"$SEC_WORK/camera.yaml" <<EOF
common: {dds: {participant_profile: egomi.secure, topic_prefix: egomi/, health_period_s: 0.5}}
camera_svc:
  cameras:
    head: {source: sim, width: 320, height: 240, fps: 5}
EOF
secure=(--domain "$domain" --log-level warn)
plain=(--domain "$domain" --log-level warn --dds-profile egomi.lan)

# 4. The intruders, from before the stack is up until the end of the read and write checks.
sec_start intruder intruder_plain_camera.log "$bin/egomi_topic" "${plain[@]}" echo camera/head
intruder_plain_camera=$SEC_LAST_PID
sec_start intruder intruder_forged_camera.log env "$(as "$SEC_WORK/forged/gpu")" "$bin/egomi_topic" \
  "${secure[@]}" --dds-profile egomi.secure echo camera/head
intruder_forged_camera=$SEC_LAST_PID
command_args=(--publish JointCommand --topic joints/arm_left/command --qos command --rate-hz 50)
estop_args=(--publish EStop --topic system/estop --qos latched --rate-hz 5)
sec_start intruder intruder_plain_command.log "$bin/egomi_test_peer" "${plain[@]}" "${command_args[@]}"
intruder_writers=("$SEC_LAST_PID")
sec_start intruder intruder_forged_command.log env "$(as "$SEC_WORK/forged/robot")" "$bin/egomi_test_peer" \
  "${secure[@]}" --dds-profile egomi.secure "${command_args[@]}"
intruder_writers+=("$SEC_LAST_PID")
sec_start intruder intruder_plain_estop.log "$bin/egomi_test_peer" "${plain[@]}" "${estop_args[@]}"
intruder_writers+=("$SEC_LAST_PID")
sec_start intruder intruder_forged_estop.log env "$(as "$SEC_WORK/forged/robot")" "$bin/egomi_test_peer" \
  "${secure[@]}" --dds-profile egomi.secure "${estop_args[@]}"
intruder_writers+=("$SEC_LAST_PID")
# Control: plain DDS between the rig and the intruder host works (the path is open; only
# security keeps the intruder out).
sec_start rig plain_control_pub.log "$bin/egomi_test_peer" "${plain[@]}" --publish EeState --topic plain/control
sec_start intruder plain_control_check.log "$bin/egomi_test_peer" "${plain[@]}" --check EeState --topic plain/control

for log in intruder_plain_command intruder_forged_command intruder_plain_estop intruder_forged_estop; do
  sec_wait_for 20 "$log publishing" grep -q '^publishing ' "$SEC_WORK/$log.log"
done

# 5. The authorised stack, one process after another, each once the one before it is up (its
#    health seen on robot), as a host should start them under egomi.secure: docs/security.md,
#    "Start order". The robot's echo first (up when it sees its own health), then each motor
#    simulator, the arm driver (ACTIVE), the rig's camera and the gpu's reader.
seen_on_robot() {  # SERVICE PID: a health report of that process reached the robot's echo
  grep -qE "^\[health\] $1@[^ ]* pid=$2 " "$SEC_WORK/robot_echo.log" 2>/dev/null
}
arm_health_has() { grep -E "^\[health\] arm_driver@.*$1" "$SEC_WORK/robot_echo.log" >/dev/null 2>&1; }
sec_start robot robot_echo.log env "$(as "$SEC_WORK/sec/robot")" "$bin/egomi_topic" "${secure[@]}" \
  --dds-profile egomi.secure echo health joints/arm_left/state
sec_wait_for 60 "the robot's echo up (its own health)" seen_on_robot topic_echo "$SEC_LAST_PID"
motor_sims=()
for chain in "11 1:DM6248,2:DM6248,3:DM6248,4:DM6248,5:DM8009,6:DM8009" \
             "12 1:DM8009,2:DM8009,3:DM4340,4:DM4340,5:DM4310,6:DM4310,7:DM4310" \
             "13 1:DM8009,2:DM8009,3:DM4340,4:DM4340,5:DM4310,6:DM4310,7:DM4310"; do
  sec_start robot "motor_sim_${chain%% *}.log" env "$(as "$SEC_WORK/sec/robot")" "$bin/egomi_motor_sim" \
    "${secure[@]}" --dds-profile egomi.secure --bus "udp:239.74.163.${chain%% *}:$bus_port" --motors "${chain#* }"
  motor_sims+=("$SEC_LAST_PID")
  sec_wait_for 60 "motor simulator ${chain%% *}'s health on robot" seen_on_robot motor_sim "$SEC_LAST_PID"
done
sec_start robot arm_driver.log env "$(as "$SEC_WORK/sec/robot")" "$bin/egomi_arm_driver" "${secure[@]}" \
  --config "$SEC_WORK/arm.yaml"
arm_driver=$SEC_LAST_PID
sec_wait_for 60 "arm_driver health on robot" arm_health_has ' ACTIVE '
sec_start rig camera_svc.log env "$(as "$SEC_WORK/sec/rig")" "$bin/egomi_camera_svc" "${secure[@]}" \
  --config "$SEC_WORK/camera.yaml"
camera_svc=$SEC_LAST_PID
sec_wait_for 60 "camera_svc's health on robot" seen_on_robot camera_svc "$camera_svc"
sec_start gpu gpu_camera.log env "$(as "$SEC_WORK/sec/gpu")" "$bin/egomi_topic" "${secure[@]}" \
  --dds-profile egomi.secure echo camera/head
sec_wait_for 60 "the gpu reader's health on robot" seen_on_robot topic_echo "$SEC_LAST_PID"

frames() { sec_count "$1" '^\[camera/head\] seq='; }
frames_at_least() { (($(frames "$1") >= $2)); }
sec_wait_for 90 "the authorised reader on gpu receives 5 camera/head frames" frames_at_least gpu_camera.log 5
sec_wait_for 60 "joint states of the left arm" grep -q '^\[joints/arm_left/state\] seq=' "$SEC_WORK/robot_echo.log"
sec_wait_for 30 "the control: plain DDS from rig reaches the intruder host" \
  grep -q '^intact 20$' "$SEC_WORK/plain_control_check.log"
# The intruders have been at it since before the stack was up; watch on for at least 10 s and
# 10 more authorised frames (ImageHd samples are 2.7 MB, best effort: a loaded machine drops some).
base=$(frames gpu_camera.log)
window_end=$((SECONDS + 10))
sec_wait_for 90 "10 more authorised frames while the intruders run" frames_at_least gpu_camera.log $((base + 10))
while ((SECONDS < window_end)); do sleep 0.5; done
for pid in "$intruder_plain_camera" "$intruder_forged_camera" "${intruder_writers[@]}"; do
  sec_alive "$pid" || sec_fail "an intruder process (pid $pid) died early"
done
for log in intruder_plain_camera intruder_forged_camera; do
  n=$(frames "$log.log")
  ((n == 0)) || sec_fail "$log received $n camera/head frames"
done
if arm_health_has '/target_[a-z_]+=[1-9]'; then
  sec_fail "arm_driver evaluated an intruder's joint command: $(grep -oE -m1 '[a-z_]+/target_[a-z_]+=[1-9][0-9]*' "$SEC_WORK/robot_echo.log")"
fi
if arm_health_has 'e-stop engaged'; then sec_fail "arm_driver took the intruder's e-stop"; fi
echo "ok: intruders read 0 frames (authorised reader: $(frames gpu_camera.log)); no intruder command or e-stop reached the driver"
for pid in "${intruder_writers[@]}"; do sec_stop "$pid" || true; done

# 6. The same messages from an authorised writer (ik_svc's credentials, on another host) do
#    reach the driver: the command is evaluated (the test sample has 6 joints for a 7-joint
#    group, so it is rejected and counted by reason), the e-stop engages.
sec_start gpu authorised_command.log env "$(as "$SEC_WORK/sec/robot")" "$bin/egomi_test_peer" \
  "${secure[@]}" --dds-profile egomi.secure "${command_args[@]}"
sec_wait_for 90 "the driver evaluates the authorised command (arm_left/target_wrong_count on health)" \
  arm_health_has 'arm_left/target_wrong_count=[1-9]'
sec_start gpu authorised_estop.log env "$(as "$SEC_WORK/sec/robot")" "$bin/egomi_test_peer" \
  "${secure[@]}" --dds-profile egomi.secure "${estop_args[@]}"
sec_wait_for 60 "the authorised e-stop engages the driver" arm_health_has 'e-stop engaged'
echo "ok: the authorised command reaches the driver and the authorised e-stop engages it"

# 7. Least privilege: the rig's permissions hold no joint command writer; Fast DDS refuses it.
rc=0
sec_run rig timeout 30 env "$(as "$SEC_WORK/sec/rig")" "$bin/egomi_test_peer" "${secure[@]}" \
  --dds-profile egomi.secure "${command_args[@]}" >"$SEC_WORK/rig_command.log" 2>&1 || rc=$?
((rc == 1)) || sec_fail "rig's joint command writer: exit $rc, expected 1 (refused)"
grep -q "could not create a writer on 'egomi/joints/arm_left/command'" "$SEC_WORK/rig_command.log" ||
  sec_fail "rig's joint command writer: no 'could not create a writer' error"
echo "ok: the rig identity may not write joint commands (refused at writer creation)"

# 8. Missing credentials stop a service; they never fall back to an unsecured participant.
cp -r "$SEC_WORK/sec/gpu" "$SEC_WORK/broken"
rm "$SEC_WORK/broken/key.pem"
sed -i "s|$SEC_WORK/sec/gpu|$SEC_WORK/broken|g" "$SEC_WORK/broken/egomi_profiles.xml"
rc=0
sec_run gpu timeout 30 env "$(as "$SEC_WORK/broken")" "$bin/egomi_topic" "${secure[@]}" \
  --dds-profile egomi.secure echo camera/head >"$SEC_WORK/broken.log" 2>&1 || rc=$?
((rc == 1)) || sec_fail "a participant without its key: exit $rc, expected 1"
grep -q 'could not create the DDS participant' "$SEC_WORK/broken.log" ||
  sec_fail "a participant without its key: no 'could not create the DDS participant' error"
# Fast DDS's own reason, through the service's log (services/dds/fastdds_log.hpp).
grep -qE "error \[topic_echo\] Fast DDS \[SECURITY\] .*$SEC_WORK/broken/key.pem" "$SEC_WORK/broken.log" ||
  sec_fail "a participant without its key: Fast DDS's reason (the key file) is not in its log"
echo "ok: a missing private key stops the service (exit 1), no fallback"

# 9. The stack kept running, and stops cleanly.
base=$(frames gpu_camera.log)
sec_wait_for 60 "frames still flowing to the authorised reader" frames_at_least gpu_camera.log $((base + 3))
for pid in "${motor_sims[@]}" "$arm_driver" "$camera_svc"; do
  sec_alive "$pid" || sec_fail "a stack process (pid $pid) died"
done
# egomi.secure carries nothing over shared memory (docs/security.md, "Start order"): no Fast
# DDS port segment in the robot's private /dev/shm although five secure processes share it.
shm_segments=$(sec_run robot ls /dev/shm | grep -c '^fastrtps_' || true)
((shm_segments == 0)) || sec_fail "egomi.secure used shared memory on robot: $(sec_run robot ls /dev/shm | tr '\n' ' ')"
for pid in "$arm_driver" "$camera_svc" "${motor_sims[@]}"; do
  rc=0
  sec_stop "$pid" 10 || rc=$?
  ((rc == 0)) || sec_fail "stack process $pid exited $rc on SIGTERM"
done
echo "PASSED: deploy_security_dds"
