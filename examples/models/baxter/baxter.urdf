<?xml version="1.0"?>
<!--
  Rethink Robotics Baxter: torso, pedestal and two 7-DoF arms, for motiongen.

  Written for motiongen from published numbers only; see README.md in this folder for
  every source. Kinematics, limits, masses, centres of mass and inertia tensors are the
  values of RethinkRobotics/baxter_common baxter_description/urdf/baxter.urdf (BSD).
  Collision geometry is ours: spheres only, chosen to enclose the links for
  self-collision and obstacle checks. No meshes, no visuals.

  Frames: "base" sits at the torso origin (top of the pedestal), x forward, z up.
  Every arm joint turns about its own z axis.
  Velocity limits are the URDF figures (1.5 rad/s shoulder/elbow, 4.0 rad/s wrist);
  the spec sheet quotes 2.0 / 4.0. Acceleration limits live in baxter.limits.
-->
<robot name="baxter">

  <link name="base"/>

  <joint name="torso_t0" type="fixed">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="torso">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="35.336455"/>
      <inertia ixx="1.849155" ixy="-0.000354" ixz="-0.154188" iyy="1.662671" iyz="0.003292" izz="0.802239"/>
    </inertial>
    <!-- static body: three spheres up the torso core, one over each shoulder block,
         and one for the head with its display over the whole head-pan range
         (the head is treated as rigid here; head_pan is not modelled) -->
    <collision name="torso_core_low">
      <origin xyz="-0.06 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.17"/></geometry>
    </collision>
    <collision name="torso_core_mid">
      <origin xyz="-0.06 0 0.22" rpy="0 0 0"/>
      <geometry><sphere radius="0.17"/></geometry>
    </collision>
    <collision name="torso_core_high">
      <origin xyz="-0.06 0 0.42" rpy="0 0 0"/>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
    <collision name="torso_shoulder_left">
      <origin xyz="-0.02 0.12 0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.09"/></geometry>
    </collision>
    <collision name="torso_shoulder_right">
      <origin xyz="-0.02 -0.12 0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.09"/></geometry>
    </collision>
    <collision name="torso_head">
      <origin xyz="0.06 0 0.70" rpy="0 0 0"/>
      <geometry><sphere radius="0.20"/></geometry>
    </collision>
  </link>

  <joint name="pedestal_fixed" type="fixed">
    <parent link="torso"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="pedestal">
    <!-- the published inertial is given at the torso origin; kept as published -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="60.86397744"/>
      <inertia ixx="5.0635929" ixy="0.00103417" ixz="0.80199628" iyy="6.08689388" iyz="0.00105311" izz="4.96191932"/>
    </inertial>
    <!-- static body: two spheres down the column, four on the wheeled foot
         (foot footprint about 0.92 x 0.83 x 0.30 m centred at (-0.04, 0, -0.775)) -->
    <collision name="pedestal_column_upper">
      <origin xyz="-0.04 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.16"/></geometry>
    </collision>
    <collision name="pedestal_column_lower">
      <origin xyz="-0.04 0 -0.50" rpy="0 0 0"/>
      <geometry><sphere radius="0.16"/></geometry>
    </collision>
    <collision name="pedestal_foot_front_left">
      <origin xyz="0.25 0.25 -0.775" rpy="0 0 0"/>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
    <collision name="pedestal_foot_front_right">
      <origin xyz="0.25 -0.25 -0.775" rpy="0 0 0"/>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
    <collision name="pedestal_foot_rear_left">
      <origin xyz="-0.33 0.25 -0.775" rpy="0 0 0"/>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
    <collision name="pedestal_foot_rear_right">
      <origin xyz="-0.33 -0.25 -0.775" rpy="0 0 0"/>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
  </link>

  <!-- ================= LEFT ARM ================= -->
  <link name="left_arm_mount"/>
  <joint name="left_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_arm_mount"/>
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
  </joint>

  <joint name="left_s0" type="revolute">
    <parent link="left_arm_mount"/>
    <child link="left_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="left_upper_shoulder">
    <!-- S0 link: column from the mount up to the S1 housing -->
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.70044"/>
      <inertia ixx="0.04709102262" ixy="0.00012787556" ixz="0.00614870039" iyy="0.03766976455" iyz="0.00078086899" izz="0.03595988478"/>
    </inertial>
    <collision name="left_upper_shoulder_s0">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision name="left_upper_shoulder_s1">
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision name="left_upper_shoulder_s2">
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="left_s1" type="revolute">
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="100" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="left_lower_shoulder">
    <!-- S1 housing (the S1 axis is this frame's z) -->
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.22698"/>
      <inertia ixx="0.01175209419" ixy="-0.00030096398" ixz="0.00207675762" iyy="0.0278859752" iyz="-0.00018821993" izz="0.02078749298"/>
    </inertial>
    <collision name="left_lower_shoulder_s0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
  </link>

  <joint name="left_e0" type="revolute">
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="left_upper_elbow">
    <!-- upper arm: tube along this frame's z from behind E0 to the E1 housing -->
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31272"/>
      <inertia ixx="0.02661733557" ixy="0.00029270634" ixz="0.00392189887" iyy="0.02844355207" iyz="0.0010838933" izz="0.01248008322"/>
    </inertial>
    <collision name="left_upper_elbow_s0">
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="left_upper_elbow_s1">
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="left_upper_elbow_s2">
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
  </link>

  <joint name="left_e1" type="revolute">
    <parent link="left_upper_elbow"/>
    <child link="left_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="left_lower_elbow">
    <!-- E1 housing -->
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.00711582686" ixy="0.00036036173" ixz="0.0007459496" iyy="0.01318227876" iyz="-0.00019663418" izz="0.00926852064"/>
    </inertial>
    <collision name="left_lower_elbow_s0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="left_w0" type="revolute">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="left_upper_forearm">
    <!-- forearm: tube along this frame's z from behind W0 to the W1 housing -->
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.01667742825" ixy="0.00018403705" ixz="0.00018657629" iyy="0.01675457264" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
    <collision name="left_upper_forearm_s0">
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="left_upper_forearm_s1">
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="left_upper_forearm_s2">
      <origin xyz="0 0 0.19" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
  </link>

  <joint name="left_w1" type="revolute">
    <parent link="left_upper_forearm"/>
    <child link="left_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4.0"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="left_lower_forearm">
    <!-- W1 housing -->
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.00387607152" ixy="-0.00044384784" ixz="-0.00021115038" iyy="0.00700537914" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
    <collision name="left_lower_forearm_s0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="left_w2" type="revolute">
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="left_wrist">
    <!-- W2 roll cylinder -->
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025289155" ixy="0.00000575311" ixz="-0.00000159345" iyy="0.0002688601" iyz="-0.00000519818" izz="0.0003074118"/>
    </inertial>
    <collision name="left_wrist_s0">
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.077"/></geometry>
    </collision>
    <collision name="left_wrist_s1">
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.077"/></geometry>
    </collision>
  </link>

  <joint name="left_hand" type="fixed">
    <parent link="left_wrist"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <link name="left_hand">
    <!-- hand plate, below the gripper mount -->
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00017588" ixy="0.00000147073" ixz="0.0000243633" iyy="0.00021166377" iyz="0.00000172689" izz="0.00023745397"/>
    </inertial>
    <collision name="left_hand_s0">
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><sphere radius="0.047"/></geometry>
    </collision>
  </link>

  <!-- gripper mount (coincides with the hand) and the tool point 2.5 cm beyond it; pure frames -->
  <joint name="left_gripper_base" type="fixed">
    <parent link="left_hand"/>
    <child link="left_gripper_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="left_gripper_base"/>
  <joint name="left_endpoint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_gripper"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="left_gripper"/>

  <!-- ================= RIGHT ARM ================= -->
  <link name="right_arm_mount"/>
  <joint name="right_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_arm_mount"/>
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
  </joint>

  <joint name="right_s0" type="revolute">
    <parent link="right_arm_mount"/>
    <child link="right_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="right_upper_shoulder">
    <!-- S0 link: column from the mount up to the S1 housing -->
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.70044"/>
      <inertia ixx="0.04709102262" ixy="0.00012787556" ixz="0.00614870039" iyy="0.03766976455" iyz="0.00078086899" izz="0.03595988478"/>
    </inertial>
    <collision name="right_upper_shoulder_s0">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision name="right_upper_shoulder_s1">
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision name="right_upper_shoulder_s2">
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="right_s1" type="revolute">
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="100" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="right_lower_shoulder">
    <!-- S1 housing (the S1 axis is this frame's z) -->
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.22698"/>
      <inertia ixx="0.01175209419" ixy="-0.00030096398" ixz="0.00207675762" iyy="0.0278859752" iyz="-0.00018821993" izz="0.02078749298"/>
    </inertial>
    <collision name="right_lower_shoulder_s0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
  </link>

  <joint name="right_e0" type="revolute">
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="right_upper_elbow">
    <!-- upper arm: tube along this frame's z from behind E0 to the E1 housing -->
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31272"/>
      <inertia ixx="0.02661733557" ixy="0.00029270634" ixz="0.00392189887" iyy="0.02844355207" iyz="0.0010838933" izz="0.01248008322"/>
    </inertial>
    <collision name="right_upper_elbow_s0">
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="right_upper_elbow_s1">
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="right_upper_elbow_s2">
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
  </link>

  <joint name="right_e1" type="revolute">
    <parent link="right_upper_elbow"/>
    <child link="right_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="right_lower_elbow">
    <!-- E1 housing -->
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.00711582686" ixy="0.00036036173" ixz="0.0007459496" iyy="0.01318227876" iyz="-0.00019663418" izz="0.00926852064"/>
    </inertial>
    <collision name="right_lower_elbow_s0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="right_w0" type="revolute">
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="right_upper_forearm">
    <!-- forearm: tube along this frame's z from behind W0 to the W1 housing -->
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.01667742825" ixy="0.00018403705" ixz="0.00018657629" iyy="0.01675457264" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
    <collision name="right_upper_forearm_s0">
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="right_upper_forearm_s1">
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
    <collision name="right_upper_forearm_s2">
      <origin xyz="0 0 0.19" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
    </collision>
  </link>

  <joint name="right_w1" type="revolute">
    <parent link="right_upper_forearm"/>
    <child link="right_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4.0"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="right_lower_forearm">
    <!-- W1 housing -->
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.00387607152" ixy="-0.00044384784" ixz="-0.00021115038" iyy="0.00700537914" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
    <collision name="right_lower_forearm_s0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="right_w2" type="revolute">
    <parent link="right_lower_forearm"/>
    <child link="right_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4.0"/>
    <dynamics damping="0.7"/>
  </joint>
  <link name="right_wrist">
    <!-- W2 roll cylinder -->
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025289155" ixy="0.00000575311" ixz="-0.00000159345" iyy="0.0002688601" iyz="-0.00000519818" izz="0.0003074118"/>
    </inertial>
    <collision name="right_wrist_s0">
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.077"/></geometry>
    </collision>
    <collision name="right_wrist_s1">
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.077"/></geometry>
    </collision>
  </link>

  <joint name="right_hand" type="fixed">
    <parent link="right_wrist"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <link name="right_hand">
    <!-- hand plate, below the gripper mount -->
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00017588" ixy="0.00000147073" ixz="0.0000243633" iyy="0.00021166377" iyz="0.00000172689" izz="0.00023745397"/>
    </inertial>
    <collision name="right_hand_s0">
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><sphere radius="0.047"/></geometry>
    </collision>
  </link>

  <!-- gripper mount (coincides with the hand) and the tool point 2.5 cm beyond it; pure frames -->
  <joint name="right_gripper_base" type="fixed">
    <parent link="right_hand"/>
    <child link="right_gripper_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="right_gripper_base"/>
  <joint name="right_endpoint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_gripper"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="right_gripper"/>

</robot>
