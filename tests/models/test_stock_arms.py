"""Stock arm files as published: the pre-pass's report (dropped, modelled, refused in one
message), SDFormat includes, a bus with arms composed by ffsm, ``model.lock``, and the physics
the files state (damping, armature) in the plant, the controller's model and check-model."""

import json
import math
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams.build import _load_model
from ffsm.diagrams.cli import main
from ffsm.diagrams.scenario import model_config
from ffsm.models.check import check_pinocchio, random_state
from ffsm.models.compose import ArmSpec, BusSpec
from ffsm.models.dynamics import ReducedDynamics, reduced_dynamics
from ffsm.models.robot import build_plant, load_robot, model_source
from ffsm.systems.params import ParameterError

ARMS = Path(__file__).resolve().parent.parent / "data" / "arms"
ROS, MJ, SMALL = str(ARMS / "ros_arm.urdf"), str(ARMS / "mj_arm.xml"), str(ARMS / "small_arm.urdf")
CUBE = BusSpec("bus", 200.0, (), (1.0, 1.0, 1.0), ())
FINGERS = {f"{side}_finger_{f}_joint": 0.01 for side in ("left", "right") for f in ("left", "right")}
DUAL_ROS = dict(
    bus=CUBE,
    arms=[ArmSpec(ROS, (0, 0, 0.5), (0, 0, 0), "left_"), ArmSpec(ROS, (0, 0, -0.5), (math.pi, 0, 0), "right_")],
    lock=FINGERS,
)
MJ_ON_BUS = dict(bus=CUBE, arms=[ArmSpec(MJ, (0.5, 0, 0), (0, math.pi / 2, 0), "")])
#: bus_two_arms.sdf's bus and mounts, composed by ffsm from small_arm.urdf
SMALL_PAIR = dict(
    bus=BusSpec("bus", 200.0, (40.0, 40.0, 40.0)),
    arms=[
        ArmSpec(SMALL, (0, 0.5, 0), (-1.5708, 0, 0), "left_"),
        ArmSpec(SMALL, (0, -0.5, 0), (1.5708, 0, 0), "right_"),
    ],
)


def test_a_ros_urdf_on_a_bus_loads_with_what_it_dropped_under_one_heading_per_kind():
    robot = load_robot(**DUAL_ROS)
    assert robot.joint_names == [f"{s}_{j}" for s in ("left", "right") for j in ("shoulder", "elbow", "wrist")]
    assert robot.base == "bus" and robot.composed and not robot.added_actuators
    dropped, modelled = robot.report["dropped"], robot.report["modelled"]
    assert dropped["collision geometry"] == [
        "left_link0 (mesh link0.stl)",
        "left_link1 (mesh link1.stl)",
        "right_link0 (mesh link0.stl)",
        "right_link1 (mesh link1.stl)",
    ]
    assert dropped["safety controllers"] == ["left_shoulder", "left_elbow", "right_shoulder", "right_elbow"]
    assert dropped["calibrations"] == ["left_shoulder", "right_shoulder"]
    assert dropped["zero joint friction"] == ["left_shoulder", "left_elbow", "right_shoulder", "right_elbow"]
    assert "left_shoulder_trans: mechanicalReduction 100" in dropped["transmission hardware details"]
    assert not any("finger_trans" in e for e in dropped["transmission hardware details"])  # a reduction of 1
    assert dropped["Gazebo extensions"] == ["left_link1", "right_link1"]
    assert dropped["mimic joints (held by model.lock)"] == [
        "left_finger_right_joint (mimics left_finger_left_joint)",
        "right_finger_right_joint (mimics right_finger_left_joint)",
    ]
    assert dropped["welds to the world (replaced by the mount)"] == ["left_world_joint", "right_world_joint"]
    assert modelled["joint damping"][0] == "left_shoulder: 0.5 N m s/rad"
    assert len(modelled["locked joints"]) == 4 and robot.report["refused"] == []
    assert [j.damping for j in robot.joints] == [0.5, 0.3, 0.0, 0.5, 0.3, 0.0]
    assert robot.leaves == ("left_finger_left", "left_finger_right", "right_finger_left", "right_finger_right")


