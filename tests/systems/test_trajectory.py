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
    return np.array([0.15 - 0.14 * E(-t) + 0.07 * E(-2 * t), 1.05 + 0.1 * E(-t) - 0.05 * E(-2 * t),
                     0.17 + 0.1 * E(-2 * t) - 0.2 * E(-t), 0.48 - 0.1 * E(-3 * t) + 0.3 * E(-t),
                     0.8 - 0.05 * E(-2 * t) + 0.1 * E(-t), -0.2 + 0.2 * E(-t) - 0.1 * E(-2 * t),
                     0.7 + 0.25 * E(-2 * t) - 0.5 * E(-t)])


def paper_qd_dot(t):
    E = math.exp
    return np.array([0.14 * E(-t) - 0.14 * E(-2 * t), -0.1 * E(-t) + 0.1 * E(-2 * t),
                     -0.2 * E(-2 * t) + 0.2 * E(-t), 0.3 * E(-3 * t) - 0.3 * E(-t),
                     0.1 * E(-2 * t) - 0.1 * E(-t), -0.2 * E(-t) + 0.2 * E(-2 * t),
                     -0.5 * E(-2 * t) + 0.5 * E(-t)])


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


@pytest.mark.parametrize("field,value,msg", [
    ("offset", [0.0] * 6, "trajectory.offset"),
    ("rate", [1.0, float("nan"), 3.0], "trajectory.rate"),
    ("amplitude", [[0.0, 0.0]] * 7, "trajectory.amplitude"),
])
def test_invalid_params(field, value, msg):
    p = ExponentialTrajectory()
    setattr(p, field, value)
    with pytest.raises(ValueError, match=msg.replace(".", r"\.")):
        DesiredTrajectory(p)
