# Section 4.2.2: FTSMC (eqs. 56-57, Table 3) under the paper's torque limits.
description: "4.2.2 FTSMC (Zuo 2015), paper torque limits"
controller:
  kind: ftsmc
actuators:
  u_max: [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]
# Integrator: runge_kutta3, max step 2 ms, accuracy 1e-5 (the proposed controller needs
# 1e-6): `ffsm bench --check-accuracy` shows this run agreeing with one at 1e-6 (max
# |de1|/rho 8.1e-3, same verdict, IAE/ITAE/EC to 3 digits). Measured: 10,001 steps, no
# shrinkage over 10 s (13,956 steps at 1e-6 and max step 1 ms; the 1e-3 boundary layer on
# s/‖s‖ keeps the reaching term integrable).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-5
  max_step_size: 2.0e-3
