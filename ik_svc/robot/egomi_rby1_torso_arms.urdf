<?xml version="1.0"?>
<!-- EgoMI's own kinematic description of the Rainbow RBY1-A torso (6 DoF) and arms (7 + 7).
     Kinematics only (no meshes, no inertia): joint names in the SDK's order, limits and
     offsets from Rainbow's published RBY1-A v1.2 figures (lengths in m, angles in rad,
     velocities in rad/s). Wheels and the RBY1 head are left out: the EgoMI head is a YAM arm
     mounted by the scene (egomi_scene.yaml). Arm flanges are left_arm_flange /
     right_arm_flange; TCPs are set by the scene, not here. -->
<robot name="egomi_rby1_torso_arms">
  <link name="base"/>
  <link name="torso_link_0"/> <link name="torso_link_1"/> <link name="torso_link_2"/>
  <link name="torso_link_3"/> <link name="torso_link_4"/> <link name="torso_link_5"/>

  <joint name="torso_0" type="revolute">
    <parent link="base"/> <child link="torso_link_0"/>
    <origin xyz="0 0 0.2805" rpy="0 0 0"/> <axis xyz="1 0 0"/>
    <limit lower="-0.261799388" upper="0.261799388" velocity="2.0943951" effort="270"/>
  </joint>
  <joint name="torso_1" type="revolute">
    <parent link="torso_link_0"/> <child link="torso_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-0.523598776" upper="1.570796327" velocity="2.0943951" effort="270"/>
  </joint>
  <joint name="torso_2" type="revolute">
    <parent link="torso_link_1"/> <child link="torso_link_2"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-2.617993878" upper="1.570796327" velocity="2.0943951" effort="270"/>
  </joint>
  <joint name="torso_3" type="revolute">
    <parent link="torso_link_2"/> <child link="torso_link_3"/>
    <origin xyz="0 0 0.35" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-0.785398163" upper="1.570796327" velocity="3.141592654" effort="120"/>
  </joint>
  <joint name="torso_4" type="revolute">
    <parent link="torso_link_3"/> <child link="torso_link_4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="1 0 0"/>
    <limit lower="-0.523598776" upper="0.523598776" velocity="3.141592654" effort="120"/>
  </joint>
  <joint name="torso_5" type="revolute">
    <parent link="torso_link_4"/> <child link="torso_link_5"/>
    <origin xyz="0 0 0.309426548" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-2.35619449" upper="2.35619449" velocity="3.141592654" effort="120"/>
  </joint>

  <!-- right arm: 7 revolute joints, flange right_arm_flange -->
  <link name="right_arm_link_0"/>
  <joint name="right_arm_0" type="revolute">
    <parent link="torso_link_5"/> <child link="right_arm_link_0"/>
    <origin xyz="0 -0.22 0.080073452" rpy="0 0 0"/> <axis xyz="0 0.93969262 -0.34202014"/>
    <limit lower="-3.141592654" upper="3.141592654" velocity="3.141592654" effort="70"/>
  </joint>
  <link name="right_arm_link_1"/>
  <joint name="right_arm_1" type="revolute">
    <parent link="right_arm_link_0"/> <child link="right_arm_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="1 0 0"/>
    <limit lower="-3.141592654" upper="0.017453293" velocity="3.141592654" effort="70"/>
  </joint>
  <link name="right_arm_link_2"/>
  <joint name="right_arm_2" type="revolute">
    <parent link="right_arm_link_1"/> <child link="right_arm_link_2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" velocity="3.141592654" effort="70"/>
  </joint>
  <link name="right_arm_link_3"/>
  <joint name="right_arm_3" type="revolute">
    <parent link="right_arm_link_2"/> <child link="right_arm_link_3"/>
    <origin xyz="0.031 0 -0.276" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-2.617993878" upper="0.017453293" velocity="3.141592654" effort="40"/>
  </joint>
  <link name="right_arm_link_4"/>
  <joint name="right_arm_4" type="revolute">
    <parent link="right_arm_link_3"/> <child link="right_arm_link_4"/>
    <origin xyz="-0.031 0 -0.256" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" velocity="6.283185308" effort="10"/>
  </joint>
  <link name="right_arm_link_5"/>
  <joint name="right_arm_5" type="revolute">
    <parent link="right_arm_link_4"/> <child link="right_arm_link_5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-1.570796327" upper="1.919862177" velocity="6.283185308" effort="10"/>
  </joint>
  <link name="right_arm_link_6"/>
  <joint name="right_arm_6" type="revolute">
    <parent link="right_arm_link_5"/> <child link="right_arm_link_6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-2.70526034" upper="2.70526034" velocity="2.094395102" effort="8"/>
  </joint>
  <link name="right_arm_flange"/>
  <joint name="right_arm_flange_fixed" type="fixed">
    <parent link="right_arm_link_6"/> <child link="right_arm_flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- left arm: 7 revolute joints, flange left_arm_flange -->
  <link name="left_arm_link_0"/>
  <joint name="left_arm_0" type="revolute">
    <parent link="torso_link_5"/> <child link="left_arm_link_0"/>
    <origin xyz="0 0.22 0.080073452" rpy="0 0 0"/> <axis xyz="0 0.93969262 0.34202014"/>
    <limit lower="-3.141592654" upper="3.141592654" velocity="3.141592654" effort="70"/>
  </joint>
  <link name="left_arm_link_1"/>
  <joint name="left_arm_1" type="revolute">
    <parent link="left_arm_link_0"/> <child link="left_arm_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="1 0 0"/>
    <limit lower="-0.017453293" upper="3.141592654" velocity="3.141592654" effort="70"/>
  </joint>
  <link name="left_arm_link_2"/>
  <joint name="left_arm_2" type="revolute">
    <parent link="left_arm_link_1"/> <child link="left_arm_link_2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" velocity="3.141592654" effort="70"/>
  </joint>
  <link name="left_arm_link_3"/>
  <joint name="left_arm_3" type="revolute">
    <parent link="left_arm_link_2"/> <child link="left_arm_link_3"/>
    <origin xyz="0.031 0 -0.276" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-2.617993878" upper="0.017453293" velocity="3.141592654" effort="40"/>
  </joint>
  <link name="left_arm_link_4"/>
  <joint name="left_arm_4" type="revolute">
    <parent link="left_arm_link_3"/> <child link="left_arm_link_4"/>
    <origin xyz="-0.031 0 -0.256" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-3.141592654" upper="3.141592654" velocity="6.283185308" effort="10"/>
  </joint>
  <link name="left_arm_link_5"/>
  <joint name="left_arm_5" type="revolute">
    <parent link="left_arm_link_4"/> <child link="left_arm_link_5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-1.570796327" upper="1.919862177" velocity="6.283185308" effort="10"/>
  </joint>
  <link name="left_arm_link_6"/>
  <joint name="left_arm_6" type="revolute">
    <parent link="left_arm_link_5"/> <child link="left_arm_link_6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-2.70526034" upper="2.70526034" velocity="2.094395102" effort="8"/>
  </joint>
  <link name="left_arm_flange"/>
  <joint name="left_arm_flange_fixed" type="fixed">
    <parent link="left_arm_link_6"/> <child link="left_arm_flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
