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
    """Computed torque with integral action: u_c = H0 (q̈_d − Kd e2 − Kp e1 − Ki ξ) + c0, ξ̇ = e1."""

    Params = IntegralParams
    OUTPUTS = {"u_c": 7, "xi": 7}
    STATE_OUTPUTS = {"xi": slice(0, 7)}

    def __init__(self, params, **kwargs):
        self.p = params
        super().__init__(initial_state=np.zeros(7), **kwargs)

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        q, v, e1, e2, z = self.errors(x, q_d, qdot_d, rho)
        H0, c0 = self.nominal_dynamics(x)
        # a mapping, without e1 and z: the base class fills them
        return {"u_c": H0 @ (qddot_d - self.p.Kd * e2 - self.p.Kp * e1 - self.p.Ki * xc) + c0, "xi": xc,
                "e1_for_state": e1}

    def state_derivative(self, law, xc, delta_c):
        return law.e1_for_state


@dc.dataclass
class RequiredParams:
    gain: float            # no default: must be given in controller.params
    Kd: float = 20.0


class RequiredGain(IntegralComputedTorque):
    """The same law with a parameter that has no default."""

    Params = RequiredParams

    def __init__(self, params, **kwargs):
        super().__init__(IntegralParams(Kp=params.gain, Kd=params.Kd), **kwargs)


class WrongCommand(IntegralComputedTorque):
    """Returns a command of 6 numbers: the base must stop the run with a message."""

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        law = super().compute(x, q_d, qdot_d, qddot_d, rho, xc)
        law["u_c"] = law["u_c"][:6]
        return law


class WrongExtra(IntegralComputedTorque):
    """Declares an output of 3 numbers and returns 2: the stacked log must not shift columns."""

    OUTPUTS = {"u_c": 7, "xi": 7, "extra": 3}

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        law = super().compute(x, q_d, qdot_d, qddot_d, rho, xc)
        law["extra"] = np.zeros(2)
        return law


class ReservedName(IntegralComputedTorque):
    """An output named like the diagram's applied-torque log."""

    OUTPUTS = {"u_c": 7, "xi": 7, "u": 7}


class BadStateSlice(IntegralComputedTorque):
    """A state output whose slice is shorter than its declared size."""

    STATE_OUTPUTS = {"xi": slice(0, 6)}
