"""ffsm.diagrams.yamlio (libyaml's parser and emitter) gives what pydrake's yaml functions give:
yaml_load on every YAML file ffsm ships, on every shipped scenario as ffsm writes it, and on the
forms pydrake treats specially (tags, private root keys, anchors); yaml_dump and
yaml_dump_typed, character for character, on every shipped scenario, every case of the shipped
sweeps, random documents, and the documents the two emitters would write differently;
yaml_load_typed, the same dataclasses and the same errors."""

import math
import random
import string
from pathlib import Path

import pytest
import yaml
from pydrake.common.yaml import yaml_dump as drake_yaml_dump
from pydrake.common.yaml import yaml_dump_typed as drake_yaml_dump_typed
from pydrake.common.yaml import yaml_load as drake_yaml_load
from pydrake.common.yaml import yaml_load_typed as drake_yaml_load_typed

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
    text = (
        "_template: &t {rate: 2.0}\nx: *t\nd: !Gaussian {mean: 2.0, std: 4.0}\n"
        "s: [.inf, -.inf, .nan, 1e-3, 1.0e-3, 0x1f, 07, yes, null, ~, '1', 2026-12-22]\n"
        "m: {<<: *t, k: v}\n"
    )
    for private in (False, True):
        ours, theirs = yamlio.yaml_load(data=text, private=private), drake_yaml_load(data=text, private=private)
        assert same(ours, theirs), (ours, theirs)
    ours = yamlio.yaml_load(data=text)
    assert "_template" not in ours and ours["d"] == {"mean": 2.0, "std": 4.0, "_tag": "!Gaussian"}
    assert ours["m"] == {"rate": 2.0, "k": "v"} and ours["s"][3:5] == ["1e-3", 1e-3]  # YAML 1.1's floats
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


def test_every_shipped_scenario_and_sweep_case_dumps_the_same():
    """The text of a scenario (typed) and of its plain form (what a case id hashes), for every
    shipped scenario, the cases of a shipped sweep, and a controller kind with params."""
    from ffsm.diagrams.sweeps.spec import expand, load_spec

    scenarios = [load_scenario(name) for name in shipped_scenarios()]
    scenarios += [c.resolved for c in expand(load_spec("omega-init"))]
    scenarios.append(
        load_scenario(
            "saturated-ftsmc", {"controller.kind": "computed-torque", "description": "a long description " * 9}
        )
    )
    assert len(scenarios) > 25
    for sc in scenarios:
        if sc.controller.params is None:  # to_yaml dumps a kind's params apart (pydrake cannot type them)
            assert yamlio.yaml_dump_typed(sc) == drake_yaml_dump_typed(sc), sc.name
        raw = drake_yaml_load(data=sc.to_yaml())
        assert yamlio.yaml_dump(raw) == drake_yaml_dump(raw), sc.name


def test_typed_load_gives_pydrakes_dataclasses_and_errors():
    """Every shipped scenario's text loads into the same Scenario (compared as pydrake writes
    it); a document pydrake rejects (an unknown key, a wrong type, a root that is no mapping)
    raises pydrake's exception with pydrake's message."""
    from ffsm.diagrams.scenario import Scenario

    n = 0
    for name in shipped_scenarios():
        sc = load_scenario(name)
        if sc.controller.params is not None:
            continue
        text = drake_yaml_dump_typed(sc)
        theirs = drake_yaml_load_typed(schema=Scenario, data=text, defaults=Scenario())
        for ours in (
            yamlio.yaml_load_typed(schema=Scenario, data=text, defaults=Scenario()),
            yamlio.yaml_load_typed(schema=Scenario, data=text),
        ):  # as scenario_from_dict calls it
            assert type(ours) is Scenario and drake_yaml_dump_typed(ours) == drake_yaml_dump_typed(theirs) == text, name
        n += 1
    assert n >= 12
    for text in (
        "horizon: 0.1\nbogus: 1\n",
        "horizon: [0.1]\n",
        "- 1\n",
        "disturbance: {scale: abc}\n",
        "horizon: !Gaussian {mean: 1.0}\n",
        "horizon: 1\n_private: 2\n",
    ):
        try:
            theirs = drake_yaml_dump_typed(drake_yaml_load_typed(schema=Scenario, data=text, defaults=Scenario()))
        except Exception as err:
            with pytest.raises(type(err)) as ours:
                yamlio.yaml_load_typed(schema=Scenario, data=text, defaults=Scenario())
            assert str(ours.value) == str(err), text
        else:
            ours = yamlio.yaml_load_typed(schema=Scenario, data=text, defaults=Scenario())
            assert drake_yaml_dump_typed(ours) == theirs, text


