"""The sample-rate-adaptation study's analysis: each sampled variant against the continuous
variant of the same scenario and overrides, whatever its adaptation."""

from types import SimpleNamespace

import pandas as pd

from ffsm.diagrams.sweeps.analysis import adaptation
from ffsm.diagrams.sweeps.spec import load_spec


def test_ratio_against_the_continuous_variant_of_the_same_scenario():
    spec = SimpleNamespace(
        variants={
            "a": {"scenario": "healthy-proposed"},
            "a-fast": {"scenario": "healthy-proposed", "controller.sample_period": 1e-4},
            "a-slow": {
                "scenario": "healthy-proposed",
                "controller.sample_period": 1e-3,
                "controller.adaptation": "continuous",
            },
            "b": {"scenario": "saturated-proposed"},
            "b-fast": {
                "scenario": "saturated-proposed",
                "controller.sample_period": 1e-4,
                "controller.adaptation": "discrete",
            },
        }
    )

    def row(v, iae, status="ok"):
        return {
            "variant": v,
            "status": status,
            "cause": "diverged",
            "t_fail": 2.5,
            "IAE_sum1ms_j1": iae[0],
            "IAE_sum1ms_j2": iae[1],
        }

    df = pd.DataFrame(
        [
            row("a", (2.0, 4.0)),
            row("a-fast", (2.2, 4.0)),
            row("a-slow", (1.0, 6.0)),
            row("b", (1.0, 1.0)),
            row("b-fast", (0, 0), "failed"),
        ]
    )
    lines = adaptation(df, spec)
    table = {tuple(c.strip() for c in line.strip("|").split("|")[:4]) for line in lines if line.startswith("| ")}
    assert ("a", "10000 Hz", "discrete", "1.1") in table  # max(2.2/2, 4/4); no adaptation given: discrete
    assert ("a", "1000 Hz", "continuous", "1.5") in table  # max(1/2, 6/4)
    assert ("b", "continuous", "—", "—") in table
    assert any(
        line.startswith("| b | 10000 Hz | discrete | — |") and "no: diverged at t = 2.5 s" in line for line in lines
    )


def test_the_shipped_study_pairs_every_sampled_variant_with_a_continuous_one():
    spec = load_spec("sample-rate-adaptation")
    refs = {k for k, b in spec.variants.items() if "controller.sample_period" not in b}
    assert refs == {"proposed-healthy", "proposed-limits", "anftsmc-limits"}
    sampled = [b for b in spec.variants.values() if "controller.sample_period" in b]
    assert len(sampled) == 18 and {b["controller.adaptation"] for b in sampled} == {"discrete", "continuous"}
    assert {b["controller.sample_period"] for b in sampled} == {1e-4, 2e-4, 1e-3}
