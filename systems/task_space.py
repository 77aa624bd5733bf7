"""End-effector paths of a free-floating robot (``trajectory.kind: task_space``), planned before
the run through the generalized Jacobian J* (``ffsm.models.jacobian``).

Each path (``TaskPath``) passes its waypoints at their times, C² (``SmoothPath``: quintic
segments with the velocities and accelerations of Drake's C² cubic spline of the waypoints at
the interior ones), at rest at both ends (zero velocity and acceleration), positions in World
and, optionally, roll-pitch-yaw angles interpolated likewise (ω_d from the rates of the
angles). The plan integrates, together with the base's pose under the momentum constraint, the
resolved motion rate control (Umetani and Yoshida, 1989; closed loop on the plan's own error):

    ẋ_r = ẋ_d + K (x_d − x) − J_b H_b⁻¹ h_Bo        (the drift of a nonzero momentum h),
    q̇ = J*⁺_λ ẋ_r + N ζ,     J*⁺_λ = J*ᵀ (J* J*ᵀ + λ² I)⁻¹,   N = I − J*⁺ J*,
    v_b = −H_b⁻¹ H_bm q̇ + H_b⁻¹ h_Bo,

J* the stacked generalized Jacobians of every path (3 rows for a position, 6 with an
orientation), λ the damping, K the gain. ``null_space: minimum_velocity`` takes ζ = 0 (the
least-norm q̇); ``base_attitude`` (the reaction null space of Nenchev, Yoshida et al.) takes
ζ = −(R_ω N)⁺_λ (R_ω J*⁺_λ ẋ_r + ω_drift), R_ω the base response's angular rows: the base's
angular velocity driven to zero with the redundancy left after the paths. The state [q_b, q]
is integrated by Drake's runge_kutta5 at the accuracy ``tolerance``, sampled every
``plan_period`` and at every waypoint time, and q_d is the C² cubic spline through the samples
with the planned q̇ at both ends: q̇_d and q̈_d are its derivatives, so q̈_d is the derivative of q̇_d.

A plan that cannot follow its path stops at the first accepted integrator step (a monitor
checks each) where the path's point, now or, the plan being singular or off its path, later, is
farther from its arm's first joint than the arm's reach (out of reach: the sum of the distances
between the arm's joints, an upper bound for revolute joints whatever the base does), where J*'s
smallest singular value is below ``min_singular_value`` (a singularity: kinematic, or dynamic,
which depends on the masses), or where the plan is farther than ``path_tolerance`` from its path
(too fast, or too near a singularity for the damped inverse); ``Plan.failure`` then says when
and why, and the samples up to it are kept.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import EventStatus, LeafSystem
from pydrake.trajectories import PiecewisePolynomial

from ffsm.models.dynamics import reduced_dynamics
from ffsm.models.jacobian import momentum_about_base, point_jacobian
from ffsm.systems.params import ParameterError
from ffsm.systems.trajectory import TrajectoryConfig

#: m: a given first point farther than this from the point at the initial state is bad input
START_TOLERANCE_M = 1e-3
#: rad: the same for a given first orientation
START_TOLERANCE_RAD = 1e-3


@dc.dataclass
class Task:
    """One path resolved on the model: the body, the point, the splines of the path."""

    body: object  # the Body
    point: np.ndarray  # m, body frame
    position: SmoothPath
    rpy: SmoothPath | None
    label: str  # trajectory.paths[i] (body)
    root: object = None  # the frame on the base side of the arm's first joint
    root_joint: str = ""
    reach: float | None = None  # m, the arm's length from its first joint to the point (None: a prismatic joint)

    @property
    def rows(self) -> int:
        return 6 if self.rpy is not None else 3

    def desired(self, t: float):
        """(p_d, v_d, R_d or None, ω_d or None) at t; outside the path's times it holds still."""
        pp = self.position
        inside = pp.start_time() <= t <= pp.end_time()
        tc = min(max(t, pp.start_time()), pp.end_time())
        p, v = pp.value(tc).ravel(), (pp.EvalDerivative(tc, 1).ravel() if inside else np.zeros(3))
        if self.rpy is None:
            return p, v, None, None
        a = self.rpy.value(tc).ravel()
        da = self.rpy.EvalDerivative(tc, 1).ravel() if inside else np.zeros(3)
        rpy = RollPitchYaw(a)
        return p, v, RotationMatrix(rpy).matrix(), rpy.CalcAngularVelocityInParentFromRpyDt(da)


