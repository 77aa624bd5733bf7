"""Comparison controllers of Section 4.2.2, on the common controller interface.

Both are typeset badly in the extracted text; the readings below are the ones that give a
well-defined, integrable law. Each choice is a parameter where it changes results.

FTSMC (eqs. 56-57, after Zuo 2015), per joint i, a = q1/p1, γ = m1/n1 − p1/q1 (46/45):
    σ_i = 1/(α1i |e1i|^γ + β1i)   (β misplaced into the exponent by the extraction)
    Φ_i = σ̇_i = −α1i γ |e1i|^(γ−1) sign(e1i) σ_i² e2i
    s = e1 + sig^a(σ e2)
    u1 = c0 + H0 q̈_d − H0 σ⁻¹ Φ e2 − (p1/q1) H0 σ⁻² sig^(2−a)(σ e2)
         (σ⁻¹ diag(|σe2|^(1−a)) e2 = σ⁻² sig^(2−a)(σe2): the same where e2 ≠ 0 and its
         limit 0 at e2 = 0, where the printed form is 0·∞ — e2(0) = 0 exactly)
    u2 = −(p1/q1) H0 σ⁻¹ diag(w) μ_τ R(s),   R(s) = α2 sig^(m2/n2)(s) + β2 sig^(p2/q2)(s),
         with the factor w chosen by ``u2_form`` (the extraction prints sig^(2−a)(σe2)):
         "fixed_time" (default): w = |σe2|^(1−a)   → ṡ = −μ_τ R(s)
         "abs_2ma":              w = |σe2|^(2−a)   → ṡ_i = −|σ_i e2i| μ_τi R_i(s)
    μ_τi = sin(π/2 · |e2i|^(a−1)/τ) if |e2i|^(a−1) ≤ τ, else 1  (eq. 57 as printed)
    u3 = −H0 (c1 + c2‖q‖ + c3‖q̇‖²) s/max(‖s‖, boundary_layer)

    Where ṡ comes from (H0 = H, no disturbance, so q̈ = H0⁻¹(u − c0)): with y = σe2 and
    A2, A3 the accelerations H0⁻¹u2, H0⁻¹u3, ṡ = e2 + a|y|^(a−1) ẏ and ẏ = Φ e2 + σ ė2;
    u1 makes ẏ = −(1/a) σ⁻¹ sig^(2−a)(y) + σ(A2 + A3), whose first part contributes
    a|y|^(a−1)·(−(1/a)) σ⁻¹ sig^(2−a)(y) = −e2 and cancels the leading e2, leaving
    ṡ = a|y|^(a−1) σ (A2 + A3).

    u2_form. u2 is the reaching term: it is there to give s a reaching law, and the reaching
    law of fixed-time SMC is ṡ = −(α2 sig^(m2/n2)(s) + β2 sig^(p2/q2)(s)). Only "fixed_time"
    gives it (times μ_τ), and it has the same factor as u1's printed
    −(p1/q1)(σB)⁻¹ diag(|σe2|^(1−q1/p1)) e2, the inverse of a|y|^(a−1)σ. μ_τ points the same
    way: its argument |e2|^(a−1) is the reciprocal of the singular factor |e2|^(1−a), so
    sin(π/2·|e2|^(a−1)/τ) removes that singularity at e2 = 0 (the product tends to
    (π/(2τ)) σ^(1−a)), which is what a non-singular design needs μ_τ for. With |σe2|^(2−a)
    (exponent 5/7 > 0) there is no singularity to remove, and μ_τ would only slow reaching.
    "abs_2ma" is the other reading (|·| instead of the printed sig, since sig^(2−a) gives
    ṡ_i = −(σe2)_i μ_i R_i of no fixed sign). It is kept for comparison: its
    ṡ_i = −|σ_i e2i| μ_i R_i(s) vanishes whenever e2i does, so no settling-time bound free of
    the initial state follows from it. A check, not the reason for the choice: on the full
    10 s saturated-ftsmc run (IAE as 1 ms sums), "abs_2ma" gives 1.39–3.34× Table 4's FTSMC on
    every joint and "fixed_time" 0.81–0.91× (τ = 0.3), so only the fixed-time reading can reach
    the printed numbers. At e2i = 0 exactly, the limit (π/(2τ)) σ_i^(1−a) is used, and inside
    the sine branch the product is computed as σ^(1−a) (π/(2τ)) sinc(·), never as 0·∞.
    tau (eq. 57; not in Table 3, default 0.3: the smallest value of the ftsmc-tau study at which
    every FTSMC run completes and agrees with 10× tighter accuracy; below it the run under the
    paper's limits is not reproducible across accuracies and, at ≤ 0.02, the half-peak run
    stalls). The paper gives no value; τ → 0 is u2 without the μ_τ regularization. τ sets the sine
    branch |e2| ≤ τ^(1/(a−1)) (1e-7 rad/s for τ = 0.01 and a = 9/7). Under "fixed_time" it
    also sets u2's largest gain, |σe2|^(1−a) μ_τ ≤ (π/(2τ)) σ^(1−a), reached at e2 = 0; outside
    the branch τ does not enter. The text's "μ_τ = 1 at e2(0) = 0" contradicts eq. (57)
    (sin 0 = 0), and under "fixed_time" it would make u2 infinite at t = 0, so the formula
    is used.
    boundary_layer (u3; default 1e-3; 0 = the printed s/‖s‖, with u3 = 0 at s = 0). The
    printed unit vector switches direction discontinuously at s = 0, so near the sliding
    surface the law chatters and an error-controlled integrator must cut its step to
    follow each switch. s/max(‖s‖, w) is
    the usual boundary-layer implementation: it equals the printed term wherever ‖s‖ ≥ w and
    is the linear −H0 g s/w inside. The width is a choice of this implementation, not the
    paper's.

ANFTSMC (eq. 58, after Zhang et al. 2018), k1 = 1 if ‖e1‖ < 1 else m1/n1 (and (1+m1/n1)/2 on
‖e1‖ = 1), k2 likewise from ‖s‖ and m2/n2:
    s = e2 + Ka sig^k1(e1) + Kb s_ρ(e1)   (s_ρ of eq. 14 with p1/q1 and ε0, not stated in
         the paper; defaults p1/q1 = 11/13 of Table 3 and ε0 = 0.001 of Table 2)
    u1 = c0 + H0 q̈_d − H0 (k1 Ka diag(|e1|^(k1−1)) e2 + Kb ṡ_ρ)
    u2 = −H0 (α2 sig^k2(s) + β2 sig^(p2/q2)(s))
    u3 = −H0 (ĉ1 + ĉ2‖q‖ + ĉ3‖q̇‖²) tanh(s/ε)
    ĉ̇1 = η11 (sᵀtanh(s/ε) − η21 ĉ1), ĉ̇2 = η12 (‖q‖ sᵀtanh(s/ε) − η22 ĉ2),
    ĉ̇3 = η13 (‖q̇‖² sᵀtanh(s/ε) − η23 ĉ3)
    Numerical treatment ``switch_gain_cap`` (1/s; ``null`` = the paper's law): the slope of the
    switching term at s = 0, (ĉ1 + ĉ2‖q‖ + ĉ3‖q̇‖²)/ε, is capped by widening the tanh to
    ε' = max(ε, (ĉ1 + ĉ2‖q‖ + ĉ3‖q̇‖²)/cap), in u3 and in the adaptation alike. Where the adaptive
    gain stays below cap·ε the law is eq. (58) exactly. Why: under torque limits it cannot meet,
    ANFTSMC's gains wind up (ĉ3 ~ 190 at t = 6 s under the half-peak limits), the slope reaches
    ~1e5-1e6 1/s and the clipped command chatters in a band no explicit step can resolve: the
    error-controlled integrator stalls (t = 6.02 s). The cap bounds the slope as ``barrier_margin``
    bounds the proposed controller's barrier gain; its effect is shown by the treatment study.
"""