def test_a_locked_joint_is_welded_at_its_position():
    plant, robot = build_plant(**{**DUAL_ROS, "lock": {**FINGERS, "left_finger_left_joint": 0.03}})
    ctx = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(ctx, random_state(robot, np.random.default_rng(1)))
    X_3f = (
        robot.body(plant, "left_link3")
        .EvalPoseInWorld(ctx)
        .inverse()
        .multiply(robot.body(plant, "left_finger_left").EvalPoseInWorld(ctx))
    )
    assert_allclose(X_3f.translation(), [0.1, 0.01 + 0.03, 0.0], atol=1e-14)  # origin + axis (0, 1, 0) × 0.03
    assert_allclose(X_3f.rotation().matrix(), np.eye(3), atol=1e-14)


def test_every_problem_of_a_file_in_one_message_and_the_unlocked_mimic_names_model_lock(tmp_path):
    text = Path(ROS).read_text().replace('damping="0.3" friction="0"', 'damping="0.3" friction="0.2"')
    shutil.copytree(ARMS / "meshes", tmp_path / "meshes")
    (tmp_path / "arm.urdf").write_text(text)
    arms = [ArmSpec(str(tmp_path / "arm.urdf"))]
    with pytest.raises(ParameterError) as err:
        load_robot(bus=CUBE, arms=arms)
    msg = str(err.value)
    assert msg.startswith("model.arms[0].url: 2 elements that change the dynamics cannot be modelled: ")
    assert "joint 'elbow' has Coulomb friction 0.2" in msg and "\n" not in msg
    assert "joint 'finger_right_joint' mimics 'finger_left_joint'" in msg and "model.lock: {finger_right_joint:" in msg
    with pytest.raises(ParameterError, match="^model.lock: must name movable joints of the robot: elbow, "):
        load_robot(bus=CUBE, arms=[ArmSpec(ROS)], lock={"finger_right_joint": 0.0, "nope": 0.0})


def test_an_mjcf_arm_loads_with_its_servos_as_torque_actuators_and_its_armature():
    robot = load_robot(**MJ_ON_BUS)
    dropped, modelled = robot.report["dropped"], robot.report["modelled"]
    assert dropped["MJCF simulator options"] == ["integrator implicitfast, timestep 0.002"]
    assert dropped["lights"] == ["top"] and dropped["cameras"] == ["overview"] and dropped["sites"] == ["tool"]
    assert dropped["keyframes"] == ["home"] and modelled["STL meshes read as OBJ"] == ["link0.stl"]
    assert dropped["welds to the world (replaced by the mount)"] == ["world_welds_to_link0"]
    servos = modelled["servo actuators as torque actuators"]
    assert servos[0].startswith(
        "shoulder_servo (general): a torque actuator on shoulder, gear 1; its servo "
        "settings dropped (gainprm 500, biasprm 0 -500 -50"
    )
    assert servos[1].startswith(
        "elbow_servo (position): a torque actuator on elbow, gear 1; its servo settings dropped (kp 300, kv 30"
    )
    # the default classes decide: arm (damping 1, armature 0.1), its child class wrist (0.2, 0.02)
    assert [(j.name, j.damping, j.reflected_inertia) for j in robot.joints] == [
        ("shoulder", 1.0, 0.1),
        ("elbow", 1.0, 0.1),
        ("wrist", 0.2, 0.02),
    ]
    assert [j.actuator for j in robot.joints] == ["shoulder_servo", "elbow_servo", "wrist_motor"]


def test_armature_survives_when_ffsm_adds_the_actuators(tmp_path):
    text = Path(MJ).read_text()
    text = text[: text.index("<actuator>")] + text[text.index("</actuator>") + len("</actuator>") :]
    shutil.copytree(ARMS / "meshes", tmp_path / "meshes")
    (tmp_path / "bare.xml").write_text(text)
    robot = load_robot(bus=CUBE, arms=[ArmSpec(str(tmp_path / "bare.xml"), (0.5, 0, 0), (0, math.pi / 2, 0))])
    assert robot.added_actuators and [j.actuator for j in robot.joints] == [f"{j}_actuator" for j in robot.joint_names]
    assert [j.reflected_inertia for j in robot.joints] == [0.1, 0.1, 0.02]


