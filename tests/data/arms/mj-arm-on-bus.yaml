# One MuJoCo-Menagerie-style arm (mj_arm.xml, as published: default classes, servo actuators,
# armature, damping, lights, sites, a keyframe) on a 200 kg bus (test scenario, written for
# ffsm; docs/guides/bring-your-arm.md).
description: "an MJCF arm on a bus, proposed controller"
model:
  bus: {name: bus, mass: 200.0, size: [1.0, 1.0, 1.0]}
  arms:
    - {url: mj_arm.xml, mount: {xyz: [0.5, 0.0, 0.0], rpy: [0.0, 1.5707963267948966, 0.0]}}
controller: {kind: proposed, proposed: {K1: 1.5, K2: 1.0, Gamma4: 2.0}}
trajectory:
  offset: [0.3, 0.6, 0.2]
  amplitude: [[0.1, 0.0, 0.0]]
horizon: 2.0