import dataclasses as dc
import math
from types import SimpleNamespace

import numpy as np

from ffsm.systems.controller_base import JointSpaceController
from ffsm.systems.kernels import ANFTSMCGains, FTSMCGains, RhoSwitch, anftsmc_law, ftsmc_law
from ffsm.systems.params import (
    PER_JOINT,
    ParameterError,
    joint_vector,
    n_joints,
    nonnegative,
    odd_ratio,
    positive,
    vector,
)
from ffsm.systems.registry import register
from ffsm.systems.sliding_surface import rho_switch_constants

U2_FORMS = ("fixed_time", "abs_2ma")  # readings of u2's factor in eq. (56), see above


@dc.dataclass
class FTSMCParams:
    """FTSMC gains (Table 3) and reading choices."""

    alpha1: list[float] = dc.field(
        default_factory=lambda: [0.5, 0.6, 0.5, 0.6, 1.2, 0.8, 0.8], metadata=PER_JOINT
    )  # σ_i = 1/(α1i |e1i|^γ + β1i)
    beta1: list[float] = dc.field(
        default_factory=lambda: [0.8, 1.2, 1.2, 1.0, 0.8, 1.0, 1.2], metadata=PER_JOINT
    )  # see alpha1
    m1: int = 9  # γ = m1/n1 − p1/q1 of σ_i
    n1: int = 5  # see m1
    p1: int = 7  # a = q1/p1: s = e1 + sig^a(σ e2)
    q1: int = 9  # see p1
    m2: int = 5  # R(s) = α2 sig^(m2/n2)(s) + β2 sig^(p2/q2)(s) of u2
    n2: int = 3  # see m2
    p2: int = 5  # see m2
    q2: int = 9  # see m2
    alpha2: float = 2.0  # α2 of R(s)
    beta2: float = 2.0  # β2 of R(s)
    c1: float = 0.2  # u3's gain c1 + c2 ‖q‖ + c3 ‖q̇‖²
    c2: float = 0.1  # see c1
    c3: float = 0.1  # see c1
    tau: float = 0.3  # μ_τ threshold of eq. (57), not in Table 3 (see the ftsmc-tau study)
    boundary_layer: float = 1e-3  # u3 uses s/max(‖s‖, width); 0 = s/‖s‖ as printed
    u2_form: str = "fixed_time"  # factor of u2: |σe2|^(1−a) (fixed_time) or |σe2|^(2−a) (abs_2ma)

    def validate(self, prefix: str = "controller.ftsmc.", n: int | None = None) -> "FTSMCParams":
        n = n_joints(n, self.alpha1, self.beta1)
        joint_vector(prefix + "alpha1", self.alpha1, n, rule="positive")
        joint_vector(prefix + "beta1", self.beta1, n, rule="positive")
        r1 = odd_ratio(prefix, "m1", self.m1, "n1", self.n1, relation=">")
        r2 = odd_ratio(prefix, "p1", self.p1, "q1", self.q1, relation="<")
        if not self.q1 < 2 * self.p1:
            raise ParameterError(prefix + "q1", f"must be < 2 p1 = {2 * self.p1}", self.q1)
        if not r1 - r2 > 1:
            raise ParameterError(prefix + "m1", "m1/n1 - p1/q1 must be > 1", self.m1)
        odd_ratio(prefix, "m2", self.m2, "n2", self.n2, relation=">")
        odd_ratio(prefix, "p2", self.p2, "q2", self.q2, relation="<")
        for name in ("alpha2", "beta2", "c1", "c2", "c3", "tau"):
            positive(prefix + name, getattr(self, name))
        nonnegative(prefix + "boundary_layer", self.boundary_layer)
        if not isinstance(self.u2_form, str) or self.u2_form not in U2_FORMS:
            raise ParameterError(prefix + "u2_form", f"must be one of {', '.join(U2_FORMS)}", self.u2_form)
        return self


