"""Controller kinds by name: what a scenario's ``controller.kind`` is looked up in.

A kind is a :class:`~ffsm.systems.controller_base.JointSpaceController` subclass whose class
attribute ``Params`` is its parameter dataclass (optionally with ``validate(prefix)``), and
whose constructor is ``Kind(params, *, nominal, sample_period, compute_delay)`` (the base
class's keywords). A name is resolved, in this order:

1. a kind registered in this process with :func:`register` (the shipped ``proposed``,
   ``ftsmc`` and ``anftsmc`` register so, from their own modules);
2. an entry point of the group ``ffsm.controllers`` of an installed package, its name the
   kind's (``[project.entry-points."ffsm.controllers"] my-ctl = "mypkg.mod:MyController"``);
3. an import path ``package.module:Class`` (the module importable from ``sys.path``).

Every failure is a one-line :class:`ParameterError` naming ``controller.kind``.
"""

from __future__ import annotations

import dataclasses as dc
import functools
import hashlib
import importlib
import importlib.metadata
import inspect
from pathlib import Path

from ffsm.systems.params import ParameterError, check_raw

ENTRY_POINT_GROUP = "ffsm.controllers"
#: the shipped kinds and the modules that register them
SHIPPED = {
    "proposed": "ffsm.systems.ppc_controller",
    "ftsmc": "ffsm.systems.baselines",
    "anftsmc": "ffsm.systems.baselines",
}


@dc.dataclass(frozen=True)
class ControllerKind:
    name: str
    cls: type | None
    source: str  # "registered", "entry point of <dist>", "import path" or "broken entry point"
    error: str = ""  # why a broken entry point cannot be loaded

    @property
    def target(self) -> str:
        return f"{self.cls.__module__}:{self.cls.__qualname__}" if self.cls is not None else ""

    @property
    def shipped(self) -> bool:
        return self.name in SHIPPED and self.source == "registered"

    @property
    def params_type(self) -> type:
        return self.cls.Params

    @property
    def summary(self) -> str:
        if self.cls is None:
            return self.error
        text = " ".join((self.cls.__doc__ or "").strip().split("\n\n")[0].split())
        return text if len(text) <= 100 else text[:97] + "..."

    def params_from(self, raw: dict | None, prefix: str, n: int | None = None):
        """The kind's parameter dataclass from a raw mapping, validated for n joints (``prefix``
        names the fields)."""
        return validated(load_params(self.params_type, raw or {}, prefix), prefix, n)


_REGISTRY: dict[str, ControllerKind] = {}
_FROM_ENTRY_POINTS: dict[str, ControllerKind] = {}  # loaded once per process


def check_kind_class(cls, name: str) -> None:
    from ffsm.systems.controller_base import JointSpaceController

    if not (isinstance(cls, type) and issubclass(cls, JointSpaceController)):
        raise ParameterError("controller.kind", "must name a JointSpaceController subclass", name)
    params = getattr(cls, "Params", None)
    if not (isinstance(params, type) and dc.is_dataclass(params)):
        raise ParameterError("controller.kind", f"{cls.__name__}.Params must be a dataclass of its parameters", name)


def register(name: str, cls: type, source: str = "registered") -> ControllerKind:
    """Registers ``cls`` as controller kind ``name`` in this process (replacing one of that name).

    Parameters
    ----------
    name : str
        The kind's name for ``controller.kind`` (no ``:`` or ``.``).
    cls : type
        A ``JointSpaceController`` subclass with a ``Params`` dataclass.
    source : str
        What ``ffsm list`` shows as its origin.

    Returns
    -------
    ControllerKind
        The registered kind (name, class, source).
    """
    if not isinstance(name, str) or not name or ":" in name or "." in name:
        raise ParameterError("controller.kind", "a registered name has no ':' or '.'", name)
    check_kind_class(cls, name)
    kind = _REGISTRY[name] = ControllerKind(name, cls, source)
    if name not in SHIPPED:  # the shipped kinds' ids read no source (kind_source_hash)
        _snapshot(cls)
    return kind


