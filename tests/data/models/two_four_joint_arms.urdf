<?xml version="1.0"?>
<!-- n = 8 (test model of a robot of more than 7 joints): two 4-joint arms (yaw, pitch, pitch, roll)
     on a 300 kg base, mirrored about the base's y axis. No transmission: ffsm adds the actuators. -->
<robot name="two_four_joint_arms">
  <link name="base">
    <inertial><mass value="300"/><inertia ixx="40" ixy="0" ixz="0" iyy="40" iyz="0" izz="40"/></inertial>
    <visual><geometry><box size="1 1 1"/></geometry></visual>
  </link>
  <joint name="left_j1" type="revolute">
    <parent link="base"/><child link="left_l1"/>
    <origin xyz="0 0.5 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="left_l1">
    <inertial><origin xyz="0.2 0 0"/><mass value="3.5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
  <joint name="left_j2" type="revolute">
    <parent link="left_l1"/><child link="left_l2"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="left_l2">
    <inertial><origin xyz="0.2 0 0"/><mass value="3"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
  <joint name="left_j3" type="revolute">
    <parent link="left_l2"/><child link="left_l3"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="left_l3">
    <inertial><origin xyz="0.2 0 0"/><mass value="2.5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
  <joint name="left_j4" type="revolute">
    <parent link="left_l3"/><child link="left_l4"/>
    <origin xyz="0.4 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="left_l4">
    <inertial><origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
  <joint name="right_j1" type="revolute">
    <parent link="base"/><child link="right_l1"/>
    <origin xyz="0 -0.5 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="right_l1">
    <inertial><origin xyz="0.2 0 0"/><mass value="3.5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
  <joint name="right_j2" type="revolute">
    <parent link="right_l1"/><child link="right_l2"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="right_l2">
    <inertial><origin xyz="0.2 0 0"/><mass value="3"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
  <joint name="right_j3" type="revolute">
    <parent link="right_l2"/><child link="right_l3"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="right_l3">
    <inertial><origin xyz="0.2 0 0"/><mass value="2.5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
  <joint name="right_j4" type="revolute">
    <parent link="right_l3"/><child link="right_l4"/>
    <origin xyz="0.4 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="5"/>
  </joint>
  <link name="right_l4">
    <inertial><origin xyz="0.2 0 0"/><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.06"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.06 0.06"/></geometry></visual>
  </link>
</robot>
