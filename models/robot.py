"""Any free-floating manipulator from its model file: parse it, check it, describe it.

A model is a URDF, SDFormat or MJCF file, named by ``model.url``: a ``package://`` or
``file://`` URI, or a file path. Drake's ``Parser`` reads it strictly (a warning is an
error: Drake's lenient parser would replace, e.g., an inertia that violates the triangle
inequality with a warning), with the package ``ffsm_models`` (this folder), the packages of
``model.packages`` (name → folder) and a ``package.xml`` beside the model file.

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
from pathlib import Path

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from ffsm.models.errors import ParameterError
from ffsm.models.limits import joint_limits, urdf_effort_limits

PACKAGE_NAME = "ffsm_models"
MODEL_DIR = Path(__file__).resolve().parent
FIELD = "model.url"
JOINT_TYPES = {"revolute": "rad", "prismatic": "m"}
BASE_Q_NAMES = ("qw", "qx", "qy", "qz", "x", "y", "z")
BASE_V_NAMES = ("wx", "wy", "wz", "vx", "vy", "vz")


@dc.dataclass(frozen=True)
class JointInfo:
    name: str
    type: str                 # revolute | prismatic
    axis: tuple               # in the joint's frame
    parent: str               # body names
    child: str
    actuator: str             # the actuator that drives it
    units: str                # rad (revolute) or m (prismatic): its position, error and bound
    # the file's limits (ffsm.models.limits; ±inf: none): position (rad, m), velocity (rad/s, m/s), effort (N·m, N)
    position_limits: tuple = (-math.inf, math.inf)
    velocity_limits: tuple = (-math.inf, math.inf)
    effort_limit: float = math.inf


@dc.dataclass(frozen=True)
class BodyInfo:
    name: str
    mass: float               # kg
    com: tuple                # m, in the body frame
    inertia: tuple            # central rotational inertia (3x3, kg m^2, body axes)
    welded: bool              # joined to its parent by a weld (it may be massless)


@dc.dataclass(frozen=True)
class RobotModel:
    """What ffsm needs to know of a model: its base, joints (velocity order), bodies and
    actuators. Built by :func:`load_robot`; immutable, shared by every plant of that model."""
    url: str
    packages: tuple           # ((name, folder), ...)
    base: str
    joints: tuple             # JointInfo, velocity order
    bodies: tuple             # BodyInfo, the base first
    actuator_of: tuple        # actuator_of[k]: the index (declaration order) of joint k's actuator
    added_actuators: bool
    leaves: tuple             # bodies with no child body: the end of each arm
    file_sha256: str | None   # of the model file (None when it cannot be read as one file)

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
        return ([*BASE_Q_NAMES] + [f"q_{j}" for j in self.joint_names] + [*BASE_V_NAMES]
                + [f"qdot_{j}" for j in self.joint_names])


# ---------------------------------------------------------------------------- parsing

def is_url(url: str) -> bool:
    return url.startswith(("package://", "file://"))


def _package_map(parser: Parser, url: str, packages) -> None:
    pm = parser.package_map()
    pm.Add(PACKAGE_NAME, str(MODEL_DIR))
    for name, folder in packages:
        if not Path(folder).is_dir():
            raise ParameterError("model.packages", f"package {name!r}: no such folder", str(folder))
        try:
            pm.Add(name, str(Path(folder).resolve()))
        except RuntimeError as err:
            raise ParameterError("model.packages", _one_line(err), name) from None
    path = model_file(url, packages)
    beside = path.parent / "package.xml" if path is not None else None
    if beside is not None and beside.is_file() and beside.parent.resolve() != MODEL_DIR:
        try:
            pm.AddPackageXml(str(beside))
        except RuntimeError:
            pass   # a package of that name is already mapped (model.packages names it)


def model_file(url: str, packages=()) -> Path | None:
    """The model's file on disk (a package:// URI resolved through ffsm_models and
    ``packages``), or None when it cannot be found."""
    if url.startswith("file://"):
        return Path(url[len("file://"):])
    if url.startswith("package://"):
        name, _, rel = url[len("package://"):].partition("/")
        roots = dict(packages)
        root = MODEL_DIR if name == PACKAGE_NAME else Path(roots[name]) if name in roots else None
        return None if root is None else root / rel
    return Path(url)


def _one_line(err) -> str:
    """Drake's (multi-line) parser message as one line."""
    lines = [ln.strip() for ln in str(err).strip().splitlines() if ln.strip()]
    text = lines[0] if lines else type(err).__name__
    if any("triangle inequality" in ln for ln in lines):
        where = text.split(": error:")[0] if ": error:" in text else "the file"
        moments = next((lines[i + 1] for i, ln in enumerate(lines[:-1]) if "principal moments" in ln), "")
        text = (f"{where}: an inertia violates the triangle inequality (principal moments {' '.join(moments.split())} "
                "kg m^2)")
    return " ".join(text.split())[:300]


