# EgoMI robot scene: how the pieces of the robot description fit together (ik_svc/scene.hpp).
# Paths are relative to this file. Poses are xyz (m) and rpy (rad, URDF convention: fixed
# axes x, y, z). The world frame W is the body URDF's root link (robot base, z up, x forward).
body:
  urdf: egomi_rby1_torso_arms.urdf
  root_link: base
  torso_tip_link: torso_link_5
  left_flange_link: left_arm_flange
  right_flange_link: right_arm_flange
  # TCP on each flange (X_FT): Robotiq 2F-85 fingertip centre below the flange (calibrate).
  X_FT_left: {xyz: [0.0, 0.0, -0.17], rpy: [0.0, 0.0, 0.0]}
  X_FT_right: {xyz: [0.0, 0.0, -0.17], rpy: [0.0, 0.0, 0.0]}
  # Nominal posture (rad, body order: torso 0-5, left arm 6-12, right arm 13-19): torso
  # upright, elbows bent 90 degrees with the forearms forward (the zero pose, arms hanging
  # straight, is singular). The body solver's rest posture; the motor simulators start here
  # and arm_driver homes here (docs/ik_svc.md "The neck's mount and nominal posture").
  q_nominal_rad: [0, 0, 0, 0, 0, 0,  0, 0, 0, -1.5708, 0, 0, 0,  0, 0, 0, -1.5708, 0, 0, 0]
neck:
  urdf: egomi_yam_neck.urdf
  root_link: neck_base
  flange_link: neck_flange
  # Neck base on a torso link (X_TN, T = mount_link of the body).
  mount_link: torso_link_5
  X_TN: {xyz: [0.022, 0.0, 0.12], rpy: [0.0, 0.0, 0.0]}
  # Head camera on the neck flange (X_FC, the paper's T_head->cam). C is the head frame H of
  # the 29-D vector (docs/architecture.md): x along the optical axis, y left, z up in the
  # image, as the VR head pose after openxr_to_robot and the simulated camera's view.
  # rpy (0, 0, pi): x_C = -x_F, y_C = -y_F, z_C = z_F. The camera looks out perpendicular to
  # the last joint (neck_5, axis -z_F), so at the nominal posture neck_5 is the pan axis
  # (vertical) and the camera looks forward, upright, with no link in its field of view; the
  # mount sits 3 cm behind and 3 cm below the flange centre (docs/ik_svc.md says why this
  # mount, and what it means for the ZED's image orientation).
  X_FC: {xyz: [-0.03, 0.0, -0.03], rpy: [0.0, 0.0, 3.141592653589793]}
  # Nominal posture (rad, neck_0..5): the neck's rest and start pose, >= 0.9 rad from every
  # limit on the joints that carry the envelope and well conditioned. ik_svc's head rest
  # posture; the neck simulator starts here and neck_driver homes here.
  q_nominal_rad: [0.0, 2.2, 0.9, -0.271, 0.0, 0.0]
