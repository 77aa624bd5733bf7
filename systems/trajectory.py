"""DesiredTrajectory: q_d, q̇_d, q̈_d (Section 4).

By default the paper's seven exponentials, q_d,i(t) = offset_i + Σ_k A_ik e^(−λ_k t),
with analytic derivatives (the paper's "s0.17" is read as 0.17). A scenario's
``trajectory.kind`` may instead be ``waypoints`` (times and joint positions) or ``file``
(an .npz or .csv of t and q), both splined by Drake's ``PiecewisePolynomial`` as a cubic
with continuous second derivatives (so q̈_d is continuous), with zero velocity at both ends
(``end_velocity: zero``, the arm starts and ends at rest) or Drake's not-a-knot ends
(``not_a_knot``). Any Drake ``Trajectory`` may be given from Python. All are Drake C++
primitives (``TrajectorySource``): no Python runs per evaluation. ``exponential_sum`` is the
same formula in numpy, for checks and for the scenario's initial-error test.
"""


import dataclasses as dc
from pathlib import Path

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, TrajectorySource
from pydrake.trajectories import ExponentialPlusPiecewisePolynomial, PiecewisePolynomial

from ffsm.systems.params import PER_JOINT, PER_JOINT_ROWS, ParameterError, joint_rows, joint_vector, vector


@dc.dataclass
class ExponentialTrajectory:
    """q_d,i(t) = offset[i] + Σ_k amplitude[i][k] exp(−rate[k] t) (rad, or m on a prismatic
    joint; 1/s): one offset and one row of amplitudes per joint (one number / one row for all)."""
    # exponential: q_d's limit per joint (rad, m)
    offset: list[float] = dc.field(default_factory=lambda: [0.15, 1.05, 0.17, 0.48, 0.8, -0.2, 0.7],
                                   metadata=PER_JOINT)
    rate: list[float] = dc.field(default_factory=lambda: [1.0, 2.0, 3.0])   # exponential: the K rates (1/s)
    # exponential: per joint the K amplitudes of exp(−rate_k t) (rad, m)
    amplitude: list[list[float]] = dc.field(default_factory=lambda: [
        [-0.14, 0.07, 0.0], [0.1, -0.05, 0.0], [-0.2, 0.1, 0.0], [0.3, 0.0, -0.1],
        [0.1, -0.05, 0.0], [0.2, -0.1, 0.0], [-0.5, 0.25, 0.0]], metadata=PER_JOINT_ROWS)

    def joints(self) -> int:
        """n: the offsets' length (one number: 1)."""
        return len(self.offset) if isinstance(self.offset, (list, tuple, np.ndarray)) else 1

    def arrays(self, n: int | None = None, prefix: str = "trajectory.") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(offset (n), rate (K), amplitude (n×K)), checked."""
        n = self.joints() if n is None else n
        offset = joint_vector(prefix + "offset", self.offset, n)
        rates = np.atleast_1d(np.asarray(self.rate, dtype=object))
        if rates.ndim != 1 or rates.size == 0:
            raise ParameterError(prefix + "rate", "must be a non-empty list of numbers", self.rate)
        rate = vector(prefix + "rate", self.rate, rates.size)
        A = joint_rows(prefix + "amplitude", self.amplitude, n)
        if A.shape[1] != rates.size:
            raise ParameterError(prefix + "amplitude", f"must have {rates.size} columns, one per rate", A.shape[1])
        return offset, rate, A

    def validate(self, prefix: str = "trajectory.", n: int | None = None) -> "ExponentialTrajectory":
        self.arrays(n, prefix)
        return self

    def evaluate(self, t: float, n: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_d, q̇_d, q̈_d) at time t (float or AutoDiffXd)."""
        args = (*self.arrays(n), t)
        return tuple(exponential_sum(*args, order) for order in range(3))


TRAJECTORY_KINDS = ("exponential", "waypoints", "file")
END_VELOCITY = ("zero", "not_a_knot")