def _spline(t, values) -> PiecewisePolynomial:
    zero = np.zeros((values.shape[1], 1))
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, values.T, zero, zero)


class SmoothPath:
    """x(t) through the waypoints (t_i, x_i): on each segment the quintic that matches the value,
    velocity and acceleration at both of its ends, those of Drake's C² cubic spline through the
    waypoints (zero end velocities) at the interior waypoints and zero at both ends. So x is C²
    and at rest (no velocity, no acceleration) at its ends, where it is then held."""

    def __init__(self, t, X):
        t, X = np.asarray(t, float), np.asarray(X, float)
        cubic = _spline(t, X)
        V = np.array([cubic.EvalDerivative(ti, 1).ravel() for ti in t])
        A = np.array([cubic.EvalDerivative(ti, 2).ravel() for ti in t])
        V[[0, -1]] = 0.0
        A[[0, -1]] = 0.0
        self.t = t
        self.coef = []  # per segment: 6 × dim, x = Σ_k c_k τ^k with τ = t − t_i
        for i in range(len(t) - 1):
            h = t[i + 1] - t[i]
            M = np.array(
                [
                    [1, 0, 0, 0, 0, 0],
                    [0, 1, 0, 0, 0, 0],
                    [0, 0, 2, 0, 0, 0],
                    [1, h, h**2, h**3, h**4, h**5],
                    [0, 1, 2 * h, 3 * h**2, 4 * h**3, 5 * h**4],
                    [0, 0, 2, 6 * h, 12 * h**2, 20 * h**3],
                ]
            )
            self.coef.append(np.linalg.solve(M, np.vstack([X[i], V[i], A[i], X[i + 1], V[i + 1], A[i + 1]])))

    def start_time(self) -> float:
        return float(self.t[0])

    def end_time(self) -> float:
        return float(self.t[-1])

    def EvalDerivative(self, t: float, order: int = 0) -> np.ndarray:
        """The ``order``-th time derivative at t (a column), the end values held outside."""
        tc = min(max(t, self.t[0]), self.t[-1])
        if tc != t and order:
            return np.zeros((self.coef[0].shape[1], 1))
        i = min(int(np.searchsorted(self.t, tc, side="right")) - 1, len(self.coef) - 1)
        tau, c = tc - self.t[i], self.coef[i]
        k = np.arange(order, 6)
        fall = np.ones(len(k))
        for j in range(order):
            fall *= k - j
        return ((fall * tau ** (k - order)) @ c[order:]).reshape(-1, 1)

    def value(self, t: float) -> np.ndarray:
        return self.EvalDerivative(t, 0)


def pose_of(plant, context, body, point):
    """(p (3), R (3×3)): the point's position and the body's orientation in World."""
    X = plant.EvalBodyPoseInWorld(context, body)
    return X.multiply(point), X.rotation().matrix()


def arm_joints(plant, context, body, point) -> list[int]:
    """The joints (velocity order) on the path from the base to ``body``: the nonzero columns of
    its fixed-base Jacobian J_m (a revolute column holds its axis, a prismatic one too)."""
    Jm = point_jacobian(plant, context, body, point)[:, 6:]
    return [int(j) for j in np.flatnonzero(np.abs(Jm).max(axis=0) > 0.0)]


