"""`ffsm reproduce --horizon 0.2` builds the whole report; metrics against closed forms."""

import math

import numpy as np
from numpy.testing import assert_allclose

from ffsm.diagrams import load_scenario
from ffsm.diagrams.markdown import broken_tables
from ffsm.diagrams.metrics import error_indices, settling_times
from ffsm.diagrams.paper.writer import markdown_to_html


def test_error_indices_closed_forms():
    """e(t) = 0.1 e^(−2t), u(t) = 3 sin(t) on [0, 2] with 1 ms samples."""
    t = np.linspace(0.0, 2.0, 2001)
    e = np.stack([0.1 * np.exp(-2 * t)] * 7, 1)
    u = np.stack([3 * np.sin(t)] * 7, 1)
    m = error_indices(t, e, u)
    iae = 0.05 * (1 - math.exp(-4))  # ∫ 0.1 e^(−2t) dt
    itae = 0.1 * (1 - 5 * math.exp(-4)) / 4  # ∫ 0.1 t e^(−2t) dt
    ec = 3 * (1 - math.cos(2))  # ∫ 3 sin t dt (positive on [0, 2])
    assert_allclose(m["IAE"], iae, rtol=1e-6)
    assert_allclose(m["ITAE"], itae, rtol=1e-6)
    assert_allclose(m["EC"], ec, rtol=1e-6)
    assert_allclose(m["IAE_sum1ms"], iae / 1e-3, rtol=1e-6)
    assert_allclose(m["IAE_paper"], np.mean(np.abs(e[:, 0])), rtol=1e-12)
    assert_allclose(m["EC_paper"], np.mean(np.abs(u[:, 0])), rtol=1e-12)


def test_settling_time_definition():
    t = np.linspace(0, 5, 5001)
    e = np.stack([np.exp(-t)] * 7, 1)
    # band = 2 % of max |e| = 0.02: e^(−t) = 0.02 at t = ln 50
    assert_allclose(settling_times(t, e, 5e-6), math.log(50), atol=1e-3)


def test_html_from_markdown_library_tables_escapes_images_links():
    out = markdown_to_html(
        "# T\n\n| a | b \\| c |\n|---|---|\n| 1 | **x** |\n| 2 | <b> |\n\n- item `code`\n\n"
        "![fig](figures/a.png)\n\n[run](runs/a/metrics.json)\n",
        "t",
    )
    assert "<h1>T</h1>" in out and "<td>1</td>" in out and "<strong>x</strong>" in out and "b | c" in out
    assert out.count("<tr>") == 3 and "&lt;b&gt;" in out  # raw HTML escaped
    assert "<li>item <code>code</code></li>" in out
    assert '<img src="figures/a.png" alt="fig"' in out and '<a href="runs/a/metrics.json">run</a>' in out


