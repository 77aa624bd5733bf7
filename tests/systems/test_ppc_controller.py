"""The adaptive fixed-time PPC controller (eqs. 13-32) against hand computations."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from test_sliding_surface import hand_surface  # the scalar transcription of eqs. (13)-(15)

from ffsm.models import ReducedDynamics, initial_state, make_nominal_plant
from ffsm.systems.params import PPCParams
from ffsm.systems.ppc_controller import FixedTimePPCController

GAMMA4 = [1.2, 2.5, 3.0, 2.2, 2.0, 1.8, 2.2]


def hand_law(x, qd, dqd, ddqd, rho, chat, Omega, *, ppc=True, comp=True, with_N=True, H0=None, c0=None):
    """Eqs. (26)-(30) with Table 2, written out joint by joint. ``with_N=False``: u_eq as
    eq. (27) is printed, without the factor N(e1) of eq. (24) on the K-terms."""
    q, v = x[7:14], x[20:27]
    e1, e2 = list(q - qd), list(v - dqd)
    S = hand_surface(e1, e2)
    s, N, Nd, s1 = S["s"], S["N"], S["Ndot"], S["sigma1"]
    K1 = [1.5, 1.8, 1.5, 1.6, 1.8, 1.8, 1.2]
    K2 = [0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2]
    ns = math.sqrt(sum(si * si for si in s))
    sigma2 = 9 / 7 / 2 * (1 + (1 if ns > 1 else -1 if ns < 1 else 0))
    G = 1 + 0.3 - 0.3 * math.exp(-5 * ns**3)
    Theta = [1.0, sum(a * a for a in q), sum(a * a for a in v) ** 2]
    adapt = sum(c * t for c, t in zip(chat, Theta)) / (2 * 0.4**2)
    acc_eq, acc_r, acc_s = [], [], []
    for i in range(7):
        sg = math.copysign(1, e1[i]) if e1[i] else 0
        W = K1[i] * abs(e1[i]) ** (1 + s1) * sg + K2[i] * S["s_rho"][i]
        A = (1 + s1) * K1[i] * abs(e1[i]) ** s1 * e2[i] + K2[i] * S["s_rho_dot"][i]
        acc_eq.append(ddqd[i] - (N if with_N else 1.0) * A - Nd * W)
        ss = math.copysign(1, s[i]) if s[i] else 0
        r = G * (0.8 * abs(s[i]) ** (1 + sigma2) * ss + 0.5 * abs(s[i]) ** (9 / 13) * ss + 0.5 * s[i])
        z = e1[i] / rho[i]
        if ppc:
            r += GAMMA4[i] * z * math.tan(math.pi * z / 2) * s[i]
        acc_r.append(r + adapt * s[i])
        acc_s.append(0.1 * Omega[i] + 0.5 * s[i] if comp else 0.0)
    u_eq = c0 + H0 @ np.array(acc_eq)
    u_r = -H0 @ np.array(acc_r)
    u_s = -H0 @ np.array(acc_s)
    return dict(
        u_eq=u_eq, u_r=u_r, u_s=u_s, u_c=u_eq + u_r + u_s, s=np.array(s), sigma2=sigma2, Theta=np.array(Theta), ns=ns
    )


def fixed_context(ctrl, x, qd, dqd, ddqd, rho, delta_c=np.zeros(7), xc=None):
    ctx = ctrl.CreateDefaultContext()
    for name, val in zip(("x", "q_d", "qdot_d", "qddot_d", "rho", "delta_c"), (x, qd, dqd, ddqd, rho, delta_c)):
        ctrl.GetInputPort(name).FixValue(ctx, val)
    if xc is not None:
        ctx.SetContinuousState(xc)
    return ctx


def a_point(rng, scale_e=0.05, scale_v=0.3, e1=None):
    x = initial_state()
    x[7:14] += rng.normal(scale=0.2, size=7)
    x[14:17] = rng.normal(scale=0.05, size=3)
    x[17:20] = rng.normal(scale=0.05, size=3)
    x[20:27] = rng.normal(scale=scale_v, size=7)
    e1 = rng.uniform(-scale_e, scale_e, 7) if e1 is None else np.asarray(e1)
    qd = x[7:14] - e1
    return x, qd, rng.normal(scale=0.1, size=7), rng.normal(scale=0.2, size=7)


NOMINAL = make_nominal_plant(0.9)


def test_ports_and_feedthrough():
    c = FixedTimePPCController(nominal=NOMINAL)
    names = [c.get_input_port(i).get_name() for i in range(c.num_input_ports())]
    assert names == ["x", "q_d", "qdot_d", "qddot_d", "rho", "delta_c"]
    assert [c.get_input_port(i).size() for i in range(6)] == [27, 7, 7, 7, 7, 7]
    outs = {c.get_output_port(i).get_name(): c.get_output_port(i).size() for i in range(c.num_output_ports())}
    assert outs == {
        "u_c": 7,
        "s": 7,
        "e1": 7,
        "z": 7,
        "u_eq": 7,
        "u_r": 7,
        "u_s": 7,
        "chat": 3,
        "Omega": 7,
        "bound_crossed": 1,
        "log": 59,
    }
    dc = c.GetInputPort("delta_c").get_index()
    for j in range(c.num_output_ports()):
        assert not c.HasDirectFeedthrough(dc, j)  # no algebraic loop through saturation
    assert c.HasDirectFeedthrough(c.GetInputPort("x").get_index(), c.GetOutputPort("u_c").get_index())
    assert c.num_continuous_states() == 10


@pytest.mark.parametrize(
    "kind", ["small errors", "sigma1 and sigma2 branches", "AFSMTC", "no compensator", "u_eq without N"]
)
def test_law_against_hand(rng, kind):
    opts = dict(ppc=kind != "AFSMTC", comp=kind != "no compensator", with_N=kind != "u_eq without N")
    params = PPCParams(ppc_term=opts["ppc"], compensator=opts["comp"], ueq_with_N=opts["with_N"])
    c = FixedTimePPCController(params, nominal=NOMINAL)
    rd = ReducedDynamics(*NOMINAL)
    if kind in ("sigma1 and sigma2 branches", "u_eq without N"):  # ‖e1‖ > 1: N(e1) ≈ 5.3, far from 1
        x, qd, dqd, ddqd = a_point(rng, scale_v=1.5, e1=[0.9, -0.6, 0.3, 0.2, -0.5, 0.1, 0.4])
        rho = np.full(7, 2.0)
    else:
        x, qd, dqd, ddqd = a_point(rng)
        rho = np.full(7, 0.09)
    xc = np.r_[0.3, 0.02, 0.01, rng.normal(scale=0.1, size=7)]
    ctx = fixed_context(c, x, qd, dqd, ddqd, rho, xc=xc)
    H0, c0 = rd(x)
    want = hand_law(x, qd, dqd, ddqd, rho, xc[:3], xc[3:], H0=H0, c0=c0, **opts)
    if kind == "sigma1 and sigma2 branches":
        assert np.linalg.norm(x[7:14] - qd) > 1 and want["ns"] > 1 and want["sigma2"] == pytest.approx(9 / 7)
    if kind == "u_eq without N":  # the option really changes u_eq here: the two readings differ
        with_N = hand_law(x, qd, dqd, ddqd, rho, xc[:3], xc[3:], H0=H0, c0=c0)["u_eq"]
        assert np.abs(with_N - want["u_eq"]).max() > 0.1 * np.abs(want["u_eq"]).max()
    for name in ("u_eq", "u_r", "u_s", "u_c", "s"):
        assert_allclose(c.GetOutputPort(name).Eval(ctx), want[name], rtol=1e-10, atol=1e-10)
    assert_allclose(c.GetOutputPort("z").Eval(ctx), (x[7:14] - qd) / rho)
    assert_allclose(c.GetOutputPort("e1").Eval(ctx), x[7:14] - qd)


def test_law_computed_once_per_context(rng):
    c = FixedTimePPCController(nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng)
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1))
    n0 = c.evaluations
    for i in range(c.num_output_ports()):
        c.get_output_port(i).Eval(ctx)
    c.EvalTimeDerivatives(ctx)
    assert c.evaluations - n0 == 1


def test_law_reused_for_identical_inputs_and_state_only(rng):
    """An integrator rewrites a step's initial state (Drake's cache is invalidated): the
    law is then reused, not recomputed; any changed bit recomputes it."""
    c = FixedTimePPCController(nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng)
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1))
    u = c.GetOutputPort("u_c").Eval(ctx).copy()
    n0, r0 = c.evaluations, c.reused
    ctx.SetContinuousState(ctx.get_continuous_state_vector().CopyToVector())  # same values, cache invalid
    assert_allclose(c.GetOutputPort("u_c").Eval(ctx), u, rtol=0, atol=0)
    assert (c.evaluations - n0, c.reused - r0) == (0, 1)
    other = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1))  # another context, same values
    c.GetOutputPort("u_c").Eval(other)
    assert (c.evaluations - n0, c.reused - r0) == (0, 2)
    for changed in (np.r_[0.3, np.zeros(9)], None):
        ctx2 = fixed_context(
            c, x, qd, dqd, ddqd, np.full(7, 0.1) if changed is not None else np.full(7, 0.1 * (1 + 1e-12)), xc=changed
        )
        assert not np.array_equal(c.GetOutputPort("u_c").Eval(ctx2), u)
    assert (c.evaluations - n0, c.reused - r0) == (2, 2)


def test_step_start_law_kept_across_a_rejected_attempt(rng):
    """The law at a step's initial state (reused once: the anchor) stays kept while the
    attempt's stages are computed, so that the retry after a rejection starts from it."""
    c = FixedTimePPCController(nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng)
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1))
    x0 = ctx.get_continuous_state_vector().CopyToVector()
    u0 = c.GetOutputPort("u_c").Eval(ctx).copy()  # the monitor at the step's start
    ctx.SetContinuousState(x0)
    c.GetOutputPort("u_c").Eval(ctx)  # stage 1: reused, the anchor
    n0, r0 = c.evaluations, c.reused
    for k in (1, 2):  # stages 2 and 3: other states
        ctx.SetContinuousState(x0 + 1e-3 * k)
        c.GetOutputPort("u_c").Eval(ctx)
    assert (c.evaluations - n0, c.reused - r0) == (2, 0)
    ctx.SetContinuousState(x0)  # rejected: the retry's stage 1
    assert_allclose(c.GetOutputPort("u_c").Eval(ctx), u0, rtol=0, atol=0)
    assert (c.evaluations - n0, c.reused - r0) == (2, 1)


