"""Defaults by robot (the paper's arm by its file, every other robot by the n-joint rules), every
missing field in one message with a snippet that loads, the file's joint limits (check-model,
``u_max: model``, the time outside them in metrics.json), the replay of a model with STL
collision meshes, a failed run's summary line, and a sweep spec's scenario path."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams import load_scenario, simulate
from ffsm.diagrams.cli import main, summary_line
from ffsm.diagrams.scenario import load_raw, scenario_from_dict
from ffsm.diagrams.yamlio import yaml_load
from ffsm.models.plant import PAPER_Q0
from ffsm.models.robot import load_robot
from ffsm.systems.params import ParameterError

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "tests" / "data" / "models"
PAPER = ROOT / "models" / "space_manipulator.urdf"
LIMITS = MODELS / "limits.urdf"
EIGHT = MODELS / "two_four_joint_arms.urdf"
PAPER_GAINS = ("controller.proposed.K1", "controller.proposed.K2", "controller.proposed.Gamma4")


def seven_joint_copy(tmp_path, edit=True) -> Path:
    """The paper's URDF copied; with ``edit``, the base 1 kg heavier: another 7-joint robot."""
    text = PAPER.read_text()
    if edit:
        assert text.count('<mass value="100"/>') == 1
        text = text.replace('<mass value="100"/>', '<mass value="101"/>')
    path = tmp_path / ("edited.urdf" if edit else "paper-copy.urdf")
    path.write_text(text)
    return path


def missing_error(overrides, base="healthy-proposed") -> ParameterError:
    with pytest.raises(ParameterError) as info:
        load_scenario(base, overrides)
    return info.value


def test_a_copy_of_the_papers_file_is_the_papers_arm_and_an_edited_one_is_not(tmp_path):
    same = load_scenario("healthy-proposed", {"model.url": str(seven_joint_copy(tmp_path, edit=False))})
    assert same.initial.q == PAPER_Q0.tolist() and same.disturbance.enabled is True
    assert same.controller.proposed.K1 == [1.5, 1.8, 1.5, 1.6, 1.8, 1.8, 1.2]
    assert same.end_effectors() == [("B7", (0.0, 0.0, 0.6))]
    err = missing_error({"model.url": str(seven_joint_copy(tmp_path))})
    assert err.field == ", ".join(PAPER_GAINS) + ", trajectory.offset, trajectory.amplitude"
    assert "(7 joints) is not the paper's arm" in str(err)


def test_a_7_joint_robot_that_is_not_the_papers_arm_gets_the_n_joint_rules_and_runs(tmp_path):
    url = str(seven_joint_copy(tmp_path))
    given = {
        "model.url": url,
        "trajectory.offset": [0.1, 0.9, 0.2, 0.5, 0.7, -0.1, 0.6],
        "trajectory.amplitude": [-0.05, 0.02, 0.0],
        "controller.proposed.K1": 1.5,
        "controller.proposed.K2": 1.0,
        "controller.proposed.Gamma4": 2.0,
        "horizon": 0.02,
    }
    s = load_scenario("healthy-proposed", given)
    qd0 = np.array(given["trajectory.offset"]) - 0.03  # q_d(0) = offset + Σ_k A_k
    assert_allclose(s.initial.q, qd0, rtol=0, atol=1e-15) and s.initial.v == [0.0] * 7
    assert s.disturbance.enabled is False and s.controller.proposed.Omega_init == [0.0] * 7
    assert s.trajectory.amplitude == [[-0.05, 0.02, 0.0]] * 7
    assert s.end_effectors() == [("B7", (0.0, 0.0, 0.0))]  # a body without a child, not the paper's point
    r = simulate(s, None, plots=False, handle_sigint=False)
    assert r.ok and np.all(r.logs["d"] == 0.0) and np.all(r.logs["e1"][0] == 0.0)
    # a disturbance given in part takes none of the paper's 7 rows: the other field is named
    err = missing_error({**given, "disturbance.amplitude": [0.01, 0.001]})
    assert err.field == "disturbance.frequency"


