"""FTSMC reading choices of eqs. (56)-(57): u2_form, tau, boundary_layer, and the closed-loop
reaching law that u2 is designed to produce.

Expected values are scalar Python math (``hand_ftsmc`` of test_baselines, written joint by
joint), independent of the controller's vectorised code.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from test_baselines import hand_ftsmc
from test_ppc_controller import NOMINAL, fixed_context

from ffsm.diagrams import load_scenario, simulate
from ffsm.models import ReducedDynamics, initial_state
from ffsm.systems.baselines import FTSMCController, FTSMCParams
from ffsm.systems.params import ParameterError

A = 9 / 7  # q1/p1
GAMMA = 9 / 5 - 7 / 9  # m1/n1 − p1/q1
ALPHA1 = [0.5, 0.6, 0.5, 0.6, 1.2, 0.8, 0.8]
BETA1 = [0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2]

# A hand-chosen state. e2 covers: outside the sine branch (joints 1, 2, 7), e2 = 0 exactly
# (joint 3), inside the branch |e2|^(a−1) ≤ τ = 0.01, i.e. |e2| ≤ 1e-7, where sin is far
# from linear (joint 4: g/τ = 0.82; joint 5: 0.63) and where it is not (joint 6: e2 = 1e-300,
# |σe2|^(1−a) = 1e86 times μ = 1e-84). Every e1 ≠ 0, so s ≠ 0 and every u2 entry counts.
E1 = np.array([0.05, -0.3, 0.2, 0.12, -0.02, 0.4, -0.07])
E2 = np.array([0.3, -0.8, 0.0, 5e-8, -2e-8, 1e-300, -0.05])
V = np.array([0.1, -0.2, 0.05, 0.0, 0.3, -0.1, 0.2])


def the_state(e1=E1, e2=E2):
    x = initial_state()
    x[20:27] = V
    qd, dqd = x[7:14] - e1, V - e2
    return x, qd, dqd, np.array([0.3, -0.1, 0.2, 0.0, 0.1, -0.2, 0.05])


def evaluate(params, e1=E1, e2=E2):
    c = FTSMCController(params, nominal=NOMINAL)
    x, qd, dqd, ddqd = the_state(e1, e2)
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.5))
    with np.errstate(divide="raise", invalid="raise", over="raise"):  # no 0·∞, 1/0 or inf
        out = {n: c.GetOutputPort(n).Eval(ctx) for n in ("s", "u1", "u2", "u3", "u_c")}
    H0, c0 = ReducedDynamics(*NOMINAL)(x)
    want = hand_ftsmc(x, qd, dqd, ddqd, H0, c0, form=params.u2_form, tau=params.tau, width=params.boundary_layer)
    return out, want, H0


def test_state_covers_the_branches():
    g = np.abs(E2) ** (A - 1)
    assert list(g <= 0.01) == [False, False, True, True, True, True, False]
    assert g[3] / 0.01 == pytest.approx(0.8203, abs=1e-4) and g[4] / 0.01 == pytest.approx(0.6314, abs=1e-4)


@pytest.mark.parametrize("form", ["fixed_time", "abs_2ma"])
def test_u2_at_hand_state(form):
    out, want, H0 = evaluate(FTSMCParams(u2_form=form, tau=0.01))
    assert_allclose(out["u2"], want["u2"], rtol=1e-11, atol=1e-12)
    for name in ("s", "u1", "u3", "u_c"):
        assert_allclose(out[name], want[name], rtol=1e-11, atol=1e-12)
    acc2 = -np.linalg.solve(H0, out["u2"])  # the per-joint acceleration (7/9) w μ R/σ
    sigma3 = 1 / (ALPHA1[2] * 0.2**GAMMA + BETA1[2])
    reach3 = 2 * 0.2 ** (5 / 3) + 2 * 0.2 ** (5 / 9)  # s3 = e13 = 0.2 at e23 = 0
    if form == "fixed_time":  # e2 = 0: the limit (π/(2τ)) σ^(1−a), 157 σ^(−2/7)
        assert acc2[2] == pytest.approx(7 / 9 * sigma3 ** (1 - A) * math.pi / 0.02 / sigma3 * reach3, rel=1e-9)
        # e2 = 1e-300 is the limit to rounding (sinc(1e-84) = 1), not 0·∞ = NaN
        s6 = E1[5]
        sigma6 = 1 / (ALPHA1[5] * s6**GAMMA + BETA1[5])
        reach6 = 2 * s6 ** (5 / 3) + 2 * s6 ** (5 / 9)
        assert acc2[5] == pytest.approx(7 / 9 * sigma6 ** (1 - A) * math.pi / 0.02 / sigma6 * reach6, rel=1e-9)
    else:  # |σe2|^(2−a) = 0 at e2 = 0, and 1e-300^(5/7) = 1e-214 ≈ 0
        assert abs(acc2[2]) < 1e-12 and abs(acc2[5]) < 1e-12


def test_forms_differ_where_they_should():
    ft, _, H0 = evaluate(FTSMCParams(u2_form="fixed_time", tau=0.01))
    ab, _, _ = evaluate(FTSMCParams(u2_form="abs_2ma", tau=0.01))
    a_ft, a_ab = np.linalg.solve(H0, ft["u2"]), np.linalg.solve(H0, ab["u2"])
    # outside the branch they differ by the factor |σe2| (joint 1: σ = 1.2145, e2 = 0.3: ratio 0.3643)
    sigma1 = 1 / (ALPHA1[0] * 0.05**GAMMA + BETA1[0])
    assert a_ab[0] / a_ft[0] == pytest.approx(sigma1 * 0.3, rel=1e-9)
    assert_allclose(ft["u1"], ab["u1"]) and assert_allclose(ft["u3"], ab["u3"])


def test_fixed_time_u2_continuous_at_zero():
    """|σe2|^(1−a) μ_τ → (π/(2τ)) σ^(1−a): e2 = ±1e-300, 1e-100 give u2 at e2 = 0 to rounding
    (sin(x)/x = 1 − x²/6 with x < 1e-26), 1e-9 (g/τ = 0.27, sin(x)/x = 0.97) visibly less."""
    p = FTSMCParams(u2_form="fixed_time", tau=0.01)
    at0 = evaluate(p, e2=np.zeros(7))[0]["u2"]
    assert np.all(np.isfinite(at0)) and np.abs(at0).max() > 1.0
    for tiny in (1e-300, -1e-300, 1e-100):
        assert_allclose(evaluate(p, e2=np.full(7, tiny))[0]["u2"], at0, rtol=1e-9)
    near, want, _ = evaluate(p, e2=np.full(7, 1e-9))
    assert_allclose(near["u2"], want["u2"], rtol=1e-11)
    assert not np.allclose(near["u2"], at0, rtol=1e-2)


@pytest.mark.parametrize("form", ["fixed_time", "abs_2ma"])
def test_tau_one_moves_e2_into_the_branch(form):
    """τ = 1: the branch is |e2| ≤ 1, so joint 1 (e2 = 0.3, g = 0.709) gets μ = sin(0.354π)
    = 0.897 instead of 1, and the e2 = 0 limit is (π/2) σ^(1−a) instead of 157 σ^(1−a)."""
    out, want, H0 = evaluate(FTSMCParams(u2_form=form, tau=1.0))
    assert_allclose(out["u2"], want["u2"], rtol=1e-11, atol=1e-12)
    base = evaluate(FTSMCParams(u2_form=form, tau=0.01))[0]
    ratio = np.linalg.solve(H0, out["u2"])[0] / np.linalg.solve(H0, base["u2"])[0]
    assert ratio == pytest.approx(math.sin(math.pi / 2 * 0.3 ** (A - 1)), rel=1e-9)  # 0.897
    if form == "fixed_time":
        a3 = np.linalg.solve(H0, out["u2"])[2] / np.linalg.solve(H0, base["u2"])[2]
        assert a3 == pytest.approx(0.01, rel=1e-9)  # (π/2)/(π/0.02)


def test_boundary_layer_zero_is_the_printed_unit_vector():
    e1 = np.array([1e-4, -2e-4, 5e-5, 1.5e-4, -1e-4, 2e-5, -3e-5])  # ‖s‖ = 3.1e-4 < 1e-3
    x, *_ = the_state(e1, np.zeros(7))
    gain = 0.2 + 0.1 * math.sqrt(sum(v * v for v in x[7:14])) + 0.1 * sum(v * v for v in V)
    ns = math.sqrt(sum(v * v for v in e1))
    out, want, H0 = evaluate(FTSMCParams(boundary_layer=0.0, tau=0.01), e1=e1, e2=np.zeros(7))
    assert_allclose(out["u3"], want["u3"], rtol=1e-12, atol=1e-15)
    assert_allclose(np.linalg.solve(H0, out["u3"]), -gain * e1 / ns, rtol=1e-9)  # s = e1 at e2 = 0
    default = evaluate(FTSMCParams(tau=0.01), e1=e1, e2=np.zeros(7))[0]
    assert_allclose(np.linalg.solve(H0, default["u3"]), -gain * e1 / 1e-3, rtol=1e-9)
    # s = 0 exactly: u3 = 0, the whole law finite
    zero, _, _ = evaluate(FTSMCParams(boundary_layer=0.0, tau=0.01), e1=np.zeros(7), e2=np.zeros(7))
    assert np.all(zero["u3"] == 0.0) and np.all(np.isfinite(zero["u_c"]))


def test_boundary_layer_half():
    """w = 0.5: ‖s‖ = 0.30 < w gives s/0.5, ‖s‖ = 0.62 > w gives s/‖s‖."""
    e1 = np.array([0.1, -0.2, 0.05, 0.15, -0.1, 0.02, -0.03])
    x, *_ = the_state(e1, np.zeros(7))
    gain = 0.2 + 0.1 * math.sqrt(sum(v * v for v in x[7:14])) + 0.1 * sum(v * v for v in V)
    out, want, H0 = evaluate(FTSMCParams(boundary_layer=0.5, tau=0.01), e1=e1, e2=np.zeros(7))
    assert math.sqrt(sum(v * v for v in e1)) < 0.5
    assert_allclose(out["u3"], want["u3"], rtol=1e-12)
    assert_allclose(np.linalg.solve(H0, out["u3"]), -gain * e1 / 0.5, rtol=1e-9)
    big = 2 * e1
    nb = math.sqrt(sum(v * v for v in big))
    out, _, _ = evaluate(FTSMCParams(boundary_layer=0.5, tau=0.01), e1=big, e2=np.zeros(7))
    assert nb > 0.5
    assert_allclose(np.linalg.solve(H0, out["u3"]), -gain * big / nb, rtol=1e-9)


def test_u2_form_validated():
    with pytest.raises(ParameterError, match=r"controller\.ftsmc\.u2_form: must be one of fixed_time, abs_2ma"):
        FTSMCParams(u2_form="sig_2ma").validate()
    with pytest.raises(ParameterError, match=r"controller\.ftsmc\.u2_form"):
        load_scenario("saturated-ftsmc", {"controller.ftsmc.u2_form": "abs"})
    assert load_scenario("saturated-ftsmc").controller.ftsmc.u2_form == "fixed_time"
    assert (
        load_scenario("saturated-ftsmc", {"controller.ftsmc.u2_form": "abs_2ma"}).controller.ftsmc.u2_form == "abs_2ma"
    )


def sig(v, p):
    return np.abs(v) ** p * np.sign(v)


@pytest.mark.parametrize("form", ["fixed_time", "abs_2ma"])
def test_closed_loop_reaching_law(form):
    """With H0 = H (nominal_mass_scale 1), no saturation and no disturbance, the plant's
    reduced equation H q̈ + c = u is exact (the base is eliminated exactly, models/dynamics),
    so q̈ = H0⁻¹(u1 + u2 + u3 − c0) = q̈_d − Φe2/σ − (p1/q1) σ⁻² sig^(2−a)(y) + A2 + A3 with
    y = σe2, A2 = H0⁻¹u2, A3 = H0⁻¹u3 = −g s/max(‖s‖, w), g = c1 + c2‖q‖ + c3‖q̇‖². From
    s = e1 + sig^a(y): ṡ = e2 + a|y|^(a−1) ẏ, ẏ = Φe2 + σė2 = −(1/a) σ⁻¹ sig^(2−a)(y) + σ(A2 + A3),
    and a|y|^(a−1)·(1/a) σ⁻¹ sig^(2−a)(y) = e2 cancels the leading e2:

        ṡ = a|y|^(a−1) σ (A2 + A3)
          = −μ_τ R(s)            (fixed_time: A2 = −(1/a) σ⁻¹ |y|^(1−a) μ_τ R)
            −|y| μ_τ R(s)        (abs_2ma:    A2 = −(1/a) σ⁻¹ |y|^(2−a) μ_τ R)
            − a |y|^(a−1) σ g s/max(‖s‖, w)     (u3's contribution, both forms)

    with R = α2 sig^(5/3)(s) + β2 sig^(5/9)(s). Checked at the 1 ms log samples against the
    central difference (s[k+1] − s[k−1])/2h, whose truncation error is (h²/6)|s‴|; that is
    estimated from the log's third differences and must be small (< 1e-5), and the
    residual must stay below twice it plus 1e-6 (the integrator's error at accuracy 1e-5, as
    seen through the 2 ms difference). That is < 5e-5 of max|ṡ| under fixed_time. Samples
    before 20 ms are left out: e2(0) = 0, so |y|^(a−1) ~ t^(2/7) and s‴ ~ t^(−12/7) there.
    Both wrong predictions (the other form; u3 left out) miss by > 1000× the tolerance."""
    overrides = {
        "actuators.u_max": None,
        "disturbance.enabled": False,
        "model.nominal_mass_scale": 1.0,
        "controller.ftsmc.u2_form": form,
        "controller.ftsmc.tau": 0.01,
        "horizon": 0.1,
    }
    r = simulate(load_scenario("saturated-ftsmc", overrides), None, plots=False, handle_sigint=False)
    assert r.ok, r.failure
    L = r.logs
    t, s, x = L["t"], L["s"], L["x"]
    h = 1e-3
    assert len(t) == 101 and np.allclose(np.diff(t), h)
    q, v = x[:, 7:14], x[:, 20:27]
    e1, e2 = L["e1"], v - L["dqd"]
    sigma = 1 / (np.array(ALPHA1) * np.abs(e1) ** GAMMA + np.array(BETA1))
    y = sigma * e2
    g_mu = np.abs(e2) ** (A - 1)
    mu = np.where(g_mu <= 0.01, np.sin(np.pi / 2 * g_mu / 0.01), 1.0)
    R = 2 * sig(s, 5 / 3) + 2 * sig(s, 5 / 9)
    gain = 0.2 + 0.1 * np.linalg.norm(q, axis=1) + 0.1 * np.sum(v * v, axis=1)
    width = np.maximum(np.linalg.norm(s, axis=1), 1e-3)
    from_u3 = -A * np.abs(y) ** (A - 1) * sigma * (gain / width)[:, None] * s
    reach = {"fixed_time": -mu * R, "abs_2ma": -np.abs(y) * mu * R}
    sdot = reach[form] + from_u3

    k = np.arange(20, len(t) - 2)  # interior samples, t = 20 ... 98 ms
    fd = (s[k + 1] - s[k - 1]) / (2 * h)
    third = (s[k + 2] - 3 * s[k + 1] + 3 * s[k] - s[k - 1]) / h**3
    trunc = h**2 / 6 * np.abs(third).max()
    assert trunc < 1e-5
    tol = 2 * trunc + 1e-6
    resid = np.abs(fd - sdot[k]).max()
    assert resid <= tol, (resid, tol)
    if form == "fixed_time":
        assert resid / np.abs(sdot[k]).max() < 5e-5
    other = "abs_2ma" if form == "fixed_time" else "fixed_time"
    assert np.abs(fd - (reach[other][k] + from_u3[k])).max() > 1000 * tol
    assert np.abs(fd - reach[form][k]).max() > 1000 * tol
