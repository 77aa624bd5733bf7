# Section 4.2.2: FTSMC (eqs. 56-57, Table 3) under the paper's torque limits.
description: "4.2.2 FTSMC (Zuo 2015), paper torque limits"
base: saturated-proposed  # its actuators: the paper's torque limits
controller:
  kind: ftsmc
# FTSMC reading (systems/baselines.py): u2 in its fixed-time form (u2_form: fixed_time), tau 0.3
# (the smallest of the ftsmc-tau study at which every FTSMC run completes and agrees with a run
# at 10x tighter accuracy), boundary layer 1e-3.
# Integrator: runge_kutta3, max step 2 ms, accuracy 1e-5 (the proposed controller needs
# 1e-6). Measured: 10,003 steps over 10 s, IAE/ITAE/EC equal to 4 digits at 1e-6 (16,494 steps).
# With tau <= 0.1 this run is not reproducible across accuracies (tau 0.05: J6 IAE 61 at 1e-5,
# 123 at 1e-6, and a stall at 1e-7).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-5
  max_step_size: 2.0e-3
