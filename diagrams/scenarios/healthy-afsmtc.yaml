# Section 4.1: AFSMTC = the proposed controller without the tan-type PPC term, same gains.
description: "4.1 AFSMTC (no PPC term), healthy actuators"
controller:
  kind: proposed
  proposed:
    ppc_term: false
actuators:
  u_max: null
# Integrator: as healthy-proposed (runge_kutta3, accuracy 1e-6, max step 1 ms). Without the
# barrier the loop is not stiff: measured 11,747 steps and 52 step shrinkages over 10 s
# (against 62,098 and 20,429 for healthy-proposed).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 1.0e-3
