<?xml version="1.0"?>
<!--
  station_arm_7dof: a 7-joint station arm at the size of SSRMS / Canadarm2
  (this project's design and assumptions, not a real robot's data).

  It is config/space_arm_7dof.urdf made geometrically similar at station scale:
  every length x4.5, every mass x17.65 (1800 kg / 102 kg), so every inertia
  x357 (mass scale x length scale squared). Same layout: shoulder roll - yaw -
  pitch, boom 1, elbow pitch, boom 2, wrist pitch - yaw - roll, end effector on
  a fixed joint past the wrist roll; at q = 0 the arm stands straight up (+z).

  Sizes: booms 6.75 m (carbon tubes, mean radius 0.45 m, 423.5 kg each),
  joints about 7 m apart, reach from the shoulder about 17 to 18 m (SSRMS:
  17.6 m), 1800 kg in all (SSRMS: about 1800 kg). Every tensor is the space
  arm's scaled: positive definite, meets the triangle inequality.

  Limits, this project's assumptions for a station arm:
  * position: +-270 deg, the elbow +-150 deg (as the space arm);
  * speed: 0.07 rad/s (4 deg/s) at every joint, the order of SSRMS's joint rates;
  * effort: 5000 N m (shoulder), 4000 (elbow), 2000 (wrist pitch, yaw),
    1000 (wrist roll);
  * acceleration (not part of URDF: config/station_arm_7dof.yaml,
    joint_limits.*): 0.02 rad/s^2 (shoulder, elbow), 0.03 (wrist pitch, yaw),
    0.04 (wrist roll).
  The default motion of config/station_arm_7dof.yaml (1.5 m in 30 s) needs
  a small part of them with the fixed and pinv methods (see that file).

  Chain: robot.base_link = base_link, robot.tip_link = end_effector.
