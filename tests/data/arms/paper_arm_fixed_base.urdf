<?xml version="1.0"?>
<!-- The paper's arm (models/space_manipulator.urdf) as a fixed-base arm file (test model,
     written for ffsm): B0 massless and welded to a world link, so that ffsm's bus of 100 kg
     and 2000 kg m^2 (paper-arm-on-bus.yaml) makes it the paper's robot again. -->
<robot name="paper_arm_fixed_base">
  <link name="world"/>
  <joint name="world_joint" type="fixed"><parent link="world"/><child link="B0"/></joint>
  <link name="B0">
    <visual>
      <geometry><box size="0.2 0.2 0.2"/></geometry>
      <material name="gold"><color rgba="0.85 0.7 0.3 1"/></material>
    </visual>
  </link>
  <joint name="J1" type="revolute">
    <parent link="B0"/>
    <child link="B1"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="1000" velocity="100"/>
  </joint>
  <link name="B1">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="4.25"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="1.28" iyz="0" izz="1.28"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.3" rpy="0.000000 0 0"/>
      <geometry><cylinder radius="0.05" length="0.600000"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <transmission name="T1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="J1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="A1"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <joint name="J2" type="revolute">
    <parent link="B1"/>
    <child link="B2"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="1000" velocity="100"/>
  </joint>
  <link name="B2">
    <inertial>
      <origin xyz="0 0.25 0.25" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.09" ixy="0" ixz="0" iyy="1.46" iyz="0" izz="1.46"/>
    </inertial>
    <visual>
      <origin xyz="0 0.25 0.25" rpy="-0.785398 0 0"/>
      <geometry><cylinder radius="0.05" length="0.707107"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <transmission name="T2">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="J2"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="A2"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <joint name="J3" type="revolute">
    <parent link="B2"/>
    <child link="B3"/>
    <origin xyz="0 0.5 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="1000" velocity="100"/>
  </joint>
  <link name="B3">
    <inertial>
      <origin xyz="0 0.25 0.25" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.09" ixy="0" ixz="0" iyy="1.46" iyz="0" izz="1.46"/>
    </inertial>
    <visual>
      <origin xyz="0 0.25 0.25" rpy="-0.785398 0 0"/>
      <geometry><cylinder radius="0.05" length="0.707107"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <transmission name="T3">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="J3"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="A3"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <joint name="J4" type="revolute">
    <parent link="B3"/>
    <child link="B4"/>
    <origin xyz="0 0.5 0.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="1000" velocity="100"/>
  </joint>
  <link name="B4">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="4.25"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.89" iyz="0" izz="0.89"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25" rpy="3.141593 0 0"/>
      <geometry><cylinder radius="0.05" length="0.500000"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <transmission name="T4">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="J4"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="A4"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <joint name="J5" type="revolute">
    <parent link="B4"/>
    <child link="B5"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="1000" velocity="100"/>
  </joint>
  <link name="B5">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="4.25"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.89" iyz="0" izz="0.89"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.25" rpy="0.000000 0 0"/>
      <geometry><cylinder radius="0.05" length="0.500000"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <transmission name="T5">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="J5"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="A5"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <joint name="J6" type="revolute">
    <parent link="B5"/>
    <child link="B6"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="1000" velocity="100"/>
  </joint>
  <link name="B6">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="4.25"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.89" iyz="0" izz="0.89"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.25" rpy="0.000000 0 0"/>
      <geometry><cylinder radius="0.05" length="0.500000"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <transmission name="T6">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="J6"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="A6"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <joint name="J7" type="revolute">
    <parent link="B6"/>
    <child link="B7"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="1000" velocity="100"/>
  </joint>
  <link name="B7">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="4.25"/>
      <inertia ixx="1.28" ixy="0" ixz="0" iyy="1.28" iyz="0" izz="0.05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.3" rpy="0.000000 0 0"/>
      <geometry><cylinder radius="0.05" length="0.600000"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <transmission name="T7">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="J7"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="A7"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
