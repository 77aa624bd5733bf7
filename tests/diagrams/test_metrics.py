"""metrics.json against values computed another way: a real crossing (healthy AFSMTC, record
mode) measured from the log with the paper's q_d and ρ typed by hand, and synthetic signals
whose settling times and error integrals are known in closed form."""

import json
from fractions import Fraction

import numpy as np
import pytest
import section4
from numpy.testing import assert_allclose

from ffsm.diagrams import load_scenario, simulate
from ffsm.diagrams.metrics import error_indices, settling_times

# docs/reference/outputs.md, "metrics.json": every key with its shape. "7": a list of 7 numbers.
PER_JOINT = [
    "time_outside_per_joint_s",
    "max_abs_z",
    "max_excess_rad",
    "peak_abs_u_c",
    "peak_abs_u_c_any_step",
    "peak_abs_u",
    "saturated_fraction",
    "IAE",
    "ITAE",
    "EC",
    "IAE_paper",
    "ITAE_paper",
    "EC_paper",
    "IAE_sum1ms",
    "ITAE_sum1ms",
    "EC_sum1ms",
    "settling_time_s",
    "final_abs_e1",
]
SIMULATOR = [
    "integrator",
    "accuracy",
    "max_step_size",
    "steps",
    "step_shrinkages",
    "derivative_evaluations",
    "law_evaluations",
    "law_reused",
    "smallest_step_s",
    "largest_step_s",
]
INVARIANTS = [
    "angular_momentum_drift",
    "linear_momentum_drift",
    "momentum_scale",
    "angular_momentum_drift_rel",
    "linear_momentum_drift_rel",
    "com_drift_m",
    "quaternion_norm_drift",
    "base_attitude_drift_rad",
    "base_position_drift_m",
]


def outside_measure(t, g):
    """Length of {t : g(t) >= 0} for g linear between samples (g = |e1| − ρ), and the
    number of separate intervals and the first crossing time (linear interpolation)."""
    total, runs, first = 0.0, 0, None
    for k in range(len(t) - 1):
        a, b, h = g[k], g[k + 1], t[k + 1] - t[k]
        if a >= 0 and b >= 0:
            total += h
        elif a >= 0 or b >= 0:
            frac = (b if b >= 0 else a) / (abs(a) + abs(b))
            total += frac * h
            if b >= 0:  # entering
                runs += 1
                tc = t[k] + h * (-a) / (b - a)
                first = tc if first is None else first
    if g[0] >= 0:
        runs, first = runs + 1, t[0]
    return total, runs, first


@pytest.fixture(scope="module")
def crossing(tmp_path_factory):
    """healthy-afsmtc to 0.3 s in record mode: AFSMTC crosses the bound at ~0.221 s (J4)."""
    out = tmp_path_factory.mktemp("afsmtc") / "run"
    s = load_scenario("healthy-afsmtc", {"horizon": 0.3})
    assert s.on_bound_violation == "record"
    r = simulate(s, out, plots=False, handle_sigint=False)
    return r, json.loads((out / "metrics.json").read_text())


def test_crossing_metrics_keys_and_shapes(crossing):
    r, m = crossing
    for key in PER_JOINT:
        assert isinstance(m[key], list) and len(m[key]) == 7, key
        assert all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in m[key]), key
    assert m["max_abs_z_after_1s"] is None  # no sample after 1 s in a 0.3 s run
    assert m["u_max"] is None  # healthy actuators
    for key in ("bound_held", "partial"):
        assert isinstance(m[key], bool), key
    for key in ("first_violation_t", "time_outside_s", "max_abs_z_any_step", "wall_time_s", "realtime_factor"):
        assert isinstance(m[key], float), key
    assert m["failure"] is None and m["partial"] is False
    assert set(SIMULATOR) <= set(m["simulator"]) and set(INVARIANTS) <= set(m["invariants"])
    assert m["simulator"]["integrator"] == "runge_kutta3" and m["simulator"]["steps"] > 0


