# Section 4.2.2: FTSMC (eqs. 56-57, Table 3) under the paper's torque limits.
description: "4.2.2 FTSMC (Zuo 2015), paper torque limits"
controller:
  kind: ftsmc
actuators:
  u_max: [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]
# Integrator: runge_kutta3, accuracy 1e-6, max step 1 ms, as the proposed controller, so the
# comparison uses one integrator. Measured: 13,956 steps, 904 shrinkages over 10 s (the
# 1e-3 boundary layer on s/‖s‖ keeps the reaching term integrable).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 1.0e-3
