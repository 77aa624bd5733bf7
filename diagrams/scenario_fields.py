"""Every field of a scenario, from the dataclasses themselves: dotted key, type, default and
meaning (the comment on or above the field in its dataclass's source).

``python -m ffsm.diagrams.scenario_fields`` prints the Markdown of the documentation's page
*Scenario fields* (``docs/guides/scenario-fields.md``); a test keeps that page equal to it.
"""

from __future__ import annotations

import dataclasses as dc
import inspect
import io
import math
import sys
import tokenize
import typing
from functools import cache

from pydrake.systems.analysis import SimulatorConfig

from ffsm.diagrams.markdown import row, table
from ffsm.diagrams.scenario import Scenario
from ffsm.systems.params import is_optional

#: the meaning of Drake's SimulatorConfig fields (a Drake class: no comments of ours)
SIMULATOR_CONFIG = {
    "integration_scheme": "Drake's integrator (`GetIntegrationSchemes()`)",
    "max_step_size": "s, the largest step",
    "accuracy": "the error-controlled integrator's target accuracy",
    "use_error_control": "error control (false: fixed steps of max_step_size)",
    "target_realtime_rate": "0: as fast as possible",
    "publish_every_time_step": "Drake's forced publish per step (unused by ffsm's logs)",
    "start_time": "s, the initial time (a later start resumes a saved state)",
}


@cache
def _comments(cls) -> dict[str, str]:
    """field name -> its comment: the trailing ``#`` comment of its statement's lines, else the
    comment lines right above it, in the class body's source."""
    try:
        src = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    toks = list(tokenize.generate_tokens(io.StringIO(src).readline))
    lines = src.splitlines()
    out, pending = {}, []
    for i, line in enumerate(lines):
        stripped = line.strip()
        if stripped.startswith("#"):
            pending.append(stripped.lstrip("#").strip())
            continue
        if not stripped:
            pending = []
            continue
        head = stripped.split(":", 1)[0]
        if head.isidentifier() and ":" in stripped and not stripped.startswith(("def ", "class ", "@")):
            # the statement may span lines (a formatted dc.field(...)): its comment is on any of them
            end = next((t.start[0] for t in toks if t.type == tokenize.NEWLINE and t.start[0] >= i + 1), i + 1)
            trailing = [t.string for t in toks if t.type == tokenize.COMMENT and i + 1 <= t.start[0] <= end]
            text = trailing[0].lstrip("#").strip() if trailing else " ".join(pending)
            out.setdefault(head, text)
        pending = []
    return out


def _type_name(t) -> str:
    origin = typing.get_origin(t)
    if is_optional(t):
        args = [a for a in typing.get_args(t) if a is not type(None)]
        return f"{_type_name(args[0])} or null" if len(args) == 1 else " | ".join(map(_type_name, args))
    if origin in (list, tuple):
        (arg,) = typing.get_args(t)[:1] or (typing.Any,)
        return f"list of {_type_name(arg)}"
    if origin is dict:
        k, v = typing.get_args(t)
        return f"map {_type_name(k)} → {_type_name(v)}"
    if t is typing.Any:
        return "any"
    return getattr(t, "__name__", str(t))


def _value(v) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if v and abs(v - 200 * math.pi) < 1e-9:
            return "200π"
        return f"{v:g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_value(x)}" for k, x in v.items()) + "}"
    if isinstance(v, str):
        return f'"{v}"' if v else '""'
    return str(v)


#: what a per-joint field's short form is, by its form (``ffsm.diagrams.per_joint.expand``)
SHORT_FORM = {
    "vector": "per joint (one number for every joint)",
    "rows": "one row per joint (one row for every joint; one number is no row)",
    "columns": "per joint in each position (one number for every joint)",
}


