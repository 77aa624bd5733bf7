"""Scenarios: dataclasses loaded from YAML with ``yaml_load_typed`` (Drake's convention).

A scenario file holds any subset of the fields below; what it omits keeps the default,
and the defaults reproduce the paper (Section 4, Table 2, healthy actuators). Before the
typed load, the raw YAML is walked against the schema so that an unknown key or a wrong
type gets a one-line message naming the dotted field. After it, ``Scenario.validate``
applies the parameter rules of ``ffsm.systems.params`` (written once, shared with the
LeafSystems). Every failure is a ``ParameterError`` (a ``ValueError``).
"""

import copy
import dataclasses as dc
import re
import typing
from pathlib import Path
from typing import Any

import numpy as np
from pydrake.common.yaml import yaml_load as drake_yaml_load
from pydrake.systems.analysis import GetIntegrationSchemes, SimulatorConfig

from ffsm.diagrams import per_joint
from ffsm.diagrams.model_config import (  # noqa: F401 (re-exported: the scenario's dataclasses)
    ArmConfig,
    BusConfig,
    EndEffector,
    ModelConfig,
    MountConfig,
    end_effectors,
)
from ffsm.diagrams.yamlio import yaml_dump, yaml_dump_typed, yaml_load, yaml_load_typed
from ffsm.models.limits import model_effort_limits
from ffsm.models.model_files import is_url
from ffsm.models.plant import BASE_POSE0, MODEL_URL, PAPER_Q0, initial_state
from ffsm.models.robot import RobotModel, build_plant, load_robot
from ffsm.systems.baselines import ANFTSMCParams, FTSMCParams
from ffsm.systems.bound import rho as bound_rho
from ffsm.systems.params import (
    PER_JOINT,
    ActuatorParams,
    BoundParams,
    DisturbanceParams,
    ParameterError,
    PPCParams,
    check_initial_error,
    check_raw,
    check_sampling,
    dataclass_fields,
    finite,
    is_dataclass_type,
    is_optional,
    joint_vector,
    positive,
    vector,
)
from ffsm.systems.registry import SHIPPED, resolve_kind, validated
from ffsm.systems.task_space import resolve_tasks
from ffsm.systems.trajectory import TrajectoryConfig

SCENARIO_DIR = Path(__file__).resolve().parent / "scenarios"
CONTROLLER_KINDS = tuple(SHIPPED)  # the shipped kinds, each with its own block below
ON_BOUND_VIOLATION = ("record", "stop")


@dc.dataclass
class ControllerConfig:
    # A shipped kind (proposed | ftsmc | anftsmc, parameters in the block of that name), a kind
    # registered by an installed package (entry points `ffsm.controllers`, e.g. the shipped
    # example computed-torque), or an import path package.module:Class (`ffsm list` shows them).
    kind: str = "proposed"
    proposed: PPCParams = dc.field(default_factory=PPCParams)  # Table 2 + options
    ftsmc: FTSMCParams = dc.field(default_factory=FTSMCParams)  # Table 3, eqs. (56)-(57)
    anftsmc: ANFTSMCParams = dc.field(default_factory=ANFTSMCParams)  # Table 3, eq. (58)
    # Sampled-data controller: the law evaluated at t = k T and its u_c held (null = continuous,
    # the paper's model); the command computed from the sample at t_k applied from t_k + delay.
    sample_period: float | None = None  # s
    compute_delay: float = 0.0  # s, in [0, sample_period]
    # The kind's states when sampled: discrete (null: the default with a sample period; updated
    # once per sample, forward Euler) or continuous (integrated between samples with the latest
    # sample's quantities). Null without a sample period.
    adaptation: str | None = None
    # Parameters of a kind that is not shipped: a mapping loaded into the kind's Params dataclass
    # (same typed loader and messages); after loading, that dataclass.
    params: Any | None = None


@dc.dataclass
class InitialConfig:
    q: list[float] = dc.field(default_factory=lambda: PAPER_Q0.tolist(), metadata=PER_JOINT)  # joint positions (rad, m)
    v: list[float] = dc.field(default_factory=lambda: [0.0] * 7, metadata=PER_JOINT)  # joint rates (rad/s, m/s)
    base_pose: list[float] = dc.field(default_factory=lambda: BASE_POSE0.tolist())  # [qw qx qy qz x y z]
    base_velocity: list[float] = dc.field(default_factory=lambda: [0.0] * 6)  # [w (rad/s), v (m/s)] in World


