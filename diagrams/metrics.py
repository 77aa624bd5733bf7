"""Run metrics (``metrics.json``). Units SI; per-joint entries are lists of n, in the order of
``joints`` (a revolute joint's positions and errors in rad, a prismatic joint's in m; torques
in N·m, forces in N).

Error indices (Section 4.2.2, Tables 4-6), per joint i, on the log grid t_j (period Δ):

* ``IAE_paper``, ``ITAE_paper``, ``EC_paper``: the paper's definitions taken literally,
  (1/N) Σ_j |e1i(t_j)|, (1/N) Σ_j t_j |e1i(t_j)|, (1/N) Σ_j |u_i(t_j)|;
* ``IAE``, ``ITAE``, ``EC``: integrals ∫|e1i| dt (rad·s), ∫ t|e1i| dt (rad·s²), ∫|u_i| dt (N·m·s)
  by the trapezoidal rule;
* ``IAE_sum1ms`` etc.: the integrals divided by 1 ms, i.e. sums over 1 ms samples — the
  scale the paper's tables appear to use (docs/paper/reading.md, 8: it fits IAE and ITAE, it cannot
  fit EC, which exceeds what the torque limits allow).

Joint limits (the model file's, ``ffsm.models.limits``; the continuous plant does not enforce
them): ``position_limits`` and ``velocity_limits`` give each joint's [lower, upper] (null: no
limit on that side); ``time_outside_position_limits_s`` and ``time_outside_velocity_limits_s``
count, per joint, the log samples whose q_i (q̇_i) lies outside them, times the log period
(as ``time_outside_s`` counts the bound's).

Settling time (``settling_time_s``): the last log time at which |e1i| exceeds its final
band, the band being 2 % of max_t |e1i| (or ρ∞ if larger); 0 if it never leaves it.
"""

import math

import numpy as np

SAMPLE_1MS = 1e-3


#: The metrics of metrics.json a sweep's ``metrics:`` may name: scalars, per-joint lists (n
#: values: ``name``, ``name_j1`` … ``name_j<n>`` or ``name_max``), and the keys of the
#: ``simulator`` and ``invariants`` blocks (``simulator.steps``). The other keys (RUN_KEYS:
#: scenario, controller, versions, failure, schema_version, the model's joints and their units,
#: its pre-pass's report, and u_max, the scenario's limits) describe the run and are no summary column. Tested against
#: a run's file.
SCALAR_METRICS = (
    "horizon_s",
    "t_end_s",
    "samples",
    "bound_held",
    "first_violation_t",
    "time_outside_s",
    "max_abs_z_any_step",
    "excursions_any_step",
    "first_excursion_start_t",
    "first_excursion_end_t",
    "first_excursion_max_abs_z",
    "max_abs_z_before_first_excursion",
    "max_abs_z_after_first_excursion",
    "partial",
    "wall_time_s",
    "realtime_factor",
)
PER_JOINT_METRICS = (
    "time_outside_per_joint_s",
    "time_outside_position_limits_s",
    "time_outside_velocity_limits_s",
    "max_abs_z",
    "max_abs_z_after_1s",
    "max_excess_rad",
    "peak_abs_u_c",
    "peak_abs_u_c_any_step",
    "peak_abs_u",
    "saturated_fraction",
    "settling_time_s",
    "final_abs_e1",
    "IAE",
    "ITAE",
    "EC",
    "IAE_paper",
    "ITAE_paper",
    "EC_paper",
    "IAE_sum1ms",
    "ITAE_sum1ms",
    "EC_sum1ms",
)
NESTED_METRICS = {
    "simulator": (
        "integrator",
        "accuracy",
        "max_step_size",
        "steps",
        "step_shrinkages",
        "derivative_evaluations",
        "law_evaluations",
        "law_reused",
        "guarded_law_evaluations",
        "sample_period_s",
        "samples",
        "law_evaluations_per_sample",
        "adaptation",
        "law_wall_s",
        "smallest_step_s",
        "largest_step_s",
    ),
    "invariants": (
        "angular_momentum_drift",
        "linear_momentum_drift",
        "momentum_scale",
        "angular_momentum_drift_rel",
        "linear_momentum_drift_rel",
        "com_drift_m",
        "quaternion_norm_drift",
        "base_attitude_drift_rad",
        "base_attitude_final_rad",
        "base_position_drift_m",
    ),
}
#: the ``task_space`` block, in a run with a task_space trajectory only (``task_space.<key>``)
TASK_SPACE_METRICS = (
    "ee_position_error_max_m",
    "ee_position_error_rms_m",
    "ee_position_error_max_after_0_5s_m",
    "ee_orientation_error_max_rad",
    "ee_orientation_error_rms_rad",
    "path_error_max_m",
    "base_attitude_change_max_rad",
    "planned_base_attitude_change_max_rad",
    "jstar_min_singular_value",
    "joint_motion_rad",
    "peak_abs_qdot_d",
    "planned_torque_peak",
    "planned_torque_integral",
)
RUN_KEYS = (
    "schema_version",
    "versions",
    "scenario",
    "controller",
    "failure",
    "u_max",
    "model",
    "joints",
    "joint_units",
    "model_report",
    "position_limits",
    "velocity_limits",
)


