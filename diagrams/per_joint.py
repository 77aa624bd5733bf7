"""Per-joint fields of a scenario: the one-number form, the paper's defaults, and what any
other robot must give.

Every field with one entry per joint (the dataclass fields whose metadata says so,
``ffsm.systems.params.PER_JOINT``) may be written in a short form that stands for every joint:
one number for a vector field (``K1: 1.5``); one row for an n×K field (the trajectory's and the
disturbance's amplitudes: ``amplitude: [0.1, 0.0, 0.0]``; one number is no row); one number per
waypoint for ``trajectory.positions``. The raw scenario is expanded to n entries before it is
loaded, so a loaded scenario holds n entries in each.

The defaults of these fields are the paper's, for its arm. They apply to **the paper's arm
only**, recognised by its file: a model whose file has the bytes (sha256) of the shipped
``models/space_manipulator.urdf`` (:func:`is_paper_arm`; a copy of it anywhere counts, an edited
copy does not, nor does a URL that names another file). Any other robot, whatever its n (7
included), gets these rules for a per-joint field that the scenario does not give:

* **required** where no value can be argued for every robot: the trajectory's ``offset`` and
  ``amplitude`` (exponential kind), and the gains of the controller that runs (the proposed
  controller's ``K1``, ``K2``, ``Gamma4``; FTSMC's ``alpha1``, ``beta1``; ANFTSMC's ``Ka``,
  ``Kb``; a user kind's per-joint fields whose default has more than one entry); the
  disturbance's ``amplitude`` and ``frequency`` when it is enabled or one of them is given
  (the disturbance is off when neither is given). Every missing field is
  named in one message, with a YAML snippet to write (:func:`missing_fields_error`);
* **defaulted**, each default argued: ``initial.q`` = q_d at the start time (the arm starts at
  rest on its trajectory: |e1(0)| = 0 < ρ(0), the PPC premise, whatever ρ0); ``initial.v`` = 0
  (at rest, as the paper starts); the disturbance **off** (the paper's d(t) is a torque on each
  of its 7 joints; give ``disturbance.amplitude`` and ``frequency`` to have one);
  ``actuators.u_max`` null (healthy, as every model's default); the proposed controller's
  ``Omega_init`` = 0 (the paper's Ω(0) = 0); the bound's ρ0, ρ∞, l0 keep their one-number
  defaults 0.15, 5e-6, 2.5 for every joint (rad, or m on a prismatic joint; 1/s).

The gains that are one number for the whole law (γ1…γ5, η, b1…b4, the exponents) are no
per-joint fields: they keep Table 2's (Table 3's) values for every robot.
"""

import dataclasses as dc
import functools
import hashlib

from ffsm.models.model_files import MODEL_DIR
from ffsm.systems.params import ParameterError, dataclass_fields, per_joint_fields

PAPER_N = 7
PAPER_FILE = MODEL_DIR / "space_manipulator.urdf"
#: per-joint fields a robot other than the paper's arm may leave out, and the value they then take (the
#: module docstring argues each; initial.q, the trajectory's start, is resolved after loading)
OTHER_MODEL_DEFAULTS = {"initial.v": 0.0, "controller.proposed.Omega_init": 0.0}
REQUIRED_UNLESS = {
    "trajectory.offset": ("trajectory.kind", "exponential"),
    "trajectory.amplitude": ("trajectory.kind", "exponential"),
}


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


@functools.lru_cache(maxsize=1)
def paper_sha256() -> str:
    """The sha256 of the shipped paper's URDF (``models/space_manipulator.urdf``)."""
    return hashlib.sha256(PAPER_FILE.read_bytes()).hexdigest()


def is_paper_arm(robot) -> bool:
    """Whether ``robot`` (a ``RobotModel``) is the paper's arm: its file has the bytes of the
    shipped ``space_manipulator.urdf`` (module docstring), as it is (not composed on a bus, no
    joint locked)."""
    source = robot.source
    if source is not None and (source.arms or source.lock):
        return False
    return robot.file_sha256 is not None and robot.file_sha256 == paper_sha256()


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
    hints = dataclass_fields(schema)  # the type hints, cached per class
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


