"""The diagram's wiring (Fig. 3) against values computed without it.

* The plant's actuation input is u + d: evaluated in the running diagram's context at log
  samples and compared with sat(u_c) and the paper's d(t), both computed by hand, and the
  plant's joint accelerations with H*⁻¹(u + d − c*) of the true model.
* Per shipped scenario, a few closed-loop numbers of a short run: the first logged command
  u_c(0) from the controller's formula written out at t = 0 (e2 = 0, ĉ = 0, Ω = 0) with H0
  from Pinocchio at 90 % masses, its saturation by hand, and the state after 5-10 ms
  against the same loop assembled by hand (controller and plant as separate systems with
  fixed inputs, q_d, ρ, d typed from the paper, saturation by np.clip) and integrated with
  fixed-step RK4. Flipping the sign of d changes the joint rates by ~1e-4 rad/s at 10 ms,
  against the agreement of ≤ 3e-9 (≤ 4e-6 for the non-smooth FTSMC start at 5 ms).
"""

import math

import numpy as np
import pytest
import section4
from numpy.testing import assert_allclose
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

from ffsm.diagrams import build_diagram, load_scenario, simulate
from ffsm.diagrams.build import collect_logs
from ffsm.models import ReducedDynamics, initial_state, make_nominal_plant, make_plant
from ffsm.systems.baselines import ANFTSMCController, FTSMCController
from ffsm.systems.ppc_controller import FixedTimePPCController

SHIPPED = [
    "healthy-proposed",
    "healthy-afsmtc",
    "saturated-proposed",
    "saturated-no-compensator",
    "saturated-ftsmc",
    "saturated-anftsmc",
]


def sig(x, p):
    return np.abs(x) ** p * np.sign(x)


def test_plant_actuation_is_saturated_command_plus_disturbance():
    """Limits of 5 N·m bind on J1, J3, J4, J6 from t = 0; d(t) at 3, 7, 20 ms is 95 %, 95 %
    and 0 % of its 100 Hz amplitude plus the slow term."""
    s = load_scenario("saturated-proposed", {"horizon": 0.02, "actuators.u_max": "[5, 5, 5, 5, 5, 5, 5]"})
    diagram, h = build_diagram(s)
    sim = Simulator(diagram)
    ApplySimulatorConfig(s.simulator_config, sim)
    root = sim.get_mutable_context()
    plant_ctx = h.plant.GetMyMutableContextFromRoot(root)
    h.plant.SetPositionsAndVelocities(plant_ctx, initial_state())
    sim.Initialize()
    true = ReducedDynamics(make_plant())
    clipped = 0
    for tk in (0.0, 0.003, 0.007, 0.02):
        sim.AdvanceTo(tk)
        u_c = h.controller.law(h.controller.GetMyContextFromRoot(root)).u_c
        u = np.clip(u_c, -5.0, 5.0)
        clipped += int(np.sum(u != u_c))
        d = section4.disturbance(tk)
        act = h.plant.get_actuation_input_port().Eval(plant_ctx)
        assert_allclose(act, u + d, rtol=0, atol=1e-12)
        logs = collect_logs(h, root)  # u_c comes through the controller's stacked log port
        for name, value in (("u", u), ("d", d), ("u_c", u_c)):
            assert logs["t"][-1] == pytest.approx(tk, abs=1e-15)
            assert_allclose(logs[name][-1], value, rtol=0, atol=1e-12)
        x = h.plant.GetPositionsAndVelocities(plant_ctx)
        H, c = true(x)
        qdd = h.plant.EvalTimeDerivatives(plant_ctx).CopyToVector()[20:27]
        assert_allclose(qdd, np.linalg.solve(H, u + d - c), rtol=1e-9, atol=1e-9)
    assert clipped >= 4  # the saturation really acted


# ------------------------------------------------------------------ u_c(0) by hand

# Table 2 (proposed) and Table 3 (FTSMC, ANFTSMC), typed from the paper; τ = 0.3 is this
# implementation's choice (not in Table 3: the ftsmc-tau study).
K1 = np.array([1.5, 1.8, 1.5, 1.6, 1.8, 1.8, 1.2])
K2 = np.array([0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2])
GAMMA4 = np.array([1.2, 2.5, 3.0, 2.2, 2.0, 1.8, 2.2])
KA = np.array([0.6, 0.8, 1.0, 0.8, 1.6, 0.8, 1.2])
KB = np.array([0.6, 0.8, 0.8, 0.6, 1.0, 0.8, 1.2])
ALPHA1 = np.array([0.5, 0.6, 0.5, 0.6, 1.2, 0.8, 0.8])
BETA1 = np.array([0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2])
TAU = 0.3


