# Section 4.1: AFSMTC = the proposed controller without the tan-type PPC term, same gains.
description: "4.1 AFSMTC (no PPC term), healthy actuators"
controller:
  kind: proposed
  proposed:
    ppc_term: false
actuators:
  u_max: null
# Integrator: runge_kutta3, max step 2 ms as healthy-proposed, but accuracy 1e-5: without
# the barrier the loop is not stiff, and the run at 1e-5 agrees with one at 1e-6 (`ffsm bench
# --check-accuracy`: max |de1|/rho 5.4e-4, the same verdict, IAE/ITAE/EC to 3 digits). 10,001
# steps over 10 s, one per 1 ms log sample, with no step shrinkage (healthy-proposed: 45,290).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-5
  max_step_size: 2.0e-3
