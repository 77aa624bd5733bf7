"""DesiredTrajectory: q_d, q̇_d, q̈_d (Section 4).

By default the paper's seven exponentials, q_d,i(t) = offset_i + Σ_k A_ik e^(−λ_k t),
with analytic derivatives (the paper's "s0.17" is read as 0.17). Any Drake ``Trajectory``
(e.g. a ``PiecewisePolynomial``) may be given instead; it is differentiated with
``MakeDerivative`` (double only).
"""


import dataclasses as dc

import numpy as np
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from ffsm.systems.params import N_JOINTS, ParameterError, matrix, vector


@dc.dataclass
class ExponentialTrajectory:
    """q_d,i(t) = offset[i] + Σ_k amplitude[i][k] exp(−rate[k] t) (rad, 1/s)."""
    offset: list[float] = dc.field(default_factory=lambda: [0.15, 1.05, 0.17, 0.48, 0.8, -0.2, 0.7])
    rate: list[float] = dc.field(default_factory=lambda: [1.0, 2.0, 3.0])
    amplitude: list[list[float]] = dc.field(default_factory=lambda: [
        [-0.14, 0.07, 0.0], [0.1, -0.05, 0.0], [-0.2, 0.1, 0.0], [0.3, 0.0, -0.1],
        [0.1, -0.05, 0.0], [0.2, -0.1, 0.0], [-0.5, 0.25, 0.0]])

    def validate(self, prefix: str = "trajectory.") -> "ExponentialTrajectory":
        vector(prefix + "offset", self.offset, N_JOINTS)
        rates = np.atleast_1d(np.asarray(self.rate, dtype=object))
        if rates.ndim != 1 or rates.size == 0:
            raise ParameterError(prefix + "rate", "must be a non-empty list of numbers", self.rate)
        vector(prefix + "rate", self.rate, rates.size)
        matrix(prefix + "amplitude", self.amplitude, N_JOINTS, rates.size)
        return self

    def evaluate(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_d, q̇_d, q̈_d) at time t (float or AutoDiffXd)."""
        args = (np.asarray(self.offset, float), np.asarray(self.rate, float), np.asarray(self.amplitude, float), t)
        return tuple(exponential_sum(*args, order) for order in range(3))


def exponential_sum(offset, rate, A, t, order=0):
    """The ``order``-th time derivative (0, 1, 2) of q = offset + A e^(−rate t)."""
    ex = np.exp(-rate * t)
    if order == 0:
        return offset + A @ ex
    return A @ ((-rate) ** order * ex)


@TemplateSystem.define("DesiredTrajectory_")
def DesiredTrajectory_(T):

    class Impl(LeafSystem_[T]):
        """Outputs ``q_d``, ``qdot_d``, ``qddot_d`` (7 each) as functions of time only.

        ``DesiredTrajectory(params=ExponentialTrajectory())`` (the paper's, default) or
        ``DesiredTrajectory(trajectory=drake_trajectory)`` (7 rows, double only).
        """

        def _construct(self, params=None, trajectory=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            if params is not None and trajectory is not None:
                raise ValueError("trajectory: give params or a Drake trajectory, not both")
            self._traj = trajectory
            if trajectory is None:
                self._params = (params or ExponentialTrajectory()).validate()
                self._offset = np.asarray(self._params.offset, float)
                self._rate = np.asarray(self._params.rate, float)
                self._A = np.asarray(self._params.amplitude, float)
            else:
                if trajectory.rows() != N_JOINTS or trajectory.cols() != 1:
                    raise ParameterError("trajectory", "must be a 7x1 Drake trajectory",
                                         (trajectory.rows(), trajectory.cols()))
                self._params = None
                self._d1 = trajectory.MakeDerivative(1)
                self._d2 = trajectory.MakeDerivative(2)
            time = {self.time_ticket()}
            self._q_d = self.DeclareVectorOutputPort("q_d", N_JOINTS, self._calc_q, prerequisites_of_calc=time)
            self._qdot_d = self.DeclareVectorOutputPort("qdot_d", N_JOINTS, self._calc_qdot, prerequisites_of_calc=time)
            self._qddot_d = self.DeclareVectorOutputPort("qddot_d", N_JOINTS, self._calc_qddot, prerequisites_of_calc=time)

        def _construct_copy(self, other, converter=None):
            if other._traj is not None:
                raise RuntimeError("DesiredTrajectory with a Drake trajectory supports double only")
            Impl._construct(self, params=other._params, converter=converter)

        def _values(self, context, order):
            t = context.get_time()
            if self._traj is not None:
                return (self._traj, self._d1, self._d2)[order].value(t)[:, 0]
            return exponential_sum(self._offset, self._rate, self._A, t, order)

        def _calc_q(self, context, out):
            out.SetFromVector(self._values(context, 0))

        def _calc_qdot(self, context, out):
            out.SetFromVector(self._values(context, 1))

        def _calc_qddot(self, context, out):
            out.SetFromVector(self._values(context, 2))

    return Impl


DesiredTrajectory = DesiredTrajectory_[None]