def test_reproduce_short_horizon_builds_whole_report(dask_client, tmp_path):
    """Every run of the reproduction (Section 4, half-peak, the FTSMC readings) on the Dask
    engine, 0.1 s, no per-run PNGs: all complete, so exit 0."""
    from ffsm.diagrams.paper.reproduce import reproduce

    out = tmp_path / "rep"
    assert reproduce(out, horizon=0.1, run_plots=False, client=dask_client, figures=False) == 0
    md = (out / "report.md").read_text()
    assert broken_tables(md) == []  # every table renders (tests/docs/test_tables.py)
    for section in (
        "## Runs",
        "## Claims of Section 4",
        "## Tables 4-6",
        "### IAE",
        "### ITAE",
        "### EC",
        "## FTSMC readings",
        "## Settling-time bounds",
        "## Reading choices",
        "## Figures",
    ):
        assert section in md, section
    for claim in (
        "(a) proposed",
        "(b) AFSMTC",
        "(c) without the compensator",
        "(d) proposed",
        "(e) proposed",
        "(f) torque",
    ):
        assert claim in md, claim
    claims = md.split("## Claims of Section 4")[1].split("## Saturation")[0]
    assert claims.count("**holds**") + claims.count("**does not hold**") + claims.count("**inconclusive**") == 7
    # 0.1 s is before every crossing; each bound verdict rests on one accuracy and says so
    assert claims.count("held over the whole horizon at accuracy 1e-06 only (--check-accuracy") == 3, claims
    assert claims.count("held over the whole horizon at accuracy 1e-05 only (--check-accuracy") == 1, claims
    assert "44.6329" in md and "845770" in md  # the paper's numbers beside ours
    from ffsm.models.jit import MODE

    assert f", the law {MODE} (`versions.law`)." in md.split("\n")[2], md.split("\n")[2]
    assert "T_s ≤ 5.0947 s" in md
    assert not (out / "figures").exists() and "(not drawn: `--no-figures`)" in md  # drawn in the next test
    html = (out / "report.html").read_text()
    # every Markdown table is an HTML table with as many rows
    tables = [t for t in md.split("\n\n") if t.startswith("|")]
    assert html.count("<table>") == len(tables) > 5
    assert html.count("<tr>") == sum(t.count("\n") + 1 - 1 for t in tables)
    runs = {p.name for p in (out / "runs").iterdir()}
    assert {"healthy-proposed", "halfpeak-anftsmc", "saturated-ftsmc-u2-abs", "saturated-computed-torque"} <= runs
    assert len(runs) == 13 and "## Beyond the paper" in md
    assert not any((out / "runs" / n / "position_errors.png").exists() for n in runs)
    for n in ("healthy-proposed", "saturated-proposed"):  # the 3-D replays, linked from the report
        assert (out / "runs" / n / "replay.html").is_file() and f"](runs/{n}/replay.html)" in md
    # the half-peak runs use the frozen limits at the proposed controller's accuracy
    ran = load_scenario(str(out / "runs" / "halfpeak-anftsmc" / "scenario.yaml"))
    assert ran.simulator_config.accuracy == 1e-6 and ran.actuators.u_max == [
        4.97049,
        1.87885,
        6.11174,
        8.84704,
        1.19335,
        4.24092,
        1.11554,
    ]


def test_reproduction_plan_with_accuracy_check():
    """--check-accuracy adds each run again at 10x its own accuracy, overrides kept."""
    from ffsm.diagrams.paper.reproduce import reproduction_runs

    plan = {k: (s, o) for k, s, o in reproduction_runs({"horizon": "2.0"}, True)}
    assert len(plan) == 26
    assert plan["saturated-anftsmc@tight"] == (
        "saturated-anftsmc",
        {"horizon": "2.0", "simulator_config.accuracy": "1e-06"},
    )
    assert plan["halfpeak-anftsmc@tight"][1]["simulator_config.accuracy"] == "1e-07"
    assert plan["saturated-ftsmc-u2-abs@tight"][1] == {
        "controller.ftsmc.u2_form": "abs_2ma",
        "horizon": "2.0",
        "simulator_config.accuracy": "1e-06",
    }


def test_reproduce_exit_codes(tmp_path, capsys, monkeypatch):
    """In this process (--jobs 0): 3 when a run fails (--set on_bound_violation=stop stops
    AFSMTC at its crossing, ~0.22 s), with the report still written; 2 for an unknown --only;
    130 on Ctrl-C during a run, with no report. (A real SIGINT to a Dask run: test_sweep.)"""
    from ffsm.diagrams import cli
    from ffsm.diagrams.sweeps import engine

    out = tmp_path / "rep"
    assert (
        cli.main(
            [
                "reproduce",
                "--horizon",
                "0.3",
                "--out",
                str(out),
                "--jobs",
                "0",
                "--only",
                "healthy-afsmtc",
                "--set",
                "on_bound_violation=stop",
                "--no-run-plots",
            ]
        )
        == 3
    )
    md = (out / "report.md").read_text()
    assert "| healthy-afsmtc | stopped at t = 0.2" in md and "prescribed bound crossed" in md
    # the figures of the runs there are (this one's: Figs. 5-8), each an image of the HTML that resolves
    figs = {p.name for p in (out / "figures").iterdir()}
    assert figs == {"fig05_06_position_errors.png", "fig07_velocity_errors.png", "fig08_torques.png"}
    assert all(f"](figures/{f})" in md for f in figs)
    import re

    srcs = re.findall(r'<img src="([^"]+)"', (out / "report.html").read_text())
    assert sorted(srcs) == sorted(f"figures/{f}" for f in figs) and all((out / src).is_file() for src in srcs)
    assert cli.main(["reproduce", "--out", str(tmp_path / "x"), "--only", "nope"]) == 2
    assert "--only: must name runs of the reproduction" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()

    calls = []

    def interrupted_run(task):
        calls.append(task.key)
        if len(calls) == 2:
            raise KeyboardInterrupt  # what Python raises on SIGINT in the main thread
        return real(task)

    real = engine.run_task
    monkeypatch.setattr(engine, "run_task", interrupted_run)
    assert (
        cli.main(
            [
                "reproduce",
                "--horizon",
                "0.05",
                "--jobs",
                "0",
                "--out",
                str(tmp_path / "int"),
                "--only",
                "healthy-afsmtc",
                "--only",
                "saturated-ftsmc",
                "--no-run-plots",
            ]
        )
        == 130
    )
    assert len(calls) == 2 and not (tmp_path / "int" / "report.md").exists()
    assert (tmp_path / "int" / "runs" / calls[0] / "metrics.json").is_file()  # the finished run is kept
    assert not (tmp_path / "int" / "runs" / calls[1]).exists()


