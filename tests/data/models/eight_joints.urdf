<?xml version="1.0"?>
<!-- n = 8: two 4-joint arms on a 200 kg base (test model: a robot with more joints than the paper's 7).
     Axes alternate z, y along each arm; no transmissions: ffsm adds the actuators. -->
<robot name="two_four_joint_arms">
  <link name="base">
    <inertial><mass value="200"/><inertia ixx="20" ixy="0" ixz="0" iyy="20" iyz="0" izz="20"/></inertial>
  </link>
  <joint name="left_j1" type="revolute">
    <parent link="base"/><child link="left_l1"/>
    <origin xyz="0 0.5 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="left_l1">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="left_j2" type="revolute">
    <parent link="left_l1"/><child link="left_l2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="left_l2">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="left_j3" type="revolute">
    <parent link="left_l2"/><child link="left_l3"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="left_l3">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="left_j4" type="revolute">
    <parent link="left_l3"/><child link="left_l4"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="left_l4">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="right_j1" type="revolute">
    <parent link="base"/><child link="right_l1"/>
    <origin xyz="0 -0.5 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="right_l1">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="right_j2" type="revolute">
    <parent link="right_l1"/><child link="right_l2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="right_l2">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="right_j3" type="revolute">
    <parent link="right_l2"/><child link="right_l3"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="right_l3">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
  <joint name="right_j4" type="revolute">
    <parent link="right_l3"/><child link="right_l4"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="10"/>
  </joint>
  <link name="right_l4">
    <inertial><origin xyz="0.25 0 0"/><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.11"/></inertial>
  </link>
</robot>
