"""The discrete digital controller (controller.adaptation, systems/sampled.py): one sample of
the adaptive laws by hand, the law once per sample and nothing of the controller between
samples, the delay's hold, the continuous adaptation's meaning, a user kind sampled."""

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.analysis import Simulator

from ffsm.diagrams import build_diagram, load_scenario, simulate
from ffsm.models import initial_state

DATA = Path(__file__).resolve().parents[1] / "data"  # the user kinds of tests/data


def _simulator(name, overrides):
    diagram, h = build_diagram(load_scenario(name, overrides))
    sim = Simulator(diagram)
    root = sim.get_mutable_context()
    h.plant.SetPositionsAndVelocities(h.plant.GetMyMutableContextFromRoot(root), initial_state())
    return sim, root, h


def _recording(c):
    """Wraps the controller's law computation: a list of (t, states, law), one per computation."""
    laws, compute_from = [], c._compute_from

    def record(context, xc):
        law = compute_from(context, xc)
        laws.append((context.get_time(), np.array(xc), law))
        return law

    c._compute_from = record
    return laws


def _sig(x, p):
    return np.abs(x) ** p * np.sign(x)


T = 1e-3
U_MAX = [3.0] * 7  # the first command saturates on most joints: δc ≠ 0


def test_one_sample_of_the_proposed_adaptive_laws_by_hand():
    """ĉm and Ω one sample on are forward Euler of eqs. (31) and (32) from the sample at t = 0:
    Θ = [1, ‖q‖², ‖q̇‖⁴] of the sampled state, σ2 from ‖s‖, B = H0⁻¹ of the nominal model,
    δc = sat(u_c) − u_c of the command held over [0, T); the law at T reads those states."""
    sim, root, h = _simulator(
        "saturated-proposed",
        {
            "controller.sample_period": T,
            "actuators.u_max": str(U_MAX),
            "controller.proposed.Omega_init": "[0.5, -0.2, 0.1, 0, 0.3, 0, 0]",
        },
    )
    c, p = h.controller, h.controller.params
    laws = _recording(c)
    sim.Initialize()
    sim.AdvanceTo(1.5 * T)
    t0, xc0, law0 = [r for r in laws if r[0] == 0.0][-1]
    x0 = initial_state()  # the sampled state at t = 0
    q, v = x0[7:14], x0[20:27]
    chat, Omega = xc0[:3], xc0[3:]
    s = law0.s
    ns = math.sqrt(s @ s)
    Theta = np.array([1.0, q @ q, (v @ v) ** 2])
    chat1 = chat + T * np.asarray(p.eta) * (Theta * ns**2 / (2 * p.eps_N**2) - np.asarray(p.zeta) * chat)
    u_c = law0.u_c
    delta = np.clip(u_c, -np.array(U_MAX), U_MAX) - u_c
    assert np.count_nonzero(delta) >= 4
    sigma2 = 0.5 * p.alpha1 * (1 + np.sign(ns - 1))
    H0 = c.nominal_dynamics(x0)[0]
    nO2 = Omega @ Omega
    gain = (abs(s @ np.linalg.solve(H0, delta)) + 0.5 * p.b4 * delta @ delta) / nO2
    Omega_dot = (
        -p.b1 * _sig(Omega, 1 + sigma2) - p.b2 * _sig(Omega, p.beta1) - p.b3 * Omega - gain * Omega + p.b4 * delta
    )
    hand = np.r_[chat1, Omega + T * Omega_dot]
    got = c.sampled.states(c.GetMyContextFromRoot(root))
    assert_allclose(got, hand, rtol=1e-12, atol=1e-15)
    assert not np.allclose(got[3:], Omega, atol=1e-6)  # Ω moved: outside its dead zone
    t1, xc1, _ = laws[-1]
    assert t1 == T and np.array_equal(xc1, got)  # the law at T reads the stepped states