def add_model(plant: MultibodyPlant, url: str, packages=(), *, strict: bool = True) -> list:
    """Parses the model into ``plant`` (not finalised), strictly unless told; returns its model
    instances."""
    parser = Parser(plant)
    if strict:
        parser.SetStrictParsing()
    _package_map(parser, url, packages)
    try:
        if is_url(url):
            instances = parser.AddModelsFromUrl(url)
        else:
            path = Path(url)
            if not path.is_file():
                raise ParameterError(FIELD, "no such model file (a URDF, SDFormat or MJCF path, or a package:// "
                                     "or file:// URI)", url)
            instances = parser.AddModels(str(path))
    except ParameterError:
        raise
    except Exception as err:   # parse errors, unknown packages, strict warnings
        raise ParameterError(FIELD, f"cannot load the model: {_one_line(err)}", url) from None
    if not instances:
        raise ParameterError(FIELD, "the file holds no model", url)
    return list(instances)


def _movable(joint) -> bool:
    return joint.num_velocities() > 0 and not joint.is_ephemeral()


def build_plant(url: str, packages=(), *, gravity=(0.0, 0.0, 0.0)) -> tuple[MultibodyPlant, RobotModel]:
    """A finalised continuous plant of the model (time step 0, effort limits removed) and its
    description; ParameterError (``model.url``) when the model breaks a rule. A file that
    fails the strict parse is parsed once more leniently (Drake's warnings silenced), so
    that a broken rule (a ball joint, say) is named as such rather than by the warning
    Drake gives for it; the strict parser's message stands otherwise."""
    packages = tuple((str(k), str(v)) for k, v in (dict(packages) if packages else {}).items())
    try:
        return _build(url, packages, gravity, strict=True)
    except ParameterError as strict_error:
        if "cannot load the model" not in str(strict_error):
            raise
        import logging
        drake_log = logging.getLogger("drake")
        level = drake_log.level
        drake_log.setLevel(logging.CRITICAL)
        try:
            _build(url, packages, gravity, strict=False)
        except ParameterError as rule:
            if "cannot load the model" not in str(rule):
                raise rule from None
        finally:
            drake_log.setLevel(level)
        raise strict_error


def _build(url, packages, gravity, *, strict: bool):
    plant = MultibodyPlant(time_step=0.0)
    instances = add_model(plant, url, packages, strict=strict)
    joints = [plant.get_joint(i) for i in plant.GetJointIndices()]
    for j in joints:
        if j.parent_body().index() == plant.world_body().index() and j.num_velocities() < 6:
            raise ParameterError(FIELD, f"joint {j.name()!r} ({j.type_name()}) joins {j.child_body().name()!r} to "
                                 "the world: a free-floating model has no joint to the world (its base is the one "
                                 "body without a parent)", url)
    movable = [j for j in joints if 0 < j.num_velocities() < 6]
    for j in movable:
        if j.type_name() not in JOINT_TYPES:
            raise ParameterError(FIELD, f"joint {j.name()!r} is a {j.type_name()} joint: only revolute and prismatic "
                                 "joints (one degree of freedom) and welds are allowed", url)
    declared = plant.num_actuators()
    if declared == 0:
        efforts = urdf_effort_limits(model_file(url, packages))   # the file's, which Drake keeps on actuators only
        for j in movable:
            plant.AddJointActuator(f"{j.name()}_actuator", j, efforts.get(j.name(), math.inf))
    plant.mutable_gravity_field().set_gravity_vector(np.asarray(gravity, float))
    plant.Finalize()
    efforts = [plant.get_joint_actuator(a).effort_limit() for a in plant.GetJointActuatorIndices()]
    plant.RemoveAllJointActuatorEffortLimits()   # read first: RobotModel keeps them (actuators.u_max: model)
    return plant, describe(plant, instances, url, packages, added_actuators=declared == 0, efforts=efforts)