def arm_reach(plant, context, robot, arm, body, point):
    """(the first joint's frame on its parent, its name, the arm's reach): Σ of the distances
    between consecutive joint origins of the arm, and from the last to the point (m; constant
    for revolute joints, whose origins lie on their axes). A point farther than the reach from
    the first joint is out of reach whatever the base does. None as the reach with a prismatic joint."""
    by_v = {
        plant.get_joint(j).velocity_start(): plant.get_joint(j)
        for j in plant.GetJointIndices()
        if plant.get_joint(j).num_velocities() == 1
    }
    joints = [by_v[6 + j] for j in arm]
    root = joints[0].frame_on_parent()
    if any(robot.joints[j].type != "revolute" for j in arm):
        return root, joints[0].name(), None
    origins = [jt.frame_on_child().CalcPoseInWorld(context).translation() for jt in joints]
    origins.append(plant.EvalBodyPoseInWorld(context, body).multiply(point))
    return root, joints[0].name(), float(sum(np.linalg.norm(b - a) for a, b in zip(origins, origins[1:])))


def resolve_tasks(config: TrajectoryConfig, plant, robot, x0, prefix: str = "trajectory.") -> list[Task]:
    """The checked paths on the model at the initial state ``x0``: each body exists, an
    orientation has an arm of at least 6 joints, a given first point lies within 1 mm (1 mrad)
    of the point at ``x0`` (and is then replaced by it), the paths ask no more rows than there
    are joints. ParameterError (exit 2) otherwise, naming the field."""
    config.validate(prefix)
    ctx = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(ctx, x0)
    bodies = [b.name for b in robot.bodies]
    tasks, rows = [], 0
    for i, path in enumerate(config.paths):
        at = f"{prefix}paths[{i}]."
        if path.body not in bodies:
            raise ParameterError(at + "body", "must name a body of the model: " + ", ".join(bodies), path.body)
        body = robot.body(plant, path.body)  # the robot's name (an arm's prefix, SDFormat's scope)
        point = np.asarray(path.point, float)
        t, P, R = path.samples(at)
        p0, R0 = pose_of(plant, ctx, body, point)
        arm = arm_joints(plant, ctx, body, point)
        if R is not None:
            if len(arm) < 6:
                names = ", ".join(robot.joint_names[j] for j in arm)
                raise ParameterError(
                    at + "orientations",
                    f"need an arm of at least 6 joints to {path.body} "
                    f"(it has {len(arm)}: {names}); give positions only",
                )
        if len(P) == len(t) - 1:  # the first point left out: the path starts where the point is
            P = np.vstack([p0, P])
            if R is not None:
                R = np.vstack([RollPitchYaw(RotationMatrix(R0)).vector(), R])
        else:
            gap = float(np.linalg.norm(P[0] - p0))
            if gap > START_TOLERANCE_M:
                raise ParameterError(
                    at + "positions[0]",
                    f"must lie within 1 mm of the point at the initial state, "
                    f"[{p0[0]:.6g}, {p0[1]:.6g}, {p0[2]:.6g}] m ({gap * 1e3:.3g} mm away), or be left "
                    "out (times then has one entry more)",
                    P[0].tolist(),
                )
            P[0] = p0
            if R is not None:
                Rg = RotationMatrix(RollPitchYaw(R[0])).matrix()
                angle = RotationMatrix(Rg @ R0.T).ToAngleAxis().angle()
                if angle > START_TOLERANCE_RAD:
                    rpy0 = RollPitchYaw(RotationMatrix(R0)).vector()
                    raise ParameterError(
                        at + "orientations[0]",
                        "must lie within 1 mrad of the body's orientation at "
                        f"the initial state, roll-pitch-yaw [{rpy0[0]:.6g}, {rpy0[1]:.6g}, "
                        f"{rpy0[2]:.6g}] rad ({angle:.3g} rad away), or be left out",
                        R[0].tolist(),
                    )
                R[0] = RollPitchYaw(RotationMatrix(R0)).vector()
        if R is not None:
            R = np.unwrap(R, axis=0)
        rows += 6 if R is not None else 3
        root, root_joint, reach = arm_reach(plant, ctx, robot, arm, body, point)
        tasks.append(
            Task(
                body,
                point,
                SmoothPath(t, P),
                None if R is None else SmoothPath(t, R),
                f"{prefix}paths[{i}] ({path.body})",
                root,
                root_joint,
                reach,
            )
        )
    if rows > robot.n:
        raise ParameterError(
            prefix + "paths",
            f"ask {rows} rows (3 per position, 6 with an orientation) of a model of "
            f"{robot.n} joints; give at most {robot.n}",
        )
    return tasks


