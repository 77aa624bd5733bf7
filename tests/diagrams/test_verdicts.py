"""The report's decisions on synthetic runs (no simulation): bound verdicts, claims (d)-(f),
the treatment table, and the half-peak rule with the files it froze."""

import json
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from ffsm.diagrams.paper import halfpeak
from ffsm.diagrams.paper.claims import bound_verdict, claims, de_claims
from ffsm.diagrams.paper.runs import TIGHT, TREATMENT_KEY, Run
from ffsm.diagrams.paper.treatment import treatment_claims
from ffsm.systems.params import PAPER_U_MAX


def fake_run(
    key,
    tmp_path,
    *,
    held=True,
    first=None,
    failure=None,
    accuracy=1e-6,
    excess=0.0,
    t_end=10.0,
    e1=None,
    u=None,
    peak_any=None,
):
    metrics = {
        "bound_held": held,
        "first_violation_t": first,
        "failure": failure,
        "simulator": {"accuracy": accuracy},
        "max_excess_rad": [excess] * 7,
        "peak_abs_u_c_any_step": peak_any or [1.0] * 7,
        "peak_abs_u_c": [1.0] * 7,
        "saturated_fraction": [0.0] * 7,
        "u_max": None,
    }
    out = tmp_path / key
    if e1 is not None:
        out.mkdir()
        t = np.linspace(0, t_end, 11)
        np.savez(out / "log.npz", t=t, e1=np.tile(e1, (11, 1)), u=np.tile(u, (11, 1)))
    return Run(SimpleNamespace(key=key, out=out, exit_code=0 if failure is None else 3, metrics=metrics, error=None))


def test_bound_verdicts(tmp_path):
    runs = {"a": fake_run("a", tmp_path), "a" + TIGHT: fake_run("a@t", tmp_path, accuracy=1e-7)}
    assert bound_verdict(runs, "a") == (False, "held at both accuracies over the whole horizon")
    runs = {
        "a": fake_run("a", tmp_path, held=False, first=2.3, excess=1e-6),
        "a" + TIGHT: fake_run("a@t", tmp_path, held=False, first=2.4),
    }
    crossed, text = bound_verdict(runs, "a")
    assert crossed is True and "first at t = 2.3 s and 2.4 s" in text and "1e-06 rad" in text
    # crossed at one accuracy only: inconclusive
    runs = {"a": fake_run("a", tmp_path, held=False, first=2.3), "a" + TIGHT: fake_run("a@t", tmp_path)}
    crossed, text = bound_verdict(runs, "a")
    assert crossed is None and "crossed" in text and "held" in text
    # held, but a run stopped early: no verdict that it held
    runs = {"a": fake_run("a", tmp_path, failure={"t": 4.4, "cause": "stall"}), "a" + TIGHT: fake_run("a@t", tmp_path)}
    assert bound_verdict(runs, "a")[0] is None
    # one accuracy only: says so
    crossed, text = bound_verdict({"a": fake_run("a", tmp_path)}, "a")
    assert crossed is False and "at accuracy 1e-06 only" in text
    assert bound_verdict({}, "a") == (None, "not run")


def test_claims_d_e_joint_by_joint():
    P = {"IAE": [1] * 7, "ITAE": [1] * 7, "EC": [5] * 7}
    F = {"IAE": [2] * 7, "ITAE": [2] * 7, "EC": [4] * 7}
    A = {"IAE": [2] * 6 + [0.5], "ITAE": [2] * 7, "EC": [6] * 7}
    (cd, vd, ed), (ce, ve, ee) = de_claims(P, F, A)
    assert cd.startswith("(d)") and vd is False and ed == "not lower on: IAE joint 7"
    assert ce.startswith("(e)") and ve is False and ee.startswith("not least on: joint 1, joint 2")
    A["IAE"][6] = 3
    F["EC"] = [9] * 7
    (_, vd, ed), (_, ve, ee) = de_claims(P, F, A)
    assert vd is True and ed == "lower on all 14" and ve is True and ee == "least on every joint"
    # equal is not lower
    (_, vd, ed), _ = de_claims(P, {**F, "ITAE": [1] * 7}, A)
    assert vd is False and "ITAE joint 1" in ed