def test_strict_parsing_refuses_what_the_pre_pass_drops():
    with pytest.raises(
        ParameterError,
        match="^model.arms\\[0\\].url: cannot load the model: .*'timestep' found in "
        "a 'option' tag is currently unsupported",
    ):
        load_robot(**MJ_ON_BUS, strict=True)


def test_an_mjcf_attach_is_refused_with_its_cause(tmp_path):
    (tmp_path / "wrapper.xml").write_text(
        f'<mujoco model="w"><asset><model name="arm" file="{MJ}"/></asset><worldbody><body name="b"><freejoint/>'
        '<inertial pos="0 0 0" mass="10" diaginertia="1 1 1"/><attach model="arm" body="link0" prefix="a_"/>'
        "</body></worldbody></mujoco>"
    )
    with pytest.raises(
        ParameterError,
        match="<attach model='arm'>: Drake's MJCF parser does not read it .* mount the arm with model.arms instead",
    ):
        load_robot(str(tmp_path / "wrapper.xml"))


def test_an_sdformat_include_gives_every_included_model_to_the_robot():
    robot = load_robot(str(ARMS / "bus_two_arms.sdf"))
    assert robot.joint_names == ["left::shoulder", "left::elbow", "right::shoulder", "right::elbow"]
    assert [b.name for b in robot.bodies] == [
        "bus",
        "left::base_link",
        "left::upper",
        "left::fore",
        "right::base_link",
        "right::upper",
        "right::fore",
    ]
    assert robot.leaves == ("left::fore", "right::fore")
    plant, _, (nominal, ctx) = _load_model(robot.source, 0.9)
    for b in robot.bodies:  # the arms' nominal masses are scaled, not only the bus's
        assert robot.body(nominal, b.name).get_mass(ctx) == pytest.approx(0.9 * b.mass, rel=1e-15)
    assert sum(b.mass for b in robot.bodies) == pytest.approx(200 + 2 * (1.5 + 3 + 2))


def _dynamics(spec, names, rng_seed=3, samples=4):
    """M, bias, H*, c* and Drake's forward-dynamics joint accelerations at random states, the
    joints in ``names`` order (each spec's own names for the same joints)."""
    plant, robot = build_plant(**spec) if isinstance(spec, dict) else build_plant(spec)
    rng = np.random.default_rng(rng_seed)
    k = np.array([robot.joint_names.index(n) for n in names])
    perm = np.r_[np.arange(6), 6 + k]
    ctx = plant.CreateDefaultContext()
    out = []
    for _ in range(samples):
        x = random_state(robot, rng)
        q, v = x[: robot.nq].copy(), x[robot.nq :].copy()
        qj, vj = rng.uniform(-2, 2, robot.n), rng.normal(size=robot.n)  # by name, whatever the order
        q[7 + k], v[6 + k] = qj, vj
        plant.SetPositionsAndVelocities(ctx, np.r_[q, v])
        tau = rng.normal(size=robot.n)
        u = np.zeros(robot.n)
        u[k] = tau
        plant.get_actuation_input_port().FixValue(ctx, robot.actuation_from_joints() @ u)
        M, C = plant.CalcMassMatrix(ctx), plant.CalcBiasTerm(ctx)
        H, c = reduced_dynamics(plant, ctx)
        vdot = plant.EvalTimeDerivatives(ctx).get_generalized_velocity().CopyToVector()
        out.append((M[np.ix_(perm, perm)], C[perm], H[np.ix_(k, k)], c[k], vdot[6 + k], tau, vj))
    return out


