"""The model check of ``ffsm check-model``: a user's robot described, and checked against
physics and a second dynamics engine before it is simulated.

``check_model(url)`` returns a report (a dict, what ``--json`` prints):

* ``model``: the base, the joints (name, type, axis, parent → child, actuator, units, and the
  file's ``position_limits``, ``velocity_limits``, ``effort_limit``: null where none), the
  bodies (mass, centre of mass, central inertia; the rules of ``ffsm.models.robot``), n and
  the state layout, and whether ffsm added the actuators;
* ``checks``: one entry each, ``status`` pass / fail / skipped with its numbers:

  - ``geometry``: the model parsed with its geometry, as the replay draws it: every mesh file
    resolves (beside the model, or through ``packages``); a missing file or an unmapped
    ``package://`` fails, naming it;
  - ``H_star_spd``: H*(q) of eq. (3) symmetric and positive definite at random configurations
    (smallest eigenvalue > 1e-9 × the largest);
  - ``pinocchio``: H* and the joint accelerations H*⁻¹(τ − c*) against Pinocchio's (crba,
    aba with zero base wrench) at random states, to ``PIN_RTOL`` relative (URDF and MJCF:
    Pinocchio from pip reads no SDFormat, so for one the check is skipped, as it is when
    Pinocchio is not installed: ``pip install 'ffsm[check]'``);
  - ``momentum``: linear and angular momentum drift, relative to the motion's own scale,
    over ``MOMENTUM_T`` s under constant random joint torques from rest, integrated by
    runge_kutta3 at accuracy ``MOMENTUM_ACCURACY`` (< ``MOMENTUM_RTOL``: the joint torques
    are internal, so both momenta stay zero).

``status`` of the report: pass when every check that ran passed, fail otherwise.
"""

from __future__ import annotations

import math

import numpy as np

from ffsm.models.compose import mount_name
from ffsm.models.dynamics import reduced_dynamics
from ffsm.models.errors import ParameterError
from ffsm.models.model_files import model_file
from ffsm.models.robot import RobotModel, add_drawn_robot, build_plant, model_source

PIN_RTOL = 1e-8
SPD_RTOL = 1e-9
MOMENTUM_T = 1.0
MOMENTUM_ACCURACY = 1e-10
MOMENTUM_RTOL = 1e-8
INSTALL_PIN = "pip install 'ffsm[check]' (or: pip install pin)"
#: the largest --samples: each sample costs ~0.3 ms for the 7-joint arm on a 2-core VM, so
#: 10,000 take ~3 s (and a 30-joint model tens of seconds); more adds no confidence worth the wait
MAX_SAMPLES = 10_000
#: seeds are 0 … 2**63 − 1: numpy's generator takes any integer >= 0, and the report's JSON
#: keeps the seed as a 64-bit integer for any reader
MAX_SEED = 2**63 - 1


def check_sampling(samples, seed, fields=("samples", "seed")) -> None:
    """ParameterError unless ``samples`` is an integer in 1 … MAX_SAMPLES and ``seed`` one in
    0 … MAX_SEED (``fields``: the names to report, the CLI's flags there)."""
    for value, low, high, field in ((samples, 1, MAX_SAMPLES, fields[0]), (seed, 0, MAX_SEED, fields[1])):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not low <= value <= high:
            raise ParameterError(field, f"must be an integer from {low} to {high:,}", value)


def random_state(robot: RobotModel, rng, *, rates: bool = True) -> np.ndarray:
    """A random full state [q, v]: any base attitude and position, joints in ±π rad (±0.3 m
    on a prismatic joint), base and joint rates of order 0.3-1 (zero with ``rates=False``)."""
    n = robot.n
    quat = rng.normal(size=4)
    x = np.zeros(robot.nq + robot.nv)
    x[:4] = quat / np.linalg.norm(quat)
    x[4:7] = rng.normal(size=3)
    span = np.array([math.pi if u == "rad" else 0.3 for u in robot.units])
    x[7 : 7 + n] = rng.uniform(-1.0, 1.0, n) * span
    if rates:
        x[robot.nq : robot.nq + 3] = 0.3 * rng.normal(size=3)
        x[robot.nq + 3 : robot.nq + 6] = 0.5 * rng.normal(size=3)
        x[robot.nq + 6 :] = rng.normal(size=n)
    return x


