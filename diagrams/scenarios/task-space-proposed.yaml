# Beyond the paper: an end-effector path instead of joint trajectories (docs/guides/end-effector-paths.md).
# The paper's arm and controller (Table 2, the Section-4 disturbance, healthy actuators); q_d comes from
# a plan made before the run: resolved motion rate control through the generalized Jacobian J*, the
# base free under zero momentum. The end effector (0.6 m along B7) starts where it is at initial.q
# (the first point left out: times has one entry more than positions), then moves 3-D through two
# waypoints 12-16 cm away, at rest at both ends. null_space: minimum_velocity is the least-norm
# joint motion; the study task-space-null-space compares it with base_attitude (the reaction null
# space). initial.q is not the paper's: at the paper's q0 the arm lies in the y-z plane, where the
# reaction null space is near singular about x (the smallest singular value of R_w N 5e-5 against
# 1.2e-2: holding the base still there costs joint rates of ~10 rad/s); this configuration, found by
# a search over 2,000 random ones, has one of the best conditioned (1.6e-3).
description: "end-effector path through J* (task_space), proposed controller, healthy actuators"
controller:
  kind: proposed
actuators:
  u_max: null
initial:
  q: [-1.16, 0.69, -0.37, 1.96, -0.2, -0.9, 0.81]   # rad; the end effector at [-0.879, -0.378, 2.384] m
trajectory:
  kind: task_space
  null_space: minimum_velocity
  paths:
    - body: B7
      point: [0.0, 0.0, 0.6]
      times: [0.0, 1.0, 2.0]                  # s; the first point left out: the path starts at the end effector
      positions: [[-0.779, -0.328, 2.334],    # m, World
                  [-0.879, -0.228, 2.434]]
# The bound: the plan starts at initial.q (e1(0) = 0), so rho0 may be small. Under the Section-4
# disturbance the errors ride the bound (|e1| ~ rho after ~0.3 s), and the end effector's error is
# ~0.75 m/rad times the largest |e1|: rho0 = 0.002 rad (l0 2.5, rho(0.5 s) = 5.7e-4 rad) keeps it
# under 1 mm after 0.5 s (0.76 mm measured over 2 s); the default rho0 = 0.15 rad allows 75x more.
bound:
  rho0: 0.002
horizon: 3.0
