"""Sweep specs: which cases a study runs (``ffsm sweep SPEC.yaml``).

A spec is YAML with these keys (every one optional but at least one case results)::

    scenario: saturated-proposed           # the base when a variant names none: a shipped
                                           # scenario's name, or a YAML path relative to the spec file
    description: "..."
    overrides: {horizon: 5.0}               # dotted keys applied to every case, as --set
    variants:                               # named cases of their own
      proposed: {scenario: saturated-proposed}
      afsmtc:   {scenario: saturated-proposed, controller.proposed.ppc_term: false}
    grid:                                   # cartesian product, combined with every variant
      disturbance.scale: [0.5, 1.0, 2.0]
    random:                                 # Monte Carlo, combined with every variant x grid point
      n: 20
      seed: 1
      fields:
        model.nominal_mass_scale: {uniform: [0.8, 1.0]}
        initial.q: {offset: {normal: {std: 0.01}, clip: 0.02}}
    metrics: [max_abs_z_after_1s, time_outside_s, IAE]   # what the plots show
    analysis: grid                          # a built-in analysis -> analysis.md (diagrams/sweeps/analysis.py)

Distributions: ``uniform: [lo, hi]``, ``loguniform: [lo, hi]`` (0 < lo < hi),
``normal: {mean, std, low, high}`` (``low``/``high`` optional: truncated by redrawing),
``choice: [v1, v2, ...]``, and ``offset: {<distribution>, clip: c}`` for a vector field: one
draw per entry added to the case's base value, each clipped to [−c, c] when ``clip`` is given.

Draw k is the same numbers in every variant and grid point (common random numbers: the
variants are compared on the same perturbed cases), drawn from ``numpy.random.default_rng(seed)``
field by field in the order written. A spec whose own fields are wrong raises
:class:`ParameterError` naming the field; a draw that makes a case invalid (e.g. an initial
error outside ρ(0)) becomes a failed case with the validation message.
Each case's id is a hash of its resolved scenario (name and description left out), so the
same case is the same folder in every sweep.
"""

import copy
import dataclasses as dc
import hashlib
import itertools
import math
from pathlib import Path

import numpy as np

from ffsm.diagrams.metrics import PER_JOINT_METRICS, SCALAR_METRICS, is_metric_name
from ffsm.diagrams.scenario import (
    CONTROLLER_KINDS,
    Scenario,
    _plain,
    apply_overrides,
    key_path,
    load_raw,
    resolve,
    scenario_from_dict,
    shipped_scenarios,
)
from ffsm.diagrams.sweeps.analysis import ANALYSES
from ffsm.diagrams.yamlio import yaml_dump, yaml_load
from ffsm.models.plant import MODEL_URL
from ffsm.systems.params import ParameterError
from ffsm.systems.registry import kind_source_hash

STUDY_DIR = Path(__file__).resolve().parent.parent / "studies"
SPEC_KEYS = ("scenario", "description", "overrides", "variants", "grid", "random", "metrics", "analysis")
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "choice")
DEFAULT_METRICS = ["max_abs_z_after_1s", "time_outside_s", "IAE", "settling_time_s"]


@dc.dataclass
class Case:
    """One run of a sweep: ``variant``, the dotted overrides that make it (on top of
    ``scenario``), the varied values by dotted key, and the resolved scenario (or the
    validation message that made it invalid)."""

    variant: str
    scenario: str
    overrides: dict
    varied: dict
    draw: int | None = None
    resolved: Scenario | None = None
    invalid: str | None = None
    id: str = ""


@dc.dataclass
class SweepSpec:
    scenario: str = "healthy-proposed"
    description: str = ""
    overrides: dict = dc.field(default_factory=dict)
    variants: dict = dc.field(default_factory=dict)
    grid: dict = dc.field(default_factory=dict)
    random: dict | None = None
    metrics: list = dc.field(default_factory=lambda: list(DEFAULT_METRICS))
    analysis: str | None = None
    source: str = ""

    def to_yaml(self) -> str:
        data = {k: getattr(self, k) for k in SPEC_KEYS if getattr(self, k) not in (None, {}, "")}
        return yaml_dump(_plain(data))

    def varied_keys(self) -> list[str]:
        """Dotted keys of the summary's varied columns (a vector offset as ``key.offset``)."""
        rnd = self.random["fields"] if self.random else {}
        return list(self.grid) + [k + ".offset" if "offset" in d else k for k, d in rnd.items()]


# ---------------------------------------------------------------------- loading


def shipped_studies() -> dict[str, Path]:
    return {p.stem: p for p in sorted(STUDY_DIR.glob("*.yaml"))}


