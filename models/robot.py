"""Any free-floating manipulator from its model file: parse it, check it, describe it.

A model is a URDF, SDFormat or MJCF file, named by ``model.url``: a ``package://`` or
``file://`` URI, or a file path; or a bus with fixed-base arm files mounted on it
(``model.bus``, ``model.arms``: ``ffsm.models.compose``); in either, ``model.lock`` welds
joints at a position. A :class:`ModelSource` says which. Each file goes through the pre-pass
of ``ffsm.models.parse`` (unless ``model.strict``), then Drake's ``Parser`` reads it strictly
(a warning is an error: Drake's lenient parser would replace, e.g., an inertia that violates
the triangle inequality with a warning), with the package ``ffsm_models`` (this folder), the
packages of ``model.packages`` (name → folder) and a ``package.xml`` beside the model file.
Every model instance a file adds (an SDFormat ``<include>``) is part of the robot; the
robot's names carry an arm's ``prefix`` and SDFormat's scope (``left::shoulder``).

The rules, checked on the finalized plant whatever the format (each failure is a one-line
:class:`~ffsm.systems.params.ParameterError` naming ``model.url``):

* exactly one floating base body, with a quaternion floating joint (a URDF root link with no
  joint to the world becomes one; an SDFormat link likewise; MJCF needs a ``<freejoint>``),
  whose positions and velocities come first in the state;
* n ≥ 1 movable joints, each revolute or prismatic (one degree of freedom), in a chain or a
  tree (several arms on one base); welded (fixed) links are allowed; nothing is joined to
  the world;
* every movable joint driven by exactly one actuator, and each actuator by one joint. A model
  that declares no actuators (many URDFs have no ``<transmission>``) gets one per movable
  joint, in joint order (``RobotModel.added_actuators``); one that declares some but not all
  is refused;
* every body on a movable joint, and the base, with a positive mass; every inertia
  physically valid (the triangle inequality). A welded body may be massless (a frame).

Joints are numbered in Drake's velocity order (the tree's); actuators keep their declared
order, and ``RobotModel.actuator_of`` maps one to the other through the actuation matrix.
"""

from __future__ import annotations

import dataclasses as dc
import functools
import hashlib
import math

import numpy as np
from pydrake.multibody.plant import MultibodyPlant

from ffsm.models.compose import BusSpec, add_bus, lock_joints, mount_arm
from ffsm.models.errors import ParameterError
from ffsm.models.limits import joint_limits, urdf_effort_limits
from ffsm.models.model_files import FIELD, add_model, model_file, raise_problems
from ffsm.models.parse import ModelReport

JOINT_TYPES = {"revolute": "rad", "prismatic": "m"}
BASE_Q_NAMES = ("qw", "qx", "qy", "qz", "x", "y", "z")
BASE_V_NAMES = ("wx", "wy", "wz", "vx", "vy", "vz")


@dc.dataclass(frozen=True)
class JointInfo:
    name: str
    type: str  # revolute | prismatic
    axis: tuple  # in the joint's frame
    parent: str  # body names
    child: str
    actuator: str  # the actuator that drives it
    units: str  # rad (revolute) or m (prismatic): its position, error and bound
    instance: str = ""  # its Drake model instance (the robot's name may carry a prefix)
    local: str = ""  # its name in the plant, inside that instance
    damping: float = 0.0  # viscous damping, N m s/rad (N s/m)
    reflected_inertia: float = 0.0  # armature: rotor inertia × gear ratio², kg m² (kg)
    # the file's limits (ffsm.models.limits; ±inf: none): position (rad, m), velocity (rad/s, m/s), effort (N·m, N)
    position_limits: tuple = (-math.inf, math.inf)
    velocity_limits: tuple = (-math.inf, math.inf)
    effort_limit: float = math.inf


@dc.dataclass(frozen=True)
class BodyInfo:
    name: str
    mass: float  # kg
    com: tuple  # m, in the body frame
    inertia: tuple  # central rotational inertia (3x3, kg m^2, body axes)
    welded: bool  # joined to its parent by a weld (it may be massless)
    instance: str = ""  # its Drake model instance
    local: str = ""  # its name in the plant, inside that instance