def prepare(
    raw: dict, schema, n: int, kind: str, kind_params=None, *, paper: bool | None = None, model: str = ""
) -> bool:
    """Makes every per-joint field of ``raw`` (a scenario mapping, changed in place) n entries,
    with the paper's defaults for the paper's arm (``paper``; default: n == 7) and the rules of
    the module docstring for any other robot; the missing required fields are one
    ParameterError naming them all (``model``: the model's name in it). ``kind`` is the
    controller kind that runs (``kind_params`` its Params dataclass when it is not a shipped
    one). Returns True when ``initial.q`` is to start on the trajectory (it is resolved once the
    trajectory is loaded)."""
    per = fields(schema)
    active = {k for k in per if not k.startswith("controller.") or k.startswith(f"controller.{kind}.")}
    if kind_params is not None:
        per.update({f"controller.params.{k}": v for k, v in fields(kind_params).items()})
    other = not (n == PAPER_N if paper is None else paper)
    start_on_trajectory = other and _get(raw, "initial.q") is _MISSING
    missing = []
    if other:  # the disturbance: off unless given; given or enabled, both its per-joint fields are needed
        absent = [k for k in ("disturbance.amplitude", "disturbance.frequency") if _get(raw, k) is _MISSING]
        enabled = _get(raw, "disturbance.enabled")
        if len(absent) == 2 and enabled is not True:
            _set(raw, "disturbance.enabled", False)
            _set(raw, "disturbance.amplitude", [[0.0]])
            _set(raw, "disturbance.frequency", [[0.0]])
        elif enabled is not False:
            missing.extend(absent)
    for key, form in per.items():
        value = _get(raw, key)
        if value is _MISSING and (
            key == "initial.q" and start_on_trajectory or key not in active and not key.startswith("controller.params.")
        ):
            continue  # resolved after loading; or another controller kind's gain (not used)
        if value is _MISSING:
            default = _schema_default(schema, kind_params, key)
            if default is None or not isinstance(default, list):
                continue
            if len(default) == 1:  # one for every joint
                _set(raw, key, expand(default, form, n))
                continue
            if not other and len(default) == n:  # the paper's arm: the paper's values
                continue
            if key in OTHER_MODEL_DEFAULTS:
                _set(raw, key, expand(OTHER_MODEL_DEFAULTS[key], form, n))
                continue
            if (
                key == "trajectory.positions"
                or key.startswith("disturbance.")
                or key in REQUIRED_UNLESS
                and _get(raw, REQUIRED_UNLESS[key][0]) not in (_MISSING, REQUIRED_UNLESS[key][1])
            ):
                continue  # waypoints: given with the kind; the disturbance: handled above; another kind
            missing.append(key)
        elif value is not None:
            _set(raw, key, expand(value, form, n))
    if missing:
        raise missing_fields_error(
            missing,
            {**per, "disturbance.amplitude": "rows", "disturbance.frequency": "rows"},
            raw,
            n,
            schema,
            kind_params,
            model,
            paper=not other,
        )
    return start_on_trajectory


#: what one entry of a field is, in the snippet's comment
_WHAT = {
    "trajectory.offset": "q_d's limit per joint, rad (m on a prismatic joint)",
    "trajectory.amplitude": "per joint one amplitude per trajectory.rate, rad (m)",
    "disturbance.amplitude": "per joint the amplitudes of its sine terms, N·m (N)",
    "disturbance.frequency": "per joint the frequencies of those terms, rad/s",
}


def _hint(form: str, n: int) -> str:
    """How the field may be written short: true for its form (``expand``)."""
    if form == "vector":
        return f"a list of {n}, or one number for every joint"
    if form == "rows":
        return f"{n} rows, or one row for every joint"
    return f"{n} entries"


def _sample(key: str, form: str, raw: dict, n: int, schema, kind_params):
    """An example value of the field's shape for the snippet: zeros for a trajectory or a
    disturbance (a resting target, no disturbance), a gain's paper value for joint 1 on every joint."""
    if form == "rows":
        if key.startswith("trajectory."):
            rate = _get(raw, "trajectory.rate")
            k = len(rate) if isinstance(rate, list) and rate else len(_default(schema, "trajectory.rate"))
        else:
            k = 1
        return [[0.0] * k for _ in range(n)]
    default = _schema_default(schema, kind_params, key)
    first = default[0] if isinstance(default, list) and default and isinstance(default[0], (int, float)) else 0.0
    return [0.0 if key.startswith("trajectory.") else float(first)] * n


def missing_fields_error(
    missing, forms: dict, raw: dict, n: int, schema, kind_params=None, model: str = "", *, paper: bool = False
) -> ParameterError:
    """One ParameterError naming every field of ``missing`` (dotted keys): the first line says
    why they are needed, the lines after it are a YAML snippet to add to the scenario, each
    field under a comment line that says what its entries are and how it may be written short."""
    who = (
        f"the paper's arm, but their defaults do not have {n} entries"
        if paper
        else "not the paper's arm (whose defaults they are)"
    )
    where = f" {model}" if model else ""
    head = (
        f"must be given: the model{where} ({n} joint{'s' if n != 1 else ''}) is {who}; add to the scenario, "
        "e.g. (the values only show the shape):"
    )
    lines, opened = [], []
    for key in missing:
        *path, last = key.split(".")
        common = 0
        while common < min(len(path), len(opened)) and path[common] == opened[common]:
            common += 1
        for depth in range(common, len(path)):
            lines.append("  " * (depth + 1) + f"{path[depth]}:")
        opened = path
        form = forms.get(key, "vector")
        value = _sample(key, form, raw, n, schema, kind_params)
        indent = "  " * (len(path) + 1)
        what = _WHAT.get(
            key, "a gain per joint (here the paper's joint-1 value)" if key.startswith("controller.") else "per joint"
        )
        lines.append(f"{indent}# {what}: {_hint(form, n)}")
        lines.append(f"{indent}{last}: {_flow(value)}")
    return ParameterError(", ".join(missing), head + "\n" + "\n".join(lines))


def _flow(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_flow(v) for v in value) + "]"
    return repr(float(value))


def _schema_default(schema, kind_params, key):
    if key.startswith("controller.params."):
        return _default(kind_params, key[len("controller.params.") :]) if kind_params is not None else None
    return _default(schema, key)