def test_the_composed_robot_and_the_sdformat_include_equal_the_robot_written_by_hand():
    hand = ["left_shoulder", "left_elbow", "right_shoulder", "right_elbow"]
    sdf = ["left::shoulder", "left::elbow", "right::shoulder", "right::elbow"]
    ref = _dynamics(str(ARMS / "bus_two_arms_by_hand.urdf"), hand)
    for spec, names in ((SMALL_PAIR, hand), (str(ARMS / "bus_two_arms.sdf"), sdf)):
        for (M, C, H, c, a, _, _), (M0, C0, H0, c0, a0, _, _) in zip(_dynamics(spec, names), ref):
            assert_allclose(M, M0, rtol=0, atol=1e-12 * np.abs(M0).max())
            assert_allclose(C, C0, rtol=0, atol=1e-12 * max(np.abs(C0).max(), 1.0))
            assert_allclose(H, H0, rtol=0, atol=1e-12 * np.abs(H0).max())
            assert_allclose(c, c0, rtol=0, atol=1e-12 * max(np.abs(c0).max(), 1.0))
            assert_allclose(a, a0, rtol=0, atol=1e-12 * max(np.abs(a0).max(), 1.0))


def test_armature_and_damping_are_in_the_plant_and_in_h_star_and_c_star():
    names = ["shoulder", "elbow", "wrist"]
    armature, damping = np.array([0.1, 0.1, 0.02]), np.array([1.0, 1.0, 0.2])  # mj_arm.xml's classes
    composed = _dynamics(MJ_ON_BUS, names)
    bare = _dynamics(str(ARMS / "bus_mj_arm_by_hand.urdf"), names)  # the same robot without them
    for (M, C, H, c, a, tau, qdot), (M0, C0, H0, c0, _, _, qdot0) in zip(composed, bare):
        assert_allclose(qdot, qdot0)  # the same state in both
        assert_allclose(M - M0, np.diag(np.r_[np.zeros(6), armature]), atol=1e-12)  # by hand: M + diag(armature)
        assert_allclose(C, C0, atol=1e-12)  # Drake's bias term leaves damping out
        assert_allclose(H, H0 + np.diag(armature), atol=1e-12)  # the base rows of M do not change
        assert_allclose(c, c0 + damping * qdot, atol=1e-12)  # c* = c*_bare + D q̇
        assert_allclose(a, np.linalg.solve(H, tau - c), rtol=1e-12, atol=1e-12)  # the plant's own motion
    plant, robot = build_plant(**MJ_ON_BUS)
    check = check_pinocchio(plant, robot, np.random.default_rng(0), 4)  # Pinocchio reads the MJCF itself
    assert check["status"] == "pass" and check["armature"] == [0.1, 0.1, 0.02] and check["damping"] == [1.0, 1.0, 0.2]
    assert check["max_rel_diff_H_star"] < 1e-12 and check["max_rel_diff_joint_accelerations"] < 1e-12


def test_the_controllers_model_has_the_damping_and_the_armature_and_scales_only_the_masses():
    plant, robot, (nominal, ctx) = _load_model(model_source(**MJ_ON_BUS), 0.9)
    x = random_state(robot, np.random.default_rng(5))
    H, c = ReducedDynamics(nominal, ctx)(x)
    bare_plant, bare = build_plant(str(ARMS / "bus_mj_arm_by_hand.urdf"))
    bare_ctx = bare_plant.CreateDefaultContext()
    from ffsm.models.plant import set_mass_scale

    set_mass_scale(bare_plant, bare_ctx, 0.9, bare)
    H0, c0 = ReducedDynamics(bare_plant, bare_ctx)(x)
    assert_allclose(H, H0 + np.diag([0.1, 0.1, 0.02]), atol=1e-12)
    assert_allclose(c, c0 + np.array([1.0, 1.0, 0.2]) * x[robot.joint_v_in_x], atol=1e-12)


