<?xml version="1.0"?>
<!--
  space_arm_7dof: a 7-joint station arm in the layout of SSRMS / Canadarm2,
  scaled down (this project's design, not a real robot's data):

    shoulder roll - yaw - pitch, boom 1, elbow pitch, boom 2, wrist pitch - yaw - roll,
    end effector on a fixed joint past the wrist roll.

  At q = 0 the arm stands straight up (+z) from base_link, the station-side
  mounting plate. Roll axes are z, yaw axes x, pitch axes y (shoulder, elbow
  and wrist pitch are parallel). Boom 1 sits 0.2 m to the side of the shoulder
  (+y), the elbow brings boom 2 back onto the centre line, so the booms can
  fold past each other. Reach from the shoulder about 4 m; 102 kg in all.

  Bodies (centre of mass and inertia about it in the link frame):
  * booms: thin-walled carbon tubes, 1.5 m, mean radius 0.1 m, 24 kg:
    I_axial = m r^2 = 0.24, I_transverse = m (r^2/2 + L^2/12) = 4.62 kg m^2;
  * joint housings: solid cylinders or boxes (motor, gearbox, electronics);
    their contents sit off-axis, so their principal axes are turned a few
    degrees from the link frame: full tensors, products of inertia non-zero;
  * the wrist roll link is light with a small axial inertia (0.0096 kg m^2):
    together with the end effector 0.035 kg m^2 about the roll axis.
  Every tensor is positive definite and meets the triangle inequality.

  Limits (<limit>): position +-270 deg as on the large station arms (+-150 deg
  at the elbow, whose booms would otherwise collide). Speeds 0.5 rad/s at the
  shoulder and elbow, 0.8 at the wrist, 1.0 at the wrist roll; efforts 400,
  250, 60 and 30 N m. The default motion of config/space_arm_7dof.yaml (1 m in
  2 s) needs at most 0.26 rad/s and 124 N m with the `fixed` and `pinv`
  methods: about half the speed limits and a third of the effort limits.
  Acceleration limits are not part of URDF: they are in the yaml
  (joint_limits.*, MoveIt's layout).

  Chain: robot.base_link = base_link, robot.tip_link = end_effector.
-->
<robot name="space_arm_7dof">
  <link name="base_link"/>

  <!-- ================= shoulder ================= -->
  <joint name="shoulder_roll_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_roll_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.712" upper="4.712" velocity="0.5" effort="400"/>
  </joint>
  <link name="shoulder_roll_link">  <!-- cylinder along z, r 0.14 m, h 0.3 m, 10 kg -->
    <inertial>
      <origin xyz="0.02 0 0.15" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.12399" ixy="-0.00002" ixz="0.00044" iyy="0.12394" iyz="0.00122" izz="0.09806"/>
    </inertial>
  </link>

  <joint name="shoulder_yaw_joint" type="revolute">
    <parent link="shoulder_roll_link"/>
    <child link="shoulder_yaw_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.5" effort="400"/>
  </joint>
  <link name="shoulder_yaw_link">  <!-- box 0.26 x 0.26 x 0.3 m, 8 kg -->
    <inertial>
      <origin xyz="0 0.01 0.12" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.10505" ixy="0.00005" ixz="-0.00043" iyy="0.10489" iyz="0.0016" izz="0.09032"/>
    </inertial>
  </link>

  <joint name="shoulder_pitch_joint" type="revolute">
    <parent link="shoulder_yaw_link"/>
    <child link="shoulder_pitch_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.5" effort="400"/>
  </joint>
  <link name="shoulder_pitch_link">  <!-- cylinder along y, r 0.13 m, h 0.32 m, 8 kg -->
    <inertial>
      <origin xyz="0 0.1 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.10202" ixy="0.0012" ixz="0.00006" iyy="0.06773" iyz="-0.00171" izz="0.10198"/>
    </inertial>
  </link>

  <!-- boom 1: its own link on a fixed joint, lumped into shoulder_pitch_link by the planner -->
  <joint name="boom_1_joint" type="fixed">
    <parent link="shoulder_pitch_link"/>
    <child link="boom_1"/>
    <origin xyz="0 0.2 0.05" rpy="0 0 0"/>
  </joint>
  <link name="boom_1">
    <inertial>
      <origin xyz="0 0 0.75" rpy="0 0 0"/>
      <mass value="24"/>
      <inertia ixx="4.62" ixy="0" ixz="0" iyy="4.62" iyz="0" izz="0.24"/>
    </inertial>
  </link>

  <!-- ================= elbow ================= -->
  <joint name="elbow_pitch_joint" type="revolute">
    <parent link="boom_1"/>
    <child link="elbow_link"/>
    <origin xyz="0 0 1.55" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.618" upper="2.618" velocity="0.5" effort="250"/>
  </joint>
  <link name="elbow_link">  <!-- cylinder along y, r 0.13 m, h 0.32 m, 8 kg -->
    <inertial>
      <origin xyz="0 -0.1 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.10196" ixy="0.00188" ixz="-0.00011" iyy="0.06783" iyz="0.00205" izz="0.10194"/>
    </inertial>
  </link>

  <joint name="boom_2_joint" type="fixed">
    <parent link="elbow_link"/>
    <child link="boom_2"/>
    <origin xyz="0 -0.2 0.05" rpy="0 0 0"/>
  </joint>
  <link name="boom_2">
    <inertial>
      <origin xyz="0 0 0.75" rpy="0 0 0"/>
      <mass value="24"/>
      <inertia ixx="4.62" ixy="0" ixz="0" iyy="4.62" iyz="0" izz="0.24"/>
    </inertial>
  </link>

  <!-- ================= wrist ================= -->
  <joint name="wrist_pitch_joint" type="revolute">
    <parent link="boom_2"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 1.55" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.8" effort="60"/>
  </joint>
  <link name="wrist_pitch_link">  <!-- cylinder along y, r 0.11 m, h 0.26 m, 6 kg -->
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.05179" ixy="0.00158" ixz="0.00008" iyy="0.0365" iyz="-0.00078" izz="0.05191"/>
    </inertial>
  </link>

  <joint name="wrist_yaw_joint" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="wrist_yaw_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-4.712" upper="4.712" velocity="0.8" effort="60"/>
  </joint>
  <link name="wrist_yaw_link">  <!-- cylinder along x, r 0.11 m, h 0.26 m, 6 kg -->
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.0364" ixy="0.00078" ixz="0.00094" iyy="0.05191" iyz="-0.00005" izz="0.05189"/>
    </inertial>
  </link>

  <joint name="wrist_roll_joint" type="revolute">
    <parent link="wrist_yaw_link"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.712" upper="4.712" velocity="1.0" effort="30"/>
  </joint>
  <link name="wrist_roll_link">  <!-- cylinder along z, r 0.08 m, h 0.2 m, 3 kg -->
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0148" ixy="0" ixz="0.0001" iyy="0.0148" iyz="0.0001" izz="0.0096"/>
    </inertial>
  </link>

  <!-- the end effector (latching end effector / grapple), merged into wrist_roll_link -->
  <joint name="end_effector_joint" type="fixed">
    <parent link="wrist_roll_link"/>
    <child link="end_effector"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>
  <link name="end_effector">  <!-- cylinder along z, r 0.1 m, h 0.25 m, 5 kg -->
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.03854" ixy="0" ixz="0" iyy="0.03854" iyz="0" izz="0.025"/>
    </inertial>
  </link>
</robot>
