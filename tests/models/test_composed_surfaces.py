"""Where the composed robot meets the rest of ffsm: task-space paths on a prefixed body, the
paper's defaults for the paper's arm as it is only, a sweep's case id that follows the arm
files, arms that share a file or a name, ``model.lock``'s values, and check-model on a
shipped scenario's name."""

import shutil
from pathlib import Path

import pytest

from ffsm.diagrams.cli import main
from ffsm.diagrams.scenario import load_scenario
from ffsm.diagrams.sweeps.spec import case_id
from ffsm.models.robot import build_plant
from ffsm.systems.params import ParameterError

ARMS = Path(__file__).resolve().parent.parent / "data" / "arms"
ROS_PAIR = ARMS / "ros-arms-on-bus.yaml"


def test_a_task_space_path_on_a_prefixed_body_of_a_composed_robot_is_resolved_on_that_robot():
    """The path's body is the robot's name (left_link2); the plant is the composed one (6
    joints), and the path's first point is that body's position at the initial state."""
    from ffsm.systems.task_space import pose_of

    scenario = load_scenario(ROS_PAIR, {"horizon": 0.05})
    plant, robot = build_plant(source=scenario.model.source())
    ctx = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(ctx, scenario.initial_state())
    p0, _ = pose_of(plant, ctx, robot.body(plant, "left_link2"), [0.0, 0.0, 0.0])
    path = {"body": "left_link2", "times": [0.0, 1.0], "positions": [p0.tolist(), (p0 + [0.0, 0.0, 0.01]).tolist()]}
    overrides = {"horizon": 0.05, "initial": {"q": list(scenario.initial.q)}}
    task = load_scenario(ROS_PAIR, {**overrides, "trajectory": {"kind": "task_space", "paths": [path]}})
    assert robot.n == 6 and task.robot().joint_names == robot.joint_names
    (resolved,) = task.task_space_paths()
    assert resolved.body.name() == "link2" and plant.GetModelInstanceName(resolved.body.model_instance()) == (
        robot.bodies[[b.name for b in robot.bodies].index("left_link2")].instance
    )


def test_the_papers_arm_with_a_locked_joint_is_another_robot():
    """Locking J7 leaves 6 joints of the paper's file: the paper's 7-entry gains are no defaults
    for it, and the message says it is not the paper's arm."""
    with pytest.raises(ParameterError) as err:
        load_scenario("healthy-proposed", {"model": {"lock": {"J7": 0.0}}})
    assert "(6 joints) is not the paper's arm" in str(err.value)
    assert "controller.proposed.K1" in err.value.field


def test_a_composed_scenarios_case_id_follows_its_arm_files(tmp_path):
    """Editing an arm file (its bytes) changes the case id of a scenario that mounts it, so a
    resumed sweep does not reuse a case of the old arm."""
    for name in ("ros_arm.urdf", "ros-arms-on-bus.yaml"):
        shutil.copy(ARMS / name, tmp_path / name)
    (tmp_path / "meshes").symlink_to(ARMS / "meshes")
    before = case_id(load_scenario(tmp_path / "ros-arms-on-bus.yaml", {"horizon": 0.05}))
    arm = tmp_path / "ros_arm.urdf"
    arm.write_text(arm.read_text() + "\n<!-- edited -->\n")
    after = case_id(load_scenario(tmp_path / "ros-arms-on-bus.yaml", {"horizon": 0.05}))
    assert before != after


def _scenario(tmp_path, arms: str, lock: str = "") -> Path:
    (tmp_path / "arms").symlink_to(ARMS)
    path = tmp_path / "s.yaml"
    path.write_text(f"model:\n  bus: {{mass: 200.0, size: [1.0, 1.0, 1.0]}}\n  arms:\n{arms}{lock}horizon: 0.01\n")
    return path


@pytest.mark.parametrize(
    "arms, lock, message",
    [
        (
            "    - {url: arms/mj_arm.xml}\n    - {url: arms/mj_arm.xml}\n",
            "",
            "model.arms[1].prefix: is model.arms[0]'s too, on the same file: two copies of one arm need prefixes",
        ),
        (
            "    - {url: arms/mj_arm.xml}\n",
            "  lock: {elbow: open}\n",
            "model.lock.elbow: must be a number (got 'open')",
        ),
        ("    - {url: arms/mj_arm.xml}\n", "  lock: [elbow]\n", "model.lock: must be a mapping (name: value)"),
        ("    - {url: arms/mj_arm.xml, prefx: a_}\n", "", "model.arms[0].prefx: unknown key; allowed: url, mount"),
    ],
)
def test_arms_that_collide_and_bad_locks_are_exit_2_in_one_line(tmp_path, capsys, arms, lock, message):
    scenario = _scenario(tmp_path, arms, lock)
    for command in (
        ["check-model", str(scenario), "--samples", "1"],
        ["run", str(scenario), "--out", str(tmp_path / "o")],
    ):
        assert main(command) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err and "Traceback" not in err, err
        assert not (tmp_path / "o").exists()


def test_two_arms_of_different_files_without_prefixes_get_mounts_of_their_own(tmp_path):
    """The mounts are named by the arms' places (arm0_mount, arm1_mount): two files without
    prefixes do not collide there, and their joints, whose names do, are named in the refusal."""
    (tmp_path / "other.urdf").write_text((ARMS / "small_arm.urdf").read_text())
    from ffsm.models.compose import ArmSpec, BusSpec
    from ffsm.models.robot import model_source

    bus = BusSpec("bus", 200.0, (), (1.0, 1.0, 1.0), ())
    arms = [
        ArmSpec(str(ARMS / "small_arm.urdf"), (0, 0, 0.5), (0, 0, 0), ""),
        ArmSpec(str(tmp_path / "other.urdf"), (0, 0, -0.5), (0, 0, 0), ""),
    ]
    with pytest.raises(ParameterError, match="give each arm its own prefix"):
        build_plant(source=model_source(bus=bus, arms=arms))
    plant, robot = build_plant(
        source=model_source(bus=bus, arms=[arms[0], ArmSpec(arms[1].url, (0, 0, -0.5), (0, 0, 0), "b_")])
    )
    welds = sorted(
        plant.get_joint(i).name() for i in plant.GetJointIndices() if plant.get_joint(i).name().endswith("mount")
    )
    one = build_plant(source=model_source(bus=bus, arms=arms[:1]))[1]
    assert welds == ["arm0_mount", "arm1_mount"] and robot.n == 2 * one.n


def test_check_model_takes_a_shipped_scenarios_name(capsys):
    assert main(["check-model", "dual-arm-proposed", "--samples", "1", "--json"]) == 0
    assert '"n": 6' in capsys.readouterr().out
