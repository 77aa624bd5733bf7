<?xml version="1.0"?>
<!-- A 200 kg, 1 m cube bus with mj_arm.xml mounted at (0.5, 0, 0), rpy (0, pi/2, 0), written out
     by hand as one free-floating URDF without armature or damping (test model, written for
     ffsm): tests add them by hand and compare. -->
<robot name="bus_mj_arm_by_hand">
  <link name="bus">
    <inertial><mass value="200"/><inertia ixx="33.333333333333336" ixy="0" ixz="0" iyy="33.333333333333336" iyz="0" izz="33.333333333333336"/></inertial>
  </link>
  <joint name="mount" type="fixed">
    <parent link="bus"/><child link="link0"/><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="link0">
    <inertial><origin xyz="0 0 0.05"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="link0"/><child link="link1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="2"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0 0.01 0.15"/><mass value="3"/><inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.028" iyz="0.002" izz="0.006"/></inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.12 0 0"/><mass value="2"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/></inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="link2"/><child link="link3"/><origin xyz="0.25 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-6.3" upper="6.3" effort="10" velocity="3"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.04 0 0"/><mass value="0.8"/><inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
</robot>
