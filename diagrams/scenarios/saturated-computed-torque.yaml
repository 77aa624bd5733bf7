# The extension point's example (systems/examples/computed_torque.py): computed-torque PD on the
# 90 %-mass nominal model, u_c = H0 (qdd_d - Kd e2 - Kp e1) + c0, under the paper's torque
# limits and disturbance. Not in the paper: a plain model-based baseline beside Section 4.2.2.
# The kind is found through the entry point `computed-torque` of ffsm's own pyproject.toml.
description: "computed-torque PD (extension-point example), paper torque limits"
base: saturated-proposed  # its actuators: the paper's torque limits
controller:
  kind: computed-torque
  params:
    Kp: [100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0]   # omega = 10 rad/s
    Kd: [20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0]          # zeta = 1
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-5
  max_step_size: 2.0e-3