@dc.dataclass(frozen=True)
class RobotModel:
    """What ffsm needs to know of a model: its base, joints (velocity order), bodies and
    actuators. Built by :func:`load_robot`; immutable, shared by every plant of that model."""

    url: str
    packages: tuple  # ((name, folder), ...)
    base: str
    joints: tuple  # JointInfo, velocity order
    bodies: tuple  # BodyInfo, the base first
    actuator_of: tuple  # actuator_of[k]: the index (declaration order) of joint k's actuator
    added_actuators: bool
    leaves: tuple  # bodies with no child body: the end of each arm
    file_sha256: str | None  # of the model file (None when it cannot be read as one file)
    source: ModelSource = None  # what it is built from (to build it again)
    #: what the pre-pass dropped, modelled and refused (``ffsm.models.parse.ModelReport.as_dict``)
    report: dict = dc.field(default_factory=dict, compare=False, hash=False)

    @property
    def composed(self) -> bool:
        return self.source is not None and bool(self.source.arms)

    def body(self, plant, name: str):
        """The plant's body of the robot's body ``name``."""
        b = next(b for b in self.bodies if b.name == name)
        return (
            plant.GetBodyByName(b.local or b.name, plant.GetModelInstanceByName(b.instance))
            if b.instance
            else plant.GetBodyByName(b.name)
        )

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def joint_names(self) -> list[str]:
        return [j.name for j in self.joints]

    @property
    def units(self) -> list[str]:
        return [j.units for j in self.joints]

    @property
    def nq(self) -> int:
        return 7 + self.n

    @property
    def nv(self) -> int:
        return 6 + self.n

    @property
    def joint_q(self) -> slice:
        """The joint positions inside q (and inside x)."""
        return slice(7, 7 + self.n)

    @property
    def joint_v_in_x(self) -> slice:
        """The joint rates inside the full state x = [q, v]."""
        return slice(self.nq + 6, self.nq + 6 + self.n)

    @property
    def identity_actuation(self) -> bool:
        return tuple(self.actuator_of) == tuple(range(self.n))

    def actuation_from_joints(self) -> np.ndarray:
        """P (n × n): the actuation input u (declaration order) = P τ for joint torques τ (velocity order)."""
        P = np.zeros((self.n, self.n))
        for k, a in enumerate(self.actuator_of):
            P[a, k] = 1.0
        return P

    def state_layout(self) -> list[str]:
        """Names of the entries of x = [q, v] (documents ``log.npz['x']``)."""
        return (
            [*BASE_Q_NAMES]
            + [f"q_{j}" for j in self.joint_names]
            + [*BASE_V_NAMES]
            + [f"qdot_{j}" for j in self.joint_names]
        )


@dc.dataclass(frozen=True)
class ModelSource:
    """What a robot is built from: one file (``url``), or a bus with arms mounted on it
    (``ffsm.models.compose``); joints held still (``lock``: (name, position) pairs); the
    pre-pass skipped when ``strict`` (``ffsm.models.parse``)."""

    url: str = ""
    packages: tuple = ()
    strict: bool = False
    lock: tuple = ()
    bus: BusSpec | None = None
    arms: tuple = ()

    def files(self) -> list:
        return [model_file(u, self.packages) for u in ([a.url for a in self.arms] if self.arms else [self.url])]


def model_source(url: str = "", packages=(), *, strict: bool = False, lock=(), bus=None, arms=()) -> ModelSource:
    """A hashable ModelSource from plain values (``lock`` a mapping, ``arms`` ArmSpecs)."""
    packages = tuple((str(k), str(v)) for k, v in (dict(packages) if packages else {}).items())
    lock = tuple((str(k), v) for k, v in (dict(lock) if lock else {}).items())
    return ModelSource(url or "", packages, bool(strict), lock, bus, tuple(arms))


