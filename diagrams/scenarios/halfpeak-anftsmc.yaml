# Half-peak limits (the reproduction's rule, diagrams/paper/halfpeak.py): u_max,i = 1/2 x peak |u_c,i|
# of healthy-proposed on its 1 ms log, frozen from the run recorded in halfpeak-provenance.json.
# Everything else as saturated-anftsmc.yaml.
description: "saturated-anftsmc under the half-peak torque limits"
base: saturated-anftsmc
actuators:
  u_max: [4.97049, 1.87885, 6.11174, 8.84704, 1.19335, 4.24092, 1.11554]
# Accuracy 1e-6, the proposed controller's: the baselines' 1e-5 is justified on their smooth
# Section-4 runs only; under these limits they chatter (docs/paper/findings.md).
simulator_config:
  accuracy: 1.0e-6