@dc.dataclass
class ANFTSMCParams:
    """ANFTSMC gains (Table 3) and reading choices."""

    Ka: list[float] = dc.field(
        default_factory=lambda: [0.6, 0.8, 1.0, 0.8, 1.6, 0.8, 1.2], metadata=PER_JOINT
    )  # s = e2 + Ka sig^k1(e1) + Kb s_ρ(e1)
    Kb: list[float] = dc.field(
        default_factory=lambda: [0.6, 0.8, 0.8, 0.6, 1.0, 0.8, 1.2], metadata=PER_JOINT
    )  # see Ka
    m1: int = 9  # k1 = m1/n1 where ‖e1‖ > 1 (1 inside)
    n1: int = 7  # see m1
    p1: int = 11  # the exponent p1/q1 of s_ρ (eq. 14)
    q1: int = 13  # see p1
    m2: int = 9  # k2 = m2/n2 where ‖s‖ > 1 (1 inside), in u2
    n2: int = 7  # see m2
    p2: int = 9  # u2 = −H0 (α2 sig^k2(s) + β2 sig^(p2/q2)(s))
    q2: int = 13  # see p2
    alpha2: float = 0.8  # α2 of u2
    beta2: float = 0.5  # β2 of u2
    eta1: list[float] = dc.field(default_factory=lambda: [1.8, 1.5, 5.0])  # η11, η12, η13
    eta2: list[float] = dc.field(default_factory=lambda: [0.01, 0.01, 0.01])  # η21, η22, η23
    epsilon: float = 0.01  # ε of u3's tanh(s/ε)
    eps0: float = 0.001  # s_ρ switch width (not stated for ANFTSMC; Table 2's ε0)
    chat_init: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # ĉ1-ĉ3 at the start
    # 1/s, cap on u3's slope (ĉ·Φ)/ε at s = 0 (null = eq. 58 as printed). 1e5: the largest value
    # of the switch-gain-cap study at which every ANFTSMC run completes (1e6 and null stall at 6.02 s).
    switch_gain_cap: float | None = 1e5

    def validate(self, prefix: str = "controller.anftsmc.", n: int | None = None) -> "ANFTSMCParams":
        n = n_joints(n, self.Ka, self.Kb)
        joint_vector(prefix + "Ka", self.Ka, n, rule="positive")
        joint_vector(prefix + "Kb", self.Kb, n, rule="positive")
        odd_ratio(prefix, "m1", self.m1, "n1", self.n1, relation=">")
        odd_ratio(prefix, "p1", self.p1, "q1", self.q1, relation="<")
        odd_ratio(prefix, "m2", self.m2, "n2", self.n2, relation=">")
        odd_ratio(prefix, "p2", self.p2, "q2", self.q2, relation="<")
        for name in ("alpha2", "beta2", "epsilon", "eps0"):
            positive(prefix + name, getattr(self, name))
        vector(prefix + "eta1", self.eta1, 3, rule="positive")
        vector(prefix + "eta2", self.eta2, 3, rule="positive")
        vector(prefix + "chat_init", self.chat_init, 3, rule="nonnegative")
        if self.switch_gain_cap is not None:
            positive(prefix + "switch_gain_cap", self.switch_gain_cap)
        return self