def hand_u_c0(scenario, e2=np.zeros(7)):
    """u_c at t = 0 (state at rest, adaptive states 0), formula by formula. e2 = −q̇_d(0) is 0
    up to rounding (Drake's q̇_d,4(0) = 2.8e-17); only FTSMC's u2 is sensitive to that (its
    factor |e2|^(2/7) μ_τ), so it gets the logged e2, and every other law e2 = 0."""
    x0 = initial_state()
    H0, c0 = section4.pinocchio_reduced(section4.pinocchio_model(0.9), x0)
    qd, dqd, ddqd = section4.reference(0.0)
    e1 = section4.Q0 - qd
    assert np.linalg.norm(e1) < 1 and np.abs(e1).min() > 1e-3 and np.abs(dqd).max() < 1e-15  # branches below
    kind = scenario.controller.kind
    if kind == "proposed":
        p = scenario.controller.proposed
        N = 1 + 10 / math.pi * math.atan(2 * np.linalg.norm(e1) ** 3)  # σ1 = 0 (‖e1‖ < 1)
        s = N * (K1 * e1 + K2 * sig(e1, 11 / 13))  # e2 = 0, s_ρ = sig^(p/q)
        ns = np.linalg.norm(s)
        assert ns < 1  # σ2 = 0
        G = 1.3 - 0.3 * math.exp(-5 * ns**3)
        acc = ddqd - G * (0.8 * s + 0.5 * sig(s, 9 / 13) + 0.5 * s)  # u_eq (Ṅ = 0, A = 0) + u_r
        if p.ppc_term:
            z = e1 / 0.15
            acc = acc - GAMMA4 * z * np.tan(math.pi * z / 2) * s
        if p.compensator:
            acc = acc - 0.5 * s  # u_s with Ω = 0
        return c0 + H0 @ acc
    if kind == "anftsmc":
        s = KA * e1 + KB * sig(e1, 11 / 13)  # k1 = 1, s_ρ = sig^(p1/q1)
        assert np.linalg.norm(s) < 1  # k2 = 1
        return c0 + H0 @ (ddqd - (0.8 * s + 0.5 * sig(s, 9 / 13)))  # u3 = 0: ĉ(0) = 0
    if kind == "ftsmc":
        p = scenario.controller.ftsmc
        a, gamma = 9 / 7, 9 / 5 - 7 / 9
        sigma = 1 / (ALPHA1 * np.abs(e1) ** gamma + BETA1)
        s = e1 + sig(sigma * e2, a)  # = e1 up to 1e-21
        R = 2 * sig(s, 5 / 3) + 2 * sig(s, 5 / 9)
        if p.u2_form == "fixed_time":  # |σe2|^(1−a) μ_τ, μ_τ = sin(π g/(2τ)) with g = |e2|^(a−1) ≤ τ
            g = np.abs(e2) ** (a - 1)
            assert np.all(g <= TAU)  # the sine branch of eq. (57) on every joint
            w = np.array([(math.pi / (2 * TAU)) if gi == 0 else math.sin(math.pi * gi / (2 * TAU)) / gi for gi in g])
            acc2 = -(7 / 9) * sigma ** (1 - a) * w / sigma * R  # σ^(1−a) sin(πg/2τ)/g → π/(2τ) at e2 = 0
        elif p.u2_form == "abs_2ma":  # |σe2|^(2−a) μ_τ = 0 at e2 = 0
            acc2 = np.zeros(7)
        else:
            raise AssertionError(f"no hand formula for u2_form {p.u2_form!r}")
        acc3 = -(0.2 + 0.1 * np.linalg.norm(section4.Q0)) * s / max(np.linalg.norm(s), 1e-3)
        return c0 + H0 @ (ddqd + acc2 + acc3)  # u1 = c0 + H0 q̈_d
    raise AssertionError(kind)


# ------------------------------------------------------------------ the loop by hand

CONTROLLERS = {"proposed": FixedTimePPCController, "ftsmc": FTSMCController, "anftsmc": ANFTSMCController}


def loop_by_hand(scenario, T, h):
    """Fig. 3 assembled in Python: x(T) and the controller state by fixed-step RK4."""
    kind = scenario.controller.kind
    ctrl = CONTROLLERS[kind](getattr(scenario.controller, kind), nominal=make_nominal_plant(0.9))
    plant = make_plant()
    cp, cc = plant.CreateDefaultContext(), ctrl.CreateDefaultContext()
    u_max = None if scenario.actuators.u_max is None else np.array(scenario.actuators.u_max)
    nx = cc.num_continuous_states()

    def f(t, X):
        x, xc = X[:27], X[27:]
        qd, dqd, ddqd = section4.reference(t)
        for name, value in (("x", x), ("q_d", qd), ("qdot_d", dqd), ("qddot_d", ddqd), ("rho", section4.rho(t))):
            ctrl.GetInputPort(name).FixValue(cc, value)
        if nx:
            cc.SetContinuousState(xc)
        u_c = ctrl.GetOutputPort("u_c").Eval(cc).copy()
        u = u_c if u_max is None else np.clip(u_c, -u_max, u_max)
        ctrl.GetInputPort("delta_c").FixValue(cc, u - u_c)
        plant.SetPositionsAndVelocities(cp, x)
        plant.get_actuation_input_port().FixValue(cp, u + section4.disturbance(t))
        xdot = plant.EvalTimeDerivatives(cp).CopyToVector()
        return np.r_[xdot, ctrl.EvalTimeDerivatives(cc).CopyToVector() if nx else np.zeros(0)]

    X = np.r_[initial_state(), cc.get_continuous_state_vector().CopyToVector()]
    for k in range(int(round(T / h))):
        t = k * h
        k1 = f(t, X)
        k2 = f(t + h / 2, X + h / 2 * k1)
        k3 = f(t + h / 2, X + h / 2 * k2)
        k4 = f(t + h, X + h * k3)
        X = X + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return X[:27], X[27:]


