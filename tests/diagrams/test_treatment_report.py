"""The report's words for the claims about the treated law: `ffsm reproduce --study` on a
small synthetic study folder renders every outcome of the decision rule, the treated law's
verdict at each margin, and the default-treatment claims table; the assertions read the
rendered rows, so that writing "holds" where "does not hold" belongs fails them."""

import re

import numpy as np
import pandas as pd

from ffsm.diagrams.markdown import broken_tables
from ffsm.diagrams.paper.runs import TREATMENT_KEY
from ffsm.diagrams.paper.treatment import ACCURACY_KEY

MARGINS = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]


def _row(
    variant,
    margin,
    accuracy,
    z,
    *,
    status="ok",
    peak=10.0,
    start=None,
    first=None,
    before=0.99,
    after=None,
    cause=None,
    t_fail=None,
):
    """A summary row; ``start``/``first``: the first excursion's start and largest |z|."""
    r = {
        "variant": variant,
        TREATMENT_KEY: margin,
        ACCURACY_KEY: accuracy,
        "status": status,
        "cause": cause,
        "t_fail": t_fail,
        "max_abs_z_any_step": z,
        "max_abs_z_max": min(z, 0.9999),
        "bound_held": z < 1.0,
        "first_excursion_start_t": start,
        "first_excursion_max_abs_z": first,
        "max_abs_z_before_first_excursion": before if start is not None else z,
        "max_abs_z_after_first_excursion": after,
        "t_end_s": 10.0 if status == "ok" else t_fail,
    }
    for i in range(7):
        r[f"peak_abs_u_c_any_step_j{i + 1}"] = peak
        r[f"peak_abs_u_c_j{i + 1}"] = 1.0
        for name, value in (("IAE", 40.0 + 1e3 * margin), ("ITAE", 10.0), ("EC", 3000.0)):
            r[f"{name}_sum1ms_j{i + 1}"] = value
    return r


def synthetic_study(folder):
    rows = []
    for m in MARGINS:
        for acc in (1e-6, 1e-7):
            # healthy: a crossing at t = 2.296 s of a few times the margin, gone below 1e-6 (the clamp's)
            z = 1.0 + 7 * m if m >= 1e-5 else 0.99999998
            rows.append(
                _row(
                    "healthy-proposed",
                    m,
                    acc,
                    z,
                    start=2.296 if z > 1 else None,
                    first=z if z > 1 else None,
                    after=0.9999 if z > 1 else None,
                )
            )
            # saturated: the same first crossing, then crossings that grow as the margin tightens (from 1e-6
            # the first excursion is one of those, at 3.2 s); the commands grow too
            later = 1.1 + 3.0 * (1e-3 / m) ** 0.1
            clamp = m >= 1e-5
            rows.append(
                _row(
                    "saturated-proposed",
                    m,
                    acc,
                    later,
                    peak=10.0 / m**0.5,
                    start=2.296 if clamp else 3.2,
                    first=1.0 + 7 * m if clamp else later,
                    before=0.999 if clamp else 0.99999998,
                    after=later if clamp else 0.9,
                )
            )
            # without the compensator: the crossing stays, of the same size
            rows.append(
                _row("saturated-no-compensator", m, acc, 2.0 + (1e-9 if acc < 1e-6 else 0.0), start=2.295, first=2.0)
            )
    df = pd.DataFrame(rows)
    # without the compensator the run stalls from the second margin on: (c) is not decided
    bad = (df["variant"] == "saturated-no-compensator") & (df[TREATMENT_KEY] <= 1e-4)
    df.loc[bad, "status"] = "failed"
    df.loc[bad, "cause"] = "integrator stalled: 5000 steps advanced only 0.02 s (stall_guard)"
    df.loc[bad, "t_fail"] = 4.37
    folder.mkdir()
    df.to_csv(folder / "summary.csv", index=False)
    return df


def _row_of(md, start):
    line = next(ln for ln in md.splitlines() if ln.startswith(start))
    return [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]