def test_a_robot_of_8_joints_gets_the_n_joint_rules(tmp_path):
    err = missing_error({"model.url": str(EIGHT)})
    assert err.field == ", ".join(PAPER_GAINS) + ", trajectory.offset, trajectory.amplitude"
    assert "(8 joints)" in str(err)
    s = load_scenario(
        "healthy-proposed",
        {
            "model.url": str(EIGHT),
            "trajectory.offset": 0.2,
            "trajectory.amplitude": [[-0.1, 0.0, 0.0]],
            "controller.proposed.K1": 1.5,
            "controller.proposed.K2": 1.0,
            "controller.proposed.Gamma4": 2.0,
            "controller.kind": "proposed",
            "horizon": 0.01,
        },
    )
    assert s.robot().n == 8 and s.initial.q == [0.1] * 8 and s.initial.v == [0.0] * 8
    assert s.disturbance.enabled is False and s.actuators.u_max is None
    assert s.bound.rho0 == [0.15] * 8 and s.controller.proposed.Omega_init == [0.0] * 8
    assert s.end_effectors() == [("left_l4", (0.0, 0.0, 0.0)), ("right_l4", (0.0, 0.0, 0.0))]
    r = simulate(s, None, plots=False, handle_sigint=False)
    assert r.ok and r.logs["e1"].shape == (11, 8) and np.all(r.logs["e1"][0] == 0.0) and np.all(r.logs["d"] == 0.0)
    # the baselines' per-joint gains likewise, all at once
    err = missing_error(
        {
            "model.url": str(EIGHT),
            "controller.kind": "anftsmc",
            "trajectory.offset": 0.2,
            "trajectory.amplitude": [[-0.1, 0.0, 0.0]],
        }
    )
    assert err.field == "controller.anftsmc.Ka, controller.anftsmc.Kb"


