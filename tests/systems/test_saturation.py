import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.primitives import Saturation

from ffsm.systems.params import PAPER_U_MAX
from ffsm.systems.saturation import ActuatorSaturation


def evaluate(system, u_c):
    ctx = system.CreateDefaultContext()
    system.GetInputPort("u_c").FixValue(ctx, u_c)
    return system.GetOutputPort("u").Eval(ctx), system.GetOutputPort("delta_c").Eval(ctx)


def test_ports_and_feedthrough():
    s = ActuatorSaturation(PAPER_U_MAX)
    assert s.get_input_port(0).get_name() == "u_c" and s.get_input_port(0).size() == 7
    assert [s.get_output_port(i).get_name() for i in range(2)] == ["u", "delta_c"]
    assert s.HasDirectFeedthrough(0, 0) and s.HasDirectFeedthrough(0, 1)


def test_eq_8_and_10_by_hand():
    u_c = np.array([70.0, -50.0, 10.0, -30.0, 25.0001, 0.0, -100.0])
    u, dc = evaluate(ActuatorSaturation(PAPER_U_MAX), u_c)
    assert_allclose(u, [60, -50, 10, -25, 25, 0, -30])
    assert_allclose(dc, [-10, 0, 0, 5, -0.0001, 0, 70], atol=1e-12)
    assert_allclose(u, u_c + dc)  # eq. (9)


def test_agrees_with_drake_saturation(rng):
    ours = ActuatorSaturation(PAPER_U_MAX)
    theirs = Saturation(-np.array(PAPER_U_MAX), np.array(PAPER_U_MAX))
    for _ in range(20):
        u_c = rng.normal(scale=60, size=7)
        ctx = theirs.CreateDefaultContext()
        theirs.get_input_port(0).FixValue(ctx, u_c)
        assert_allclose(evaluate(ours, u_c)[0], theirs.get_output_port(0).Eval(ctx))


def test_healthy_passthrough():
    u_c = np.array([1e4, -3.0, 0.0, 5.0, 6.0, -7.0, 8.0])
    u, dc = evaluate(ActuatorSaturation(None, n=7), u_c)
    assert_allclose(u, u_c)
    assert np.all(dc == 0.0)


def test_autodiff():
    ad = ActuatorSaturation(PAPER_U_MAX).ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    u_c = [AutoDiffXd(100.0, [1.0])] + [AutoDiffXd(1.0, [1.0])] * 6
    ad.GetInputPort("u_c").FixValue(ctx, u_c)
    u = ad.GetOutputPort("u").Eval(ctx)
    assert u[0].value() == 60.0 and np.all(u[0].derivatives() == 0.0)  # clipped: no sensitivity
    assert u[1].value() == 1.0 and u[1].derivatives()[0] == 1.0


@pytest.mark.parametrize("u_max", [[1.0] * 6, [0.0] + [1.0] * 6, [-1.0] * 7, [float("inf")] * 7, [float("nan")] * 7])
def test_invalid(u_max):
    with pytest.raises(ValueError, match="u_max"):
        ActuatorSaturation(u_max, n=7)


def test_one_limit_for_every_joint_and_any_n():
    u, dc = evaluate(ActuatorSaturation(2.0, n=3), np.array([3.0, -1.0, -5.0]))
    assert_allclose(u, [2.0, -1.0, -2.0])
    assert_allclose(dc, [-1.0, 0.0, 3.0])
    with pytest.raises(ValueError, match="number of joints"):
        ActuatorSaturation(None)
