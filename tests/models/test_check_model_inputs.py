"""``ffsm check-model`` checks what a run and its replay need, and decides: every mesh resolves
(a missing file and an unmapped ``package://`` fail, naming them), a continuous joint is
compared with Pinocchio as Pinocchio stores it, ``--samples`` and ``--seed`` are bounded, a
model that fails only one momentum fails, and a 1e-6 relative difference from Pinocchio fails."""

import json
from pathlib import Path

import numpy as np
import pytest

from ffsm.diagrams.cli import main
from ffsm.models import check
from ffsm.models.check import check_model
from ffsm.models.robot import build_plant

DATA = Path(__file__).resolve().parent.parent / "data" / "models"
TRIANGLE = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n"


def meshed_model(folder: Path) -> Path:
    """One-joint model whose base is drawn by meshes/base.obj beside it and whose paddle by
    package://arm_meshes/paddle.obj (neither file written here)."""
    text = (DATA / "one_joint.urdf").read_text()
    text = text.replace('<box size="0.5 0.5 0.5"/>', '<mesh filename="meshes/base.obj"/>')
    text = text.replace('<box size="0.8 0.05 0.05"/>', '<mesh filename="package://arm_meshes/paddle.obj"/>')
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "arm.urdf").write_text(text)
    return folder / "arm.urdf"