def is_metric_name(name: str) -> bool:
    """Whether ``name`` is a metric of metrics.json or a summary column made from one."""
    if name in SCALAR_METRICS or name in PER_JOINT_METRICS:
        return True
    block, _, key = name.partition(".")
    if key:
        return key in {**NESTED_METRICS, "task_space": TASK_SPACE_METRICS}.get(block, ())
    base, _, suffix = name.rpartition("_")
    return base in PER_JOINT_METRICS and (
        suffix == "max" or (suffix[:1] == "j" and suffix[1:].isdigit() and int(suffix[1:]) >= 1)
    )


def _trapz(y, t):
    if len(t) < 2:
        return np.zeros(y.shape[1:])
    return np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)[:, None], axis=0)


def error_indices(t, e1, u) -> dict:
    """IAE, ITAE and EC per joint in the three forms documented above."""
    n = max(len(t), 1)
    ae, au = np.abs(e1), np.abs(u)
    iae, itae, ec = _trapz(ae, t), _trapz(t[:, None] * ae, t), _trapz(au, t)
    return {
        "IAE": iae,
        "ITAE": itae,
        "EC": ec,
        "IAE_paper": ae.sum(axis=0) / n,
        "ITAE_paper": (t[:, None] * ae).sum(axis=0) / n,
        "EC_paper": au.sum(axis=0) / n,
        "IAE_sum1ms": iae / SAMPLE_1MS,
        "ITAE_sum1ms": itae / SAMPLE_1MS,
        "EC_sum1ms": ec / SAMPLE_1MS,
    }


def settling_times(t, e1, rho_inf) -> np.ndarray:
    """Per joint; ``rho_inf`` one number or one per joint."""
    out = np.zeros(e1.shape[1])
    rho_inf = np.broadcast_to(np.asarray(rho_inf, float), (e1.shape[1],))
    for i in range(e1.shape[1]):
        a = np.abs(e1[:, i])
        band = max(0.02 * float(a.max(initial=0.0)), float(rho_inf[i]))
        idx = np.flatnonzero(a > band)
        out[i] = float(t[idx[-1]]) if idx.size else 0.0
    return out


def limit_arrays(robot) -> tuple[np.ndarray, np.ndarray]:
    """(position limits, velocity limits) of the model's joints, n×2 each ([lower, upper], ±inf: none)."""
    return (
        np.array([j.position_limits for j in robot.joints], float).reshape(-1, 2),
        np.array([j.velocity_limits for j in robot.joints], float).reshape(-1, 2),
    )


def time_outside_limits(signal: np.ndarray, limits: np.ndarray, dt: float) -> np.ndarray:
    """Per joint: the log samples of ``signal`` (N×n) outside [lower, upper] (``limits``, n×2),
    times the log period ``dt`` (s)."""
    outside = (signal < limits[:, 0]) | (signal > limits[:, 1])
    return np.sum(outside, axis=0) * dt


def base_attitude_change(x: np.ndarray) -> np.ndarray:
    """Rotation angle (rad) of the base from its first logged attitude, per sample."""
    quat = x[:, :4]
    q0 = quat[0] / np.linalg.norm(quat[0])
    return 2.0 * np.arccos(np.clip(np.abs(quat @ q0) / np.linalg.norm(quat, axis=1), 0.0, 1.0))


