"""The control laws' arithmetic, as kernels: functions of arrays, numbers and named tuples only.

Compiled by numba when ``ffsm[fast]`` is installed, else run as Python on numpy (the same
source; ``ffsm.models.jit``); eq. (3)'s Schur complement is
``ffsm.models.dynamics.schur_complement``. Uncompiled they give the bytes of the law oracle
(``tests/data/law-oracle.npz``: each law's outputs at 990 states that cover every branch,
``tests/systems/test_law_oracle.py``); compiled they agree with it to rounding. The
LeafSystems (``ppc_controller``, ``baselines``) call them and wrap what they return; nothing
here knows Drake.

Numbers and arrays only: no ``SimpleNamespace``, no ``np.errstate`` (an unused branch is
kept finite instead), the reductions, products and selections of ``ffsm.models.jit`` (its
``where`` for ``np.where``: the same bytes, compiled in a fraction of the time).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ffsm.models.jit import dot, kernel, matvec, padded, solve_spd, vfmin, vmax, vmin, where, where_as, where_sa

# ---------------------------------------------------------------- the kernels' constants
# Named tuples (numba compiles them as tuples with named fields): one per group of a law's
# constants, built by the law's LeafSystem from its validated parameter dataclass.


class SurfaceConsts(NamedTuple):
    """The NFTSS's constants, eqs. (13)-(15) (``ffsm.systems.sliding_surface.SurfaceConstants``)."""

    half_m: float  # σ1's half exponent m1/(2 n1)
    a: float  # p/q
    eps0: float  # ε0 of eq. (14)
    l1: float  # eq. (15)
    l2: float  # eq. (15)
    s_m: float  # N(e1)'s constants
    s_n: float
    s_r: float


class RhoSwitch(NamedTuple):
    """s_ρ's constants of eqs. (14)-(15) (``ffsm.systems.sliding_surface.rho_switch_constants``)."""

    a: float  # p/q
    eps0: float
    l1: float
    l2: float


class PPCGains(NamedTuple):
    """The proposed law's constants, eqs. (28)-(30) (``PPCParams``)."""

    alpha1: float
    beta1: float
    gamma1: float
    gamma2: float
    gamma3: float
    gamma5: float
    chi: float
    v1: float
    k: float
    inv2eps2: float  # 1/(2 ε_N²)
    barrier_margin: float  # z is clamped to ±(1 − barrier_margin) inside tan(πz/2)


class PPCOptions(NamedTuple):
    """The proposed law's switches (``PPCParams``)."""

    ppc_term: bool
    compensator: bool
    ueq_with_N: bool


class OmegaGains(NamedTuple):
    """b1-b4 of eq. (32)."""

    b1: float
    b2: float
    b3: float
    b4: float


class FTSMCGains(NamedTuple):
    """FTSMC's constants, eqs. (56)-(57) (``FTSMCParams``)."""

    gamma: float  # m1/n1 − p1/q1
    a: float  # q1/p1
    p_over_q: float  # p1/q1
    r_m: float  # m2/n2
    r_p: float  # p2/q2
    alpha2: float
    beta2: float
    c1: float
    c2: float
    c3: float
    tau: float
    layer: float  # boundary layer


class ANFTSMCGains(NamedTuple):
    """ANFTSMC's constants, eq. (58) (``ANFTSMCParams``)."""

    half_k1: float  # k1's half exponent (m1/n1 − 1)/2
    half_k2: float  # k2's, (m2/n2 − 1)/2
    r_p: float  # p2/q2
    alpha2: float
    beta2: float
    epsilon: float
    cap: float  # switch_gain_cap (inf: none)


# ---------------------------------------------------------------- the NFTSS, eqs. (13)-(15), (25)


@kernel
def switch_power(norm, half_exponent):
    """σ = half_exponent (1 + sgn(norm − 1)): 0 inside the unit ball, 2·half outside, half on
    the sphere (sgn(0) = 0), as eqs. (13) and (30) define σ1 and σ2 (NaN for a NaN norm)."""
    if norm < 1.0:
        return half_exponent * 0.0
    if norm > 1.0:
        return half_exponent * 2.0
    return half_exponent if norm == 1.0 else math.nan