def rows(obj=None, prefix: str = "") -> list[tuple[str, str, str, str]]:
    """(dotted key, type, default, meaning) of every leaf field under ``obj`` (default: a
    default Scenario), in declaration order; a dataclass field is expanded, and the meaning
    of a per-joint field says so."""
    obj = Scenario() if obj is None else obj
    out = []
    if isinstance(obj, SimulatorConfig):
        for f in obj.__fields__:
            out.append(
                (prefix + f.name, f.type.__name__, _value(getattr(obj, f.name)), SIMULATOR_CONFIG.get(f.name, ""))
            )
        return out
    hints = typing.get_type_hints(type(obj))
    notes = {}
    for klass in reversed(type(obj).__mro__):
        if dc.is_dataclass(klass):
            notes.update(_comments(klass))
    for f in dc.fields(obj):
        value = getattr(obj, f.name)
        key = prefix + f.name
        if dc.is_dataclass(value) or isinstance(value, SimulatorConfig):
            out.extend(rows(value, key + "."))
            continue
        meaning = notes.get(f.name, "")
        item = (typing.get_args(hints.get(f.name)) or (None,))[0]
        if typing.get_origin(hints.get(f.name)) is list and dc.is_dataclass(item):
            out.append((key, f"list of {item.__name__}", _value(value), meaning))
            out.extend(rows(item(), key + "[]."))  # the fields of each entry
            continue
        if f.metadata.get("per_joint"):
            meaning = (meaning + "; " if meaning else "") + SHORT_FORM[f.metadata["per_joint"]]
        out.append((key, _type_name(hints.get(f.name, type(value))), _value(value), meaning))
    return out


#: The parameter dataclasses whose fields the API page lists (docs/reference/api.md), each with
#: the same meanings as this page: ``field_list_rst`` from the same comments.
PARAMETER_CLASSES = (
    "ffsm.systems.params.BoundParams",
    "ffsm.systems.params.SurfaceParams",
    "ffsm.systems.params.PPCParams",
    "ffsm.systems.params.DisturbanceParams",
    "ffsm.systems.params.ActuatorParams",
    "ffsm.systems.baselines.FTSMCParams",
    "ffsm.systems.baselines.ANFTSMCParams",
    "ffsm.systems.examples.computed_torque.ComputedTorqueParams",
)


def _rst_inline(text: str) -> str:
    """Markdown-ish text as reStructuredText inline text: `code` as literals, every other
    character that reST reads as markup escaped."""
    parts = text.split("`")
    out = []
    for i, part in enumerate(parts):
        if i % 2:
            out.append(f"``{part}``" if part else "")
        else:
            out.append("".join("\\" + ch if ch in "\\*`|_[]<>:" else ch for ch in part))
    return "".join(out)


def field_list_rst(cls) -> list[str]:
    """The reST lines of a table of ``cls``'s fields (field, type, default, meaning), the rows
    of ``rows(cls())``: what the Sphinx build appends to the class's docstring on the API page
    (docs/conf.py)."""
    lines = [
        "",
        ".. list-table:: Fields (the scenario's dotted keys: *Scenario fields*)",
        "   :header-rows: 1",
        "   :widths: 15 15 20 50",
        "",
        "   * - field",
        "     - type",
        "     - default",
        "     - meaning",
    ]
    for key, typ, default, meaning in rows(cls()):
        lines += [
            f"   * - ``{key}``",
            f"     - {_rst_inline(typ)}",
            f"     - ``{default}``",
            f"     - {_rst_inline(meaning) or '—'}",
        ]
    return lines + [""]


def markdown() -> str:
    """The page: one table per top-level block, every leaf field once."""
    L = [
        "# Scenario fields",
        "",
        "Every field of a scenario, with its default (the paper's) and meaning, generated from the dataclasses "
        "(`python -m ffsm.diagrams.scenario_fields`; a test keeps this page equal to that output). A scenario "
        "file sets any subset; `--set KEY=VALUE` overrides one by its dotted key. A per-joint field is a list of "
        "n numbers (or n rows) for a model of n joints, or one number (one row) for every joint; the paper's "
        "defaults apply to the paper's arm only (*Your own robot*). `actuators.u_max` may also be `model`: the "
        "model file's effort limits.",
        "",
    ]
    block = None
    every = rows()
    every = [r for r in every if "." not in r[0]] + [r for r in every if "." in r[0]]  # top level first
    for key, typ, default, meaning in every:
        top = key.split(".")[0] if "." in key else "(top level)"
        if top != block:
            block = top
            L += ["", f"## `{top}`" if top != "(top level)" else "## Top level", ""]
            L += table(["key", "type", "default", "meaning"], [])
        L.append(row([f"`{key}`", typ, f"`{default}`", meaning]))
    return "\n".join(L).replace("\n\n\n", "\n\n") + "\n"


if __name__ == "__main__":
    sys.stdout.write(markdown())