def _dls(s, lam):
    """The damped inverse of singular values: s / (s² + λ²), zero where s and λ are zero."""
    d = s * s + lam * lam
    return np.divide(s, d, out=np.zeros_like(s), where=d > 0.0)


class RmrcPlanner(LeafSystem):
    """The plan's ODE: continuous state the plant's positions [q_b (7), q (n)], their rates from
    resolved motion rate control through J* (the module docstring). ``rates`` is the same
    arithmetic for a sample: (d[q_b, q]/dt, q̇, J*'s smallest singular value, each path's error:
    m, or the larger of m and rad with an orientation)."""

    def __init__(self, plant, tasks: list[Task], config: TrajectoryConfig, momentum):
        super().__init__()
        self.plant, self.tasks, self.config = plant, tasks, config
        self.momentum = np.asarray(momentum, float)
        self._drift = bool(np.any(self.momentum != 0.0))  # zero momentum: no drift term to compute
        self.n = plant.num_velocities() - 6
        self._ctx = plant.CreateDefaultContext()
        self.DeclareContinuousState(plant.num_positions())
        self.set_name("rmrc_planner")

    def set_positions(self, q):
        q = np.array(q, float)
        q[:4] /= np.linalg.norm(q[:4])
        self.plant.SetPositions(self._ctx, q)
        return q

    def check(self, t, smin, errs):
        """None, or the failure at the sample (t, J*'s smallest singular value, each path's error)
        whose positions were set last: out of reach (the point beyond its arm's reach now, or, the
        plan singular or off its path, later on its path), singular, or off its path (the module
        docstring)."""
        cfg = self.config
        err = max(errs)
        beyond = self.beyond_reach(t)
        if beyond is None and (smin < cfg.min_singular_value or err > cfg.path_tolerance):
            beyond = self.beyond_reach(t, ahead=True)  # stretched toward a point out of reach?
        if beyond is not None:
            task, dist, when = beyond
            return {
                "cause": f"task_space: {task.label}: out of reach: the path's point at t = {when:.4g} s is "
                f"{dist:.4g} m from the arm's first joint {task.root_joint}, beyond the arm's reach "
                f"{task.reach:.4g} m (the plan stops at t = {t:.4g} s, J*'s smallest singular value "
                f"{smin:.3g})",
                "t": float(t),
                "distance_m": dist,
                "sigma_min": smin,
            }
        if smin < cfg.min_singular_value:
            return {
                "cause": f"task_space: J*'s smallest singular value {smin:.3g} < min_singular_value = "
                f"{cfg.min_singular_value:g} at t = {t:.4g} s: a singular path (kinematic or dynamic "
                "singularity)",
                "t": float(t),
                "sigma_min": smin,
            }
        if err > cfg.path_tolerance:
            label = self.tasks[int(np.argmax(errs))].label
            return {
                "cause": f"task_space: {label}: the plan is {err:.3g} (m or rad) from its path at t = {t:.4g} s, "
                f"more than path_tolerance = {cfg.path_tolerance:g} (J*'s smallest singular value "
                f"{smin:.3g}): the path cannot be followed (too fast, or too near a singularity)",
                "t": float(t),
                "path_error": err,
                "sigma_min": smin,
            }
        return None

    def beyond_reach(self, t, ahead=False):
        """(the task, the distance, the path's time) of the first path whose point at t (with
        ``ahead``: at any later time of its path, 200 samples) is farther from its arm's first joint,
        where it is at the positions last set, than the arm's reach; None when every point is in reach."""
        for task in self.tasks:
            if task.reach is None:
                continue
            root = task.root.CalcPoseInWorld(self._ctx).translation()
            end = task.position.end_time()
            for when in np.linspace(t, end, 200) if ahead and t < end else [t]:
                dist = float(np.linalg.norm(task.desired(when)[0] - root))
                if dist > task.reach:
                    return task, dist, float(when)
        return None

    def DoCalcTimeDerivatives(self, context, derivatives):
        q = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector(self.rates(context.get_time(), q)[0])

    def rates(self, t, q):
        plant, ctx, cfg = self.plant, self._ctx, self.config
        self.set_positions(q)
        M = plant.CalcMassMatrix(ctx)
        Mb = M[:6, :6]
        R = -np.linalg.solve(Mb, M[:6, 6:])  # base response −H_b⁻¹ H_bm
        b = (
            np.linalg.solve(Mb, momentum_about_base(plant, ctx, self.momentum)) if self._drift else np.zeros(6)
        )  # base drift H_b⁻¹ h_Bo
        Js, rs, errs = [], [], []
        for task in self.tasks:
            J = point_jacobian(plant, ctx, task.body, task.point)
            Jstar, drift = J[:, 6:] + J[:, :6] @ R, J[:, :6] @ b
            p, Rot = pose_of(plant, ctx, task.body, task.point)
            p_d, v_d, R_d, w_d = task.desired(t)
            e = p_d - p
            errs.append(float(np.linalg.norm(e)))
            Js.append(Jstar[3:])
            rs.append(v_d + cfg.gain * e - drift[3:])
            if R_d is not None:
                aa = RotationMatrix(R_d @ Rot.T).ToAngleAxis()
                e_o = aa.angle() * aa.axis()
                errs[-1] = max(errs[-1], abs(aa.angle()))
                Js.append(Jstar[:3])
                rs.append(w_d + cfg.gain * e_o - drift[:3])
        J, r = np.vstack(Js), np.concatenate(rs)
        U, s, Vt = np.linalg.svd(J, full_matrices=False)
        qdot = Vt.T @ (_dls(s, cfg.damping) * (U.T @ r))
        if cfg.null_space == "base_attitude":
            N = np.eye(self.n) - Vt.T @ Vt
            Rw = R[:3]
            A = Rw @ N
            Ua, sa, Vta = np.linalg.svd(A, full_matrices=False)
            w0 = Rw @ qdot + b[:3]
            qdot = qdot + N @ (Vta.T @ (_dls(sa, cfg.damping) * (Ua.T @ -w0)))
        v = np.concatenate([R @ qdot + b, qdot])
        return plant.MapVelocityToQDot(ctx, v), qdot, float(s.min()), errs