def test_check_model_reads_a_scenario_file_and_reports_under_headings(tmp_path, capsys):
    (tmp_path / "arms").symlink_to(ARMS)
    (tmp_path / "sc.yaml").write_text(
        "model:\n  bus: {mass: 200.0, size: [1.0, 1.0, 1.0]}\n  arms:\n"
        "    - {url: arms/mj_arm.xml, mount: {xyz: [0.5, 0, 0], rpy: [0, 1.5707963267948966, 0]}}\n"
    )
    assert model_config(tmp_path / "sc.yaml").arms[0].url == str((tmp_path / "arms" / "mj_arm.xml").resolve())
    assert main(["check-model", str(tmp_path / "sc.yaml"), "--samples", "2"]) == 0
    out = capsys.readouterr().out
    assert "  dropped (no effect on this plant's dynamics):\n" in out and "    lights: top\n" in out
    assert "    armature (reflected rotor inertia): shoulder: 0.1 kg m^2; " in out
    assert (
        "joint shoulder: revolute about [0.0, 0.0, 1.0] (rad), link0 -> link1, actuator shoulder_servo, "
        "damping 1, reflected_inertia 0.1" in out
    )
    assert "with Pinocchio's armature [0.1, 0.1, 0.02], damping [1.0, 1.0, 0.2]" in out
    assert main(["check-model", str(tmp_path / "sc.yaml"), "--json", "--samples", "2"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["model"]["model_report"]["dropped"]["keyframes"] == ["home"]
    assert report["model"]["arms"][0]["prefix"] == "" and report["checks"]["pinocchio"]["status"] == "pass"
    assert main(["check-model", str(tmp_path / "sc.yaml"), "--strict"]) == 2
    assert "model.arms[0].url: cannot load the model" in capsys.readouterr().err


def test_a_scenario_of_two_stock_arms_on_a_bus_runs_reports_and_replays(tmp_path):
    from ffsm.diagrams import load_scenario, simulate

    (tmp_path / "arms").symlink_to(ARMS)
    lock = ", ".join(f"{k}: 0.01" for k in FINGERS)
    (tmp_path / "dual.yaml").write_text(
        "model:\n  bus: {mass: 200.0, size: [1.0, 1.0, 1.0], visual_size: [0.8, 0.8, 0.8]}\n  arms:\n"
        "    - {url: arms/ros_arm.urdf, mount: {xyz: [0, 0, 0.5]}, prefix: left_}\n"
        f"    - {{url: arms/ros_arm.urdf, mount: {{xyz: [0, 0, -0.5], rpy: [{math.pi!r}, 0, 0]}}, prefix: right_}}\n"
        f"  lock: {{{lock}}}\n"
        "controller: {proposed: {K1: 1.5, K2: 1.0, Gamma4: 2.0}}\n"
        "trajectory: {offset: [0.2, 0.5, 0.0, -0.2, 0.5, 0.0], amplitude: [[0.1, 0, 0], [0.1, 0, 0], [0.1, 0, 0], "
        "[0.1, 0, 0], [0.1, 0, 0], [0.1, 0, 0]]}\nhorizon: 0.05\n"
    )
    scenario = load_scenario(tmp_path / "dual.yaml")
    r = simulate(scenario, tmp_path / "run", plots=False, replay=True)
    from ffsm.diagrams import build_diagram

    assert build_diagram(scenario)[1].controller.joint_names == scenario.robot().joint_names  # prefixed
    assert r.ok and r.logs["x"].shape == (51, 13 + 2 * 6)
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["joints"][:3] == ["left_shoulder", "left_elbow", "left_wrist"]
    assert metrics["model_report"]["dropped"]["collision geometry"][0] == "left_link0 (mesh link0.stl)"
    assert metrics["model_report"]["modelled"]["locked joints"][0] == "left_finger_left_joint at 0.01 m (welded)"
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "diagrams"))
    from test_replay import meshcat_commands

    commands = meshcat_commands((tmp_path / "run" / "replay.html").read_text())
    objects = {c["path"] for c in commands if c.get("type") == "set_object"}
    assert {f"/ffsm/end_effector_path{k}" for k in ("", "_2", "_3", "_4")} <= objects  # one path per finger
    assert "/drake/visualizer/bus/bus/bus/bus_box" in objects  # the bus's visual box
    for k in (0, 1):  # each arm's visual geometry, under its model instance's scope
        assert f"/drake/visualizer/arm{k}/ros_arm/link1/arm{k}/ros_arm/Box" in objects