def test_a_missing_mesh_and_an_unmapped_package_fail_naming_them(tmp_path, capsys):
    urdf = meshed_model(tmp_path / "robot")
    assert main(["check-model", str(urdf)]) == 3
    out = capsys.readouterr().out.splitlines()
    geometry = [ln for ln in out if ln.startswith("geometry")]
    assert len(geometry) == 1 and ": fail (" in geometry[0]
    base = tmp_path / "robot" / "meshes" / "base.obj"  # the pre-pass makes the relative path absolute
    assert f"arm.urdf:6: error: URI '{base}' resolved to '{base}' which does not exist" in geometry[0]
    assert out[-1] == "check-model: fail"
    (tmp_path / "robot" / "meshes").mkdir()
    (tmp_path / "robot" / "meshes" / "base.obj").write_text(TRIANGLE)
    report = check_model(str(urdf))  # the base's mesh is there; the package is not mapped
    g = report["checks"]["geometry"]
    assert g["status"] == "fail" and "unknown package 'arm_meshes'" in g["why"] and "--package" in g["why"]
    assert report["status"] == "fail"
    (tmp_path / "arm").mkdir()
    (tmp_path / "arm" / "paddle.obj").write_text(TRIANGLE)
    assert main(["check-model", str(urdf), "--package", f"arm_meshes={tmp_path / 'arm'}", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["checks"]["geometry"] == {"status": "pass", "geometries": 2, "meshes": 2}
    assert report["status"] == "pass"


def test_a_continuous_joint_is_compared_as_pinocchio_stores_it():
    """shoulder continuous (Pinocchio: nq 2, (cos q, sin q)), elbow revolute: Pinocchio's nq is
    Drake's + 1, nv the same, and H* and the accelerations agree to rounding."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(DATA / "continuous.urdf"), pin.JointModelFreeFlyer())
    assert (model.nq, model.nv) == (7 + 2 + 1, 6 + 2)
    report = check_model(str(DATA / "continuous.urdf"), samples=8)
    p = report["checks"]["pinocchio"]
    assert p["status"] == "pass", p
    assert p["max_rel_diff_H_star"] < 1e-12 and p["max_rel_diff_joint_accelerations"] < 1e-12
    assert report["status"] == "pass"


@pytest.mark.parametrize(
    "flags, field, allowed",
    [
        (["--samples", "0"], "--samples", "from 1 to 10,000"),
        (["--samples", "100000000000"], "--samples", "from 1 to 10,000"),
        (["--seed", "-1"], "--seed", "from 0 to 9,223,372,036,854,775,807"),
        (["--seed", str(2**63)], "--seed", "from 0 to 9,223,372,036,854,775,807"),
    ],
)
def test_samples_and_seed_out_of_range_are_exit_2_in_one_line(flags, field, allowed, capsys):
    assert main(["check-model", str(DATA / "one_joint.urdf"), *flags]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"ffsm: error: {field}: must be an integer {allowed} (got ")
    check.check_sampling(check.MAX_SAMPLES, check.MAX_SEED)  # the bounds themselves are allowed
    with pytest.raises(check.ParameterError, match="^samples: "):
        check_model(str(DATA / "one_joint.urdf"), samples=True)


def test_a_model_that_fails_only_the_linear_momentum_fails(monkeypatch, capsys):
    """Under gravity (a uniform field acting at the centre of mass) the linear momentum grows
    by m g t while the angular momentum about the centre of mass stays: only one of the two
    drifts is beyond the tolerance, and that fails the check and the model."""
    monkeypatch.setattr(
        check, "build_plant", lambda url, packages, **kw: build_plant(url, packages, **kw, gravity=(0.0, 0.0, -9.81))
    )
    assert main(["check-model", str(DATA / "continuous.urdf"), "--json"]) == 3
    report = json.loads(capsys.readouterr().out)
    m = report["checks"]["momentum"]
    assert m["status"] == "fail" and report["status"] == "fail"
    assert m["linear_drift_rel"] > 0.1 and m["angular_drift_rel"] < check.MOMENTUM_RTOL
    assert [k for k, c in report["checks"].items() if c["status"] != "pass"] == ["momentum"]


def test_a_difference_of_1e_6_relative_from_pinocchio_fails(monkeypatch):
    """Pinocchio's model with the forearm's mass and inertia scaled by 1 + 2e-6: H* differs by
    ~1e-6 relative, beyond PIN_RTOL (1e-8)."""
    import pinocchio as pin

    real = check._pinocchio_model

    def perturbed(robot, plant=None):
        model, why = real(robot, plant)
        i = model.getJointId("elbow")
        inertia = model.inertias[i]
        model.inertias[i] = pin.Inertia(inertia.mass * (1 + 2e-6), inertia.lever, inertia.inertia * (1 + 2e-6))
        return model, why

    monkeypatch.setattr(check, "_pinocchio_model", perturbed)
    p = check_model(str(DATA / "continuous.urdf"), samples=3)["checks"]["pinocchio"]
    assert 1e-7 < p["max_rel_diff_H_star"] < 1e-5
    assert p["status"] == "fail" and p["tolerance"] == check.PIN_RTOL == 1e-8
    assert np.isfinite(p["max_rel_diff_joint_accelerations"])


def test_a_nearly_singular_H_star_fails_the_spd_check(tmp_path):
    """The continuous model with the forearm's inertia about its own (elbow, y) axis 1e-9
    kg m^2 and its centre of mass on that axis: H*'s smallest eigenvalue is ~1e-9 of the
    largest's order 0.1-1, so the ratio is below SPD_RTOL (1e-9) though H* is not singular."""
    text = (
        (DATA / "continuous.urdf")
        .read_text()
        .replace(
            '<inertial><origin xyz="0.3 0 0"/><mass value="3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.09" iyz="0" '
            'izz="0.09"/>',
            '<inertial><origin xyz="0 0 0"/><mass value="3"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="1e-10" iyz="0" '
            'izz="0.05"/>',
        )
    )
    assert 'iyy="1e-10"' in text
    (tmp_path / "thin.urdf").write_text(text)
    s = check_model(str(tmp_path / "thin.urdf"), samples=3)["checks"]["H_star_spd"]
    assert 0 < s["min_eigenvalue_ratio"] < check.SPD_RTOL and s["status"] == "fail"


def test_joint_accelerations_that_differ_by_1e_6_relative_fail(monkeypatch):
    """H* equal to rounding, Pinocchio's joint accelerations scaled by 1 + 1e-6: the check
    compares the accelerations too, so it fails."""
    import pinocchio as pin

    real = pin.aba
    monkeypatch.setattr(pin, "aba", lambda *args: real(*args) * (1 + 1e-6))
    p = check_model(str(DATA / "continuous.urdf"), samples=3)["checks"]["pinocchio"]
    assert p["max_rel_diff_H_star"] < 1e-12
    assert 5e-7 < p["max_rel_diff_joint_accelerations"] < 2e-6 and p["status"] == "fail"


def test_random_states_spread_over_the_joints_spans(rng):
    """check-model's random states: over 200 draws each joint of the continuous model takes
    values across ±π (so H* and the accelerations are compared away from q = 0)."""
    from ffsm.models.check import random_state
    from ffsm.models.robot import load_robot

    robot = load_robot(str(DATA / "continuous.urdf"))
    q = np.array([random_state(robot, rng)[7:9] for _ in range(200)])
    assert np.all(np.abs(q) <= np.pi)
    assert np.all(q.min(axis=0) < -2.5) and np.all(q.max(axis=0) > 2.5)
    assert abs(np.corrcoef(q.T)[0, 1]) < 0.3  # drawn independently per joint
