"""A spacecraft composed by ffsm: a bus, stock fixed-base arms mounted on it, joints held still.

``model.bus`` and ``model.arms`` describe the spacecraft instead of one robot file. The bus
is one rigid body (:class:`BusSpec`); each arm (:class:`ArmSpec`) is a fixed-base arm file as
published, parsed into the plant under its own model-instance scope. :func:`mount_arm`
removes the arm's own weld to the world (a ROS ``world`` link, an MJCF body in the
``<worldbody>``) and welds the arm's root body to the bus at the mount, so that the root's
frame sits at ``mount`` in the bus's frame (the file's own pose of the root in the world is
dropped and reported). The arm's ``prefix`` goes before its joint and body names (the robot's
names, ``RobotModel``), so that two copies of one file coexist. :func:`lock_joints` welds the
joints of ``model.lock`` at a position (a gripper's fingers).
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.geometry import Box
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.tree import FixedOffsetFrame, RotationalInertia, SpatialInertia, WeldJoint

from ffsm.models.errors import ParameterError

BUS_COLOUR = np.array([0.75, 0.75, 0.8, 1.0])


@dc.dataclass(frozen=True)
class BusSpec:
    """The bus: ``mass`` (kg) and either ``inertia`` (kg m², about its centre of mass, in its
    frame: 3 principal moments or [ixx, iyy, izz, ixy, ixz, iyz]) or ``size`` (a box of
    uniform density, m); ``visual_size`` (m) is the box the replay draws (default ``size``)."""

    name: str = "bus"
    mass: float = 0.0
    inertia: tuple = ()
    size: tuple = ()
    visual_size: tuple = ()

    def spatial_inertia(self) -> SpatialInertia:
        field = "model.bus"
        if not (isinstance(self.mass, (int, float)) and math.isfinite(self.mass) and self.mass > 0):
            raise ParameterError(f"{field}.mass", "must be a positive mass in kg", self.mass)
        if self.inertia:
            I = [float(v) for v in self.inertia]
            if len(I) == 3:
                I += [0.0, 0.0, 0.0]
            if len(I) != 6:
                raise ParameterError(
                    f"{field}.inertia",
                    "must be 3 principal moments or [ixx, iyy, izz, ixy, ixz, iyz] (kg m^2)",
                    list(self.inertia),
                )
            inertia = RotationalInertia(*I)
        elif len(self.size) == 3 and all(v > 0 for v in self.size):
            a, b, c = map(float, self.size)
            m = float(self.mass)
            inertia = RotationalInertia(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)
        else:
            raise ParameterError(
                field,
                "needs an inertia (3 or 6 numbers, kg m^2) or a size (a box of 3 positive "
                "lengths, m, of uniform density)",
                {"inertia": list(self.inertia), "size": list(self.size)},
            )
        if not inertia.CouldBePhysicallyValid():
            raise ParameterError(f"{field}.inertia", "violates the triangle inequality", list(self.inertia))
        return SpatialInertia.MakeFromCentralInertia(float(self.mass), np.zeros(3), inertia)


@dc.dataclass(frozen=True)
class ArmSpec:
    """One arm: its file, where its root sits on the bus (``xyz`` m, ``rpy`` rad, in the bus's
    frame) and the prefix of its joint and body names."""

    url: str
    xyz: tuple = (0.0, 0.0, 0.0)
    rpy: tuple = (0.0, 0.0, 0.0)
    prefix: str = ""


def add_bus(plant, bus: BusSpec):
    """The bus body in a model instance of its own (and its box, when the plant has a scene graph)."""
    if not isinstance(bus.name, str) or not bus.name:
        raise ParameterError("model.bus.name", "must be a non-empty name", bus.name)
    M = bus.spatial_inertia()
    instance = plant.AddModelInstance(bus.name)
    body = plant.AddRigidBody(bus.name, instance, M)
    size = bus.visual_size or bus.size
    if plant.geometry_source_is_registered() and len(size) == 3:
        plant.RegisterVisualGeometry(body, RigidTransform(), Box(*map(float, size)), f"{bus.name}_box", BUS_COLOUR)
    return instance, body


def _pose(arm: ArmSpec, field: str) -> RigidTransform:
    for key in ("xyz", "rpy"):
        value = getattr(arm, key)
        if len(value) != 3 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in value):
            raise ParameterError(f"{field}.mount.{key}", "must be 3 finite numbers", list(value))
    return RigidTransform(RollPitchYaw(*map(float, arm.rpy)), np.asarray(arm.xyz, float))


def mount_name(k: int) -> str:
    """The name of arm ``k``'s mount on the bus (its frame and its weld): by the arm's place in
    ``model.arms``, so that arms without prefixes do not collide."""
    return f"arm{k}_mount"


def mount_arm(plant, instances, bus_body, arm: ArmSpec, field: str, report, index: int = 0) -> None:
    """Replaces the arm's weld to the world by a weld of its root to the bus at the mount."""
    world = plant.world_body().index()
    inst = set(instances)
    joints = [plant.get_joint(i) for i in plant.GetJointIndices() if plant.get_joint(i).model_instance() in inst]
    to_world = [j for j in joints if j.parent_body().index() == world]
    if len(to_world) > 1:
        raise ParameterError(f"{field}", f"joins {len(to_world)} bodies to the world: an arm has one root", arm.url)
    if to_world:
        joint = to_world[0]
        if joint.num_velocities() > 0:
            raise ParameterError(
                field,
                f"joint {joint.name()!r} ({joint.type_name()}) joins "
                f"{joint.child_body().name()!r} to the world: a mounted arm is fixed-base (welded "
                "to the world) or has a free root",
                arm.url,
            )
        root = joint.child_body()
        report.drop("welds to the world (replaced by the mount)", f"{arm.prefix}{joint.name()}")
        plant.RemoveJoint(joint)
    else:
        inboard = {j.child_body().index() for j in joints}
        roots = [plant.get_body(b) for i in instances for b in plant.GetBodyIndices(i) if b not in inboard]
        if len(roots) != 1:
            raise ParameterError(
                field, f"has {len(roots)} root bodies ({', '.join(b.name() for b in roots)}): an arm has one", arm.url
            )
        root = roots[0]
    frame = plant.AddFrame(FixedOffsetFrame(mount_name(index), bus_body.body_frame(), _pose(arm, field)))
    plant.AddJoint(WeldJoint(mount_name(index), frame, root.body_frame(), RigidTransform()))


