"""Your own robot through the whole loop: every controller kind on the planar and dual-arm
models, the proposed law by hand for n = 2, one joint, a prismatic joint, actuators in
another order, the per-joint fields (one number, wrong length, missing), the replay of
several arms against Pinocchio, and sweeps across robots."""

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from test_replay import meshcat_commands, quat_xyzw_to_matrix

from ffsm.diagrams import build_diagram, load_scenario, simulate
from ffsm.diagrams.cli import main
from ffsm.systems.params import ParameterError

DATA = Path(__file__).resolve().parent.parent / "data"
MODELS = DATA / "models"
PLANAR = "package://ffsm_models/planar_two_link.urdf"
DUAL = "package://ffsm_models/dual_arm.urdf"


def planar(overrides=None):
    return load_scenario("planar-proposed", {"horizon": 0.2, **(overrides or {})})


def dual(overrides=None, name="dual-arm-proposed"):
    return load_scenario(name, {"horizon": 0.2, **(overrides or {})})


KINDS = {
    "proposed": {},
    "afsmtc": {"controller.proposed.ppc_term": False},
    "ftsmc": {"controller.kind": "ftsmc", "controller.ftsmc.alpha1": 0.6, "controller.ftsmc.beta1": 1.0},
    "anftsmc": {"controller.kind": "anftsmc", "controller.anftsmc.Ka": 0.8, "controller.anftsmc.Kb": 0.8},
    "computed-torque": {"controller.kind": "computed-torque", "controller.params": {"Kp": 100.0, "Kd": 20.0}},
}


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("make", [planar, dual], ids=["planar", "dual-arm"])
def test_every_controller_kind_closes_the_loop(make, kind):
    r = simulate(make(KINDS[kind]), None, plots=False, handle_sigint=False)
    n = r.scenario.robot().n
    assert r.ok and r.logs["e1"].shape == (201, n) and r.logs["u_c"].shape == (201, n)
    assert r.metrics["joints"] == r.scenario.robot().joint_names and len(r.metrics["IAE"]) == n
    # the errors shrink: the loop is closed on the model's own joints
    assert np.all(np.abs(r.logs["e1"][-1]) < np.abs(r.logs["e1"][0]) + 1e-9)