def test_a_kind_that_refills_one_law_object_keeps_no_stale_law():
    """A kind that returns the same object (or arrays) at every call overwrites what was kept:
    the step's initial law is then dropped, and the retry recomputes it instead of reading
    the later stage's values."""
    from types import SimpleNamespace

    from ffsm.systems.controller_base import JointSpaceController

    class Refill(JointSpaceController):
        Params = PPCParams  # unused
        OUTPUTS = {"u_c": 7}

        def __init__(self, params=None, **kw):
            self.law = SimpleNamespace(u_c=np.zeros(7))
            super().__init__(**kw)

        def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
            self.law.u_c[:] = x[7]  # refilled in place
            return self.law

    c = Refill(nominal=NOMINAL)
    rng = np.random.default_rng(3)
    x, qd, dqd, ddqd = a_point(rng)
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1))
    u = c.GetInputPort("x")
    assert c.GetOutputPort("u_c").Eval(ctx)[0] == x[7]
    u.FixValue(ctx, x)  # same inputs again: reused, the anchor
    c.GetOutputPort("u_c").Eval(ctx)
    x2 = x.copy()
    x2[7] += 1.0
    u.FixValue(ctx, x2)
    assert c.GetOutputPort("u_c").Eval(ctx)[0] == x2[7]
    n0 = c.evaluations
    u.FixValue(ctx, x)  # back to the first state
    assert c.GetOutputPort("u_c").Eval(ctx)[0] == x[7] and c.evaluations == n0 + 1