def load_spec(name_or_path) -> SweepSpec:
    """Reads and checks a spec (a shipped study name or a YAML path)."""
    studies = shipped_studies()
    path = studies.get(str(name_or_path)) or Path(name_or_path)
    if not (path.suffix in (".yaml", ".yml") and path.is_file()):
        raise ParameterError("spec", f"unknown study name or file; shipped: {', '.join(studies)}", str(name_or_path))
    try:
        raw = yaml_load(filename=str(path))
    except Exception as err:
        raise ParameterError("spec", f"{path} is not valid YAML: {str(err).splitlines()[0]}") from None
    spec = spec_from_dict(raw, folder=path.parent)
    spec.source = str(path)
    return spec


def spec_from_dict(raw, folder=None) -> SweepSpec:
    """A checked spec from a mapping; its ``scenario:`` paths are relative to ``folder`` (the spec
    file's folder, as ``load_spec`` gives it; None: the working directory)."""
    if not isinstance(raw, dict):
        raise ParameterError("spec", "must be a mapping with keys " + ", ".join(SPEC_KEYS))
    for key in raw:
        if key not in SPEC_KEYS:
            raise ParameterError(str(key), "unknown key; allowed: " + ", ".join(SPEC_KEYS))
    spec = SweepSpec()
    if "scenario" in raw:
        spec.scenario = _scenario_name("scenario", raw["scenario"], folder)
    spec.description = raw.get("description") or ""
    spec.overrides = _mapping("overrides", raw.get("overrides"))
    for key in spec.overrides:
        _check_key(f"overrides.{key}", key)
    variants = _mapping("variants", raw.get("variants"))
    for name, body in variants.items():
        if not isinstance(name, str) or not name.replace("-", "").replace("_", "").isalnum():
            raise ParameterError(f"variants.{name}", "variant names must be letters, digits, '-' or '_'")
        body = dict(_mapping(f"variants.{name}", body))
        if "scenario" in body:
            body["scenario"] = _scenario_name(f"variants.{name}.scenario", body["scenario"], folder)
        for key in body:
            if key != "scenario":
                _check_key(f"variants.{name}.{key}", key)
        spec.variants[name] = body
    grid = _mapping("grid", raw.get("grid"))
    for key, values in grid.items():
        _check_key(f"grid.{key}", key)
        if not isinstance(values, list) or not values:
            raise ParameterError(f"grid.{key}", "must be a non-empty list of values", values)
    spec.grid = grid
    if raw.get("random") is not None:
        spec.random = _random("random", raw["random"])
    if "metrics" in raw:
        m = raw["metrics"]
        if not isinstance(m, list) or not m or not all(isinstance(v, str) for v in m):
            raise ParameterError("metrics", "must be a non-empty list of metric names (metrics.json keys)", m)
        for name in m:
            if not is_metric_name(name):
                raise ParameterError(
                    "metrics",
                    f"unknown metric {name!r}; allowed: "
                    + ", ".join(SCALAR_METRICS + PER_JOINT_METRICS)
                    + " (a per-joint one also as name_j1..name_j<n> or name_max), "
                    "simulator.<key>, invariants.<key>, task_space.<key>",
                    m,
                )
        spec.metrics = m
    if raw.get("analysis") is not None:
        if raw["analysis"] not in ANALYSES:
            raise ParameterError("analysis", f"must be one of {', '.join(ANALYSES)}", raw["analysis"])
        spec.analysis = raw["analysis"]
    return spec


def _mapping(field, value) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ParameterError(field, "must be a mapping", value)
    return dict(value)


def _scenario_name(field, value, folder=None) -> str:
    """A shipped scenario's name, or a YAML path made absolute: relative to ``folder`` (the spec
    file's), as a scenario's ``model.url`` is relative to its file."""
    if not isinstance(value, str):
        raise ParameterError(field, "must be a shipped scenario name or a YAML path", value)
    if value in shipped_scenarios():
        return str(resolve(value))
    path = Path(value)
    if folder is not None and not path.is_absolute():
        path = Path(folder) / path
    try:
        return str(resolve(path).resolve())
    except ParameterError as err:
        hint = ""
        if folder is not None and not Path(value).is_absolute() and Path(value).is_file():
            hint = (
                f"; a path is relative to the spec file's folder {Path(folder).resolve()} (the working "
                f"directory has {value}: write the path from the spec file)"
            )
        raise ParameterError(field, str(err).split(": ", 1)[1] + hint) from None


def _check_key(field, key) -> None:
    """A dotted scenario key that exists (``controller.proposed.gamma1``)."""
    try:
        key_path(key)
    except ParameterError as err:
        raise ParameterError(field, f"unknown scenario key '{err.field}'") from None