@kernel
def s_rho_terms(e1, abs_e, sig_a, e2, s_bar, a, eps0, l1, l2):
    """(s_ρ of eq. 14, ṡ_ρ of eq. 25, on_sig) given |e1|, sig^a(e1) (a = p/q) and s̄ (eq. 14's
    switch): l1 e + l2 e² sgn(e) where s̄_i ≠ 0 and |e1i| < ε0, and at e1i = 0 (the sig
    branch's derivative is singular there); ``on_sig`` when every joint is on the sig branch."""
    if not vfmin(abs_e) < eps0:  # every joint on the sig branch (far from e1 = 0)
        return sig_a, a * (sig_a / e1) * e2, True
    if vmax(abs_e) < eps0 and vmin(np.abs(s_bar)) > 0.0:  # every joint on the linear one
        return l1 * e1 + l2 * e1 * abs_e, (l1 + 2.0 * l2 * abs_e) * e2, False
    near = (abs_e < eps0) & ((s_bar != 0.0) | (abs_e == 0.0))
    safe = where_sa(near, 1.0, abs_e)  # keeps the unused branch finite at e1i = 0
    s_rho = where(near, l1 * e1 + l2 * e1 * abs_e, sig_a)
    s_rho_dot = where(near, (l1 + 2.0 * l2 * abs_e) * e2, a * safe ** (a - 1.0) * e2)
    return s_rho, s_rho_dot, False


@kernel
def nftss(e1, e2, K1, K2, c):
    """The NFTSS at (e1, e2): (s of eq. 13, N, Ṅ, σ1, W, A, s_ρ, ṡ_ρ) with
    W = K1 sig^(1+σ1)(e1) + K2 s_ρ(e1) and A = (1+σ1) K1 diag(|e1|^σ1) e2 + K2 ṡ_ρ(e1).
    ``c``: the ``SurfaceConsts``.
    Ṅ = (2 s_m/π) s_n s_r r^(s_r−2) (e1·e2) / (1 + (s_n r^s_r)²), r = ‖e1‖, is 0 at r = 0."""
    half_m, a, eps0, l1, l2, s_m, s_n, s_r = c.half_m, c.a, c.eps0, c.l1, c.l2, c.s_m, c.s_n, c.s_r
    r = np.sqrt(dot(e1, e1))  # numpy scalar uncompiled: an overflow gives inf, not an exception
    sigma1 = switch_power(r, half_m)
    u = s_n * r**s_r
    N = 1.0 + (2.0 * s_m / math.pi) * math.atan(u)
    if r > 0.0:
        Ndot = (2.0 * s_m / math.pi) * s_n * s_r * r ** (s_r - 2.0) * dot(e1, e2) / (1.0 + u * u)
    else:
        Ndot = 0.0
    abs_e, sgn = np.abs(e1), np.sign(e1)
    sig_a = abs_e**a * sgn  # sig^(p/q)(e1)
    if sigma1 == 0.0:  # ‖e1‖ < 1: sig^1(e1) = e1
        pow1, k1_rate = e1, K1 * e2
    else:
        pow1 = abs_e ** (1.0 + sigma1) * sgn  # sig^(1+σ1)(e1)
        k1_rate = (1.0 + sigma1) * K1 * abs_e**sigma1 * e2
    k1_term = K1 * pow1
    inner = k1_term + K2 * sig_a
    s_bar = e2 + N * inner
    s_rho, s_rho_dot, on_sig = s_rho_terms(e1, abs_e, sig_a, e2, s_bar, a, eps0, l1, l2)
    if on_sig:  # every joint on the sig branch: W and s are s̄'s terms
        W, s = inner, s_bar
    else:
        W = k1_term + K2 * s_rho
        s = e2 + N * W
    A = k1_rate + K2 * s_rho_dot
    return s, N, Ndot, sigma1, W, A, s_rho, s_rho_dot


# ---------------------------------------------------------------- the proposed law, eqs. (26)-(31)


@kernel
def ppc_law(q, v, e1, e2, z, qddot_d, xc, H0, c0, K1, K2, Gamma4, surface, k, options):
    """u_c = u_eq + u_r + u_s (eqs. 26-30) and its parts.

    ``surface``: the ``SurfaceConsts`` of ``nftss``; ``k``: the ``PPCGains``; ``options``: the
    ``PPCOptions``.
    Returns (u_c, s, u_eq, u_r, u_s, Θ, ‖s‖, σ2, ĉm's drive Θ‖s‖²/(2ε_N²) of eq. 31)."""
    alpha1, beta1, gamma1, gamma2, gamma3, gamma5 = k.alpha1, k.beta1, k.gamma1, k.gamma2, k.gamma3, k.gamma5
    chi, v1, kk, inv2eps2 = k.chi, k.v1, k.k, k.inv2eps2
    ppc_term, compensator, ueq_with_N = options.ppc_term, options.compensator, options.ueq_with_N
    s, N, Ndot, sigma1, W, A, s_rho, s_rho_dot = nftss(e1, e2, K1, K2, surface)
    ns = np.sqrt(dot(s, s))  # numpy scalar uncompiled: overflow in a trial stage gives inf
    sigma2 = switch_power(ns, 0.5 * alpha1)
    G = 1.0 + chi - chi * math.exp(-v1 * ns**kk)
    chat, Omega = xc[:3], xc[3:]
    vv = dot(v, v)
    Theta = np.array([1.0, dot(q, q), vv * vv])
    k_terms = (N * A if ueq_with_N else A) + Ndot * W
    u_eq = c0 + matvec(H0, qddot_d - k_terms)
    abs_s, sgn_s = np.abs(s), np.sign(s)
    high = abs_s ** (1.0 + sigma2) * sgn_s if sigma2 else s  # sig^(1+σ2)(s); σ2 = 0 inside ‖s‖ < 1
    acc_r = G * (gamma1 * high + gamma2 * (abs_s**beta1 * sgn_s) + gamma3 * s) + (dot(chat, Theta) * inv2eps2) * s
    if ppc_term:  # Γ4 diag(z tan(πz/2)) s with z clamped to ±(1 − margin) inside tan
        clamp = 1.0 - k.barrier_margin
        zc = z if vmax(np.abs(z)) <= clamp else np.minimum(np.maximum(z, -clamp), clamp)
        acc_r = acc_r + Gamma4 * (zc * np.tan(0.5 * math.pi * zc)) * s
    u_r = -matvec(H0, acc_r)
    u_s = -matvec(H0, gamma5 * Omega + 0.5 * s) if compensator else np.zeros(s.shape[0])
    return (u_eq + u_r + u_s, s, u_eq, u_r, u_s, Theta, ns, sigma2, Theta * (ns**2 * inv2eps2))