def test_law_reuse_changes_no_result(monkeypatch):
    """A short closed loop with rejected steps: one law per stage but the first of each
    attempt (3 per step + 2 per rejection + 1 at initialization), and a log identical bit
    for bit to the same run with the reuse turned off."""
    from ffsm.diagrams import load_scenario, simulate
    from ffsm.systems.controller_base import JointSpaceController

    def scenario():
        return load_scenario("halfpeak-proposed", {"horizon": "0.3"})

    r = simulate(scenario(), None, plots=False)
    sim = r.metrics["simulator"]
    assert sim["step_shrinkages"] > 50
    assert sim["law_evaluations"] == 3 * sim["steps"] + 2 * sim["step_shrinkages"] + 1
    assert sim["law_reused"] == sim["steps"] + sim["step_shrinkages"]

    def always(self, context, value):  # the law recomputed at every fill
        xc = context.get_continuous_state_vector().CopyToVector()
        inputs = tuple(p.Eval(context) for p in (self._x, self._q_d, self._qdot_d, self._qddot_d, self._rho)) + (xc,)
        self.evaluations += 1
        value.set_value(self._finish(self.compute(*inputs), inputs))

    monkeypatch.setattr(JointSpaceController, "_calc_law", always)
    plain = simulate(scenario(), None, plots=False)
    assert plain.metrics["simulator"]["law_reused"] == 0
    assert plain.metrics["simulator"]["law_evaluations"] == sim["derivative_evaluations"] + sim["steps"] + 1
    for key, val in r.logs.items():
        assert np.array_equal(val, plain.logs[key]), key


