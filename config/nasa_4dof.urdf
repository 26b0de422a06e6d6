<?xml version="1.0"?>
<!--
  The report's example (CMU-RI-TR-88-17, §8 and appendix): NASA's 4-DOF
  traction-drive arm, the same arm as the DH table of config/nasa_4dof.yaml.

  The report gives the kinematics but NO link lengths, masses or inertias:
  l1 = 0.5 m, l2 = l3 = 1.0 m and the two 10 kg links (centre of mass at their
  middle, inertia diag(0.01, 10/12, 10/12) kg m^2) are ASSUMPTIONS of this
  project, not the report's data. The report sets no joint limits: the joints
  are continuous without <limit> (no position, speed or effort limits).

  From the DH table (frame i = frame i-1 . Rz(q_i) Tx(a_i) Rx(alpha_i)), each
  joint's origin is the previous row's Tx(a) Rx(alpha); link_i is the body
  that moves with joint i, in the frame of its joint. The end-effector point E
  (origin of DH frame 4) is the origin of link end_effector.

  Chain: robot.base_link = base_link, robot.tip_link = end_effector.
-->
<robot name="nasa_4dof">
  <link name="base_link"/>

  <!-- A0 = Tx(l1): link 1 of the report is rigid, part of the base. -->
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_1"/>  <!-- traction-drive joint body: massless -->

  <joint name="joint_2" type="continuous">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>  <!-- a1 = 0, alpha1 = -pi/2 -->
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_2">  <!-- l2 = 1.0 m, 10 kg -->
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.8333333333333334" iyz="0" izz="0.8333333333333334"/>
    </inertial>
  </link>

  <joint name="joint_3" type="continuous">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="1 0 0" rpy="1.5707963267948966 0 0"/>  <!-- a2 = l2, alpha2 = pi/2 -->
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_3"/>  <!-- traction-drive joint body: massless -->

  <joint name="joint_4" type="continuous">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>  <!-- a3 = 0, alpha3 = pi/2 -->
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_4">  <!-- l3 = 1.0 m, 10 kg -->
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.8333333333333334" iyz="0" izz="0.8333333333333334"/>
    </inertial>
  </link>

  <joint name="end_effector_joint" type="fixed">
    <parent link="link_4"/>
    <child link="end_effector"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>  <!-- a4 = l3, alpha4 = 0 -->
  </joint>
  <link name="end_effector"/>
</robot>
