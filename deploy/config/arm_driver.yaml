# arm_driver: the torso (6 motors) and two 7-DoF arms, one bus each (simulated by default).
# Buses: "udp:GROUP:PORT" is the userspace bus that ./egomi motor-sim serves (simulation, this
# machine); on the robot use "socketcan:can0" (classic CAN, 1 Mbit/s, set up with
# `ip link set can0 up type can bitrate 1000000`). Keys: docs/motor_drivers.md.
# arm and torso gains
# and velocity limits are placeholders to tune on the robot; limits are the RBY1's (ik_svc/robot).
common:
  dds:
    participant_profile: egomi.localhost
    topic_prefix: egomi/
    health_period_s: 1.0

arm_driver:
  estop_on_publisher_loss: true
  chains:
    torso:
      bus: "udp:239.74.163.11:43113"
      rate_hz: 250
      command_timeout_s: 0.1
      reply_timeout_s: 0.003
      motor_lost_s: 0.05
      limit_margin_rad: 0.1
      motor_timeout_s: 0.05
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
      motor_lost_s: 0.05
      limit_margin_rad: 0.1
      motor_timeout_s: 0.05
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
      motor_lost_s: 0.05
      limit_margin_rad: 0.1
      motor_timeout_s: 0.05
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
