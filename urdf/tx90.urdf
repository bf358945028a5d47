<?xml version="1.0"?>
<!--
  Staubli TX90 (6 DOF) with a flat visual marker on the flange, for vs6d-sim.

  KINEMATICS. Standard DH T = Rz(theta+q) Tz(d) Tx(a) Rx(alpha) with
  (d, theta offset, a, alpha) = (0.478, 0, 0.05, -90deg), (0, -90deg, 0.425, 0),
  (0.05, -90deg, 0, -90deg), (0.425, 0, 0, 90deg), (0, 180deg, 0, 90deg), (0.1, 0, 0, 0),
  as in the Robotics Library model rl-examples/rlkin/staeubli-tx90.xml and ROS-Industrial
  staubli_experimental/staubli_tx90_support/urdf/tx90_macro.xacro. Written here the ROS way:
  every link frame is parallel to the base at q = 0 (the arm points straight up), so the joint
  origins are pure translations and the axes are z, y, y, z, y, z. Check values: at q = 0 the
  flange is at (0.05, 0.05, 1.428) m with identity rotation; at q3 = +90deg it is at
  (0.575, 0.05, 0.903) m.

  LIMITS. Position limits, maximum speeds and maximum torques (effort) from the same xacro,
  which cites the Staubli instruction manual (joint 1 effort 318 N.m is the floor-mounted value).

  FRICTION (<dynamics>). Not published. Small viscous (damping, N.m.s/rad) and Coulomb
  (friction, N.m) values chosen by this project: about 1 % of the torque limit for Coulomb on
  joints 1-3; on the wrist (4-6) sized to the links' own inertia instead, since no motor rotor
  inertia (armature) is modelled and the wrist links alone are very light (M66 ~ 2e-4 kg.m2).
  The plant reads them and a scenario may scale or switch them off.

  INERTIALS. No identified TX90 dynamic parameters are published. Source: the ROS-Industrial
  xacro above, whose values were computed from CAD meshes at water density (53.296533 kg in
  all, against about 111 kg for the real arm). Corrections made here:
   1. Every mass and every inertia entry is scaled by k = 111 / 53.296533 = 2.082687 (same
      geometry, denser material), so the arm with its base weighs 111.0 kg.
   2. Centres of mass checked against each link's extent, in the link frames used here:
      - base_link, link_1: kept (inside the base and the turret, below the shoulder axis).
      - link_2: CAD y = 0.221181 lies 0.17 m outside the upper arm, whose joint axes sit at
        y = 0 (shoulder) and y = 0.05 (elbow origin); set to y = 0.025, midway. x, z kept
        (z = 0.173 lies along the 0.425 m arm, nearer the heavy shoulder).
      - link_3, link_4, link_5, link_6: the CAD values carry the +0.05 m y offset of their mesh
        frames; the wrist axis is at y = 0 in these link frames, so 0.05 is subtracted from y.
      - link_5: its frame sits at the wrist centre and the wrist housing spans about +-0.06 m
        around it, but the CAD z = 0.222823 is 0.2 m away (the mesh frame's offset);
        0.2 is subtracted from z (z = 0.022823).
   3. Inertia tensors are about the centre of mass, axes parallel to the link frame (rpy 0).
  Marker: a light aluminium plate 0.1 m x 0.1 m (0.1 kg with its mount), 0.05 m along the
  flange z axis (a short tool offset), its face normal along the flange z. The marker frame's
  rotation about that normal is a deliberate choice (see scenarios/README.md) and lives in the
  flange-marker joint; the corners are at (+-0.05, +-0.05, 0) in the marker frame.
-->
<robot name="staubli_tx90">
  <link name="base_link">
    <inertial>
      <origin xyz="0.014288 0.000001 0.122264" rpy="0 0 0"/>
      <mass value="22.354436"/>
      <inertia ixx="0.201167" ixy="-0.000010" ixz="-0.007920" iyy="0.182425" iyz="-0.000002" izz="0.170014"/>
    </inertial>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0.019143 0.024764 -0.064596" rpy="0 0 0"/>
      <mass value="35.269397"/>
      <inertia ixx="0.463019" ixy="0.034362" ixz="0.049555" iyy="0.435196" iyz="0.065944" izz="0.327151"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="-0.000008 0.025 0.173052" rpy="0 0 0"/>
      <mass value="27.048086"/>
      <inertia ixx="0.885765" ixy="0.000010" ixz="-0.000008" iyy="0.942022" iyz="-0.006081" izz="0.113492"/>
    </inertial>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0.000002 0.015008 0.003572" rpy="0 0 0"/>
      <mass value="15.623298"/>
      <inertia ixx="0.122674" ixy="0.0" ixz="0.000002" iyy="0.118472" iyz="-0.007648" izz="0.071376"/>
    </inertial>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="-0.002488 -0.000012 0.296156" rpy="0 0 0"/>
      <mass value="9.455712"/>
      <inertia ixx="0.090068" ixy="0.000006" ixz="-0.001422" iyy="0.079963" iyz="-0.000008" izz="0.030251"/>
    </inertial>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="0 -0.000069 0.022823" rpy="0 0 0"/>
      <mass value="1.184549"/>
      <inertia ixx="0.002258" ixy="0.0" ixz="0.0" iyy="0.002339" iyz="0.000002" izz="0.000798"/>
    </inertial>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="-0.000243 0 -0.006293" rpy="0 0 0"/>
      <mass value="0.064522"/>
      <inertia ixx="0.000025" ixy="0.0" ixz="0.0" iyy="0.000023" iyz="0.0" izz="0.000046"/>
    </inertial>
  </link>
  <link name="flange"/>
  <link name="marker">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0000833" ixy="0.0" ixz="0.0" iyy="0.0000833" iyz="0.0" izz="0.0001666"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.003"/></geometry>
    </visual>
  </link>

  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0.478" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="318.0" velocity="6.98131701"/>
    <dynamics damping="1.0" friction="3.0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.26892803" upper="2.57436064" effort="166.0" velocity="6.98131701"/>
    <dynamics damping="1.0" friction="1.6"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin xyz="0 0.05 0.425" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.53072742" upper="2.53072742" effort="76.0" velocity="7.50491578"/>
    <dynamics damping="0.5" friction="0.8"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898" upper="4.71238898" effort="34.0" velocity="9.42477796"/>
    <dynamics damping="0.02" friction="0.05"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <origin xyz="0 0 0.425" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.00712864" upper="2.44346095" effort="29.0" velocity="8.29031395"/>
    <dynamics damping="0.005" friction="0.01"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898" upper="4.71238898" effort="11.0" velocity="13.26450231"/>
    <dynamics damping="0.0005" friction="0.001"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="link_6"/>
    <child link="flange"/>
  </joint>
  <joint name="marker_joint" type="fixed">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="flange"/>
    <child link="marker"/>
  </joint>
</robot>
