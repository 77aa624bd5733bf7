# Two copies of one ROS-style arm file (ros_arm.urdf, as published: a world link, safety
# controllers, transmissions, mimic fingers) on a 200 kg bus (test scenario, written for ffsm;
# docs/guides/bring-your-arm.md). The fingers are held still; six joints remain.
description: "two ROS-style arms from one file on a bus, proposed controller"
model:
  bus: {name: bus, mass: 200.0, size: [1.0, 1.0, 1.0]}
  arms:
    - {url: ros_arm.urdf, mount: {xyz: [0.0, 0.0, 0.5]}, prefix: left_}
    - {url: ros_arm.urdf, mount: {xyz: [0.0, 0.0, -0.5], rpy: [3.141592653589793, 0.0, 0.0]}, prefix: right_}
  lock: {left_finger_left_joint: 0.01, left_finger_right_joint: 0.01,
         right_finger_left_joint: 0.01, right_finger_right_joint: 0.01}
controller: {kind: proposed, proposed: {K1: 1.5, K2: 1.0, Gamma4: 2.0}}
trajectory:
  offset: [0.2, 0.5, 0.0, -0.2, 0.5, 0.0]
  amplitude: [[0.1, 0.0, 0.0]]
horizon: 2.0