@dc.dataclass
class StallGuard:
    """Ends a run as failed (log kept, exit 3) when ``steps`` consecutive integrator steps
    advance simulated time by less than ``min_advance_s`` (an error-controlled step that
    has collapsed: on average below 5 µs per step with the defaults). Deterministic: counts
    steps, not wall time. ``steps: 0`` disables it."""

    steps: int = 5000  # consecutive steps (0: no guard)
    min_advance_s: float = 0.025  # s, the least advance over those steps


def _default_simulator_config() -> SimulatorConfig:
    """runge_kutta3 with error control at accuracy 1e-6. The max step, 2 ms, is above the
    1 ms log period on purpose: the log's publish times bound the step anyway, and with the
    max step equal to the period Drake clips the step it stretches to a publish time, then
    takes a one-ulp sliver step to reach it (measured: 1,618 extra steps in 10 s of a
    baseline, ~270 in healthy-proposed's first 2.2 s)."""
    return SimulatorConfig(integration_scheme="runge_kutta3", accuracy=1e-6, max_step_size=2e-3, use_error_control=True)


@dc.dataclass
class Scenario:
    name: str = "custom"  # the default output folder (default: the file's stem)
    description: str = ""  # free text, shown by `ffsm list`
    model: ModelConfig = dc.field(default_factory=ModelConfig)
    controller: ControllerConfig = dc.field(default_factory=ControllerConfig)
    trajectory: TrajectoryConfig = dc.field(default_factory=TrajectoryConfig)
    bound: BoundParams = dc.field(default_factory=BoundParams)
    disturbance: DisturbanceParams = dc.field(default_factory=DisturbanceParams)
    actuators: ActuatorParams = dc.field(default_factory=ActuatorParams)
    initial: InitialConfig = dc.field(default_factory=InitialConfig)
    horizon: float = 10.0  # s (the paper does not state it)
    log_period: float = 1e-3  # s, logging and metrics sample period
    on_bound_violation: str = "record"  # record | stop (exit 3) when some |z_i| >= 1
    stall_guard: StallGuard = dc.field(default_factory=StallGuard)
    simulator_config: SimulatorConfig = dc.field(default_factory=_default_simulator_config)

    # ------------------------------------------------------------------ rules
    def robot(self) -> RobotModel:
        """The checked description of the scenario's model (``model.url``, or ``model.bus`` and
        ``model.arms``; cached)."""
        return load_robot(source=self.model.source())

    def end_effectors(self) -> list[tuple[str, tuple]]:
        """(body, point) of each end effector the replay draws (``model_config.end_effectors``)."""
        return end_effectors(self.model, self.robot())

    def validate(self) -> "Scenario":
        if not isinstance(self.name, str) or not self.name.replace("-", "").replace("_", "").isalnum():
            raise ParameterError("name", "must be letters, digits, '-' or '_'", self.name)
        positive("model.nominal_mass_scale", self.model.nominal_mass_scale)
        robot = self.robot()
        n = robot.n
        bodies = {b.name for b in robot.bodies}
        for i, e in enumerate(self.model.end_effectors):
            if e.body not in bodies:
                raise ParameterError(
                    f"model.end_effectors[{i}].body",
                    "must name a body of the model: " + ", ".join(sorted(bodies)),
                    e.body,
                )
            vector(f"model.end_effectors[{i}].point", e.point, 3)
        kind = resolve_kind(self.controller.kind)
        if kind.shipped:
            if self.controller.params is not None:
                raise ParameterError(
                    "controller.params",
                    f"is for kinds that are not shipped; the parameters of {kind.name} are in controller.{kind.name}",
                )
            law = getattr(self.controller, kind.name).validate(f"controller.{kind.name}.", n=n)
        else:
            law = self.controller.params = self.controller_params(kind)
        T = self.controller.sample_period
        check_sampling(T, self.controller.compute_delay, adaptation=self.controller.adaptation)
        if T is not None and T > self.horizon:
            raise ParameterError("controller.sample_period", f"must be <= horizon = {self.horizon:g}", T)
        self.trajectory.validate("trajectory.", n=n)
        self.bound.validate("bound.", n=n)
        self.disturbance.validate("disturbance.", n=n)
        self.actuators.validate("actuators.", n=n)
        joint_vector("initial.q", self.initial.q, n)
        joint_vector("initial.v", self.initial.v, n)
        pose = vector("initial.base_pose", self.initial.base_pose, 7)
        if abs(np.linalg.norm(pose[:4]) - 1.0) > 1e-9:
            raise ParameterError(
                "initial.base_pose", "first four entries must be a unit quaternion", self.initial.base_pose
            )
        vector("initial.base_velocity", self.initial.base_velocity, 6)
        positive("horizon", self.horizon)
        positive("log_period", self.log_period)
        if self.log_period > self.horizon:
            raise ParameterError("log_period", f"must be <= horizon = {self.horizon:g}", self.log_period)
        if self.on_bound_violation not in ON_BOUND_VIOLATION:
            raise ParameterError("on_bound_violation", "must be 'record' or 'stop'", self.on_bound_violation)
        if (
            isinstance(self.stall_guard.steps, bool)
            or not isinstance(self.stall_guard.steps, int)
            or self.stall_guard.steps < 0
        ):
            raise ParameterError(
                "stall_guard.steps", "must be an integer >= 0 (0 disables the guard)", self.stall_guard.steps
            )
        positive("stall_guard.min_advance_s", self.stall_guard.min_advance_s)
        cfg = self.simulator_config
        if cfg.integration_scheme not in GetIntegrationSchemes():
            raise ParameterError(
                "simulator_config.integration_scheme",
                f"must be one of {', '.join(GetIntegrationSchemes())}",
                cfg.integration_scheme,
            )
        positive("simulator_config.accuracy", cfg.accuracy)
        positive("simulator_config.max_step_size", cfg.max_step_size)
        t0 = finite("simulator_config.start_time", cfg.start_time)
        if not 0.0 <= t0 < self.horizon:
            raise ParameterError(
                "simulator_config.start_time",
                f"must lie in [0, horizon = {self.horizon:g}) (q_d, rho and d are functions of "
                "absolute time; a later start resumes a saved state)",
                cfg.start_time,
            )
        if cfg.target_realtime_rate != 0.0:
            raise ParameterError(
                "simulator_config.target_realtime_rate", "must be 0 (run as fast as possible)", cfg.target_realtime_rate
            )
        if self.trajectory.kind == "task_space":  # the paths on the model; q_d(t0) = initial.q: e1(0) = 0
            self.task_space_paths()
        elif isinstance(law, PPCParams) and law.ppc_term:  # the barrier needs |e1(0)| < ρ(0), by any name
            qd0 = self.trajectory.evaluate(t0, n)[0]
            e1_0 = joint_vector("initial.q", self.initial.q, n) - qd0
            check_initial_error("initial.q", e1_0, bound_rho(self.bound, t0, n))
        return self

    def initial_state(self) -> np.ndarray:
        """The plant's initial state [q (7 + n), v (6 + n)] of ``initial``."""
        ini = self.initial
        return initial_state(ini.q, ini.v, ini.base_pose, ini.base_velocity)

    def task_space_paths(self, plant=None):
        """The task_space paths checked on the model at the initial state (``trajectory.paths``;
        ``ffsm.systems.task_space.resolve_tasks``)."""
        if plant is None:
            plant = build_plant(source=self.model.source())[0]
        return resolve_tasks(self.trajectory, plant, self.robot(), self.initial_state())

    def controller_params(self, kind=None):
        """The parameter dataclass of the scenario's controller kind (validated)."""
        kind = kind or resolve_kind(self.controller.kind)
        if kind.shipped:
            return getattr(self.controller, kind.name)
        p = self.controller.params
        n = self.robot().n
        if p is None or isinstance(p, dict):
            return kind.params_from(p, "controller.params.", n)
        if not isinstance(p, kind.params_type):
            raise ParameterError(
                "controller.params",
                f"must be a {kind.params_type.__name__} (or a mapping of its fields)",
                type(p).__name__,
            )
        return validated(p, "controller.params.", n)

    def to_yaml(self) -> str:
        params = self.controller.params
        if params is None:
            return yaml_dump_typed(self)
        self.controller.params = None
        try:
            raw = yaml_load(data=yaml_dump_typed(self))
        finally:
            self.controller.params = params
        raw.setdefault("controller", {})["params"] = _plain(
            dc.asdict(params) if dc.is_dataclass(params) else dict(params)
        )
        return yaml_dump(raw)


