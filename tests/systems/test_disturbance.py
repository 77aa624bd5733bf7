import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.autodiffutils import AutoDiffXd

from ffsm.systems.disturbance import Disturbance
from ffsm.systems.params import DisturbanceParams


def paper_d(t):
    S, w = math.sin, 200 * math.pi
    return np.array(
        [
            0.03 * S(t) + 0.005 * S(w * t),
            0.03 * S(2 * t) + 0.005 * S(w * t),
            0.01 * S(t) + 0.002 * S(w * t),
            0.01 * S(2 * t) + 0.001 * S(w * t),
            0.02 * S(t) + 0.002 * S(w * t),
            0.01 * S(3 * t) + 0.001 * S(w * t),
            0.02 * S(3 * t) + 0.003 * S(w * t),
        ]
    )


@pytest.mark.parametrize("t", [0.0, 0.0012, 0.7, 3.3])
def test_paper_disturbance(t):
    s = Disturbance()
    assert s.get_output_port(0).get_name() == "d" and s.get_output_port(0).size() == 7
    ctx = s.CreateDefaultContext()
    ctx.SetTime(t)
    assert_allclose(s.get_output_port(0).Eval(ctx), paper_d(t), atol=1e-15)


@pytest.mark.parametrize("scale", [2.0, 0.0, 0.5])
def test_scale_multiplies_the_papers_disturbance(scale):
    """DisturbanceParams(scale=k) outputs k times the paper's d(t) (the robustness study's knob)."""
    s = Disturbance(DisturbanceParams(scale=scale))
    ctx = s.CreateDefaultContext()
    for t in (0.0012, 0.7, 3.3):
        ctx.SetTime(t)
        assert_allclose(s.get_output_port(0).Eval(ctx), scale * paper_d(t), rtol=1e-14, atol=1e-17)


def test_switched_off_and_custom():
    ctx_t = 0.4
    off = Disturbance(DisturbanceParams(enabled=False))
    c = off.CreateDefaultContext()
    c.SetTime(ctx_t)
    assert_allclose(off.get_output_port(0).Eval(c), 0.0)
    custom = Disturbance(DisturbanceParams(amplitude=[[1.0]] * 7, frequency=[[2.0]] * 7))
    c = custom.CreateDefaultContext()
    c.SetTime(ctx_t)
    assert_allclose(custom.get_output_port(0).Eval(c), [math.sin(0.8)] * 7)


def test_autodiff():
    ad = Disturbance().ToAutoDiffXd()
    ctx = ad.CreateDefaultContext()
    ctx.SetTime(AutoDiffXd(0.5, [1.0]))
    d0 = ad.get_output_port(0).Eval(ctx)[0]
    w = 200 * math.pi
    assert d0.derivatives()[0] == pytest.approx(0.03 * math.cos(0.5) + 0.005 * w * math.cos(w * 0.5))


def test_invalid():
    with pytest.raises(ValueError, match=r"disturbance\.frequency"):
        Disturbance(DisturbanceParams(amplitude=[[1.0, 2.0]] * 7, frequency=[[1.0]] * 7))
    with pytest.raises(ValueError, match=r"disturbance\.amplitude"):
        Disturbance(DisturbanceParams(amplitude=[[1.0]] * 6, frequency=[[1.0]] * 6), n=7)


def test_one_row_for_every_joint_and_any_n():
    s = Disturbance(DisturbanceParams(amplitude=[0.5, 0.25], frequency=[1.0, 3.0]), n=2)
    ctx = s.CreateDefaultContext()
    ctx.SetTime(0.3)
    assert_allclose(s.get_output_port(0).Eval(ctx), [0.5 * math.sin(0.3) + 0.25 * math.sin(0.9)] * 2, rtol=1e-15)
    off = Disturbance(DisturbanceParams(enabled=False), n=2)  # the paper's 7 rows are not needed when off
    c = off.CreateDefaultContext()
    c.SetTime(0.3)
    assert off.get_output_port(0).size() == 2 and np.all(off.get_output_port(0).Eval(c) == 0.0)
