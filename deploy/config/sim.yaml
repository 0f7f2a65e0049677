# sim.yaml: the whole robot in simulation on one host, every section the `sim` role needs in
# one file (`./egomi up --sim` passes it to every unit as ${EGOMI_CONFIG}; installed as
# /etc/egomi/sim.yaml it is the simulators' own config). docs/deploy.md, "Running in the
# foreground", explains the choices. Keep the motor sections in step with arm_driver.yaml and
# neck_driver.yaml (same bus URLs, ids and models) and the driver sections with those files.
#
# Fixed host resources, so one simulated robot per host: the userspace CAN buses (UDP multicast
# groups 239.74.163.10-13 port 43113, loopback only), the gripper pty links
# /dev/shm/egomi-sim-gripper-{left,right} (writable as root and non-root, and the one
# directory systemd's PrivateTmp= does not hide from the driver's unit), the replay server's
# port 8000 and the VR page's 8080/8443 on 127.0.0.1.
common:
  dds:
    participant_profile: egomi.localhost
    topic_prefix: egomi/
    health_period_s: 1.0

# ---- hardware simulators --------------------------------------------------------------------
# Each simulated joint starts at its driver's home_rad (initial_position_rad, motor frame = joint
# frame here: no direction or offset), so the drivers' homing is immediate. The homes are the
# robot's nominal posture (ik_svc/robot/egomi_scene.yaml q_nominal_rad): the neck's zero pose
# would sit on the lower limits of neck_1 and neck_2, the arms' is singular (hanging straight).
motor_sim_torso:      # arm_driver.chains.torso
  bus: "udp:239.74.163.11:43113"
  motors: "1:DM6248,2:DM6248,3:DM6248,4:DM6248,5:DM8009,6:DM8009"
  initial_position_rad: [0, 0, 0, 0, 0, 0]
  bitrate: 1000000
motor_sim_arm_left:   # arm_driver.chains.arm_left
  bus: "udp:239.74.163.12:43113"
  motors: "1:DM8009,2:DM8009,3:DM4340,4:DM4340,5:DM4310,6:DM4310,7:DM4310"
  initial_position_rad: [0, 0, 0, -1.5708, 0, 0, 0]   # elbow bent: the arm's home
  bitrate: 1000000
motor_sim_arm_right:  # arm_driver.chains.arm_right
  bus: "udp:239.74.163.13:43113"
  motors: "1:DM8009,2:DM8009,3:DM4340,4:DM4340,5:DM4310,6:DM4310,7:DM4310"
  initial_position_rad: [0, 0, 0, -1.5708, 0, 0, 0]   # elbow bent: the arm's home
  bitrate: 1000000
motor_sim_neck:       # neck_driver.chains.neck (the YAM: 3 x DM4340, 3 x DM4310)
  bus: "udp:239.74.163.10:43113"
  motors: "1:DM4340,2:DM4340,3:DM4340,4:DM4310,5:DM4310,6:DM4310"
  initial_position_rad: [0, 2.2, 0.9, -0.271, 0, 0]   # neck_driver's home_rad (q_nom)
  bitrate: 1000000

gripper_sim_left:
  link: /dev/shm/egomi-sim-gripper-left
gripper_sim_right:
  link: /dev/shm/egomi-sim-gripper-right