# ---------------------------------------------------------------------- loading


def shipped_scenarios() -> dict[str, Path]:
    return {p.stem: p for p in sorted(SCENARIO_DIR.glob("*.yaml"))}


def resolve(name_or_path: str | Path) -> Path:
    shipped = shipped_scenarios()
    if str(name_or_path) in shipped:
        return shipped[str(name_or_path)]
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    raise ParameterError("scenario", f"unknown scenario name or file; shipped: {', '.join(shipped)}", str(name_or_path))


def _floats(value):
    """YAML 1.1 (Drake's loader) reads 1e-6 as a string: numbers written so become floats,
    inside lists and mappings too."""
    if isinstance(value, str):
        try:
            return float(value) if value.strip().lower() not in ("nan", "inf", "-inf", "+inf", "infinity") else value
        except ValueError:
            return value
    if isinstance(value, list):
        return [_floats(v) for v in value]
    if isinstance(value, dict):
        return {k: _floats(v) for k, v in value.items()}
    return value


def _parse_override(text: str):
    try:
        value = drake_yaml_load(data=f"value: {text}")["value"]  # its parse errors decide
    except Exception:
        return text
    return _floats(value)


def key_path(key: str) -> list[str]:
    """The parts of a dotted scenario key (``controller.proposed.K1``); ParameterError naming
    the first part that is no field (its dotted prefix as the field) otherwise."""
    parts = str(key).split(".")
    t = Scenario
    for i, part in enumerate(parts):
        if parts[:i] == ["controller", "params"]:  # the kind's own fields: checked when it loads them
            return parts
        if not is_dataclass_type(t):
            raise ParameterError(".".join(parts[: i + 1]), f"unknown key ({'.'.join(parts[:i])} has no fields)")
        if part not in dataclass_fields(t):
            raise ParameterError(".".join(parts[: i + 1]), "unknown key; allowed: " + ", ".join(dataclass_fields(t)))
        t = dataclass_fields(t)[part]
        if is_optional(t):
            t = [a for a in typing.get_args(t) if a is not type(None)][0]
    return parts


