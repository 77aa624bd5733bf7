# The barrier treatment study: every run that reads `barrier_margin` (the proposed controller
# with its tan barrier), from a loose margin to 1e-10, each at its scenario's accuracy (1e-6)
# and 10x tighter (1e-7). Past |z| = 1 - margin the barrier term Gamma4 z tan(pi z / 2) s is
# held at its value there (sign of z kept): the margin sets the largest barrier gain,
# Gamma4 (1 - m) tan(pi (1 - m) / 2) ~ 0.64 Gamma4 / m, and the law is the paper's exactly while
# every |z| < 1 - m. A claim about the paper's law is read from its measures as m -> 0, by the
# decision rule of docs/paper/reading.md, 5 (ffsm.diagrams.paper.limit): a run that stalls
# is a result at that margin, and the trend stops there.
# Full horizon (10 s). Then `ffsm reproduce --study <this sweep's folder>` decides claims (a),
# (c) and (f) in the limit of the treatment.
description: "barrier_margin 1e-3 ... 1e-10 x accuracy 1e-6 and 1e-7 for the five proposed-controller runs of the reproduction"
variants:
  healthy-proposed: {scenario: healthy-proposed}
  saturated-proposed: {scenario: saturated-proposed}
  saturated-no-compensator: {scenario: saturated-no-compensator}
  halfpeak-proposed: {scenario: halfpeak-proposed}
  halfpeak-no-compensator: {scenario: halfpeak-no-compensator}
grid:
  controller.proposed.barrier_margin: [1.0e-3, 1.0e-4, 1.0e-5, 5.0e-6, 3.0e-6, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9, 1.0e-10]
  simulator_config.accuracy: [1.0e-6, 1.0e-7]
metrics: [max_abs_z_any_step, first_excursion_max_abs_z, max_abs_z_after_first_excursion, max_abs_z, time_outside_s,
          max_excess_rad, t_end_s, IAE_sum1ms, EC_sum1ms, peak_abs_u_c_any_step, saturated_fraction, wall_time_s]
analysis: grid
