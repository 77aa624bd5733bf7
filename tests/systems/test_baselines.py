"""FTSMC (eqs. 56-57) and ANFTSMC (eq. 58) against hand computations of the documented readings."""

import math
from fractions import Fraction as F

import numpy as np
import pytest
from numpy.testing import assert_allclose
from test_ppc_controller import NOMINAL, a_point, fixed_context

from ffsm.models import ReducedDynamics, initial_state
from ffsm.systems.baselines import ANFTSMCController, ANFTSMCParams, FTSMCController, FTSMCParams


def sgn(x):
    return math.copysign(1.0, x) if x else 0.0


def hand_ftsmc(x, qd, dqd, ddqd, H0, c0, form="fixed_time", tau=0.01, width=1e-3):
    a1 = [0.5, 0.6, 0.5, 0.6, 1.2, 0.8, 0.8]
    b1 = [0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2]
    g = 9 / 5 - 7 / 9
    a = 9 / 7
    q, v = x[7:14], x[20:27]
    e1, e2 = q - qd, v - dqd
    s, acc1, acc2 = [], [], []
    for i in range(7):
        sigma = 1 / (a1[i] * abs(e1[i]) ** g + b1[i])
        Phi = -a1[i] * g * abs(e1[i]) ** (g - 1) * sgn(e1[i]) * sigma**2 * e2[i]
        se = sigma * e2[i]
        s.append(e1[i] + abs(se) ** a * sgn(se))
        acc1.append(ddqd[i] - Phi / sigma * e2[i] - 7 / 9 * abs(se) ** (1 - a) * e2[i] / sigma if se else ddqd[i])
    ns = math.sqrt(sum(v * v for v in s))
    for i in range(7):
        sigma = 1 / (a1[i] * abs(e1[i]) ** g + b1[i])
        se = sigma * e2[i]
        gi = abs(e2[i]) ** (a - 1)
        mu = math.sin(math.pi / 2 * gi / tau) if gi <= tau else 1.0
        if form == "abs_2ma":
            w = abs(se) ** (2 - a) * mu
        elif e2[i] == 0:  # lim |σe2|^(1−a) sin(π/2 |e2|^(a−1)/τ) as e2 → 0
            w = sigma ** (1 - a) * math.pi / (2 * tau)
        else:
            w = abs(se) ** (1 - a) * mu
        reach = 2 * abs(s[i]) ** (5 / 3) * sgn(s[i]) + 2 * abs(s[i]) ** (5 / 9) * sgn(s[i])
        acc2.append(7 / 9 * w / sigma * reach)
    gain = 0.2 + 0.1 * math.sqrt(sum(a * a for a in q)) + 0.1 * sum(a * a for a in v)
    u1 = c0 + H0 @ np.array(acc1)
    u2 = -H0 @ np.array(acc2)
    u3 = -H0 @ (gain * np.array(s) / max(ns, width)) if max(ns, width) > 0 else np.zeros(7)
    return dict(
        s=np.array(s),
        u1=u1,
        u2=u2,
        u3=u3,
        u_c=u1 + u2 + u3,
        acc2=np.array(acc2),
        acc3=gain * np.array(s) / max(ns, width) if max(ns, width) > 0 else np.zeros(7),
    )


def hand_anftsmc(x, qd, dqd, ddqd, H0, c0, chat):
    Ka = [0.6, 0.8, 1.0, 0.8, 1.6, 0.8, 1.2]
    Kb = [0.6, 0.8, 0.8, 0.6, 1.0, 0.8, 1.2]
    q, v = x[7:14], x[20:27]
    e1, e2 = q - qd, v - dqd
    r = math.sqrt(sum(a * a for a in e1))
    # exact arithmetic: in floats the printed form gives k1 = 1 − 1e-16 and 0^(k1−1) = inf
    k1 = float(F(1, 2) + F(9, 14) + (F(9, 14) - F(1, 2)) * (1 if r > 1 else -1 if r < 1 else 0))
    a, eps0 = 11 / 13, 1e-3
    l1, l2 = (2 - a) * eps0 ** (a - 1), (a - 1) * eps0 ** (a - 2)
    s, acc1 = [], []
    for i in range(7):
        sbar = e2[i] + Ka[i] * abs(e1[i]) ** k1 * sgn(e1[i]) + Kb[i] * abs(e1[i]) ** a * sgn(e1[i])
        if sbar != 0 and abs(e1[i]) < eps0:
            sr, srd = l1 * e1[i] + l2 * e1[i] ** 2 * sgn(e1[i]), l1 * e2[i] + 2 * l2 * abs(e1[i]) * e2[i]
        else:
            sr, srd = abs(e1[i]) ** a * sgn(e1[i]), a * abs(e1[i]) ** (a - 1) * e2[i]
        s.append(e2[i] + Ka[i] * abs(e1[i]) ** k1 * sgn(e1[i]) + Kb[i] * sr)
        acc1.append(ddqd[i] - (k1 * Ka[i] * abs(e1[i]) ** (k1 - 1) * e2[i] + Kb[i] * srd))
    ns = math.sqrt(sum(a * a for a in s))
    k2 = float(F(1, 2) + F(9, 14) + (F(9, 14) - F(1, 2)) * (1 if ns > 1 else -1 if ns < 1 else 0))
    nq, nv2 = math.sqrt(sum(a * a for a in q)), sum(a * a for a in v)
    th = [math.tanh(si / 0.01) for si in s]
    acc2 = [0.8 * abs(si) ** k2 * sgn(si) + 0.5 * abs(si) ** (9 / 13) * sgn(si) for si in s]
    acc3 = [(chat[0] + chat[1] * nq + chat[2] * nv2) * t for t in th]
    sth = sum(si * t for si, t in zip(s, th))
    dchat = [1.8 * (sth - 0.01 * chat[0]), 1.5 * (nq * sth - 0.01 * chat[1]), 5.0 * (nv2 * sth - 0.01 * chat[2])]
    u1 = c0 + H0 @ np.array(acc1)
    u2 = -H0 @ np.array(acc2)
    u3 = -H0 @ np.array(acc3)
    return dict(s=np.array(s), u1=u1, u2=u2, u3=u3, u_c=u1 + u2 + u3, dchat=np.array(dchat))