def test_main_keyboard_interrupt_branch(monkeypatch, capsys):
    from ffsm.diagrams import cli

    def boom(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "cmd_list", boom)
    assert cli.main(["list"]) == 130
    assert "interrupted" in capsys.readouterr().err


def test_reproduce_resume_keeps_only_same_scenario_and_code(tmp_path, capsys, monkeypatch):
    """--resume keeps a complete run of the same scenario and code version (the report is
    written again without simulating) and runs again one whose scenario on disk differs."""
    from ffsm.diagrams import cli
    from ffsm.diagrams.sweeps import engine

    out = tmp_path / "rep"
    args = [
        "reproduce",
        "--horizon",
        "0.05",
        "--out",
        str(out),
        "--jobs",
        "0",
        "--only",
        "healthy-afsmtc",
        "--only",
        "saturated-ftsmc",
        "--no-run-plots",
        "--no-figures",
    ]
    assert cli.main(args) == 0
    before = (out / "runs" / "healthy-afsmtc" / "metrics.json").read_text()
    ran = []
    real = engine.run_task
    monkeypatch.setattr(engine, "run_task", lambda task: ran.append(task.key) or real(task))
    assert cli.main(args + ["--resume"]) == 0
    assert ran == [] and "2 of 2 runs kept" in capsys.readouterr().out
    assert (out / "runs" / "healthy-afsmtc" / "metrics.json").read_text() == before
    assert "| healthy-afsmtc |" in (out / "report.md").read_text()
    path = out / "runs" / "saturated-ftsmc" / "scenario.yaml"  # another scenario on disk: run again
    path.write_text(path.read_text().replace("tau: 0.3", "tau: 0.5"))
    assert cli.main(args + ["--resume"]) == 0
    assert ran == ["saturated-ftsmc"] and "1 of 2 runs kept" in capsys.readouterr().out
    assert "tau: 0.3" in path.read_text()


def test_a_resume_does_not_reuse_a_run_written_by_another_version(tmp_path):
    """``reusable``: a complete folder of the same scenario is kept only when its metrics'
    ``versions`` are this code's; another ffsm, law or Drake is run again (no simulation here:
    the folder is written by hand)."""
    import json

    from ffsm.diagrams.paper.reproduce import reusable
    from ffsm.diagrams.provenance import run_versions
    from ffsm.diagrams.sweeps.engine import Task

    yaml = load_scenario("healthy-afsmtc", {"horizon": 0.01}).to_yaml()
    out = tmp_path / "healthy-afsmtc"
    out.mkdir()
    (out / "scenario.yaml").write_text(yaml)
    (out / "log.npz").write_bytes(b"")
    task = Task("healthy-afsmtc", yaml, out)
    for versions, kept in (
        (run_versions(), True),
        ({**run_versions(), "law": "numba 0.0.0"}, False),
        ({**run_versions(), "ffsm": "0.1.0"}, False),
        ({**run_versions(), "drake": "0.0.1"}, False),
        (None, False),
    ):
        (out / "metrics.json").write_text(json.dumps({"versions": versions}))
        assert reusable(task) is kept, versions
    other = Task("healthy-afsmtc", load_scenario("healthy-afsmtc", {"horizon": 0.02}).to_yaml(), out)
    (out / "metrics.json").write_text(json.dumps({"versions": run_versions()}))
    assert reusable(other) is False  # another scenario on disk