def test_proposed_command_equals_eqs_26_to_30_by_hand_for_two_joints():
    """u_c of the proposed law at one state of the planar model, written out for n = 2 from
    eqs. (13)-(15), (24)-(30) with K1 = 1.5, K2 = 1.0, Γ4 = 2.0 and Table 2's other gains,
    H0 and c0 from the controller's nominal model."""
    s = planar()
    _, h = build_diagram(s)
    ctrl = h.controller
    x = np.zeros(17)
    x[0], x[7:9] = 1.0, [0.42, 1.03]
    x[9:15] = [0.01, -0.02, 0.03, 0.05, -0.04, 0.02]
    x[15:17] = [0.2, -0.3]
    qd, dqd, ddqd = np.array([0.45, 1.1]), np.array([0.1, -0.25]), np.array([0.3, 0.1])
    rho = np.array([0.1, 0.12])
    chat, Omega = np.array([0.01, 0.02, 0.03]), np.array([0.0, 0.0])
    ctx = ctrl.CreateDefaultContext()
    for name, v in zip(("x", "q_d", "qdot_d", "qddot_d", "rho", "delta_c"), (x, qd, dqd, ddqd, rho, np.zeros(2))):
        ctrl.GetInputPort(name).FixValue(ctx, v)
    ctx.SetContinuousState(np.concatenate([chat, Omega]))
    got = ctrl.GetOutputPort("u_c").Eval(ctx)
    H0, c0 = ctrl.nominal_dynamics(x)
    # eq. (13)-(15): the NFTSS, both joints far from 0 (|e1i| > ε0: s_ρ = sig^(p/q)(e1))
    e1, e2 = [x[7] - qd[0], x[8] - qd[1]], [x[15] - dqd[0], x[16] - dqd[1]]
    K1, K2, a = [1.5, 1.5], [1.0, 1.0], 11 / 13
    r = math.hypot(*e1)  # 0.0762 < 1: σ1 = 0
    N = 1 + 2 * 5 / math.pi * math.atan(2 * r**3)
    Nd = 2 * 5 / math.pi * 2 * 3 * r * (e1[0] * e2[0] + e1[1] * e2[1]) / (1 + (2 * r**3) ** 2)
    sig = [math.copysign(abs(e) ** a, e) for e in e1]
    sig_dot = [a * abs(e) ** (a - 1) * v for e, v in zip(e1, e2)]
    W = [K1[i] * e1[i] + K2[i] * sig[i] for i in range(2)]
    A = [K1[i] * e2[i] + K2[i] * sig_dot[i] for i in range(2)]
    sv = [e2[i] + N * W[i] for i in range(2)]
    ns = math.hypot(*sv)
    sigma2 = 0.0 if ns < 1 else 9 / 7
    G = 1 + 0.3 - 0.3 * math.exp(-5 * ns**3)
    q, v = x[7:9], x[15:17]
    Theta = [1.0, q @ q, (v @ v) ** 2]
    adapt = sum(c * t for c, t in zip(chat, Theta)) / (2 * 0.4**2)
    z = [e1[i] / rho[i] for i in range(2)]
    acc_eq = [ddqd[i] - N * A[i] - Nd * W[i] for i in range(2)]  # eq. (24)/(27)
    acc_r = [
        G
        * (
            0.8 * math.copysign(abs(sv[i]) ** (1 + sigma2), sv[i])
            + 0.5 * math.copysign(abs(sv[i]) ** (9 / 13), sv[i])
            + 0.5 * sv[i]
        )
        + 2.0 * z[i] * math.tan(math.pi * z[i] / 2) * sv[i]
        + adapt * sv[i]
        for i in range(2)
    ]  # eq. (28)
    acc_s = [0.1 * Omega[i] + 0.5 * sv[i] for i in range(2)]  # eq. (29)
    u = c0 + H0 @ np.array(acc_eq) - H0 @ np.array(acc_r) - H0 @ np.array(acc_s)  # eq. (26)
    assert_allclose(got, u, rtol=1e-12, atol=1e-12)
    assert abs(got).max() > 0.1


@pytest.mark.parametrize(
    "model, q0, traj",
    [
        ("one_joint.urdf", [0.05], {"trajectory.offset": [0.3], "trajectory.amplitude": [[-0.2, 0.0, 0.0]]}),
        (
            "prismatic.urdf",
            [0.2, 0.02],
            {"trajectory.offset": [0.3, 0.1], "trajectory.amplitude": [[-0.1, 0, 0], [-0.05, 0, 0]]},
        ),
    ],
)
def test_one_joint_and_a_prismatic_joint_build_run_and_replay(model, q0, traj, tmp_path):
    s = load_scenario(
        "healthy-proposed",
        {
            "model.url": str(MODELS / model),
            "horizon": 0.3,
            "initial.q": q0,
            "controller.proposed.K1": 1.5,
            "controller.proposed.K2": 1.0,
            "controller.proposed.Gamma4": 2.0,
            **traj,
        },
    )
    r = simulate(s, tmp_path / "run", plots=True, replay=True)
    n = len(q0)
    assert r.ok and r.logs["x"].shape == (301, 13 + 2 * n) and r.metrics["bound_held"]
    assert r.metrics["joint_units"] == (["rad"] if n == 1 else ["rad", "m"])
    for f in ("position_errors.png", "torques.png", "replay.html", "log.npz", "metrics.json"):
        assert (tmp_path / "run" / f).is_file(), f
    html = (tmp_path / "run" / "replay.html").read_text()
    objects = {c["path"] for c in meshcat_commands(html) if c.get("type") == "set_object"}
    assert "/ffsm/end_effector_path" in objects and any("/base/" in p for p in objects)
    # rerun exactly from the written scenario
    again = simulate(load_scenario(tmp_path / "run" / "scenario.yaml"), None, plots=False)
    assert np.array_equal(again.logs["x"], r.logs["x"])


