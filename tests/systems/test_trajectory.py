import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.autodiffutils import AutoDiffXd
from pydrake.trajectories import PiecewisePolynomial

from ffsm.systems.trajectory import DesiredTrajectory, ExponentialTrajectory


def paper_qd(t):
    """Section 4, typed from the paper ("s0.17" read as 0.17)."""
    E = math.exp
    return np.array(
        [
            0.15 - 0.14 * E(-t) + 0.07 * E(-2 * t),
            1.05 + 0.1 * E(-t) - 0.05 * E(-2 * t),
            0.17 + 0.1 * E(-2 * t) - 0.2 * E(-t),
            0.48 - 0.1 * E(-3 * t) + 0.3 * E(-t),
            0.8 - 0.05 * E(-2 * t) + 0.1 * E(-t),
            -0.2 + 0.2 * E(-t) - 0.1 * E(-2 * t),
            0.7 + 0.25 * E(-2 * t) - 0.5 * E(-t),
        ]
    )


def paper_qd_dot(t):
    E = math.exp
    return np.array(
        [
            0.14 * E(-t) - 0.14 * E(-2 * t),
            -0.1 * E(-t) + 0.1 * E(-2 * t),
            -0.2 * E(-2 * t) + 0.2 * E(-t),
            0.3 * E(-3 * t) - 0.3 * E(-t),
            0.1 * E(-2 * t) - 0.1 * E(-t),
            -0.2 * E(-t) + 0.2 * E(-2 * t),
            -0.5 * E(-2 * t) + 0.5 * E(-t),
        ]
    )


def eval_ports(system, t):
    ctx = system.CreateDefaultContext()
    ctx.SetTime(t)
    return [system.GetOutputPort(n).Eval(ctx) for n in ("q_d", "qdot_d", "qddot_d")]


def test_ports():
    s = DesiredTrajectory()
    assert s.num_input_ports() == 0
    assert [s.get_output_port(i).get_name() for i in range(3)] == ["q_d", "qdot_d", "qddot_d"]
    assert all(s.get_output_port(i).size() == 7 for i in range(3))


@pytest.mark.parametrize("t", [0.0, 0.37, 2.0, 9.5])
def test_paper_trajectory_and_derivatives(t):
    q, qd, qdd = eval_ports(DesiredTrajectory(), t)
    assert_allclose(q, paper_qd(t), atol=1e-15)
    assert_allclose(qd, paper_qd_dot(t), atol=1e-15)
    h = 1e-5  # central difference of the analytic velocity
    assert_allclose(qdd, (paper_qd_dot(t + h) - paper_qd_dot(t - h)) / (2 * h), atol=1e-9)


def test_initial_error_inside_bound_and_zero_velocity():
    q0 = np.array([0, np.pi / 3, 0, np.pi / 4, np.pi / 4, 0, np.pi / 6])
    q, qd, _ = eval_ports(DesiredTrajectory(), 0.0)
    e1 = q0 - q
    assert_allclose(e1, [-0.08, -0.0528, -0.07, 0.1054, -0.0646, 0.1, 0.0736], atol=1e-4)
    assert np.all(np.abs(e1) < 0.15)
    assert_allclose(qd, 0, atol=1e-16)


def test_autodiff_copy_gives_the_same_values():
    ad = DesiredTrajectory().ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    ctx.SetTime(AutoDiffXd(0.8))
    qd = ad.GetOutputPort("qdot_d").Eval(ctx)
    assert_allclose([v.value() for v in qd], paper_qd_dot(0.8), atol=1e-15)
    ctx.SetTime(AutoDiffXd(0.8, [1.0]))  # documented: no gradients with respect to time
    with pytest.raises(RuntimeError, match="gradients w.r.t. time"):
        ad.GetOutputPort("q_d").Eval(ctx)


def test_all_three_outputs_come_from_one_cpp_source():
    d = DesiredTrajectory()
    names = sorted(d.GetSystems()[i].get_name() for i in range(len(d.GetSystems())))
    assert names == ["exponentials", "split"]
    assert all(type(s).__module__.startswith("pydrake") for s in d.GetSystems())


