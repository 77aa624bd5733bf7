# Beyond the paper: the proposed controller on a planar two-link free-floating arm
# (models/planar_two_link.urdf: Siciliano et al.'s two-link arm on a 500 kg base; docs/guides/own-robot.md).
# A model of 2 joints: every per-joint field is given for its 2 joints (one number stands for
# both), the disturbance is off and the actuators healthy (the defaults for a model other than
# the paper's 7-joint arm, ffsm.diagrams.per_joint).
# Gains: Table 2's middle values for both joints. The law scales its command by the nominal
# H0, so the NFTSS gains K1, K2 (1/s) and the barrier gain Gamma4 set the error dynamics of
# eqs. (13)-(16) in the units of the paper, whatever the arm's inertia: with K1 = 1.5,
# K2 = 1.0 the settling-time bound of eq. (16) is 4.9 s, as Table 2's 5.1 s.
description: "planar two-link arm on a 500 kg base, proposed controller, healthy actuators"
model:
  url: package://ffsm_models/planar_two_link.urdf
controller:
  kind: proposed
  proposed:
    K1: 1.5
    K2: 1.0
    Gamma4: 2.0
trajectory:                    # q_d(0) = [0.45, 1.1] rad, q_d(inf) = [0.6, 0.9] rad
  offset: [0.6, 0.9]
  rate: [1.0, 2.0, 3.0]
  amplitude: [[-0.3, 0.15, 0.0], [0.4, -0.2, 0.0]]
initial:
  q: [0.4, 1.0]                # e1(0) = [-0.05, -0.1] rad, inside rho0 = 0.15
bound:
  rho0: 0.15
  rho_inf: 5.0e-5              # rad: 10x the paper's (its 5e-6 only costs integration time here)
  l0: 2.5
horizon: 5.0