def describe(robot: RobotModel) -> dict:
    source = robot.source
    return {
        "url": robot.url,
        "base": robot.base,
        "n": robot.n,
        "added_actuators": robot.added_actuators,
        **(
            {
                "bus": source.bus.name,
                "arms": [
                    {"url": a.url, "xyz": list(a.xyz), "rpy": list(a.rpy), "prefix": a.prefix} for a in source.arms
                ],
            }
            if robot.composed
            else {}
        ),
        "strict": bool(source.strict) if source is not None else True,
        "lock": dict(source.lock) if source is not None else {},
        "joints": [
            {
                "name": j.name,
                "type": j.type,
                "axis": list(j.axis),
                "parent": j.parent,
                "child": j.child,
                "actuator": j.actuator,
                "units": j.units,
                "damping": j.damping,
                "reflected_inertia": j.reflected_inertia,
                **limits(j),
            }
            for j in robot.joints
        ],
        "bodies": [
            {
                "name": b.name,
                "mass": b.mass,
                "com": list(b.com),
                "inertia": [list(r) for r in b.inertia],
                "principal_moments": sorted(np.linalg.eigvalsh(np.array(b.inertia)).tolist()),
                "welded": b.welded,
            }
            for b in robot.bodies
        ],
        "end_of_arms": list(robot.leaves),
        "state_layout": robot.state_layout(),
        "model_report": robot.report,
    }


def limits(joint) -> dict:
    """A joint's limits from the file (``ffsm.models.limits``), null where there is none
    (JSON has no inf): position and velocity [lower, upper], effort (N·m, N)."""

    def finite(v):
        return float(v) if math.isfinite(v) else None

    return {
        "position_limits": [finite(v) for v in joint.position_limits],
        "velocity_limits": [finite(v) for v in joint.velocity_limits],
        "effort_limit": finite(joint.effort_limit),
    }


def _limits_text(j: dict) -> str:
    """'position [-1, 1] rad, velocity [-3, 3] rad/s, effort 12 N·m', 'none' for an absent one."""

    def pair(p, units):
        if p[0] is None and p[1] is None:
            return "none"
        return (
            "["
            + ", ".join("-inf" if v is None and k == 0 else "inf" if v is None else f"{v:.6g}" for k, v in enumerate(p))
            + f"] {units}"
        )

    effort = "none" if j["effort_limit"] is None else f"{j['effort_limit']:.6g} {'N·m' if j['units'] == 'rad' else 'N'}"
    return (
        f"position {pair(j['position_limits'], j['units'])}, velocity "
        f"{pair(j['velocity_limits'], j['units'] + '/s')}, effort {effort}"
    )


def check_spd(plant, robot, rng, samples: int) -> dict:
    ctx = plant.CreateDefaultContext()
    worst, asym = math.inf, 0.0
    for _ in range(samples):
        plant.SetPositionsAndVelocities(ctx, random_state(robot, rng, rates=False))
        H, _ = reduced_dynamics(plant, ctx)
        asym = max(asym, float(np.abs(H - H.T).max() / max(np.abs(H).max(), 1e-300)))
        ev = np.linalg.eigvalsh(0.5 * (H + H.T))
        worst = min(worst, float(ev.min() / ev.max()) if ev.max() > 0 else -math.inf)
    ok = asym < 1e-12 and worst > SPD_RTOL
    return {
        "status": "pass" if ok else "fail",
        "samples": samples,
        "min_eigenvalue_ratio": worst,
        "max_asymmetry": asym,
        "tolerance": SPD_RTOL,
        **(
            {}
            if ok
            else {
                "why": "H* is singular or indefinite at a configuration (a body with no inertia "
                "about its own joint axis?)"
            }
        ),
    }


