"""YAML with libyaml's parser and emitter: what ``pydrake.common.yaml``'s ``yaml_load``,
``yaml_dump`` and ``yaml_dump_typed`` give, faster.

pydrake parses and writes with subclasses of PyYAML's pure-Python ``SafeLoader`` and
``SafeDumper``. A scenario of the paper is ~450 YAML nodes, and a sweep parses and writes each
of its cases' scenarios several times (loading, the case id, the task a worker receives, the
run's ``scenario.yaml``): in pure Python that is a large share of a short run's set-up and of a
sweep's expansion.

* ``yaml_load`` returns the same Python objects (PyYAML's safe resolver and constructors; a
  tagged mapping as a dict with an extra ``_tag`` item; the root's keys that begin with ``_``
  removed unless ``private``) from PyYAML's C parser (``CSafeLoader``), about 8× faster.
* ``yaml_dump`` and ``yaml_dump_typed`` (a dataclass, as a string) write the same text from
  PyYAML's C emitter (``CSafeDumper``) with pydrake's representers and layout (a mapping's
  ``_tag`` as its tag; in a typed dump, mappings in block style unless empty, keys in field
  order), about 4× faster. A value that needs one of pydrake's explicit scalar tags (a union
  field holding its second or later primitive type) is written by pydrake itself.
* ``yaml_load_typed`` parses with ``yaml_load`` and fills the dataclass with pydrake's own
  merge (its schema checks, defaults and messages are pydrake's).

Where PyYAML was built without libyaml, these are pydrake's own functions. The typed dump and
the typed load call pydrake's private helpers (``_yaml_dump_typed_item``; ``_LoadYamlOptions``
and ``_merge_yaml_dict_into_target``); with a pydrake without them they are pydrake's public
functions. tests/diagrams/test_yamlio.py checks both ways on every YAML file and scenario ffsm
ships, a shipped sweep's cases, and random documents.
"""

from __future__ import annotations

import collections.abc
import copy

import yaml
from pydrake.common import yaml as drake_yaml
from pydrake.common.yaml import yaml_dump as drake_yaml_dump
from pydrake.common.yaml import yaml_dump_typed as drake_yaml_dump_typed
from pydrake.common.yaml import yaml_load as drake_yaml_load
from pydrake.common.yaml import yaml_load_typed as drake_yaml_load_typed

#: True when libyaml's parser is used (PyYAML built with it, as its wheels are)
FAST = bool(getattr(yaml, "__with_libyaml__", False))


if FAST:

    class _Loader(yaml.CSafeLoader):
        """CSafeLoader with pydrake's handling of tags (``_SchemaLoader``)."""

    def _variant(loader, tag, node):
        result = loader.construct_mapping(node)
        result.update({"_tag": tag})
        return result

    _Loader.add_multi_constructor("", _variant)

    class _Explicit(Exception):
        """A value needs pydrake's explicit scalar tag: pydrake's dumper writes it."""

    class _Dumper(yaml.CSafeDumper):
        """CSafeDumper with pydrake's representers (``_SchemaDumper``)."""

        def _represent_dict(self, data):
            if "_tag" in data:
                data = dict(data)
                return self.represent_mapping(data.pop("_tag"), data)
            return self.represent_dict(data)

        def _represent_undefined(self, data):
            if getattr(type(data), "__module__", "").startswith("pydrake"):
                raise yaml.representer.RepresenterError(
                    "yaml_dump does not operate on pydrake objects; use yaml_dump_typed instead", data
                )
            return self.represent_undefined(data)

        def _represent_explicit(self, data):
            raise _Explicit

    _Dumper.add_representer(None, _Dumper._represent_undefined)
    _Dumper.add_representer(dict, _Dumper._represent_dict)
    _Dumper.add_representer(drake_yaml._SchemaDumper.ExplicitScalar, _Dumper._represent_explicit)

    class _FlowDumper(_Dumper):
        """pydrake's 'drake flow' layout (``_DrakeFlowSchemaDumper``): a mapping in flow style
        only when it is empty."""

        def represent_mapping(self, tag, mapping, flow_style=None):
            node = super().represent_mapping(tag, mapping, flow_style)
            node.flow_style = len(node.value) == 0
            return node