def test_adaptive_law_eq31_and_nonnegativity(rng):
    c = FixedTimePPCController(nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng)
    chat = np.array([0.0, 0.5, 2.0])
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1), xc=np.r_[chat, np.zeros(7)])
    s = c.GetOutputPort("s").Eval(ctx)
    q, v = x[7:14], x[20:27]
    Theta = np.array([1, q @ q, (v @ v) ** 2])
    want = np.array([0.8, 0.8, 2.0]) * (Theta * (s @ s) / (2 * 0.16) - 0.01 * chat)
    deriv = c.EvalTimeDerivatives(ctx).CopyToVector()
    assert_allclose(deriv[:3], want, rtol=1e-12)
    assert deriv[0] >= 0  # at ĉm,1 = 0 the estimate cannot go negative
    assert_allclose(deriv[3:], 0.0)  # Ω(0) = 0: frozen in the dead zone


def omega_dot_by_hand(Omega, s, H0, dc, sigma2):
    nO = math.sqrt(sum(o * o for o in Omega))
    Bdc = np.linalg.solve(H0, dc)
    l1 = abs(sum(a * b for a, b in zip(s, Bdc)))
    gain = (l1 + 0.5 * 0.15 * sum(d * d for d in dc)) / nO**2
    out = []
    for o, d in zip(Omega, dc):
        sg = math.copysign(1, o) if o else 0
        out.append(-1.0 * abs(o) ** (1 + sigma2) * sg - 0.5 * abs(o) ** (9 / 13) * sg - 2.2 * o - gain * o + 0.15 * d)
    return np.array(out)


def test_omega_eq32_outside_and_inside_dead_zone(rng):
    c = FixedTimePPCController(nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng)
    dc = np.array([-10.0, 0, 0, 5.0, 0, 0, 2.0])
    Omega = np.array([0.3, -0.2, 0.1, 0.0, 0.05, -0.4, 0.2])
    ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1), delta_c=dc, xc=np.r_[0, 0, 0, Omega])
    s = c.GetOutputPort("s").Eval(ctx)
    H0, _ = ReducedDynamics(*NOMINAL)(x)
    sigma2 = 9 / 7 if np.linalg.norm(s) > 1 else 0.0
    assert_allclose(
        c.EvalTimeDerivatives(ctx).CopyToVector()[3:], omega_dot_by_hand(Omega, s, H0, dc, sigma2), rtol=1e-11
    )
    # the output u_s sees Ω (eq. 29) but not δc
    assert_allclose(c.GetOutputPort("u_s").Eval(ctx), -H0 @ (0.1 * Omega + 0.5 * s), rtol=1e-12)
    inside = Omega / np.linalg.norm(Omega) * 0.9e-4  # ‖Ω‖ < Ω0 = 1e-4
    ctx2 = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1), delta_c=dc, xc=np.r_[0, 0, 0, inside])
    assert_allclose(c.EvalTimeDerivatives(ctx2).CopyToVector()[3:], 0.0)
    off = FixedTimePPCController(PPCParams(compensator=False, Omega_init=list(Omega)), nominal=NOMINAL)
    ctx3 = fixed_context(off, x, qd, dqd, ddqd, np.full(7, 0.1), delta_c=dc, xc=np.r_[0, 0, 0, Omega])
    assert_allclose(off.EvalTimeDerivatives(ctx3).CopyToVector()[3:], 0.0)
    assert_allclose(off.GetOutputPort("u_s").Eval(ctx3), 0.0)


