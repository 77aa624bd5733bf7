"""DesiredTrajectory: q_d, q̇_d, q̈_d (Section 4).

By default the paper's seven exponentials, q_d,i(t) = offset_i + Σ_k A_ik e^(−λ_k t),
with analytic derivatives (the paper's "s0.17" is read as 0.17). A scenario's
``trajectory.kind`` may instead be ``waypoints`` (times and joint positions) or ``file``
(an .npz or .csv of t and q), both splined by Drake's ``PiecewisePolynomial`` as a cubic
with continuous second derivatives (so q̈_d is continuous), with zero velocity at both ends
(``end_velocity: zero``, the arm starts and ends at rest) or Drake's not-a-knot ends
(``not_a_knot``). ``task_space`` gives end-effector paths instead (``TaskPath``), which
``ffsm.systems.task_space`` plans into a joint spline before the run (the guide *End-effector
paths*). Any Drake ``Trajectory`` may be given from Python. All are Drake C++
primitives (``TrajectorySource``): no Python runs per evaluation. ``exponential_sum`` is the
same formula in numpy, for checks and for the scenario's initial-error test.
"""

import dataclasses as dc
from pathlib import Path

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, TrajectorySource
from pydrake.trajectories import ExponentialPlusPiecewisePolynomial, PiecewisePolynomial

from ffsm.systems.params import (
    PER_JOINT,
    PER_JOINT_ROWS,
    ParameterError,
    joint_rows,
    joint_vector,
    nonnegative,
    positive,
    vector,
)


@dc.dataclass
class ExponentialTrajectory:
    """q_d,i(t) = offset[i] + Σ_k amplitude[i][k] exp(−rate[k] t) (rad, or m on a prismatic
    joint; 1/s): one offset and one row of amplitudes per joint (one number / one row for all)."""

    # exponential: q_d's limit per joint (rad, m)
    offset: list[float] = dc.field(default_factory=lambda: [0.15, 1.05, 0.17, 0.48, 0.8, -0.2, 0.7], metadata=PER_JOINT)
    rate: list[float] = dc.field(default_factory=lambda: [1.0, 2.0, 3.0])  # exponential: the K rates (1/s)
    # exponential: per joint the K amplitudes of exp(−rate_k t) (rad, m)
    amplitude: list[list[float]] = dc.field(
        default_factory=lambda: [
            [-0.14, 0.07, 0.0],
            [0.1, -0.05, 0.0],
            [-0.2, 0.1, 0.0],
            [0.3, 0.0, -0.1],
            [0.1, -0.05, 0.0],
            [0.2, -0.1, 0.0],
            [-0.5, 0.25, 0.0],
        ],
        metadata=PER_JOINT_ROWS,
    )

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


TRAJECTORY_KINDS = ("exponential", "waypoints", "file", "task_space")
END_VELOCITY = ("zero", "not_a_knot")
NULL_SPACE = ("minimum_velocity", "base_attitude")


@dc.dataclass
class TaskPath:
    """One end effector's path (``trajectory.kind: task_space``): a point fixed on a body and its
    waypoints in World, splined with zero velocity at both ends (``ffsm.systems.task_space``)."""

    body: str = ""  # the end effector's body (a body of the model)
    point: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, in the body's frame
    # s, strictly increasing; one entry more than positions: the path starts where the point is at the initial state
    times: list[float] = dc.field(default_factory=list)
    positions: list[list[float]] = dc.field(default_factory=list)  # m, the point in World, one per time
    # rad, roll-pitch-yaw of the body's frame in World, one per position (none: position only)
    orientations: list[list[float]] = dc.field(default_factory=list)
    # instead of times, positions, orientations: a .csv of rows t, x, y, z[, roll, pitch, yaw] or an .npz of t (N)
    # and q (N x 3 or N x 6), relative to the scenario file
    file: str = ""

    def samples(self, prefix: str) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
        """(t (K), positions (K×3, or (K−1)×3 when the first point is left out), orientations
        (same rows) or None), checked: finite, K ≥ 2, times strictly increasing."""
        if self.file:
            if self.times or self.positions or self.orientations:
                raise ParameterError(
                    prefix + "file", "give a file or times/positions/orientations, not both", self.file
                )
            t, q = read_trajectory_file(self.file, prefix + "file")
            if q.shape[1] not in (3, 6):
                raise ParameterError(
                    prefix + "file", "needs 3 columns x, y, z or 6 with roll, pitch, yaw after t", q.shape[1]
                )
            P, R, field = q[:, :3], (q[:, 3:] if q.shape[1] == 6 else None), prefix + "file"
        else:
            field = prefix + "times"
            t = vector(field, self.times, len(self.times)) if len(self.times) else np.zeros(0)
            if len(self.positions) not in (len(t), len(t) - 1) or not self.positions:
                raise ParameterError(
                    prefix + "positions",
                    f"must give one position per time ({len(t)}), or one "
                    "fewer (the path then starts where the point is)",
                    len(self.positions),
                )
            P = np.array([vector(f"{prefix}positions[{i}]", p, 3) for i, p in enumerate(self.positions)])
            R = None
            if self.orientations:
                if len(self.orientations) != len(P):
                    raise ParameterError(
                        prefix + "orientations", f"must give one per position ({len(P)})", len(self.orientations)
                    )
                R = np.array([vector(f"{prefix}orientations[{i}]", r, 3) for i, r in enumerate(self.orientations)])
        if len(t) < 2:
            raise ParameterError(field, "must give at least 2 times (the path's start and its end)", len(t))
        if np.any(np.diff(t) <= 0):
            i = int(np.argmax(np.diff(t) <= 0))
            raise ParameterError(
                field, f"times must increase strictly (t[{i + 1}] = {t[i + 1]:g} after t[{i}] = {t[i]:g})"
            )
        return t, P, R


