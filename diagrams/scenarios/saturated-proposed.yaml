# Sections 4.2.1 and 4.2.2: the proposed controller (with the saturation compensator)
# under the paper's torque limits.
description: "4.2 proposed controller, torque limits [60 50 35 25 25 20 30] N m"
controller:
  kind: proposed
actuators:
  u_max: [60.0, 50.0, 35.0, 25.0, 25.0, 20.0, 30.0]
# Integrator: runge_kutta3, accuracy 1e-6, max step 2 ms, as the healthy case. Barrier
# treatment: the default barrier_margin 1e-4 (docs/paper/reading.md, 4). Measured: 45,258 steps
# over 10 s (`ffsm bench`, docs/performance.md); at margin 1e-6 the clamped barrier (gain ~6e5 Gamma4) under the
# clipped command made a sliding mode the error-controlled step could not follow, and the stall
# guard ended the run at t = 4.368 s (accuracy 1e-4 to 1e-7 alike). The barrier-margin study
# shows every margin (`ffsm sweep barrier-margin`).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 2.0e-3