@kernel
def ppc_state_rate(chat_drive, xc, eta, zeta, Omega0, compensator):
    """(ĉ̇m of eq. 31 followed by n zeros for Ω̇, whether Ω is inside its dead zone ‖Ω‖ ≤ Ω0
    or the compensator is off: then Ω̇ = 0, else Ω̇ is ``omega_rate``'s)."""
    out = padded(eta * (chat_drive - zeta * xc[:3]), xc.shape[0])
    Omega = xc[3:]
    inside = (not compensator) or math.sqrt(dot(Omega, Omega)) <= Omega0
    return out, inside


@kernel
def sig(x, power):
    """sig^γ(x) = |x|^γ sign(x), element-wise (0 at 0 for γ > 0)."""
    return np.abs(x) ** power * np.sign(x)


@kernel
def omega_rate(Omega, s, sigma2, H0, delta_c, b, beta1):
    """Ω̇ of eq. (32) outside its dead zone: −b1 sig^(1+σ2)(Ω) − b2 sig^β1(Ω) − b3 Ω
    − (|sᵀ B δc| + ½ b4 ‖δc‖²)/‖Ω‖² Ω + b4 δc, B = H0⁻¹; ``b``: the ``OmegaGains``."""
    b1, b2, b3, b4 = b.b1, b.b2, b.b3, b.b4
    nO = math.sqrt(dot(Omega, Omega))
    B_delta = solve_spd(H0, delta_c.reshape((delta_c.shape[0], 1)))[:, 0]
    gain = (abs(dot(s, B_delta)) + 0.5 * b4 * dot(delta_c, delta_c)) / nO**2
    return -b1 * sig(Omega, 1.0 + sigma2) - b2 * sig(Omega, beta1) - b3 * Omega - gain * Omega + b4 * delta_c


# ---------------------------------------------------------------- FTSMC, eqs. (56)-(57)

_EPS = float(np.finfo(np.float64).eps)  # np.sinc's stand-in for y = 0 in sin(y)/y


@kernel
def ftsmc_u2_factor(sigma, e2, a, tau, abs_2ma):
    """diag(w) μ_τ of FTSMC's u2, per joint, finite for every e2 (``baselines``' docstring).
    abs_2ma: |σe2|^(2−a) μ_τ. fixed_time: |σe2|^(1−a) μ_τ with g = |e2|^(a−1): σ^(1−a)/g
    outside the sine branch (g > τ > 0) and σ^(1−a) sin(πg/(2τ))/g = σ^(1−a) (π/(2τ))
    sinc(g/(2τ)) inside it, which is (π/(2τ)) σ^(1−a) at e2 = 0."""
    g = np.abs(e2) ** (a - 1.0)
    if abs_2ma:
        mu = where_as(g <= tau, np.sin(0.5 * math.pi * g / tau), 1.0)
        return np.abs(sigma * e2) ** (2.0 - a) * mu
    s1a = sigma ** (1.0 - a)
    outside = s1a / np.maximum(g, tau)
    if not vfmin(g) <= tau:  # no joint in the sine branch (NaN entries are in none)
        return outside
    y = math.pi * (0.5 * g / tau)  # sinc(0.5 g/τ) = sin(y)/y, written out
    y = where_as(y != 0.0, y, _EPS)
    return where(g <= tau, s1a * (0.5 * math.pi / tau) * (np.sin(y) / y), outside)


