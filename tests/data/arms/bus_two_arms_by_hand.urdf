<?xml version="1.0"?>
<!-- bus_two_arms.sdf written out by hand as one free-floating URDF (test model, written for
     ffsm): the bus, and small_arm.urdf twice, its root welded at each mount, names prefixed. -->
<robot name="bus_two_arms_by_hand">
  <link name="bus">
    <inertial><mass value="200"/><inertia ixx="40" ixy="0" ixz="0" iyy="40" iyz="0" izz="40"/></inertial>
  </link>
  <joint name="left_mount" type="fixed">
    <parent link="bus"/><child link="left_base_link"/><origin xyz="0 0.5 0" rpy="-1.5708 0 0"/>
  </joint>
  <link name="left_base_link">
    <inertial><mass value="1.5"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="left_shoulder" type="revolute">
    <parent link="left_base_link"/><child link="left_upper"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <link name="left_upper">
    <inertial><origin xyz="0 0.01 0.2"/><mass value="3"/><inertia ixx="0.04" ixy="0" ixz="0.001" iyy="0.04" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper"/><child link="left_fore"/>
    <origin xyz="0 0 0.4" rpy="0 0.3 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="2"/>
  </joint>
  <link name="left_fore">
    <inertial><origin xyz="0 0 0.15"/><mass value="2"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.002"/></inertial>
  </link>
  <joint name="right_mount" type="fixed">
    <parent link="bus"/><child link="right_base_link"/><origin xyz="0 -0.5 0" rpy="1.5708 0 0"/>
  </joint>
  <link name="right_base_link">
    <inertial><mass value="1.5"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="right_shoulder" type="revolute">
    <parent link="right_base_link"/><child link="right_upper"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <link name="right_upper">
    <inertial><origin xyz="0 0.01 0.2"/><mass value="3"/><inertia ixx="0.04" ixy="0" ixz="0.001" iyy="0.04" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper"/><child link="right_fore"/>
    <origin xyz="0 0 0.4" rpy="0 0.3 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="2"/>
  </joint>
  <link name="right_fore">
    <inertial><origin xyz="0 0 0.15"/><mass value="2"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.002"/></inertial>
  </link>
</robot>