def test_the_papers_arm_composed_from_a_bus_and_a_fixed_base_file_is_the_papers_robot():
    from ffsm.models.plant import MODEL_URL

    config = model_config(ARMS / "paper-arm-on-bus.yaml")
    names = [f"J{i}" for i in range(1, 8)]
    for (M, C, H, c, a, _, _), (M0, C0, H0, c0, a0, _, _) in zip(
        _dynamics(dict(bus=config.source().bus, arms=config.source().arms), names), _dynamics(MODEL_URL, names)
    ):
        assert_allclose(M, M0, rtol=0, atol=1e-12 * np.abs(M0).max())
        assert_allclose(H, H0, rtol=0, atol=1e-12 * np.abs(H0).max())
        assert_allclose(c, c0, rtol=0, atol=1e-12 * max(np.abs(c0).max(), 1.0))
        assert_allclose(a, a0, rtol=0, atol=1e-12 * max(np.abs(a0).max(), 1.0))


def test_an_sdformat_include_of_a_ros_urdf_is_cleaned_too(tmp_path):
    sdf = (ARMS / "bus_two_arms.sdf").read_text().replace("<uri>small_arm.urdf</uri>", f"<uri>{ROS}</uri>")
    (tmp_path / "bus.sdf").write_text(sdf)
    lock = {f"{s}::finger_{f}_joint": 0.0 for s in ("left", "right") for f in ("left", "right")}
    robot = load_robot(str(tmp_path / "bus.sdf"), lock=lock)
    assert robot.joint_names == [f"{s}::{j}" for s in ("left", "right") for j in ("shoulder", "elbow", "wrist")]
    dropped = robot.report["dropped"]
    assert dropped["welds to the world (replaced by the mount)"] == ["left::world_joint", "right::world_joint"]
    assert dropped["safety controllers"] == ["left::shoulder", "left::elbow", "right::shoulder", "right::elbow"]
    with pytest.raises(
        ParameterError,
        match="^model.url: 2 elements that change the dynamics cannot be modelled: "
        "joint 'left::finger_right_joint' mimics .*; joint 'right::finger_right_joint' mimics",
    ):
        load_robot(str(tmp_path / "bus.sdf"))


def test_an_mjcf_equality_is_refused_unless_its_joints_are_locked(tmp_path):
    text = (
        Path(MJ)
        .read_text()
        .replace(
            "<keyframe>", '<equality><joint name="couple" joint1="elbow" joint2="wrist"/></equality>\n  <keyframe>'
        )
    )
    shutil.copytree(ARMS / "meshes", tmp_path / "meshes")
    (tmp_path / "coupled.xml").write_text(text)
    arms = [ArmSpec(str(tmp_path / "coupled.xml"))]
    with pytest.raises(
        ParameterError,
        match=r"<equality> joint couple couples elbow, wrist: the continuous plant "
        r"cannot couple joints; hold them still with model.lock: \{elbow: <position>, wrist: ",
    ):
        load_robot(bus=CUBE, arms=arms)
    robot = load_robot(bus=CUBE, arms=arms, lock={"elbow": 0.5, "wrist": 0.0})
    assert robot.joint_names == ["shoulder"]
    assert robot.report["dropped"]["equality constraints (their joints held by model.lock)"] == [
        "joint couple (elbow, wrist)"
    ]


def test_every_broken_rule_of_a_model_in_one_message(tmp_path):
    import re

    massless = '<inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>'
    text = re.sub(
        r'(<link name="(upper|fore)">\s*)<inertial>.*?</inertial>',
        lambda m: m.group(1) + massless,
        Path(SMALL).read_text(),
        flags=re.S,
    )
    (tmp_path / "two_massless.urdf").write_text(text)
    with pytest.raises(ParameterError) as err:
        load_robot(bus=CUBE, arms=[ArmSpec(str(tmp_path / "two_massless.urdf"), prefix="a_")])
    assert str(err.value).startswith(
        "model.arms: 2 problems: body 'a_upper' has no positive mass (0 kg; only a "
        "welded body may be massless); body 'a_fore' has no positive mass"
    )


