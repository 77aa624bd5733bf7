<?xml version="1.0"?>
<!-- n = 2: a continuous (unbounded revolute) shoulder and a revolute elbow on a 50 kg base (test
     model). Pinocchio stores the continuous joint as (cos q, sin q); Drake as q. -->
<robot name="continuous">
  <link name="base">
    <inertial><mass value="50"/><inertia ixx="4" ixy="0" ixz="0" iyy="5" iyz="0" izz="6"/></inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0.25 0.1 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.4 0 0"/><mass value="5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.27" iyz="0" izz="0.27"/></inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.8 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
  <link name="fore">
    <inertial><origin xyz="0.3 0 0"/><mass value="3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.09"/></inertial>
  </link>
</robot>
