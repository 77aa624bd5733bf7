"""Any model file: the rules of ffsm.models.robot on bad models, the shipped models against
Pinocchio and physics, the planar model against its hand-derived H*(q) and generalized
Jacobian, and ``ffsm check-model``'s report and exit codes."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams.cli import main
from ffsm.models.check import check_model, check_momentum, check_pinocchio, random_state
from ffsm.models.dynamics import reduced_dynamics
from ffsm.models.jacobian import generalized_jacobian
from ffsm.models.plant import MODEL_URL
from ffsm.models.robot import build_plant, load_robot
from ffsm.systems.params import ParameterError

DATA = Path(__file__).resolve().parent.parent / "data" / "models"
SHIPPED = [MODEL_URL, "package://ffsm_models/planar_two_link.urdf", "package://ffsm_models/dual_arm.urdf"]
TEST_MODELS = [str(DATA / f) for f in ("one_joint.urdf", "prismatic.urdf", "reordered_actuators.urdf")]

BAD = {
    "welded_to_world.urdf": "joint 'anchor' (weld) joins 'base' to the world",
    "joined_to_world.urdf": "joint 'pivot' (revolute) joins 'base' to the world",
    "two_floating.sdf": "has 2 floating bodies (base, drifter)",
    "no_joint.urdf": "has no movable joint",
    "unactuated.urdf": "joint 'j2' has no actuator",
    "ball_joint.sdf": "joint 'j1' is a ball_rpy joint: only revolute and prismatic",
    "planar_joint.urdf": "joint 'j1' is a planar joint: only revolute and prismatic",
    "universal_joint.sdf": "joint 'j1' is a universal joint: only revolute and prismatic",
    "massless_link.urdf": "body 'l1' has no positive mass (0 kg",
    "bad_inertia.urdf": "bad_inertia.urdf:6: an inertia violates the triangle inequality (principal moments 0.1 0.1 1",
    "broken.urdf": "cannot load the model: ",
}


@pytest.mark.parametrize("name", list(BAD))
def test_a_model_that_breaks_a_rule_is_bad_input_naming_model_url(name, capsys):
    path = DATA / "bad" / name
    with pytest.raises(ParameterError, match="^model.url: ") as err:
        load_robot(str(path))
    assert BAD[name] in str(err.value) and "\n" not in str(err.value)
    assert main(["check-model", str(path)]) == 2
    out = capsys.readouterr()
    assert out.err.count("\n") == 1 and BAD[name] in out.err and "Traceback" not in out.err and out.out == ""


def test_a_bad_model_in_a_scenario_is_exit_2_and_writes_nothing(tmp_path, capsys):
    code = main(
        [
            "run",
            "healthy-proposed",
            "--out",
            str(tmp_path / "out"),
            "--set",
            f"model.url={DATA / 'bad' / 'planar_joint.urdf'}",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "model.url: joint 'j1' is a planar joint" in err
    assert list(tmp_path.iterdir()) == []


def test_no_actuators_declared_one_added_per_joint_in_joint_order():
    robot = load_robot("package://ffsm_models/dual_arm.urdf")
    assert robot.added_actuators and robot.identity_actuation
    assert [j.actuator for j in robot.joints] == [f"{j}_actuator" for j in robot.joint_names]
    assert robot.joint_names == [
        "left_shoulder_yaw",
        "left_shoulder_pitch",
        "left_elbow",
        "right_shoulder_yaw",
        "right_shoulder_pitch",
        "right_elbow",
    ]
    assert robot.leaves == ("left_tool", "right_tool") and robot.n == 6 and robot.nq == 13 and robot.nv == 12


def test_actuators_in_another_order_map_through_the_actuation_matrix():
    plant, robot = build_plant(str(DATA / "reordered_actuators.urdf"))
    assert robot.joint_names == ["j1", "j2", "j3"] and not robot.added_actuators
    assert robot.actuator_of == (1, 2, 0)  # declared t3, t1, t2
    P = robot.actuation_from_joints()
    B = plant.MakeActuationMatrix()[6:, :]
    tau = np.array([1.0, 2.0, 3.0])
    assert_allclose(B @ (P @ tau), tau)  # joint torques reach their joints
    assert [j.actuator for j in robot.joints] == ["a1", "a2", "a3"]


def test_prismatic_joint_is_in_metres():
    robot = load_robot(str(DATA / "prismatic.urdf"))
    assert [(j.name, j.type, j.units) for j in robot.joints] == [
        ("shoulder", "revolute", "rad"),
        ("slide", "prismatic", "m"),
    ]
    assert robot.joints[1].axis == (1.0, 0.0, 0.0)


def test_every_format_and_a_package_beside_the_model(tmp_path):
    """MJCF (a <freejoint>, actuators j2 then j1) and SDFormat read as the same kind of model;
    a mesh under package://mine/ resolves through a package.xml beside the model file."""
    mjcf = tmp_path / "two.xml"
    mjcf.write_text("""<mujoco model="two"><worldbody><body name="base"><freejoint/>
      <inertial pos="0 0 0" mass="10" diaginertia="1 1 1"/>
      <body name="l1"><joint name="j1" type="hinge" axis="0 0 1"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="0.01 0.1 0.1"/>
      <body name="l2" pos="1 0 0"><joint name="j2" type="slide" axis="1 0 0"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="0.01 0.1 0.1"/>
      </body></body></body></worldbody><actuator><motor joint="j2"/><motor joint="j1"/></actuator></mujoco>""")
    r = load_robot(str(mjcf))
    assert r.joint_names == ["j1", "j2"] and r.units == ["rad", "m"] and r.actuator_of == (1, 0)
    folder = tmp_path / "mine"
    (folder / "meshes").mkdir(parents=True)
    (folder / "package.xml").write_text(
        "<package format='2'><name>mine</name><version>0.0.0</version>"
        "<description>x</description><maintainer email='a@b.c'>a</maintainer>"
        "<license>BSD</license></package>"
    )
    (folder / "meshes" / "box.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    urdf = (
        (DATA / "one_joint.urdf")
        .read_text()
        .replace(
            '<visual><geometry><box size="0.5 0.5 0.5"/></geometry></visual>',
            '<visual><geometry><mesh filename="package://mine/meshes/box.obj"/></geometry></visual>',
        )
    )
    (folder / "robot.urdf").write_text(urdf)
    assert load_robot(str(folder / "robot.urdf")).joint_names == ["hinge"]


