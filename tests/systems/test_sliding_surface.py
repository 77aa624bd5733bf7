"""NFTSS (eqs. 13-15, 25) against hand computations, and Lemma 4 / Remark 2."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.systems.params import SurfaceParams
from ffsm.systems.sliding_surface import (
    SurfaceConstants,
    remark2_T1,
    remark2_T2,
    settling_time_bound,
    sliding_time_one_joint,
    surface,
)

P = SurfaceParams()  # Table 2
K1 = [1.5, 1.8, 1.5, 1.6, 1.8, 1.8, 1.2]
K2 = [0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2]


def hand_surface(e1, e2, m1=9, n1=7, p=11, q=13, eps0=1e-3, s_m=5, s_n=2, s_r=3):
    """Scalar transcription of eqs. (13)-(15) and (25), one joint at a time."""
    r = math.sqrt(sum(v * v for v in e1))
    sigma1 = m1 / (2 * n1) * (1 + (1 if r > 1 else (-1 if r < 1 else 0)))
    N = 1 + 2 * s_m * math.atan(s_n * r**s_r) / math.pi
    dot = sum(a * b for a, b in zip(e1, e2))
    Ndot = 2 * s_m / math.pi * s_n * s_r * r ** (s_r - 1) * (dot / r) / (1 + (s_n * r**s_r) ** 2) if r else 0.0
    a = p / q
    l1 = (2 - a) * eps0 ** (a - 1)
    l2 = (a - 1) * eps0 ** (a - 2)
    s, srho, srho_dot = [], [], []
    for i, (x, v) in enumerate(zip(e1, e2)):
        sg = math.copysign(1.0, x) if x else 0.0
        sbar = v + N * (K1[i] * abs(x) ** (1 + sigma1) * sg + K2[i] * abs(x) ** a * sg)
        if sbar != 0 and abs(x) < eps0:
            sr, srd = l1 * x + l2 * x * x * sg, l1 * v + 2 * l2 * abs(x) * v
        else:
            sr, srd = abs(x) ** a * sg, a * abs(x) ** (a - 1) * v
        srho.append(sr)
        srho_dot.append(srd)
        s.append(v + N * (K1[i] * abs(x) ** (1 + sigma1) * sg + K2[i] * sr))
    return dict(s=s, N=N, Ndot=Ndot, sigma1=sigma1, s_rho=srho, s_rho_dot=srho_dot)


CASES = {
    "paper start": ([-0.08, -0.0528, -0.07, 0.1054, -0.0646, 0.1, 0.0736], [0.0] * 7),
    "near zero (linear s_rho)": ([5e-4, -2e-4, 0.0, 0.01, -1e-5, 3e-3, -9e-4], [0.1, -0.2, 0.3, 0.0, 0.05, -0.1, 0.2]),
    "far, sigma1 != 0": ([0.9, -0.6, 0.3, 0.2, -0.5, 0.1, 0.4], [0.3, 0.2, -0.1, 0.4, 0.0, -0.3, 0.2]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_surface_against_hand(case):
    e1, e2 = (np.array(v) for v in CASES[case])
    got = surface(SurfaceConstants(P), e1, e2)
    want = hand_surface(list(e1), list(e2))
    for key in ("s", "s_rho", "s_rho_dot"):
        assert_allclose(getattr(got, key), want[key], rtol=1e-13, atol=1e-15)
    for key in ("N", "Ndot", "sigma1"):
        assert getattr(got, key) == pytest.approx(want[key], rel=1e-13, abs=1e-15)


def test_numbers_by_hand():
    c = SurfaceConstants(P)
    a = 11 / 13
    assert c.l1 == pytest.approx((2 - a) * 0.001 ** (a - 1))  # ≈ 3.3395
    assert c.l1 == pytest.approx(3.33954, rel=1e-5)
    assert c.l2 == pytest.approx(-(2 / 13) * 0.001 ** (a - 2))  # ≈ −445.27
    assert c.l2 == pytest.approx(-445.272, rel=1e-5)
    # ‖e1‖ = 2: σ1 = 9/7, N = 1 + (10/π) atan(16)
    srf = surface(c, np.array([2.0, 0, 0, 0, 0, 0, 0]), np.zeros(7))
    assert srf.sigma1 == pytest.approx(9 / 7)
    assert srf.N == pytest.approx(1 + 10 / math.pi * math.atan(16))
    assert srf.s[0] == pytest.approx(srf.N * (1.5 * 2 ** (16 / 7) + 0.8 * 2**a))


def test_Ndot_guard_at_zero_error():
    srf = surface(SurfaceConstants(P), np.zeros(7), np.ones(7))
    assert srf.Ndot == 0.0 and srf.N == 1.0
    assert np.all(np.isfinite(srf.s)) and np.all(np.isfinite(srf.s_rho_dot))
    assert_allclose(srf.s, 1.0 + np.array(K2) * 0.0)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_continuity_across_eps0(sign):
    """l1, l2 of eq. (15) make s_ρ and ṡ_ρ continuous at |e1i| = ε0."""
    c = SurfaceConstants(P)
    e2 = np.full(7, 0.3)
    vals = []
    for e in (1e-3 * (1 - 1e-9), 1e-3 * (1 + 1e-9)):
        e1 = np.zeros(7)
        e1[2] = sign * e
        vals.append(surface(c, e1, e2))
    assert vals[0].s_rho[2] == pytest.approx(vals[1].s_rho[2], rel=1e-7)
    assert vals[0].s_rho_dot[2] == pytest.approx(vals[1].s_rho_dot[2], rel=1e-7)
    assert vals[0].s[2] == pytest.approx(vals[1].s[2], rel=1e-7)
    # and the two branches really differ in form: inside, s_ρ is the quadratic
    inside = sign * 0.5e-3
    assert surface(c, np.r_[0, 0, inside, 0, 0, 0, 0], e2).s_rho[2] == pytest.approx(
        c.l1 * inside + c.l2 * inside * abs(inside)
    )


def test_settling_time_bounds_by_hand():
    Ts = max(13 / (k1 * 2) * math.log(1 + k1 / k2) + 7 / (k1 * 9) for k1, k2 in zip(K1, K2))
    T1 = max(13 / (k2 * 2) + 7 / (k1 * 2) for k1, k2 in zip(K1, K2))
    T2 = max(13 / (k1 * 2) * math.log(1 + k1 / k2) + 7 / (k1 * 2) for k1, k2 in zip(K1, K2))
    assert settling_time_bound(P) == pytest.approx(Ts)
    assert settling_time_bound(P) == pytest.approx(5.0947, abs=1e-4)
    assert remark2_T1(P) == pytest.approx(10.4583, abs=1e-4)
    assert remark2_T2(P) == pytest.approx(6.9096, abs=1e-4)
    assert remark2_T1(P) == pytest.approx(T1)
    assert remark2_T2(P) == pytest.approx(T2)
    assert settling_time_bound(P) < remark2_T2(P) < remark2_T1(P)  # Remark 2's ordering


# ------------------------------------------------------------- Lemma 4 along s = 0


def reach_time(params, e0, e_end=1e-9):
    """Integrates ė_i = −N(‖e‖)(K1i sig^(1+σ1)(e_i) + K2i sig^(p/q)(e_i)) (s = 0, eq. 17)
    with adaptive RK45 in log-error coordinates; returns the time max|e_i| reaches e_end."""
    c = SurfaceConstants(params)
    K1, K2 = np.array(params.K1), np.array(params.K2)
    a = params.p / params.q

    def f(e):
        r = np.linalg.norm(e)
        s1 = c.half_m * (1 + np.sign(r - 1))
        N = 1 + 2 * params.s_m / math.pi * math.atan(params.s_n * r**params.s_r)
        return -N * (K1 * np.abs(e) ** (1 + s1) * np.sign(e) + K2 * np.abs(e) ** a * np.sign(e))

    e, t, h = np.array(e0, float), 0.0, 1e-4
    while np.max(np.abs(e)) > e_end:
        # RK4 with step doubling; step limited so no component overshoots zero
        def rk4(x, dt):
            k1 = f(x)
            k2 = f(x + dt / 2 * k1)
            k3 = f(x + dt / 2 * k2)
            k4 = f(x + dt * k3)
            return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

        full = rk4(e, h)
        half = rk4(rk4(e, h / 2), h / 2)
        scale = np.maximum(np.abs(e), e_end)
        err = np.max(np.abs(full - half) / scale)
        if err < 1e-8 and np.all(np.sign(half) * np.sign(e) >= 0):
            e, t = half, t + h
            h *= min(2.0, 0.9 * (1e-8 / max(err, 1e-30)) ** 0.2)
        else:
            h *= 0.5
        # a crossed-through component sits at zero for good (finite-time arrival)
        e[np.abs(e) < e_end * 1e-3] = 0.0
    return t


@pytest.mark.parametrize("e0", [1e-3, 0.1, 0.9, 2.0, 10.0])
def test_lemma4_single_joint_quadrature_and_bound(e0):
    quad = sliding_time_one_joint(P, 0, e0)
    e_start = np.zeros(7)
    e_start[0] = e0
    assert reach_time(P, e_start) == pytest.approx(quad, rel=2e-3)
    assert quad < settling_time_bound(P)


def test_lemma4_multi_joint_starts_with_table2_gains(rng):
    Ts = settling_time_bound(P)
    for _ in range(6):
        e0 = rng.uniform(-10, 10, 7) * rng.uniform(0, 1)
        assert reach_time(P, e0) < Ts


def test_lemma4_proof_does_not_cover_every_multi_joint_start():
    """Finding (models/README.md): σ1 switches on ‖e1‖, so eq. (16) can fail with several
    joints: all e1i(0) = 1, K1 = 1, K2 = 0.01, s_m = 0.01 exceeds the bound (arrival at 0,
    here |e| < 1e-60: the finite-time term arrives in finite time)."""
    params = SurfaceParams(K1=[1.0] * 7, K2=[0.01] * 7, s_m=0.01)
    t = reach_time(params, np.ones(7), e_end=1e-60)
    assert t > settling_time_bound(params)
    assert settling_time_bound(params) == pytest.approx(13 / 2 * math.log(101) + 7 / 9, rel=1e-12)
