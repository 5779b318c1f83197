<?xml version="1.0"?>
<!-- A dasr robot, written by RobotUrdf (engine/robot/urdf_file.h); dasr reads it with its sidecar
     (this file's name with .dasr.toml for .urdf: base link, end links, wheels, initial state).
     Frames: the base link's origin is the base centre of mass C0; each arm hangs on a massless
     fixed mount link turned by the arm's mount angle about z; link frames are dasr's L_i with their
     origins at the joints; a_ee is the end-effector frame E. Wheels (ERRATA G6) are massless thin
     discs (spin inertia about the axis, half of it across); the base link has the locked-wheel
     base inertia minus those.
     SI units: m, kg, kg m^2, rad. -->
<robot name="paper">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="400"/>
      <inertia ixx="27" ixy="0.26000000000000001" ixz="0.37" iyy="25" iyz="-0.28999999999999998" izz="29"/>
    </inertial>
  </link>
  <joint name="a_mount" type="fixed">
    <parent link="base"/>
    <child link="a_mount"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="a_mount"/>
  <joint name="a1" type="continuous">
    <parent link="a_mount"/>
    <child link="a1"/>
    <origin xyz="0.40000000000000002 0 0.40000000000000002" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="a1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.14999999999999999" ixy="0" ixz="0" iyy="0.14999999999999999" iyz="0" izz="0.074999999999999997"/>
    </inertial>
  </link>
  <joint name="a2" type="continuous">
    <parent link="a1"/>
    <child link="a2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="a2">
    <inertial>
      <origin xyz="0.14999999999999999 0 0.14999999999999999" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.092600000000000002" ixy="0" ixz="0.13150000000000001" iyy="0.90529999999999999" iyz="0" izz="0.84509999999999996"/>
    </inertial>
  </link>
  <joint name="a3" type="continuous">
    <parent link="a2"/>
    <child link="a3"/>
    <origin xyz="0.29999999999999999 0 0.29999999999999999" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="a3">
    <inertial>
      <origin xyz="0.14999999999999999 0.14999999999999999 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.105" ixy="0" ixz="0" iyy="0.105" iyz="0" izz="0.029399999999999999"/>
    </inertial>
  </link>
  <joint name="a4" type="continuous">
    <parent link="a3"/>
    <child link="a4"/>
    <origin xyz="0.29999999999999999 0.29999999999999999 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="a4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.24979999999999999" ixy="0" ixz="0" iyy="0.24979999999999999" iyz="0" izz="0.019599999999999999"/>
    </inertial>
  </link>
  <joint name="a5" type="continuous">
    <parent link="a4"/>
    <child link="a5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="a5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.033000000000000002" ixy="0" ixz="0" iyy="0.0172" iyz="0" izz="0.025999999999999999"/>
    </inertial>
  </link>
  <joint name="a6" type="continuous">
    <parent link="a5"/>
    <child link="a6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="a6">
    <inertial>
      <origin xyz="0 0 0.050000000000000003" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.051499999999999997" ixy="0" ixz="0" iyy="0.051499999999999997" iyz="0" izz="0.021899999999999999"/>
    </inertial>
  </link>
  <joint name="a_ee" type="fixed">
    <parent link="a6"/>
    <child link="a_ee"/>
    <origin xyz="0 0 0.10000000000000001" rpy="0 0 0"/>
  </joint>
  <link name="a_ee"/>
  <joint name="b_mount" type="fixed">
    <parent link="base"/>
    <child link="b_mount"/>
    <origin xyz="0 0 0" rpy="0 0 3.1415926535897931"/>
  </joint>
  <link name="b_mount"/>
  <joint name="b1" type="continuous">
    <parent link="b_mount"/>
    <child link="b1"/>
    <origin xyz="0.40000000000000002 0 0.40000000000000002" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="b1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.14999999999999999" ixy="0" ixz="0" iyy="0.14999999999999999" iyz="0" izz="0.074999999999999997"/>
    </inertial>
  </link>
  <joint name="b2" type="continuous">
    <parent link="b1"/>
    <child link="b2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="b2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.092600000000000002" ixy="0" ixz="0" iyy="0.90529999999999999" iyz="0" izz="0.84509999999999996"/>
    </inertial>
  </link>
  <joint name="b3" type="continuous">
    <parent link="b2"/>
    <child link="b3"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="b3">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.105" ixy="0" ixz="0" iyy="0.105" iyz="0" izz="0.029399999999999999"/>
    </inertial>
  </link>
  <joint name="b_ee" type="fixed">
    <parent link="b3"/>
    <child link="b_ee"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="b_ee"/>
  <joint name="w1" type="continuous">
    <parent link="base"/>
    <child link="w1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="w1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="1.5" ixy="0" ixz="0" iyy="0.75" iyz="0" izz="0.75"/>
    </inertial>
  </link>
  <joint name="w2" type="continuous">
    <parent link="base"/>
    <child link="w2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="w2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0.75" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="0.75"/>
    </inertial>
  </link>
  <joint name="w3" type="continuous">
    <parent link="base"/>
    <child link="w3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="w3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0.75" ixy="0" ixz="0" iyy="0.75" iyz="0" izz="1.5"/>
    </inertial>
  </link>
</robot>