@pytest.mark.parametrize("url", SHIPPED + TEST_MODELS)
def test_reduced_dynamics_against_pinocchio(url, rng):
    """H* and H*⁻¹(τ − c*) against Pinocchio's (crba; aba with zero base wrench), joints
    matched by name, at random states: trees, a prismatic joint and reordered actuators."""
    plant, robot = build_plant(url)
    got = check_pinocchio(plant, robot, rng, samples=6)
    assert got["status"] == "pass", got
    assert got["max_rel_diff_H_star"] < 1e-10 and got["max_rel_diff_joint_accelerations"] < 1e-10


@pytest.mark.parametrize("url", SHIPPED + TEST_MODELS)
def test_momentum_conserved_for_1_s_under_random_joint_torques(url, rng):
    """runge_kutta3 at accuracy 1e-10: relative drift of both momenta < 1e-8, the joints moving."""
    plant, robot = build_plant(url)
    got = check_momentum(plant, robot, rng)
    assert got["accuracy"] == 1e-10 and got["horizon_s"] == 1.0 and got["joint_motion"] > 0.1
    assert got["linear_drift_rel"] < 1e-8 and got["angular_drift_rel"] < 1e-8


# ---------------------------------------------------------------- the planar model by hand

M0, I0, B0 = 500.0, 500.0 * (1 + 1) / 12, 0.5  # the base: 500 kg, 1 m cube, joint 1 at 0.5 m
M1 = M2 = 50.0
L1, L2, C1, C2 = 1.0, 1.0, 0.5, 0.5  # lengths, joint-to-CoM distances
I1 = I2 = 10.0


def planar_by_hand(q1, q2):
    """H*(q) and the generalized Jacobian of the tip, rows ω_z, v_x, v_y (models/README.md): the kinetic energy
    with the centre of mass fixed and zero angular momentum, in the absolute angles
    φ = (φ0, φ0 + q1, φ0 + q1 + q2), T = ½ φ̇ᵀ D φ̇ with D = diag(I) + Σ_{i<j} m_i m_j/M a aᵀ
    ∘ cos(φ_k − φ_l) over the three pairs of bodies; φ̇ = S (ω0, q̇), D' = Sᵀ D S, ω0 =
    −D'_0q q̇ / D'_00, H* = D'_qq − D'_q0 D'_0q / D'_00."""
    M = M0 + M1 + M2
    phi = np.array([0.0, q1, q1 + q2])  # φ0 = 0: H* does not depend on the base's angle
    pairs = [(M0 * M1, (B0, C1, 0.0)), (M0 * M2, (B0, L1, C2)), (M1 * M2, (0.0, L1 - C1, C2))]
    cos = np.cos(phi[:, None] - phi[None, :])
    D = np.diag([I0, I1, I2]) + sum(mm / M * np.outer(a, a) * cos for mm, a in pairs)
    S = np.array([[1.0, 0, 0], [1, 1, 0], [1, 1, 1]])
    Dp = S.T @ D @ S
    H = Dp[1:, 1:] - np.outer(Dp[1:, 0], Dp[0, 1:]) / Dp[0, 0]
    # the tip relative to the fixed centre of mass: Σ_k e_k u(φ_k), e = coefficient of each u
    e = np.array([B0 * M0 / M, L1 - (M1 * C1 + M2 * L1) / M, L2 - M2 * C2 / M])
    perp = np.stack([-np.sin(phi), np.cos(phi)])  # d u(φ)/dφ
    J = perp @ np.diag(e) @ S @ np.vstack([-Dp[0, 1:] / Dp[0, 0], np.eye(2)])
    # the tip's angular velocity about z: φ̇2 = φ̇0 + q̇1 + q̇2
    w = np.ones(2) - Dp[0, 1:] / Dp[0, 0]
    return H, np.vstack([w, J])