def _number(field, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(field, "must be a finite number", value)
    return float(value)


def _distribution(field, body, *, allow_offset=True) -> dict:
    if not isinstance(body, dict) or len(body) != 1:
        raise ParameterError(
            field,
            "must be one of {uniform: [lo, hi]}, {loguniform: [lo, hi]}, "
            "{normal: {mean, std, low, high}}, {choice: [...]}, {offset: {...}}",
            body,
        )
    (kind,) = body
    if kind == "offset":
        if not allow_offset:
            raise ParameterError(field, "offset cannot be nested")
        inner = body["offset"]
        if not isinstance(inner, dict):
            raise ParameterError(field + ".offset", "must be a mapping {<distribution>, clip: c}", inner)
        clip = inner.get("clip")
        if clip is not None and _number(field + ".offset.clip", clip) <= 0:
            raise ParameterError(field + ".offset.clip", "must be > 0", clip)
        rest = {k: v for k, v in inner.items() if k != "clip"}
        if len(rest) != 1:
            raise ParameterError(field + ".offset", "must hold exactly one distribution besides clip", inner)
        return {
            "offset": _distribution(field + ".offset", rest, allow_offset=False),
            "clip": None if clip is None else float(clip),
        }
    if kind not in DISTRIBUTIONS:
        raise ParameterError(field, f"unknown distribution '{kind}'; allowed: {', '.join(DISTRIBUTIONS)}, offset")
    arg = body[kind]
    f = f"{field}.{kind}"
    if kind in ("uniform", "loguniform"):
        if not isinstance(arg, list) or len(arg) != 2:
            raise ParameterError(f, "must be [lo, hi]", arg)
        lo, hi = _number(f, arg[0]), _number(f, arg[1])
        if not lo < hi:
            raise ParameterError(f, "must have lo < hi", arg)
        if kind == "loguniform" and lo <= 0:
            raise ParameterError(f, "must have 0 < lo < hi", arg)
        return {kind: [lo, hi]}
    if kind == "normal":
        if not isinstance(arg, dict) or "std" not in arg or set(arg) - {"mean", "std", "low", "high"}:
            raise ParameterError(f, "must be {std: s} with optional mean, low, high", arg)
        out = {"mean": _number(f + ".mean", arg.get("mean", 0.0)), "std": _number(f + ".std", arg["std"])}
        if out["std"] <= 0:
            raise ParameterError(f + ".std", "must be > 0", arg["std"])
        for bound in ("low", "high"):
            if arg.get(bound) is not None:
                out[bound] = _number(f"{f}.{bound}", arg[bound])
        if out.get("low", -math.inf) >= out.get("high", math.inf):
            raise ParameterError(f, "must have low < high", arg)
        return {"normal": out}
    if not isinstance(arg, list) or not arg:
        raise ParameterError(f, "must be a non-empty list of values", arg)
    return {"choice": list(arg)}


def _random(field, raw) -> dict:
    if not isinstance(raw, dict) or set(raw) - {"n", "seed", "fields"}:
        raise ParameterError(field, "must be a mapping with keys n, seed, fields", raw)
    n = raw.get("n")
    if isinstance(n, bool) or not isinstance(n, int) or n <= 0:
        raise ParameterError(field + ".n", "must be an integer > 0", n)
    seed = raw.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError(field + ".seed", "must be an integer >= 0", seed)
    fields = raw.get("fields")
    if not isinstance(fields, dict) or not fields:
        raise ParameterError(field + ".fields", "must be a non-empty mapping of dotted key -> distribution", fields)
    out = {}
    for key, body in fields.items():
        _check_key(f"{field}.fields.{key}", key)
        out[key] = _distribution(f"{field}.fields.{key}", body)
    return {"n": n, "seed": seed, "fields": out}


# ---------------------------------------------------------------------- draws


def _draw_one(rng, dist, size=None):
    (kind,) = dist
    arg = dist[kind]
    if kind == "uniform":
        return rng.uniform(arg[0], arg[1], size)
    if kind == "loguniform":
        return np.exp(rng.uniform(math.log(arg[0]), math.log(arg[1]), size))
    if kind == "choice":
        idx = rng.integers(len(arg), size=size)
        return [arg[i] for i in np.atleast_1d(idx)] if size is not None else arg[int(idx)]
    lo, hi = arg.get("low", -math.inf), arg.get("high", math.inf)
    n = 1 if size is None else size
    out = np.empty(n)
    for i in range(n):  # truncated normal by redrawing (bounded: 10,000 tries)
        for _ in range(10000):
            v = rng.normal(arg["mean"], arg["std"])
            if lo <= v <= hi:
                break
        else:
            raise ParameterError("random.fields", f"normal truncated to [{lo}, {hi}] could not be sampled")
        out[i] = v
    return out if size is not None else float(out[0])


def draws(random: dict, lengths: dict | None = None) -> list[dict]:
    """The n draws: for each, {key: value} (scalar) or {key: ("offset", array)} (vector), a
    vector offset with one entry per entry of its field (``lengths``: key -> length; 7 when
    not given). The scalars of a draw come first in the stream, then the vector offsets in
    the order written, so that equal lengths give equal numbers (common random numbers)."""
    rng = np.random.default_rng(random["seed"])
    lengths = lengths or {}
    out = []
    for _ in range(random["n"]):
        d = {}
        for key, dist in random["fields"].items():
            if "offset" in dist:
                d[key] = ("offset", dist)
            else:
                v = _draw_one(rng, dist)
                d[key] = v.item() if isinstance(v, np.generic) else v
        for key, v in list(d.items()):
            if isinstance(v, tuple):
                dist = v[1]
                off = np.asarray(_draw_one(rng, dist["offset"], lengths.get(key, 7)), float)
                if dist["clip"] is not None:
                    off = np.clip(off, -dist["clip"], dist["clip"])
                d[key] = ("offset", off)
        out.append(d)
    return out


def _value(scenario: Scenario, key: str):
    """The value of dotted ``key`` in a resolved scenario (the field's own, per joint resolved)."""
    obj = scenario
    for part in key.split("."):
        obj = getattr(obj, part) if not isinstance(obj, dict) else obj[part]
    return obj


def _offset_lengths(spec: SweepSpec, base: Scenario) -> dict:
    """key -> length of each vector field an offset draws for; a spec error (naming the
    field) for an offset on a field that is no list of numbers."""
    out = {}
    for key, dist in (spec.random or {}).get("fields", {}).items():
        if "offset" not in dist:
            continue
        value = _value(base, key)
        if (
            not isinstance(value, (list, tuple))
            or not value
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
        ):
            raise ParameterError(
                f"random.fields.{key}",
                "offset draws one number per entry of a vector field; "
                f"{key} is {type(value).__name__ if not isinstance(value, list) else 'a matrix'} "
                "(use a distribution of its own)",
                value,
            )
        out[key] = len(value)
    return out


# ---------------------------------------------------------------------- expansion


def _base_raw(scenario: str, overrides: dict) -> dict:
    return apply_overrides(load_raw(scenario), dict(overrides))


def case_id(scenario: Scenario) -> str:
    """Hash of the resolved scenario without its name and description and without the gain
    blocks of the controller kinds it does not run (they cannot change the case); for a kind
    that is not one of the shipped three, with the bytes of the file that defines it, so that
    an edited controller makes new cases instead of reusing the old one's; for a model other
    than the paper's, with the bytes of its file likewise. Left out as well: what changes no
    result (the replay's end effectors), and an empty ``model.packages``; a bound whose ρ0,
    ρ∞ or l0 is the same for every joint is hashed as that one number (the form of the ids
    made before the bound could be per joint)."""
    s = copy.deepcopy(scenario)
    s.name, s.description = "case", ""
    raw = yaml_load(data=s.to_yaml())
    model = raw.get("model", {})
    model.pop("end_effectors", None)
    if not model.get("packages"):
        model.pop("packages", None)
    if model.get("url", MODEL_URL) != MODEL_URL or scenario.robot().composed:  # the arm files' bytes too
        model["file_sha256"] = scenario.robot().file_sha256
    for key, values in list(raw.get("bound", {}).items()):
        if isinstance(values, list) and values and all(v == values[0] for v in values):
            raw["bound"][key] = values[0]
    for kind in CONTROLLER_KINDS:
        if kind != raw["controller"]["kind"]:
            raw["controller"].pop(kind, None)
    if raw["controller"]["kind"] not in CONTROLLER_KINDS:
        raw["controller"]["kind_source"] = kind_source_hash(raw["controller"]["kind"])
    traj = raw.get("trajectory", {})
    kind = traj.get("kind", "exponential")
    for key in UNUSED_TRAJECTORY_FIELDS[kind]:
        traj.pop(key, None)
    if kind == "file":  # the samples, not where they are kept
        traj["file"] = hashlib.sha256(Path(scenario.trajectory.file).read_bytes()).hexdigest()
    for path, given in zip(traj.get("paths", []) if kind == "task_space" else [], scenario.trajectory.paths):
        if given.file:  # a task_space path's samples, likewise
            path["file"] = hashlib.sha256(Path(given.file).read_bytes()).hexdigest()
    return hashlib.sha256(yaml_dump(raw).encode()).hexdigest()[:12]


#: per trajectory kind, the fields it does not read (left out of a case id; the exponential
#: kind's id is the one it had before the other kinds existed)
TASK_SPACE_FIELDS = (
    "null_space",
    "paths",
    "damping",
    "gain",
    "tolerance",
    "plan_period",
    "min_singular_value",
    "path_tolerance",
)
UNUSED_TRAJECTORY_FIELDS = {
    "exponential": ("kind", "times", "positions", "file", "end_velocity") + TASK_SPACE_FIELDS,
    "waypoints": ("offset", "rate", "amplitude", "file") + TASK_SPACE_FIELDS,
    "file": ("offset", "rate", "amplitude", "times", "positions") + TASK_SPACE_FIELDS,
    "task_space": ("offset", "rate", "amplitude", "times", "positions", "file", "end_velocity"),
}


def expand(spec: SweepSpec) -> list[Case]:
    """Every case of ``spec``, in order variant × grid point × draw. Raises ParameterError
    when a variant or a grid point (without draws) is itself invalid: that is a bad spec."""
    variants = spec.variants or {"base": {}}
    keys = list(spec.grid)
    points = [dict(zip(keys, combo)) for combo in itertools.product(*(spec.grid[k] for k in keys))] or [{}]
    drawn_for = {}  # offset lengths -> the draws (variants of equal lengths share them)
    cases = []
    for vname, body in variants.items():
        scen = body.get("scenario", spec.scenario)
        vover = {k: v for k, v in body.items() if k != "scenario"}
        for point in points:
            overrides = {**spec.overrides, **vover, **point}
            try:
                base = scenario_from_dict(_base_raw(scen, overrides))
            except ParameterError as err:
                where = f"variants.{vname}" if not point else f"grid {point}"
                raise ParameterError(where, f"makes an invalid scenario: {err}") from None
            if spec.random:
                lengths = _offset_lengths(spec, base)
                key = tuple(sorted(lengths.items()))
                if key not in drawn_for:
                    drawn_for[key] = draws(spec.random, lengths)
                drawn = drawn_for[key]
            else:
                drawn = [None]
            for k, d in enumerate(drawn):
                case = Case(vname, scen, dict(overrides), dict(point))
                if d is None:
                    case.resolved = base
                else:
                    case.draw = k
                    raw = _base_raw(scen, overrides)
                    extra = {}
                    for key, v in d.items():
                        if isinstance(v, tuple):
                            basev = np.asarray(_value(base, key), float)
                            case.varied[f"{key}.offset"] = v[1].tolist()
                            v = (basev + v[1]).tolist()
                        else:
                            case.varied[key] = v
                        extra[key] = v
                    case.overrides.update(extra)
                    try:
                        case.resolved = scenario_from_dict(apply_overrides(raw, extra))
                    except ParameterError as err:
                        case.invalid = str(err)
                if case.resolved is not None:
                    case.resolved.name = f"{vname}"
                    case.id = case_id(case.resolved)
                else:
                    case.id = (
                        "invalid-"
                        + hashlib.sha256(yaml_dump(_plain({"s": scen, "o": case.overrides})).encode()).hexdigest()[:12]
                    )
                cases.append(case)
    if not cases:
        raise ParameterError("spec", "has no cases")
    _check_joint_metrics(spec, cases)
    return cases


def _check_joint_metrics(spec: SweepSpec, cases: list) -> None:
    """A per-joint metric's column name_j<k> names a joint of some model of the spec."""
    most = max((c.resolved.robot().n for c in cases if c.resolved is not None), default=None)
    for name in spec.metrics:
        base, _, suffix = name.rpartition("_")
        if (
            most is not None
            and base in PER_JOINT_METRICS
            and suffix[:1] == "j"
            and suffix[1:].isdigit()
            and int(suffix[1:]) > most
        ):
            raise ParameterError(
                "metrics", f"unknown metric {name!r}: the spec's models have at most {most} joints", spec.metrics
            )


def varied_keys(spec: SweepSpec) -> list[str]:
    """``spec.varied_keys()``."""
    return spec.varied_keys()


def describe(spec: SweepSpec) -> str:
    nv = max(len(spec.variants), 1)
    ng = int(np.prod([len(v) for v in spec.grid.values()])) if spec.grid else 1
    nr = spec.random["n"] if spec.random else 1
    return f"{nv} variant(s) x {ng} grid point(s) x {nr} draw(s) = {nv * ng * nr} cases"
