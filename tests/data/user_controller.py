"""A user's controller, as a test would write one: named by import path
(``user_controller:IntegralComputedTorque``) with this folder on sys.path."""

import dataclasses as dc

import numpy as np

from ffsm.systems.controller_base import JointSpaceController


@dc.dataclass
class IntegralParams:
    Kp: float = 100.0
    Kd: float = 20.0
    Ki: float = 0.0
    label: str = "pid"


class IntegralComputedTorque(JointSpaceController):
    """Computed torque with integral action: u_c = H0 (q̈_d − Kd e2 − Kp e1 − Ki ξ) + c0, ξ̇ = e1
    (any number of joints: its sizes are "n", its state n long)."""

    Params = IntegralParams
    OUTPUTS = {"u_c": "n", "xi": "n"}
    STATE_OUTPUTS = {"xi": slice(0, None)}

    def __init__(self, params, **kwargs):
        self.p = params
        super().__init__(initial_state=lambda n: np.zeros(n), **kwargs)

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        q, v, e1, e2, z = self.errors(x, q_d, qdot_d, rho)
        H0, c0 = self.nominal_dynamics(x)
        # a mapping, without e1 and z: the base class fills them
        return {
            "u_c": H0 @ (qddot_d - self.p.Kd * e2 - self.p.Kp * e1 - self.p.Ki * xc) + c0,
            "xi": xc,
            "e1_for_state": e1,
        }

    def state_derivative(self, law, xc, delta_c):
        return law.e1_for_state


@dc.dataclass
class RequiredParams:
    gain: float  # no default: must be given in controller.params
    Kd: float = 20.0


class RequiredGain(IntegralComputedTorque):
    """The same law with a parameter that has no default."""

    Params = RequiredParams

    def __init__(self, params, **kwargs):
        super().__init__(IntegralParams(Kp=params.gain, Kd=params.Kd), **kwargs)


class WrongCommand(IntegralComputedTorque):
    """Returns a command of n − 1 numbers: the base must stop the run with a message."""

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        law = super().compute(x, q_d, qdot_d, qddot_d, rho, xc)
        law["u_c"] = law["u_c"][:-1]
        return law


class WrongExtra(IntegralComputedTorque):
    """Declares an output of 3 numbers and returns 2: the stacked log must not shift columns."""

    OUTPUTS = {"u_c": "n", "xi": "n", "extra": 3}

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        law = super().compute(x, q_d, qdot_d, qddot_d, rho, xc)
        law["extra"] = np.zeros(2)
        return law


class ReservedName(IntegralComputedTorque):
    """An output named like the diagram's applied-torque log."""

    OUTPUTS = {"u_c": "n", "xi": "n", "u": "n"}


class BadStateSlice(IntegralComputedTorque):
    """A state output whose slice is shorter than its declared size."""

    STATE_OUTPUTS = {"xi": slice(0, -1)}


@dc.dataclass
class ConstantParams:
    tau: list[float] = dc.field(default_factory=lambda: [1.0])  # joint torques, joint order


class ConstantTorque(JointSpaceController):
    """u_c = tau, constant (joint order): to see where each joint's command lands."""

    Params = ConstantParams

    def __init__(self, params, **kwargs):
        super().__init__(**kwargs)
        self.tau = np.broadcast_to(np.asarray(params.tau, float), (self.n,)).copy()

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        return {"u_c": self.tau.copy()}