@pytest.mark.parametrize("q", [(0.3, 0.6), (1.2, -2.0), (0.0, 0.0), (-2.5, 3.0)])
def test_planar_H_star_and_generalized_jacobian_equal_the_hand_derivation(q):
    plant, robot = build_plant("package://ffsm_models/planar_two_link.urdf")
    ctx = plant.CreateDefaultContext()
    x = np.zeros(robot.nq + robot.nv)
    x[0], x[7:9] = 1.0, q
    plant.SetPositionsAndVelocities(ctx, x)
    H, _ = reduced_dynamics(plant, ctx)
    H_hand, J_hand = planar_by_hand(*q)
    assert_allclose(H, H_hand, rtol=1e-12, atol=1e-12)
    J_star = generalized_jacobian(plant, ctx, "tip")  # [ω; v] rows, J* = Jm − Jb Mb⁻¹ Mbm
    assert_allclose(J_star[[2, 3, 4]], J_hand, rtol=1e-12, atol=1e-12)  # ω_z, v_x, v_y
    assert_allclose(J_star[[0, 1, 5]], 0.0, atol=1e-12)  # the motion stays in the plane


# ---------------------------------------------------------------- ffsm check-model


@pytest.mark.parametrize("url", SHIPPED)
def test_check_model_passes_on_every_shipped_model(url, capsys):
    assert main(["check-model", url]) == 0
    out = capsys.readouterr().out
    robot = load_robot(url)
    for j in robot.joints:
        assert f"joint {j.name}: {j.type} about " in out and f"actuator {j.actuator}" in out
    assert f"n = {robot.n} joints" in out and out.rstrip().endswith("check-model: pass")
    assert "H*, c* against Pinocchio at 5 random states: pass" in out
    assert "(runge_kutta3, accuracy 1e-10" in out


def test_check_model_fails_with_exit_3_on_a_singular_H_star(capsys):
    assert main(["check-model", str(DATA / "singular.urdf")]) == 3
    out = capsys.readouterr().out
    assert "H* symmetric positive definite at 5 random configurations: fail" in out
    assert out.rstrip().endswith("check-model: fail")
    report = check_model(str(DATA / "singular.urdf"))
    assert report["checks"]["H_star_spd"]["min_eigenvalue_ratio"] < 1e-12
    assert report["checks"]["momentum"]["status"] == "skipped"


def test_check_model_json_and_sdformat_skips_pinocchio(tmp_path, capsys):
    sdf = tmp_path / "one.sdf"
    sdf.write_text("""<?xml version="1.0"?><sdf version="1.9"><model name="one">
      <link name="base"><inertial><mass>20</mass><inertia><ixx>2</ixx><iyy>2</iyy><izz>2</izz><ixy>0</ixy><ixz>0</ixz>
      <iyz>0</iyz></inertia></inertial></link>
      <link name="l1"><inertial><pose>0.5 0 0 0 0 0</pose><mass>1</mass>
        <inertia><ixx>0.01</ixx><iyy>0.1</iyy><izz>0.1</izz>
      <ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial></link>
      <joint name="j1" type="revolute"><parent>base</parent><child>l1</child><axis><xyz>0 0 1</xyz></axis></joint>
      </model></sdf>""")
    assert main(["check-model", str(sdf), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["status"] == "pass" and report["model"]["n"] == 1
    assert report["checks"]["pinocchio"] == {
        "status": "skipped",
        "why": "Pinocchio from pip reads URDF and MJCF, not SDFormat",
    }
    assert report["model"]["joints"][0] == {
        "name": "j1",
        "type": "revolute",
        "axis": [0.0, 0.0, 1.0],
        "parent": "base",
        "child": "l1",
        "actuator": "j1",
        "units": "rad",
        "damping": 0.0,
        "reflected_inertia": 0.0,
        "position_limits": [None, None],
        "velocity_limits": [None, None],
        "effort_limit": None,
    }  # an SDFormat joint without <limit>


def test_check_model_says_how_to_install_pinocchio_when_it_is_missing(monkeypatch):
    import builtins

    real = builtins.__import__

    def no_pinocchio(name, *args, **kwargs):
        if name == "pinocchio":
            raise ImportError("no pinocchio here")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pinocchio)
    report = check_model("package://ffsm_models/planar_two_link.urdf")
    assert report["status"] == "pass"
    assert report["checks"]["pinocchio"]["status"] == "skipped"
    assert "pip install 'ffsm[check]'" in report["checks"]["pinocchio"]["why"]


def test_random_states_are_unit_quaternions_with_joint_spans(rng):
    robot = load_robot(str(DATA / "prismatic.urdf"))
    for _ in range(5):
        x = random_state(robot, rng)
        assert math.isclose(np.linalg.norm(x[:4]), 1.0) and abs(x[8]) <= 0.3 and abs(x[7]) <= math.pi
