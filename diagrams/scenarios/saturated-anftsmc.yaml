# Section 4.2.2: ANFTSMC (eq. 58, Table 3) under the paper's torque limits.
description: "4.2.2 ANFTSMC (Zhang et al. 2018), paper torque limits"
controller:
  kind: anftsmc
actuators:
  u_max: [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]
# Integrator: runge_kutta3, accuracy 1e-6, max step 1 ms, as the proposed controller.
# Measured: 16,473 steps, 1,942 shrinkages over 10 s.
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 1.0e-3