def test_crossing_metrics_against_the_log(crossing):
    r, m = crossing
    L = r.logs
    t = L["t"]
    dt = 1e-3
    assert len(t) == 301 and t[-1] == pytest.approx(0.3)
    # e1 and ρ rebuilt from the logged state with the paper's q_d and ρ typed by hand
    e1 = L["x"][:, 7:14] - section4.reference(t)[0]
    rho = section4.rho(t)
    assert_allclose(L["e1"], e1, atol=1e-15)
    g = np.abs(e1) - rho  # ≥ 0: on or outside the bound

    assert m["bound_held"] is False
    per_joint = [outside_measure(t, g[:, i]) for i in range(7)]
    total, runs, t_cross = outside_measure(t, g.max(axis=1))
    assert 0.20 <= m["first_violation_t"] <= 0.25
    # the first crossing is caught at the first accepted step at or after it (steps ≤ 1 ms here)
    assert t_cross <= m["first_violation_t"] <= t_cross + dt
    # time outside: samples outside × 1 ms, within 1 ms of the interpolated length per interval
    assert m["time_outside_s"] > 0
    assert abs(m["time_outside_s"] - total) <= runs * dt + 1e-12
    for i, (length, n_runs, _) in enumerate(per_joint):
        assert abs(m["time_outside_per_joint_s"][i] - length) <= n_runs * dt + 1e-12, i
    # a sample is outside if some joint is: the total lies between the largest joint and the sum
    assert max(m["time_outside_per_joint_s"]) <= m["time_outside_s"] + 1e-12
    assert m["time_outside_s"] <= sum(m["time_outside_per_joint_s"]) + 1e-12
    assert [i for i in range(7) if per_joint[i][0] > 0] == [3]  # J4 only, to 0.3 s
    assert m["time_outside_per_joint_s"][3] == pytest.approx(0.080, abs=1.5e-3)  # 0.221 … 0.300 s

    assert_allclose(m["max_excess_rad"], g.max(axis=0), rtol=1e-12, atol=1e-15)
    assert m["max_excess_rad"][3] > 0 and max(np.delete(m["max_excess_rad"], 3)) < 0
    assert_allclose(m["max_abs_z"], (np.abs(e1) / rho).max(axis=0), rtol=1e-12)
    # every accepted step includes the log samples (steps end on the publish times)
    assert m["max_abs_z_any_step"] >= max(m["max_abs_z"]) >= 1.0
    assert np.all(np.array(m["peak_abs_u_c_any_step"]) >= np.array(m["peak_abs_u_c"]))
    assert_allclose(m["peak_abs_u_c"], np.abs(L["u_c"]).max(axis=0), rtol=1e-15)
    assert m["saturated_fraction"] == [0.0] * 7
    assert_allclose(m["final_abs_e1"], np.abs(e1[-1]), atol=1e-15)

    # integrals: composite Simpson on the 300 intervals (not the trapezoid of metrics.py);
    # the two differ by O(dt²), a rectangle rule or a missing dt by far more
    def simpson(y):
        return dt / 3 * (y[0] + 4 * y[1:-1:2].sum(axis=0) + 2 * y[2:-1:2].sum(axis=0) + y[-1])

    tt = t[:, None]
    assert_allclose(m["IAE"], simpson(np.abs(e1)), rtol=1e-5)
    assert_allclose(m["ITAE"], simpson(tt * np.abs(e1)), rtol=1e-5)
    assert_allclose(m["EC"], simpson(np.abs(L["u"])), rtol=2e-5)
    assert_allclose(m["IAE_sum1ms"], np.array(m["IAE"]) * 1000, rtol=1e-12)
    assert_allclose(m["IAE_paper"], np.abs(e1).mean(axis=0), rtol=1e-12)
    # every |e1i| at 0.3 s is above both bands (2 % of its max, ρ∞): not settled, so 0.3 s
    assert np.all(np.abs(e1[-1]) > np.maximum(0.02 * np.abs(e1).max(axis=0), 5e-6))
    assert m["settling_time_s"] == pytest.approx([0.3] * 7)


