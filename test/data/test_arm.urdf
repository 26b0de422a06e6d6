<?xml version="1.0"?>
<!--
  A made-up arm (test data, not a robot) that exercises every rule of the URDF reader:

  * world (the URDF's root) - fixed, rotated - base_link; a camera mast on its own
    revolute joint hangs off base_link (another branch from the chain's root: base);
  * the chain base_link -> tool0: revolute j1 (rotated origin, tilted axis), a cover
    on a fixed joint merged into link1, prismatic j2 (tilted axis), massless link2,
    continuous j3 with URDF's default axis (no <axis>), revolute j4 about -z, then
    two fixed joints (flange, tool0);
  * hanging off the chain: a camera (fixed) and a pan unit (revolute, held at zero)
    on link3, two fingers past the tip (prismatic; one a mimic joint);
  * full inertia tensors, inertial origins with rpy, a link without <inertial>.
-->
<robot name="test_arm">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.2 -0.1 0.3"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="50"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>

  <joint name="mast_joint" type="revolute">
    <parent link="base_link"/>
    <child link="mast"/>
    <origin xyz="-0.3 0.1 0.2" rpy="0 0.3 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
  </joint>
  <link name="mast">
    <inertial>
      <origin xyz="0 0 0.2"/>
      <mass value="2"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.002"/>
    </inertial>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.05 0.02 0.25" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-3" upper="3" velocity="2.5" effort="120"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.02 -0.03 0.1" rpy="0.3 -0.2 0.5"/>
      <mass value="4"/>
      <inertia ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04" iyz="0.003" izz="0.03"/>
    </inertial>
  </link>
  <joint name="j1_cover" type="fixed">
    <parent link="link1"/>
    <child link="cover1"/>
    <origin xyz="0.1 0.05 0.15" rpy="0.4 0.2 -0.6"/>
  </joint>
  <link name="cover1">
    <inertial>
      <origin xyz="0.01 0.02 -0.03" rpy="-0.1 0.5 0.2"/>
      <mass value="1.5"/>
      <inertia ixx="0.006" ixy="-0.0005" ixz="0.0003" iyy="0.008" iyz="0.0004" izz="0.005"/>
    </inertial>
  </link>

  <joint name="j2" type="prismatic">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.3 0.05 0.2" rpy="-0.4 0.1 0.2"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit lower="-0.5" upper="0.5" velocity="0.5" effort="300"/>
  </joint>
  <link name="link2"/>

  <joint name="j3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.1 0.2 0.05" rpy="0.7 0.3 -0.6"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="-0.14 0.01 0.02" rpy="0.2 0.6 -0.7"/>
      <mass value="2.5"/>
      <inertia ixx="0.015" ixy="0.001" ixz="0.0005" iyy="0.02" iyz="-0.0008" izz="0.012"/>
    </inertial>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="link3"/>
    <child link="camera"/>
    <origin xyz="-0.1 0.08 0.03" rpy="0 -0.5 1.2"/>
  </joint>
  <link name="camera">
    <inertial>
      <origin xyz="0.02 0 0.01"/>
      <mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="pan_joint" type="revolute">
    <parent link="link3"/>
    <child link="pan_unit"/>
    <origin xyz="-0.2 -0.05 0.06" rpy="0.3 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="1" effort="5"/>
  </joint>
  <link name="pan_unit">
    <inertial>
      <origin xyz="0.03 0.01 0.02" rpy="0.1 0.2 0.3"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0.00001" ixz="0" iyy="0.0003" iyz="0" izz="0.00025"/>
    </inertial>
  </link>

  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.3 -0.02 0.04" rpy="-0.2 -0.3 0.4"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.5" upper="2.5" velocity="3" effort="40"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.01 -0.02 0.05" rpy="0.9 -0.5 0.1"/>
      <mass value="1.2"/>
      <inertia ixx="0.003" ixy="0.0002" ixz="0.0001" iyy="0.004" iyz="-0.0003" izz="0.0025"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link4"/>
    <child link="flange"/>
    <origin xyz="0.02 0.01 0.12" rpy="0.1 0.2 -0.3"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0.01"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0.02 0.05" rpy="0 0 0.7"/>
  </joint>
  <link name="tool0"/>

  <joint name="finger_left_joint" type="prismatic">
    <parent link="tool0"/>
    <child link="finger_left"/>
    <origin xyz="0 0.03 0.04"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="20"/>
  </joint>
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0.005 0.02"/>
      <mass value="0.2"/>
      <inertia ixx="0.00004" ixy="0" ixz="0" iyy="0.00004" iyz="0" izz="0.00001"/>
    </inertial>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="tool0"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.03 0.04" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="20"/>
    <mimic joint="finger_left_joint"/>
  </joint>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 0.005 0.02"/>
      <mass value="0.2"/>
      <inertia ixx="0.00004" ixy="0" ixz="0" iyy="0.00004" iyz="0" izz="0.00001"/>
    </inertial>
  </link>
</robot>
