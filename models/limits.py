"""The joint limits a model file states: position, velocity and effort.

Drake reads a joint's position and velocity limits onto the joint (URDF ``<limit lower upper
velocity>``, SDFormat ``<limit>``, MJCF ``range``) and its effort limit onto the actuator that
drives it (URDF ``<limit effort>`` through a ``<transmission>``, MJCF ``forcerange`` /
``ctrlrange`` of a ``<motor>``). ffsm keeps all three in ``JointInfo`` (``RobotModel.joints``):

* the effort limit is read before ffsm removes it from the plant (only
  ``ActuatorParams.u_max`` saturates); ``actuators.u_max: model`` takes it. For a URDF that
  declares no actuators (no ``<transmission>``, ffsm adds them), it is read from the joint's
  ``<limit effort>`` here (:func:`urdf_effort_limits`), as Drake would have put it on a
  declared actuator; an effort of 0 or none is no limit;
* position and velocity limits are reported by ``ffsm check-model`` and monitored in every
  run (``metrics.json``: time outside them); the continuous plant does **not** enforce them
  (no joint-limit constraint, no stop), and neither does the controller.

An unlimited side is ±inf.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from ffsm.models.errors import ParameterError


def joint_limits(joint, effort: float = math.inf) -> tuple[tuple, tuple, float]:
    """(position (lower, upper), velocity (lower, upper), effort) of a one-degree-of-freedom
    Drake joint; ``effort`` is its actuator's (N·m, N), inf or ≤ 0 meaning none."""

    def pair(lo, hi):
        return float(lo[0]), float(hi[0])

    effort = float(effort)
    return (
        pair(joint.position_lower_limits(), joint.position_upper_limits()),
        pair(joint.velocity_lower_limits(), joint.velocity_upper_limits()),
        effort if math.isfinite(effort) and effort > 0 else math.inf,
    )


def urdf_effort_limits(path: Path | None) -> dict[str, float]:
    """Joint name → ``<limit effort>`` (> 0) of a URDF file; empty for any other file or one
    that cannot be read (the parser reports what is wrong with it)."""
    if path is None or Path(path).suffix.lower() != ".urdf" or not Path(path).is_file():
        return {}
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return {}
    out = {}
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        try:
            effort = float(limit.get("effort")) if limit is not None else math.nan
        except (TypeError, ValueError):
            continue
        if math.isfinite(effort) and effort > 0 and joint.get("name"):
            out[joint.get("name")] = effort
    return out


def model_effort_limits(robot, field: str = "actuators.u_max") -> list[float]:
    """``actuators.u_max: model``: the model file's effort limit of each joint (joint order);
    ParameterError naming the joints that have none."""
    none = [j.name for j in robot.joints if not (math.isfinite(j.effort_limit) and j.effort_limit > 0)]
    if none:
        many = len(none) > 1
        raise ParameterError(
            field,
            "model: takes the file's effort limits, but joint"
            + ("s " if many else " ")
            + ", ".join(repr(j) for j in none)
            + " of the model "
            + ("have" if many else "has")
            + " none (a URDF <limit effort>, an MJCF <motor>'s forcerange or ctrlrange); give u_max "
            "as numbers (N·m, N; one per joint, or one for every joint)",
        )
    return [float(j.effort_limit) for j in robot.joints]