@dc.dataclass
class TrajectoryConfig(ExponentialTrajectory):
    """A scenario's q_d(t): ``kind`` exponential (the paper's: ``offset``, ``rate``,
    ``amplitude``), waypoints (``times`` in s, ``positions``: per time one list of n joint
    positions, rad or m, or one number for every joint) or file (``file``: an .npz with arrays
    ``t`` (N) and ``q`` (N×n), or a .csv of n + 1 columns t, q_1…q_n, an optional header line;
    a relative path is relative to the scenario file). Splined as the module says; outside the times the last value is held
    with zero derivatives."""
    kind: str = "exponential"    # exponential (the paper's) | waypoints | file
    times: list[float] = dc.field(default_factory=list)   # waypoints: s, strictly increasing
    # waypoints: per time one list of n joint positions (rad, m)
    positions: list[list[float]] = dc.field(default_factory=list, metadata={"per_joint": "columns"})
    file: str = ""               # file: .npz (t, q) or .csv (t, q_1 … q_n), relative to the scenario file
    end_velocity: str = "zero"   # waypoints, file: zero (at rest at both ends) | not_a_knot

    def joints(self) -> int:
        """n of the samples (waypoints: the first position's length; a file: its columns)."""
        if self.kind == "exponential":
            return super().joints()
        if self.kind == "waypoints":
            first = self.positions[0] if self.positions else []
            return len(first) if isinstance(first, (list, tuple)) else 1
        return read_trajectory_file(self.file)[1].shape[1]

    def validate(self, prefix: str = "trajectory.", n: int | None = None) -> "TrajectoryConfig":
        if self.kind not in TRAJECTORY_KINDS:
            raise ParameterError(prefix + "kind", f"must be one of {', '.join(TRAJECTORY_KINDS)}", self.kind)
        if self.kind == "exponential":
            return super().validate(prefix, n)
        if self.end_velocity not in END_VELOCITY:
            raise ParameterError(prefix + "end_velocity", f"must be one of {', '.join(END_VELOCITY)}",
                                 self.end_velocity)
        self.spline(prefix, n)
        return self

    def samples(self, prefix: str = "trajectory.", n: int | None = None) -> tuple[np.ndarray, np.ndarray, str]:
        """(t (N), q (N×n), the field they come from), checked: finite, N ≥ 2 (4 for
        not-a-knot ends), times strictly increasing, n joint columns."""
        n = self.joints() if n is None else n
        if self.kind == "waypoints":
            field = prefix + "times"
            t = vector(field, self.times, len(self.times)) if len(self.times) else np.zeros(0)
            if len(self.positions) != len(t):
                raise ParameterError(prefix + "positions", f"must give one position per time ({len(t)})",
                                     len(self.positions))
            q = np.array([joint_vector(f"{prefix}positions[{i}]", p, n) for i, p in enumerate(self.positions)]) \
                if len(t) else np.zeros((0, n))
        else:
            field = prefix + "file"
            t, q = read_trajectory_file(self.file, field, n)
        need = 4 if self.end_velocity == "not_a_knot" else 2
        if len(t) < need:
            raise ParameterError(field, f"must give at least {need} samples (end_velocity {self.end_velocity})",
                                 len(t))
        if np.any(np.diff(t) <= 0):
            i = int(np.argmax(np.diff(t) <= 0))
            raise ParameterError(field, f"times must increase strictly (t[{i + 1}] = {t[i + 1]:g} after "
                                 f"t[{i}] = {t[i]:g})")
        return t, q, field

    def spline(self, prefix: str = "trajectory.", n: int | None = None) -> PiecewisePolynomial:
        """The Drake ``PiecewisePolynomial`` of q_d (waypoints, file), q̈_d checked finite."""
        t, q, field = self.samples(prefix, n)
        try:
            if self.end_velocity == "zero":
                zero = np.zeros((q.shape[1], 1))
                pp = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, q.T, zero, zero)
            else:
                pp = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, q.T, False)
        except RuntimeError as err:  # e.g. samples closer in time than Drake's spline accepts
            raise ParameterError(field, f"cannot be splined ({' '.join(str(err).split())[:160]})") from None
        acc = pp.derivative(2)
        if not all(np.all(np.isfinite(acc.value(ti))) for ti in t):
            raise ParameterError(field, "gives a non-finite q̈_d (samples too close in time?)")
        return pp

    def evaluate(self, t: float, n: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_d, q̇_d, q̈_d) at time t (floats; AutoDiffXd for the exponential kind)."""
        if self.kind == "exponential":
            return super().evaluate(t, n)
        pp = self.spline(n=n)
        if not pp.start_time() <= t <= pp.end_time():
            hold = pp.value(min(max(t, pp.start_time()), pp.end_time())).reshape(-1)
            return hold, np.zeros(len(hold)), np.zeros(len(hold))
        return tuple(pp.derivative(k).value(t).reshape(-1) if k else pp.value(t).reshape(-1) for k in range(3))


def read_trajectory_file(path: str, field: str = "trajectory.file", n: int | None = None) -> tuple[np.ndarray,
                                                                                                  np.ndarray]:
    """(t, q) of an .npz (arrays ``t``, ``q``) or a .csv (columns t, q_1…q_n, optional header);
    ``n`` the number of joints (None: whatever the file holds)."""
    p = Path(path)
    if not path or not p.is_file():
        raise ParameterError(field, "must name an existing .npz or .csv file", path)
    if p.suffix == ".npz":
        try:
            data = np.load(p, allow_pickle=False)
        except Exception as err:
            raise ParameterError(field, f"cannot read the .npz ({type(err).__name__})", path) from None
        missing = [k for k in ("t", "q") if k not in data.files]
        if missing:
            raise ParameterError(field, f"the .npz has no array {', '.join(missing)} (needs t (N) and q (N x n))",
                                 path)
        try:
            t, q = np.asarray(data["t"], float).reshape(-1), np.asarray(data["q"], float)
        except (TypeError, ValueError):
            raise ParameterError(field, "the .npz arrays t and q must hold numbers", path) from None
    elif p.suffix == ".csv":
        try:
            lines = [ln for ln in p.read_text().splitlines() if ln.strip()]
        except UnicodeDecodeError:
            raise ParameterError(field, "the .csv is not text", path) from None
        if lines and not _numeric(lines[0].split(",")[0]):
            lines = lines[1:]  # a header
        try:
            rows = [[float(v) for v in ln.split(",")] for ln in lines]
        except ValueError:
            raise ParameterError(field, "every row of the .csv after its header must be numbers", path) from None
        cols = (n + 1) if n is not None else (len(rows[0]) if rows else 0)
        if not rows or cols < 2 or any(len(r) != cols for r in rows):
            bad = next((len(r) for r in rows if len(r) != cols), 0)
            what = f"{cols} columns t, q_1..q_{cols - 1}" if cols >= 2 else "2 or more columns t, q_1..q_n"
            raise ParameterError(field, f"the .csv needs {what} in every row (found {bad})", path)
        arr = np.array(rows)
        t, q = arr[:, 0], arr[:, 1:]
    else:
        raise ParameterError(field, "must be an .npz or a .csv file", path)
    if q.ndim != 2 or q.shape[0] != len(t) or (n is not None and q.shape[1] != n):
        raise ParameterError(field, f"q must be N x {n if n is not None else 'n'} with N = len(t) = {len(t)}",
                             tuple(q.shape))
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q))):
        raise ParameterError(field, "holds a NaN or an infinite value", path)
    return t, q


def _numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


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


def DesiredTrajectory(params: ExponentialTrajectory | TrajectoryConfig | None = None, trajectory=None,
                      n: int | None = None) -> Diagram:
    """A Diagram with outputs ``q_d``, ``qdot_d``, ``qddot_d`` (n each), functions of time only;
    n the number of joints (default: the parameters' or the trajectory's rows).

    ``DesiredTrajectory(ExponentialTrajectory())`` (the paper's, default): one Drake
    ``TrajectorySource`` of the stacked [q_d; q̇_d; q̈_d] (21 rows, analytic derivatives,
    evaluated in C++) split by a ``Demultiplexer``. ``DesiredTrajectory(trajectory=traj)``:
    any n×1 Drake ``Trajectory``, differentiated twice by ``TrajectorySource`` (derivatives
    are zero outside its time span, where the value is held).

    ``ToAutoDiffXd()`` works; gradients with respect to time are not available (Drake's
    ``TrajectorySource`` would need a ``Trajectory<AutoDiffXd>``).
    """
    if params is not None and trajectory is not None:
        raise ValueError("trajectory: give params or a Drake trajectory, not both")
    if params is not None and getattr(params, "kind", "exponential") != "exponential":
        trajectory, params = params.spline(n=n), None   # waypoints or file: the checked spline
    builder = DiagramBuilder()
    if trajectory is None:
        offset, rate, K = (params or ExponentialTrajectory()).arrays(n)
        n = len(offset)
        stacked = np.vstack([K * (-rate) ** order for order in range(3)])  # d^k/dt^k of K e^(−rate t)
        constant = np.concatenate([offset, np.zeros(2 * n)])
        source = builder.AddNamedSystem("exponentials", exponential_source(stacked, rate, constant))
    else:
        n = trajectory.rows() if n is None else n
        if trajectory.rows() != n or trajectory.cols() != 1:
            raise ParameterError("trajectory", f"must be a {n}x1 Drake trajectory",
                                 (trajectory.rows(), trajectory.cols()))
        source = builder.AddNamedSystem("drake_trajectory", TrajectorySource(trajectory, output_derivative_order=2))
    split = builder.AddNamedSystem("split", Demultiplexer([n] * 3))
    builder.Connect(source.get_output_port(), split.get_input_port())
    for i, name in enumerate(("q_d", "qdot_d", "qddot_d")):
        builder.ExportOutput(split.get_output_port(i), name)
    diagram = builder.Build()
    diagram.set_name("trajectory")
    return diagram