def _pin_file(path, free_flyer: bool):
    import pinocchio as pin

    suffix = path.suffix.lower()
    if suffix == ".urdf":
        return (
            pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
            if free_flyer
            else pin.buildModelFromUrdf(str(path))
        )
    if suffix in (".xml", ".mjcf"):
        return pin.buildModelFromMJCF(str(path))
    return None


def _pin_prefixed(model, prefix: str):
    """A Pinocchio model with ``prefix`` before its joint and frame names (two copies coexist)."""
    for i in range(1, model.njoints):
        model.names[i] = prefix + model.names[i]
    for k in range(len(model.frames)):
        f = model.frames[k]
        f.name = prefix + f.name
        model.frames[k] = f
    return model


def _pin_composed(robot: RobotModel, plant):
    """The composed spacecraft built in Pinocchio from the same files: the bus on a free
    flyer, each arm read by Pinocchio's own parser and appended at its mount."""
    import pinocchio as pin
    from pydrake.math import RigidTransform, RollPitchYaw

    source = robot.source
    bus = source.bus
    model = pin.Model()
    root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "bus_root")
    M = bus.spatial_inertia()
    model.appendBodyToJoint(
        root, pin.Inertia(M.get_mass(), np.zeros(3), M.CalcRotationalInertia().CopyToFullMatrix3()), pin.SE3.Identity()
    )
    frame = model.addBodyFrame(bus.name, root, pin.SE3.Identity(), 0)
    for k, arm in enumerate(source.arms):
        path = model_file(arm.url, source.packages)
        arm_model = _pin_file(path, False) if path is not None and path.is_file() else None
        if arm_model is None:
            return None, f"Pinocchio reads URDF and MJCF arms, not {arm.url}"
        mount = next(
            plant.get_joint(i)
            for i in plant.GetJointIndices()
            if plant.get_joint(i).name() == mount_name(k) and plant.get_joint(i).num_velocities() == 0
        )
        arm_root = mount.child_body().name()
        data = arm_model.createData()
        pin.framesForwardKinematics(arm_model, data, pin.neutral(arm_model))
        if not arm_model.existFrame(arm_root):
            return None, f"Pinocchio has no frame {arm_root!r} in {arm.url}"
        oMr = data.oMf[arm_model.getFrameId(arm_root)]
        X = RigidTransform(RollPitchYaw(*arm.rpy), np.asarray(arm.xyz, float))
        aMb = pin.SE3(X.rotation().matrix(), X.translation()) * oMr.inverse()
        arm_model = _pin_prefixed(arm_model, arm.prefix)
        model = pin.appendModel(model, arm_model, frame, aMb)
        for j in range(1, arm_model.njoints):  # appendModel leaves the armature out
            a, b = arm_model.joints[j], model.joints[model.getJointId(arm_model.names[j])]
            model.armature[b.idx_v : b.idx_v + b.nv] = arm_model.armature[a.idx_v : a.idx_v + a.nv]
    return model, None