def _emitters_agree(node) -> bool:
    """True when libyaml's emitter writes ``node`` as PyYAML's pure-Python one does: every key
    a non-empty string shorter than 120 characters, and every string of printable ASCII on one
    line. The two emitters differ where a long string must be double-quoted (they fold it
    differently), on an empty key (``? ''`` against ``''``) and on keys of exactly 128
    characters; such documents are written by pydrake's dumper."""
    stack = [node]
    while stack:
        x = stack.pop()
        if isinstance(x, str):
            if not (x.isascii() and x.isprintable()):
                return False
        elif isinstance(x, dict):
            for k, v in x.items():
                if not (isinstance(k, str) and 0 < len(k) < 120 and k.isascii() and k.isprintable()):
                    return False
                stack.append(v)
        elif isinstance(x, (list, tuple)):
            stack.extend(x)
    return True


#: pydrake's conversion of a dataclass to plain dicts, lists and scalars (private to pydrake:
#: without it, ``yaml_dump_typed`` is pydrake's own)
_typed_item = getattr(drake_yaml, "_yaml_dump_typed_item", None)


def yaml_load(*, data=None, filename=None, private: bool = False):
    """``pydrake.common.yaml.yaml_load``: a ``data`` string xor a ``filename``, as plain dicts,
    lists and scalars. Text with a tab goes to pydrake's parser: libyaml accepts a tab as a
    separator (``a:<TAB>1``) where the pure-Python parser, and so pydrake, rejects it."""
    if (data is None) == (filename is None):
        raise RuntimeError("Exactly one of `data=...` or `filename=...` must be provided")
    if filename is not None:
        with open(filename) as f:
            data = f.read()
    if not FAST or "\t" in data:
        return drake_yaml_load(data=data, private=private)
    result = yaml.load(data, Loader=_Loader)
    if not private and isinstance(result, dict):
        for key in list(result):
            if key.startswith("_"):  # a key that is no string raises, as in pydrake
                del result[key]
    return result


#: pydrake's typed merge of parsed YAML into a dataclass, and the options of pydrake's
#: ``yaml_load_typed`` defaults (private to pydrake: without them, ``yaml_load_typed`` is pydrake's own)
_merge = getattr(drake_yaml, "_merge_yaml_dict_into_target", None)
_OPTIONS = (
    drake_yaml._LoadYamlOptions(
        allow_yaml_with_no_schema=False, allow_schema_with_no_yaml=True, retain_map_defaults=True
    )
    if hasattr(drake_yaml, "_LoadYamlOptions")
    else None
)


def yaml_load_typed(*, schema=None, data: str, defaults=None):
    """``pydrake.common.yaml.yaml_load_typed(schema=..., data=..., defaults=...)`` with its
    default options: ``data`` parsed by ``yaml_load``, merged into a copy of ``defaults`` (or
    ``schema()``) by pydrake. (``yaml_load`` itself hands the text to pydrake's parser where
    libyaml is missing or would read it differently.)"""
    if _merge is None or _OPTIONS is None:
        return drake_yaml_load_typed(schema=schema, data=data, defaults=defaults)
    schema = type(defaults) if schema is None else schema
    result = copy.deepcopy(defaults) if defaults is not None else schema()
    root = yaml_load(data=data)
    if not isinstance(root, collections.abc.Mapping):
        raise RuntimeError(f"YAML root was a {type(root)} but should have been a dict")
    _merge(options=_OPTIONS, yaml_dict=root, target=result, target_schema=schema)
    return result


def yaml_dump(data) -> str:
    """``pydrake.common.yaml.yaml_dump(data)``: plain dicts, lists and scalars as YAML text."""
    if FAST and isinstance(data, (dict, list)) and _emitters_agree(data):  # a root scalar ends with '...'
        try:
            return yaml.dump(data, Dumper=_Dumper, default_flow_style=None)
        except _Explicit:
            pass
    return drake_yaml_dump(data)


def yaml_dump_typed(data) -> str:
    """``pydrake.common.yaml.yaml_dump_typed(data)``: a dataclass as YAML text."""
    if FAST and _typed_item is not None:
        root = _typed_item(obj=data, schema=type(data))
        if isinstance(root, dict) and _emitters_agree(root):
            try:
                return yaml.dump(root, Dumper=_FlowDumper, default_flow_style=None, sort_keys=False)
            except _Explicit:
                pass
    return drake_yaml_dump_typed(data)
