"""The non-singular fast fixed-time terminal sliding surface (NFTSS), eqs. (13)-(15), (25),
and the settling-time results of Lemma 4 (eqs. 16-19) and Remark 2.

Shared by the PPC controller and the comparison controllers that use s_ρ; the arithmetic is
in ``ffsm.systems.kernels`` (n-vectors, one entry per joint); ``surface`` returns every
intermediate the control law needs.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ffsm.systems.kernels import SurfaceConsts, nftss, s_rho_terms, sig, switch_power  # noqa: F401 (re-exported)
from ffsm.systems.params import SurfaceParams, joint_vector


def rho_switch_constants(a: float, eps0: float) -> tuple[float, float, float, float]:
    """(p/q, ε0, l1, l2) of eq. (15): l1 = (2 − p/q) ε0^(p/q−1), l2 = (p/q − 1) ε0^(p/q−2)."""
    eps0 = float(eps0)
    return a, eps0, (2.0 - a) * eps0 ** (a - 1.0), (a - 1.0) * eps0 ** (a - 2.0)


class SurfaceConstants:
    """Validated constants of eqs. (13)-(15), with l1, l2 precomputed; ``packed`` is the
    ``SurfaceConsts`` the kernel ``nftss`` takes."""

    def __init__(self, params: SurfaceParams, prefix: str = "controller.", n: int | None = None):
        params.validate(prefix, n)
        n = max(len(np.atleast_1d(params.K1)), len(np.atleast_1d(params.K2))) if n is None else n
        self.params = params
        self.half_m = params.m1 / (2.0 * params.n1)  # σ1 = half_m (1 + sgn(‖e1‖ − 1))
        self.a, self.eps0, self.l1, self.l2 = rho_switch_constants(params.p / params.q, params.eps0)
        self.K1 = joint_vector(prefix + "K1", params.K1, n)
        self.K2 = joint_vector(prefix + "K2", params.K2, n)
        self.s_m, self.s_n, self.s_r = float(params.s_m), float(params.s_n), float(params.s_r)
        self.packed = SurfaceConsts(
            float(self.half_m),
            float(self.a),
            self.eps0,
            float(self.l1),
            float(self.l2),
            self.s_m,
            self.s_n,
            self.s_r,
        )


class Surface(NamedTuple):
    s: np.ndarray  # eq. (13)
    N: float  # N(e1)
    Ndot: float  # dN/dt
    sigma1: float
    W: np.ndarray  # K1 sig^(1+σ1)(e1) + K2 s_ρ(e1)
    A: np.ndarray  # (1+σ1) K1 diag(|e1|^σ1) e2 + K2 ṡ_ρ(e1)
    s_rho: np.ndarray  # eq. (14)
    s_rho_dot: np.ndarray  # eq. (25)


def surface(c: SurfaceConstants, e1: np.ndarray, e2: np.ndarray) -> Surface:
    """s, N, Ṅ, s_ρ, ṡ_ρ and the two K-terms at (e1, e2) (the kernel ``nftss``).

    Ṅ = (2 s_m/π) s_n s_r r^(s_r−2) (e1·e2) / (1 + (s_n r^s_r)²) with r = ‖e1‖; it is set
    to 0 at r = 0 (its limit for s_r > 1), avoiding 0·∞.

    s_ρ switches to l1 e + l2 e² sgn(e) where s̄_i ≠ 0 and |e1i| < ε0 (eq. 14). At
    e1i = 0 the linear branch is always used: the sig branch's derivative is singular there.
    """
    return Surface(*nftss(e1, e2, c.K1, c.K2, c.packed))


# ---------------------------------------------------------------- settling times


def _gains(params: SurfaceParams):
    """(K1i, K2i) per joint (one number stands for every joint)."""
    return zip(*(map(float, g) for g in np.broadcast_arrays(np.atleast_1d(params.K1), np.atleast_1d(params.K2))))


def settling_time_bound(params: SurfaceParams) -> float:
    """T_s of eq. (16): max_i q/(K1i (q−p)) ln(1 + K1i/K2i) + n1/(K1i m1)."""
    p, q, m1, n1 = params.p, params.q, params.m1, params.n1
    return max(q / (k1 * (q - p)) * math.log(1.0 + k1 / k2) + n1 / (k1 * m1) for k1, k2 in _gains(params))


def remark2_T1(params: SurfaceParams) -> float:
    """Remark 2, Huang et al.'s bound: max_i q/(K2i (q−p)) + n1/(K1i (m1−n1))."""
    p, q, m1, n1 = params.p, params.q, params.m1, params.n1
    return max(q / (k2 * (q - p)) + n1 / (k1 * (m1 - n1)) for k1, k2 in _gains(params))


def remark2_T2(params: SurfaceParams) -> float:
    """Remark 2, Ni et al.'s bound: max_i q/(K1i (q−p)) ln(1 + K1i/K2i) + n1/(K1i (m1−n1))."""
    p, q, m1, n1 = params.p, params.q, params.m1, params.n1
    return max(q / (k1 * (q - p)) * math.log(1.0 + k1 / k2) + n1 / (k1 * (m1 - n1)) for k1, k2 in _gains(params))


def sliding_time_one_joint(params: SurfaceParams, joint: int, e0: float, e_end: float = 1e-9, n: int = 20000) -> float:
    """Exact time along s = 0 for a single joint (other errors zero) to go from |e0| to
    |e_end|: the integral of eq. (18) dt = −dQ / ((q−p)/q · N(e) (K1 Q^(1+σ1 q/(q−p)) + K2)),
    with Q = |e|^((q−p)/q), N and σ1 evaluated at ‖e1‖ = |e|. Gauss-Legendre on each
    side of |e| = 1 (where σ1 jumps) and on a log-spaced grid."""
    p, q = params.p, params.q
    k1, k2 = params.K1[joint], params.K2[joint]
    c = (q - p) / q
    half_m = params.m1 / (2.0 * params.n1)

    def integrand(Q):
        e = Q ** (1.0 / c)
        sigma1 = np.where(e > 1.0, 2 * half_m, 0.0)
        N = 1.0 + 2.0 * params.s_m / math.pi * np.arctan(params.s_n * e**params.s_r)
        return 1.0 / (c * N * (k1 * Q ** (1.0 + sigma1 / c) + k2))

    Q0, Q1 = abs(e0) ** c, abs(e_end) ** c
    cuts = [Q1] + ([1.0] if Q1 < 1.0 < Q0 else []) + [Q0]
    x, w = np.polynomial.legendre.leggauss(16)
    total = 0.0
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        edges = np.geomspace(lo, hi, max(2, n // 16 // len(cuts)))
        a, b = edges[:-1, None], edges[1:, None]
        Q = 0.5 * (b - a) * x + 0.5 * (b + a)
        total += float(np.sum(0.5 * (b - a) * w * integrand(Q)))
    return total