def test_settling_time_band_is_the_larger_of_2_percent_and_rho_inf():
    """Last time |e1i| exceeds max(2 % of max|e1i|, ρ∞) (strictly), by construction:
    joint 1: max 1e-4, so 2 % = 2e-6 < ρ∞ = 5e-6 binds: last sample above 5e-6 is t = 0.2
    (2 % alone would give 0.6; the sample equal to ρ∞ at 0.6 does not exceed it);
    joint 2: max 1.0, 2 % = 0.02 binds: last above is 0.0201 at t = 0.6 (ρ∞ alone: 0.7);
    joint 3: never above ρ∞: 0 (2 % alone: 0.7); joints 4-7: zero error: 0."""
    t = np.linspace(0.0, 0.7, 8)
    e1 = np.zeros((8, 7))
    e1[:, 0] = [1e-4, -5e-5, 6e-6, -3e-6, 4e-6, 3e-6, 5e-6, 1e-6]
    e1[:, 1] = [-1.0, 0.5, 0.03, -0.021, 0.01, 0.019, 0.0201, 1e-5]
    e1[:, 2] = [4e-6, -4e-6, 3e-6, 2e-6, 1e-6, 1e-6, 1e-6, 1e-6]
    assert_allclose(settling_times(t, e1, 5e-6), [0.2, 0.6, 0.0, 0, 0, 0, 0], atol=0)
    # with a tiny ρ∞ the 2 % band binds everywhere: joint 1 at 0.6, joint 3 at 0.7
    assert_allclose(settling_times(t, e1, 1e-9), [0.6, 0.6, 0.7, 0, 0, 0, 0], atol=0)


def test_error_indices_closed_form():
    """|e1i| = a_i |t − 0.1| on t = 0 … 0.3 s (1 ms), |u_i| = b_i: trapezoids are exact for
    IAE (kink on a sample) and EC; for ITAE the trapezoid error of the two parabolas is known,
    +h²/12 (0.2 − 0.1) · 2 a; the literal means are exact integer sums."""
    h = Fraction(1, 1000)
    t = np.arange(301) * 1e-3
    a = np.array([1.0, -2.0, 0.5, 3.0, 1e-3, 0.0, 7.0])
    b = np.array([1.0, 2.0, 0.0, -4.0, 5.0, 6.0, 0.25])
    e1 = np.outer(t - 0.1, a)
    u = np.outer(np.ones_like(t), b)
    got = error_indices(t, e1, u)
    aa = np.abs(a)
    iae = aa * (0.1**2 / 2 + 0.2**2 / 2)
    itae_exact = aa * (0.1**3 / 6 + (0.3**3 / 3 - 0.05 * 0.3**2) - (0.1**3 / 3 - 0.05 * 0.1**2))
    itae = itae_exact + aa * float(h * h / 12 * Fraction(1, 10) * 2)
    assert_allclose(got["IAE"], iae, rtol=1e-10, atol=1e-15)
    assert_allclose(got["ITAE"], itae, rtol=1e-10, atol=1e-15)
    assert_allclose(got["EC"], np.abs(b) * 0.3, rtol=1e-12)
    sum_abs = sum(abs(k - 100) for k in range(301))  # Σ_k |k − 100| = 25150
    sum_t_abs = sum(Fraction(k, 1000) * abs(k - 100) for k in range(301))
    assert sum_abs == 25150
    assert_allclose(got["IAE_paper"], aa * float(h * sum_abs / 301), rtol=1e-12)
    assert_allclose(got["ITAE_paper"], aa * float(h * sum_t_abs / 301), rtol=1e-12)
    assert_allclose(got["EC_paper"], np.abs(b), rtol=1e-12)
    for name in ("IAE", "ITAE", "EC"):
        assert_allclose(got[f"{name}_sum1ms"], got[name] * 1000, rtol=1e-12)