def _movable(joint) -> bool:
    return joint.num_velocities() > 0 and not joint.is_ephemeral()


def build_plant(
    url: str = "", packages=(), *, gravity=(0.0, 0.0, 0.0), source: ModelSource | None = None, **options
) -> tuple[MultibodyPlant, RobotModel]:
    """A finalised continuous plant of the model (time step 0, effort limits removed) and its
    description; ParameterError (``model.url``, ``model.arms``, ``model.lock``) when the model
    breaks a rule. ``source`` (or ``options``: strict, lock, bus, arms of :func:`model_source`)
    says what to build. A file that fails the strict parse is parsed once more leniently
    (Drake's warnings silenced), so that a broken rule (a ball joint, say) is named as such
    rather than by the warning Drake gives for it; the strict parser's message stands otherwise."""
    source = source or model_source(url, packages, **options)
    try:
        return _build(source, gravity, drake_strict=True)
    except ParameterError as strict_error:
        if "cannot load the model" not in str(strict_error):
            raise
        import logging

        drake_log = logging.getLogger("drake")
        level = drake_log.level
        drake_log.setLevel(logging.CRITICAL)
        try:
            _build(source, gravity, drake_strict=False)
        except ParameterError as rule:
            if "cannot load the model" not in str(rule):
                raise rule from None
        finally:
            drake_log.setLevel(level)
        raise strict_error


def _prefixes(plant, instances, prefix: str) -> dict:
    """The robot's name prefix of each model instance of one file: the file's own model keeps
    ``prefix``; a model it includes adds its scoped name (``left::``, as SDFormat names it)."""
    top = plant.GetModelInstanceName(instances[0])
    out = {}
    for i in instances:
        name = plant.GetModelInstanceName(i)
        out[i] = (
            prefix
            if i == instances[0]
            else prefix + (name[len(top) + 2 :] if name.startswith(top + "::") else name) + "::"
        )
    return out


def _no_couplings(plant, field: str, url: str) -> None:
    """Drake's coupler constraints (a mimic joint, an equality) need a discrete plant: refused."""
    if plant.num_constraints():
        raise ParameterError(
            field,
            f"couples joints ({plant.num_constraints()} constraint(s): a mimic joint or an "
            "equality): ffsm's continuous plant cannot; hold the coupled joints still with "
            "model.lock (and leave model.strict off, so that the pre-pass drops their coupling)",
            url,
        )


def add_robot(
    plant: MultibodyPlant, source: ModelSource, *, drake_strict: bool = True
) -> tuple[list, dict, ModelReport]:
    """The robot of ``source`` parsed (and composed, and its locked joints welded) into
    ``plant``, not finalised: (its model instances, the name prefix of each, the pre-pass's
    report). ``drake_strict``: Drake's parser turns warnings into errors."""
    report = ModelReport()
    locked = {name for name, _ in source.lock}
    prefixes = {}
    lenient = not source.strict
    if source.arms or source.bus is not None:
        if source.url:
            raise ParameterError(
                "model.url",
                "is for a robot that is free-floating already; with model.bus and model.arms leave it out",
                source.url,
            )
        if source.bus is None or not source.arms:
            raise ParameterError(
                "model.bus" if source.bus is None else "model.arms",
                "a composed spacecraft needs a bus (model.bus) and at least one arm (model.arms)",
            )
        seen = {}
        for k, arm in enumerate(source.arms):  # two copies of one file need names of their own
            if (arm.url, arm.prefix) in seen:
                raise ParameterError(
                    f"model.arms[{k}].prefix",
                    f"is model.arms[{seen[arm.url, arm.prefix]}]'s too, on the same file: two copies of one arm "
                    "need prefixes of their own (their joints and bodies are named with them)",
                    arm.prefix,
                )
            seen[arm.url, arm.prefix] = k
        bus_instance, bus_body = add_bus(plant, source.bus)
        prefixes[bus_instance] = ""
        for k, arm in enumerate(source.arms):
            field = f"model.arms[{k}].url"
            if not isinstance(arm.url, str) or not arm.url:
                raise ParameterError(field, "must name an arm's model file", arm.url)
            instances = add_model(
                plant,
                arm.url,
                source.packages,
                strict=drake_strict,
                field=field,
                scope=f"arm{k}",
                locked=locked,
                prefix=arm.prefix,
                report=report if lenient else None,
            )
            prefixes.update(_prefixes(plant, instances, arm.prefix))
            _no_couplings(plant, field, arm.url)
            mount_arm(plant, instances, bus_body, arm, f"model.arms[{k}]", report, k)
    else:
        instances = add_model(
            plant, source.url, source.packages, strict=drake_strict, locked=locked, report=report if lenient else None
        )
        prefixes.update(_prefixes(plant, instances, ""))
        _no_couplings(plant, FIELD, source.url)
    if source.lock:
        joints = {
            prefixes[plant.get_joint(i).model_instance()] + plant.get_joint(i).name(): plant.get_joint(i)
            for i in plant.GetJointIndices()
            if plant.get_joint(i).model_instance() in prefixes
            and _movable(plant.get_joint(i))
            and plant.get_joint(i).num_velocities() < 6
        }
        lock_joints(plant, joints, dict(source.lock), report)
    return list(prefixes), prefixes, report


