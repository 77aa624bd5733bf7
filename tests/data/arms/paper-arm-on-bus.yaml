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
# The paper's arm as ffsm composes it is not the paper's file, so its per-joint fields are
# written out: Section 4's q(0), q_d(t), d(t) and Table 2's gains.
initial: {q: [0.0, 1.0471975511965976, 0.0, 0.7853981633974483, 0.7853981633974483, 0.0, 0.5235987755982988]}
trajectory: {offset: [0.15, 1.05, 0.17, 0.48, 0.8, -0.2, 0.7], amplitude: [[-0.14, 0.07, 0.0], [0.1, -0.05, 0.0], [-0.2, 0.1, 0.0], [0.3, 0.0, -0.1], [0.1, -0.05, 0.0], [0.2, -0.1, 0.0], [-0.5, 0.25, 0.0]]}
disturbance: {amplitude: [[0.03, 0.005], [0.03, 0.005], [0.01, 0.002], [0.01, 0.001], [0.02, 0.002], [0.01, 0.001], [0.02, 0.003]], frequency: [[1.0, 628.3185307179587], [2.0, 628.3185307179587], [1.0, 628.3185307179587], [2.0, 628.3185307179587], [1.0, 628.3185307179587], [3.0, 628.3185307179587], [3.0, 628.3185307179587]]}
controller: {proposed: {K1: [1.5, 1.8, 1.5, 1.6, 1.8, 1.8, 1.2], K2: [0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2], Gamma4: [1.2, 2.5, 3.0, 2.2, 2.0, 1.8, 2.2]}}