def test_commands_reach_the_right_joints_when_actuators_are_declared_in_another_order(monkeypatch):
    """A constant command in joint order through the diagram (saturation, disturbance sum,
    the joints-to-actuators gain) gives the joint accelerations Pinocchio gives for those
    torques applied to the joints of the same names."""
    import pinocchio as pin

    monkeypatch.syspath_prepend(str(DATA))
    tau = [1.0, -2.0, 0.5]
    s = load_scenario(
        "healthy-proposed",
        {
            "model.url": str(MODELS / "reordered_actuators.urdf"),
            "controller.kind": "user_controller:ConstantTorque",
            "controller.params": {"tau": tau},
            "trajectory.offset": 0.0,
            "trajectory.amplitude": [[0.0, 0.0, 0.0]],
        },
    )
    diagram, h = build_diagram(s)
    assert any(sys_.get_name() == "joints_to_actuators" for sys_ in diagram.GetSystems())
    ctx = diagram.CreateDefaultContext()
    plant_ctx = h.plant.GetMyMutableContextFromRoot(ctx)
    x = np.zeros(19)
    x[0], x[7:10] = 1.0, [0.3, -0.5, 0.8]
    h.plant.SetPositionsAndVelocities(plant_ctx, x)
    derivatives = h.plant.EvalTimeDerivatives(plant_ctx).CopyToVector()  # its input through the diagram
    vdot = derivatives[10:]  # [q̇ (10), v̇ (9)]: v̇ = [base (6), joints]
    model = pin.buildModelFromUrdf(str(MODELS / "reordered_actuators.urdf"), pin.JointModelFreeFlyer())
    model.gravity.linear = np.zeros(3)
    data = model.createData()

    def accelerations(torque_of):
        qp = np.concatenate([x[4:7], x[1:4], x[:1], np.zeros(3)])
        u = np.zeros(model.nv)
        for name, q in zip(("j1", "j2", "j3"), x[7:10]):
            j = model.joints[model.getJointId(name)]
            qp[j.idx_q], u[j.idx_v] = q, torque_of[name]
        a = pin.aba(model, data, qp, np.zeros(model.nv), u)
        return np.array([a[model.joints[model.getJointId(n)].idx_v] for n in ("j1", "j2", "j3")])

    assert_allclose(vdot[6:], accelerations(dict(zip(("j1", "j2", "j3"), tau))), rtol=1e-10, atol=1e-12)
    # fed straight into the actuation input (declared a3, a1, a2) the torques would land elsewhere
    assert not np.allclose(vdot[6:], accelerations(dict(zip(("j3", "j1", "j2"), tau))), rtol=1e-3)


def test_one_number_stands_for_every_joint():
    a = planar({"controller.proposed.K1": 1.5, "actuators.u_max": 80.0, "bound.rho0": 0.2})
    b = planar({"controller.proposed.K1": [1.5, 1.5], "actuators.u_max": [80.0, 80.0], "bound.rho0": [0.2, 0.2]})
    assert a.controller.proposed.K1 == [1.5, 1.5] and a.actuators.u_max == [80.0, 80.0]
    assert a.bound.rho0 == [0.2, 0.2] and a.to_yaml() == b.to_yaml()
    c = planar(
        {"disturbance.enabled": True, "disturbance.amplitude": [0.1, 0.01], "disturbance.frequency": [1.0, 20.0]}
    )
    assert c.disturbance.amplitude == [[0.1, 0.01], [0.1, 0.01]]


