# Section 4.1: the proposed controller with healthy actuators (no saturation).
# Every field not written here keeps its default (ffsm.diagrams.scenario), and the defaults
# are the paper's: Table 1 model with 90 % nominal masses, Table 2 gains, the Section-4
# trajectory, bound (rho0 0.15, rho_inf 5e-6, l0 2.5) and disturbance, 10 s horizon, 1 ms log.
description: "4.1 proposed controller, healthy actuators"
controller:
  kind: proposed
actuators:
  u_max: null            # healthy: no saturation
# Integrator: runge_kutta3 with error control, accuracy 1e-6, max step 2 ms (the 1 ms log
# bounds the step anyway; a max step equal to the log period costs one-ulp sliver steps,
# see diagrams/scenario.py): 45,290 steps over 10 s at the default barrier_margin 1e-4. After
# t ~ 2 s the error rides the shrinking bound and the tan barrier makes the loop stiff
# (eigenvalues up to ~2e4 1/s); an explicit scheme with error control follows it at the
# fewest steps (docs/performance.md compares the schemes).
simulator_config:
  integration_scheme: runge_kutta3
  accuracy: 1.0e-6
  max_step_size: 2.0e-3
  use_error_control: true
