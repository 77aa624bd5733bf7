"""Per-joint fields of a scenario: the one-number form, the paper's 7-joint defaults, and what a
model of another number of joints must give.

Every field with one entry per joint (the dataclass fields whose metadata says so,
``ffsm.systems.params.PER_JOINT``) may be written as one number, which stands for every joint
(for an n×K field such as the disturbance's amplitudes: one row for every joint; for a
waypoint: one number for every joint). The raw scenario is expanded to n entries before it is
loaded, so a loaded scenario holds n entries in each.

The defaults of these fields are the paper's, for its 7 joints. They apply to a model of 7
joints. For a model of any other n, a per-joint field that the scenario does not give is:

* **required** where no value can be argued for every robot: the trajectory's ``offset`` and
  ``amplitude`` (exponential kind), and the gains of the controller that runs (the proposed
  controller's ``K1``, ``K2``, ``Gamma4``; FTSMC's ``alpha1``, ``beta1``; ANFTSMC's ``Ka``,
  ``Kb``; a user kind's per-joint fields whose default does not have n entries);
* **defaulted**, each default argued: ``initial.q`` = q_d at the start time (the arm starts at
  rest on its trajectory: |e1(0)| = 0 < ρ(0), the PPC premise, whatever ρ0); ``initial.v`` = 0
  (at rest, as the paper starts); the disturbance **off** (the paper's d(t) is a torque on each
  of its 7 joints; give ``disturbance.amplitude`` and ``frequency`` to have one);
  ``actuators.u_max`` null (healthy, as every model's default); the proposed controller's
  ``Omega_init`` = 0 (the paper's Ω(0) = 0); the bound's ρ0, ρ∞, l0 keep their one-number
  defaults 0.15, 5e-6, 2.5 for every joint (rad, or m on a prismatic joint; 1/s).
"""

import dataclasses as dc
import functools

from ffsm.systems.params import ParameterError, dataclass_fields, per_joint_fields

PAPER_N = 7
#: per-joint fields a model of another n may leave out, and the value they then take (the
#: module docstring argues each; initial.q, the trajectory's start, is resolved after loading)
OTHER_MODEL_DEFAULTS = {"initial.v": 0.0, "controller.proposed.Omega_init": 0.0}
REQUIRED_UNLESS = {"trajectory.offset": ("trajectory.kind", "exponential"),
                   "trajectory.amplitude": ("trajectory.kind", "exponential")}


def _get(raw: dict, key: str):
    node = raw
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return _MISSING
        node = node[part]
    return node


def _set(raw: dict, key: str, value) -> None:
    """Sets dotted ``key``; a node on the way that is no mapping is left for the schema check."""
    *path, last = key.split(".")
    node = raw
    for part in path:
        if part not in node or node[part] is None:
            node[part] = {}
        if not isinstance(node[part], dict):
            return
        node = node[part]
    node[last] = value


_MISSING = object()


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def expand(value, form: str, n: int):
    """The one-number form of a per-joint value, made n entries (other values unchanged)."""
    if form == "vector":
        if _is_number(value):
            return [value] * n
        if isinstance(value, list) and len(value) == 1 and _is_number(value[0]) and n != 1:
            return value * n
    elif form == "rows":
        if isinstance(value, list) and value and all(_is_number(v) for v in value):
            return [list(value) for _ in range(n)]
        if isinstance(value, list) and len(value) == 1 and isinstance(value[0], list) and n != 1:
            return [list(value[0]) for _ in range(n)]
    elif form == "columns" and isinstance(value, list):
        return [expand(v, "vector", n) for v in value]
    return value


def fields(schema, prefix: str = "") -> dict[str, str]:
    """Dotted key -> form of every per-joint field of dataclass ``schema`` and its nested ones
    (the controller blocks included)."""
    return dict(_fields(schema, prefix))


@functools.lru_cache(maxsize=256)
def _fields(schema, prefix: str) -> dict[str, str]:
    """``fields``, computed once per dataclass (its fields and their types do not change)."""
    out = {prefix + name: form for name, form in per_joint_fields(schema).items()}
    hints = dataclass_fields(schema)   # the type hints, cached per class
    for f in dc.fields(schema):
        t = hints.get(f.name)
        if isinstance(t, type) and dc.is_dataclass(t):
            out.update(_fields(t, f"{prefix}{f.name}."))
    return out


def _default(schema, key: str):
    """The default of dotted ``key`` in a default ``schema`` instance."""
    obj = schema()
    for part in key.split("."):
        obj = getattr(obj, part)
    return obj


def prepare(raw: dict, schema, n: int, kind: str, kind_params=None) -> bool:
    """Makes every per-joint field of ``raw`` (a scenario mapping, changed in place) n entries,
    with the defaults for a model of n != 7 joints (module docstring); a missing required field
    is a ParameterError naming it. ``kind`` is the controller kind that runs (``kind_params``
    its Params dataclass when it is not a shipped one). Returns True when ``initial.q`` is to
    start on the trajectory (it is resolved once the trajectory is loaded)."""
    per = fields(schema)
    active = {k for k in per if not k.startswith("controller.") or k.startswith(f"controller.{kind}.")}
    if kind_params is not None:
        per.update({f"controller.params.{k}": v for k, v in fields(kind_params).items()})
    other = n != PAPER_N
    start_on_trajectory = other and _get(raw, "initial.q") is _MISSING
    if other and _get(raw, "disturbance.amplitude") is _MISSING:
        if _get(raw, "disturbance.enabled") is True:
            raise ParameterError("disturbance.amplitude", f"must be given for a model of {n} joints when the "
                                 "disturbance is enabled (one row of amplitudes for every joint, or one per joint)")
        _set(raw, "disturbance.enabled", False)
        _set(raw, "disturbance.amplitude", [[0.0]])
        _set(raw, "disturbance.frequency", [[0.0]])
    for key, form in per.items():
        value = _get(raw, key)
        if value is _MISSING and (key == "initial.q" and start_on_trajectory
                                  or key not in active and not key.startswith("controller.params.")):
            continue   # resolved after loading; or another controller kind's gain (not used)
        if value is _MISSING:
            default = _schema_default(schema, kind_params, key)
            if default is None or not isinstance(default, list):
                continue
            if len(default) == n or len(default) == 1:       # the paper's 7 entries, or one for every joint
                if len(default) == 1:
                    _set(raw, key, expand(default, form, n))
                continue
            if key in OTHER_MODEL_DEFAULTS:
                _set(raw, key, expand(OTHER_MODEL_DEFAULTS[key], form, n))
                continue
            if key == "trajectory.positions" or key.startswith("disturbance.") or key in REQUIRED_UNLESS and \
                    _get(raw, REQUIRED_UNLESS[key][0]) not in (_MISSING, REQUIRED_UNLESS[key][1]):
                continue   # waypoints: given with the kind; the disturbance: handled above; another kind
            raise ParameterError(key, f"must be given for a model of {n} joints (the default has {len(default)} "
                                 "entries, for the paper's 7-joint arm); one number stands for every joint")
        elif value is not None:
            _set(raw, key, expand(value, form, n))
    return start_on_trajectory


def _schema_default(schema, kind_params, key):
    if key.startswith("controller.params."):
        return _default(kind_params, key[len("controller.params."):]) if kind_params is not None else None
    return _default(schema, key)
