<?xml version="1.0"?>
<!-- A ROS-style fixed-base arm (test model, written for ffsm): a world link welded to
     base_link, a massless base_link, safety controllers, calibration, transmissions with
     hardware interfaces, joint friction (zero) and damping, limits, STL collision meshes,
     gazebo tags and two mimic fingers. -->
<robot name="ros_arm">
  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/><child link="base_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="base_link"/>
  <joint name="mount_joint" type="fixed">
    <parent link="base_link"/><child link="link0"/>
    <origin xyz="0 0 0.05"/>
  </joint>
  <link name="link0">
    <inertial><origin xyz="0 0 0.05"/><mass value="2.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.008"/></inertial>
    <visual><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/link0.stl"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="link0"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="2.0"/>
    <safety_controller soft_lower_limit="-2.8" soft_upper_limit="2.8" k_position="100" k_velocity="40"/>
    <dynamics damping="0.5" friction="0.0"/>
    <calibration rising="0.0"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0 0.01 0.15" rpy="0.1 0 0"/><mass value="3.0"/><inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.028" iyz="0.002" izz="0.006"/></inertial>
    <visual><origin xyz="0 0 0.15"/><geometry><box size="0.06 0.06 0.3"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/link1.stl"/></geometry></collision>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.3" rpy="1.5708 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2.5"/>
    <safety_controller soft_lower_limit="-2.4" soft_upper_limit="2.4" k_position="100" k_velocity="40"/>
    <dynamics damping="0.3" friction="0"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.12 0 0"/><mass value="2.0"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/></inertial>
    <visual><origin xyz="0.12 0 0"/><geometry><box size="0.25 0.05 0.05"/></geometry></visual>
  </link>
  <joint name="wrist" type="continuous">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.0"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.04 0 0"/><mass value="0.8"/><inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><origin xyz="0.04 0 0"/><geometry><cylinder radius="0.03" length="0.08"/></geometry></visual>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="link3"/><child link="finger_left"/>
    <origin xyz="0.1 0.01 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="finger_left">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="2e-5"/></inertial>
    <visual><geometry><box size="0.04 0.01 0.02"/></geometry></visual>
  </link>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="link3"/><child link="finger_right"/>
    <origin xyz="0.1 -0.01 0"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="finger_right">
    <inertial><origin xyz="0.02 0 0"/><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="2e-5"/></inertial>
    <visual><geometry><box size="0.04 0.01 0.02"/></geometry></visual>
  </link>
  <transmission name="shoulder_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="shoulder_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="elbow_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="elbow"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="elbow_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="wrist_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="wrist_motor"><mechanicalReduction>50</mechanicalReduction></actuator>
  </transmission>
  <transmission name="finger_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="finger_left_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="finger_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="link1"><material>Gazebo/Orange</material></gazebo>
</robot>
