"""The page *Scenario fields* is what ``ffsm.diagrams.scenario_fields`` generates from the
dataclasses; every field has a meaning, and every key it lists is a key ``--set`` accepts."""

import json

import blocks as B
import pytest

from ffsm.diagrams import load_scenario
from ffsm.diagrams.scenario_fields import markdown, rows
from ffsm.systems.params import ParameterError

PAGE = B.ROOT / "docs" / "guides" / "scenario-fields.md"


def test_page_is_generated_from_the_dataclasses():
    assert PAGE.read_text() == markdown(), (
        "regenerate it: python -m ffsm.diagrams.scenario_fields > docs/guides/scenario-fields.md"
    )


def test_every_field_has_a_meaning():
    missing = [key for key, _, _, meaning in rows() if not meaning]
    assert missing == [], f"fields without a comment in their dataclass: {missing}"


def test_the_page_lists_the_fields_a_scenario_has():
    keys = [key for key, *_ in rows()]
    assert len(keys) == len(set(keys)) > 100
    for key in (
        "controller.proposed.barrier_margin",
        "controller.ftsmc.u2_form",
        "bound.rho_inf",
        "simulator_config.accuracy",
        "model.end_effectors[].point",
        "stall_guard.steps",
    ):
        assert key in keys


def test_each_listed_key_is_accepted_by_set():
    """Every listed key set to its own default at once (as a scenario file or --set would) loads,
    and a key the page does not list is refused."""
    scenario = load_scenario("healthy-proposed")
    overrides = {}
    for key, *_ in rows():
        if "[]" in key or key in ("name", "controller.params"):
            continue
        value = scenario
        for part in key.split("."):
            value = getattr(value, part)
        overrides[key] = json.dumps(value) if isinstance(value, str) else value
    assert len(overrides) > 100
    load_scenario("healthy-proposed", overrides)
    with pytest.raises(ParameterError, match="controller.proposed.gamma4: unknown key"):
        load_scenario("healthy-proposed", {"controller.proposed.gamma4": 1.0})


def test_the_cli_reference_names_every_shipped_scenario():
    from ffsm.diagrams import shipped_scenarios

    page = (B.ROOT / "docs" / "reference" / "cli.md").read_text().split("## Every option")[0]
    missing = [name for name in shipped_scenarios() if f"`{name}`" not in page]
    assert len(shipped_scenarios()) >= 14 and missing == [], f"docs/reference/cli.md does not name {missing}"


def test_the_api_page_lists_every_parameter_field_with_the_pages_meaning():
    """docs/conf.py appends ``field_list_rst`` to each shipped parameter dataclass on the API
    page: every field once, with the meaning this page gives its dotted key."""
    import dataclasses as dc
    import importlib

    from ffsm.diagrams.scenario_fields import PARAMETER_CLASSES, _rst_inline, field_list_rst

    page = {key: meaning for key, _, _, meaning in rows()}
    blocks = {
        "PPCParams": "controller.proposed.",
        "FTSMCParams": "controller.ftsmc.",
        "ANFTSMCParams": "controller.anftsmc.",
        "BoundParams": "bound.",
        "DisturbanceParams": "disturbance.",
        "ActuatorParams": "actuators.",
    }
    api = (B.ROOT / "docs" / "reference" / "api.md").read_text()
    for dotted in PARAMETER_CLASSES:
        module, name = dotted.rsplit(".", 1)
        cls = getattr(importlib.import_module(module), name)
        assert f"autoclass:: {dotted}" in api or f"autoclass:: ffsm.systems.{name}" in api, name
        lines = field_list_rst(cls)
        listed = [ln.split("``")[1] for ln in lines if ln.startswith("   * - ``")]
        assert listed == [f.name for f in dc.fields(cls)], name
        if name in blocks:
            for f in dc.fields(cls):
                meaning = page[blocks[name] + f.name]
                assert meaning and f"     - {_rst_inline(meaning)}" in lines, (name, f.name)
    assert len(dc.fields(importlib.import_module("ffsm.systems.params").PPCParams)) >= 33


def test_rst_inline_escapes_markup_and_keeps_code():
    from ffsm.diagrams.scenario_fields import _rst_inline

    assert _rst_inline("max |z| of u_eq: `null` *or* 1") == "max \\|z\\| of u\\_eq\\: ``null`` \\*or\\* 1"
