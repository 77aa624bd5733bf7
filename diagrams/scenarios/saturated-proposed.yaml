# Sections 4.2.1 and 4.2.2: the proposed controller (with the saturation compensator)
# under the paper's torque limits.
description: "4.2 proposed controller, torque limits [60 50 35 25 25 20 30] N m"
controller:
  kind: proposed
actuators:
  u_max: [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]
# Integrator: runge_kutta3, accuracy 1e-6, max step 2 ms, as the healthy case. Where the
# barrier demands more than u_max the clipped right-hand side is non-smooth exactly where
# it is stiff, and the error-controlled step collapses; the stall guard then ends the run
# with its log kept (exit 3). Measured: 19,999 steps, 2,083 shrinkages, smallest step
# 1.8e-8 s, stopped at t = 4.368 s (accuracy 1e-4 to 1e-7 all stall at 4.36-4.48 s).
# See the README's findings.
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 2.0e-3
