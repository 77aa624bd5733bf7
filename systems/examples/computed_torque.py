"""A computed-torque PD controller on the nominal model: the extension point's worked example.

u_c = H0 (q̈_d − Kd e2 − Kp e1) + c0, with H0, c0 the controller's nominal (90 %-mass) model
at the measured state (``nominal_dynamics``) and e1 = q − q_d, e2 = q̇ − q̇_d (eq. 11). With
H0 = H*, c0 = c*, no disturbance and no saturation the closed loop is ë1 + Kd ė1 + Kp e1 = 0
per joint. Written with the public interface only (``JointSpaceController``, a ``Params``
dataclass) and registered by ffsm's own ``pyproject.toml`` under the entry-point group
``ffsm.controllers`` as ``computed-torque``; the import path
``ffsm.systems.examples.computed_torque:ComputedTorqueController`` names it as well.
"""

import dataclasses as dc
from types import SimpleNamespace

from ffsm.systems.controller_base import JointSpaceController
from ffsm.systems.params import PER_JOINT, joint_vector, n_joints


@dc.dataclass
class ComputedTorqueParams:
    # per joint (one number for every joint); the defaults, 7 entries, are for the paper's arm
    Kp: list[float] = dc.field(default_factory=lambda: [100.0] * 7, metadata=PER_JOINT)  # 1/s², ω² with ω = 10 rad/s
    Kd: list[float] = dc.field(default_factory=lambda: [20.0] * 7, metadata=PER_JOINT)  # 1/s, 2ζω with ζ = 1

    def validate(self, prefix: str = "controller.params.", n: int | None = None) -> "ComputedTorqueParams":
        n = n_joints(n, self.Kp, self.Kd)  # the model's n (the scenario gives it), else the gains' length
        joint_vector(prefix + "Kp", self.Kp, n, rule="positive")
        joint_vector(prefix + "Kd", self.Kd, n, rule="positive")
        return self


class ComputedTorqueController(JointSpaceController):
    """Computed-torque PD on the nominal model, u_c = H0 (q̈_d − Kd e2 − Kp e1) + c0 (no states)."""

    Params = ComputedTorqueParams
    OUTPUTS = {"u_c": "n", "v_cmd": "n"}  # v_cmd: the commanded joint acceleration; "n": one per joint

    def __init__(self, params: ComputedTorqueParams | None = None, **kwargs):
        super().__init__(**kwargs)  # kwargs: nominal, sample_period, compute_delay; then self.n is known
        self.params = (params or ComputedTorqueParams()).validate(n=self.n)
        self._Kp = joint_vector("controller.params.Kp", self.params.Kp, self.n)
        self._Kd = joint_vector("controller.params.Kd", self.params.Kd, self.n)
        self.set_name("computed_torque_controller")

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        q, v, e1, e2, z = self.errors(x, q_d, qdot_d, rho)
        H0, c0 = self.nominal_dynamics(x)
        v_cmd = qddot_d - self._Kd * e2 - self._Kp * e1
        return SimpleNamespace(u_c=H0 @ v_cmd + c0, v_cmd=v_cmd, e1=e1, z=z)