def test_defaults_for_a_model_of_another_number_of_joints():
    """No initial.q: at rest on the trajectory; no disturbance; healthy actuators; Ω(0) = 0."""
    s = load_scenario("planar-proposed", {"initial": {}})
    assert_allclose(s.initial.q, s.trajectory.evaluate(0.0, 2)[0]) and s.initial.v == [0.0, 0.0]
    assert s.disturbance.enabled is False and s.actuators.u_max is None
    assert s.controller.proposed.Omega_init == [0.0, 0.0]
    r = simulate(load_scenario("planar-proposed", {"initial": {}, "horizon": 0.05}), None, plots=False)
    assert r.ok and np.all(r.logs["d"] == 0.0)


@pytest.mark.parametrize(
    "overrides, field, message",
    [
        ({"controller.proposed.K1": [1.0, 1.0, 1.0]}, "controller.proposed.K1", "must be a list of 2 numbers"),
        ({"initial.q": [0.4, 1.0, 0.0]}, "initial.q", "must be a list of 2 numbers"),
        ({"actuators.u_max": [1, 2, 3]}, "actuators.u_max", "must be a list of 2 numbers"),
        ({"trajectory.amplitude": [[0.1, 0, 0]] * 3}, "trajectory.amplitude", "must be a 2x3"),
        ({"bound.rho0": [0.1, 0.1, 0.1]}, "bound.rho0", "must be a list of 2 numbers"),
    ],
)
def test_a_per_joint_field_of_the_wrong_length_is_bad_input(overrides, field, message):
    with pytest.raises(ParameterError, match=f"^{field}: {message}"):
        planar(overrides)