def _locked_pose(joint, value: float) -> RigidTransform:
    if joint.type_name() == "revolute":
        return RigidTransform(RotationMatrix(AngleAxis(value, np.asarray(joint.revolute_axis(), float))), np.zeros(3))
    return RigidTransform(np.asarray(joint.translation_axis(), float) * value)


def lock_joints(plant, joints: dict, lock: dict, report) -> None:
    """Welds each joint of ``lock`` (the robot's name → position, rad or m) where it stands at
    that position; its actuator, if any, is removed."""
    unknown = [name for name in lock if name not in joints]
    if unknown:
        raise ParameterError(
            "model.lock",
            f"must name movable joints of the robot: {', '.join(sorted(joints))}",
            unknown[0] if len(unknown) == 1 else unknown,
        )
    for name, value in lock.items():
        joint = joints[name]
        if joint.type_name() not in ("revolute", "prismatic"):
            raise ParameterError(
                f"model.lock.{name}", f"locks revolute and prismatic joints (this one is a {joint.type_name()} joint)"
            )
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise ParameterError(f"model.lock.{name}", "must be a finite position (rad or m)", value)
        for a in list(plant.GetJointActuatorIndices()):
            if plant.get_joint_actuator(a).joint().index() == joint.index():
                plant.RemoveJointActuator(plant.get_joint_actuator(a))
        F, M = joint.frame_on_parent(), joint.frame_on_child()
        X_FM = _locked_pose(joint, float(value))
        units = "rad" if joint.type_name() == "revolute" else "m"
        jname = joint.name()
        plant.RemoveJoint(joint)
        plant.AddJoint(WeldJoint(f"{jname}_locked", F, M, X_FM))
        report.model("locked joints", f"{name} at {float(value):g} {units} (welded)")