def invariants(plant, x: np.ndarray, robot=None) -> dict:
    """Momentum, centre-of-mass, quaternion and base drift along the logged states (rows
    that are not finite, the last samples of a run that blew up, are left out). The momentum
    scale sums m_i ‖v_i‖ over the model's bodies (``robot``; every body of the plant without it)."""
    x = x[np.all(np.isfinite(x), axis=1)]
    ctx = plant.CreateDefaultContext()
    bodies = (
        [robot.body(plant, b.name) for b in robot.bodies]
        if robot is not None
        else [plant.get_body(i) for i in range(plant.num_bodies()) if i != plant.world_body().index()]
    )
    masses = [b.default_mass() for b in bodies]
    L, P, com, scale = [], [], [], []
    for xi in x:
        plant.SetPositionsAndVelocities(ctx, xi)
        p = plant.CalcCenterOfMassPositionInWorld(ctx)
        h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.zeros(3))
        L.append(h.rotational())
        P.append(h.translational())
        com.append(p)
        speeds = [plant.EvalBodySpatialVelocityInWorld(ctx, b).translational() for b in bodies]
        scale.append(sum(m * math.sqrt(v @ v) for m, v in zip(masses, speeds)))  # = np.linalg.norm
    L, P, com = np.array(L), np.array(P), np.array(com)
    peak = float(max(scale)) if scale else 0.0
    dL = float(np.max(np.linalg.norm(L - L[0], axis=1))) if len(L) else 0.0
    dP = float(np.max(np.linalg.norm(P - P[0], axis=1))) if len(P) else 0.0
    qn = np.abs(np.linalg.norm(x[:, :4], axis=1) - 1.0)
    att = base_attitude_change(x) if len(x) else np.zeros(0)
    pos = np.linalg.norm(x[:, 4:7] - x[0, 4:7], axis=1) if len(x) else np.zeros(0)
    return {
        "angular_momentum_drift": dL,
        "linear_momentum_drift": dP,
        "momentum_scale": peak,
        "angular_momentum_drift_rel": dL / peak if peak > 0 else None,
        "linear_momentum_drift_rel": dP / peak if peak > 0 else None,
        "com_drift_m": float(np.max(np.linalg.norm(com - com[0], axis=1))) if len(com) else 0.0,
        "quaternion_norm_drift": float(qn.max(initial=0.0)),
        "base_attitude_drift_rad": float(att.max(initial=0.0)),
        "base_attitude_final_rad": float(att[-1]) if len(att) else 0.0,
        "base_position_drift_m": float(pos.max(initial=0.0)),
    }


def compute(scenario, logs, plant, watch, sim_stats, wall, robot) -> dict:
    t, e1, z = logs["t"], logs["e1"], logs["z"]
    u_c, u = logs["u_c"], logs["u"]
    abs_z = np.abs(z)
    outside = np.any(abs_z >= 1.0, axis=1)
    dt = scenario.log_period
    first_log = float(t[np.argmax(outside)]) if outside.any() else None
    firsts = [v for v in (first_log, watch.first_crossing_t) if v is not None]
    n = e1.shape[1]
    sat_frac = np.mean(np.abs(logs["delta_c"]) > 0.0, axis=0) if len(t) else np.zeros(n)
    u_max = scenario.actuators.u_max
    pos_limits, vel_limits = limit_arrays(robot)
    x = logs["x"]
    from ffsm.diagrams.provenance import METRICS_SCHEMA_VERSION, run_versions

    m = {
        "schema_version": METRICS_SCHEMA_VERSION,
        "versions": run_versions(),
        "scenario": scenario.name,
        "controller": scenario.controller.kind,
        "model": scenario.model.url
        if not robot.composed
        else " + ".join([f"bus {robot.source.bus.name}"] + [a.url for a in robot.source.arms]),
        "joints": robot.joint_names,
        "joint_units": robot.units,
        # what the model's pre-pass dropped (one heading per kind), modelled and refused
        "model_report": robot.report,
        "position_limits": pos_limits,
        "velocity_limits": vel_limits,
        "horizon_s": scenario.horizon,
        "t_end_s": float(t[-1]) if len(t) else 0.0,
        "samples": int(len(t)),
        # no verdict over a log without samples (a run that failed at t = 0)
        "bound_held": bool(not outside.any() and watch.max_abs_z < 1.0) if len(t) else None,
        "first_violation_t": min(firsts) if firsts else None,
        "time_outside_s": float(outside.sum() * dt),
        "time_outside_per_joint_s": (np.sum(abs_z >= 1.0, axis=0) * dt),
        "time_outside_position_limits_s": time_outside_limits(x[:, robot.joint_q], pos_limits, dt),
        "time_outside_velocity_limits_s": time_outside_limits(x[:, robot.joint_v_in_x], vel_limits, dt),
        "max_abs_z": abs_z.max(axis=0) if len(t) else np.zeros(n),
        "max_abs_z_any_step": watch.max_abs_z,
        # the bound's excursions over accepted steps (simulate._Watch): how many; the first one's
        # start, end and largest |z|; the largest |z| before it (over the whole run without one)
        # and after it (the later crossings; null without one or when it lasts to the end)
        "excursions_any_step": watch.excursions,
        "first_excursion_start_t": watch.first_crossing_t,
        "first_excursion_end_t": watch.first_excursion_end_t,
        "first_excursion_max_abs_z": watch.first_excursion_max_abs_z,
        "max_abs_z_before_first_excursion": (
            watch.max_abs_z_before_first_excursion if watch.excursions else watch.max_abs_z
        ),
        "max_abs_z_after_first_excursion": watch.max_abs_z_after_first_excursion,
        "max_abs_z_after_1s": (abs_z[t > 1.0].max(axis=0) if np.any(t > 1.0) else None),
        "max_excess_rad": (np.abs(e1) - logs["rho"]).max(axis=0) if len(t) else None,  # > 0: outside (log)
        "peak_abs_u_c": np.abs(u_c).max(axis=0) if len(t) else np.zeros(n),
        "peak_abs_u_c_any_step": watch.peak_abs_u_c,
        "peak_abs_u": np.abs(u).max(axis=0) if len(t) else np.zeros(n),
        "u_max": u_max,
        "saturated_fraction": sat_frac,
        "settling_time_s": settling_times(t, e1, scenario.bound.arrays(n)[1]),
        "final_abs_e1": np.abs(e1[-1]) if len(t) else None,
        "partial": watch.failure is not None,
        "failure": None if watch.failure is None else {k: v for k, v in watch.failure.items()},
        "simulator": sim_stats,
        "wall_time_s": wall,
        "realtime_factor": (float(t[-1]) / wall) if len(t) and wall > 0 else None,
    }
    m.update(error_indices(t, e1, u))
    m["invariants"] = invariants(plant, logs["x"], robot)
    if "ee_planned" in logs:
        m["task_space"] = task_space_metrics(logs)
    return _clean(m)