@pytest.mark.parametrize("source", ["Omega", "s"])
def test_omega_sigma2_from_option(rng, source):
    """σ2 of eq. (32) from ‖Ω‖ (``omega_sigma2_from="Omega"``) or from ‖s‖ (default): two
    points where the two norms lie on opposite sides of 1, so the two readings give σ2 = 9/7
    and σ2 = 0 and Ω̇ differs; each option must match the hand value of its own reading."""
    c = FixedTimePPCController(PPCParams(omega_sigma2_from=source), nominal=NOMINAL)
    H0_of = ReducedDynamics(*NOMINAL)
    dc = np.array([-0.1, 0, 0, 0.05, 0, 0, 0.02])  # small: the δc gain would hide σ2's term
    direction = np.array([0.3, -0.2, 0.1, 0.0, 0.05, -0.4, 0.2])
    points = [
        (a_point(rng), np.full(7, 0.1), 1.5),  # ‖s‖ < 1, ‖Ω‖ = 1.5
        (a_point(rng, scale_v=1.5, e1=[0.9, -0.6, 0.3, 0.2, -0.5, 0.1, 0.4]), np.full(7, 2.0), 0.5),
    ]
    for (x, qd, dqd, ddqd), rho, norm_Omega in points:
        Omega = direction / np.linalg.norm(direction) * norm_Omega
        ctx = fixed_context(c, x, qd, dqd, ddqd, rho, delta_c=dc, xc=np.r_[0, 0, 0, Omega])
        s = c.GetOutputPort("s").Eval(ctx)
        H0, _ = H0_of(x)
        from_s = 9 / 7 if np.linalg.norm(s) > 1 else 0.0
        from_Omega = 9 / 7 if norm_Omega > 1 else 0.0
        assert from_s != from_Omega  # the point separates the two readings
        want = omega_dot_by_hand(Omega, s, H0, dc, from_Omega if source == "Omega" else from_s)
        other = omega_dot_by_hand(Omega, s, H0, dc, from_s if source == "Omega" else from_Omega)
        assert np.abs(want - other).max() > 1e-2 * np.abs(want).max()
        assert_allclose(c.EvalTimeDerivatives(ctx).CopyToVector()[3:], want, rtol=1e-11, atol=1e-12)


def test_omega_norm_decreases_outside_dead_zone(rng):
    """Notes point 4: with Table 2 (b4 < 2 b3) ‖Ω‖ only shrinks outside the dead zone."""
    c = FixedTimePPCController(nominal=NOMINAL)
    for _ in range(20):
        x, qd, dqd, ddqd = a_point(rng)
        Omega = rng.normal(scale=rng.uniform(1e-3, 3), size=7)
        dc = rng.normal(scale=rng.uniform(0.1, 50), size=7)
        ctx = fixed_context(c, x, qd, dqd, ddqd, np.full(7, 0.1), delta_c=dc, xc=np.r_[0, 0, 0, Omega])
        assert Omega @ c.EvalTimeDerivatives(ctx).CopyToVector()[3:] < 0


def test_barrier_clamped_past_the_bound(rng):
    params = PPCParams(barrier_margin=1e-6)
    c = FixedTimePPCController(params, nominal=NOMINAL)
    x, qd, dqd, ddqd = a_point(rng)
    e1 = x[7:14] - qd
    rho_in = np.abs(e1) / (1 - 1e-6)  # |z| = 1 − margin exactly
    rho_out = np.abs(e1) / 1.5  # |z| = 1.5: past the bound
    a = fixed_context(c, x, qd, dqd, ddqd, rho_in)
    b = fixed_context(c, x, qd, dqd, ddqd, rho_out)
    ur_in, ur_out = c.GetOutputPort("u_r").Eval(a), c.GetOutputPort("u_r").Eval(b)
    assert np.all(np.isfinite(ur_out))
    assert_allclose(ur_out, ur_in, rtol=1e-9)  # same (largest, inward) gain, no sign flip
    assert c.GetOutputPort("bound_crossed").Eval(b)[0] == 1.0
    assert c.GetOutputPort("bound_crossed").Eval(a)[0] == 0.0
    # the barrier term is z tan(πz/2) ≥ 0: it opposes s (Remark 6)
    z = 1 - 1e-6
    assert z * math.tan(math.pi * z / 2) == pytest.approx(2 / math.pi / 1e-6, rel=1e-5)