def test_drake_trajectory_option():
    times = [0.0, 1.0, 2.0]
    knots = np.array([[0.0, 1.0, 4.0]] * 7)
    pp = PiecewisePolynomial.CubicShapePreserving(times, knots)
    q, qd, qdd = eval_ports(DesiredTrajectory(trajectory=pp), 1.5)
    assert_allclose(q, pp.value(1.5)[:, 0])
    assert_allclose(qd, pp.EvalDerivative(1.5, 1)[:, 0])
    assert_allclose(qdd, pp.EvalDerivative(1.5, 2)[:, 0])


@pytest.mark.parametrize(
    "field,value,msg",
    [
        ("offset", [0.0] * 6, "trajectory.offset"),
        ("rate", [1.0, float("nan"), 3.0], "trajectory.rate"),
        ("amplitude", [[0.0, 0.0]] * 7, "trajectory.amplitude"),
    ],
)
def test_invalid_params(field, value, msg):
    p = ExponentialTrajectory()
    setattr(p, field, value)
    with pytest.raises(ValueError, match=msg.replace(".", r"\.")):
        DesiredTrajectory(p, n=7)  # the paper's 7 joints


# ------------------------------------------------------------------ trajectory.kind: waypoints | file


def _waypoints(**kw):
    from ffsm.systems.trajectory import TrajectoryConfig

    return TrajectoryConfig(kind="waypoints", **kw).validate()


def test_two_waypoints_are_the_rest_to_rest_cubic():
    """Two samples, zero end velocities: q(t) = q0 + Δq (3τ² − 2τ³), τ = t/T, by hand; the
    Diagram's ports (Drake's TrajectorySource) give it and both derivatives."""
    q0, q1, T = np.linspace(0.1, 0.7, 7), np.linspace(0.3, -0.3, 7), 2.0
    cfg = _waypoints(times=[0.0, T], positions=[list(q0), list(q1)])
    system = DesiredTrajectory(cfg)
    for t in (0.0, 0.3, 1.0, 1.7, 2.0):
        tau, dq = t / T, q1 - q0
        want = (q0 + dq * (3 * tau**2 - 2 * tau**3), dq * (6 * tau - 6 * tau**2) / T, dq * (6 - 12 * tau) / T**2)
        for got, w in zip(eval_ports(system, t), want):
            assert_allclose(got, w, atol=1e-12)
        for got, w in zip(cfg.evaluate(t), want):
            assert_allclose(got, w, atol=1e-12)
    # held outside the times, derivatives zero
    assert_allclose(cfg.evaluate(3.0)[0], q1, atol=1e-15)
    assert_allclose(eval_ports(system, 3.0)[0], q1, atol=1e-15)
    assert_allclose(eval_ports(system, 3.0)[2], 0.0)


@pytest.mark.parametrize("end", ["zero", "not_a_knot"])
def test_waypoint_spline_interpolates_with_continuous_acceleration(end):
    """Five samples: the spline passes through each, q̈_d is continuous at the interior knots
    (what the C2 cubic promises), and the end velocities are zero when asked."""
    t = np.array([0.0, 0.5, 1.2, 2.0, 3.0])
    q = np.stack([np.sin(t + j) * 0.2 + 0.1 * j for j in range(7)], 1)
    cfg = _waypoints(times=list(t), positions=q.tolist(), end_velocity=end)
    pp = cfg.spline()
    for ti, qi in zip(t, q):
        assert_allclose(pp.value(ti).ravel(), qi, atol=1e-12)
    acc = pp.derivative(2)
    for ti in t[1:-1]:
        assert_allclose(acc.value(ti - 1e-9).ravel(), acc.value(ti + 1e-9).ravel(), atol=1e-6)
    vel = pp.derivative(1)
    if end == "zero":
        assert_allclose(vel.value(0.0).ravel(), 0.0, atol=1e-12)
        assert_allclose(vel.value(3.0).ravel(), 0.0, atol=1e-12)
    else:  # not-a-knot: third derivative continuous at the second and last-but-one knots
        jerk = pp.derivative(3)
        for ti in (t[1], t[-2]):
            assert_allclose(jerk.value(ti - 1e-9).ravel(), jerk.value(ti + 1e-9).ravel(), atol=1e-5)
        assert np.abs(vel.value(0.0)).max() > 1e-3