def add_drawn_robot(plant: MultibodyPlant, source: ModelSource) -> tuple[list, dict, ModelReport]:
    """``add_robot`` for drawing (the replay, check-model's geometry check): always through the
    pre-pass, which drops collision geometry (SceneGraph's convex hulls take no STL mesh), even
    for a strict model; the drawing needs visual geometry only."""
    return add_robot(plant, dc.replace(source, strict=False))


def _build(source: ModelSource, gravity, *, drake_strict: bool):
    plant = MultibodyPlant(time_step=0.0)
    field = "model.arms" if source.arms else FIELD
    url = source.url
    instances, prefixes, report = add_robot(plant, source, drake_strict=drake_strict)
    joints = [plant.get_joint(i) for i in plant.GetJointIndices()]

    def name(element) -> str:
        return prefixes.get(element.model_instance(), "") + element.name()

    problems = []
    for j in joints:
        if j.parent_body().index() == plant.world_body().index() and j.num_velocities() < 6:
            problems.append(
                f"joint {name(j)!r} ({j.type_name()}) joins {name(j.child_body())!r} to the world: a "
                "free-floating model has no joint to the world (its base is the one body without a "
                "parent; mount a fixed-base arm on a bus with model.bus and model.arms)"
            )
    movable = [j for j in joints if 0 < j.num_velocities() < 6]
    for j in movable:
        if j.type_name() not in JOINT_TYPES:
            problems.append(
                f"joint {name(j)!r} is a {j.type_name()} joint: only revolute and prismatic joints (one "
                "degree of freedom) and welds are allowed"
            )
    raise_problems(field, problems, url)
    declared = plant.num_actuators()
    if declared == 0:
        # the files' <limit effort>, which Drake keeps on declared actuators only (by the robot's names)
        arms = [(a.prefix, a.url) for a in source.arms] if source.arms else [("", url)]
        efforts = {
            prefix + joint: e
            for prefix, u in arms
            for joint, e in urdf_effort_limits(model_file(u, source.packages)).items()
        }
        for j in movable:
            plant.AddJointActuator(f"{j.name()}_actuator", j, efforts.get(name(j), math.inf))
    plant.mutable_gravity_field().set_gravity_vector(np.asarray(gravity, float))
    plant.Finalize()
    efforts = [plant.get_joint_actuator(a).effort_limit() for a in plant.GetJointActuatorIndices()]
    plant.RemoveAllJointActuatorEffortLimits()  # read first: RobotModel keeps them (actuators.u_max: model)
    added = declared == 0 or "actuators added by ffsm" in report.modelled
    return plant, describe(
        plant,
        instances,
        url,
        source.packages,
        added_actuators=added,
        prefixes=prefixes,
        source=source,
        report=report,
        field=field,
        efforts=efforts,
    )