def test_closed_loop_obeys_eq33():
    """Nominal = true model, no disturbance, no saturation: along a simulation, ṡ (central
    differences of the 1 ms log) equals eq. (33) read with ĉm. Dropping N(e1) from u_eq,
    as eq. (27) is printed, breaks the identity."""
    from ffsm.diagrams.scenario import scenario_from_dict
    from ffsm.diagrams.simulate import simulate

    def run(with_N):
        s = scenario_from_dict(
            {
                "name": "eq33",
                "horizon": 0.05,
                "model": {"nominal_mass_scale": 1.0},
                "disturbance": {"enabled": False},
                "controller": {"proposed": {"ueq_with_N": with_N, "Omega_init": [0.01, -0.02, 0.03, 0, 0, 0.01, 0]}},
                "simulator_config": {"accuracy": 1e-8, "max_step_size": 1e-3},
            }
        )
        return simulate(s, handle_sigint=False).logs

    def residual(L):
        t, s, z = L["t"], L["s"], L["z"]
        q, v = L["x"][:, 7:14], L["x"][:, 20:27]
        sdot = (s[2:] - s[:-2]) / (t[2:] - t[:-2])[:, None]
        k = slice(1, -1)
        ns = np.linalg.norm(s[k], axis=1, keepdims=True)
        sig2 = np.where(ns > 1, 9 / 7, 0.0)
        G = 1.3 - 0.3 * np.exp(-5 * ns**3)
        Theta = np.stack([np.ones(len(ns)), np.sum(q[k] ** 2, 1), np.sum(v[k] ** 2, 1) ** 2], 1)
        adapt = np.sum(L["chat"][k] * Theta, 1, keepdims=True) / (2 * 0.16)
        sk = s[k]
        rhs = (
            -G * (0.8 * np.abs(sk) ** (1 + sig2) * np.sign(sk) + 0.5 * np.abs(sk) ** (9 / 13) * np.sign(sk) + 0.5 * sk)
            - np.array(GAMMA4) * z[k] * np.tan(np.pi * z[k] / 2) * sk
            - (adapt + 0.5) * sk
            - 0.1 * L["Omega"][k]
        )
        return np.max(np.abs(sdot - rhs)) / np.max(np.abs(rhs))

    # 0.05 s at accuracy 1e-8 is the shortest, cheapest run that separates the two readings
    # by > 100x (measured 2.5e-5, the differencing error, at 1e-8 and 1e-10 alike; 7.1e-3)
    assert residual(run(True)) < 2e-4
    assert residual(run(False)) > 2e-3


@pytest.mark.parametrize(
    "field,value",
    [
        ("p", 12),
        ("q", 14),
        ("m1", 5),
        ("n1", -7),
        ("eps0", 0.0),
        ("eps_N", -1.0),
        ("K1", [1.0] * 6),
        ("K2", [1.0, 1, 1, 1, 1, 1, 0]),
        ("gamma1", 0.0),
        ("alpha1", 1.0),
        ("beta1", 1.0),
        ("k", 0),
        ("Gamma4", [1.0] * 8),
        ("eta", [1.0, 1.0]),
        ("zeta", [0.01, 0.01, -0.01]),
        ("b4", 0.0),
        ("Omega0", 0.0),
        ("chat_init", [-1.0, 0, 0]),
        ("Omega_init", [0.0] * 3),
        ("gamma5", float("nan")),
        ("omega_sigma2_from", "x"),
        ("barrier_margin", 0.0),
    ],
)
def test_invalid_parameters_named(field, value):
    with pytest.raises(ValueError, match=rf"controller\.{field}"):
        FixedTimePPCController(PPCParams(**{field: value}), nominal=NOMINAL)


