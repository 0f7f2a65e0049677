# neck_driver: the YAM neck, six DM motors on one bus (simulated by default).
# Buses: "udp:GROUP:PORT" is the userspace bus that ./egomi motor-sim serves (simulation, this
# machine); on the robot use "socketcan:can0" (classic CAN, 1 Mbit/s, set up with
# `ip link set can0 up type can bitrate 1000000`). Keys: docs/motor_drivers.md.
# Gains and limits of the neck are I2RT's YAM values (PROTOCOLS.md §3); velocity and
# acceleration limits are conservative placeholders, and ik_svc's head solver plans within
# them (docs/ik_svc.md). max_torque_Nm clamps the feed-forward torque: 12 N·m on neck_1 and
# 7 on neck_2 leave room for gravity at the nominal posture (about 6.9 and 2.6 N·m, docs/ik_svc.md
# "Gravity on hardware").
common:
  dds:
    participant_profile: egomi.localhost
    topic_prefix: egomi/
    health_period_s: 1.0

neck_driver:
  estop_on_publisher_loss: true
  chains:
    neck:
      bus: "udp:239.74.163.10:43113"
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
