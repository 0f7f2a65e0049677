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
neck:
  urdf: egomi_yam_neck.urdf
  root_link: neck_base
  flange_link: neck_flange
  # Neck base on a torso link (X_TN, T = mount_link of the body).
  mount_link: torso_link_5
  X_TN: {xyz: [0.022, 0.0, 0.12], rpy: [0.0, 0.0, 0.0]}
  # Head camera on the neck flange (X_FC, the paper's T_head->cam). The camera looks along the
  # flange's z axis; C is the head frame H of the 29-D vector (docs/architecture.md): x along
  # the optical axis, y left, z up in the image, as the VR head pose after openxr_to_robot and
  # the simulated camera's view. rpy (0, -pi/2, 0): x_C = z_F, y_C = y_F, z_C = -x_F, which
  # makes the image upright with the neck at its zero pose.
  X_FC: {xyz: [0.0, 0.0, 0.03], rpy: [0.0, -1.5707963267948966, 0.0]}