-->
<robot name="station_arm_7dof">
  <link name="base_link"/>

  <!-- ================= shoulder ================= -->
  <joint name="shoulder_roll_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_roll_link"/>
    <origin xyz="0 0 1.125" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.712" upper="4.712" velocity="0.07" effort="5000"/>
  </joint>
  <link name="shoulder_roll_link">  <!-- cylinder along z, r 0.63 m, h 1.35 m, 176.47 kg -->
    <inertial>
      <origin xyz="0.09 0 0.675" rpy="0 0 0"/>
      <mass value="176.47"/>
      <inertia ixx="44.308" ixy="-0.0071471" ixz="0.15724" iyy="44.29" iyz="0.43597" izz="35.042"/>
    </inertial>
  </link>

  <joint name="shoulder_yaw_joint" type="revolute">
    <parent link="shoulder_roll_link"/>
    <child link="shoulder_yaw_link"/>
    <origin xyz="0 0 1.35" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.07" effort="5000"/>
  </joint>
  <link name="shoulder_yaw_link">  <!-- box 1.17 x 1.17 x 1.35 m, 141.18 kg -->
    <inertial>
      <origin xyz="0 0.045 0.54" rpy="0 0 0"/>
      <mass value="141.18"/>
      <inertia ixx="37.54" ixy="0.017868" ixz="-0.15366" iyy="37.483" iyz="0.57176" izz="32.276"/>
    </inertial>
  </link>

  <joint name="shoulder_pitch_joint" type="revolute">
    <parent link="shoulder_yaw_link"/>
    <child link="shoulder_pitch_link"/>
    <origin xyz="0 0 1.125" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.07" effort="5000"/>
  </joint>
  <link name="shoulder_pitch_link">  <!-- cylinder along y, r 0.585 m, h 1.44 m, 141.18 kg -->
    <inertial>
      <origin xyz="0 0.45 0" rpy="0 0 0"/>
      <mass value="141.18"/>
      <inertia ixx="36.457" ixy="0.42882" ixz="0.021441" iyy="24.204" iyz="-0.61107" izz="36.443"/>
    </inertial>
  </link>

  <!-- boom 1: its own link on a fixed joint, lumped into shoulder_pitch_link by the planner -->
  <joint name="boom_1_joint" type="fixed">
    <parent link="shoulder_pitch_link"/>
    <child link="boom_1"/>
    <origin xyz="0 0.9 0.225" rpy="0 0 0"/>
  </joint>
  <link name="boom_1">
    <inertial>
      <origin xyz="0 0 3.375" rpy="0 0 0"/>
      <mass value="423.53"/>
      <inertia ixx="1651" ixy="0" ixz="0" iyy="1651" iyz="0" izz="85.765"/>
    </inertial>
  </link>

  <!-- ================= elbow ================= -->
  <joint name="elbow_pitch_joint" type="revolute">
    <parent link="boom_1"/>
    <child link="elbow_link"/>
    <origin xyz="0 0 6.975" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.618" upper="2.618" velocity="0.07" effort="4000"/>
  </joint>
  <link name="elbow_link">  <!-- cylinder along y, r 0.585 m, h 1.44 m, 141.18 kg -->
    <inertial>
      <origin xyz="0 -0.45 0" rpy="0 0 0"/>
      <mass value="141.18"/>
      <inertia ixx="36.436" ixy="0.67182" ixz="-0.039309" iyy="24.239" iyz="0.73257" izz="36.429"/>
    </inertial>
  </link>

  <joint name="boom_2_joint" type="fixed">
    <parent link="elbow_link"/>
    <child link="boom_2"/>
    <origin xyz="0 -0.9 0.225" rpy="0 0 0"/>
  </joint>
  <link name="boom_2">
    <inertial>
      <origin xyz="0 0 3.375" rpy="0 0 0"/>
      <mass value="423.53"/>
      <inertia ixx="1651" ixy="0" ixz="0" iyy="1651" iyz="0" izz="85.765"/>
    </inertial>
  </link>

  <!-- ================= wrist ================= -->
  <joint name="wrist_pitch_joint" type="revolute">
    <parent link="boom_2"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 6.975" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.07" effort="2000"/>
  </joint>
  <link name="wrist_pitch_link">  <!-- cylinder along y, r 0.495 m, h 1.17 m, 105.88 kg -->
    <inertial>
      <origin xyz="0 0 0.36" rpy="0 0 0"/>
      <mass value="105.88"/>
      <inertia ixx="18.507" ixy="0.56462" ixz="0.028588" iyy="13.043" iyz="-0.27874" izz="18.55"/>
    </inertial>
  </link>

  <joint name="wrist_yaw_joint" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="wrist_yaw_link"/>
    <origin xyz="0 0 1.125" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.07" effort="2000"/>
  </joint>
  <link name="wrist_yaw_link">  <!-- cylinder along x, r 0.495 m, h 1.17 m, 105.88 kg -->
    <inertial>
      <origin xyz="0 0 0.36" rpy="0 0 0"/>
      <mass value="105.88"/>
      <inertia ixx="13.008" ixy="0.27874" ixz="0.33591" iyy="18.55" iyz="-0.017868" izz="18.543"/>
    </inertial>
  </link>

  <joint name="wrist_roll_joint" type="revolute">
    <parent link="wrist_yaw_link"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0 1.125" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.712" upper="4.712" velocity="0.07" effort="1000"/>
  </joint>
  <link name="wrist_roll_link">  <!-- cylinder along z, r 0.36 m, h 0.9 m, 52.941 kg -->
    <inertial>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <mass value="52.941"/>
      <inertia ixx="5.2888" ixy="0" ixz="0.035735" iyy="5.2888" iyz="0.035735" izz="3.4306"/>
    </inertial>
  </link>

  <!-- the end effector (latching end effector / grapple), merged into wrist_roll_link -->
  <joint name="end_effector_joint" type="fixed">
    <parent link="wrist_roll_link"/>
    <child link="end_effector"/>
    <origin xyz="0 0 0.9" rpy="0 0 0"/>
  </joint>
  <link name="end_effector">  <!-- cylinder along z, r 0.45 m, h 1.125 m, 88.235 kg -->
    <inertial>
      <origin xyz="0 0 0.5625" rpy="0 0 0"/>
      <mass value="88.235"/>
      <inertia ixx="13.772" ixy="0" ixz="0" iyy="13.772" iyz="0" izz="8.9338"/>
    </inertial>
  </link>
</robot>