def test_one_sample_of_the_anftsmc_adaptive_law_by_hand():
    """ĉ one sample on: ĉ + T η1 (r − η2 ĉ), r = sᵀtanh(s/ε')·[1, ‖q‖, ‖q̇‖²] (eq. 58), ε' the
    switch-gain cap's widened ε, from the sample at t = 0."""
    sim, root, h = _simulator(
        "saturated-anftsmc", {"controller.sample_period": T, "controller.anftsmc.chat_init": "[0.1, 0.2, 0.3]"}
    )
    c, p = h.controller, h.controller.params
    laws = _recording(c)
    sim.Initialize()
    sim.AdvanceTo(1.5 * T)
    _, xc0, law0 = [r for r in laws if r[0] == 0.0][-1]
    x0 = initial_state()
    q, v = x0[7:14], x0[20:27]
    gain = xc0[0] + xc0[1] * np.linalg.norm(q) + xc0[2] * (v @ v)
    eps = max(p.epsilon, gain / p.switch_gain_cap)
    st = law0.s @ np.tanh(law0.s / eps)
    r = st * np.array([1.0, np.linalg.norm(q), v @ v])
    hand = xc0 + T * np.asarray(p.eta1) * (r - np.asarray(p.eta2) * xc0)
    assert_allclose(c.sampled.states(c.GetMyContextFromRoot(root)), hand, rtol=1e-12, atol=1e-15)
    assert not np.allclose(hand, xc0, rtol=1e-9)


def test_law_once_per_sample_and_nothing_of_the_controller_between_samples():
    """T = 4 ms (the integrator takes two or more steps per sample): compute runs once per
    sample (+ once at initialization), the states' update once per sample after the first,
    and no output, log or derivative of the controller is computed in Python in between."""
    sim, root, h = _simulator(
        "saturated-proposed",
        {"controller.sample_period": 4e-3, "controller.proposed.Omega_init": "[0.5, 0, 0, 0, 0, 0, 0]"},
    )
    c = h.controller
    calls = dict.fromkeys(("compute", "state_derivative", "held_law", "live_errors", "DoCalcTimeDerivatives"), 0)

    def counted(name, fn):
        def wrapper(*args, **kwargs):
            calls[name] += 1
            return fn(*args, **kwargs)

        return wrapper

    for name in ("compute", "state_derivative", "live_errors", "DoCalcTimeDerivatives"):
        setattr(c, name, counted(name, getattr(c, name)))
    c.sampled.held_law = counted("held_law", c.sampled.held_law)
    sim.Initialize()
    sim.AdvanceTo(0.04)
    steps = sim.get_integrator().get_num_steps_taken()
    assert c.samples == 10  # t = 0, 4, ..., 36 ms (40 ms: the next step's)
    assert steps >= 2 * c.samples - 2  # max_step_size 2 ms: steps between samples
    assert calls == {
        "compute": 11,
        "state_derivative": 9,
        "held_law": 0,
        "live_errors": 0,
        "DoCalcTimeDerivatives": 0,
    }, calls


@pytest.mark.parametrize("d", [1.5e-3, 4e-3])
def test_compute_delay_holds_the_previous_command_for_d(d):
    """T = 4 ms, d = 1.5 ms and d = T, discrete adaptation: over [kT, kT + d) the applied
    command (and the saturation's input) is the law of the sample (k−1)T, from kT + d the law
    of kT (d = T: the apply and the next sample at the same instant)."""
    T4 = 4e-3
    sim, root, h = _simulator("saturated-proposed", {"controller.sample_period": T4, "controller.compute_delay": d})
    c = h.controller
    laws = _recording(c)
    sim.Initialize()
    ctx = c.GetMyContextFromRoot(root)
    sat_ctx = h.saturation.GetMyContextFromRoot(root)
    for k in (2, 3, 5):
        sim.AdvanceTo(k * T4 + 0.5 * d)
        by_time = {t: law for t, _, law in laws}
        previous, current = by_time[(k - 1) * T4], by_time[k * T4]
        assert not np.array_equal(previous.u_c, current.u_c)
        assert np.array_equal(c.GetOutputPort("u_c").Eval(ctx), previous.u_c)
        assert np.array_equal(h.saturation.GetInputPort("u_c").Eval(sat_ctx), previous.u_c)
        sim.AdvanceTo(k * T4 + d + 0.5 * (T4 - d) if d < T4 else (k + 1) * T4 + 0.5 * d)
        assert np.array_equal(c.GetOutputPort("u_c").Eval(ctx), current.u_c)