def test_reproduce_with_a_study_renders_every_outcome_in_its_row(tmp_path, capsys):
    from ffsm.diagrams.cli import main

    synthetic_study(tmp_path / "study")
    out = tmp_path / "rep"
    code = main(
        [
            "reproduce",
            "--out",
            str(out),
            "--jobs",
            "0",
            "--horizon",
            "0.05",
            "--only",
            "healthy-proposed",
            "--no-run-plots",
            "--study",
            str(tmp_path / "study"),
        ]
    )
    assert code == 0, capsys.readouterr()
    md = (out / "report.md").read_text()
    assert broken_tables(md) == []  # the per-margin tables included
    limit = md.split("## Claims in the limit of the barrier treatment")[1]
    healthy = _row_of(limit, "| (a) proposed keeps \\|e1i\\| < ρi, healthy | healthy-proposed |")
    assert healthy[2] == "**holds in the limit**" and "absent from 1e-06" in healthy[3]
    saturated = _row_of(limit, "| (a) proposed keeps \\|e1i\\| < ρi, saturated |")
    assert saturated[2] == "**does not hold**" and saturated[3].startswith("it grows")
    feasible = _row_of(limit, "| (f) torque commands feasible")
    assert feasible[2] == "**does not hold**"
    no_comp = _row_of(limit, "| (c) without the compensator the bound is crossed |")
    assert no_comp[2] == "**not decided**" and "only 1 value(s)" in no_comp[3] and "stalled at t = 4.37 s" in no_comp[3]
    # each crossing on its own trend: saturated's first crossing vanishes (followed by its time,
    # though from 1e-6 another crossing is the run's first), the ones after it grow
    first = _row_of(limit, "| saturated-proposed | the crossing at t = 2.296 s |")
    later = _row_of(limit, "| saturated-proposed | the crossings after it |")
    assert first[2] == "**holds in the limit**" and later[2] == "**does not hold**"
    # the per-margin table: the treated law's verdict at each margin (healthy crosses at 1e-3 only
    # among the looser margins: "does not hold" there, "holds" at 1e-7), and the limit's word beside it
    per_margin = limit.split("### The treated law at each margin")[1]
    cells = _row_of(per_margin, "| (a) proposed keeps \\|e1i\\| < ρi, healthy |")
    assert cells[1] == "does not hold" and cells[5] == "holds"
    assert cells[-1] == "in the limit: **holds in the limit**"
    assert _row_of(per_margin, "| (c) without the compensator")[1] == "holds"
    # the claims of Section 4 at the reproduction's own treatment: 0.05 s, before any crossing
    claims = md.split("## Claims of Section 4")[1].split("## ")[0]
    assert (
        _row_of(claims, "| (a) proposed: |e1i| < ρi(t) at all times, healthy".replace("|e1i|", "\\|e1i\\|"))[1]
        == "**holds**"
    )
    assert "at barrier_margin 0.0001" in md
    # Tables 4-6 across the margins: IAE = 40 + 1e3 m moves by (41 - 40.0001)/40.0001 = 2.5 %
    assert "IAE by at most 2.5 %" in limit and "EC by at most 0 %" in limit
    assert (out / "figures" / "treatment_max_abs_z.png").is_file() and "figures/treatment_max_abs_z.png" in limit


def test_a_study_without_an_accuracy_axis_decides_nothing_and_says_why(tmp_path):
    from ffsm.diagrams.paper.treatment import limit_claims

    df = synthetic_study(tmp_path / "s")
    one = df[np.isclose(df[ACCURACY_KEY], 1e-6)].drop(columns=[ACCURACY_KEY])
    for d in limit_claims(one):
        assert d["verdict"].outcome == "not decided" and "10x tighter not run" in d["verdict"].reason


def test_claim_c_is_the_event_in_its_rows_of_the_claims_tables(tmp_path):
    """Claim (c) says the bound *is* crossed without the compensator: a crossing that stays
    (max |z| = 2 at every margin, both accuracies) makes it hold in the limit, one that shrinks
    to absent makes it fail, in the main claims table's cell and in the limit table's row."""
    from ffsm.diagrams.paper.claims import claims
    from ffsm.diagrams.paper.writer import limit_column, treatment_section

    claim_c = next(c for c, _, _ in claims({}) if c.startswith("(c)"))

    def study(z_of_margin):
        return pd.DataFrame(
            [
                _row(
                    "saturated-no-compensator",
                    m,
                    acc,
                    z_of_margin(m) + (1e-9 if acc < 1e-6 else 0.0),
                    start=2.295 if z_of_margin(m) > 1 else None,
                    first=z_of_margin(m),
                )
                for m in MARGINS
                for acc in (1e-6, 1e-7)
            ]
        )

    for z, word in (
        (lambda m: 2.0, "**holds in the limit**"),
        (lambda m: 1.0 + 7 * m if m >= 1e-5 else 0.9, "**does not hold**"),
    ):
        df = study(z)
        assert limit_column(df)(claim_c) == word
        rows = [
            ln
            for ln in treatment_section(df, {})
            if ln.startswith("| (c) without the compensator the bound is crossed | saturated-no-compensator |")
        ]
        assert len(rows) == 1 and rows[0].split(" | ")[2] == word
