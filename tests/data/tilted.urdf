<?xml version="1.0"?>
<!-- A five-joint arm of general joint placements, for tests/robot_file/kdl_dynamics_test.cpp: a moved
 base, axes along y, x, (0, 0.6, 0.8), -z and (1, 1, 1), a continuous joint, and a massive link
 fixed inside the chain (merged into the link before it). Made-up numbers. -->
<robot name="tilted">
  <link name="root"/>
  <joint name="base_joint" type="fixed">
    <parent link="root"/>
    <child link="base_link"/>
    <origin xyz="0.05 0.02 0.4" rpy="0.1 0.0 0.3"/>
  </joint>
  <link name="base_link"/>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="50" velocity="2"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0.02 0 0.15" rpy="0.2 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.05" iyy="0.06" izz="0.02" ixy="0.001" ixz="0.002" iyz="-0.001"/>
    </inertial>
  </link>
  <joint name="upper" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_link"/>
    <origin xyz="0.35 0 0.02" rpy="0 0.4 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.9" upper="2.9" effort="50" velocity="2"/>
  </joint>
  <link name="upper_link">
    <inertial>
      <origin xyz="0.15 0.01 0" rpy="0 0 0.6"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" iyy="0.03" izz="0.025" ixy="0" ixz="0.001" iyz="0"/>
    </inertial>
  </link>
  <joint name="bracket" type="fixed">
    <parent link="upper_link"/>
    <child link="bracket_link"/>
    <origin xyz="0.3 0.05 0" rpy="0.2 0.1 -0.3"/>
  </joint>
  <link name="bracket_link">
    <inertial>
      <origin xyz="0 0.04 0.01" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.002" iyy="0.003" izz="0.002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="bracket_link"/>
    <child link="elbow_link"/>
    <origin xyz="0 0.08 0.04" rpy="-0.5 0 0.2"/>
    <axis xyz="0 0.6 0.8"/>
  </joint>
  <link name="elbow_link">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0.1 0.2 0"/>
      <mass value="1.4"/>
      <inertia ixx="0.012" iyy="0.011" izz="0.004" ixy="0.0005" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="forearm" type="revolute">
    <parent link="elbow_link"/>
    <child link="forearm_link"/>
    <origin xyz="0.2 0 0" rpy="0 0 1.1"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.9" upper="2.9" effort="50" velocity="2"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0.05 0 0.01" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.004" iyy="0.005" izz="0.003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_link"/>
    <origin xyz="0.1 0.02 0" rpy="0.3 -0.2 0"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2.9" upper="2.9" effort="50" velocity="2"/>
  </joint>
  <link name="wrist_link">
    <inertial>
      <origin xyz="0.01 0.01 0.02" rpy="0 0.3 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.0012" izz="0.0009" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="wrist_link"/>
    <child link="tool_link"/>
    <origin xyz="0.06 0 0.02" rpy="0 0.5 0"/>
  </joint>
  <link name="tool_link"/>
</robot>