ASCII = string.ascii_letters + string.digits + " -_:#,[]{}'\"!&*?|>%@`.+=~/\\"
WORDS = [
    "yes",
    "no",
    "on",
    "null",
    "~",
    "True",
    "1e3",
    "0x1F",
    "0o17",
    "1_000",
    "12:30",
    ".inf",
    "-.nan",
    "2001-12-14",
    "+1",
    "-0",
    ".5",
    "<<",
    "-",
    "?",
    ":",
    "#",
    "- a",
    "a: b",
    "a #b",
    " a",
    "a ",
    "'",
    '"',
]
SPECIAL = ["", "é", "ρ(t) ± ĉm", "x\ny", "a \nb", "\ty", "\x7f", "\ufeff", "\u2028", "ρ " * 50, "\n" * 3]


def _random_document(r, depth=0):
    def text(lengths=(1, 5, 30, 79, 80, 81, 119, 127, 128, 129, 200)):
        if r.random() < 0.01:
            return r.choice(SPECIAL)
        if r.random() < 0.4:
            return r.choice(WORDS)
        return "".join(r.choice(ASCII) for _ in range(r.choice(lengths)))

    k = r.randrange(4) if depth < 3 else 0
    if k == 0:
        return r.choice(
            [
                text(),
                text(),
                r.randrange(-(10**6), 10**6),
                10**20,
                r.uniform(-1e3, 1e3),
                1e-300,
                -0.0,
                math.inf,
                math.nan,
                1 / 3,
                True,
                None,
            ]
        )
    if k == 1:
        return [_random_document(r, depth + 1) for _ in range(r.randrange(6))]
    d = {
        text((1, 5, 30, 80, 119) if r.random() < 0.97 else (128,)): _random_document(r, depth + 1)
        for _ in range(r.randrange(6))
    }
    if k == 3 and r.random() < 0.3:
        d["_tag"] = r.choice(["!Gaussian", "!Uniform"])
    return d


def test_random_documents_dump_the_same(monkeypatch):
    """150 documents of nasty keys and strings (YAML 1.1 words, indicators, quotes, lengths
    around the emitters' 80-column and 128-character limits, tags, and some that only pydrake's
    dumper writes): the same text as pydrake's, and those with no such string (two thirds)
    written by libyaml."""
    fast, dump = [0], yaml.dump

    def counting(data, *args, **kwargs):
        fast[0] += kwargs.get("Dumper") is yamlio._Dumper
        return dump(data, *args, **kwargs)

    monkeypatch.setattr(yaml, "dump", counting)
    r = random.Random(20261222)
    for _ in range(150):
        doc = {"root": _random_document(r), "k": _random_document(r)}
        assert yamlio.yaml_dump(doc) == drake_yaml_dump(doc), doc
    assert fast[0] > 90


def test_what_the_emitters_write_differently_goes_to_pydrake():
    """Long double-quoted strings (the emitters fold them differently), an empty key, a key of
    128 characters, a root scalar (pydrake's ends with '...'), a union's explicit scalar tag."""
    long = "the proposed law keeps e1 within ±ρ(t) " * 4
    for doc in ({"d": long}, {"d": "a\tb " * 40}, {"": 1}, {"k" * 128: 1}, 1.5, "x", None, {"a": [{"b": long}]}):
        assert not yamlio._emitters_agree(doc) or not isinstance(doc, dict)
        assert yamlio.yaml_dump(doc) == drake_yaml_dump(doc)
    assert yamlio.yaml_dump({"d": long}) != yaml.dump({"d": long}, Dumper=yamlio._Dumper, default_flow_style=None)
    sc = load_scenario("healthy-proposed", {"description": long})
    assert yamlio.yaml_dump_typed(sc) == drake_yaml_dump_typed(sc)

    import dataclasses

    @dataclasses.dataclass
    class Variant:
        value: str | float = 2.5  # a float here takes pydrake's explicit '!!float' tag

    text = yamlio.yaml_dump_typed(Variant())
    assert text == drake_yaml_dump_typed(Variant()) and text.startswith("value: !!float")
