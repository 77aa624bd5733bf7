"""The per-joint rules at their edges: a robot of more joints than the paper's 7 gets none of
the paper's 7-entry defaults (its missing gains are errors, the argued defaults apply), and a
one-number list is expanded to n entries in the loaded scenario and in the sweep's case id."""

from pathlib import Path

import pytest

from ffsm.diagrams import load_scenario
from ffsm.diagrams.sweeps.spec import case_id
from ffsm.systems.params import ParameterError

MODELS = Path(__file__).resolve().parent.parent / "data" / "models"
EIGHT = MODELS / "eight_joints.urdf"  # two 4-joint arms on one base: n = 8


def eight_joint_scenario(tmp_path, gains="{K1: 1.5, K2: 1.0, Gamma4: 2.0}"):
    path = tmp_path / "eight.yaml"
    path.write_text(f"""model: {{url: {EIGHT}}}
controller: {{kind: proposed, proposed: {gains}}}
trajectory: {{offset: 0.3, amplitude: [[0.1, -0.05, 0.0]]}}
horizon: 0.1
""")
    return path


def test_a_robot_of_eight_joints_gets_the_argued_defaults_not_the_papers(tmp_path):
    """n = 8 > 7: no disturbance (the paper's is 7 rows), the arm at rest on its trajectory
    (q(0) = q_d(0) = offset + Σ amplitudes = 0.3 + 0.1 − 0.05 on every joint), Ω(0) = 0,
    every gain 8 entries."""
    s = load_scenario(eight_joint_scenario(tmp_path))
    assert s.robot().n == 8
    assert s.disturbance.enabled is False
    assert s.initial.q == pytest.approx([0.35] * 8, abs=1e-15)
    assert s.initial.v == [0.0] * 8
    assert s.controller.proposed.Omega_init == [0.0] * 8
    assert s.controller.proposed.K1 == [1.5] * 8 and s.controller.proposed.Gamma4 == [2.0] * 8


def test_a_robot_of_eight_joints_must_give_its_gains(tmp_path):
    with pytest.raises(ParameterError) as err:
        load_scenario(eight_joint_scenario(tmp_path, gains="{K2: 1.0, Gamma4: 2.0}"))
    assert err.value.field == "controller.proposed.K1"
    assert "must be given: the model" in str(err.value) and "(8 joints) is not the paper's arm" in str(err.value)


def test_a_one_number_list_is_n_entries_when_loaded_and_in_the_case_id():
    """dual-arm-proposed (n = 6) with K1 = [2.0]: loaded as six entries, the same case (id)
    as K1 = 2.0 and as the six entries written out; another value is another case."""
    listed = load_scenario("dual-arm-proposed", {"controller.proposed.K1": "[2.0]"})
    assert listed.controller.proposed.K1 == [2.0] * 6
    number = load_scenario("dual-arm-proposed", {"controller.proposed.K1": "2.0"})
    written = load_scenario("dual-arm-proposed", {"controller.proposed.K1": "[2.0, 2.0, 2.0, 2.0, 2.0, 2.0]"})
    other = load_scenario("dual-arm-proposed", {"controller.proposed.K1": "[2.5]"})
    assert case_id(listed) == case_id(number) == case_id(written) != case_id(other)


def test_a_waypoint_of_one_number_is_n_entries_when_loaded():
    """planar-proposed (n = 2) with waypoints: a position of one number stands for both
    joints (the ``columns`` form), a list of two is kept."""
    s = load_scenario(
        "planar-proposed",
        {
            "trajectory.kind": "waypoints",
            "trajectory.times": "[0.0, 1.0]",
            "trajectory.positions": "[0.4, [0.6, 0.9]]",
            "initial.q": "[0.4, 0.4]",
        },
    )
    assert s.trajectory.positions == [[0.4, 0.4], [0.6, 0.9]]
