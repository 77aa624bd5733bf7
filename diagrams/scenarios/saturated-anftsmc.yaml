# Section 4.2.2: ANFTSMC (eq. 58, Table 3) under the paper's torque limits.
description: "4.2.2 ANFTSMC (Zhang et al. 2018), paper torque limits"
base: saturated-proposed  # its actuators: the paper's torque limits
controller:
  kind: anftsmc
# Integrator: runge_kutta3, max step 2 ms, accuracy 1e-5 (the proposed controller needs
# 1e-6): `ffsm bench --check-accuracy` shows this run agreeing with one at 1e-6 (max
# |de1|/rho 6.9e-5, same verdict, IAE/ITAE/EC to 3 digits). Measured: 10,001 steps, no
# shrinkage over 10 s (16,473 steps, 1,942 shrinkages at 1e-6 and max step 1 ms).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-5
  max_step_size: 2.0e-3
