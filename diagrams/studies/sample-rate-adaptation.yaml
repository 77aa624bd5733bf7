# The sample-rate study's question for the two adaptations of the digital controller
# (controller.adaptation, docs/guides/digital-controller.md): the controllers with adaptive
# states (the proposed one healthy and under the paper's limits, ANFTSMC under the limits),
# continuous and sampled at 10, 5 and 1 kHz, with the states discrete (forward Euler, the
# default) and continuous between samples. Horizon 3 s (the sample-rate study's 5 s is too
# costly to run both adaptations on a shared 2-core machine; the runs that diverge do so by
# t = 2.4 s). IAE ratio against each controller's continuous run. ~10 min on 2 workers.
description: "digital controller: discrete vs continuous adaptation at 10, 5, 1 kHz, 3 s"
overrides: {horizon: 3.0}
variants:
  proposed-healthy: {scenario: healthy-proposed}
  proposed-healthy-10kHz-discrete: {scenario: healthy-proposed, controller.sample_period: 1.0e-4, controller.adaptation: discrete}
  proposed-healthy-10kHz-continuous: {scenario: healthy-proposed, controller.sample_period: 1.0e-4, controller.adaptation: continuous}
  proposed-healthy-5kHz-discrete: {scenario: healthy-proposed, controller.sample_period: 2.0e-4, controller.adaptation: discrete}
  proposed-healthy-5kHz-continuous: {scenario: healthy-proposed, controller.sample_period: 2.0e-4, controller.adaptation: continuous}
  proposed-healthy-1kHz-discrete: {scenario: healthy-proposed, controller.sample_period: 1.0e-3, controller.adaptation: discrete}
  proposed-healthy-1kHz-continuous: {scenario: healthy-proposed, controller.sample_period: 1.0e-3, controller.adaptation: continuous}
  proposed-limits: {scenario: saturated-proposed}
  proposed-limits-10kHz-discrete: {scenario: saturated-proposed, controller.sample_period: 1.0e-4, controller.adaptation: discrete}
  proposed-limits-10kHz-continuous: {scenario: saturated-proposed, controller.sample_period: 1.0e-4, controller.adaptation: continuous}
  proposed-limits-5kHz-discrete: {scenario: saturated-proposed, controller.sample_period: 2.0e-4, controller.adaptation: discrete}
  proposed-limits-5kHz-continuous: {scenario: saturated-proposed, controller.sample_period: 2.0e-4, controller.adaptation: continuous}
  proposed-limits-1kHz-discrete: {scenario: saturated-proposed, controller.sample_period: 1.0e-3, controller.adaptation: discrete}
  proposed-limits-1kHz-continuous: {scenario: saturated-proposed, controller.sample_period: 1.0e-3, controller.adaptation: continuous}
  anftsmc-limits: {scenario: saturated-anftsmc}
  anftsmc-limits-10kHz-discrete: {scenario: saturated-anftsmc, controller.sample_period: 1.0e-4, controller.adaptation: discrete}
  anftsmc-limits-10kHz-continuous: {scenario: saturated-anftsmc, controller.sample_period: 1.0e-4, controller.adaptation: continuous}
  anftsmc-limits-5kHz-discrete: {scenario: saturated-anftsmc, controller.sample_period: 2.0e-4, controller.adaptation: discrete}
  anftsmc-limits-5kHz-continuous: {scenario: saturated-anftsmc, controller.sample_period: 2.0e-4, controller.adaptation: continuous}
  anftsmc-limits-1kHz-discrete: {scenario: saturated-anftsmc, controller.sample_period: 1.0e-3, controller.adaptation: discrete}
  anftsmc-limits-1kHz-continuous: {scenario: saturated-anftsmc, controller.sample_period: 1.0e-3, controller.adaptation: continuous}
metrics: [max_abs_z_after_1s, time_outside_s, IAE_sum1ms, final_abs_e1, peak_abs_u]
analysis: adaptation
