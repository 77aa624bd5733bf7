"""DesiredTrajectory: q_d, q̇_d, q̈_d (Section 4).

By default the paper's seven exponentials, q_d,i(t) = offset_i + Σ_k A_ik e^(−λ_k t),
with analytic derivatives (the paper's "s0.17" is read as 0.17). Any Drake ``Trajectory``
(e.g. a ``PiecewisePolynomial``) may be given instead. Both are Drake C++ primitives
(``TrajectorySource``): no Python runs per evaluation. ``exponential_sum`` is the same
formula in numpy, for checks and for the scenario's initial-error test.
"""


import dataclasses as dc

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, TrajectorySource
from pydrake.trajectories import ExponentialPlusPiecewisePolynomial, PiecewisePolynomial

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


_FOREVER = 1e30  # s: end of the single segment of the exponential trajectories


def exponential_source(K: np.ndarray, rate: np.ndarray, constant: np.ndarray) -> TrajectorySource:
    """A Drake ``TrajectorySource`` of y(t) = constant + K e^(−rate t) in closed form, as an
    ``ExponentialPlusPiecewisePolynomial`` (one segment from t = 0; Eigen's matrix
    exponential of the diagonal rate matrix agrees with ``np.exp`` to ~1e-16)."""
    A = np.diag(-np.asarray(rate, float))
    c = np.asarray(constant, float).reshape(-1, 1)
    hold = PiecewisePolynomial.ZeroOrderHold([0.0, _FOREVER], np.hstack([c, c]))
    alpha = np.ones((A.shape[0], 1))
    return TrajectorySource(ExponentialPlusPiecewisePolynomial(np.asarray(K, float), A, alpha, hold))


def DesiredTrajectory(params: ExponentialTrajectory | None = None, trajectory=None) -> Diagram:
    """A Diagram with outputs ``q_d``, ``qdot_d``, ``qddot_d`` (7 each), functions of time only.

    ``DesiredTrajectory(ExponentialTrajectory())`` (the paper's, default): one Drake
    ``TrajectorySource`` of the stacked [q_d; q̇_d; q̈_d] (21 rows, analytic derivatives,
    evaluated in C++) split by a ``Demultiplexer``. ``DesiredTrajectory(trajectory=traj)``:
    any 7×1 Drake ``Trajectory``, differentiated twice by ``TrajectorySource`` (derivatives
    are zero outside its time span, where the value is held).

    ``ToAutoDiffXd()`` works; gradients with respect to time are not available (Drake's
    ``TrajectorySource`` would need a ``Trajectory<AutoDiffXd>``).
    """
    if params is not None and trajectory is not None:
        raise ValueError("trajectory: give params or a Drake trajectory, not both")
    builder = DiagramBuilder()
    if trajectory is None:
        p = (params or ExponentialTrajectory()).validate()
        rate, K = np.asarray(p.rate, float), np.asarray(p.amplitude, float)
        stacked = np.vstack([K * (-rate) ** order for order in range(3)])  # d^k/dt^k of K e^(−rate t)
        constant = np.concatenate([np.asarray(p.offset, float), np.zeros(2 * N_JOINTS)])
        source = builder.AddNamedSystem("exponentials", exponential_source(stacked, rate, constant))
    else:
        if trajectory.rows() != N_JOINTS or trajectory.cols() != 1:
            raise ParameterError("trajectory", "must be a 7x1 Drake trajectory",
                                 (trajectory.rows(), trajectory.cols()))
        source = builder.AddNamedSystem("drake_trajectory", TrajectorySource(trajectory, output_derivative_order=2))
    split = builder.AddNamedSystem("split", Demultiplexer([N_JOINTS] * 3))
    builder.Connect(source.get_output_port(), split.get_input_port())
    for i, name in enumerate(("q_d", "qdot_d", "qddot_d")):
        builder.ExportOutput(split.get_output_port(i), name)
    diagram = builder.Build()
    diagram.set_name("trajectory")
    return diagram
