"""The barrier treatment reaches the law: healthy-proposed from its saved state at t = 2.2 s
(just before the first crossing at t = 2.296 s) to t = 2.4 s at the scenario's accuracy
(1e-6). At the default margin 1e-4 the loop crosses the bound, by a few times the margin, in
one excursion; at 1e-8 it does not cross. If the margin stopped reaching the law, both
would do the same."""

import json
from pathlib import Path

import pytest

from ffsm.diagrams import load_scenario, simulate

STATE = json.loads((Path(__file__).parent.parent / "data" / "healthy-proposed-t2.2.json").read_text())["overrides"]


def run(margin):
    scenario = load_scenario(
        "healthy-proposed", {**STATE, "horizon": 2.4, "controller.proposed.barrier_margin": margin}
    )
    assert scenario.simulator_config.accuracy == 1e-6
    return simulate(scenario, None, plots=False, handle_sigint=False).metrics


def test_the_first_crossing_follows_the_margin():
    loose, tight = run(1e-4), run(1e-8)
    assert loose["bound_held"] is False and loose["excursions_any_step"] == 1
    assert loose["first_excursion_start_t"] == pytest.approx(2.29596, abs=5e-5)
    assert loose["first_excursion_end_t"] > loose["first_excursion_start_t"]
    over = loose["first_excursion_max_abs_z"] - 1.0
    assert 1e-4 < over < 20e-4  # a few times the margin (measured 6.8e-4)
    assert loose["max_abs_z_after_first_excursion"] < 1.0
    assert tight["bound_held"] is True and tight["excursions_any_step"] == 0
    assert tight["first_excursion_start_t"] is None and tight["first_excursion_max_abs_z"] is None
    assert 0.9999 < tight["max_abs_z_any_step"] < 1.0
    assert tight["max_abs_z_before_first_excursion"] == tight["max_abs_z_any_step"]