def _pinocchio_model(robot: RobotModel, plant=None):
    path = model_file(robot.url, robot.packages) if not robot.composed else None
    if not robot.composed and (path is None or not path.is_file()):
        return None, "the model is no file Pinocchio can read"
    if path is not None and path.suffix.lower() == ".sdf":
        return None, "Pinocchio from pip reads URDF and MJCF, not SDFormat"
    try:
        import pinocchio as pin
    except ImportError:
        return None, f"Pinocchio is not installed: {INSTALL_PIN}"
    if robot.composed:
        model, why = _pin_composed(robot, plant)
        if model is None:
            return None, why
    else:
        model = _pin_file(path, True)
        if model is None:
            return None, f"Pinocchio reads .urdf and MJCF .xml files, not {path.suffix.lower()}"
    lock = dict(robot.source.lock) if robot.source is not None else {}
    if lock:
        missing = [name for name in lock if not model.existJointName(name)]
        if missing:
            return None, f"Pinocchio has no joint {missing[0]!r}"
        q_ref = pin.neutral(model)
        for name, value in lock.items():
            j = model.joints[model.getJointId(name)]
            q_ref[j.idx_q : j.idx_q + j.nq] = value if j.nq == 1 else (math.cos(value), math.sin(value))
        model = pin.buildReducedModel(model, [model.getJointId(name) for name in lock], q_ref)
    model.gravity.linear = np.zeros(3)
    return model, None


def check_pinocchio(plant, robot, rng, samples: int, accelerations: bool = True) -> dict:
    """H* (and, unless ``accelerations`` is False, e.g. for a singular H*, the joint
    accelerations) against Pinocchio's, Pinocchio reading the files itself: the armature
    (rotor inertia) and the joint damping it reads are in its mass matrix and forces."""
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RotationMatrix

    model, why = _pinocchio_model(robot, plant)
    if model is None:
        return {"status": "skipped", "why": why}
    import pinocchio as pin

    data = model.createData()
    order = []  # Pinocchio's velocity index of each of Drake's joints, by name
    for name in robot.joint_names:
        if not model.existJointName(name):
            return {"status": "fail", "why": f"Pinocchio has no joint {name!r}"}
        order.append(model.joints[model.getJointId(name)].idx_v)
    continuous = sum(model.joints[model.getJointId(name)].nq == 2 for name in robot.joint_names)  # (cos, sin)
    if model.nq != robot.nq + continuous or model.nv != robot.nv:
        return {
            "status": "fail",
            "why": f"Pinocchio reads nq = {model.nq}, nv = {model.nv}; Drake {robot.nq}, "
            f"{robot.nv}" + (f" ({continuous} continuous joints: 2 entries each in Pinocchio)" if continuous else ""),
        }
    order = np.array(order)
    qslots = [
        (model.joints[model.getJointId(name)].idx_q, model.joints[model.getJointId(name)].nq)
        for name in robot.joint_names
    ]  # a continuous joint is (cos, sin) in Pinocchio
    armature = np.asarray(model.armature)[order]
    damping = np.asarray(model.damping)
    ctx = plant.CreateDefaultContext()
    worst_H, worst_a = 0.0, 0.0
    for _ in range(samples):
        x = random_state(robot, rng)
        plant.SetPositionsAndVelocities(ctx, x)
        H, c = reduced_dynamics(plant, ctx)
        tau = rng.normal(scale=1.0, size=robot.n) * np.abs(np.diag(H))
        R = RotationMatrix(Quaternion(x[:4])).matrix()
        nq = robot.nq
        qp = np.zeros(model.nq)
        qp[:3], qp[3:6], qp[6] = x[4:7], x[1:4], x[0]
        for (iq, k), value in zip(qslots, x[7:nq]):
            qp[iq : iq + k] = value if k == 1 else (math.cos(value), math.sin(value))
        vp = np.zeros(model.nv)
        vp[:3], vp[3:6] = R.T @ x[nq + 3 : nq + 6], R.T @ x[nq : nq + 3]  # base velocity in its own frame
        vp[order] = x[nq + 6 :]
        M = pin.crba(model, data, qp)
        M = np.triu(M) + np.triu(M, 1).T
        Mb, Mbm = M[:6, :6], M[:6][:, order]
        Hp = M[np.ix_(order, order)] - Mbm.T @ np.linalg.solve(Mb, Mbm)
        u = np.zeros(model.nv)
        u[order] = tau
        a = pin.aba(model, data, qp, vp, u - damping * vp)[order]  # viscous damping: a force -D v
        worst_H = max(worst_H, float(np.abs(H - Hp).max() / np.abs(Hp).max()))
        if accelerations:
            qdd = np.linalg.solve(H, tau - c)
            worst_a = max(worst_a, float(np.abs(qdd - a).max() / max(np.abs(a).max(), 1e-12)))
    ok = worst_H < PIN_RTOL and (worst_a < PIN_RTOL if accelerations else True)
    return {
        "status": "pass" if ok else "fail",
        "samples": samples,
        "max_rel_diff_H_star": worst_H,
        "max_rel_diff_joint_accelerations": worst_a if accelerations else None,
        "tolerance": PIN_RTOL,
        "armature": armature.tolist(),
        "damping": damping[order].tolist(),
    }


