"""`ffsm reproduce --horizon 0.2` builds the whole report; metrics against closed forms."""

import math
import subprocess
import sys

import numpy as np
from numpy.testing import assert_allclose

from ffsm.diagrams.metrics import error_indices, settling_times
from ffsm.diagrams import load_scenario
from ffsm.diagrams.report import markdown_to_html


def test_error_indices_closed_forms():
    """e(t) = 0.1 e^(−2t), u(t) = 3 sin(t) on [0, 2] with 1 ms samples."""
    t = np.linspace(0.0, 2.0, 2001)
    e = np.stack([0.1 * np.exp(-2 * t)] * 7, 1)
    u = np.stack([3 * np.sin(t)] * 7, 1)
    m = error_indices(t, e, u)
    iae = 0.05 * (1 - math.exp(-4))                          # ∫ 0.1 e^(−2t) dt
    itae = 0.1 * (1 - 5 * math.exp(-4)) / 4                  # ∫ 0.1 t e^(−2t) dt
    ec = 3 * (1 - math.cos(2))                               # ∫ 3 sin t dt (positive on [0, 2])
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


def test_html_converter_tables_and_escapes():
    out = markdown_to_html("# T\n\n| a | b \\| c |\n|---|---|\n| 1 | **x** |\n\n- item `code`\n", "t")
    assert "<h1>T</h1>" in out and "<td>1</td>" in out and "<b>x</b>" in out and "b | c" in out
    assert "<li>item <code>code</code></li>" in out


def test_reproduce_short_horizon_builds_whole_report(tmp_path):
    out = tmp_path / "rep"
    r = subprocess.run([sys.executable, "-m", "ffsm.diagrams", "reproduce", "--horizon", "0.2", "--out", str(out),
                        "--jobs", "2", "--check-accuracy"], capture_output=True, text=True, timeout=600)
    assert r.returncode in (0, 3), r.stderr + r.stdout
    md = (out / "report.md").read_text()
    for section in ("## Runs", "## Claims of Section 4", "## Tables 4-6", "### IAE", "### ITAE", "### EC",
                    "## Settling-time bounds", "## Reading choices", "## Figures"):
        assert section in md, section
    for claim in ("(a) proposed", "(b) AFSMTC", "(c) without the compensator", "(d) proposed", "(e) proposed",
                  "(f) torque"):
        assert claim in md, claim
    assert md.count("**holds**") + md.count("**does not hold**") + md.count("**inconclusive**") == 7
    assert "44.6329" in md and "845770" in md  # the paper's numbers beside ours
    assert "T_s ≤ 5.0947 s" in md
    figs = {p.name for p in (out / "figures").iterdir()}
    for f in ("fig05_06_position_errors.png", "fig07_velocity_errors.png", "fig08_torques.png",
              "fig09_10_saturation_compensator.png", "fig10_omega.png", "fig11_position_errors.png",
              "fig12_velocity_errors.png", "fig13_torques.png"):
        assert f in figs and f in md
    html = (out / "report.html").read_text()
    assert "<table>" in html and "fig13_torques.png" in html
    for name in ("healthy-proposed", "saturated-anftsmc", "healthy-proposed@tight"):
        assert (out / "runs" / name / "metrics.json").exists()


def test_reproduce_without_accuracy_check_runs_each_scenario_once(tmp_path):
    out = tmp_path / "rep"
    r = subprocess.run([sys.executable, "-m", "ffsm.diagrams", "reproduce", "--horizon", "0.05", "--out", str(out),
                        "--jobs", "2"], capture_output=True, text=True, timeout=600)
    assert r.returncode in (0, 3), r.stderr + r.stdout
    names = {p.name for p in (out / "runs").iterdir()}
    assert "healthy-proposed" in names and not any(n.endswith("@tight") for n in names)
    md = (out / "report.md").read_text()
    claims = md.split("## Claims of Section 4")[1].split("## Saturation")[0]
    # 0.05 s is before every crossing: each bound verdict rests on the one run and says so
    # (AFSMTC's at its scenario's accuracy 1e-5, the proposed controller's at 1e-6)
    assert claims.count("held over the whole horizon at accuracy 1e-06 only (--check-accuracy") == 3, claims
    assert claims.count("held over the whole horizon at accuracy 1e-05 only (--check-accuracy") == 1, claims
    # every half-peak run is integrated at the proposed controller's accuracy, whatever its source's
    for name, source_accuracy in (("halfpeak-anftsmc", 1e-5), ("halfpeak-proposed", 1e-6)):
        assert load_scenario(name.replace("halfpeak", "saturated")).simulator_config.accuracy == source_accuracy
        ran = load_scenario(str(out / "runs" / name / "scenario.yaml"))
        assert ran.simulator_config.accuracy == 1e-6 and ran.actuators.u_max is not None
    assert "inconclusive" not in claims.split("(d) proposed")[0]


def test_run_all_queues_follow_up_jobs_as_runs_end(tmp_path):
    from ffsm.diagrams.runner import Job, run_all
    missing = str(tmp_path / "no-such.yaml")  # each run ends at once with exit 2
    seen = []

    def then(d):
        seen.append(d.job.key)
        return [Job("c", missing, tmp_path / "c")] if d.job.key == "a" else []

    done = run_all([Job("a", missing, tmp_path / "a"), Job("b", missing, tmp_path / "b")], 2,
                   report=lambda line: None, then=then)
    assert [d.job.key for d in done] == ["a", "b", "c"]  # submission order
    assert sorted(seen) == ["a", "b", "c"] and all(d.returncode == 2 and d.metrics is None for d in done)


def test_run_all_runs_follow_up_jobs_before_queued_ones(tmp_path):
    """With one process, a follow-up returned by ``then`` starts before the jobs queued at
    the start (it is on the critical path), and follow-ups keep the order returned."""
    from ffsm.diagrams.runner import Job, run_all
    missing = str(tmp_path / "no-such.yaml")
    started = []

    def then(d):
        started.append(d.job.key)
        if d.job.key == "a":
            return [Job("x", missing, tmp_path / "x"), Job("y", missing, tmp_path / "y")]
        return []

    done = run_all([Job(k, missing, tmp_path / k) for k in "abc"], 1, report=lambda line: None, then=then)
    assert started == ["a", "x", "y", "b", "c"]           # the order the runs ended
    assert [d.job.key for d in done] == ["a", "b", "c", "x", "y"]  # submission order
