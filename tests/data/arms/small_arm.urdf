<?xml version="1.0"?>
<!-- A two-joint fixed-base arm without a world link (test model, written for ffsm), included
     twice by bus_two_arms.sdf and written out by hand in bus_two_arms_by_hand.urdf. -->
<robot name="small_arm">
  <link name="base_link">
    <inertial><mass value="1.5"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.05"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/><child link="upper"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0 0.01 0.2"/><mass value="3"/><inertia ixx="0.04" ixy="0" ixz="0.001" iyy="0.04" iyz="0" izz="0.004"/></inertial>
    <visual><origin xyz="0 0 0.2"/><geometry><box size="0.05 0.05 0.4"/></geometry></visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 0.4" rpy="0 0.3 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="2"/>
  </joint>
  <link name="fore">
    <inertial><origin xyz="0 0 0.15"/><mass value="2"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.15"/><geometry><box size="0.04 0.04 0.3"/></geometry></visual>
  </link>
</robot>
