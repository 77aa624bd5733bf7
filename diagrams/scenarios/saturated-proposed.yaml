# Sections 4.2.1 and 4.2.2: the proposed controller (with the saturation compensator)
# under the paper's torque limits.
description: "4.2 proposed controller, torque limits [60 50 35 25 25 20 30] N m"
controller:
  kind: proposed
actuators:
  u_max: [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]
# Integrator: runge_kutta3, accuracy 1e-6, max step 1 ms, as the healthy case. Where the
# barrier demands more than u_max the clipped right-hand side is non-smooth exactly where
# it is stiff, and the error-controlled step collapses; the stall guard then ends the run
# with its log kept (exit 3). Measured: 39,999 steps, 3,630 shrinkages, smallest step
# 1.3e-8 s, stopped at t = 4.395 s (the same at accuracy 1e-4, 1e-5 and 1e-7).
# See the README's findings.
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 1.0e-3
