<?xml version="1.0"?>
<!-- n = 2 (test model of the joint limits): a 60 kg base, a revolute joint with position,
     velocity and effort limits (j1), a revolute joint with velocity and effort limits only (j2: no lower, upper).
     No transmission: ffsm adds the actuators and reads the efforts from the <limit> elements. -->
<robot name="limits">
  <link name="base">
    <inertial><mass value="60"/><inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="5"/></inertial>
    <visual><geometry><box size="0.5 0.5 0.5"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0.25 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.5" effort="12" velocity="0.3"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.3 0 0"/><mass value="4"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.12" iyz="0" izz="0.12"/></inertial>
    <visual><origin xyz="0.3 0 0"/><geometry><box size="0.6 0.05 0.05"/></geometry></visual>
  </link>
  <joint name="j2" type="revolute">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="0.6 0 0"/><axis xyz="0 0 1"/>
    <limit effort="7" velocity="2"/>
  </joint>
  <link name="lower">
    <inertial><origin xyz="0.25 0 0"/><mass value="2"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/></inertial>
    <visual><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.04 0.04"/></geometry></visual>
  </link>
</robot>
