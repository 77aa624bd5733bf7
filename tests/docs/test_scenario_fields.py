"""The page *Scenario fields* is what ``ffsm.diagrams.scenario_fields`` generates from the
dataclasses; every field has a meaning, and every key it lists is a key ``--set`` accepts."""

import json

import pytest

import blocks as B
from ffsm.diagrams import load_scenario
from ffsm.diagrams.scenario_fields import markdown, rows
from ffsm.systems.params import ParameterError

PAGE = B.ROOT / "docs" / "guides" / "scenario-fields.md"


def test_page_is_generated_from_the_dataclasses():
    assert PAGE.read_text() == markdown(), \
        "regenerate it: python -m ffsm.diagrams.scenario_fields > docs/guides/scenario-fields.md"


def test_every_field_has_a_meaning():
    missing = [key for key, _, _, meaning in rows() if not meaning]
    assert missing == [], f"fields without a comment in their dataclass: {missing}"


def test_the_page_lists_the_fields_a_scenario_has():
    keys = [key for key, *_ in rows()]
    assert len(keys) == len(set(keys)) > 100
    for key in ("controller.proposed.barrier_margin", "controller.ftsmc.u2_form", "bound.rho_inf",
                "simulator_config.accuracy", "model.end_effectors[].point", "stall_guard.steps"):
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