@dc.dataclass
class TrajectoryConfig(ExponentialTrajectory):
    """A scenario's q_d(t): ``kind`` exponential (the paper's: ``offset``, ``rate``,
    ``amplitude``), waypoints (``times`` in s, ``positions``: per time one list of n joint
    positions, rad or m, or one number for every joint) or file (``file``: an .npz with arrays
    ``t`` (N) and ``q`` (N×n), or a .csv of n + 1 columns t, q_1…q_n, an optional header line;
    a relative path is relative to the scenario file) or task_space (``paths``: one ``TaskPath``
    per end effector, planned through the generalized Jacobian before the run; the guide
    *End-effector paths*). Splined as the module says; outside the times the last value is held
    with zero derivatives."""

    kind: str = "exponential"  # exponential (the paper's) | waypoints | file | task_space
    times: list[float] = dc.field(default_factory=list)  # waypoints: s, strictly increasing
    # waypoints: per time one list of n joint positions (rad, m)
    positions: list[list[float]] = dc.field(default_factory=list, metadata={"per_joint": "columns"})
    file: str = ""  # file: .npz (t, q) or .csv (t, q_1 … q_n), relative to the scenario file
    end_velocity: str = "zero"  # waypoints, file: zero (at rest at both ends) | not_a_knot
    # task_space: minimum_velocity (the pseudo-inverse of J*) | base_attitude (the reaction null space)
    null_space: str = "minimum_velocity"
    paths: list[TaskPath] = dc.field(default_factory=list)  # task_space: one path per end effector
    damping: float = 1e-4  # task_space: λ of the damped least squares, in the units of J*'s singular values
    gain: float = 20.0  # task_space: 1/s, the plan's feedback on its own path error (closed-loop RMRC)
    tolerance: float = 1e-9  # task_space: the planner's integrator accuracy (Drake's runge_kutta5)
    plan_period: float = 1e-2  # task_space: s, the knot spacing of the planned joint spline
    min_singular_value: float = 1e-3  # task_space: exit 3 when J*'s smallest singular value falls below (0: never)
    path_tolerance: float = 1e-6  # task_space: m and rad, exit 3 when the plan leaves its path by more

    def joints(self) -> int:
        """n of the samples (waypoints: the first position's length; a file: its columns)."""
        if self.kind == "exponential":
            return super().joints()
        if self.kind == "task_space":
            raise ParameterError("trajectory.kind", "task_space: the number of joints comes from the model")
        if self.kind == "waypoints":
            first = self.positions[0] if self.positions else []
            return len(first) if isinstance(first, (list, tuple)) else 1
        return read_trajectory_file(self.file)[1].shape[1]

    def validate(self, prefix: str = "trajectory.", n: int | None = None) -> "TrajectoryConfig":
        if self.kind not in TRAJECTORY_KINDS:
            raise ParameterError(prefix + "kind", f"must be one of {', '.join(TRAJECTORY_KINDS)}", self.kind)
        if self.kind == "exponential":
            return super().validate(prefix, n)
        if self.kind == "task_space":
            return self._validate_task_space(prefix)
        if self.end_velocity not in END_VELOCITY:
            raise ParameterError(
                prefix + "end_velocity", f"must be one of {', '.join(END_VELOCITY)}", self.end_velocity
            )
        self.spline(prefix, n)
        return self

    def _validate_task_space(self, prefix: str) -> "TrajectoryConfig":
        """The task_space fields that need no model (the model's: ``ffsm.systems.task_space``)."""
        if self.null_space not in NULL_SPACE:
            raise ParameterError(prefix + "null_space", f"must be one of {', '.join(NULL_SPACE)}", self.null_space)
        if not self.paths:
            raise ParameterError(
                prefix + "paths", "must give one path (body, point, times, positions) per end effector"
            )
        for name in ("damping", "gain", "min_singular_value"):
            nonnegative(prefix + name, getattr(self, name))
        for name in ("tolerance", "plan_period", "path_tolerance"):
            positive(prefix + name, getattr(self, name))
        for i, path in enumerate(self.paths):
            if not isinstance(path.body, str) or not path.body:
                raise ParameterError(f"{prefix}paths[{i}].body", "must name a body of the model", path.body)
            vector(f"{prefix}paths[{i}].point", path.point, 3)
            path.samples(f"{prefix}paths[{i}].")
        return self

    def samples(self, prefix: str = "trajectory.", n: int | None = None) -> tuple[np.ndarray, np.ndarray, str]:
        """(t (N), q (N×n), the field they come from), checked: finite, N ≥ 2 (4 for
        not-a-knot ends), times strictly increasing, n joint columns."""
        n = self.joints() if n is None else n
        if self.kind == "waypoints":
            field = prefix + "times"
            t = vector(field, self.times, len(self.times)) if len(self.times) else np.zeros(0)
            if len(self.positions) != len(t):
                raise ParameterError(
                    prefix + "positions", f"must give one position per time ({len(t)})", len(self.positions)
                )
            q = (
                np.array([joint_vector(f"{prefix}positions[{i}]", p, n) for i, p in enumerate(self.positions)])
                if len(t)
                else np.zeros((0, n))
            )
        else:
            field = prefix + "file"
            t, q = read_trajectory_file(self.file, field, n)
        need = 4 if self.end_velocity == "not_a_knot" else 2
        if len(t) < need:
            raise ParameterError(field, f"must give at least {need} samples (end_velocity {self.end_velocity})", len(t))
        if np.any(np.diff(t) <= 0):
            i = int(np.argmax(np.diff(t) <= 0))
            raise ParameterError(
                field, f"times must increase strictly (t[{i + 1}] = {t[i + 1]:g} after t[{i}] = {t[i]:g})"
            )
        return t, q, field

    def spline(self, prefix: str = "trajectory.", n: int | None = None) -> PiecewisePolynomial:
        """The Drake ``PiecewisePolynomial`` of q_d (waypoints, file), q̈_d checked finite."""
        if self.kind == "task_space":
            raise ValueError(
                "trajectory: a task_space kind is planned with the model (ffsm.systems.task_space.plan_task_space)"
            )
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
        if self.kind == "task_space":  # q_d starts at initial.q: the plan needs it
            raise ParameterError(
                "initial.q",
                f"must be given with a task_space trajectory on a model of {n} joints (the plan starts from it)",
            )
        pp = self.spline(n=n)
        if not pp.start_time() <= t <= pp.end_time():
            hold = pp.value(min(max(t, pp.start_time()), pp.end_time())).reshape(-1)
            return hold, np.zeros(len(hold)), np.zeros(len(hold))
        return tuple(pp.derivative(k).value(t).reshape(-1) if k else pp.value(t).reshape(-1) for k in range(3))


def read_trajectory_file(
    path: str, field: str = "trajectory.file", n: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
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
            raise ParameterError(field, f"the .npz has no array {', '.join(missing)} (needs t (N) and q (N x n))", path)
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
        raise ParameterError(
            field, f"q must be N x {n if n is not None else 'n'} with N = len(t) = {len(t)}", tuple(q.shape)
        )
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


def DesiredTrajectory(
    params: ExponentialTrajectory | TrajectoryConfig | None = None, trajectory=None, n: int | None = None
) -> Diagram:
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
        trajectory, params = params.spline(n=n), None  # waypoints or file: the checked spline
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
            raise ParameterError(
                "trajectory", f"must be a {n}x1 Drake trajectory", (trajectory.rows(), trajectory.cols())
            )
        source = builder.AddNamedSystem("drake_trajectory", TrajectorySource(trajectory, output_derivative_order=2))
    split = builder.AddNamedSystem("split", Demultiplexer([n] * 3))
    builder.Connect(source.get_output_port(), split.get_input_port())
    for i, name in enumerate(("q_d", "qdot_d", "qddot_d")):
        builder.ExportOutput(split.get_output_port(i), name)
    diagram = builder.Build()
    diagram.set_name("trajectory")
    return diagram