def test_continuous_adaptation_integrates_the_sampled_drive_between_samples():
    """adaptation: continuous (the hybrid): between samples ĉ̇m = η(D − ζ ĉm) with the drive
    D = Θ‖s‖²/(2ε_N²) of the latest sample held, whose solution is
    ĉm(t) = D/ζ + (ĉm(t_k) − D/ζ) exp(−ηζ(t − t_k)): the integrated state equals it to the
    integrator's accuracy; the discrete default holds ĉm over the interval instead."""
    T4 = 4e-3
    sim, root, h = _simulator(
        "saturated-proposed", {"controller.sample_period": T4, "controller.adaptation": "continuous"}
    )
    c, p = h.controller, h.controller.params
    assert c.adaptation == "continuous" and c.num_continuous_states() == 10
    sim.Initialize()
    ctx = c.GetMyContextFromRoot(root)
    eta, zeta = np.asarray(p.eta), np.asarray(p.zeta)
    for k in (3, 7):
        sim.AdvanceTo(k * T4)
        sim.AdvanceTo(k * T4 + 1e-9)  # past the sample's update
        chat_k = c.sampled.states(ctx)[:3]
        D = c.held_law(ctx, 1).chat_drive
        sim.AdvanceTo(k * T4 + 3e-3)
        exact = D / zeta + (chat_k - D / zeta) * np.exp(-eta * zeta * (3e-3 - 1e-9))
        assert_allclose(c.sampled.states(ctx)[:3], exact, rtol=1e-6)
        assert not np.allclose(exact, chat_k, rtol=1e-6)
    sim2, root2, h2 = _simulator("saturated-proposed", {"controller.sample_period": T4})
    assert h2.controller.adaptation == "discrete" and h2.controller.num_continuous_states() == 0


def test_user_kind_with_continuous_states_runs_sampled(monkeypatch):
    """The user kind of tests/data (ξ̇ = e1, a continuous state) sampled at 1 ms, discrete by
    default: ξ is forward Euler, ξ_k = T Σ_{j<k} e1(t_j); the log at t_k shows ξ_{k−1}."""
    monkeypatch.syspath_prepend(str(DATA))
    r = simulate(
        load_scenario(
            "saturated-ftsmc",
            {
                "controller.kind": "user_controller:IntegralComputedTorque",
                "horizon": 0.03,
                "controller.sample_period": T,
            },
        ),
        None,
        plots=False,
        handle_sigint=False,
    )
    assert r.ok and r.metrics["simulator"]["law_evaluations"] == r.metrics["simulator"]["samples"] + 1 == 31
    e1, xi = r.logs["e1"], r.logs["xi"]
    assert np.array_equal(xi[:2], np.zeros((2, 7)))
    assert_allclose(xi[2:], np.cumsum(T * e1, axis=0)[:-2], rtol=1e-12, atol=1e-18)
    assert np.abs(xi[-1]).max() > 1e-6


def test_each_sample_is_one_discrete_update_and_no_unrestricted_one():
    """The sample (and the initialization) are discrete updates: Drake counts one per sample
    and no unrestricted update, so it copies no Python state and redetermines no witness."""
    sim, root, h = _simulator("saturated-proposed", {"controller.sample_period": T})
    sim.Initialize()
    sim.AdvanceTo(0.0105)
    c = h.controller
    assert c.samples == 11  # t = 0, 1, ..., 10 ms
    assert sim.get_num_unrestricted_updates() == 0
    assert sim.get_num_discrete_updates() == c.samples + 1  # and the initialization's


def test_a_context_left_behind_more_than_keep_samples_says_so():
    """A context copied at one sample still reads its held law while the block keeps it, and
    fails with a one-line message once more than KEEP newer samples have let it go."""
    sim, root, h = _simulator("saturated-proposed", {"controller.sample_period": T})
    c = h.controller
    c.sampled.KEEP = 4
    sim.Initialize()
    sim.AdvanceTo(0.0025)
    copy = root.Clone()
    ctx = c.GetMyContextFromRoot(copy)
    held = c.held_law(ctx)
    assert np.array_equal(held.u_c, c.GetOutputPort("u_c").Eval(ctx))
    sim.AdvanceTo(0.0035)  # one more sample: still kept
    assert c.held_law(ctx) is held
    sim.AdvanceTo(0.0105)
    with pytest.raises(RuntimeError, match=r"sample 3\) is no longer kept \(the last 4 are\)"):
        c.held_law(ctx)