# ---- drivers --------------------------------------------------------------------------------
# As arm_driver.yaml / neck_driver.yaml except motor_lost_s and motor_timeout_s (0.05 s on the
# robot): here the simulators, drivers and cameras share a laptop's cores with no real-time
# priority, and a 50 ms scheduling stall of a simulator or a driver thread would put a chain
# into ERROR (lost motor) or make the simulated motor's TIMEOUT register damp it. 0.5 s keeps
# the fault detection while tolerating a busy machine.
arm_driver:
  estop_on_publisher_loss: true
  chains:
    torso:
      bus: "udp:239.74.163.11:43113"
      rate_hz: 250
      command_timeout_s: 0.1
      reply_timeout_s: 0.003
      motor_lost_s: 0.5          # sim: see the note above arm_driver
      limit_margin_rad: 0.1
      motor_timeout_s: 0.5
      stop_damping_s: 0.2
      homing_velocity_rad_s: 0.3   # after enable, to every joint's home_rad (docs/motor_drivers.md)
      home_tolerance_rad: 0.02
      joints:
        - {name: torso_0, id: 1, model: DM6248, min_rad: -0.261799388, max_rad: 0.261799388,
           kp_Nm_per_rad: 100, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: torso_1, id: 2, model: DM6248, min_rad: -0.523598776, max_rad: 1.570796327,
           kp_Nm_per_rad: 100, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: torso_2, id: 3, model: DM6248, min_rad: -2.617993878, max_rad: 1.570796327,
           kp_Nm_per_rad: 100, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: torso_3, id: 4, model: DM6248, min_rad: -0.785398163, max_rad: 1.570796327,
           kp_Nm_per_rad: 100, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: torso_4, id: 5, model: DM8009, min_rad: -0.523598776, max_rad: 0.523598776,
           kp_Nm_per_rad: 100, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: torso_5, id: 6, model: DM8009, min_rad: -2.35619449, max_rad: 2.35619449,
           kp_Nm_per_rad: 100, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
    arm_left:
      bus: "udp:239.74.163.12:43113"
      rate_hz: 250
      command_timeout_s: 0.1
      reply_timeout_s: 0.003
      motor_lost_s: 0.5          # sim: see the note above arm_driver
      limit_margin_rad: 0.1
      motor_timeout_s: 0.5
      stop_damping_s: 0.2
      homing_velocity_rad_s: 0.3   # after enable, to every joint's home_rad (docs/motor_drivers.md)
      home_tolerance_rad: 0.02
      joints:
        - {name: left_arm_0, id: 1, model: DM8009, min_rad: -3.141592654, max_rad: 3.141592654,
           kp_Nm_per_rad: 60, kd_Nm_s_per_rad: 3, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: left_arm_1, id: 2, model: DM8009, min_rad: -0.017453293, max_rad: 3.141592654,
           kp_Nm_per_rad: 60, kd_Nm_s_per_rad: 3, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: left_arm_2, id: 3, model: DM4340, min_rad: -3.141592654, max_rad: 3.141592654,
           kp_Nm_per_rad: 40, kd_Nm_s_per_rad: 2, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: left_arm_3, id: 4, model: DM4340, min_rad: -2.617993878, max_rad: 0.017453293,
           kp_Nm_per_rad: 40, kd_Nm_s_per_rad: 2, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: -1.5708}
        - {name: left_arm_4, id: 5, model: DM4310, min_rad: -3.141592654, max_rad: 3.141592654,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: left_arm_5, id: 6, model: DM4310, min_rad: -1.570796327, max_rad: 1.919862177,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: left_arm_6, id: 7, model: DM4310, min_rad: -2.70526034, max_rad: 2.70526034,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
    arm_right:
      bus: "udp:239.74.163.13:43113"
      rate_hz: 250
      command_timeout_s: 0.1
      reply_timeout_s: 0.003
      motor_lost_s: 0.5          # sim: see the note above arm_driver
      limit_margin_rad: 0.1
      motor_timeout_s: 0.5
      stop_damping_s: 0.2
      homing_velocity_rad_s: 0.3   # after enable, to every joint's home_rad (docs/motor_drivers.md)
      home_tolerance_rad: 0.02
      joints:
        - {name: right_arm_0, id: 1, model: DM8009, min_rad: -3.141592654, max_rad: 3.141592654,
           kp_Nm_per_rad: 60, kd_Nm_s_per_rad: 3, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: right_arm_1, id: 2, model: DM8009, min_rad: -3.141592654, max_rad: 0.017453293,
           kp_Nm_per_rad: 60, kd_Nm_s_per_rad: 3, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: right_arm_2, id: 3, model: DM4340, min_rad: -3.141592654, max_rad: 3.141592654,
           kp_Nm_per_rad: 40, kd_Nm_s_per_rad: 2, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: right_arm_3, id: 4, model: DM4340, min_rad: -2.617993878, max_rad: 0.017453293,
           kp_Nm_per_rad: 40, kd_Nm_s_per_rad: 2, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: -1.5708}
        - {name: right_arm_4, id: 5, model: DM4310, min_rad: -3.141592654, max_rad: 3.141592654,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: right_arm_5, id: 6, model: DM4310, min_rad: -1.570796327, max_rad: 1.919862177,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}
        - {name: right_arm_6, id: 7, model: DM4310, min_rad: -2.70526034, max_rad: 2.70526034,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1, max_velocity_rad_s: 2.0,
           max_acceleration_rad_s2: 10.0, max_torque_Nm: 0.0, home_rad: 0}

neck_driver:
  estop_on_publisher_loss: true
  chains:
    neck:
      bus: "udp:239.74.163.10:43113"
      rate_hz: 250
      command_timeout_s: 0.1
      reply_timeout_s: 0.003
      motor_lost_s: 0.5          # sim: see the note above arm_driver
      limit_margin_rad: 0.1
      motor_timeout_s: 0.5
      stop_damping_s: 0.2
      homing_velocity_rad_s: 0.3   # after enable, to every joint's home_rad (docs/motor_drivers.md)
      home_tolerance_rad: 0.02
      joints:
        - {name: neck_0, id: 1, model: DM4340, min_rad: -2.61799, max_rad: 3.14159,
           kp_Nm_per_rad: 80, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 3.0,
           max_acceleration_rad_s2: 40.0, max_torque_Nm: 5.0, home_rad: 0}
        - {name: neck_1, id: 2, model: DM4340, min_rad: 0, max_rad: 3.66519,
           kp_Nm_per_rad: 80, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 3.0,
           max_acceleration_rad_s2: 40.0, max_torque_Nm: 12.0, home_rad: 2.2}
        - {name: neck_2, id: 3, model: DM4340, min_rad: 0, max_rad: 3.14159,
           kp_Nm_per_rad: 80, kd_Nm_s_per_rad: 5, max_velocity_rad_s: 3.0,
           max_acceleration_rad_s2: 40.0, max_torque_Nm: 7.0, home_rad: 0.9}
        - {name: neck_3, id: 4, model: DM4310, min_rad: -1.69297, max_rad: 1.5708,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1.5, max_velocity_rad_s: 3.0,
           max_acceleration_rad_s2: 40.0, max_torque_Nm: 2.0, home_rad: -0.271}
        - {name: neck_4, id: 5, model: DM4310, min_rad: -1.5708, max_rad: 1.5708,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1.5, max_velocity_rad_s: 3.0,
           max_acceleration_rad_s2: 40.0, max_torque_Nm: 2.0, home_rad: 0}
        - {name: neck_5, id: 6, model: DM4310, min_rad: -2.0944, max_rad: 2.0944,
           kp_Nm_per_rad: 10, kd_Nm_s_per_rad: 1.5, max_velocity_rad_s: 3.0,
           max_acceleration_rad_s2: 40.0, max_torque_Nm: 2.0, home_rad: 0}

gripper_left:
  side: left
  device: /dev/shm/egomi-sim-gripper-left
gripper_right:
  side: right
  device: /dev/shm/egomi-sim-gripper-right

# ---- control and policy ---------------------------------------------------------------------
ik_svc:
  head:
    # The head solver builds on the measured torso, not on the body solver's newest torso
    # solution: the drivers trail that solution by a period or two, and the neck solved for a
    # torso where it is not yet tilts the head (measured here: head rotation error p95 9 deg
    # and 18 % of head solves saturated with `solution`, 6 deg and 7 % with `measured`).
    torso_source: measured

sparks_svc:
  selection:
    lookback_L: 100            # steps (head frames, 30 Hz): 3.3 s of candidates
    keyframes_K: 4             # FIFO memory size (<= 8, idl/Sparks.idl)
    fov_deg: 90                # head camera horizontal FOV (capture_svc's simulated head: 90)
    alpha: 0.25                # angular diversity threshold alpha * FOV = 22.5 deg
    delta_m: 0.10              # translational diversity threshold
    w_novelty: 1.0             # phi: viewpoint novelty
    w_recency: 0.5             # psi: recency
    w_smoothness: 0.5          # rho: motion smoothness
    smoothness_scale_rad: 0.02 # rho = exp(-omega / 0.02 rad per step) (0.6 rad/s at 30 Hz)
  rot6d_layout: columns        # of state/ee
  keyframe_max_width_px: 320   # keyframes fit 320x240 (1280x720 -> 320x180)
  keyframe_max_height_px: 240
  max_pose_skew_s: 0.02        # a frame takes the state/ee sample nearest its stamp
  rate_hz: 30                  # head camera rate (health loop target)

policy_gateway:
  server:
    url: ws://127.0.0.1:8000   # egomi_replay_server's default (egomi_replay_server.service)
  robot:
    wait_for_home: [arm_driver, neck_driver]   # no observation before the robot is home

# ---- capture --------------------------------------------------------------------------------
camera_svc:
  cameras:
    head: {source: sim, width: 1280, height: 720, fps: 30}
    wrist_left: {source: sim, width: 640, height: 480, fps: 30}
    wrist_right: {source: sim, width: 640, height: 480, fps: 30}

capture_vr:
  https: {enabled: true, host: 127.0.0.1, port: 8443}   # simulation: nothing listens off the host
  http: {enabled: true, port: 8080}
  drive_by_wire: {enabled: false, rate_hz: 60}         # the policy drives the grippers here

recorder:
  output_dir: episodes
  button: {enabled: true, hand: right, index: 4, debounce_s: 0.5}

# ./egomi convert (docs/convert.md): the dataset grid, output codec and validation thresholds.

# ./egomi status
status: {}

# ./egomi topic --config sim.yaml
topic_echo: {}

# ---- ./egomi demo ---------------------------------------------------------------------------
# egomi_episode_monitor: one episode of the simulated robot and its pass/fail thresholds
# (docs/demo.md says how each number is measured and why the limits are where they are).
episode_monitor:
  duration_s: 12.0             # from the first target/ee (the synthetic demonstration is 20 s)
  start_timeout_s: 90.0        # services ACTIVE and the first target/ee, else exit 1
  health_lost_s: 3.0           # a service silent this long during the episode is a fault
  control_rate_hz: 25.0        # policy_gateway.control.rate_hz
  demonstration: synthetic     # what the replay server serves (or the episode file it reads)
  wait_for_services: [arm_driver, neck_driver, gripper_left, gripper_right, ik_svc,
                      camera_svc, sparks_svc, policy_gateway]
  thresholds:
    hand_position_p95_m: 0.03
    head_rotation_p95_rad: 0.035       # 2 degrees: the head meets the hands' standard
    head_position_p95_m: 0.01
    demo_hand_position_p95_m: 0.08
    demo_head_rotation_p95_rad: 0.15   # 8.6 degrees (measured 1.8-5.1)
    ik_body_saturation_max_fraction: 0.2
    ik_head_saturation_max_fraction: 0.02
    inference_latency_p99_max_ms: 250
    control_jitter_p99_max_ms: 15
    dropped_max_fraction: 0.01
    target_rate_min_fraction: 0.9
