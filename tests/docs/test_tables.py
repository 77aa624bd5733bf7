"""Every table renders: the committed Markdown (README, models/README, docs/ with the report
and the studies' analyses) and the tables ffsm writes, parsed by markdown-it as the report's
HTML and the site read them, have no table-looking paragraph (a line of ``|``-separated cells
that did not become a table). The whole report is checked where it is built
(tests/diagrams/test_report.py, test_treatment_report.py)."""

import blocks as B
import pytest

from ffsm.diagrams.markdown import broken_tables, cell, table

COMMITTED = sorted(p for p in (B.ROOT / "docs").rglob("*.md") if "_build" not in p.parts) + [
    B.ROOT / "README.md",
    B.ROOT / "models" / "README.md",
]


def test_every_committed_table_renders():
    assert len(COMMITTED) > 25 and any(p.name == "report.md" for p in COMMITTED)
    bad = {str(p.relative_to(B.ROOT)): broken_tables(p.read_text()) for p in COMMITTED}
    bad = {k: v[:3] for k, v in bad.items() if v}
    assert bad == {}, f"tables that render as text: {bad}"


def test_a_broken_table_in_a_file_fails(tmp_path):
    page = tmp_path / "page.md"
    # the separator one column short (as the report's per-margin tables were)
    page.write_text("# t\n\n| a | b | c |\n|---|---|\n| 1 | 2 | 3 |\n\ntext\n")
    assert broken_tables(page.read_text()) == [(3, "| a | b | c |"), (4, "|---|---|"), (5, "| 1 | 2 | 3 |")]
    # an unescaped | in the header (as the sample-rate study's was) makes a header one cell wider
    page.write_text("| x | max |z| |\n|---|---|\n| 1 | 2 |\n")
    assert [n for n, _ in broken_tables(page.read_text())] == [1, 2, 3]
    # the same tables written by ffsm's writer render; so does a code block of pipes
    page.write_text(
        "\n".join(table(["a", "b", "c"], [[1, 2, 3]]) + [""] + table(["x", "max |z|"], [[1, 2]]))
        + "\n\n```\n| not | a | table |\n```\n"
    )
    assert broken_tables(page.read_text()) == []


def test_cells_are_escaped_once_and_stay_on_their_row():
    assert cell("max |z| − 1") == "max \\|z\\| − 1"
    assert cell("max \\|z\\|") == "max \\|z\\|"  # escaped already: kept
    assert cell("failed: line one\nline two") == "failed: line one line two"
    lines = table(["cause", "t"], [["non-finite u_c (NaN | inf)\nat an accepted step", 1.5]])
    assert lines == ["| cause | t |", "|---|---|", "| non-finite u_c (NaN \\| inf) at an accepted step | 1.5 |"]
    with pytest.raises(ValueError, match="a table row has 1 cells, its header 2"):
        table(["a", "b"], [["only one"]])


def test_the_written_analyses_and_pages_render():
    """Each shipped study's analysis, written afresh from its committed summary, and the
    scenario-fields page render every table; the failure causes appear in full."""
    import pandas as pd

    from ffsm.diagrams.scenario_fields import markdown
    from ffsm.diagrams.sweeps.analysis import ANALYSES
    from ffsm.diagrams.sweeps.spec import load_spec, shipped_studies

    for name in ("sample-rate", "robustness-mc", "gamma4-rho-inf"):
        spec = load_spec(shipped_studies()[name])
        df = pd.read_csv(B.ROOT / "docs" / "studies" / name / "summary.csv")
        fn = ANALYSES[spec.analysis]
        md = "\n".join(fn(df, spec, None) if spec.analysis == "rate" else fn(df, spec))
        assert md.count("|---") >= 2 and broken_tables(md) == [], name
        if name == "sample-rate":
            causes = df.loc[df["status"] != "ok", "cause"].dropna()
            assert len(causes) > 5 and all(cell(c) in md for c in causes)
    assert broken_tables(markdown()) == []
