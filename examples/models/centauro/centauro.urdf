<?xml version="1.0"?>
<!--
  IIT Centauro, upper body for motion planning: pelvis (base), torso yaw, torso, two 7-DoF arms and
  two rigid hands, for motiongen.

  Written for motiongen from published numbers only; README.md in this folder lists every source.
  Joint origins, axes, limits, efforts, velocities, masses, centres of mass and inertia tensors of
  the pelvis, torso, arms and wrist force/torque sensors are the numbers of the IIT Centauro
  description (ADVRHumanoids/iit-centauro-ros-pkg, centauro_urdf/urdf/centauro.urdf).
  The hands are rigid approximations (no finger joints); their mass is a stand-in; see README.
  Collision geometry is ours: 18 spheres per arm, 37 on the left hand, 39 on the right hand
  (112 moving spheres), plus boxes and cylinders for the static pelvis and torso.
  No meshes, no visuals. Legs, wheels, head joints and sensors are not modelled.

  Frames: base_link = pelvis origin, x forward, z up. At q = 0 both arms hang down.
  The planning model locks torso_yaw (at 0); it stays a revolute joint here.
  Acceleration limits live in centauro.limits.
-->
<robot name="centauro">

  <!-- root: the pelvis origin (the real robot's floating base is fixed here) -->
  <link name="base_link"/>
  <joint name="base_to_pelvis" type="fixed">
    <parent link="base_link"/>
    <child link="pelvis"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="pelvis">
    <inertial>
      <origin xyz="-0.0016320207 0.0026534004 0.079167428" rpy="0 0 0"/>
      <mass value="26.584529"/>
      <inertia ixx="0.39195477" ixy="0.024781259" ixz="0.017108607" iyy="1.0000709" iyz="0.0052627106" izz="1.0679989"/>
    </inertial>
    <!-- static body (base): our rough cover of the pelvis and the four hip-yaw housings -->
    <collision name="base_static_pelvis">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.6 0.3 0.22"/></geometry>
    </collision>
    <collision name="base_static_torso_column">
      <origin xyz="0.2 0 0.21" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.1"/></geometry>
    </collision>
    <collision name="base_static_hip_front_left">
      <origin xyz="0.25 0.125 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
    </collision>
    <collision name="base_static_hip_front_right">
      <origin xyz="0.25 -0.125 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
    </collision>
    <collision name="base_static_hip_rear_left">
      <origin xyz="-0.25 0.125 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
    </collision>
    <collision name="base_static_hip_rear_right">
      <origin xyz="-0.25 -0.125 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
    </collision>
  </link>

  <!-- locked at 0 in the planning model (builder); published limits kept -->
  <joint name="torso_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="torso_2"/>
    <origin xyz="0.2 0 0.256" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="147" velocity="5.7"/>
  </joint>
  <link name="torso_2">
    <inertial>
      <origin xyz="-0.019497794 0.0045317835 0.13768283" rpy="0 0 0"/>
      <mass value="12.553731"/>
      <inertia ixx="0.063643392" ixy="8.939e-05" ixz="-0.00086873" iyy="0.02680235" iyz="-4.657e-05" izz="0.04743015"/>
    </inertial>
    <!-- static body (torso): our rough cover of the chest between the shoulders and the head/neck (head treated as rigid) -->
    <collision name="torso_static_chest">
      <origin xyz="-0.02 0 0.13" rpy="0 0 0"/>
      <geometry><box size="0.24 0.26 0.3"/></geometry>
    </collision>
    <collision name="torso_static_neck">
      <origin xyz="0 0 0.32" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
    </collision>
    <collision name="torso_static_head">
      <origin xyz="0.04 0 0.43" rpy="0 0 0"/>
      <geometry><box size="0.16 0.16 0.14"/></geometry>
    </collision>
  </link>

  <!-- ================= ARM 1 (left) ================= -->
  <joint name="j_arm1_1" type="revolute">
    <parent link="torso_2"/>
    <child link="arm1_1"/>
    <origin xyz="0.0457475 0.169137 0.116626" rpy="0.174533 0 -0.5235988"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.312" upper="1.615" effort="147" velocity="3.86"/>
  </joint>
  <link name="arm1_1">
    <inertial>
      <origin xyz="-0.0074457212 0.03410796 0.00010978102" rpy="0 0 0"/>
      <mass value="1.9628675"/>
      <inertia ixx="0.0053547717" ixy="0.00036428926" ixz="1.5089568e-05" iyy="0.0033923328" iyz="5.5692312e-05" izz="0.0068921413"/>
    </inertial>
    <collision name="arm1_1_s0">
      <origin xyz="0 0.012 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.068"/></geometry>
    </collision>
    <collision name="arm1_1_s1">
      <origin xyz="-0.045 0.04 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
    <collision name="arm1_1_s2">
      <origin xyz="-0.09015 0.062 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
  </link>
  <joint name="j_arm1_2" type="revolute">
    <parent link="arm1_1"/>
    <child link="arm1_2"/>
    <origin xyz="-0.09015 0.062 0" rpy="-0.1745327 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.02" upper="3.431" effort="147" velocity="3.86"/>
  </joint>
  <link name="arm1_2">
    <inertial>
      <origin xyz="0.058142302 5.7450803e-05 -0.077477683" rpy="0 0 0"/>
      <mass value="1.8595811"/>
      <inertia ixx="0.013776643" ixy="3.7788675e-05" ixz="0.0037690171" iyy="0.015677464" iyz="-9.4893549e-06" izz="0.0046317657"/>
    </inertial>
    <collision name="arm1_2_s0">
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
    <collision name="arm1_2_s1">
      <origin xyz="0.09015 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision name="arm1_2_s2">
      <origin xyz="0.09015 0 -0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision name="arm1_2_s3">
      <origin xyz="0.09015 0 -0.18" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
  </link>
  <joint name="j_arm1_3" type="revolute">
    <parent link="arm1_2"/>
    <child link="arm1_3"/>
    <origin xyz="0.09015 0 -0.21815" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.552" upper="2.566" effort="147" velocity="6.06"/>
  </joint>
  <link name="arm1_3">
    <inertial>
      <origin xyz="0.014625194 0.0008172672 -0.028333545" rpy="0 0 0"/>
      <mass value="1.6678109"/>
      <inertia ixx="0.0064480435" ixy="-0.00015639093" ixz="0.0012205359" iyy="0.0073372077" iyz="8.9941532e-05" izz="0.0036738448"/>
    </inertial>
    <collision name="arm1_3_s0">
      <origin xyz="0.012 0 -0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision name="arm1_3_s1">
      <origin xyz="0.045 0.025 -0.074" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
  </link>
  <joint name="j_arm1_4" type="revolute">
    <parent link="arm1_3"/>
    <child link="arm1_4"/>
    <origin xyz="0.045 0.05515 -0.074" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.465" upper="0.28" effort="147" velocity="6.06"/>
  </joint>
  <link name="arm1_4">
    <inertial>
      <origin xyz="-0.0076833067 -0.040302205 -0.043492779" rpy="0 0 0"/>
      <mass value="1.3157289"/>
      <inertia ixx="0.004330394" ixy="-0.00011737391" ixz="-0.00041923199" iyy="0.0038539919" iyz="-0.00079573038" izz="0.0017594689"/>
    </inertial>
    <collision name="arm1_4_s0">
      <origin xyz="0 -0.02 -0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
    <collision name="arm1_4_s1">
      <origin xyz="-0.012 -0.05 -0.075" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
  </link>
  <joint name="j_arm1_5" type="revolute">
    <parent link="arm1_4"/>
    <child link="arm1_5"/>
    <origin xyz="-0.015 -0.05515 -0.095" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.569" upper="2.562" effort="55" velocity="11.72"/>
  </joint>
  <link name="arm1_5">
    <inertial>
      <origin xyz="-0.00011079615 0.011590836 -0.07816026" rpy="0 0 0"/>
      <mass value="1.4908547"/>
      <inertia ixx="0.0085692128" ixy="1.7856252e-05" ixz="1.9379365e-05" iyy="0.0077454159" iyz="-0.00032860094" izz="0.0027441921"/>
    </inertial>
    <collision name="arm1_5_s0">
      <origin xyz="0 0.005 -0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.052"/></geometry>
    </collision>
    <collision name="arm1_5_s1">
      <origin xyz="0 0.012 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.052"/></geometry>
    </collision>
    <collision name="arm1_5_s2">
      <origin xyz="0 0.03 -0.14" rpy="0 0 0"/>
      <geometry><sphere radius="0.052"/></geometry>
    </collision>
  </link>
  <joint name="j_arm1_6" type="revolute">
    <parent link="arm1_5"/>
    <child link="arm1_6"/>
    <origin xyz="0 0.049 -0.156" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.529" upper="1.509" effort="55" velocity="11.72"/>
  </joint>
  <link name="arm1_6">
    <inertial>
      <origin xyz="-4.6502396e-06 -0.038014094 -0.069926878" rpy="0 0 0"/>
      <mass value="1.1263612"/>
      <inertia ixx="0.0051871784" ixy="2.724437e-05" ixz="2.2833496e-06" iyy="0.0048037789" iyz="-0.00072165653" izz="0.0012771388"/>
    </inertial>
    <collision name="arm1_6_s0">
      <origin xyz="0 -0.015 -0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision name="arm1_6_s1">
      <origin xyz="0 -0.04 -0.065" rpy="0 0 0"/>
      <geometry><sphere radius="0.048"/></geometry>
    </collision>
    <collision name="arm1_6_s2">
      <origin xyz="0 -0.049 -0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>
  <joint name="j_arm1_7" type="revolute">
    <parent link="arm1_6"/>
    <child link="arm1_7"/>
    <origin xyz="0 -0.049 -0.174" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.565" upper="2.569" effort="28.32" velocity="20.35"/>
  </joint>
  <link name="arm1_7">
    <inertial>
      <origin xyz="0 0 0.03127057" rpy="0 0 0"/>
      <mass value="0.27966428"/>
      <inertia ixx="0.00014415192" ixy="9.8651826e-08" ixz="0" iyy="0.0001441701" iyz="0" izz="6.0500616e-05"/>
    </inertial>
    <collision name="arm1_7_s0">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <!-- hand mounting flange (= arm_7 frame) -->
  <joint name="j_arm1_flange" type="fixed">
    <parent link="arm1_7"/>
    <child link="arm1_flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm1_flange"/>
  <!-- wrist force/torque sensor (published inertial; its collision cover is the first hand sphere) -->
  <joint name="j_ft_1" type="fixed">
    <parent link="arm1_7"/>
    <child link="ft_arm1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ft_arm1">
    <inertial>
      <origin xyz="8.2161929e-05 0.0026334189 -0.016465877" rpy="0 0 0"/>
      <mass value="0.37827821"/>
      <inertia ixx="0.00023321716" ixy="2.3681435e-06" ixz="-1.8039102e-06" iyy="0.00020626291" iyz="3.158829e-05" izz="0.00027399881"/>
    </inertial>
  </link>
  <!-- Heri hand (4 fingers) as one rigid body: no finger joints -->
  <joint name="j_left_hand" type="fixed">
    <parent link="ft_arm1"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="left_hand">
    <!-- mass: the published 1.27 kg ball-hand mass as a stand-in; COM and inertia: solid box over the hand envelope (rough) -->
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="1.27"/>
      <inertia ixx="0.0046" ixy="0" ixz="0" iyy="0.0053" iyz="0" izz="0.0014"/>
    </inertial>
    <collision name="left_hand_s0">
      <origin xyz="0 0 -0.018" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="left_hand_s1">
      <origin xyz="-0.0375 0 -0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s2">
      <origin xyz="-0.0125 0 -0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s3">
      <origin xyz="0.0125 0 -0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s4">
      <origin xyz="0.0375 0 -0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s5">
      <origin xyz="-0.0375 0 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s6">
      <origin xyz="-0.0125 0 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s7">
      <origin xyz="0.0125 0 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s8">
      <origin xyz="0.0375 0 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s9">
      <origin xyz="-0.0375 0 -0.115" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s10">
      <origin xyz="-0.0125 0 -0.115" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s11">
      <origin xyz="0.0125 0 -0.115" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s12">
      <origin xyz="0.0375 0 -0.115" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="left_hand_s13">
      <origin xyz="-0.036 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s14">
      <origin xyz="-0.036 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s15">
      <origin xyz="-0.036 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s16">
      <origin xyz="-0.036 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s17">
      <origin xyz="-0.036 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s18">
      <origin xyz="-0.036 0 -0.235" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s19">
      <origin xyz="-0.012 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s20">
      <origin xyz="-0.012 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s21">
      <origin xyz="-0.012 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s22">
      <origin xyz="-0.012 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s23">
      <origin xyz="-0.012 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s24">
      <origin xyz="-0.012 0 -0.235" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s25">
      <origin xyz="0.012 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s26">
      <origin xyz="0.012 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s27">
      <origin xyz="0.012 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s28">
      <origin xyz="0.012 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s29">
      <origin xyz="0.012 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s30">
      <origin xyz="0.012 0 -0.235" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s31">
      <origin xyz="0.036 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s32">
      <origin xyz="0.036 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s33">
      <origin xyz="0.036 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s34">
      <origin xyz="0.036 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s35">
      <origin xyz="0.036 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision name="left_hand_s36">
      <origin xyz="0.036 0 -0.235" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
  </link>
  <!-- grasp centre between the fingers (approximate) -->
  <joint name="j_left_hand_tcp" type="fixed">
    <parent link="left_hand"/>
    <child link="left_hand_tcp"/>
    <origin xyz="0 0 -0.17" rpy="0 0 0"/>
  </joint>
  <link name="left_hand_tcp"/>

  <!-- ================= ARM 2 (right) ================= -->
  <joint name="j_arm2_1" type="revolute">
    <parent link="torso_2"/>
    <child link="arm2_1"/>
    <origin xyz="0.0457475 -0.169137 0.116626" rpy="-0.174533 0 0.5235988"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.3458" upper="1.6012" effort="147" velocity="3.86"/>
  </joint>
  <link name="arm2_1">
    <inertial>
      <origin xyz="-0.0074457212 -0.03410796 0.00010978102" rpy="0 0 0"/>
      <mass value="1.9628675"/>
      <inertia ixx="0.0053547717" ixy="-0.00036428926" ixz="1.5089568e-05" iyy="0.0033923328" iyz="-5.5692312e-05" izz="0.0068921413"/>
    </inertial>
    <collision name="arm2_1_s0">
      <origin xyz="0 -0.012 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.068"/></geometry>
    </collision>
    <collision name="arm2_1_s1">
      <origin xyz="-0.045 -0.04 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
    <collision name="arm2_1_s2">
      <origin xyz="-0.09015 -0.062 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
  </link>
  <joint name="j_arm2_2" type="revolute">
    <parent link="arm2_1"/>
    <child link="arm2_2"/>
    <origin xyz="-0.09015 -0.062 0" rpy="0.1745327 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.4258" upper="-0.0138" effort="147" velocity="3.86"/>
  </joint>
  <link name="arm2_2">
    <inertial>
      <origin xyz="0.058142302 -5.7450803e-05 -0.077477683" rpy="0 0 0"/>
      <mass value="1.8595811"/>
      <inertia ixx="0.013776643" ixy="-3.7788675e-05" ixz="0.0037690171" iyy="0.015677464" iyz="9.4893549e-06" izz="0.0046317657"/>
    </inertial>
    <collision name="arm2_2_s0">
      <origin xyz="0.045 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.066"/></geometry>
    </collision>
    <collision name="arm2_2_s1">
      <origin xyz="0.09015 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision name="arm2_2_s2">
      <origin xyz="0.09015 0 -0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision name="arm2_2_s3">
      <origin xyz="0.09015 0 -0.18" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
  </link>
  <joint name="j_arm2_3" type="revolute">
    <parent link="arm2_2"/>
    <child link="arm2_3"/>
    <origin xyz="0.09015 0 -0.21815" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5614" upper="2.5606" effort="147" velocity="6.06"/>
  </joint>
  <link name="arm2_3">
    <inertial>
      <origin xyz="0.014625194 -0.0008172672 -0.028333545" rpy="0 0 0"/>
      <mass value="1.6678109"/>
      <inertia ixx="0.0064480435" ixy="0.00015639093" ixz="0.0012205359" iyy="0.0073372077" iyz="-8.9941532e-05" izz="0.0036738448"/>
    </inertial>
    <collision name="arm2_3_s0">
      <origin xyz="0.012 0 -0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <collision name="arm2_3_s1">
      <origin xyz="0.045 -0.025 -0.074" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
  </link>
  <joint name="j_arm2_4" type="revolute">
    <parent link="arm2_3"/>
    <child link="arm2_4"/>
    <origin xyz="0.045 -0.05515 -0.074" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4794" upper="0.2886" effort="147" velocity="6.06"/>
  </joint>
  <link name="arm2_4">
    <inertial>
      <origin xyz="-0.0076833067 0.040302205 -0.043492779" rpy="0 0 0"/>
      <mass value="1.3157289"/>
      <inertia ixx="0.004330394" ixy="0.00011737391" ixz="-0.00041923199" iyy="0.0038539919" iyz="0.00079573038" izz="0.0017594689"/>
    </inertial>
    <collision name="arm2_4_s0">
      <origin xyz="0 0.02 -0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.058"/></geometry>
    </collision>
    <collision name="arm2_4_s1">
      <origin xyz="-0.012 0.05 -0.075" rpy="0 0 0"/>
      <geometry><sphere radius="0.056"/></geometry>
    </collision>
  </link>
  <joint name="j_arm2_5" type="revolute">
    <parent link="arm2_4"/>
    <child link="arm2_5"/>
    <origin xyz="-0.015 0.05515 -0.095" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5394" upper="2.5546" effort="55" velocity="11.72"/>
  </joint>
  <link name="arm2_5">
    <inertial>
      <origin xyz="-0.00011079615 -0.011590836 -0.07816026" rpy="0 0 0"/>
      <mass value="1.4908547"/>
      <inertia ixx="0.0085692128" ixy="-1.7856252e-05" ixz="1.9379365e-05" iyy="0.0077454159" iyz="0.00032860094" izz="0.0027441921"/>
    </inertial>
    <collision name="arm2_5_s0">
      <origin xyz="0 -0.005 -0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.052"/></geometry>
    </collision>
    <collision name="arm2_5_s1">
      <origin xyz="0 -0.012 -0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.052"/></geometry>
    </collision>
    <collision name="arm2_5_s2">
      <origin xyz="0 -0.03 -0.14" rpy="0 0 0"/>
      <geometry><sphere radius="0.052"/></geometry>
    </collision>
  </link>
  <joint name="j_arm2_6" type="revolute">
    <parent link="arm2_5"/>
    <child link="arm2_6"/>
    <origin xyz="0 -0.049 -0.156" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5154" upper="1.5156" effort="55" velocity="11.72"/>
  </joint>
  <link name="arm2_6">
    <inertial>
      <origin xyz="-4.6502396e-06 0.038014094 -0.069926878" rpy="0 0 0"/>
      <mass value="1.1263612"/>
      <inertia ixx="0.0051871784" ixy="-2.724437e-05" ixz="2.2833496e-06" iyy="0.0048037789" iyz="0.00072165653" izz="0.0012771388"/>
    </inertial>
    <collision name="arm2_6_s0">
      <origin xyz="0 0.015 -0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision name="arm2_6_s1">
      <origin xyz="0 0.04 -0.065" rpy="0 0 0"/>
      <geometry><sphere radius="0.048"/></geometry>
    </collision>
    <collision name="arm2_6_s2">
      <origin xyz="0 0.049 -0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.046"/></geometry>
    </collision>
  </link>
  <joint name="j_arm2_7" type="revolute">
    <parent link="arm2_6"/>
    <child link="arm2_7"/>
    <origin xyz="0 0.049 -0.174" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5554" upper="2.5686" effort="28.32" velocity="20.35"/>
  </joint>
  <link name="arm2_7">
    <inertial>
      <origin xyz="0 0 0.03127057" rpy="0 0 0"/>
      <mass value="0.27966428"/>
      <inertia ixx="0.00014415192" ixy="-9.8651826e-08" ixz="0" iyy="0.0001441701" iyz="0" izz="6.0500616e-05"/>
    </inertial>
    <collision name="arm2_7_s0">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <!-- hand mounting flange (= arm_7 frame) -->
  <joint name="j_arm2_flange" type="fixed">
    <parent link="arm2_7"/>
    <child link="arm2_flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="arm2_flange"/>
  <!-- wrist force/torque sensor (published inertial; its collision cover is the first hand sphere) -->
  <joint name="j_ft_2" type="fixed">
    <parent link="arm2_7"/>
    <child link="ft_arm2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ft_arm2">
    <inertial>
      <origin xyz="8.2161929e-05 -0.0026334189 -0.016465877" rpy="0 0 0"/>
      <mass value="0.37827821"/>
      <inertia ixx="0.00023321716" ixy="-2.3681435e-06" ixz="-1.8039102e-06" iyy="0.00020626291" iyz="-3.158829e-05" izz="0.00027399881"/>
    </inertial>
  </link>
  <!-- Schunk SVH hand (5 fingers) as one rigid body: no finger joints -->
  <joint name="j_right_hand" type="fixed">
    <parent link="ft_arm2"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="right_hand">
    <!-- mass: the published 1.27 kg ball-hand mass as a stand-in; COM and inertia: solid box over the hand envelope (rough) -->
    <inertial>
      <origin xyz="0.005 0 -0.125" rpy="0 0 0"/>
      <mass value="1.27"/>
      <inertia ixx="0.0042" ixy="0" ixz="0" iyy="0.0051" iyz="0" izz="0.0017"/>
    </inertial>
    <collision name="right_hand_s0">
      <origin xyz="0 0 -0.018" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="right_hand_s1">
      <origin xyz="-0.033 0 -0.058" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s2">
      <origin xyz="-0.011 0 -0.058" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s3">
      <origin xyz="0.011 0 -0.058" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s4">
      <origin xyz="0.033 0 -0.058" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s5">
      <origin xyz="-0.033 0 -0.088" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s6">
      <origin xyz="-0.011 0 -0.088" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s7">
      <origin xyz="0.011 0 -0.088" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s8">
      <origin xyz="0.033 0 -0.088" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s9">
      <origin xyz="-0.033 0 -0.118" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s10">
      <origin xyz="-0.011 0 -0.118" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s11">
      <origin xyz="0.011 0 -0.118" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s12">
      <origin xyz="0.033 0 -0.118" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="right_hand_s13">
      <origin xyz="0.048 0.01 -0.075" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
    <collision name="right_hand_s14">
      <origin xyz="-0.03 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s15">
      <origin xyz="-0.03 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s16">
      <origin xyz="-0.03 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s17">
      <origin xyz="-0.03 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s18">
      <origin xyz="-0.03 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s19">
      <origin xyz="-0.01 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s20">
      <origin xyz="-0.01 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s21">
      <origin xyz="-0.01 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s22">
      <origin xyz="-0.01 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s23">
      <origin xyz="-0.01 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s24">
      <origin xyz="0.01 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s25">
      <origin xyz="0.01 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s26">
      <origin xyz="0.01 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s27">
      <origin xyz="0.01 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s28">
      <origin xyz="0.01 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s29">
      <origin xyz="0.03 0 -0.145" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s30">
      <origin xyz="0.03 0 -0.163" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s31">
      <origin xyz="0.03 0 -0.181" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s32">
      <origin xyz="0.03 0 -0.199" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s33">
      <origin xyz="0.03 0 -0.217" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s34">
      <origin xyz="0.063 0.0175 -0.0935" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s35">
      <origin xyz="0.0732 0.0226 -0.1062" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s36">
      <origin xyz="0.0834 0.0277 -0.1188" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s37">
      <origin xyz="0.0936 0.0328 -0.1314" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision name="right_hand_s38">
      <origin xyz="0.1038 0.0379 -0.144" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
  </link>
  <!-- grasp centre between the fingers (approximate) -->
  <joint name="j_right_hand_tcp" type="fixed">
    <parent link="right_hand"/>
    <child link="right_hand_tcp"/>
    <origin xyz="0 0 -0.17" rpy="0 0 0"/>
  </joint>
  <link name="right_hand_tcp"/>

</robot>