def test_the_missing_fields_message_names_them_all_and_its_snippet_loads(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"model:\n  url: {EIGHT}\ndisturbance:\n  enabled: true\nhorizon: 0.01\n")
    with pytest.raises(ParameterError) as info:
        load_scenario(scenario)
    text = str(info.value)
    head, *snippet = text.splitlines()
    assert head.startswith(
        "disturbance.amplitude, disturbance.frequency, controller.proposed.K1, "
        "controller.proposed.K2, controller.proposed.Gamma4, trajectory.offset, "
        "trajectory.amplitude: must be given: the model"
    )
    # each field's line under a comment saying what it holds and how it may be written short
    lines = {ln.split(":")[0].strip(): snippet[i - 1] for i, ln in enumerate(snippet) if not ln.strip().startswith("#")}
    assert all(lines[k].strip().startswith("# ") for k in ("offset", "amplitude", "frequency", "K1"))
    # the one-number hint where one number is accepted (a vector), the one-row hint for n x K fields
    for key in ("offset", "K1", "K2", "Gamma4"):
        assert "a list of 8, or one number for every joint" in lines[key]
    for key in ("amplitude", "frequency"):
        assert "8 rows, or one row for every joint" in lines[key] and "one number" not in lines[key]
    assert "\n".join(snippet).count("amplitude:") == 2  # the disturbance's and the trajectory's
    # the snippet is YAML that, added to the scenario, makes it load
    body = yaml_load(data="\n".join(snippet))
    assert body["trajectory"]["amplitude"] == [[0.0, 0.0, 0.0]] * 8
    assert body["controller"]["proposed"]["K1"] == [1.5] * 8
    raw = load_raw(scenario)
    for block, fields in body.items():
        for key, value in fields.items():
            raw.setdefault(block, {}).update(value if block == "controller" else {key: value})
    raw["controller"] = {"proposed": body["controller"]["proposed"]}
    s = scenario_from_dict(raw)
    assert s.robot().n == 8 and s.disturbance.enabled is True and s.disturbance.amplitude == [[0.0]] * 8
    # on the command line: exit 2, no traceback, nothing written
    assert main(["run", str(scenario), "--out", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()


def test_one_number_for_an_amplitude_is_refused_with_the_forms_it_takes():
    with pytest.raises(ParameterError, match=r"^trajectory.amplitude: must be a list \(got 0.1\)"):
        load_scenario("planar-proposed", {"trajectory.amplitude": 0.1})
    s = load_scenario("planar-proposed", {"trajectory.amplitude": [0.1, 0.0, 0.0], "initial": {}})  # one row: all
    assert s.trajectory.amplitude == [[0.1, 0.0, 0.0]] * 2


def test_a_defaulted_q0_says_where_it_came_from():
    """The paper's arm with its own trajectory and no initial.q: the error is on Section 4's q(0),
    and says so."""
    with pytest.raises(ParameterError) as info:
        load_scenario("healthy-proposed", {"trajectory.offset": 1.0, "trajectory.amplitude": [0.0, 0.0, 0.0]})
    msg = str(info.value)
    assert msg.startswith("initial.q: initial error must lie inside the initial bound, |e1_1(0)| < rho(0) = 0.15")
    assert "initial.q is not in the scenario: it defaults to Section 4's q(0)" in msg and msg.count("\n") == 0
    with pytest.raises(ParameterError) as info:  # given by the user: no such note
        load_scenario(
            "healthy-proposed",
            {"trajectory.offset": 1.0, "trajectory.amplitude": [0.0, 0.0, 0.0], "initial.q": PAPER_Q0.tolist()},
        )
    assert "not in the scenario" not in str(info.value)


def test_the_files_limits_are_read_and_equal_pinocchios():
    import pinocchio as pin

    robot = load_robot(str(LIMITS))
    j1, j2 = robot.joints
    assert (j1.position_limits, j1.velocity_limits, j1.effort_limit) == ((-0.2, 0.5), (-0.3, 0.3), 12.0)
    assert (j2.position_limits, j2.velocity_limits, j2.effort_limit) == ((-math.inf, math.inf), (-2.0, 2.0), 7.0)
    model = pin.buildModelFromUrdf(str(LIMITS), pin.JointModelFreeFlyer())
    j = model.joints[model.getJointId("j1")]
    assert (model.lowerPositionLimit[j.idx_q], model.upperPositionLimit[j.idx_q]) == (-0.2, 0.5)
    assert model.velocityLimit[j.idx_v] == 0.3 and model.effortLimit[j.idx_v] == 12.0
    assert model.effortLimit[model.joints[model.getJointId("j2")].idx_v] == 7.0
    # declared actuators (transmissions): Drake's effort limits, read before ffsm removes them
    planar = load_robot("package://ffsm_models/planar_two_link.urdf")
    assert [j.effort_limit for j in planar.joints] == [1000.0, 1000.0]


def test_check_model_lists_the_limits(capsys):
    from ffsm.models.check import format_report

    assert main(["check-model", str(LIMITS), "--json", "--samples", "1"]) == 0
    report = json.loads(capsys.readouterr().out)
    j1, j2 = report["model"]["joints"]
    assert j1["position_limits"] == [-0.2, 0.5] and j1["velocity_limits"] == [-0.3, 0.3] and j1["effort_limit"] == 12
    assert j2["position_limits"] == [None, None] and j2["velocity_limits"] == [-2, 2] and j2["effort_limit"] == 7
    assert report["checks"]["pinocchio"]["status"] == "pass"
    text = format_report(report)
    assert (
        "joint j1: revolute" in text
        and "limits: position [-0.2, 0.5] rad, velocity [-0.3, 0.3] rad/s, effort 12 N·m" in text
    )
    assert "limits: position none, velocity [-2, 2] rad/s, effort 7 N·m" in text


def test_u_max_model_takes_the_files_effort_limits(tmp_path, capsys):
    gains = {
        "controller.proposed.K1": 1.5,
        "controller.proposed.K2": 1.0,
        "controller.proposed.Gamma4": 2.0,
        "trajectory.offset": 0.1,
        "trajectory.amplitude": [0.0, 0.0, 0.0],
    }
    s = load_scenario("healthy-proposed", {"model.url": str(LIMITS), "actuators.u_max": "model", **gains})
    assert s.actuators.u_max == [12.0, 7.0]
    assert "- 12.0" in s.to_yaml() or "[12.0, 7.0]" in s.to_yaml()  # the rerun holds the numbers
    assert load_scenario("planar-proposed", {"actuators.u_max": "model"}).actuators.u_max == [1000.0, 1000.0]
    with pytest.raises(ParameterError, match=r"^actuators.u_max: must be numbers .* or model \(the model file's"):
        load_scenario("planar-proposed", {"actuators.u_max": "Model"})
    # a joint without an effort limit: exit 2 naming it
    no_effort = tmp_path / "no_effort.urdf"
    no_effort.write_text(LIMITS.read_text().replace('<limit effort="7" velocity="2"/>', ""))
    assert (
        main(
            [
                "run",
                "healthy-proposed",
                "--out",
                str(tmp_path / "out"),
                "--set",
                f"model.url={no_effort}",
                "--set",
                "actuators.u_max=model",
                *[f"--set={k}={v}" for k, v in gains.items()],
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert (
        err.startswith(
            "ffsm: error: actuators.u_max: model: takes the file's effort limits, but joint 'j2' of the model has none"
        )
        and err.count("\n") == 1
    )
    assert not (tmp_path / "out").exists()


def test_a_run_that_leaves_its_position_limit_reports_the_time_outside(tmp_path):
    """q_d,1 = 0.6 − 0.2 e^(−10 t), started on it at its rate 2 rad/s, passes j1's upper limit
    0.5 rad at t = ln(2)/10 = 0.069 s, and its rate falls below j1's 0.3 rad/s at ln(2/0.3)/10 =
    0.190 s; the continuous plant does not stop the joint. The times outside equal the log's
    samples outside the limits (by hand) times the 1 ms period."""
    s = load_scenario(
        "healthy-proposed",
        {
            "model.url": str(LIMITS),
            "horizon": 0.25,
            "trajectory.offset": [0.6, 0.0],
            "trajectory.rate": [10.0, 2.0, 3.0],
            "trajectory.amplitude": [[-0.2, 0.0, 0.0], [0.0, 0.0, 0.0]],
            "initial.v": [2.0, 0.0],
            "controller.proposed.K1": 1.5,
            "controller.proposed.K2": 1.0,
            "controller.proposed.Gamma4": 2.0,
        },
    )
    r = simulate(s, tmp_path / "run", handle_sigint=False, plots=False)
    assert r.ok and r.metrics["bound_held"]
    m = json.loads((tmp_path / "run" / "metrics.json").read_text())
    log = np.load(tmp_path / "run" / "log.npz")
    q, v = log["x"][:, 7:9], log["x"][:, 9 + 6 :]
    by_hand_q = [np.sum((q[:, 0] < -0.2) | (q[:, 0] > 0.5)) * 1e-3, 0.0]
    by_hand_v = [np.sum(np.abs(v[:, 0]) > 0.3) * 1e-3, np.sum(np.abs(v[:, 1]) > 2.0) * 1e-3]
    assert m["time_outside_position_limits_s"] == pytest.approx(by_hand_q, abs=1e-12)
    assert m["time_outside_velocity_limits_s"] == pytest.approx(by_hand_v, abs=1e-12)
    # the joint tracks q_d (|e1| < rho): outside from about when q_d leaves the limits
    assert abs(m["time_outside_position_limits_s"][0] - (0.25 - math.log(2) / 10)) < 0.01 and q[:, 0].max() > 0.55
    assert abs(m["time_outside_velocity_limits_s"][0] - math.log(2 / 0.3) / 10) < 0.02
    assert m["position_limits"] == [[-0.2, 0.5], [None, None]] and m["velocity_limits"] == [[-0.3, 0.3], [-2, 2]]
    tp, tv = m["time_outside_position_limits_s"][0], m["time_outside_velocity_limits_s"][0]
    assert f"; outside the file's limits: position j1 {tp:.3g} s, velocity j1 {tv:.3g} s; wrote " in summary_line(r)
    from ffsm.diagrams.plots import plot_run

    assert plot_run(s, r.logs, tmp_path, figures=["joint_motion"]) == [tmp_path / "joint_motion.png"]
    assert (tmp_path / "joint_motion.png").stat().st_size > 10_000


STL = """solid tiny
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 0.1 0 0
  vertex 0 0.1 0
 endloop
endfacet
endsolid tiny
"""


def test_the_replay_of_an_arm_with_stl_collision_meshes_is_written(tmp_path, capsys):
    from test_replay import meshcat_commands

    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tiny.stl").write_text(STL)
    text = LIMITS.read_text()
    collision = '<collision><geometry><mesh filename="meshes/tiny.stl"/></geometry></collision>'
    text = text.replace("</link>", f"  {collision}\n  </link>")
    (tmp_path / "stl_arm.urdf").write_text(text)
    gains = {
        "controller.proposed.K1": 1.5,
        "controller.proposed.K2": 1.0,
        "controller.proposed.Gamma4": 2.0,
        "trajectory.offset": 0.1,
        "trajectory.amplitude": [0.0, 0.0, 0.0],
    }
    code = main(
        [
            "run",
            "healthy-proposed",
            "--horizon",
            "0.02",
            "--no-plots",
            "--replay",
            "--out",
            str(tmp_path / "run"),
            "--set",
            f"model.url={tmp_path / 'stl_arm.urdf'}",
            *[f"--set={k}={v}" for k, v in gains.items()],
        ]
    )
    out = capsys.readouterr().out
    assert code == 0 and "no replay.html" not in out
    html = (tmp_path / "run" / "replay.html").read_text()
    objects = {c["path"] for c in meshcat_commands(html) if c.get("type") == "set_object"}
    assert any(p.endswith("/upper") or "/upper/" in p for p in objects) and "/ffsm/end_effector_path" in objects


def test_a_replay_that_cannot_be_written_is_said_in_the_summary_line(tmp_path, monkeypatch, capsys):
    import importlib

    sim = importlib.import_module("ffsm.diagrams.simulate")
    long = "no free port for Meshcat between 7000 and 7099 on this machine; " + "x" * 300 + " END"
    monkeypatch.setattr(sim, "write_replay", lambda *a, **k: (_ for _ in ()).throw(RuntimeError(long)))
    assert (
        main(["run", "healthy-afsmtc", "--horizon", "0.002", "--no-plots", "--replay", "--out", str(tmp_path / "r")])
        == 0
    )
    out, err = capsys.readouterr()
    (line,) = out.splitlines()
    assert f"; no replay.html: RuntimeError: {long}; wrote " in line and err == ""


def test_a_failed_runs_summary_says_it_failed_when_and_why():
    from ffsm.diagrams.simulate import RunResult

    s = load_scenario("healthy-afsmtc", {"horizon": 0.1})
    metrics = {
        "samples": 1,
        "t_end_s": 0.0,
        "wall_time_s": 0.1,
        "realtime_factor": 0.0,
        "bound_held": True,
        "max_abs_z": [0.0] * 7,
    }
    failure = {"cause": "simulation error: use a discrete plant", "t": 0.0}
    line = summary_line(RunResult(s, {}, metrics, failure, out=Path("results/x")))
    assert line.startswith("healthy-afsmtc: FAILED at t = 0 s (simulation error: use a discrete plant)")
    assert "bound held" not in line and "no bound verdict (nothing simulated)" in line
    later = summary_line(
        RunResult(
            s,
            {},
            {**metrics, "samples": 51, "t_end_s": 0.05, "max_abs_z": [0.5] * 7},
            {**failure, "t": 0.05},
            out=Path("results/x"),
        )
    )
    assert "FAILED at t = 0.05 s" in later and "over the partial log 0-0.05 s: bound held: True, max |z| = 0.5" in later


def test_a_sweep_specs_scenario_is_relative_to_the_spec_file(tmp_path, monkeypatch):
    from ffsm.diagrams.sweeps.spec import expand, load_spec
    from ffsm.diagrams.sweeps.sweep import sweep

    (tmp_path / "study" / "scenarios").mkdir(parents=True)
    (tmp_path / "study" / "scenarios" / "short.yaml").write_text("base: healthy-afsmtc\nhorizon: 0.003\n")
    spec = tmp_path / "study" / "spec.yaml"
    spec.write_text(
        "scenario: scenarios/short.yaml\nvariants:\n  a: {}\n  b: {scenario: scenarios/short.yaml, bound.l0: 3.0}\n"
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    loaded = load_spec(spec)
    target = str((tmp_path / "study" / "scenarios" / "short.yaml").resolve())
    assert loaded.scenario == target and loaded.variants["b"]["scenario"] == target
    assert [c.resolved.horizon for c in expand(loaded)] == [0.003, 0.003]
    df = sweep(str(spec), tmp_path / "out", workers=0, plots=False)
    assert list(df["status"]) == ["ok", "ok"]
    # a path that only the working directory has is refused, and the message says why
    (elsewhere / "scenarios").mkdir()
    (elsewhere / "scenarios" / "here.yaml").write_text("base: healthy-afsmtc\n")
    spec.write_text("scenario: scenarios/here.yaml\n")
    with pytest.raises(ParameterError, match=r"^scenario: unknown scenario name or file.*relative to the spec file's"):
        load_spec(spec)