class FTSMCController(JointSpaceController):
    """Fixed-time terminal sliding-mode controller, eqs. (56)-(57) (no states).
    Outputs ``u_c``, ``s``, ``e1``, ``z``, ``u1``, ``u2``, ``u3``, ``bound_crossed``."""

    Params = FTSMCParams
    OUTPUTS = {"u_c": "n", "s": "n", "e1": "n", "z": "n", "u1": "n", "u2": "n", "u3": "n", "bound_crossed": 1}

    def __init__(self, params: FTSMCParams | None = None, **kwargs):
        super().__init__(**kwargs)
        self.params = p = (params or FTSMCParams()).validate(n=self.n)
        self._alpha1 = joint_vector("controller.ftsmc.alpha1", p.alpha1, self.n)
        self._beta1 = joint_vector("controller.ftsmc.beta1", p.beta1, self.n)
        self._gamma = p.m1 / p.n1 - p.p1 / p.q1
        self._a = p.q1 / p.p1
        self._neg_alpha_gamma = -self._alpha1 * self._gamma  # Φ's leading factor (−α1i γ)
        # the kernel's constants (ffsm.systems.kernels.ftsmc_law)
        self._k = FTSMCGains(
            *(
                float(c)
                for c in (
                    self._gamma,
                    self._a,
                    p.p1 / p.q1,
                    p.m2 / p.n2,
                    p.p2 / p.q2,
                    p.alpha2,
                    p.beta2,
                    p.c1,
                    p.c2,
                    p.c3,
                    p.tau,
                    p.boundary_layer,
                )
            )
        )
        self._abs_2ma = p.u2_form == "abs_2ma"
        self.set_name("ftsmc_controller")

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        q, v, e1, e2, z = self.errors(x, q_d, qdot_d, rho)
        H0, c0 = self.nominal_dynamics(x)
        u_c, s, u1, u2, u3 = ftsmc_law(
            q, v, e1, e2, qddot_d, H0, c0, self._alpha1, self._beta1, self._neg_alpha_gamma, self._k, self._abs_2ma
        )
        return SimpleNamespace(u_c=u_c, s=s, e1=e1, z=z, u1=u1, u2=u2, u3=u3)