@dc.dataclass
class Plan:
    """A planned task_space trajectory: the samples (``t``, the plant positions ``q`` (K × (7 + n)),
    the planned joint rates ``qdot``, J*'s smallest singular value ``sigma_min``, the distance to
    the path ``path_error`` (m or rad)), the splines of the joints (``joints``: q_d, n rows) and
    of the base pose (``base``: [qw qx qy qz x y z], 7 rows), the paths (``tasks``) and, when the
    path could not be followed to the end, ``failure`` ({cause, t})."""

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    sigma_min: np.ndarray
    path_error: np.ndarray
    joints: PiecewisePolynomial
    base: PiecewisePolynomial
    tasks: list
    failure: dict | None = None
    momentum: np.ndarray | None = None  # [L; P] about the World origin, conserved along the plan

    @property
    def end_time(self) -> float:
        return float(self.t[-1])


def initial_momentum(plant, x0) -> np.ndarray:
    """[L; P] of the state ``x0`` about the World origin (World): conserved along the plan."""
    ctx = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(ctx, x0)
    h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.zeros(3))
    return np.concatenate([h.rotational(), h.translational()])


def plan_task_space(
    config: TrajectoryConfig, plant, robot, x0, t0: float, horizon: float, prefix: str = "trajectory."
) -> Plan:
    """Plans the paths of ``config`` from the state ``x0`` at t0 to ``horizon`` (the module
    docstring). Bad input is a ParameterError (``resolve_tasks``); a path that cannot be followed
    gives a Plan with ``failure`` set, its samples up to that time kept."""
    tasks = resolve_tasks(config, plant, robot, x0, prefix)
    nq = plant.num_positions()
    planner = RmrcPlanner(plant, tasks, config, initial_momentum(plant, x0))
    sim = Simulator(planner)
    integrator = ResetIntegratorFromFlags(sim, "runge_kutta5", config.plan_period)
    integrator.set_target_accuracy(config.tolerance)
    ctx = sim.get_mutable_context()
    ctx.SetTime(t0)
    ctx.SetContinuousState(x0[:nq])
    samples, failure = [], []

    def sample(t):
        q = planner.set_positions(ctx.get_continuous_state_vector().CopyToVector())
        _, qdot, smin, errs = planner.rates(t, q)
        return t, q, qdot, smin, errs

    def monitor(context):  # every accepted step: stop where the path cannot be followed
        if failure:
            return EventStatus.ReachedTermination(planner, failure[0]["cause"])
        s = sample(context.get_time())
        why = planner.check(*s[:1], s[3], s[4])
        if why is not None:
            samples.append(s)
            failure.append(why)
            return EventStatus.ReachedTermination(planner, why["cause"])
        return EventStatus.DidNothing()

    sim.set_monitor(monitor)
    sim.Initialize()
    # the samples: every plan_period, and every waypoint time (where the path's jerk may jump)
    grid = np.arange(t0, horizon, config.plan_period)
    grid = np.append(grid[grid < horizon - 1e-3 * config.plan_period] if len(grid) else grid, horizon)
    waypoints = np.unique(np.concatenate([task.position.t for task in tasks]))
    waypoints = waypoints[(waypoints > t0) & (waypoints < horizon)]
    far = (
        np.min(np.abs(grid[:, None] - waypoints[None, :]), axis=1) > 1e-3 * config.plan_period
        if len(waypoints)
        else np.ones(len(grid), bool)
    )
    grid = np.sort(np.concatenate([grid[far], waypoints]))
    for tk in grid:
        try:
            if tk > ctx.get_time():
                sim.AdvanceTo(tk)
        except RuntimeError as err:
            failure.append(
                {
                    "cause": f"task_space: the planner's integrator failed at t = {ctx.get_time():.4g} s "
                    f"({' '.join(str(err).split())[:160]})",
                    "t": float(ctx.get_time()),
                }
            )
        if failure:
            break
        samples.append(sample(float(tk)))
    failure = failure[0] if failure else None
    T = np.array([s[0] for s in samples])
    Q = np.array([s[1] for s in samples])
    QD = np.array([s[2] for s in samples])
    S = np.array([s[3] for s in samples])
    E = np.array([max(s[4]) for s in samples])
    n = robot.n
    if len(T) >= 2:
        qdot_b = [planner.rates(T[k], Q[k])[0][:7] for k in (0, -1)]
        joints = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
            T, Q[:, 7:].T, QD[0].reshape(-1, 1), QD[-1].reshape(-1, 1)
        )
        base = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
            T, Q[:, :7].T, qdot_b[0].reshape(-1, 1), qdot_b[1].reshape(-1, 1)
        )
    else:  # stopped at its first sample: hold it
        joints = PiecewisePolynomial.ZeroOrderHold([t0, t0 + 1.0], np.tile(Q[0, 7:].reshape(-1, 1), 2))
        base = PiecewisePolynomial.ZeroOrderHold([t0, t0 + 1.0], np.tile(Q[0, :7].reshape(-1, 1), 2))
    assert joints.rows() == n
    return Plan(T, Q, QD, S, E, joints, base, tasks, failure, planner.momentum)