def apply_overrides(raw: dict, overrides: dict[str, Any]) -> dict:
    """Sets dotted keys (``controller.proposed.K1``) in the raw mapping. String values are
    parsed as YAML (``--set horizon=2`` gives 2.0, ``--set actuators.u_max=null`` None)."""
    for key, value in (overrides or {}).items():
        if isinstance(value, str):
            value = _parse_override(value)
        *path, last = key_path(key)
        node = raw
        for part in path:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]
        node[last] = value
    return raw


def _merge(base: dict, top: dict) -> dict:
    out = dict(base)
    for key, value in top.items():
        out[key] = _merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def load_raw(name_or_path: str | Path, _seen=()) -> dict:
    """The raw mapping of a scenario file, with ``base: NAME`` (a shipped scenario or a
    path the file builds on) merged in below it, and ``name`` defaulting to the file's stem."""
    path = resolve(name_or_path)
    try:
        raw = yaml_load(filename=str(path)) or {}
    except Exception as err:
        raise ParameterError("scenario", f"{path} is not valid YAML: {str(err).splitlines()[0]}") from None
    if not isinstance(raw, dict):
        raise ParameterError("scenario", f"{path} must hold a mapping of fields")
    _resolve_paths(raw, path.parent)  # relative to the scenario file that names them
    if "base" in raw:
        base = raw.pop("base")
        if not isinstance(base, str) or str(base) in _seen:
            raise ParameterError("base", "must name another scenario (no cycles)", base)
        try:
            base_path = resolve(base) if base in shipped_scenarios() else resolve(path.parent / base)
        except ParameterError:
            raise ParameterError("base", "unknown scenario name or file", base) from None
        parent = load_raw(base_path, (*_seen, str(base)))
        parent.pop("name", None)
        parent.pop("description", None)
        raw = _merge(parent, raw)
    raw.setdefault("name", re.sub(r"[^A-Za-z0-9_-]+", "-", path.stem).strip("-") or "custom")
    return raw


