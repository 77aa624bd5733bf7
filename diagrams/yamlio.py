"""Untyped YAML loads with libyaml's parser: what ``pydrake.common.yaml.yaml_load`` returns, faster.

pydrake's ``yaml_load`` parses with a subclass of PyYAML's pure-Python ``SafeLoader``. A
scenario of the paper is ~450 YAML nodes, and a sweep parses each of its cases' scenarios
several times (loading, the case id, the task a worker receives): with that parser the YAML
is a large share of a short run's set-up and of a sweep's expansion. ``yaml_load`` here returns the same
Python objects (PyYAML's safe resolver and constructors; a tagged mapping as a dict with an
extra ``_tag`` item; the root's keys that begin with ``_`` removed unless ``private``) from
PyYAML's C parser (``CSafeLoader``), about 8× faster. Where PyYAML was built without libyaml
it is pydrake's own ``yaml_load``. The typed load (``yaml_load_typed``) and every dump stay
pydrake's; tests/diagrams/test_yamlio.py checks that both loaders agree on every YAML file
ffsm ships.
"""

from __future__ import annotations

import yaml
from pydrake.common.yaml import yaml_load as drake_yaml_load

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
            if key.startswith("_"):   # a key that is no string raises, as in pydrake
                del result[key]
    return result
