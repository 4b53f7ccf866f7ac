<?xml version="1.0"?>
<!--
  vendor_arm: a made-up robot that looks like a vendor's ROS description, written
  for motiongen's URDF loader tests. It is not a real robot. Each feature below is
  there to be tested; README.md (one folder up) lists them with the expected values.

  Meshes resolve as package://vendor_robot/... with the package path <repo>/tests/data.
-->
<robot name="vendor_arm">

  <!-- materials defined at the top level and used by name below -->
  <material name="vendor_grey">
    <color rgba="0.6 0.6 0.62 1.0"/>
  </material>
  <material name="vendor_orange">
    <color rgba="0.95 0.45 0.05 1.0"/>
  </material>

  <!-- ============ base (root, no inertial) ============ -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
      <material name="vendor_grey"/>
    </visual>
    <collision name="base_box">
      <origin xyz="0 0 0.05" rpy="0 0 0.785398163397"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
    </collision>
    <collision name="base_cable_boss">
      <origin xyz="-0.08 0 0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
    </collision>
  </link>

  <!-- axis deliberately not normalised: the loader must use (0 0 1) -->
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 2"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="2.0"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.005333" ixy="0.0001" ixz="0" iyy="0.005333" iyz="0" izz="0.002133"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0.5"/>
      <geometry><mesh filename="package://vendor_robot/meshes/link1.stl"/></geometry>
      <material name="vendor_orange"/>
    </visual>
    <!-- binary STL, box 0.08 x 0.08 x 0.16 m centred on the mesh origin -->
    <collision name="link1_shell">
      <origin xyz="0 0 0.075" rpy="0 0 0.5"/>
      <geometry><mesh filename="package://vendor_robot/meshes/link1.stl"/></geometry>
    </collision>
    <collision name="link1_joint2_housing">
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" effort="40" velocity="2.0"/>
    <safety_controller soft_lower_limit="-1.8" soft_upper_limit="1.8" k_position="10" k_velocity="1"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="link2">
    <!-- inertia frame rotated: its z runs along the link's x -->
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 1.57079632679 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0093675" ixy="0" ixz="0" iyy="0.0093675" iyz="0" izz="0.000735"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.035" length="0.3"/></geometry>
      <material name="vendor_grey"/>
    </visual>
    <!-- ASCII STL, box 0.30 x 0.06 x 0.06 m spanning x in [0, 0.30] of the mesh frame -->
    <collision name="link2_shell">
      <origin xyz="0 0 0.01" rpy="0.2 0 0"/>
      <geometry><mesh filename="package://vendor_robot/meshes/link2_ascii.stl"/></geometry>
    </collision>
    <collision name="link2_tube">
      <origin xyz="0.15 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.035" length="0.3"/></geometry>
    </collision>
  </link>

  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.30 0 0" rpy="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="2.5"/>
  </joint>

  <link name="link3">
    <inertial>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00036" ixy="0" ixz="0" iyy="0.004347" iyz="0" izz="0.004347"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
    </visual>
    <collision name="link3_tube">
      <origin xyz="0.125 0 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
    </collision>
    <!-- same binary STL, scaled as if it were in millimetres: 0.08 x 0.08 x 0.16 mm -->
    <collision name="link3_scaled_mesh">
      <origin xyz="0.2 0.01 -0.02" rpy="0.3 0.2 0.1"/>
      <geometry><mesh filename="package://vendor_robot/meshes/link1.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>

  <!-- continuous, with no <axis>: urdfdom defaults the axis to (1 0 0).
       The limit carries effort and velocity only; there are no position bounds. -->
  <joint name="joint4" type="continuous">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
    <limit effort="10" velocity="3.0"/>
  </joint>

  <link name="link4">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000192" ixy="0" ixz="0" iyy="0.000192" iyz="0" izz="0.000192"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>

  <!-- revolute mimic: q5 = 0.5 * q3 + 0.2 -->
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="3.0"/>
    <mimic joint="joint3" multiplier="0.5" offset="0.2"/>
  </joint>

  <link name="link5">
    <inertial>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0001667" ixy="0" ixz="0" iyy="0.0001083" iyz="0" izz="0.0002083"/>
    </inertial>
    <visual>
      <origin xyz="0.04 0 0" rpy="0 0 0.3"/>
      <geometry><box size="0.06 0.08 0.04"/></geometry>
      <material name="vendor_orange"/>
    </visual>
    <collision name="link5_flange">
      <origin xyz="0.04 0 0" rpy="0 0 0.3"/>
      <geometry><box size="0.06 0.08 0.04"/></geometry>
    </collision>
  </link>

  <!-- fixed tool frame: tool z points along link5's x -->
  <joint name="tool0_fixed" type="fixed">
    <parent link="link5"/>
    <child link="tool0"/>
    <origin xyz="0.08 0 0" rpy="0 1.57079632679 0"/>
  </joint>

  <link name="tool0"/>

  <!-- two-finger gripper on the tool frame -->
  <joint name="finger_left_joint" type="prismatic">
    <parent link="tool0"/>
    <child link="finger_left"/>
    <origin xyz="0 0.01 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="50" velocity="0.1"/>
  </joint>

  <link name="finger_left">
    <inertial>
      <origin xyz="0 0.005 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="7.083e-06" ixy="0" ixz="0" iyy="7.083e-06" iyz="0" izz="8.33e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0.005 0.02" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.04"/></geometry>
      <material name="vendor_grey"/>
    </visual>
    <collision name="finger_left_pad">
      <origin xyz="0 0.005 0.02" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.04"/></geometry>
    </collision>
  </link>

  <!-- prismatic mimic: q_right = -1 * q_left + 0.01 (same axis, so it moves the other way) -->
  <joint name="finger_right_joint" type="prismatic">
    <parent link="tool0"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.01 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0.01" effort="50" velocity="0.1"/>
    <mimic joint="finger_left_joint" multiplier="-1" offset="0.01"/>
  </joint>

  <link name="finger_right">
    <inertial>
      <origin xyz="0 -0.005 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="7.083e-06" ixy="0" ixz="0" iyy="7.083e-06" iyz="0" izz="8.33e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.005 0.02" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.04"/></geometry>
      <material name="vendor_grey"/>
    </visual>
    <collision name="finger_right_pad">
      <origin xyz="0 -0.005 0.02" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.04"/></geometry>
    </collision>
  </link>

  <!-- ============ tags a kinematics loader must skip without error ============ -->
  <transmission name="joint1_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint1">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="joint1_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>50</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="gripper_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="finger_left_joint">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="gripper_motor">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <gazebo>
    <plugin name="gazebo_ros_control" filename="libgazebo_ros_control.so">
      <robotNamespace>/vendor_arm</robotNamespace>
    </plugin>
  </gazebo>
  <gazebo reference="link1">
    <material>Gazebo/Orange</material>
    <mu1>0.8</mu1>
    <mu2>0.8</mu2>
  </gazebo>
  <gazebo reference="joint4">
    <implicitSpringDamper>1</implicitSpringDamper>
  </gazebo>

</robot>
