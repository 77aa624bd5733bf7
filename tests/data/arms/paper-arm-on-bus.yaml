# The paper's main job with its robot composed by ffsm from a bus and a fixed-base arm file
# (test scenario, written for ffsm: the same dynamics as models/space_manipulator.urdf; for
# `ffsm bench` beside saturated-proposed).
base: saturated-proposed
model:
  bus: {name: bus, mass: 100.0, inertia: [2000.0, 2000.0, 2000.0], visual_size: [1.2, 1.2, 1.2]}
  arms:
    - {url: paper_arm_fixed_base.urdf}
  end_effectors:
    - {body: B7, point: [0.0, 0.0, 0.6]}
