<?xml version="1.0"?>
<!-- EgoMI's own kinematic description of the I2RT YAM arm used as a 6-DoF neck.
     Kinematics only: offsets and position limits from I2RT's published YAM model (m, rad).
     The published velocity values are placeholders (1 rad/s), so the velocity limits here
     are EgoMI's conservative operating limits (rad/s): 3.0 on the DM4340 joints 0-2 and
     4.0 on the DM4310 joints 3-5. The gripper of the stock YAM is removed: the head camera
     sits on neck_flange, placed by the scene (X_FC in egomi_scene.yaml). -->
<robot name="egomi_yam_neck">
  <link name="neck_base"/>
  <link name="neck_link_0"/> <link name="neck_link_1"/> <link name="neck_link_2"/>
  <link name="neck_link_3"/> <link name="neck_link_4"/> <link name="neck_link_5"/>
  <link name="neck_flange"/>
  <joint name="neck_0" type="revolute">
    <parent link="neck_base"/> <child link="neck_link_0"/>
    <origin xyz="0 0 0.068" rpy="0 1.5708 3.14159633"/> <axis xyz="-1 0 0"/>
    <limit lower="-2.61799" upper="3.14159" velocity="3.0" effort="28"/>
  </joint>
  <joint name="neck_1" type="revolute">
    <parent link="neck_link_0"/> <child link="neck_link_1"/>
    <origin xyz="-0.0455 -0.0339 -0.02" rpy="0 0 -3.14159"/> <axis xyz="0 1 0"/>
    <limit lower="0" upper="3.66519" velocity="3.0" effort="28"/>
  </joint>
  <joint name="neck_2" type="revolute">
    <parent link="neck_link_1"/> <child link="neck_link_2"/>
    <origin xyz="0 -0.0688 0.264" rpy="0 0 -3.14159"/> <axis xyz="0 1 0"/>
    <limit lower="0" upper="3.14159" velocity="3.0" effort="28"/>
  </joint>
  <joint name="neck_3" type="revolute">
    <parent link="neck_link_2"/> <child link="neck_link_3"/>
    <origin xyz="-0.06 -0.0688 -0.245" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-1.69297" upper="1.5708" velocity="4.0" effort="10"/>
  </joint>
  <joint name="neck_4" type="revolute">
    <parent link="neck_link_3"/> <child link="neck_link_4"/>
    <origin xyz="-0.0405 0.0339 -0.074" rpy="0 0 0"/> <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="4.0" effort="10"/>
  </joint>
  <joint name="neck_5" type="revolute">
    <parent link="neck_link_4"/> <child link="neck_link_5"/>
    <origin xyz="0.0405 0 -0.0356" rpy="0 0 0"/> <axis xyz="0 0 -1"/>
    <limit lower="-2.0944" upper="2.0944" velocity="4.0" effort="10"/>
  </joint>
  <joint name="neck_flange_fixed" type="fixed">
    <parent link="neck_link_5"/> <child link="neck_flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