#: (module, qualified name) of a kind's class -> (the class object, its file, SHA-256 of the
#: file's bytes when this process first saw that class: right after ffsm imported it, at
#: ``register``, or at first use; a reloaded module's class is a new object, seen anew)
_SOURCES: dict = {}


def _source_file(cls) -> Path | None:
    try:
        return Path(inspect.getsourcefile(cls))
    except (TypeError, OSError):  # no file (a class typed into an interactive session)
        return None


def _snapshot(cls) -> tuple:
    key = (cls.__module__, cls.__qualname__)
    known = _SOURCES.get(key)
    if known is not None and known[0] is cls:
        return known
    path = _source_file(cls)
    _SOURCES[key] = known = (cls, path, _file_digest(path))
    return known


def _file_digest(path: Path | None) -> str | None:
    """SHA-256 of the file's bytes; None without a readable file."""
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest() if path is not None else None
    except OSError:
        return None


def kind_source_hash(name: str) -> str:
    """SHA-256 (16 hex digits) of the file that defines controller kind ``name``'s class, as
    the code this process runs was read (its own file, not the modules it imports); of the
    class's qualified name when it has no file. Raises ParameterError when the file changed
    since this process imported it: its results would be those of the old code."""
    cls = resolve_kind(name).cls
    _, path, digest = _snapshot(cls)
    if digest is None:
        return hashlib.sha256(f"{cls.__module__}:{cls.__qualname__}".encode()).hexdigest()[:16]
    now = _file_digest(path)
    if now is not None and now != digest:  # unreadable now: the digest read at import stands
        raise ParameterError(
            "controller.kind",
            f"{path} changed since this process imported it, so the code "
            "that would run is not the file's (restart the process or its workers, or "
            "importlib.reload the module)",
            name,
        )
    return digest[:16]


def _load_shipped() -> None:
    for module in dict.fromkeys(SHIPPED.values()):
        importlib.import_module(module)


@functools.lru_cache(maxsize=1)
def _entry_points() -> dict:
    """The group's entry points, read once per process (a scan of every installed package's
    metadata, ~4 ms: a sweep validates every case)."""
    return {ep.name: ep for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}


def _from_import_path(path: str) -> type:
    module, _, attr = path.partition(":")
    if not module or not attr:
        raise ParameterError("controller.kind", "an import path is package.module:Class", path)
    import os
    import sys

    if os.getcwd() not in sys.path and "" not in sys.path:
        sys.path.append(os.getcwd())  # as `python -m` has it, so that `ffsm` and `python3 -m ffsm.diagrams` agree
    try:
        mod = importlib.import_module(module)
    except Exception as err:  # ModuleNotFoundError, or the module's own error
        raise ParameterError(
            "controller.kind",
            f"cannot import {module!r} ({type(err).__name__}: {' '.join(str(err).split())[:160]})",
            path,
        ) from None
    obj = mod
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ParameterError("controller.kind", f"module {module!r} has no {attr!r}", path)
        obj = getattr(obj, part)
    if isinstance(obj, type):
        _snapshot(obj)  # its file as imported (kind_source_hash)
    return obj