def _momenta(plant, ctx, bodies):
    p_c = plant.CalcCenterOfMassPositionInWorld(ctx)
    h = plant.CalcSpatialMomentumInWorldAboutPoint(ctx, p_c)
    lin_scale, ang_scale = 0.0, 0.0
    for body in bodies:
        V = plant.EvalBodySpatialVelocityInWorld(ctx, body)
        X = plant.EvalBodyPoseInWorld(ctx, body)
        M = body.CalcSpatialInertiaInBodyFrame(ctx)
        m = M.get_mass()
        com = X.multiply(M.get_com())
        v_com = V.translational() + np.cross(V.rotational(), com - X.translation())
        I_W = (
            X.rotation().matrix()
            @ M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
            @ X.rotation().matrix().T
        )
        lin_scale += m * np.linalg.norm(v_com)
        ang_scale += np.linalg.norm(np.cross(com - p_c, m * v_com)) + np.linalg.norm(I_W @ V.rotational())
    return h.rotational(), h.translational(), ang_scale, lin_scale


def check_momentum(plant, robot, rng) -> dict:
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig

    sim = Simulator(plant)
    ApplySimulatorConfig(
        SimulatorConfig(integration_scheme="runge_kutta3", accuracy=MOMENTUM_ACCURACY, max_step_size=0.01), sim
    )
    ctx = sim.get_mutable_context()
    x0 = random_state(robot, rng, rates=False)
    x0[4:7] = 0.0
    plant.SetPositionsAndVelocities(ctx, x0)
    H, _ = reduced_dynamics(plant, ctx)
    tau = rng.uniform(-1.0, 1.0, robot.n) * np.diag(H)  # about 1 rad/s² (m/s²) per joint
    plant.get_actuation_input_port().FixValue(ctx, robot.actuation_from_joints() @ tau)
    bodies = [robot.body(plant, b.name) for b in robot.bodies]
    L0, P0, _, _ = _momenta(plant, ctx, bodies)
    dL = dP = ang = lin = 0.0
    for t in np.linspace(MOMENTUM_T / 20, MOMENTUM_T, 20):
        sim.AdvanceTo(t)
        L, P, a, s = _momenta(plant, ctx, bodies)
        dL, dP = max(dL, float(np.linalg.norm(L - L0))), max(dP, float(np.linalg.norm(P - P0)))
        ang, lin = max(ang, a), max(lin, s)
    moved = float(np.abs(plant.GetPositions(ctx)[7:] - x0[7 : robot.nq]).max())
    rel_L, rel_P = dL / ang if ang > 0 else math.inf, dP / lin if lin > 0 else math.inf
    ok = rel_L < MOMENTUM_RTOL and rel_P < MOMENTUM_RTOL
    return {
        "status": "pass" if ok else "fail",
        "integrator": "runge_kutta3",
        "accuracy": MOMENTUM_ACCURACY,
        "horizon_s": MOMENTUM_T,
        "joint_motion": moved,
        "angular_drift": dL,
        "linear_drift": dP,
        "angular_drift_rel": rel_L,
        "linear_drift_rel": rel_P,
        "tolerance": MOMENTUM_RTOL,
    }