def model_config(path: str | Path) -> ModelConfig:
    """The model block of a scenario file (its paths relative to the file), typed and checked
    for unknown keys, without the rest of the scenario (``ffsm check-model SCENARIO``)."""
    raw = load_raw(Path(path) if Path(path).is_file() else path)
    model = raw.get("model") if isinstance(raw.get("model"), dict) else {}
    check_raw("model", model, ModelConfig)
    try:
        return yaml_load_typed(schema=ModelConfig, data=yaml_dump(model))
    except Exception as err:
        raise ParameterError("model", str(err).splitlines()[0]) from None


def load_scenario(name_or_path: str | Path = "healthy-proposed", overrides: dict[str, Any] | None = None) -> Scenario:
    """Loads and validates a scenario.

    Parameters
    ----------
    name_or_path : str or Path
        A shipped scenario's name (``ffsm list``) or a YAML file; a file may start from another
        with ``base:``.
    overrides : dict, optional
        Dotted keys to values, applied before validation as ``ffsm run --set`` applies them
        (``{"horizon": 2.0, "controller.proposed.gamma1": 1.2}``); a string value is read as YAML.

    Returns
    -------
    Scenario
        The validated scenario (dataclasses; every field the docs list in *Scenario fields*).

    Raises
    ------
    ParameterError
        For an unknown key, a wrong type or a value a rule refuses: one line naming the field.
    """
    raw = load_raw(name_or_path)
    apply_overrides(raw, overrides or {})
    return scenario_from_dict(raw)


