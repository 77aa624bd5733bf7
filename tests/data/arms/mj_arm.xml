<!-- A MuJoCo-Menagerie-style fixed-base arm (test model, written for ffsm): default classes,
     general and position actuators, armature, damping, sites, lights, a camera, a keyframe,
     an option integrator, an STL collision mesh. -->
<mujoco model="mj_arm">
  <compiler angle="radian" meshdir="meshes" autolimits="true"/>
  <option integrator="implicitfast" timestep="0.002"/>
  <default>
    <default class="arm">
      <joint axis="0 0 1" damping="1.0" armature="0.1" frictionloss="0"/>
      <general gaintype="fixed" biastype="affine" gainprm="500" biasprm="0 -500 -50"/>
      <default class="wrist">
        <joint damping="0.2" armature="0.02"/>
      </default>
    </default>
    <default class="visual"><geom contype="0" conaffinity="0" group="2"/></default>
    <default class="collision"><geom group="3"/></default>
  </default>
  <asset>
    <mesh name="link0_collision" file="link0.stl"/>
  </asset>
  <worldbody>
    <light name="top" pos="0 0 2" dir="0 0 -1"/>
    <camera name="overview" pos="1 1 1" xyaxes="-1 1 0 0 0 1"/>
    <body name="link0" pos="0 0 0.1" childclass="arm">
      <inertial pos="0 0 0.05" mass="2" diaginertia="0.01 0.01 0.008"/>
      <geom class="visual" type="cylinder" size="0.06 0.05"/>
      <geom class="collision" type="mesh" mesh="link0_collision"/>
      <body name="link1" pos="0 0 0.1">
        <joint name="shoulder" range="-2.9 2.9"/>
        <inertial pos="0 0.01 0.15" mass="3" fullinertia="0.03 0.028 0.006 0.001 0 0.002"/>
        <geom class="visual" type="box" size="0.03 0.03 0.15" pos="0 0 0.15"/>
        <body name="link2" pos="0 0 0.3" euler="1.5707963267948966 0 0">
          <joint name="elbow" range="-2.5 2.5"/>
          <inertial pos="0.12 0 0" mass="2" diaginertia="0.003 0.012 0.012"/>
          <geom class="visual" type="box" size="0.125 0.025 0.025" pos="0.12 0 0"/>
          <body name="link3" pos="0.25 0 0" childclass="wrist">
            <joint name="wrist" axis="1 0 0"/>
            <inertial pos="0.04 0 0" mass="0.8" diaginertia="0.0008 0.001 0.001"/>
            <geom class="visual" type="cylinder" size="0.03 0.04" pos="0.04 0 0" euler="0 1.5708 0"/>
            <site name="tool" pos="0.1 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="shoulder_servo" joint="shoulder" class="arm" ctrlrange="-2.9 2.9" forcerange="-40 40"/>
    <position name="elbow_servo" joint="elbow" kp="300" kv="30" ctrlrange="-2.5 2.5" gear="1"/>
    <motor name="wrist_motor" joint="wrist" gear="2" ctrlrange="-5 5"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0.5 0"/>
  </keyframe>
</mujoco>