@pytest.mark.parametrize(
    "missing, field",
    [
        ("trajectory.offset", "trajectory.offset"),
        ("controller.proposed.K1", "controller.proposed.K1"),
        ("controller.proposed.Gamma4", "controller.proposed.Gamma4"),
    ],
)
def test_a_missing_per_joint_field_is_exit_2_naming_it(missing, field, tmp_path, capsys):
    raw = (Path(__file__).resolve().parents[2] / "diagrams" / "scenarios" / "planar-proposed.yaml").read_text()
    key = missing.rsplit(".", 1)[1]
    text = "\n".join(ln for ln in raw.splitlines() if not ln.strip().startswith(f"{key}:"))
    (tmp_path / "s.yaml").write_text(text)
    assert main(["run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    head, *snippet = err.splitlines()
    assert head.startswith(
        f"ffsm: error: {field}: must be given: the model package://ffsm_models/planar_two_link.urdf "
        "(2 joints) is not the paper's arm"
    )
    assert len(snippet) == len(field.split(".")) + 1  # the blocks, a comment, the field
    assert snippet[-1].strip().startswith(f"{key}: [") and "Traceback" not in err
    assert not (tmp_path / "out").exists()
    # the baselines' gains likewise, for the kind that runs, both at once
    with pytest.raises(ParameterError, match="^controller.ftsmc.alpha1, controller.ftsmc.beta1: must be given"):
        planar({"controller.kind": "ftsmc"})


def test_enabling_the_disturbance_without_amplitudes_is_bad_input():
    with pytest.raises(ParameterError, match="^disturbance.amplitude, disturbance.frequency: must be given"):
        planar({"disturbance.enabled": True})


def test_dual_arm_replay_poses_equal_pinocchios_forward_kinematics(tmp_path):
    import pinocchio as pin

    r = simulate(dual(name="dual-arm-one-still"), tmp_path / "run", plots=False, replay=True)
    assert r.ok
    html = (tmp_path / "run" / "replay.html").read_text()
    cmds = meshcat_commands(html)
    objects = {c["path"] for c in cmds if c.get("type") == "set_object"}
    assert {"/ffsm/end_effector_path", "/ffsm/end_effector_path_2"} <= objects  # one path per arm
    (anim,) = [c for c in cmds if c.get("type") == "set_animation"]
    tracks = {
        a["path"].rsplit("/", 1)[-1]: {t["name"]: t["keys"] for t in a["clip"]["tracks"]} for a in anim["animations"]
    }
    model = pin.buildModelFromUrdf(
        str(Path(__file__).resolve().parents[2] / "models" / "dual_arm.urdf"), pin.JointModelFreeFlyer()
    )
    data = model.createData()
    robot = r.scenario.robot()
    L = np.load(tmp_path / "run" / "log.npz")
    for frame in (3, 6):  # t = 0.1 s and 0.2 s at 30 fps
        x = L["x"][int(np.argmin(np.abs(L["t"] - frame / 30)))]
        q = np.zeros(model.nq)
        q[:3], q[3:6], q[6] = x[4:7], x[1:4], x[0]
        for name, value in zip(robot.joint_names, x[7:13]):
            q[model.joints[model.getJointId(name)].idx_q] = value
        pin.framesForwardKinematics(model, data, q)
        for body in ("left_forearm", "right_forearm"):
            X = data.oMf[model.getFrameId(body)]
            keys = tracks[body]
            assert_allclose(keys[".position"][frame]["value"], X.translation, atol=1e-5)
            assert_allclose(quat_xyzw_to_matrix(keys[".quaternion"][frame]["value"]), X.rotation, atol=1e-5)


def test_the_base_reaction_reaches_the_resting_arm():
    """Right arm told to hold still, starting on its target (e1 = 0): the left arm's motion
    moves the base, and the right arm's errors become nonzero, yet stay far inside its bound."""
    r = simulate(dual(name="dual-arm-one-still"), None, plots=False)
    e1 = r.logs["e1"]
    assert np.all(e1[0, 3:] == 0.0) and np.abs(e1[:, 3:]).max() > 1e-7
    assert np.abs(r.logs["z"][:, 3:]).max() < 0.5 * np.abs(r.logs["z"][:, :3]).max()
    assert r.metrics["invariants"]["base_attitude_drift_rad"] > 1e-4


def test_a_sweep_across_robots_and_offsets_of_each_fields_length(dask_client, tmp_path):
    from ffsm.diagrams.sweeps.spec import expand, spec_from_dict
    from ffsm.diagrams.sweeps.sweep import sweep

    spec = {
        "overrides": {"horizon": 0.05},
        "variants": {"paper": {"scenario": "healthy-afsmtc"}, "planar": {"scenario": "planar-proposed"}},
        "random": {
            "n": 2,
            "seed": 3,
            "fields": {
                "initial.base_velocity": {"offset": {"normal": {"std": 1e-3}}},
                "initial.q": {"offset": {"normal": {"std": 1e-3}}},
            },
        },
    }
    cases = expand(spec_from_dict(spec))
    lengths = {c.variant: len(c.varied["initial.q.offset"]) for c in cases}
    assert lengths == {"paper": 7, "planar": 2} and all(
        len(c.varied["initial.base_velocity.offset"]) == 6 for c in cases
    )
    df = sweep(spec, tmp_path / "sw", client=dask_client, plots=False)
    assert set(df["status"]) == {"ok"} and df["IAE_j7"].notna().sum() == 2 and df["IAE_j3"].isna().sum() == 2
    with pytest.raises(ParameterError, match="^random.fields.model.nominal_mass_scale: offset draws one number"):
        expand(
            spec_from_dict(
                {
                    "scenario": "planar-proposed",
                    "random": {"n": 1, "fields": {"model.nominal_mass_scale": {"offset": {"uniform": [0, 0.1]}}}},
                }
            )
        )


def test_a_case_id_hashes_the_model_files_bytes(tmp_path):
    from ffsm.diagrams.sweeps.spec import case_id

    copy = tmp_path / "planar.urdf"
    shutil.copy(Path(__file__).resolve().parents[2] / "models" / "planar_two_link.urdf", copy)
    a = case_id(planar({"model.url": str(copy)}))
    assert case_id(planar({"model.url": str(copy)})) == a
    copy.write_text(copy.read_text().replace('<mass value="50"/>', '<mass value="51"/>', 1))
    assert case_id(planar({"model.url": str(copy)})) != a