@pytest.mark.parametrize("margin", [1e-6, 1e-4])
def test_barrier_treatment_per_joint_inside_and_past_the_bound(rng, margin):
    """One joint past the bound (z = −1.3), one inside near it (z = 0.998), the rest inside:
    the barrier's per-joint term Γ4,i z_i tan(π z_i/2) s_i equals the paper's for every joint
    inside; the one outside gets Γ4,i (1−m) tan(π(1−m)/2) s_i: inward sign, the largest gain,
    whatever the margin. Barrier term = the difference of u_r with and without the PPC term."""
    x, qd, dqd, ddqd = a_point(rng)
    e1 = x[7:14] - qd
    z = np.array([0.2, -0.5, 0.998, 0.9, -1.3, 0.05, -0.7])
    rho = np.abs(e1) / np.abs(z)
    with_ppc = FixedTimePPCController(PPCParams(barrier_margin=margin), nominal=NOMINAL)
    without = FixedTimePPCController(PPCParams(barrier_margin=margin, ppc_term=False), nominal=NOMINAL)
    a, b = (fixed_context(c, x, qd, dqd, ddqd, rho) for c in (with_ppc, without))
    s = with_ppc.GetOutputPort("s").Eval(a)
    H0, _ = ReducedDynamics(*NOMINAL)(x)
    barrier = -np.linalg.solve(H0, with_ppc.GetOutputPort("u_r").Eval(a) - without.GetOutputPort("u_r").Eval(b))
    zs = np.sign(e1) * np.abs(z)
    expected = []
    for i in range(7):
        zi = zs[i] if abs(zs[i]) <= 1 - margin else math.copysign(1 - margin, zs[i])
        expected.append(GAMMA4[i] * zi * math.tan(math.pi * zi / 2) * s[i])
    assert_allclose(barrier, expected, rtol=1e-8, atol=1e-12)
    out = 4
    gain = GAMMA4[out] * (1 - margin) * math.tan(math.pi * (1 - margin) / 2)
    assert barrier[out] == pytest.approx(gain * s[out], rel=1e-8)  # same sign as s: pushes s (and e1) back
    assert gain == pytest.approx(GAMMA4[out] * 2 / (math.pi * margin), rel=2e-3)
    # the joints inside do not see the margin at all
    inside = [0, 1, 2, 3, 5, 6]
    other = FixedTimePPCController(PPCParams(barrier_margin=1e-3 if margin < 1e-3 else 1e-5), nominal=NOMINAL)
    c = fixed_context(other, x, qd, dqd, ddqd, rho)
    barrier2 = -np.linalg.solve(H0, other.GetOutputPort("u_r").Eval(c) - without.GetOutputPort("u_r").Eval(b))
    assert_allclose(barrier2[inside], np.array(expected)[inside], rtol=1e-8)
    assert abs(barrier2[out] - barrier[out]) > 0.1 * abs(barrier[out])


def test_treatment_is_a_no_op_inside_the_bound(rng):
    """Every |z_i| < 0.999: the command is the hand-computed law of eqs. (26)-(30) at two margins."""
    for margin in (1e-6, 1e-4):
        c = FixedTimePPCController(PPCParams(barrier_margin=margin), nominal=NOMINAL)
        x, qd, dqd, ddqd = a_point(rng)
        e1 = x[7:14] - qd
        rho = np.abs(e1) / rng.uniform(0.3, 0.998, 7)
        ctx = fixed_context(c, x, qd, dqd, ddqd, rho)
        H0, c0 = ReducedDynamics(*NOMINAL)(x)
        want = hand_law(x, qd, dqd, ddqd, rho, np.zeros(3), np.zeros(7), H0=H0, c0=c0)
        assert_allclose(c.GetOutputPort("u_c").Eval(ctx), want["u_c"], rtol=1e-9, atol=1e-9)


def test_omega_from_outside_the_dead_zone_shrinks_to_it_and_freezes():
    """Eq. (32), Table 2 (b4 < 2 b3): from ‖Ω(0)‖ > Ω0, ‖Ω‖ decreases monotonically to the
    dead-zone radius Ω0 = 1e-4 and then stays there (Ω̇ = 0 inside), whatever δc does: here
    the closed loop under the half-peak torque limits (saturated from the start; without the
    barrier term, which only makes the run slower), from ‖Ω(0)‖ = 1.6e-4, for 0.4 s."""
    from ffsm.diagrams import load_scenario, simulate

    sc = load_scenario(
        "halfpeak-proposed",
        {"horizon": 0.4, "controller.proposed.Omega_init": str([6e-5] * 7), "controller.proposed.ppc_term": "false"},
    )
    logs = simulate(sc, None, plots=False, handle_sigint=False).logs
    norms = np.linalg.norm(logs["Omega"], axis=1)
    assert norms[0] == pytest.approx(6e-5 * math.sqrt(7))
    assert np.all(np.diff(norms) <= 1e-15)  # never grows
    assert np.mean(logs["delta_c"] != 0) > 0.05  # δc acts: the limits bind
    frozen = norms[-100:]
    assert np.all(frozen == frozen[-1]) and 0.9e-4 <= frozen[-1] <= 1e-4  # frozen at the dead-zone radius
