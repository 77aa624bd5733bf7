"""Plant builders for any free-floating manipulator (``ffsm.models.robot``), and the paper's
model (Section 2.2, Table 1).

The paper's URDF (``space_manipulator.urdf``) is loaded through ``package.xml`` as
``package://ffsm_models/space_manipulator.urdf``. A root link with no joint to the world
becomes a quaternion floating body when the plant is finalised, so the state of a model
with n joints is ``x = [q (7 + n), v (6 + n)]`` with

* ``q = [qw, qx, qy, qz, x, y, z, q_1 ... q_n]`` (base attitude, base position in World, joints),
* ``v = [wx, wy, wz, vx, vy, vz, dq_1 ... dq_n]`` (base angular and linear velocity in World, joints),

the joints in Drake's velocity order (``RobotModel.joints``). The ``PAPER_*`` constants are
the paper's robot and Section 4's initial state; nothing else here assumes them.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia

from ffsm.models.model_files import MODEL_DIR, PACKAGE_NAME, add_model
from ffsm.models.robot import RobotModel, build_plant, load_robot

MODEL_URL = f"package://{PACKAGE_NAME}/space_manipulator.urdf"
#: The paper's robot: 7 revolute joints J1-J7 on bodies B0 (base) - B7.
PAPER_N_JOINTS = 7
#: Section 4: base initial state [0, 0, 0, 1, 0, 0, 0] read as position (0, 0, 0) and the
#: identity quaternion; here in Drake's order [qw, qx, qy, qz, x, y, z].
BASE_POSE0 = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
#: The paper's end effector: a point of B7, 0.6 m along its z axis (models/README.md, Table 1).
PAPER_END_EFFECTOR = ("B7", (0.0, 0.0, 0.6))
#: Section 4: joint initial configuration (rad), at rest.
PAPER_Q0 = np.array([0.0, np.pi / 3, 0.0, np.pi / 4, np.pi / 4, 0.0, np.pi / 6])


def package_map_dir():
    """The folder that holds ``package.xml`` (the ``ffsm_models`` package)."""
    return MODEL_DIR


def add_manipulator(plant: MultibodyPlant, url: str = MODEL_URL, packages=()):
    """Parses the model into ``plant`` (not finalised); returns its first model instance."""
    return add_model(plant, url, packages)[0]


def make_plant(url: str = MODEL_URL, *, gravity=(0.0, 0.0, 0.0), packages=()) -> MultibodyPlant:
    """A finalised continuous plant (time_step 0): the base floating, every joint actuated,
    no gravity. The ``effort`` limits are removed: Drake's continuous plant would otherwise
    clamp the actuation input, and the disturbance is added after the saturation block, so
    only :class:`ffsm.systems.ActuatorSaturation` may saturate.

    Parameters
    ----------
    url : str
        The model file: a path or a ``package://`` / ``file://`` URI (URDF, SDFormat, MJCF),
        checked by the rules of ``ffsm.models.robot``.
    gravity : sequence of 3 floats
        World gravity (m/s²); none in orbit.
    packages : mapping, optional
        Package name → folder, for the model's ``package://`` URIs.

    Returns
    -------
    MultibodyPlant
        The finalized plant.
    """
    return build_plant(url, packages, gravity=gravity)[0]


def set_mass_scale(plant: MultibodyPlant, context, scale: float, robot: RobotModel | None = None) -> None:
    """Scales every body's mass by ``scale`` in ``context``; centre of mass and central
    rotational inertia are kept (``RigidBody.SetMass`` would also scale the inertia).
    Massless (welded) bodies stay massless."""
    names = (
        [b.name for b in robot.bodies]
        if robot is not None
        else [plant.get_body(i).name() for i in range(plant.num_bodies()) if i != plant.world_body().index()]
    )
    for name in names:
        body = robot.body(plant, name) if robot is not None else plant.GetBodyByName(name)
        M = body.default_spatial_inertia()
        if M.get_mass() <= 0.0:
            continue
        p_BoBcm = M.get_com()
        I_Bcm = M.Shift(p_BoBcm).CalcRotationalInertia()
        body.SetSpatialInertiaInBodyFrame(
            context, SpatialInertia.MakeFromCentralInertia(scale * M.get_mass(), p_BoBcm, I_Bcm)
        )


def make_nominal_plant(mass_scale: float = 0.9, url: str = MODEL_URL, packages=()):
    """The controller's nominal model (Section 4: every mass at 90 %), from the same file.

    Returns ``(plant, context)``: a separate plant whose context holds the scaled masses.
    """
    plant, robot = build_plant(url, packages)
    context = plant.CreateDefaultContext()
    set_mass_scale(plant, context, mass_scale, robot)
    return plant, context


def initial_state(q_joints=PAPER_Q0, v_joints=None, base_pose=BASE_POSE0, base_velocity=np.zeros(6)) -> np.ndarray:
    """The full plant state [q (7 + n), v (6 + n)] (Drake's order, see the module docstring);
    n is the length of ``q_joints``, the joint rates zero unless given."""
    q_joints = np.asarray(q_joints, float)
    n = len(q_joints)
    v_joints = np.zeros(n) if v_joints is None else np.asarray(v_joints, float)
    nq = 7 + n
    x = np.zeros(nq + 6 + n)
    x[:7] = base_pose
    x[7:nq] = q_joints
    x[nq : nq + 6] = base_velocity
    x[nq + 6 :] = v_joints
    return x


def state_layout(url: str = MODEL_URL, packages=()) -> list[str]:
    """Names of the plant-state entries of a model, in order (documents ``log.npz['x']``)."""
    return load_robot(url, packages).state_layout()