# (T, RK4 step, tolerance on q, on q̇). FTSMC's u2 factor |e2|^(2/7) is not smooth at the
# start (e2 = 0), so RK4 converges slowly there: measured agreement 3.5e-6 rad/s at 5 ms.
STATE_CHECK = {
    "proposed": (0.01, 1e-4, 1e-9, 1e-7),
    "anftsmc": (0.01, 1e-4, 1e-9, 1e-7),
    "ftsmc": (0.005, 2e-5, 2e-7, 3e-5),
}


@pytest.mark.parametrize("name", SHIPPED)
def test_short_run_against_independent_values(name):
    s = load_scenario(name)
    T, h, tol_q, tol_v = STATE_CHECK[s.controller.kind]
    s = load_scenario(name, {"horizon": T})
    r = simulate(s, handle_sigint=False)
    assert r.ok, r.failure
    L = r.logs
    assert L["t"][0] == 0.0 and L["t"][-1] == pytest.approx(T)
    # first log sample: u_c(0) from the formula, u(0) = sat(u_c(0)), d(0) = 0
    u_c0 = hand_u_c0(s, L["x"][0, 20:27] - L["dqd"][0])
    assert_allclose(L["u_c"][0], u_c0, rtol=1e-9, atol=1e-9)
    u0 = u_c0 if s.actuators.u_max is None else np.clip(u_c0, -section4.U_MAX, section4.U_MAX)
    assert_allclose(L["u"][0], u0, rtol=1e-9, atol=1e-9)
    assert_allclose(L["d"][0], 0.0, atol=0)
    # the state after T against the loop assembled and integrated by hand
    x, xc = loop_by_hand(s, T, h)
    assert np.abs(L["x"][-1, 7:14] - x[7:14]).max() < tol_q
    assert np.abs(L["x"][-1, 20:27] - x[20:27]).max() < tol_v
    assert np.abs(L["x"][-1, 20:27]).max() > 100 * tol_v  # the arm has moved
    state = {"proposed": "chat", "anftsmc": "c_hat"}.get(s.controller.kind)
    if state:
        assert_allclose(L[state][-1], xc[:3], rtol=1e-6, atol=1e-9)
        assert np.all(xc[:3] > 0)  # the estimates adapt


@pytest.mark.parametrize(
    "overrides",
    [{}, {"controller.sample_period": 1e-3, "controller.compute_delay": 4e-4}],
    ids=["continuous", "sampled-delayed"],
)
def test_rebuilt_delta_c_and_d_are_the_ports_at_each_log_time(overrides):
    """δc and d are not logged but rebuilt after the run (collect_logs, by the blocks' own
    functions): at every log time they are the saturation's and the disturbance's ports in
    the running diagram bit for bit, with the saturation binding (δc ≠ 0)."""
    sc = load_scenario("saturated-proposed", {"actuators.u_max": "[2.0, 2, 2, 2, 2, 2, 2]", **overrides})
    diagram, h = build_diagram(sc)
    sim = Simulator(diagram)
    ApplySimulatorConfig(sc.simulator_config, sim)
    root = sim.get_mutable_context()
    h.plant.SetPositionsAndVelocities(h.plant.GetMyMutableContextFromRoot(root), sc.initial_state())
    sat, dist = h.saturation.GetMyContextFromRoot(root), h.disturbance.GetMyContextFromRoot(root)
    sim.Initialize()
    seen = []
    for k in range(1, 21):
        sim.AdvanceTo(k * 1e-3)  # the 1 ms log sample at the end of this advance: the same context
        delta_c = h.saturation.GetOutputPort("delta_c").Eval(sat)
        seen.append((root.get_time(), delta_c, h.disturbance.GetOutputPort("d").Eval(dist)))
    logs = collect_logs(h, root)
    for t, delta_c, d in seen:
        (row,) = np.flatnonzero(logs["t"] == t)
        assert np.array_equal(logs["delta_c"][row], delta_c) and np.array_equal(logs["d"][row], d), t
    assert np.count_nonzero(logs["delta_c"]) > 50
