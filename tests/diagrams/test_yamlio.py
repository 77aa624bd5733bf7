"""ffsm.diagrams.yamlio.yaml_load (libyaml's parser) returns what pydrake's yaml_load returns:
on every YAML file ffsm ships, on every shipped scenario as ffsm writes it, and on the forms
pydrake treats specially (tags, private root keys, anchors)."""

import math
from pathlib import Path

import pytest
from pydrake.common.yaml import yaml_load as drake_yaml_load

from ffsm.diagrams import load_scenario, shipped_scenarios, yamlio

ROOT = Path(__file__).resolve().parents[2]

if not yamlio.FAST:
    pytest.skip("PyYAML was built without libyaml: yamlio.yaml_load is pydrake's own", allow_module_level=True)


def same(a, b) -> bool:
    """Equal, types included (1 and 1.0 differ here), NaN equal to NaN."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return list(a) == list(b) and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and math.isnan(a):
        return math.isnan(b)
    return a == b


SHIPPED_FILES = sorted((ROOT / "diagrams").rglob("*.yaml"))


def test_every_shipped_yaml_file_loads_the_same():
    assert len(SHIPPED_FILES) >= 20
    for path in SHIPPED_FILES:
        for private in (False, True):
            ours = yamlio.yaml_load(filename=str(path), private=private)
            assert same(ours, drake_yaml_load(filename=str(path), private=private)), path


def test_every_shipped_scenario_as_written_loads_the_same():
    for name in shipped_scenarios():
        text = load_scenario(name).to_yaml()
        assert same(yamlio.yaml_load(data=text), drake_yaml_load(data=text)), name


def test_tags_private_keys_anchors_and_scalars():
    text = ("_template: &t {rate: 2.0}\nx: *t\nd: !Gaussian {mean: 2.0, std: 4.0}\n"
            "s: [.inf, -.inf, .nan, 1e-3, 1.0e-3, 0x1f, 07, yes, null, ~, '1', 2026-12-22]\n"
            "m: {<<: *t, k: v}\n")
    for private in (False, True):
        ours, theirs = yamlio.yaml_load(data=text, private=private), drake_yaml_load(data=text, private=private)
        assert same(ours, theirs), (ours, theirs)
    ours = yamlio.yaml_load(data=text)
    assert "_template" not in ours and ours["d"] == {"mean": 2.0, "std": 4.0, "_tag": "!Gaussian"}
    assert ours["m"] == {"rate": 2.0, "k": "v"} and ours["s"][3:5] == ["1e-3", 1e-3]   # YAML 1.1's floats
    with pytest.raises(RuntimeError, match="Exactly one"):
        yamlio.yaml_load()


def test_what_pydrake_rejects_is_rejected(tmp_path):
    """Tabs as separators (libyaml alone would accept them), a key that is no string at the
    root, YAML that is not valid: the error pydrake raises, and for a scenario file the one-line
    message that names it."""
    from ffsm.diagrams.scenario import load_raw
    from ffsm.systems.params import ParameterError
    for text in ("a: 1\t# c\n", "a:\tb\n", "a: b\tc\n", "a: [1, 2]\t\n", "1: 2\n", "a: [1, 2\n"):
        with pytest.raises(Exception) as theirs:
            drake_yaml_load(data=text)
        with pytest.raises(type(theirs.value)):
            yamlio.yaml_load(data=text)
    for i, text in enumerate(("horizon: 0.1\t# a tab\n", "horizon: [0.1\n")):
        path = tmp_path / f"s{i}.yaml"
        path.write_text(text)
        with pytest.raises(ParameterError, match=r"scenario: .* is not valid YAML: ") as err:
            load_raw(str(path))
        assert "\n" not in str(err.value)