def _plain(value):
    """numpy scalars and arrays as Python numbers and lists, keys as strings (for yaml_dump)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def _resolve_paths(raw: dict, folder: Path) -> None:
    """The relative file paths of ``raw`` (trajectory.file, model.url when it is a path, the
    folders of model.packages) made absolute, relative to ``folder``."""

    def absolute(p):
        return str((folder / p).resolve()) if isinstance(p, str) and p and not Path(p).is_absolute() else p

    traj = raw.get("trajectory")
    if isinstance(traj, dict) and isinstance(traj.get("file"), str):
        raw["trajectory"] = traj = {**traj, "file": absolute(traj["file"])}
    if isinstance(traj, dict) and isinstance(traj.get("paths"), list):  # task_space: each path's file
        raw["trajectory"] = {
            **traj,
            "paths": [
                {**p, "file": absolute(p["file"])} if isinstance(p, dict) and isinstance(p.get("file"), str) else p
                for p in traj["paths"]
            ],
        }
    model = raw.get("model")
    if isinstance(model, dict):
        model = dict(model)
        if isinstance(model.get("url"), str) and not is_url(model["url"]):
            model["url"] = absolute(model["url"])
        if isinstance(model.get("packages"), dict):
            model["packages"] = {k: absolute(v) for k, v in model["packages"].items()}
        if isinstance(model.get("arms"), list):
            model["arms"] = [
                {**a, "url": absolute(a["url"])}
                if isinstance(a, dict) and isinstance(a.get("url"), str) and not is_url(a["url"])
                else a
                for a in model["arms"]
            ]
        raw["model"] = model


def _robot_of(raw: dict) -> RobotModel | None:
    """The raw scenario's model, when its model block is well formed (else the schema check
    that follows says what is wrong)."""
    model = raw.get("model") if isinstance(raw.get("model"), dict) else {}
    if any(k in model for k in ("bus", "arms", "lock", "strict")):
        try:
            check_raw("model", model, ModelConfig)
            config = yaml_load_typed(schema=ModelConfig, data=yaml_dump(model))
        except Exception:
            return None
        return load_robot(source=config.source())
    url, packages = model.get("url", MODEL_URL), model.get("packages") or {}
    if not isinstance(packages, dict) or not all(
        isinstance(k, str) and isinstance(v, str) for k, v in packages.items()
    ):
        raise ParameterError(
            "model.packages",
            "must be a mapping of package name to folder, e.g. "
            "{meshes: ./meshes} (--set 'model.packages={meshes: ./meshes}')",
            packages,
        )
    if not isinstance(url, str):
        return None
    return load_robot(url, packages)


def _initial_q_source(raw: dict, start_on_trajectory: bool, t0) -> str | None:
    """Where ``initial.q`` comes from when the scenario does not give it (None: it does)."""
    if isinstance(raw.get("initial"), dict) and "q" in raw["initial"]:
        return None
    if start_on_trajectory:
        return (
            f"initial.q is not in the scenario: it defaults to q_d at the start time t = {float(t0):g} s (this "
            "robot is not the paper's arm)"
        )
    return (
        "initial.q is not in the scenario: it defaults to Section 4's q(0) = [0, pi/3, 0, pi/4, pi/4, 0, pi/6] "
        "rad of the paper's arm; give initial.q"
    )


def scenario_from_dict(raw: dict) -> Scenario:
    """A validated Scenario from a raw mapping (a loaded file with its overrides): relative
    paths made absolute (relative to this directory), ``actuators.u_max: model`` read from the
    model file, per-joint fields made one entry per joint of the model with the defaults of
    its robot (``ffsm.diagrams.per_joint``), the schema checked, the typed load."""
    raw = copy.deepcopy(dict(raw))
    _resolve_paths(raw, Path.cwd())  # from --set or a sweep: relative to this directory
    controller = raw.get("controller")
    kind_name = controller.get("kind", "proposed") if isinstance(controller, dict) else "proposed"
    robot = _robot_of(raw)
    n = None if robot is None else robot.n
    actuators = raw.get("actuators")
    if isinstance(actuators, dict) and isinstance(actuators.get("u_max"), str):
        if actuators["u_max"] != "model":
            raise ParameterError(
                "actuators.u_max",
                "must be numbers (N·m, N; one per joint, or one for every "
                "joint), null (healthy) or model (the model file's effort limits)",
                actuators["u_max"],
            )
        if robot is not None:
            raw["actuators"] = {**actuators, "u_max": model_effort_limits(robot)}
    start_on_trajectory = False
    if n is not None and isinstance(kind_name, str):
        kind = resolve_kind(kind_name)
        if not kind.shipped and isinstance(controller, dict) and controller.get("params") is None:
            controller["params"] = {}
        if kind.shipped or isinstance(controller.get("params"), dict):
            start_on_trajectory = per_joint.prepare(
                raw,
                Scenario,
                n,
                kind.name if kind.shipped else "params",
                None if kind.shipped else kind.params_type,
                paper=per_joint.is_paper_arm(robot),
                model=robot.url,
            )
        if not kind.shipped and controller.get("params") == {}:
            controller["params"] = None
    params = None
    if isinstance(controller, dict) and "params" in controller:  # typed by the kind, loaded in validate
        params = controller.pop("params")
        if params is not None and not isinstance(params, dict):
            raise ParameterError("controller.params", "must be a mapping of the kind's parameters", params)
    check_raw("", raw, Scenario)
    try:
        scenario = yaml_load_typed(schema=Scenario, data=yaml_dump(raw))
    except Exception as err:  # the walk above should have caught it; keep one line anyway
        raise ParameterError("scenario", str(err).splitlines()[0]) from None
    scenario.controller.params = params
    t0 = scenario.simulator_config.start_time
    if start_on_trajectory:  # a robot other than the paper's arm without initial.q: at rest on its trajectory
        scenario.trajectory.validate("trajectory.", n=n)
        q0 = scenario.trajectory.evaluate(float(t0), n)[0]
        scenario.initial.q = [float(v) for v in q0]
    try:
        return scenario.validate()
    except ParameterError as err:
        source = _initial_q_source(raw, start_on_trajectory, t0) if err.field == "initial.q" else None
        if source is None:
            raise
        raise ParameterError("initial.q", f"{str(err)[len('initial.q: ') :]}; {source}") from None


def tighter(overrides: dict, accuracy: float) -> dict:
    """``overrides`` for the accuracy twin of a run whose accuracy is ``accuracy``: the same
    run at 10× tighter integrator accuracy (``reproduce --check-accuracy``, ``bench --check-accuracy``)."""
    return {**overrides, "simulator_config.accuracy": repr(float(f"{accuracy / 10:.6g}"))}