def check_geometry(robot: RobotModel) -> dict:
    """The model parsed with its geometry (as the replay draws it): every mesh file resolves,
    through the model's folder and its packages (``model.packages``, ``--package``)."""
    from pydrake.geometry import SceneGraph
    from pydrake.multibody.plant import MultibodyPlant

    plant, scene_graph = MultibodyPlant(0.0), SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    try:
        add_drawn_robot(plant, robot.source or model_source(robot.url, robot.packages))
    except ParameterError as err:
        why = str(err).split(": cannot load the model: ", 1)[-1].rsplit(" (got ", 1)[0]
        if "unknown package" in why:
            why += " (map it: --package NAME=FOLDER, or model.packages: {NAME: FOLDER} in a scenario)"
        return {"status": "fail", "why": why}
    inspector = scene_graph.model_inspector()
    shapes = [inspector.GetShape(g) for g in inspector.GetAllGeometryIds()]
    return {
        "status": "pass",
        "geometries": len(shapes),
        "meshes": sum(type(s).__name__ in ("Mesh", "Convex") for s in shapes),
    }


def check_model(url: str = "", packages=(), *, samples: int = 5, seed: int = 0, source=None) -> dict:
    """The report of the module docstring (what ``ffsm check-model`` prints).

    Parameters
    ----------
    url : str
        The model file.
    packages : mapping, optional
        Package name → folder.
    source : ModelSource, optional
        What to build instead of ``url`` (a composed spacecraft, locked joints, strict parsing:
        ``ffsm.models.robot.model_source``).
    samples : int
        Random configurations and states per check (1 … ``MAX_SAMPLES``).
    seed : int
        The random generator's seed (0 … ``MAX_SEED``).

    Returns
    -------
    dict
        ``model`` (the base, joints, bodies, rules), ``checks`` (each with its ``status``:
        pass, fail or skipped, and its numbers) and ``status`` (pass or fail).

    Raises
    ------
    ParameterError
        ``model.url``: a model that breaks the rules of ``ffsm.models.robot``; ``samples``,
        ``seed``: out of their range.
    """
    check_sampling(samples, seed)
    plant, robot = build_plant(url, packages, source=source)
    rng = np.random.default_rng(seed)
    checks = {}
    for name, fn in (
        ("geometry", lambda: check_geometry(robot)),
        ("H_star_spd", lambda: check_spd(plant, robot, rng, samples)),
        ("pinocchio", lambda: check_pinocchio(plant, robot, rng, samples, checks["H_star_spd"]["status"] == "pass")),
        ("momentum", lambda: check_momentum(plant, robot, rng)),
    ):
        if name == "momentum" and checks["H_star_spd"]["status"] == "fail":
            checks[name] = {"status": "skipped", "why": "H* is singular: no forward dynamics to integrate"}
            continue
        try:
            checks[name] = fn()
        except RuntimeError as err:  # e.g. Drake's articulated-body algorithm refusing a singular model
            checks[name] = {"status": "fail", "why": " ".join(str(err).split())}
    status = "fail" if any(c["status"] == "fail" for c in checks.values()) else "pass"
    return {"status": status, "model": describe(robot), "checks": checks}


def format_model_report(model_report: dict, *, strict: bool = False) -> list[str]:
    """The pre-pass's report (``ffsm.models.parse``) as lines: one heading per kind."""
    if strict:
        return ["  parsed strictly (model.strict): the file as written, nothing dropped"]
    L = []
    for title, part in (("dropped (no effect on this plant's dynamics)", "dropped"), ("modelled", "modelled")):
        items = model_report.get(part) or {}
        if items:
            L.append(f"  {title}:")
            L.extend(f"    {heading}: {'; '.join(entries)}" for heading, entries in items.items())
    return L


