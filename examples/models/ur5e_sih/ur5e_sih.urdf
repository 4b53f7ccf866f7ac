<?xml version="1.0"?>
<!--
  Universal Robots UR5e with a Schunk SIH five-finger hand on the flange, for motiongen.

  Written for motiongen from published numbers only; README.md in this folder lists every source.
  Arm: the joint frames of Universal Robots' ROS 2 description (default_kinematics, the URDF form of
  UR's published DH table); position, velocity and effort limits of its joint_limits; UR's official
  link masses and DH-frame centres of mass (converted to these link frames); cylinder-approximation
  inertia tensors. Hand: joint origins, axes, ranges and the 1:1 couplings (mimic joints) of the
  published SIH models. Hand masses, inertias, efforts and velocities are NOT published: the values
  here are rough stated assumptions (README). Collision geometry is ours: spheres only.
  No meshes, no visuals. Acceleration limits live in ur5e_sih.limits.

  Frames: base_link is the ROS base (x points away from the cable side, i.e. UR's base frame
  turned by pi about z); base_link_inertia and base are UR's own base frame (DH frame 0).
  wrist_3_link = DH frame 6 = tool0 = palm.
-->
<robot name="ur5e_sih">

  <!-- root (ROS convention) -->
  <link name="base_link"/>
  <!-- UR base frame = DH frame 0 -->
  <joint name="base_link-base_link_inertia" type="fixed">
    <parent link="base_link"/>
    <child link="base_link_inertia"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265358979"/>
  </joint>
  <link name="base_link_inertia">
    <!-- base mass 4.0 kg from the UR ROS 2 description, which marks it "might be incorrect"; cylinder r 0.06 m, l 0.05 m -->
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0044" ixy="0" ixz="0" iyy="0.0044" iyz="0" izz="0.0072"/>
    </inertial>
    <collision name="base_link_inertia_s0">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
    <collision name="base_link_inertia_s1">
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.068"/></geometry>
    </collision>
  </link>
  <!-- UR controller base frame (same as base_link_inertia) -->
  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265358979"/>
  </joint>
  <link name="base"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link_inertia"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="150" velocity="3.14159265358979"/>
  </joint>
  <link name="shoulder_link">
    <!-- inertia: solid cylinder r 0.06 m, l 0.15 m (UR ROS 2 description link dimensions) with the official mass, axis along the link -->
    <inertial>
      <origin xyz="0 -0.00193 -0.02561" rpy="0 0 0"/>
      <mass value="3.761"/>
      <inertia ixx="0.01044" ixy="0" ixz="0" iyy="0.01044" iyz="0" izz="0.00677"/>
    </inertial>
    <collision name="shoulder_link_s0">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision name="shoulder_link_s1">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision name="shoulder_link_s2">
      <origin xyz="0 -0.07 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="150" velocity="3.14159265358979"/>
  </joint>
  <link name="upper_arm_link">
    <!-- inertia: solid cylinder r 0.06 m, l 0.425 m (UR ROS 2 description link dimensions) with the official mass, axis along the link -->
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 1.5707963267949 0"/>
      <mass value="8.058"/>
      <inertia ixx="0.1285" ixy="0" ixz="0" iyy="0.1285" iyz="0" izz="0.0145"/>
    </inertial>
    <collision name="upper_arm_link_s0">
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="upper_arm_link_s1">
      <origin xyz="-0.085 0 0.125" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="upper_arm_link_s2">
      <origin xyz="-0.17 0 0.125" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="upper_arm_link_s3">
      <origin xyz="-0.255 0 0.125" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="upper_arm_link_s4">
      <origin xyz="-0.34 0 0.125" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="upper_arm_link_s5">
      <origin xyz="-0.425 0 0.125" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="upper_arm_link_s6">
      <origin xyz="-0.425 0 0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="150" velocity="3.14159265358979"/>
  </joint>
  <link name="forearm_link">
    <!-- inertia: solid cylinder r 0.06 m, l 0.3922 m (UR ROS 2 description link dimensions) with the official mass, axis along the link -->
    <inertial>
      <origin xyz="-0.2422 0 0.0265" rpy="0 1.5707963267949 0"/>
      <mass value="2.846"/>
      <inertia ixx="0.03904" ixy="0" ixz="0" iyy="0.03904" iyz="0" izz="0.005123"/>
    </inertial>
    <collision name="forearm_link_s0">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
    <collision name="forearm_link_s1">
      <origin xyz="-0.08 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="forearm_link_s2">
      <origin xyz="-0.16 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="forearm_link_s3">
      <origin xyz="-0.24 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="forearm_link_s4">
      <origin xyz="-0.32 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="forearm_link_s5">
      <origin xyz="-0.3922 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0.1333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="28" velocity="3.14159265358979"/>
  </joint>
  <link name="wrist_1_link">
    <!-- inertia: solid cylinder r 0.06 m, l 0.12 m (UR ROS 2 description link dimensions) with the official mass, axis along the link -->
    <inertial>
      <origin xyz="0 -0.01634 -0.0018" rpy="0 0 0"/>
      <mass value="1.37"/>
      <inertia ixx="0.002877" ixy="0" ixz="0" iyy="0.002877" iyz="0" izz="0.002466"/>
    </inertial>
    <collision name="wrist_1_link_s0">
      <origin xyz="0 0 -0.075" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="wrist_1_link_s1">
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="wrist_1_link_s2">
      <origin xyz="0 -0.05 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.0997 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="28" velocity="3.14159265358979"/>
  </joint>
  <link name="wrist_2_link">
    <!-- inertia: solid cylinder r 0.06 m, l 0.12 m (UR ROS 2 description link dimensions) with the official mass, axis along the link -->
    <inertial>
      <origin xyz="0 0.01634 -0.0018" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00273" ixy="0" ixz="0" iyy="0.00273" iyz="0" izz="0.00234"/>
    </inertial>
    <collision name="wrist_2_link_s0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="wrist_2_link_s1">
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.0996 0" rpy="1.5707963267949 3.14159265358979 3.14159265358979"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530717959" upper="6.28318530717959" effort="28" velocity="3.14159265358979"/>
  </joint>
  <link name="wrist_3_link">
    <!-- inertia: solid cylinder r 0.0375 m, l 0.0458 m (UR ROS 2 description link dimensions) with the official mass, axis along the link -->
    <inertial>
      <origin xyz="0 0 -0.001159" rpy="0 0 0"/>
      <mass value="0.365"/>
      <inertia ixx="0.0001921" ixy="0" ixz="0" iyy="0.0001921" iyz="0" izz="0.0002566"/>
    </inertial>
    <collision name="wrist_3_link_s0">
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <!-- ROS flange frame (x out of the flange) -->
  <joint name="wrist_3-flange" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267949 -1.5707963267949"/>
  </joint>
  <link name="flange"/>
  <!-- tool0 (z out of the flange) = wrist_3_link frame -->
  <joint name="flange-tool0" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.5707963267949 0 1.5707963267949"/>
  </joint>
  <link name="tool0"/>

  <!-- ================= Schunk SIH hand ================= -->
  <!-- mount: palm = tool0 (= YCBV flange->palm rpy (pi/2, 0, pi/2)); fingers along +z, palm side +y -->
  <joint name="tool0_to_palm" type="fixed">
    <parent link="tool0"/>
    <child link="palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="palm">
    <!-- mass and inertia: rough estimate (assumed 0.5 kg hand split by volume; solid box) -->
    <inertial>
      <origin xyz="0 0.005 0.0725" rpy="0 0 0"/>
      <mass value="0.38"/>
      <inertia ixx="0.00055" ixy="0" ixz="0" iyy="0.00084" iyz="0" izz="0.00039"/>
    </inertial>
    <collision name="palm_s0">
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="palm_s1">
      <origin xyz="-0.039 0.005 0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s2">
      <origin xyz="-0.013 0.005 0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s3">
      <origin xyz="0.013 0.005 0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s4">
      <origin xyz="0.039 0.005 0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s5">
      <origin xyz="-0.039 0.005 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s6">
      <origin xyz="-0.013 0.005 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s7">
      <origin xyz="0.013 0.005 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s8">
      <origin xyz="0.039 0.005 0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s9">
      <origin xyz="-0.039 0.005 0.105" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s10">
      <origin xyz="-0.013 0.005 0.105" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s11">
      <origin xyz="0.013 0.005 0.105" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
    <collision name="palm_s12">
      <origin xyz="0.039 0.005 0.105" rpy="0 0 0"/>
      <geometry><sphere radius="0.026"/></geometry>
    </collision>
  </link>
  <!-- palm keypoint of AIS-Bonn right_hand.xml -->
  <joint name="palm_centre_joint" type="fixed">
    <parent link="palm"/>
    <child link="palm_centre"/>
    <origin xyz="0 0.018 0.09" rpy="0 0 0"/>
  </joint>
  <link name="palm_centre"/>
  <!-- actuated -->
  <joint name="palm_to_if_proximal" type="revolute">
    <parent link="palm"/>
    <child link="if_proximal"/>
    <origin xyz="0.0435 0 0.141" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
  </joint>
  <link name="if_proximal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.048 m) -->
    <inertial>
      <origin xyz="-0.087 0.006 0.024" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="2.6e-06" ixy="0" ixz="0" iyy="2.6e-06" iyz="0" izz="6.6e-07"/>
    </inertial>
    <collision name="if_proximal_s0">
      <origin xyz="-0.087 0.006 0.0082" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="if_proximal_s1">
      <origin xyz="-0.087 0.006 0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="if_proximal_s2">
      <origin xyz="-0.087 0.006 0.0398" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- coupled 1:1 to palm_to_if_proximal -->
  <joint name="if_proximal_to_if_distal" type="revolute">
    <parent link="if_proximal"/>
    <child link="if_distal"/>
    <origin xyz="0 0 0.048" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
    <mimic joint="palm_to_if_proximal" multiplier="1" offset="0"/>
  </joint>
  <link name="if_distal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.041 m) -->
    <inertial>
      <origin xyz="-0.087 0.006 0.0205" rpy="0 0 0"/>
      <mass value="0.011"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="6.1e-07"/>
    </inertial>
    <collision name="if_distal_s0">
      <origin xyz="-0.087 0.006 0.0082" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="if_distal_s1">
      <origin xyz="-0.087 0.006 0.0205" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="if_distal_s2">
      <origin xyz="-0.087 0.006 0.0328" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- finger-middle point (AIS-Bonn keypoint) -->
  <joint name="if_middle_joint" type="fixed">
    <parent link="if_proximal"/>
    <child link="if_middle"/>
    <origin xyz="-0.087 0.016 0.022" rpy="0 0 0"/>
  </joint>
  <link name="if_middle"/>
  <!-- fingertip point (AIS-Bonn keypoint) -->
  <joint name="if_tip_joint" type="fixed">
    <parent link="if_distal"/>
    <child link="if_tip"/>
    <origin xyz="-0.087 0.0175 0.041" rpy="0 0 0"/>
  </joint>
  <link name="if_tip"/>
  <!-- actuated -->
  <joint name="palm_to_mf_proximal" type="revolute">
    <parent link="palm"/>
    <child link="mf_proximal"/>
    <origin xyz="0.0187 0 0.141" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
  </joint>
  <link name="mf_proximal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.0525 m) -->
    <inertial>
      <origin xyz="-0.0375 0.006 0.02625" rpy="0 0 0"/>
      <mass value="0.013"/>
      <inertia ixx="3.3e-06" ixy="0" ixz="0" iyy="3.3e-06" iyz="0" izz="7.2e-07"/>
    </inertial>
    <collision name="mf_proximal_s0">
      <origin xyz="-0.0375 0.006 0.0089" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="mf_proximal_s1">
      <origin xyz="-0.0375 0.006 0.0262" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="mf_proximal_s2">
      <origin xyz="-0.0375 0.006 0.0436" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- coupled 1:1 to palm_to_mf_proximal -->
  <joint name="mf_proximal_to_mf_distal" type="revolute">
    <parent link="mf_proximal"/>
    <child link="mf_distal"/>
    <origin xyz="0 0 0.0525" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
    <mimic joint="palm_to_mf_proximal" multiplier="1" offset="0"/>
  </joint>
  <link name="mf_distal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.049 m) -->
    <inertial>
      <origin xyz="-0.0375 0.006 0.0245" rpy="0 0 0"/>
      <mass value="0.013"/>
      <inertia ixx="3e-06" ixy="0" ixz="0" iyy="3e-06" iyz="0" izz="7.2e-07"/>
    </inertial>
    <collision name="mf_distal_s0">
      <origin xyz="-0.0375 0.006 0.0098" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="mf_distal_s1">
      <origin xyz="-0.0375 0.006 0.0245" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="mf_distal_s2">
      <origin xyz="-0.0375 0.006 0.0392" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- finger-middle point (AIS-Bonn keypoint) -->
  <joint name="mf_middle_joint" type="fixed">
    <parent link="mf_proximal"/>
    <child link="mf_middle"/>
    <origin xyz="-0.0375 0.016 0.024" rpy="0 0 0"/>
  </joint>
  <link name="mf_middle"/>
  <!-- fingertip point (AIS-Bonn keypoint) -->
  <joint name="mf_tip_joint" type="fixed">
    <parent link="mf_distal"/>
    <child link="mf_tip"/>
    <origin xyz="-0.0375 0.0175 0.049" rpy="0 0 0"/>
  </joint>
  <link name="mf_tip"/>
  <!-- actuated -->
  <joint name="palm_to_rf_proximal" type="revolute">
    <parent link="palm"/>
    <child link="rf_proximal"/>
    <origin xyz="-0.0069 0 0.134" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
  </joint>
  <link name="rf_proximal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.048 m) -->
    <inertial>
      <origin xyz="0.014 0.006 0.024" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="2.6e-06" ixy="0" ixz="0" iyy="2.6e-06" iyz="0" izz="6.6e-07"/>
    </inertial>
    <collision name="rf_proximal_s0">
      <origin xyz="0.014 0.006 0.0082" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="rf_proximal_s1">
      <origin xyz="0.014 0.006 0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="rf_proximal_s2">
      <origin xyz="0.014 0.006 0.0398" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- coupled 1:1 to palm_to_rf_proximal -->
  <joint name="rf_proximal_to_rf_distal" type="revolute">
    <parent link="rf_proximal"/>
    <child link="rf_distal"/>
    <origin xyz="0 0 0.048" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
    <mimic joint="palm_to_rf_proximal" multiplier="1" offset="0"/>
  </joint>
  <link name="rf_distal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.041 m) -->
    <inertial>
      <origin xyz="0.014 0.006 0.0205" rpy="0 0 0"/>
      <mass value="0.011"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="6.1e-07"/>
    </inertial>
    <collision name="rf_distal_s0">
      <origin xyz="0.014 0.006 0.0082" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="rf_distal_s1">
      <origin xyz="0.014 0.006 0.0205" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="rf_distal_s2">
      <origin xyz="0.014 0.006 0.0328" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- finger-middle point (AIS-Bonn keypoint) -->
  <joint name="rf_middle_joint" type="fixed">
    <parent link="rf_proximal"/>
    <child link="rf_middle"/>
    <origin xyz="0.014 0.016 0.0215" rpy="0 0 0"/>
  </joint>
  <link name="rf_middle"/>
  <!-- fingertip point (AIS-Bonn keypoint) -->
  <joint name="rf_tip_joint" type="fixed">
    <parent link="rf_distal"/>
    <child link="rf_tip"/>
    <origin xyz="0.014 0.0175 0.041" rpy="0 0 0"/>
  </joint>
  <link name="rf_tip"/>
  <!-- coupled 1:1 to palm_to_rf_proximal -->
  <joint name="palm_to_lf_proximal" type="revolute">
    <parent link="palm"/>
    <child link="lf_proximal"/>
    <origin xyz="-0.032 0 0.1254" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
    <mimic joint="palm_to_rf_proximal" multiplier="1" offset="0"/>
  </joint>
  <link name="lf_proximal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.0401 m) -->
    <inertial>
      <origin xyz="0.064 0.006 0.02005" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.6e-06" ixy="0" ixz="0" iyy="1.6e-06" iyz="0" izz="5.5e-07"/>
    </inertial>
    <collision name="lf_proximal_s0">
      <origin xyz="0.064 0.006 0.0068" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="lf_proximal_s1">
      <origin xyz="0.064 0.006 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="lf_proximal_s2">
      <origin xyz="0.064 0.006 0.0333" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- coupled 1:1 to palm_to_rf_proximal -->
  <joint name="lf_proximal_to_lf_distal" type="revolute">
    <parent link="lf_proximal"/>
    <child link="lf_distal"/>
    <origin xyz="0 0 0.0401" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
    <mimic joint="palm_to_rf_proximal" multiplier="1" offset="0"/>
  </joint>
  <link name="lf_distal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.034 m) -->
    <inertial>
      <origin xyz="0.064 0.006 0.017" rpy="0 0 0"/>
      <mass value="0.0087"/>
      <inertia ixx="1.1e-06" ixy="0" ixz="0" iyy="1.1e-06" iyz="0" izz="4.8e-07"/>
    </inertial>
    <collision name="lf_distal_s0">
      <origin xyz="0.064 0.006 0.0068" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="lf_distal_s1">
      <origin xyz="0.064 0.006 0.017" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="lf_distal_s2">
      <origin xyz="0.064 0.006 0.0272" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- finger-middle point (AIS-Bonn keypoint) -->
  <joint name="lf_middle_joint" type="fixed">
    <parent link="lf_proximal"/>
    <child link="lf_middle"/>
    <origin xyz="0.064 0.016 0.01685" rpy="0 0 0"/>
  </joint>
  <link name="lf_middle"/>
  <!-- fingertip point (AIS-Bonn keypoint) -->
  <joint name="lf_tip_joint" type="fixed">
    <parent link="lf_distal"/>
    <child link="lf_tip"/>
    <origin xyz="0.064 0.0175 0.034" rpy="0 0 0"/>
  </joint>
  <link name="lf_tip"/>
  <!-- actuated: thumb opposition (rotation) -->
  <joint name="palm_to_th_proximal" type="revolute">
    <parent link="palm"/>
    <child link="th_proximal"/>
    <origin xyz="-0.034 0.019 0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.571" upper="0" effort="1" velocity="3.14159265358979"/>
  </joint>
  <link name="th_proximal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.025 m) -->
    <inertial>
      <origin xyz="-0.0125 0 0.004" rpy="0 1.5707963267949 0"/>
      <mass value="0.0064"/>
      <inertia ixx="5.1e-07" ixy="0" ixz="0" iyy="5.1e-07" iyz="0" izz="3.5e-07"/>
    </inertial>
    <collision name="th_proximal_s0">
      <origin xyz="-0.004 0.002 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
    <collision name="th_proximal_s1">
      <origin xyz="-0.016 0.004 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <!-- actuated: thumb flexion -->
  <joint name="th_proximal_to_th_inter" type="revolute">
    <parent link="th_proximal"/>
    <child link="th_inter"/>
    <origin xyz="-0.024 0.005 0.001" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.571" effort="1" velocity="3.14159265358979"/>
  </joint>
  <link name="th_inter">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.0391 m) -->
    <inertial>
      <origin xyz="-0.01955 0 0.004" rpy="0 1.5707963267949 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.5e-06" ixy="0" ixz="0" iyy="1.5e-06" iyz="0" izz="5.5e-07"/>
    </inertial>
    <collision name="th_inter_s0">
      <origin xyz="-0.007 0 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="th_inter_s1">
      <origin xyz="-0.0195 0 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="th_inter_s2">
      <origin xyz="-0.032 0 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- coupled 1:1 to th_proximal_to_th_inter -->
  <joint name="th_inter_to_th_distal" type="revolute">
    <parent link="th_inter"/>
    <child link="th_distal"/>
    <origin xyz="-0.0391 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.571" effort="1" velocity="3.14159265358979"/>
    <mimic joint="th_proximal_to_th_inter" multiplier="1" offset="0"/>
  </joint>
  <link name="th_distal">
    <!-- mass and inertia: rough estimate (share of the assumed 0.5 kg; solid cylinder r 0.0105 m, l 0.033 m) -->
    <inertial>
      <origin xyz="-0.0165 0 0.004" rpy="0 1.5707963267949 0"/>
      <mass value="0.0085"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="4.7e-07"/>
    </inertial>
    <collision name="th_distal_s0">
      <origin xyz="-0.006 0 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="th_distal_s1">
      <origin xyz="-0.015 0 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
    <collision name="th_distal_s2">
      <origin xyz="-0.024 0 0.004" rpy="0 0 0"/>
      <geometry><sphere radius="0.0105"/></geometry>
    </collision>
  </link>
  <!-- thumb middle point (AIS-Bonn keypoint) -->
  <joint name="th_middle_joint" type="fixed">
    <parent link="th_inter"/>
    <child link="th_middle"/>
    <origin xyz="-0.0175 0 0.016" rpy="0 0 0"/>
  </joint>
  <link name="th_middle"/>
  <!-- thumb tip point (AIS-Bonn keypoint) -->
  <joint name="th_tip_joint" type="fixed">
    <parent link="th_distal"/>
    <child link="th_tip"/>
    <origin xyz="-0.023 0 0.015" rpy="0 0 0"/>
  </joint>
  <link name="th_tip"/>

</robot>