def describe(plant, instances, url, packages, added_actuators: bool, efforts=None) -> RobotModel:
    """Checks the finalised plant against the rules (module docstring); its RobotModel."""
    floating = sorted(plant.GetFloatingBaseBodies())
    if not floating:
        raise ParameterError(FIELD, "has no floating base body: its root is welded or joined to the world (ffsm "
                             "simulates a free-floating system; in MJCF give the base a <freejoint>)", url)
    if len(floating) > 1:
        names = ", ".join(plant.get_body(b).name() for b in floating)
        raise ParameterError(FIELD, f"has {len(floating)} floating bodies ({names}): one base, every other body "
                             "joined to it", url)
    base = plant.get_body(floating[0])
    base_joint = next(plant.get_joint(i) for i in plant.GetJointIndices()
                      if plant.get_joint(i).child_body().index() == base.index())
    if base_joint.type_name() != "quaternion_floating" or base_joint.position_start() != 0 \
            or base_joint.velocity_start() != 0:
        raise ParameterError(FIELD, f"the base {base.name()!r} must be a quaternion floating body whose state "
                             f"comes first (got a {base_joint.type_name()} joint)", url)
    joints = sorted((plant.get_joint(i) for i in plant.GetJointIndices() if _movable(plant.get_joint(i))),
                    key=lambda j: j.velocity_start())
    if not joints:
        raise ParameterError(FIELD, "has no movable joint (n >= 1 revolute or prismatic joints needed)", url)
    n = len(joints)
    if plant.num_positions() != 7 + n or plant.num_velocities() != 6 + n or \
            [j.velocity_start() for j in joints] != list(range(6, 6 + n)):
        raise ParameterError(FIELD, "its state is not [base (7 + 6), one entry per joint]", url)
    B = plant.MakeActuationMatrix()[6:, :]
    actuators = [plant.get_joint_actuator(a) for a in plant.GetJointActuatorIndices()]
    actuator_of = []
    for k, j in enumerate(joints):
        cols = np.flatnonzero(B[k] != 0.0)
        if len(cols) == 0:
            raise ParameterError(FIELD, f"joint {j.name()!r} has no actuator (declare one for every movable joint, "
                                 "or none and ffsm adds them)", url)
        if len(cols) > 1 or B[k, cols[0]] != 1.0:
            raise ParameterError(FIELD, f"joint {j.name()!r} must be driven by exactly one actuator", url)
        actuator_of.append(int(cols[0]))
    if len(actuators) != n or len(set(actuator_of)) != n:
        raise ParameterError(FIELD, f"has {len(actuators)} actuators for {n} joints: one actuator per movable joint",
                             url)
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
                raise ParameterError(FIELD, f"body {body.name()!r} has no positive mass ({mass:g} kg; only a welded "
                                     "body may be massless)", url)
            if mass > 0 and not central.CouldBePhysicallyValid():
                moments = np.linalg.eigvalsh(central.CopyToFullMatrix3())
                raise ParameterError(FIELD, f"body {body.name()!r} has an inertia that violates the triangle "
                                     f"inequality (principal moments {', '.join(f'{m:.4g}' for m in moments)} kg m^2)",
                                     url)
            bodies.append(BodyInfo(body.name(), mass, tuple(map(float, com)),
                                   tuple(map(tuple, central.CopyToFullMatrix3().tolist())), welded))
            if joint is not None and joint.parent_body().index() != plant.world_body().index():
                children.setdefault(joint.parent_body().name(), []).append(body.name())
    bodies.sort(key=lambda b: b.name != base.name())
    info = [JointInfo(j.name(), j.type_name(), tuple(map(float, j.revolute_axis() if j.type_name() == "revolute"
                                                     else j.translation_axis())),
                      j.parent_body().name(), j.child_body().name(), actuators[a].name(), JOINT_TYPES[j.type_name()],
                      *joint_limits(j, efforts[a] if efforts is not None else math.inf))
            for j, a in zip(joints, actuator_of)]
    leaves = tuple(b.name for b in bodies if b.name not in children and b.name != base.name())
    path = model_file(url, packages)
    digest = hashlib.sha256(path.read_bytes()).hexdigest() if path is not None and path.is_file() else None
    return RobotModel(url, packages, base.name(), tuple(info), tuple(bodies), tuple(actuator_of), added_actuators,
                      leaves, digest)


@functools.lru_cache(maxsize=32)
def _cached(url: str, packages: tuple, stamp) -> RobotModel:
    return build_plant(url, packages)[1]


def load_robot(url: str, packages=()) -> RobotModel:
    """The checked description of a model (cached per file and its modification time).

    Parameters
    ----------
    url : str
        The model file (a path or a ``package://`` / ``file://`` URI).
    packages : mapping, optional
        Package name → folder.

    Returns
    -------
    RobotModel
        n, the joints (names, types, axes, units), the bodies, the state layout, the actuators.

    Raises
    ------
    ParameterError
        ``model.url``: a model that does not parse or breaks a rule, in one line.
    """
    packages = tuple((str(k), str(v)) for k, v in (dict(packages) if packages else {}).items())
    path = model_file(url, packages)
    stamp = path.stat().st_mtime_ns if path is not None and path.is_file() else None
    return _cached(url, packages, stamp)