def test_an_stl_mesh_is_read_as_obj_and_gives_its_body_the_inertia_of_its_volume(tmp_path):
    (tmp_path / "blob.xml").write_text(
        f'<mujoco model="blob"><asset><mesh name="tetra" file="{ARMS / "meshes" / "link0.stl"}"/></asset>'
        '<worldbody><body name="root"><inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>'
        '<body name="blob"><joint name="j" axis="0 0 1"/><geom type="mesh" mesh="tetra" density="1000"/>'
        "</body></body></worldbody></mujoco>"
    )
    robot = load_robot(bus=CUBE, arms=[ArmSpec(str(tmp_path / "blob.xml"))])
    assert robot.report["modelled"]["STL meshes read as OBJ"] == ["link0.stl"]
    blob = next(b for b in robot.bodies if b.name == "blob")
    # a tetrahedron with legs a = 0.1 m: volume a^3/6, centroid a/4 on each axis (by hand)
    assert blob.mass == pytest.approx(1000 * 0.1**3 / 6, rel=1e-6)
    assert_allclose(blob.com, [0.025, 0.025, 0.025], rtol=1e-6)


def test_a_menagerie_style_gripper_tendon_is_dropped_with_its_actuator_when_its_fingers_are_locked(tmp_path):
    fingers = "".join(
        f'<body name="{f}" pos="0.1 0 0"><joint name="{f}_joint" type="slide" axis="0 1 0"/>'
        '<inertial pos="0 0 0" mass="0.1" diaginertia="1e-5 1e-5 1e-5"/></body>'
        for f in ("fl", "fr")
    )
    text = Path(MJ).read_text().replace('<site name="tool" pos="0.1 0 0"/>', fingers)
    text = text.replace(
        "<actuator>",
        '<tendon><fixed name="split"><joint joint="fl_joint" coef="0.5"/>'
        '<joint joint="fr_joint" coef="0.5"/></fixed></tendon>\n  <equality><joint joint1="fl_joint" '
        'joint2="fr_joint"/></equality>\n  <actuator>\n    <general name="grip" tendon="split"/>',
    )
    shutil.copytree(ARMS / "meshes", tmp_path / "meshes")
    (tmp_path / "gripper.xml").write_text(text)
    arms = [ArmSpec(str(tmp_path / "gripper.xml"))]
    with pytest.raises(
        ParameterError,
        match="^model.arms\\[0\\].url: 3 elements that change the dynamics cannot be "
        "modelled: <equality> joint .* couples fl_joint, fr_joint: .*; <tendon> fixed split couples "
        "fl_joint, fr_joint: .*; actuator 'grip' \\(general on tendon 'split'\\): ffsm drives joints",
    ):
        load_robot(bus=CUBE, arms=arms)
    robot = load_robot(bus=CUBE, arms=arms, lock={"fl_joint": 0.0, "fr_joint": 0.0})
    assert robot.joint_names == ["shoulder", "elbow", "wrist"]
    assert robot.report["dropped"]["actuators of held joints"] == ["grip (on tendon split)"]
    assert robot.report["dropped"]["tendons (their joints held by model.lock)"] == ["fixed split (fl_joint, fr_joint)"]


def test_an_ascii_stl_and_a_binary_one_give_the_same_obj(tmp_path):
    import struct

    from ffsm.models.meshes import stl_as_obj

    data = (ARMS / "meshes" / "link0.stl").read_bytes()
    tris = [struct.unpack("<12f", data[84 + 50 * k : 84 + 50 * k + 48])[3:] for k in range(4)]
    (tmp_path / "tetra.stl").write_text(
        "solid t\n"
        + "".join(
            "facet normal 0 0 0\nouter loop\n"
            + "".join(f"vertex {t[i]!r} {t[i + 1]!r} {t[i + 2]!r}\n" for i in (0, 3, 6))
            + "endloop\nendfacet\n"
            for t in tris
        )
        + "endsolid t\n"
    )
    binary, ascii_ = stl_as_obj(ARMS / "meshes" / "link0.stl"), stl_as_obj(tmp_path / "tetra.stl")
    lines = binary.read_text().splitlines()
    assert lines == ascii_.read_text().splitlines()
    assert sum(ln.startswith("v ") for ln in lines) == 4 and sum(ln.startswith("f ") for ln in lines) == 4