@pytest.mark.parametrize("form", ["fixed_time", "abs_2ma"])
@pytest.mark.parametrize(
    "e1", [None, [0.9, -0.6, 0.3, 0.2, -0.5, 0.1, 0.4], [5e-4, -2e-4, 0.0, 1e-2, -1e-5, 3e-3, -9e-4]]
)
def test_ftsmc_against_hand(rng, e1, form):
    c = FTSMCController(FTSMCParams(u2_form=form, tau=0.01), nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng, e1=e1)
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1))
    H0, c0 = ReducedDynamics(*NOMINAL)(x)
    want = hand_ftsmc(x, qd, dqd, ddqd, H0, c0, form=form)
    for name in ("s", "u1", "u2", "u3", "u_c"):
        assert_allclose(c.GetOutputPort(name).Eval(ctx), want[name], rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("form", ["fixed_time", "abs_2ma"])
def test_ftsmc_finite_at_zero_velocity_error(form):
    """e2(0) = 0 exactly: the printed |σe2|^(−2/7) e2 of u1 is 0·∞, and so is u2's
    |σe2|^(1−a) μ_τ under fixed_time; the law stays finite. u2 is 0 under abs_2ma
    (|σe2|^(2−a) = 0) and the limit (π/(2τ)) σ^(1−a) under fixed_time."""
    c = FTSMCController(FTSMCParams(u2_form=form, tau=0.01), nominal=NOMINAL)
    x = initial_state()
    qd = x[7:14] - np.array([-0.08, -0.053, -0.07, 0.105, -0.065, 0.1, 0.074])
    ctx = fixed_context(c, x, qd, np.zeros(7), np.zeros(7), np.full(7, 0.15))
    u = c.GetOutputPort("u_c").Eval(ctx)
    assert np.all(np.isfinite(u))
    H0, c0 = ReducedDynamics(*NOMINAL)(x)
    want = hand_ftsmc(x, qd, np.zeros(7), np.zeros(7), H0, c0, form=form)
    assert_allclose(c.GetOutputPort("u2").Eval(ctx), want["u2"], rtol=1e-12, atol=1e-12)
    if form == "abs_2ma":
        assert_allclose(c.GetOutputPort("u2").Eval(ctx), 0.0)
    else:
        assert np.all(np.abs(want["acc2"]) > 1.0)  # the limit is large (π/(2τ) = 157), not 0


@pytest.mark.parametrize(
    "e1", [None, [0.9, -0.6, 0.3, 0.2, -0.5, 0.1, 0.4], [5e-4, -2e-4, 0.0, 1e-2, -1e-5, 3e-3, -9e-4]]
)
def test_anftsmc_against_hand(rng, e1):
    c = ANFTSMCController(nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng, e1=e1)
    chat = np.array([0.2, 0.05, 0.01])
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1), xc=chat)
    H0, c0 = ReducedDynamics(*NOMINAL)(x)
    want = hand_anftsmc(x, qd, dqd, ddqd, H0, c0, chat)
    for name in ("s", "u1", "u2", "u3", "u_c"):
        assert_allclose(c.GetOutputPort(name).Eval(ctx), want[name], rtol=1e-10, atol=1e-10)
    assert_allclose(c.EvalTimeDerivatives(ctx).CopyToVector(), want["dchat"], rtol=1e-12)
    assert_allclose(c.GetOutputPort("c_hat").Eval(ctx), chat)


def test_common_interface_and_no_feedthrough_from_delta_c():
    for cls in (FTSMCController, ANFTSMCController):
        c = cls(nominal=NOMINAL)
        names = [c.get_input_port(i).get_name() for i in range(c.num_input_ports())]
        assert names == ["x", "q_d", "qdot_d", "qddot_d", "rho", "delta_c"]
        assert c.GetOutputPort("u_c").size() == 7 and c.GetOutputPort("s").size() == 7
        dc = c.GetInputPort("delta_c").get_index()
        assert not any(c.HasDirectFeedthrough(dc, j) for j in range(c.num_output_ports()))


@pytest.mark.parametrize(
    "cls,params,field",
    [
        (FTSMCController, FTSMCParams(q1=15), "controller.ftsmc.q1"),
        (FTSMCController, FTSMCParams(m1=7, n1=5), "controller.ftsmc.m1"),
        (FTSMCController, FTSMCParams(alpha1=[1.0] * 6), "controller.ftsmc.alpha1"),
        (FTSMCController, FTSMCParams(tau=0.0), "controller.ftsmc.tau"),
        (FTSMCController, FTSMCParams(boundary_layer=-1.0), "controller.ftsmc.boundary_layer"),
        (FTSMCController, FTSMCParams(u2_form="sig_2ma"), "controller.ftsmc.u2_form"),
        (ANFTSMCController, ANFTSMCParams(p2=13), "controller.anftsmc.p2"),
        (ANFTSMCController, ANFTSMCParams(eta1=[1.0, 1.0]), "controller.anftsmc.eta1"),
        (ANFTSMCController, ANFTSMCParams(epsilon=0.0), "controller.anftsmc.epsilon"),
    ],
)
def test_invalid(cls, params, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        cls(params, nominal=NOMINAL)
