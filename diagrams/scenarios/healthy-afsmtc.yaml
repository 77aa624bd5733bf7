# Section 4.1: AFSMTC = the proposed controller without the tan-type PPC term, same gains.
description: "4.1 AFSMTC (no PPC term), healthy actuators"
controller:
  kind: proposed
  proposed:
    ppc_term: false
actuators:
  u_max: null
# Integrator: runge_kutta3, max step 2 ms as healthy-proposed, but accuracy 1e-5: without
# the barrier the loop is not stiff, and `ffsm bench --check-accuracy` shows the run at 1e-5
# agreeing with 1e-6 (max |de1|/rho 5.4e-4, same verdict, IAE/ITAE/EC to 3 digits).
# Measured: 10,001 steps (one per 1 ms log sample), no shrinkage, over 10 s (11,747 steps
# at accuracy 1e-6 and max step 1 ms; healthy-proposed takes 61,516).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-5
  max_step_size: 2.0e-3
