import math

import pytest
from numpy.testing import assert_allclose
from pydrake.autodiffutils import AutoDiffXd

from ffsm.systems.bound import PerformanceBound, rho
from ffsm.systems.params import BoundParams


def test_ports_and_values():
    s = PerformanceBound(n=7)
    assert s.num_input_ports() == 0 and s.get_output_port(0).get_name() == "rho"
    ctx = s.CreateDefaultContext()
    assert_allclose(s.get_output_port(0).Eval(ctx), 0.15)
    for t in (1.0, 4.0, 10.0):
        ctx.SetTime(t)
        expected = (0.15 - 5e-6) * math.exp(-2.5 * t) + 5e-6
        assert_allclose(s.get_output_port(0).Eval(ctx), [expected] * 7, rtol=1e-14)
    ctx.SetTime(4.0)
    assert s.get_output_port(0).Eval(ctx)[0] == pytest.approx(1.181e-5, rel=1e-3)  # 0.149995 e^-10 + 5e-6


def test_custom_params_and_autodiff():
    s = PerformanceBound(BoundParams(rho0=1.0, rho_inf=0.1, l0=1.0), 7)
    for system, scalar in ((s, float), (s.ToAutoDiffXd(), AutoDiffXd)):
        ctx = system.CreateDefaultContext()
        ctx.SetTime(scalar(2.0))
        r = system.get_output_port(0).Eval(ctx)
        value = [v.value() for v in r] if scalar is AutoDiffXd else r
        assert_allclose(value, [0.9 * math.exp(-2) + 0.1] * 7, rtol=1e-14)
    assert rho(BoundParams(rho0=1.0, rho_inf=0.1, l0=1.0), 2.0)[0] == pytest.approx(0.9 * math.exp(-2) + 0.1, rel=1e-15)


@pytest.mark.parametrize(
    "kwargs,field",
    [
        (dict(rho0=0.1, rho_inf=0.1), "bound.rho0"),
        (dict(rho0=1e-7), "bound.rho0"),
        (dict(rho_inf=0.0), "bound.rho_inf"),
        (dict(l0=-1.0), "bound.l0"),
        (dict(rho0=float("inf")), "bound.rho0"),
    ],
)
def test_invalid(kwargs, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        PerformanceBound(BoundParams(**kwargs), 7)


def test_per_joint_bound_with_its_own_rates():
    """ρ0, ρ∞ and l0 per joint (one exponential each), and one number standing for every joint."""
    p = BoundParams(rho0=[0.2, 0.1], rho_inf=[1e-3, 2e-4], l0=[1.0, 4.0])
    s = PerformanceBound(p)
    ctx = s.CreateDefaultContext()
    ctx.SetTime(0.7)
    expected = [(0.2 - 1e-3) * math.exp(-0.7) + 1e-3, (0.1 - 2e-4) * math.exp(-2.8) + 2e-4]
    assert s.get_output_port(0).size() == 2
    assert_allclose(s.get_output_port(0).Eval(ctx), expected, rtol=1e-14)
    assert_allclose(rho(p, 0.7, 2), expected, rtol=1e-15)
    with pytest.raises(ValueError, match="number of joints"):
        PerformanceBound(BoundParams())
    with pytest.raises(ValueError, match=r"bound\.rho0: must be > rho_inf = 0\.3 \(joint 2\)"):
        PerformanceBound(BoundParams(rho0=[0.5, 0.2], rho_inf=0.3))
