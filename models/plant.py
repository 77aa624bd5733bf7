"""Plant builders for the free-floating space manipulator (paper Section 2.2, Table 1).

The URDF (``space_manipulator.urdf``) is loaded through ``package.xml`` as
``package://ffsm_models/space_manipulator.urdf``. Its root link B0 becomes a
quaternion floating body when the plant is finalised, so the state is
``x = [q (14), v (13)]`` with

* ``q = [qw, qx, qy, qz, x, y, z, q1 ... q7]`` (base attitude, base position in World, joints),
* ``v = [wx, wy, wz, vx, vy, vz, dq1 ... dq7]`` (base angular and linear velocity in World, joints).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia

N_JOINTS = 7
JOINT_NAMES = tuple(f"J{i}" for i in range(1, N_JOINTS + 1))
BODY_NAMES = tuple(f"B{i}" for i in range(N_JOINTS + 1))
PACKAGE_NAME = "ffsm_models"
MODEL_URL = f"package://{PACKAGE_NAME}/space_manipulator.urdf"

#: Section 4: base initial state [0, 0, 0, 1, 0, 0, 0] read as position (0, 0, 0) and the
#: identity quaternion; here in Drake's order [qw, qx, qy, qz, x, y, z].
BASE_POSE0 = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
#: The end effector: a point of B7, 0.6 m along its z axis (models/README.md, Table 1); not a body.
END_EFFECTOR_IN_B7 = (0.0, 0.0, 0.6)
#: Section 4: joint initial configuration (rad), at rest.
Q0_JOINTS = np.array([0.0, np.pi / 3, 0.0, np.pi / 4, np.pi / 4, 0.0, np.pi / 6])
V0_JOINTS = np.zeros(N_JOINTS)

NQ, NV = 14, 13
BASE_Q = slice(0, 7)
BASE_V = slice(0, 6)
JOINT_Q = slice(7, 14)
JOINT_V = slice(6, 13)


def package_map_dir() -> Path:
    """The folder that holds ``package.xml`` (the ``ffsm_models`` package)."""
    return Path(__file__).resolve().parent


def add_manipulator(plant: MultibodyPlant, url: str = MODEL_URL):
    """Parses the manipulator into ``plant`` (not finalised); returns the model instance."""
    parser = Parser(plant)
    parser.package_map().Add(PACKAGE_NAME, str(package_map_dir()))
    (instance,) = parser.AddModelsFromUrl(url)
    return instance


def make_plant(url: str = MODEL_URL, *, gravity=(0.0, 0.0, 0.0)) -> MultibodyPlant:
    """A finalised continuous plant (time_step 0): B0 floating, J1-J7 actuated, no gravity.

    The URDF ``effort`` limits are removed: Drake's continuous plant would otherwise clamp
    the actuation input, and the disturbance is added after the saturation block, so only
    :class:`ffsm.systems.ActuatorSaturation` may saturate.
    """
    plant = MultibodyPlant(time_step=0.0)
    add_manipulator(plant, url)
    plant.mutable_gravity_field().set_gravity_vector(np.asarray(gravity, float))
    plant.Finalize()
    plant.RemoveAllJointActuatorEffortLimits()
    _check_layout(plant)
    return plant


def _check_layout(plant: MultibodyPlant) -> None:
    """The slices above assume Drake's order; fail loudly if a model breaks it."""
    if plant.num_positions() != NQ or plant.num_velocities() != NV or plant.num_actuators() != N_JOINTS:
        raise ValueError(
            f"model: expected a floating base and 7 actuated joints (nq=14, nv=13, nu=7), got "
            f"nq={plant.num_positions()}, nv={plant.num_velocities()}, nu={plant.num_actuators()}")
    for i, name in enumerate(JOINT_NAMES):
        joint = plant.GetJointByName(name)
        if joint.position_start() != 7 + i or joint.velocity_start() != 6 + i:
            raise ValueError(f"model: joint {name} is not at position {7 + i} / velocity {6 + i}")
        actuator = plant.get_joint_actuator(plant.GetJointActuatorIndices()[i])
        if actuator.joint().name() != name:
            raise ValueError(f"model: actuator {i} drives {actuator.joint().name()}, not {name}")
    if not plant.GetBodyByName(BODY_NAMES[0]).is_floating_base_body():
        raise ValueError("model: B0 must be the floating root link")


def set_mass_scale(plant: MultibodyPlant, context, scale: float) -> None:
    """Scales every body's mass by ``scale`` in ``context``; centre of mass and central
    rotational inertia are kept (``RigidBody.SetMass`` would also scale the inertia)."""
    for name in BODY_NAMES:
        body = plant.GetBodyByName(name)
        M = body.default_spatial_inertia()
        p_BoBcm = M.get_com()
        I_Bcm = M.Shift(p_BoBcm).CalcRotationalInertia()
        body.SetSpatialInertiaInBodyFrame(
            context, SpatialInertia.MakeFromCentralInertia(scale * M.get_mass(), p_BoBcm, I_Bcm))


def make_nominal_plant(mass_scale: float = 0.9, url: str = MODEL_URL):
    """The controller's nominal model (Section 4: every mass at 90 %), from the same URDF.

    Returns ``(plant, context)``: a separate plant whose context holds the scaled masses.
    """
    plant = make_plant(url)
    context = plant.CreateDefaultContext()
    set_mass_scale(plant, context, mass_scale)
    return plant, context


def initial_state(q_joints=Q0_JOINTS, v_joints=V0_JOINTS, base_pose=BASE_POSE0,
                  base_velocity=np.zeros(6)) -> np.ndarray:
    """The full 27-vector plant state (Drake's order, see the module docstring)."""
    x = np.zeros(NQ + NV)
    x[BASE_Q] = base_pose
    x[JOINT_Q] = q_joints
    x[NQ + BASE_V.start:NQ + BASE_V.stop] = base_velocity
    x[NQ + JOINT_V.start:NQ + JOINT_V.stop] = v_joints
    return x


def state_layout() -> list[str]:
    """Names of the 27 plant-state entries, in order (documents ``log.npz['x']``)."""
    return (["qw", "qx", "qy", "qz", "x", "y", "z"] + [f"q{i}" for i in range(1, 8)]
            + ["wx", "wy", "wz", "vx", "vy", "vz"] + [f"dq{i}" for i in range(1, 8)])