@kernel
def ftsmc_law(q, v, e1, e2, qddot_d, H0, c0, alpha1, beta1, neg_alpha_gamma, k, abs_2ma):
    """FTSMC's u_c = u1 + u2 + u3 (eq. 56) and (s, u1, u2, u3). ``k``: the ``FTSMCGains``."""
    gamma, a, p_over_q, r_m, r_p, alpha2, beta2 = k.gamma, k.a, k.p_over_q, k.r_m, k.r_p, k.alpha2, k.beta2
    c1, c2, c3, tau, layer = k.c1, k.c2, k.c3, k.tau, k.layer
    abs_e = np.abs(e1)
    sigma = 1.0 / (alpha1 * abs_e**gamma + beta1)
    if vmin(abs_e) > 0.0:  # the usual case (no joint exactly on its target)
        grad = abs_e ** (gamma - 1.0) * np.sign(e1)
    else:  # |e1i|^(γ−1) at e1i = 0 is not used (its sign is 0)
        grad = where_as(abs_e > 0, where_as(abs_e > 0, abs_e, 1.0) ** (gamma - 1.0), 0.0) * np.sign(e1)
    sigma_sq = sigma**2
    Phi = neg_alpha_gamma * grad * sigma_sq * e2
    se2 = sigma * e2
    abs_y, sgn_y = np.abs(se2), np.sign(se2)
    s = e1 + abs_y**a * sgn_y
    u1 = c0 + matvec(H0, qddot_d - Phi / sigma * e2 - p_over_q * (abs_y ** (2.0 - a) * sgn_y) / sigma_sq)
    abs_s, sgn_s = np.abs(s), np.sign(s)
    reach = alpha2 * (abs_s**r_m * sgn_s) + beta2 * (abs_s**r_p * sgn_s)
    u2 = -p_over_q * matvec(H0, ftsmc_u2_factor(sigma, e2, a, tau, abs_2ma) / sigma * reach)
    ns = math.sqrt(dot(s, s))
    width = max(ns, layer)
    gain = c1 + c2 * math.sqrt(dot(q, q)) + c3 * dot(v, v)
    u3 = -matvec(H0, gain * s / width) if width > 0 else np.zeros(s.shape[0])
    return u1 + u2 + u3, s, u1, u2, u3


# ---------------------------------------------------------------- ANFTSMC, eq. (58)


@kernel
def anftsmc_law(q, v, e1, e2, qddot_d, xc, H0, c0, Ka, Kb, rho_sw, k):
    """ANFTSMC's u_c = u1 + u2 + u3 (eq. 58) and (s, u1, u2, u3, the adaptive laws'
    regressor [1, ‖q‖, ‖q̇‖²] sᵀtanh(s/ε')). ``rho_sw``: s_ρ's ``RhoSwitch``; ``k``: the
    ``ANFTSMCGains``."""
    a, eps0, l1, l2 = rho_sw.a, rho_sw.eps0, rho_sw.l1, rho_sw.l2
    half_k1, half_k2, r_p, alpha2, beta2, epsilon, cap = (
        k.half_k1,
        k.half_k2,
        k.r_p,
        k.alpha2,
        k.beta2,
        k.epsilon,
        k.cap,
    )
    abs_e, sgn_e = np.abs(e1), np.sign(e1)
    k1 = 1.0 + switch_power(math.sqrt(dot(e1, e1)), half_k1)
    sig_a = abs_e**a * sgn_e
    if k1 == 1.0:  # ‖e1‖ < 1: sig^1(e1) = e1 and |e1|^0 = 1
        ka_term, ka_rate = Ka * e1, Ka * e2
    else:
        ka_term, ka_rate = Ka * (abs_e**k1 * sgn_e), k1 * Ka * abs_e ** (k1 - 1.0) * e2
    base = e2 + ka_term
    s_bar = base + Kb * sig_a
    s_rho, s_rho_dot, on_sig = s_rho_terms(e1, abs_e, sig_a, e2, s_bar, a, eps0, l1, l2)
    s = s_bar if on_sig else base + Kb * s_rho  # s = s̄ on the sig branch
    u1 = c0 + matvec(H0, qddot_d - (ka_rate + Kb * s_rho_dot))
    ns = math.sqrt(dot(s, s))
    k2 = 1.0 + switch_power(ns, half_k2)
    abs_s, sgn_s = np.abs(s), np.sign(s)
    high = s if k2 == 1.0 else abs_s**k2 * sgn_s
    u2 = -matvec(H0, alpha2 * high + beta2 * (abs_s**r_p * sgn_s))
    nq, nv2 = math.sqrt(dot(q, q)), dot(v, v)
    gain = xc[0] + xc[1] * nq + xc[2] * nv2
    width = epsilon if cap == math.inf else max(epsilon, gain / cap)
    th = np.tanh(s / width)
    u3 = -matvec(H0, gain * th)
    return u1 + u2 + u3, s, u1, u2, u3, np.array([1.0, nq, nv2]) * dot(s, th)
