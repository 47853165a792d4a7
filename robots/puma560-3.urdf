<?xml version="1.0"?>
<!-- The paper's three PUMA 560 links as a URDF: the numbers of robots/puma560-3.toml (Corke's
     mdl_puma560, links 1-3, which it cites), each standard DH row A_i = Rz(q) Tz(d) Tx(a) Rx(alpha)
     written as the next joint's origin, xyz = (a, 0, d) and rpy = (alpha, 0, 0), so that link i's
     URDF frame is DH frame i-1 turned by q_i. Each inertial sits in DH frame i: its origin is
     (a, 0, d) + Rx(alpha) c with rpy (alpha, 0, 0). "flange" is DH frame 3. What URDF has no place
     for (rotor inertia, gear ratio, the motor-side Coulomb friction that differs by direction)
     is in robots/puma560-3-urdf.toml, the file to run: tests/robot_file/urdf_file_test.cpp checks
     that it gives the built-in arm's dynamics and its results. -->
<robot name="puma560-3">
  <link name="link0"/>
  <joint name="joint1" type="continuous">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0.0"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.35" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0.0" ixz="0.0" iyy="0.524" iyz="0.0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="-1.5707963267948966 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0.0" ixz="0.0" iyy="0.086" iyz="0.0" izz="0.0125"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link3"/>
    <child link="flange"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
