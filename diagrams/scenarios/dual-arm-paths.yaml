# Beyond the paper: one end-effector path for each arm of the dual-arm robot (models/dual_arm.urdf),
# planned through the generalized Jacobian of both tools together (6 rows, 6 joints: no redundancy
# left, so null_space has nothing to choose; each arm's motion moves the base, and so the other
# tool, which its own joints then correct). Gains and start as dual-arm-proposed; the plan starts at
# initial.q (e1(0) = 0), so the bound may start small.
description: "dual-arm robot, one end-effector path per arm (task_space), proposed controller, healthy"
model:
  url: package://ffsm_models/dual_arm.urdf
controller:
  kind: proposed
  proposed:
    K1: 1.5
    K2: 1.0
    Gamma4: 2.0
initial:
  q: [0.0, 0.45, -0.95, 0.0, 0.45, -0.95]   # rad; the tools at [0, +-1.689, -+0.022] m
trajectory:
  kind: task_space
  paths:                        # the first points left out: each path starts where its tool is
    - body: left_tool
      times: [0.0, 1.0, 2.0]
      positions: [[0.1, 1.65, 0.05], [0.0, 1.6, 0.12]]       # m, World
    - body: right_tool
      times: [0.0, 1.5, 2.5]
      positions: [[-0.08, -1.62, -0.06], [0.05, -1.64, 0.1]]
bound:
  rho0: 0.01
  rho_inf: 5.0e-5
  l0: 2.5
horizon: 3.0