def _rms(y) -> float | None:
    return float(np.sqrt(np.mean(np.square(y)))) if np.size(y) else None


def task_space_metrics(logs) -> dict:
    """A task_space run's block (``ffsm.systems.task_space.plan_logs``): the end effectors'
    errors, actual against planned, over every path and log sample (position m, orientation
    rad: max, RMS; the max after 0.5 s); the plan's largest distance to its path (m); the base's
    attitude change from its first sample, actual and planned (max angle, rad); J*'s smallest
    singular value along the plan (at the log samples); the planned joint motion
    Σ_i ∫|q̇_d,i| dt (rad) and its peak |q̇_d| (rad/s); the torques the plan needs (``u_plan``:
    H* q̈_d + c* at the planned state), their peak (N·m, N) and Σ_i ∫|u_plan,i| dt, the
    controller's own terms left out."""
    t, ep, eo = logs["t"], logs["ee_position_error"], logs["ee_orientation_error"]
    k = ep.shape[1]
    planned = logs["ee_planned"].reshape(len(t), k, 6)[:, :, :3].reshape(len(t), 3 * k)
    base = logs["base_planned"]
    late = ep[t > 0.5]
    return {
        "ee_position_error_max_m": float(ep.max(initial=0.0)),
        "ee_position_error_rms_m": _rms(ep),
        "ee_position_error_max_after_0_5s_m": float(late.max()) if late.size else None,
        "ee_orientation_error_max_rad": float(eo.max(initial=0.0)),
        "ee_orientation_error_rms_rad": _rms(eo),
        "path_error_max_m": float(
            np.linalg.norm((planned - logs["ee_path"]).reshape(len(t), k, 3), axis=2).max(initial=0.0)
        ),
        "base_attitude_change_max_rad": float(base_attitude_change(logs["x"]).max(initial=0.0)) if len(t) else 0.0,
        "planned_base_attitude_change_max_rad": float(base_attitude_change(base).max(initial=0.0)) if len(t) else 0.0,
        "jstar_min_singular_value": float(logs["jstar_sigma_min"].min(initial=np.inf)) if len(t) else None,
        "joint_motion_rad": float(np.sum(_trapz(np.abs(logs["dqd"]), t))),
        "peak_abs_qdot_d": float(np.abs(logs["dqd"]).max(initial=0.0)),
        "planned_torque_peak": float(np.abs(logs["u_plan"]).max(initial=0.0)),
        "planned_torque_integral": float(np.sum(_trapz(np.abs(logs["u_plan"]), t))),
    }


def _clean(value):
    """JSON-safe: arrays to lists, NaN/inf to None."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return v if math.isfinite(v) else None
    return value