class ANFTSMCController(JointSpaceController):
    """Adaptive non-singular fast terminal sliding-mode controller, eq. (58), states ĉ1-ĉ3.
    Outputs ``u_c``, ``s``, ``e1``, ``z``, ``u1``, ``u2``, ``u3``, ``c_hat`` (3, ĉ1-ĉ3), ``bound_crossed``."""

    Params = ANFTSMCParams
    OUTPUTS = {
        "u_c": "n",
        "s": "n",
        "e1": "n",
        "z": "n",
        "u1": "n",
        "u2": "n",
        "u3": "n",
        "c_hat": 3,
        "bound_crossed": 1,
    }
    STATE_OUTPUTS = {"c_hat": slice(0, 3)}

    def __init__(self, params: ANFTSMCParams | None = None, **kwargs):
        p = params or ANFTSMCParams()
        super().__init__(initial_state=list(p.chat_init), **kwargs)
        self.params = p = p.validate(n=self.n)
        self._Ka = joint_vector("controller.anftsmc.Ka", p.Ka, self.n)
        self._Kb = joint_vector("controller.anftsmc.Kb", p.Kb, self.n)
        self._rho_sw = RhoSwitch(
            *(float(c) for c in rho_switch_constants(p.p1 / p.q1, p.eps0))
        )  # s_ρ's (a, ε0, l1, l2)
        cap = math.inf if p.switch_gain_cap is None else float(p.switch_gain_cap)
        # the kernel's constants (ffsm.systems.kernels.anftsmc_law)
        self._k = ANFTSMCGains(
            0.5 * (p.m1 / p.n1 - 1.0),
            0.5 * (p.m2 / p.n2 - 1.0),
            p.p2 / p.q2,
            float(p.alpha2),
            float(p.beta2),
            float(p.epsilon),
            cap,
        )
        self._eta1 = np.array(p.eta1, float)
        self._eta2 = np.array(p.eta2, float)
        self.set_name("anftsmc_controller")

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        q, v, e1, e2, z = self.errors(x, q_d, qdot_d, rho)
        H0, c0 = self.nominal_dynamics(x)
        u_c, s, u1, u2, u3, regressor = anftsmc_law(
            q, v, e1, e2, qddot_d, xc, H0, c0, self._Ka, self._Kb, self._rho_sw, self._k
        )
        return SimpleNamespace(u_c=u_c, s=s, e1=e1, z=z, u1=u1, u2=u2, u3=u3, c_hat=xc.copy(), regressor=regressor)

    def state_derivative(self, law, xc, delta_c):
        return self._eta1 * (law.regressor - self._eta2 * xc)


register("ftsmc", FTSMCController)
register("anftsmc", ANFTSMCController)
