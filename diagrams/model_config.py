"""The scenario's ``model`` block: the robot a run simulates, as one model file (``url``) or as
a spacecraft that ffsm composes from a bus and stock arm files (``bus``, ``arms``), with its
packages, locked joints, parsing mode and the end effectors the replay draws."""

import dataclasses as dc

from ffsm.diagrams.per_joint import is_paper_arm
from ffsm.models.compose import ArmSpec, BusSpec
from ffsm.models.plant import MODEL_URL, PAPER_END_EFFECTOR
from ffsm.models.robot import ModelSource, model_source
from ffsm.systems.params import ParameterError


@dc.dataclass
class EndEffector:
    """A point of a body, drawn with its path in the replay."""

    body: str = ""  # the body's name in the model
    point: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, in the body's frame


@dc.dataclass
class BusConfig:
    """The spacecraft's bus (ffsm.models.compose): a rigid body at the root of the robot."""

    name: str = "bus"  # the bus body's name (the robot's base)
    mass: float = 0.0  # kg
    # about its centre of mass, in its frame: 3 principal moments or [ixx, iyy, izz, ixy, ixz, iyz]
    # (kg m^2); empty: a box of `size` with uniform density
    inertia: list[float] = dc.field(default_factory=list)
    size: list[float] = dc.field(default_factory=list)  # m, the box of uniform density
    visual_size: list[float] = dc.field(default_factory=list)  # m, the box the replay draws (default size)


@dc.dataclass
class MountConfig:
    xyz: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, in the bus's frame
    rpy: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # rad (roll, pitch, yaw)


@dc.dataclass
class ArmConfig:
    """A fixed-base arm file as published, its root welded to the bus at ``mount``."""

    url: str = ""  # URDF, SDFormat or MJCF: a path (relative to the scenario file) or a URI
    mount: MountConfig = dc.field(default_factory=MountConfig)
    prefix: str = ""  # before its joint and body names (two copies of one file coexist)


@dc.dataclass
class ModelConfig:
    # A URDF, SDFormat or MJCF file: a path (relative to the scenario file) or a package:// or
    # file:// URI; its rules in ffsm.models.robot (`ffsm check-model FILE` checks it).
    url: str = MODEL_URL
    nominal_mass_scale: float = 0.9  # controller's masses = scale × true (Section 4: 0.9)
    # package name -> folder (relative to the scenario file), so that package:// URIs of the
    # model (its meshes) resolve; a package.xml beside the model file is found without it
    packages: dict[str, str] = dc.field(default_factory=dict)
    # the points whose paths the replay draws; none given: the paper's model its point 0.6 m
    # along B7, any other model the origin of each body with no child (the end of each arm)
    end_effectors: list[EndEffector] = dc.field(default_factory=list)
    # the file exactly as written (Drake's strict parser, no pre-pass: nothing dropped or rewritten)
    strict: bool = False
    # joints held still: the robot's joint name -> its position (rad, m), welded there
    lock: dict[str, float] = dc.field(default_factory=dict)
    # the bus of a spacecraft composed by ffsm (with model.arms, instead of model.url)
    bus: BusConfig = dc.field(default_factory=BusConfig)
    # fixed-base arm files mounted on the bus (none: the robot is model.url)
    arms: list[ArmConfig] = dc.field(default_factory=list)

    def source(self) -> ModelSource:
        """What the robot is built from (``ffsm.models.robot.ModelSource``)."""
        composed = bool(self.arms)
        if not composed and self.bus != BusConfig():
            raise ParameterError(
                "model.bus",
                "is the bus of a spacecraft composed by ffsm: give model.arms too (or "
                "leave model.bus out for model.url's robot)",
            )
        if composed and self.url not in ("", MODEL_URL):
            raise ParameterError(
                "model.url",
                "is for a robot that is free-floating already; with model.bus and model.arms leave it out",
                self.url,
            )
        if not composed and (not isinstance(self.url, str) or not self.url):
            raise ParameterError("model.url", "must name a model file or a package:// or file:// URI", self.url)
        bus = (
            BusSpec(
                self.bus.name, self.bus.mass, tuple(self.bus.inertia), tuple(self.bus.size), tuple(self.bus.visual_size)
            )
            if composed
            else None
        )
        arms = [ArmSpec(a.url, tuple(a.mount.xyz), tuple(a.mount.rpy), a.prefix) for a in self.arms]
        return model_source(
            "" if composed else self.url, self.packages, strict=self.strict, lock=self.lock, bus=bus, arms=arms
        )


def end_effectors(model: ModelConfig, robot) -> list[tuple[str, tuple]]:
    """(body, point) of each end effector drawn: ``model.end_effectors``, else the paper's
    point on B7 for its model, else the origin of every body without a child."""
    if model.end_effectors:
        return [(e.body, tuple(e.point)) for e in model.end_effectors]
    if is_paper_arm(robot):
        return [PAPER_END_EFFECTOR]
    return [(body, (0.0, 0.0, 0.0)) for body in robot.leaves]