def test_claims_from_runs_use_the_common_window_and_any_step_peaks(tmp_path):
    e_p, e_f, e_a = np.full(7, 0.01), np.full(7, 0.02), np.full(7, 0.03)
    e_a[2] = 0.001
    runs = {
        "healthy-proposed": fake_run("hp", tmp_path),
        "healthy-afsmtc": fake_run("ha", tmp_path, held=False, first=0.2),
        "saturated-no-compensator": fake_run("snc", tmp_path, held=False, first=2.3),
        "saturated-proposed": fake_run("sp", tmp_path, e1=e_p, u=np.ones(7), t_end=10.0, peak_any=[70.0] + [1.0] * 6),
        "saturated-ftsmc": fake_run("sf", tmp_path, e1=e_f, u=np.full(7, 2.0), t_end=5.0),
        "saturated-anftsmc": fake_run("sa", tmp_path, e1=e_a, u=np.full(7, 3.0)),
    }
    rows = {c[:3]: (v, text) for c, v, text in claims(runs)}
    assert rows["(b)"][0] is True and rows["(c)"][0] is True
    assert rows["(d)"] == (False, "over the common window 0-5 s; not lower on: IAE joint 3, ITAE joint 3")
    assert rows["(e)"][0] is True
    assert rows["(f)"][0] is False and "J1 70 > 60" in rows["(f)"][1]


def test_treatment_table_says_which_verdicts_depend_on_the_margin(tmp_path):
    """The treated law's verdict at each margin (a study without an accuracy axis: every row is
    at the scenario's accuracy); the limit of the treatment: test_treatment_report.py."""

    def row(variant, m, status="ok", held=False, peak=10.0, iae=1.0):
        r = {"variant": variant, TREATMENT_KEY: m, "status": status, "bound_held": held}
        for i in range(7):
            r[f"peak_abs_u_c_any_step_j{i + 1}"] = peak
            r[f"IAE_sum1ms_j{i + 1}"] = r[f"ITAE_sum1ms_j{i + 1}"] = iae
            r[f"EC_sum1ms_j{i + 1}"] = 1.0
        return r

    df = pd.DataFrame(
        [
            row("healthy-proposed", 1e-3, held=True),
            row("healthy-proposed", 1e-5),
            row("saturated-proposed", 1e-3, peak=5.0),
            row("saturated-proposed", 1e-5, peak=900.0),
            row("saturated-proposed", 1e-6, status="failed"),
            row("saturated-no-compensator", 1e-3),
            row("saturated-no-compensator", 1e-5),
        ]
    )
    runs = {
        k: SimpleNamespace(
            metrics={"failure": None, "IAE_sum1ms": [2] * 7, "ITAE_sum1ms": [2] * 7, "EC_sum1ms": [0.5] * 7}
        )
        for k in ("saturated-ftsmc", "saturated-anftsmc")
    }
    out = {c: (v, w) for c, v, w in treatment_claims(df, runs)}
    healthy = out["(a) proposed keeps |e1i| < ρi, healthy"]
    assert healthy[0] == {1e-3: True, 1e-5: False, 1e-6: None} and "depends on the treatment" in healthy[1]
    assert out["(a) proposed keeps |e1i| < ρi, saturated"] == (
        {1e-3: False, 1e-5: False, 1e-6: None},
        "the same at every value that completes",
    )
    assert out["(c) without the compensator the bound is crossed"] == (
        {1e-3: True, 1e-5: True, 1e-6: None},
        "the same at every value that completes",
    )
    feas = out["(f) torque commands feasible (peak |u_c| over steps ≤ u_max)"]
    assert feas[0] == {1e-3: True, 1e-5: False, 1e-6: None} and "depends" in feas[1]
    d = out["(d) lower IAE and ITAE than FTSMC and ANFTSMC, every joint (0-10 s)"]
    assert d[0][1e-3] is True and d[0][1e-6] is None
    assert out["(e) least EC (0-10 s)"][0][1e-3] is False


def test_half_peak_rule_and_the_files_it_froze():
    assert halfpeak.half_peak_limits(
        [9.940971878, 3.7577021, 12.2234847, 17.694075, 2.3866941, 8.4818391, 2.2310856]
    ) == [4.97049, 1.87885, 6.11174, 8.84704, 1.19335, 4.24092, 1.11554]
    # a peak at or above its paper limit: the limits bind, no half-peak runs
    assert halfpeak.half_peak_limits([60.0] + [1.0] * 6) is None
    assert halfpeak.half_peak_limits([1.0] * 6 + [30.5]) is None
    with pytest.raises(ValueError):
        halfpeak.half_peak_limits([1.0] * 6)
    # the shipped files hold the rule applied to the recorded run's 1 ms-log peaks (not its any-step peaks)
    prov = json.loads(halfpeak.PROVENANCE.read_text())
    expected = halfpeak.half_peak_limits(prov["peak_abs_u_c"])
    assert prov["u_max"] == expected
    assert np.all(np.array(prov["peak_abs_u_c_any_step"]) > np.array(prov["peak_abs_u_c"]))  # two distinct peaks
    for name, limits in halfpeak.shipped_limits().items():
        assert limits == expected, name
    assert "barrier_margin: 1.0e-06" in prov["scenario_yaml"] and prov["simulator"]["accuracy"] == 1e-6
    assert np.all(np.array(expected) < np.array(PAPER_U_MAX) / 2)