def test_file_trajectories_equal_the_waypoints(tmp_path):
    """An .npz (t, q) and a .csv (header, 8 columns) of the same samples give the spline of the
    waypoints, through the scenario loader (a relative path is relative to the scenario file)."""
    from ffsm.diagrams import load_scenario

    t = np.array([0.0, 1.0, 2.5, 4.0])
    q0 = np.array([0.0, 1.04719755, 0.0, 0.78539816, 0.78539816, 0.0, 0.52359878])
    q = q0 + 0.05 * np.outer(np.sin(t), np.ones(7))
    np.savez(tmp_path / "traj.npz", t=t, q=q)
    (tmp_path / "traj.csv").write_text(
        "t,q1,q2,q3,q4,q5,q6,q7\n"
        + "\n".join(",".join(repr(float(v)) for v in (ti, *qi)) for ti, qi in zip(t, q))
        + "\n"
    )
    ref = _waypoints(times=list(t), positions=q.tolist())
    for name in ("traj.npz", "traj.csv"):
        (tmp_path / "s.yaml").write_text(f"base: healthy-proposed\ntrajectory: {{kind: file, file: {name}}}\n")
        s = load_scenario(str(tmp_path / "s.yaml"))
        assert s.trajectory.file == str(tmp_path / name)
        for ti in (0.0, 0.4, 1.0, 3.3):
            for got, want in zip(s.trajectory.evaluate(ti), ref.evaluate(ti)):
                assert_allclose(got, want, atol=1e-14)


@pytest.mark.parametrize(
    "content, message",
    [
        ("t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n", "trajectory.file: the .csv needs 8 columns"),
        ("0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0,0\n", "trajectory.file: times must increase strictly"),
        ("0,0,0,0,0,0,0,0\n1,0,0,nan,0,0,0,0\n", "trajectory.file: holds a NaN"),
        ("0,0,0,0,0,0,0,0\n1,0,zero,0,0,0,0,0\n", "trajectory.file: every row of the .csv after its header"),
        ("0,0,0,0,0,0,0,0\n", "trajectory.file: must give at least 2 samples"),
        ("npz-without-q", "trajectory.file: the .npz has no array q"),
    ],
)
def test_bad_trajectory_files_exit_2_naming_the_field(tmp_path, capsys, content, message):
    from ffsm.diagrams.cli import main

    if content == "npz-without-q":
        path = tmp_path / "bad.npz"
        np.savez(path, t=np.arange(3.0))
    else:
        path = tmp_path / "bad.csv"
        path.write_text(content)
    code = main(
        [
            "run",
            "healthy-proposed",
            "--out",
            str(tmp_path / "o"),
            "--set",
            "trajectory.kind=file",
            "--set",
            f"trajectory.file={path}",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()


def test_waypoints_start_checked_against_rho0(tmp_path, capsys):
    """The initial error must lie inside ρ(0) for the proposed controller (its barrier)."""
    from ffsm.diagrams.cli import main

    far = [[0.5, 1.05, 0.0, 0.79, 0.79, 0.0, 0.52], [0.5, 1.05, 0.0, 0.79, 0.79, 0.0, 0.52]]
    code = main(
        [
            "run",
            "healthy-proposed",
            "--horizon",
            "0.01",
            "--out",
            str(tmp_path / "o"),
            "--set",
            "trajectory.kind=waypoints",
            "--set",
            "trajectory.times=[0, 1]",
            "--set",
            f"trajectory.positions={far}",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "initial.q" in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()