def format_report(report: dict) -> str:
    """The report as the lines ``ffsm check-model`` prints."""
    m = report["model"]
    what = (
        f"model {m['url']}"
        if "arms" not in m
        else f"spacecraft: bus {m['bus']}, arms " + ", ".join(f"{a['url']} (prefix {a['prefix']!r})" for a in m["arms"])
    )
    L = [
        f"{what}: base {m['base']}, n = {m['n']} joints"
        + (" (no actuators declared: one added per joint, in joint order)" if m["added_actuators"] else "")
    ]
    for j in m["joints"]:
        extra = "".join(f", {k} {j[k]:g}" for k in ("damping", "reflected_inertia") if j.get(k))
        L.append(
            f"  joint {j['name']}: {j['type']} about {j['axis']} ({j['units']}), {j['parent']} -> {j['child']}, "
            f"actuator {j['actuator']}{extra}; limits: {_limits_text(j)}"
        )
    for b in m["bodies"]:
        pm = ", ".join(f"{v:.4g}" for v in b["principal_moments"])
        L.append(
            f"  body {b['name']}: {b['mass']:.6g} kg, centre of mass {[round(v, 6) for v in b['com']]} m, "
            f"principal moments {pm} kg m^2" + (" (welded)" if b["welded"] else "")
        )
    L.append("  masses > 0 (welded bodies may be massless) and inertias valid (triangle inequality): pass")
    L.append(f"  state: {m['state_layout']}")
    L.extend(format_model_report(m.get("model_report") or {}, strict=m.get("strict", False)))
    c = report["checks"]
    g = c.get("geometry")
    if g is not None:
        L.append(
            f"geometry (every mesh resolves, as the replay draws it): {g['status']} "
            + (f"({g['why']})" if "why" in g else f"({g['geometries']} geometries, {g['meshes']} meshes)")
        )
    s = c["H_star_spd"]
    if "samples" not in s:
        s = {**s, "samples": 0, "min_eigenvalue_ratio": float("nan"), "tolerance": SPD_RTOL}
    L.append(
        f"H* symmetric positive definite at {s['samples']} random configurations: {s['status']} "
        f"(smallest eigenvalue / largest {s['min_eigenvalue_ratio']:.3g}, tolerance {s['tolerance']:g})"
        + (f"; {s['why']}" if "why" in s else "")
    )
    p = c["pinocchio"]
    if p["status"] == "skipped":
        L.append(f"H*, c* against Pinocchio: skipped ({p['why']})")
    elif "why" in p:
        L.append(f"H*, c* against Pinocchio: {p['status']} ({p['why']})")
    else:
        acc = p["max_rel_diff_joint_accelerations"]
        acc = "not compared (H* singular)" if acc is None else f"{acc:.2g}"
        physics = [
            f"{k} {v}" for k, v in (("armature", p.get("armature")), ("damping", p.get("damping"))) if v and any(v)
        ]
        L.append(
            f"H*, c* against Pinocchio at {p['samples']} random states: {p['status']} (largest relative "
            f"difference: H* {p['max_rel_diff_H_star']:.2g}, joint accelerations {acc}; tolerance "
            f"{p['tolerance']:g})" + (f"; with Pinocchio's {', '.join(physics)}" if physics else "")
        )
    q = c["momentum"]
    if "why" in q:
        L.append(f"momentum under random joint torques: {q['status']} ({q['why']})")
        L.append(f"check-model: {report['status']}")
        return "\n".join(L)
    L.append(
        f"momentum over {q['horizon_s']:g} s under random joint torques ({q['integrator']}, accuracy "
        f"{q['accuracy']:g}; joints moved up to {q['joint_motion']:.3g}): {q['status']} (relative drift: "
        f"linear {q['linear_drift_rel']:.2g}, angular {q['angular_drift_rel']:.2g}; tolerance {q['tolerance']:g})"
    )
    L.append(f"check-model: {report['status']}")
    return "\n".join(L)
