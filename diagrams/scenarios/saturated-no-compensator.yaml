# Section 4.2.1: the proposed controller without the saturation compensator: u_s of
# eq. (29) removed as a whole (its -B^-1 s/2 term too) and Omega frozen.
description: "4.2.1 proposed controller without compensator, paper torque limits"
base: saturated-proposed  # its actuators: the paper's torque limits
controller:
  kind: proposed
  proposed:
    compensator: false
# Integrator: as saturated-proposed: 45,313 steps over 10 s at the default barrier_margin
# 1e-4 (at margin 1e-6 the stall guard ends the run at t = 4.368 s).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 2.0e-3
