# Sections 4.2.1 and 4.2.2: the proposed controller (with the saturation compensator)
# under the paper's torque limits.
description: "4.2 proposed controller, torque limits [60 50 35 25 25 20 30] N m"
controller:
  kind: proposed
actuators:
  u_max: [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]
# Integrator: runge_kutta3, accuracy 1e-6, max step 2 ms, as the healthy case: 45,258 steps
# over 10 s. Barrier treatment: the default barrier_margin 1e-4 (docs/paper/reading.md, 4). At
# margin 1e-6 the clamped barrier (gain ~6e5 Gamma4) under the clipped command makes a sliding
# mode that the error-controlled step cannot follow, and the stall guard ends the run at
# t = 4.368 s (at accuracies 1e-4 to 1e-7 alike); `ffsm sweep barrier-margin` runs every margin.
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 2.0e-3