def describe(
    plant,
    instances,
    url,
    packages,
    added_actuators: bool,
    prefixes=None,
    source=None,
    report: ModelReport | None = None,
    field: str = FIELD,
    efforts=None,
) -> RobotModel:
    """Checks the finalised plant against the rules (module docstring); its RobotModel. Every
    model instance of ``instances`` is part of the robot, its names prefixed by ``prefixes``;
    a broken rule is a ParameterError naming ``field``; ``efforts``: each actuator's effort
    limit (declaration order), read before the plant's were removed."""
    prefixes = prefixes or {i: "" for i in instances}

    def name(element) -> str:
        return prefixes.get(element.model_instance(), "") + element.name()

    floating = sorted(plant.GetFloatingBaseBodies())
    if not floating:
        raise ParameterError(
            field,
            "has no floating base body: its root is welded or joined to the world (ffsm "
            "simulates a free-floating system; in MJCF give the base a <freejoint>; or mount a "
            "fixed-base arm on a bus with model.bus and model.arms)",
            url,
        )
    if len(floating) > 1:
        names = ", ".join(name(plant.get_body(b)) for b in floating)
        raise ParameterError(
            field, f"has {len(floating)} floating bodies ({names}): one base, every other body joined to it", url
        )
    base = plant.get_body(floating[0])
    base_joint = next(
        plant.get_joint(i) for i in plant.GetJointIndices() if plant.get_joint(i).child_body().index() == base.index()
    )
    if (
        base_joint.type_name() != "quaternion_floating"
        or base_joint.position_start() != 0
        or base_joint.velocity_start() != 0
    ):
        raise ParameterError(
            field,
            f"the base {name(base)!r} must be a quaternion floating body whose state "
            f"comes first (got a {base_joint.type_name()} joint)",
            url,
        )
    joints = sorted(
        (plant.get_joint(i) for i in plant.GetJointIndices() if _movable(plant.get_joint(i))),
        key=lambda j: j.velocity_start(),
    )
    if not joints:
        raise ParameterError(field, "has no movable joint (n >= 1 revolute or prismatic joints needed)", url)
    n = len(joints)
    if (
        plant.num_positions() != 7 + n
        or plant.num_velocities() != 6 + n
        or [j.velocity_start() for j in joints] != list(range(6, 6 + n))
    ):
        raise ParameterError(field, "its state is not [base (7 + 6), one entry per joint]", url)
    B = plant.MakeActuationMatrix()[6:, :]
    actuators = [plant.get_joint_actuator(a) for a in plant.GetJointActuatorIndices()]
    actuator_of, problems = [], []
    for k, j in enumerate(joints):
        cols = np.flatnonzero(B[k] != 0.0)
        if len(cols) == 0:
            problems.append(
                f"joint {name(j)!r} has no actuator (declare one for every movable joint, or none and "
                "ffsm adds them; or hold it still with model.lock)"
            )
        elif len(cols) > 1 or B[k, cols[0]] != 1.0:
            problems.append(f"joint {name(j)!r} must be driven by exactly one actuator")
        else:
            actuator_of.append(int(cols[0]))
    raise_problems(field, problems, url)
    if len(actuators) != n or len(set(actuator_of)) != n:
        raise ParameterError(
            field, f"has {len(actuators)} actuators for {n} joints: one actuator per movable joint", url
        )
    bodies, children = [], {}
    mobilizer = {plant.get_joint(i).child_body().index(): plant.get_joint(i) for i in plant.GetJointIndices()}
    for inst in instances:
        for bi in plant.GetBodyIndices(inst):
            body = plant.get_body(bi)
            joint = mobilizer.get(bi)
            welded = joint is not None and joint.num_velocities() == 0
            M = body.default_spatial_inertia()
            mass = float(M.get_mass())
            com = M.get_com()
            central = M.Shift(com).CalcRotationalInertia()
            if not math.isfinite(mass) or mass < 0 or (mass <= 0 and not welded):
                problems.append(
                    f"body {name(body)!r} has no positive mass ({mass:g} kg; only a welded body may be massless)"
                )
            elif mass > 0 and not central.CouldBePhysicallyValid():
                moments = np.linalg.eigvalsh(central.CopyToFullMatrix3())
                problems.append(
                    f"body {name(body)!r} has an inertia that violates the triangle inequality "
                    f"(principal moments {', '.join(f'{m:.4g}' for m in moments)} kg m^2)"
                )
            bodies.append(
                BodyInfo(
                    name(body),
                    mass,
                    tuple(map(float, com)),
                    tuple(map(tuple, central.CopyToFullMatrix3().tolist())),
                    welded,
                    plant.GetModelInstanceName(body.model_instance()),
                    body.name(),
                )
            )
            if joint is not None and joint.parent_body().index() != plant.world_body().index():
                children.setdefault(name(joint.parent_body()), []).append(name(body))
    raise_problems(field, problems, url)
    for what, names in (("body", [b.name for b in bodies]), ("joint", [name(j) for j in joints])):
        twice = sorted({x for x in names if names.count(x) > 1})
        if twice:
            raise ParameterError(
                field,
                f"two of its {what} names are {twice[0]!r}: give each arm its own prefix (model.arms[i].prefix)",
                url,
            )
    bodies.sort(key=lambda b: b.name != name(base))
    info = [
        JointInfo(
            name(j),
            j.type_name(),
            tuple(map(float, j.revolute_axis() if j.type_name() == "revolute" else j.translation_axis())),
            name(j.parent_body()),
            name(j.child_body()),
            name(actuators[a]),
            JOINT_TYPES[j.type_name()],
            plant.GetModelInstanceName(j.model_instance()),
            j.name(),
            float(j.default_damping_vector()[0]),
            float(actuators[a].default_reflected_inertia()),
            *joint_limits(j, efforts[a] if efforts is not None else math.inf),
        )
        for j, a in zip(joints, actuator_of)
    ]
    leaves = tuple(b.name for b in bodies if b.name not in children and b.name != name(base))
    files = source.files() if source is not None else [model_file(url, packages)]
    if all(p is not None and p.is_file() for p in files):
        digests = [hashlib.sha256(p.read_bytes()).hexdigest() for p in files]
        digest = digests[0] if len(digests) == 1 else hashlib.sha256("".join(digests).encode()).hexdigest()
    else:
        digest = None
    return RobotModel(
        url,
        packages,
        name(base),
        tuple(info),
        tuple(bodies),
        tuple(actuator_of),
        added_actuators,
        leaves,
        digest,
        source,
        (report or ModelReport()).as_dict(),
    )


@functools.lru_cache(maxsize=32)
def _cached(source: ModelSource, stamp) -> RobotModel:
    return build_plant(source=source)[1]


def load_robot(url: str = "", packages=(), *, source: ModelSource | None = None, **options) -> RobotModel:
    """The checked description of a model (cached per source and its files' modification times).

    Parameters
    ----------
    url : str
        The model file (a path or a ``package://`` / ``file://`` URI); empty for a composed
        spacecraft (``options`` bus and arms).
    packages : mapping, optional
        Package name → folder.
    source : ModelSource, optional
        What to build, instead of ``url``, ``packages`` and ``options``.
    **options
        ``strict``, ``lock``, ``bus``, ``arms`` of :func:`model_source`.

    Returns
    -------
    RobotModel
        n, the joints (names, types, axes, units, damping, armature), the bodies, the state
        layout, the actuators, the pre-pass's report.

    Raises
    ------
    ParameterError
        ``model.url`` (``model.arms``, ``model.lock``): a model that does not parse or breaks
        a rule, in one line.
    """
    source = source or model_source(url, packages, **options)
    stamp = tuple(p.stat().st_mtime_ns if p is not None and p.is_file() else None for p in source.files())
    return _cached(source, stamp)