def test_half_peak_rule_on_a_short_healthy_run(tmp_path):
    """The rule applied to a run's metrics equals ½ × max |u_c| read from its log.npz."""
    from ffsm.diagrams import load_scenario, simulate

    r = simulate(load_scenario("healthy-proposed", {"horizon": 0.1}), tmp_path / "h", plots=False)
    logged = np.abs(np.load(tmp_path / "h" / "log.npz")["u_c"]).max(axis=0)
    got = halfpeak.write_half_peak_scenarios(tmp_path / "h", tmp_path / "scen")
    assert got == [float(f"{0.5 * p:.6g}") for p in logged]
    from ffsm.diagrams.scenario import load_scenario as load

    written = load(str(tmp_path / "scen" / "halfpeak-anftsmc.yaml"))
    assert written.actuators.u_max == got and written.controller.kind == "anftsmc"
    assert written.simulator_config.accuracy == 1e-6 and r.ok


def test_treatment_study_loads_from_the_shipped_csv(tmp_path):
    """`--study docs/studies/barrier-margin` (the shipped results keep summary.csv): the ten
    margins of the study for each of the five runs that read the margin, each at two
    accuracies."""
    from pathlib import Path

    from ffsm.diagrams.paper.runs import TREATED
    from ffsm.diagrams.paper.treatment import load_treatment_study
    from ffsm.systems.params import ParameterError

    df = load_treatment_study(Path(__file__).resolve().parents[2] / "docs" / "studies" / "barrier-margin")
    assert sorted(df[TREATMENT_KEY].unique()) == [1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 3e-6, 5e-6, 1e-5, 1e-4, 1e-3]
    assert sorted(df["variant"].unique()) == sorted(TREATED) and len(df) == 100
    assert sorted(df["simulator_config.accuracy"].unique()) == [1e-7, 1e-6]
    with pytest.raises(ParameterError, match="--study: must be the output folder"):
        load_treatment_study(tmp_path)


def test_the_treatment_reads_each_joints_command_and_the_scenarios_accuracy():
    """command_excess: the largest peak |u_c,i| / u_max,i − 1 over the joints (by hand);
    base_rows: each variant's rows at its larger accuracy; feasible at a margin only when
    every joint is within its limit."""
    from ffsm.diagrams.paper.treatment import ACCURACY_KEY, base_rows, command_excess
    from ffsm.systems.params import PAPER_U_MAX

    peaks = [0.5 * u for u in PAPER_U_MAX]
    peaks[3] = 1.25 * PAPER_U_MAX[3]  # joint 4 beyond its limit by 25 %
    row = {f"peak_abs_u_c_any_step_j{i + 1}": p for i, p in enumerate(peaks)}
    assert command_excess("peak_abs_u_c_any_step")(row) == pytest.approx(0.25, rel=1e-12)
    df = pd.DataFrame(
        [
            {"variant": v, TREATMENT_KEY: 1e-4, ACCURACY_KEY: acc, "status": "ok", "bound_held": held}
            for v, acc, held in (
                ("healthy-proposed", 1e-6, True),
                ("healthy-proposed", 1e-7, False),
                ("saturated-proposed", 1e-5, False),
                ("saturated-proposed", 1e-6, True),
            )
        ]
    )
    kept = base_rows(df)
    assert sorted(zip(kept["variant"], kept[ACCURACY_KEY])) == [
        ("healthy-proposed", 1e-6),
        ("saturated-proposed", 1e-5),
    ]
    one_over = {
        **{k: v for k, v in row.items()},
        "variant": "saturated-proposed",
        TREATMENT_KEY: 1e-4,
        "status": "ok",
        "bound_held": True,
    }
    within = {**one_over, "peak_abs_u_c_any_step_j4": 0.5 * PAPER_U_MAX[3], TREATMENT_KEY: 1e-5}
    out = {c: v for c, v, _ in treatment_claims(pd.DataFrame([one_over, within]), {})}
    assert out["(f) torque commands feasible (peak |u_c| over steps ≤ u_max)"] == {1e-4: False, 1e-5: True}
    assert out["(a) proposed keeps |e1i| < ρi, saturated"] == {1e-4: True, 1e-5: True}