def resolve_kind(name: str) -> ControllerKind:
    """The controller kind ``name`` (registered, entry point or import path)."""
    if not isinstance(name, str) or not name:
        raise ParameterError("controller.kind", "must be a kind's name or an import path package.module:Class", name)
    _load_shipped()
    if name in _REGISTRY:
        return _REGISTRY[name]
    if name in _FROM_ENTRY_POINTS:
        return _FROM_ENTRY_POINTS[name]
    eps = _entry_points()
    if name in eps:
        ep = eps[name]
        dist = getattr(getattr(ep, "dist", None), "name", "an installed package")
        try:
            cls = ep.load()  # cached by importlib once imported
        except Exception as err:
            raise ParameterError(
                "controller.kind",
                f"entry point {name!r} of {dist} ({ep.value}) cannot be "
                f"loaded ({type(err).__name__}: {' '.join(str(err).split())[:160]})",
                name,
            ) from None
        check_kind_class(cls, name)
        _snapshot(cls)
        kind = _FROM_ENTRY_POINTS[name] = ControllerKind(name, cls, f"entry point of {dist}")
        return kind
    if ":" in name:
        cls = _from_import_path(name)
        check_kind_class(cls, name)
        return ControllerKind(name, cls, "import path")
    known = ", ".join(
        [n for n in SHIPPED if n in _REGISTRY]
        + [n for n in _REGISTRY if n not in SHIPPED]
        + [n for n in eps if n not in _REGISTRY]
    )
    raise ParameterError(
        "controller.kind", f"unknown kind; known: {known}; or an import path package.module:Class", name
    )


def kinds() -> list[ControllerKind]:
    """Every kind known by name: registered ones, then entry points (loaded; a broken entry
    point is listed with its error as the summary)."""
    _load_shipped()
    out = [_REGISTRY[n] for n in SHIPPED if n in _REGISTRY] + [k for n, k in _REGISTRY.items() if n not in SHIPPED]
    for name, ep in _entry_points().items():
        if name not in _REGISTRY:
            try:
                out.append(resolve_kind(name))
            except ParameterError as err:
                out.append(ControllerKind(name, None, "broken entry point", str(err)))
    return out


def validated(params, prefix: str, n: int | None = None):
    """``params.validate(prefix, n=n)`` when it has one (``validate(prefix)`` when it takes no
    ``n``, the number of joints); a user's ValueError or TypeError there becomes the same
    one-line ParameterError (named by ``prefix``) as the shipped rules'."""
    if hasattr(params, "validate"):
        try:
            takes_n = "n" in inspect.signature(params.validate).parameters
            params.validate(prefix, n=n) if takes_n and n is not None else params.validate(prefix)
        except ParameterError:
            raise
        except (ValueError, TypeError) as err:
            raise ParameterError(prefix.rstrip("."), " ".join(str(err).split())[:200]) from None
    return params


def construct(kind: ControllerKind, params, **kwargs):
    """``kind.cls(params, **kwargs)``; a constructor that does not take that form is named."""
    try:
        return kind.cls(params, **kwargs)
    except ParameterError:
        raise
    except (TypeError, ValueError) as err:
        raise ParameterError(
            "controller.kind",
            f"{kind.cls.__name__}(params, *, nominal, sample_period, "
            f"compute_delay) failed ({type(err).__name__}: {' '.join(str(err).split())[:160]})",
            kind.name,
        ) from None


def load_params(schema: type, raw: dict, prefix: str):
    """``schema`` (a dataclass) from the raw mapping, with the scenario's typed loader and
    its one-line messages (unknown key, wrong type) naming ``prefix`` + field."""
    from pydrake.common.yaml import yaml_dump, yaml_load_typed

    check_raw(prefix.rstrip("."), raw, schema)
    required = [f.name for f in dc.fields(schema) if f.default is dc.MISSING and f.default_factory is dc.MISSING]
    missing = [name for name in required if name not in raw]
    if missing:
        raise ParameterError(prefix + missing[0], f"must be given ({schema.__name__} has no default for it)")
    try:
        # the fields without a default start from the raw values (their types checked above)
        defaults = schema(**{name: raw[name] for name in required})
        return yaml_load_typed(schema=schema, data=yaml_dump(raw), defaults=defaults)
    except ParameterError:
        raise
    except Exception as err:  # the walk should have caught it; keep one line anyway
        raise ParameterError(prefix.rstrip("."), " ".join(str(err).split())[:200]) from None