def _rpy(Rm) -> np.ndarray:
    return RollPitchYaw(RotationMatrix(Rm)).vector()


def plan_logs(plan: Plan, plant, t: np.ndarray, x: np.ndarray) -> dict:
    """What a run logs of its plan at the log times ``t`` (its plant states ``x``), per path k
    in order: ``ee_planned`` and ``ee_actual`` (N × 6k: [x, y, z (m), roll, pitch, yaw (rad)] of
    each path, World), ``ee_path`` (N × 3k, the path's positions), ``ee_position_error`` and
    ``ee_orientation_error`` (N × k: actual against planned, m and rad: the angle of R_pᵀ R_a),
    ``base_planned`` (N × 7, [qw qx qy qz x y z]), ``jstar_sigma_min`` (N: J*'s smallest
    singular value at the planned state) and ``u_plan`` (N × n: the joint torques the plan needs,
    H* q̈_d + c* of eq. (3) at the planned state, the base velocity −H_b⁻¹ H_bm q̇_d + H_b⁻¹ h_Bo)."""
    ctx = plant.CreateDefaultContext()
    nq = plant.num_positions()
    k = len(plan.tasks)
    out = {
        name: np.zeros((len(t), w))
        for name, w in (
            ("ee_planned", 6 * k),
            ("ee_actual", 6 * k),
            ("ee_path", 3 * k),
            ("ee_position_error", k),
            ("ee_orientation_error", k),
            ("base_planned", 7),
        )
    }
    out["jstar_sigma_min"] = np.zeros(len(t))
    out["u_plan"] = np.zeros((len(t), plan.joints.rows()))
    d1, d2 = plan.joints.derivative(1), plan.joints.derivative(2)
    for i, ti in enumerate(t):
        tc = min(max(ti, plan.t[0]), plan.t[-1])
        qb = plan.base.value(tc).ravel()
        qb[:4] /= np.linalg.norm(qb[:4])
        plant.SetPositions(ctx, np.concatenate([qb, plan.joints.value(tc).ravel()]))
        out["base_planned"][i] = qb
        planned = [pose_of(plant, ctx, task.body, task.point) for task in plan.tasks]
        M = plant.CalcMassMatrix(ctx)
        R = -np.linalg.solve(M[:6, :6], M[:6, 6:])
        rows = []
        for task in plan.tasks:
            J = point_jacobian(plant, ctx, task.body, task.point)
            Jstar = J[:, 6:] + J[:, :6] @ R
            rows.append(Jstar if task.rpy is not None else Jstar[3:])
        out["jstar_sigma_min"][i] = np.linalg.svd(np.vstack(rows), compute_uv=False).min()
        inside = plan.t[0] <= ti <= plan.t[-1]
        qd_dot = d1.value(tc).ravel() if inside else np.zeros(R.shape[1])
        b = (
            np.linalg.solve(M[:6, :6], momentum_about_base(plant, ctx, plan.momentum))
            if plan.momentum is not None
            else np.zeros(6)
        )
        plant.SetVelocities(ctx, np.concatenate([R @ qd_dot + b, qd_dot]))
        H, c = reduced_dynamics(plant, ctx)
        out["u_plan"][i] = H @ (d2.value(tc).ravel() if inside else 0.0 * qd_dot) + c
        plant.SetPositions(ctx, x[i, :nq] / np.r_[np.linalg.norm(x[i, :4]) * np.ones(4), np.ones(nq - 4)])
        for j, task in enumerate(plan.tasks):
            p_a, R_a = pose_of(plant, ctx, task.body, task.point)
            p_p, R_p = planned[j]
            out["ee_planned"][i, 6 * j : 6 * j + 6] = np.r_[p_p, _rpy(R_p)]
            out["ee_actual"][i, 6 * j : 6 * j + 6] = np.r_[p_a, _rpy(R_a)]
            out["ee_path"][i, 3 * j : 3 * j + 3] = task.desired(ti)[0]
            out["ee_position_error"][i, j] = np.linalg.norm(p_a - p_p)
            out["ee_orientation_error"][i, j] = RotationMatrix(R_p.T @ R_a).ToAngleAxis().angle()
    return out
