"""A task_space run end to end: the proposed controller in closed loop on the shipped path, what
the run writes of its plan, and bad paths (exit 2 with a one-line message, nothing written; exit
3 with when and why, the plan up to there kept)."""

import json

import numpy as np
import pytest
import yaml

from ffsm.diagrams import load_scenario, simulate
from ffsm.diagrams.cli import main
from ffsm.diagrams.plots import plot_run

DUAL = {
    "model": {"url": "package://ffsm_models/dual_arm.urdf"},
    "controller": {"kind": "proposed", "proposed": {"K1": 1.5, "K2": 1.0, "Gamma4": 2.0}},
    "bound": {"rho0": 0.01},
}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The shipped scenario to 1 s (plan and closed loop: 2.5 s of CPU), not the 2 s of the
    issue: its worst part, right after 0.5 s, where the end-effector error rides the joints'
    shrinking bound (at 2 s, `ffsm run task-space-proposed --horizon 2`: 0.76 mm after 0.5 s, 0.91 mm
    before)."""
    out = tmp_path_factory.mktemp("task-space") / "run"
    return simulate(load_scenario("task-space-proposed", {"horizon": 1.0}), out, plots=False)


def test_the_proposed_controller_follows_the_path_within_1_mm_after_0_5_s(run):
    assert run.ok
    t, logs = run.logs["t"], run.logs
    err = logs["ee_position_error"][:, 0]
    assert err[t > 0.5].max() <= 1e-3
    assert err.max() > 1e-5  # the disturbance does push it off
    # the logged errors are the forward kinematics of the logged states against the planned ones
    assert np.allclose(
        err, np.linalg.norm(logs["ee_actual"][:, :3] - logs["ee_planned"][:, :3], axis=1), rtol=0, atol=1e-12
    )
    assert np.abs(logs["ee_planned"][:, :3] - logs["ee_path"]).max() <= 1e-6
    # the real base follows the planned one (the joints track q_d, the momentum stays zero)
    m = run.metrics["task_space"]
    assert (
        abs(m["base_attitude_change_max_rad"] - m["planned_base_attitude_change_max_rad"])
        < 0.05 * m["planned_base_attitude_change_max_rad"]
    )


def test_a_run_writes_its_plan(run):
    from ffsm.diagrams.metrics import TASK_SPACE_METRICS, is_metric_name

    m = json.loads((run.out / "metrics.json").read_text())["task_space"]
    assert tuple(m) == TASK_SPACE_METRICS and all(is_metric_name(f"task_space.{k}") for k in m)
    logs = np.load(run.out / "log.npz")
    t = logs["t"]
    assert m["ee_position_error_max_m"] == pytest.approx(logs["ee_position_error"].max(), rel=1e-12)
    assert m["ee_position_error_rms_m"] == pytest.approx(np.sqrt(np.mean(logs["ee_position_error"] ** 2)), rel=1e-12)
    assert m["ee_position_error_max_after_0_5s_m"] <= 1e-3 and m["path_error_max_m"] <= 1e-6
    assert 0.1 < m["jstar_min_singular_value"] == pytest.approx(logs["jstar_sigma_min"].min(), rel=1e-12)
    assert m["joint_motion_rad"] > 0.1 and m["peak_abs_qdot_d"] > 0.05
    assert logs["ee_planned"].shape == logs["ee_actual"].shape == (len(t), 6)
    assert logs["base_planned"].shape == (len(t), 7)
    files = plot_run(run.scenario, run.logs, run.out, figures=("end_effector_path", "base_attitude"))
    assert [f.name for f in files] == ["end_effector_path.png", "base_attitude.png"]
    assert all(f.stat().st_size > 10_000 for f in files)
    assert (
        plot_run(
            load_scenario("healthy-proposed"),
            {"t": t, **{k: logs[k] for k in ("x", "e1")}},
            run.out,
            figures=("end_effector_path", "base_attitude"),
        )
        == []
    )  # a joint-space run draws neither


def _scenario(tmp_path, raw):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(raw))
    return str(path)


def _dual(paths, q=(0.0, 0.45, -0.95, 0.0, 0.45, -0.95), **kw):
    return {**DUAL, "initial": {"q": list(q)}, "trajectory": {"kind": "task_space", "paths": paths, **kw}}


BAD_INPUT = {
    "no such body": (
        {
            "base": "task-space-proposed",
            "trajectory": {"paths": [{"body": "B9", "times": [0.0, 1.0], "positions": [[0.0, 0.0, 2.0]]}]},
        },
        "trajectory.paths[0].body: must name a body of the model: B0, B1, B2, B3, B4, B5, B6, B7 (got 'B9')",
    ),
    "orientation on a 3-joint arm": (
        _dual(
            [
                {
                    "body": "left_tool",
                    "times": [0.0, 1.0],
                    "positions": [[0.0, 1.7, 0.0]],
                    "orientations": [[0.0, 0.0, 0.0]],
                }
            ]
        ),
        "trajectory.paths[0].orientations: need an arm of at least 6 joints to left_tool "
        "(it has 3: left_shoulder_yaw, left_shoulder_pitch, left_elbow); give positions only",
    ),
    "a first point 10 cm away": (
        _dual([{"body": "left_tool", "times": [0.0, 1.0], "positions": [[0.1, 1.68901, -0.02223], [0.0, 1.7, 0.0]]}]),
        "trajectory.paths[0].positions[0]: must lie within 1 mm of the point at the initial "
        "state, [0, 1.68901, -0.02223] m (100 mm away)",
    ),
    "more rows than joints": (
        _dual(
            [
                {"body": b, "times": [0.0, 1.0], "positions": [[0.0, 0.0, 0.0]]}
                for b in ("left_tool", "right_tool", "left_arm")
            ]
        ),
        "trajectory.paths: ask 9 rows (3 per position, 6 with an orientation) of a model of 6 joints; give at most 6",
    ),
    "times that do not increase": (
        {
            "base": "task-space-proposed",
            "trajectory": {
                "paths": [
                    {
                        "body": "B7",
                        "point": [0.0, 0.0, 0.6],
                        "times": [0.0, 1.0, 1.0],
                        "positions": [[0.0, 0.0, 2.0]] * 2,
                    }
                ]
            },
        },
        "trajectory.paths[0].times: times must increase strictly (t[2] = 1 after t[1] = 1)",
    ),
    "no initial.q on a model of 6 joints": (
        {
            **DUAL,
            "trajectory": {
                "kind": "task_space",
                "paths": [{"body": "left_tool", "times": [0.0, 1.0], "positions": [[0.0, 1.7, 0.0]]}],
            },
        },
        "initial.q: must be given with a task_space trajectory on a model of 6 joints (the plan starts from it)",
    ),
    "an unknown null space": (
        {"base": "task-space-proposed", "trajectory": {"null_space": "reaction"}},
        "trajectory.null_space: must be one of minimum_velocity, base_attitude (got 'reaction')",
    ),
}


@pytest.mark.parametrize("case", list(BAD_INPUT))
def test_a_bad_path_is_exit_2_with_one_line_and_writes_nothing(case, tmp_path, capsys):
    raw, message = BAD_INPUT[case]
    out = tmp_path / "out"
    assert main(["run", _scenario(tmp_path, raw), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "Traceback" not in err
    assert not out.exists()


# the dual arm: left_tool starts at [0, 1.689, -0.022] m, its arm reaches 1.3 m from left_shoulder_yaw
FAILS = {
    "out of reach": (
        _dual([{"body": "left_tool", "times": [0.0, 1.5], "positions": [[0.0, 2.5, 0.0]]}]),
        "task_space: trajectory.paths[0] (left_tool): out of reach: the path's point at t = 0.4217 s is "
        "1.303 m from the arm's first joint left_shoulder_yaw, beyond the arm's reach 1.3 m (the plan "
        "stops at t = 0.4163 s, J*'s smallest singular value 0.00146)",
        0.41627,
    ),
    # elbow bent the other way: moving the tool out crosses J*'s singularity at an elbow of 0.0213 rad,
    # before the kinematic one at 0 (where J*'s smallest singular value is 4.5e-3): a dynamic singularity
    "a dynamic singularity": (
        _dual(
            [
                {"body": "left_tool", "times": [0.0, 1.0], "positions": [[0.0, 1.7271, 0.3962]]},
                {"body": "right_tool", "times": [0.0, 1.0], "positions": [[0.0, -1.689015, 0.02223]]},
            ],
            q=(0.0, 0.3, 0.2, 0.0, 0.45, -0.95),
        ),
        "task_space: J*'s smallest singular value",
        None,
    ),
}


@pytest.mark.parametrize("case", list(FAILS))
def test_a_path_that_cannot_be_followed_is_exit_3_with_when_and_why(case, tmp_path, capsys):
    raw, message, t_fail = FAILS[case]
    out = tmp_path / "out"
    assert main(["run", _scenario(tmp_path, {**raw, "horizon": 1.5}), "--out", str(out), "--no-plots"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["partial"] and metrics["failure"]["cause"] in err
    t = metrics["failure"]["t"]
    if t_fail is not None:
        assert t == pytest.approx(t_fail, abs=1e-4)
    else:
        assert "< min_singular_value = 0.001 at t = " in err and 0.9e-3 < metrics["failure"]["sigma_min"] < 1e-3
        assert 0.3 < t < 0.45
    logs = np.load(out / "log.npz")  # the plan up to its failure (no closed loop on it)
    assert logs["plan_t"][-1] == pytest.approx(t) and logs["t"][-1] == 0.0
    assert logs["plan_q"].shape == (len(logs["plan_t"]), 13) and logs["plan_sigma_min"][0] > 0.03


def test_the_planned_torques_drive_the_plant_along_the_plan(run):
    """u_plan at the planned state, applied to Drake's plant (its forward dynamics, the base free):
    the joints accelerate as q̈_d, and the base velocity used is the zero-momentum one."""
    from ffsm.models.jacobian import base_response
    from ffsm.models.robot import build_plant

    plant, robot = build_plant(run.scenario.model.url)
    ctx = plant.CreateDefaultContext()
    logs = run.logs
    for i in range(0, len(logs["t"]), 97):
        plant.SetPositions(ctx, np.concatenate([logs["base_planned"][i], logs["qd"][i]]))
        qdot = logs["dqd"][i]
        plant.SetVelocities(ctx, np.concatenate([base_response(plant, ctx) @ qdot, qdot]))
        plant.get_actuation_input_port().FixValue(ctx, logs["u_plan"][i])
        vdot = plant.EvalTimeDerivatives(ctx).get_generalized_velocity().CopyToVector()
        assert np.abs(vdot[6:] - logs["ddqd"][i]).max() < 1e-9 * max(1.0, np.abs(logs["ddqd"][i]).max())
    m = run.metrics["task_space"]
    assert m["planned_torque_peak"] == pytest.approx(np.abs(logs["u_plan"]).max()) and m["planned_torque_peak"] > 1.0


def test_the_replay_draws_the_planned_path_beside_the_actual_one(run, tmp_path):
    from test_replay import meshcat_commands

    out = tmp_path / "r.html"
    assert main(["replay", str(run.out), "--out", str(out), "--fps", "5"]) == 0
    lines = {
        c["path"]: c
        for c in meshcat_commands(out.read_text())
        if c.get("type") == "set_object" and c["path"].startswith("/ffsm/")
    }
    assert {"/ffsm/end_effector_path", "/ffsm/planned_path_1"} <= set(lines)
    geom = lines["/ffsm/planned_path_1"]["object"]["geometries"][0]["data"]["attributes"]["position"]
    pts = np.frombuffer(getattr(geom["array"], "data", geom["array"]), dtype="<f4").reshape(-1, 3)
    assert len(pts) == len(run.logs["t"])
    assert np.abs(pts - run.logs["ee_planned"][:, :3]).max() < 1e-5  # float32
