"""The adaptive fixed-time prescribed-performance controller, eqs. (13)-(32).

u_c = u_eq + u_r + u_s (eq. 26) with

* u_eq = c0 + H0 (q̈_d − N(e1)·[(1+σ1) K1 diag(|e1|^σ1) e2 + K2 ṡ_ρ] − Ṅ(e1)·[K1 sig^(1+σ1)(e1) + K2 s_ρ])
  (eq. 27 with the factor N(e1) of eq. 24 kept, so that eq. 33 holds; ``ueq_with_N=False``
  drops it as eq. 27 is printed). B⁻¹ = H0 and −B⁻¹F = c0 of the nominal model.
* u_r = −H0 [G(s)(γ1 sig^(1+σ2)(s) + γ2 sig^β1(s) + γ3 s) + Γ4 diag(z tan(πz/2)) s + ĉmᵀΘ/(2ε_N²) s]  (eq. 28)
* u_s = −H0 (γ5 Ω + s/2)  (eq. 29); ``compensator=False`` removes u_s whole and freezes Ω.
* G(s) = 1 + χ − χ exp(−v1 ‖s‖^k) (eq. 30); σ2 = (α1/2)(1 + sgn(‖s‖ − 1)).

States ĉm ∈ R³ (eq. 31) and Ω ∈ Rⁿ (eq. 32), in that order (n joints).

Closed loop with H0 = H, no disturbance and no saturation (eq. 33, read with ĉm):
ṡ = −G(γ1 sig^(1+σ2)(s) + γ2 sig^β1(s) + γ3 s) − Γ4 diag(z tan(πz/2)) s − (ĉmᵀΘ/(2ε_N²) + ½) s − γ5 Ω.

Barrier: z = e1/ρ. Inside tan(πz/2), z is clamped to ±(1 − ``barrier_margin``) (default 1e-4;
for |z| < 1 − margin the term is eq. 28's exactly), so past the
bound the term keeps its inward sign with its largest gain instead of flipping sign or
returning inf/NaN. The unclamped z is output, and ``bound_crossed`` (1 if some |z_i| ≥ 1)
flags it; the simulator records or stops on it (scenario ``on_bound_violation``).

Auxiliary system, eq. (32): outside the dead zone ‖Ω‖ > Ω0 the Table-2 constants make ‖Ω‖
decrease monotonically (b4 < 2 b3), and inside it Ω̇ = 0, so from Ω(0) = 0 (the default)
Ω stays 0 for ever: the compensator then acts only through its −s/2 term. Set
``Omega_init`` to see Ω move.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from ffsm.systems.controller_base import JointSpaceController
from ffsm.systems.kernels import OmegaGains, PPCGains, PPCOptions, omega_rate, ppc_law, ppc_state_rate, switch_power
from ffsm.systems.params import PPCParams, joint_vector
from ffsm.systems.registry import register
from ffsm.systems.sliding_surface import SurfaceConstants


class FixedTimePPCController(JointSpaceController):
    """Adaptive fixed-time PPC controller (the paper's proposed scheme; options give
    AFSMTC and the no-compensator case). Outputs: ``u_c``, ``s``, ``e1``, ``z``, ``u_eq``,
    ``u_r``, ``u_s``, ``chat`` (3), ``Omega`` (n), ``bound_crossed`` (1)."""

    Params = PPCParams
    OUTPUTS = {
        "u_c": "n",
        "s": "n",
        "e1": "n",
        "z": "n",
        "u_eq": "n",
        "u_r": "n",
        "u_s": "n",
        "chat": 3,
        "Omega": "n",
        "bound_crossed": 1,
    }
    STATE_OUTPUTS = {"chat": slice(0, 3), "Omega": slice(3, None)}

    def __init__(self, params: PPCParams | None = None, **kwargs):
        params = params or PPCParams()
        super().__init__(
            initial_state=lambda n: [*params.chat_init, *joint_vector("controller.Omega_init", params.Omega_init, n)],
            **kwargs,
        )
        self.params = params = params.validate(n=self.n)
        self._sc = SurfaceConstants(params, n=self.n)
        self._Gamma4 = joint_vector("controller.Gamma4", params.Gamma4, self.n)
        self._eta = np.array(params.eta, float)
        self._zeta = np.array(params.zeta, float)
        p = params  # the kernel's constants (ffsm.systems.kernels.ppc_law)
        self._k = PPCGains(
            *(float(c) for c in (p.alpha1, p.beta1, p.gamma1, p.gamma2, p.gamma3, p.gamma5, p.chi, p.v1, p.k)),
            inv2eps2=float(1.0 / (2.0 * p.eps_N**2)),
            barrier_margin=float(p.barrier_margin),
        )
        self._options = PPCOptions(bool(p.ppc_term), bool(p.compensator), bool(p.ueq_with_N))
        self._b = OmegaGains(float(p.b1), float(p.b2), float(p.b3), float(p.b4))
        self._Omega0 = float(p.Omega0)
        self.set_name("ppc_controller")

    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):
        q, v, e1, e2, z = self.errors(x, q_d, qdot_d, rho)
        H0, c0 = self.nominal_dynamics(x)
        u_c, s, u_eq, u_r, u_s, Theta, ns, sigma2, drive = ppc_law(
            q,
            v,
            e1,
            e2,
            z,
            qddot_d,
            xc,
            H0,
            c0,
            self._sc.K1,
            self._sc.K2,
            self._Gamma4,
            self._sc.packed,
            self._k,
            self._options,
        )
        return SimpleNamespace(
            u_c=u_c,
            s=s,
            e1=e1,
            z=z,
            u_eq=u_eq,
            u_r=u_r,
            u_s=u_s,
            chat=xc[:3],
            Omega=xc[3:],
            H0=H0,
            Theta=Theta,
            s_norm=ns,
            sigma2=sigma2,
            chat_drive=drive,
        )  # Θ‖s‖²/(2ε_N²) of eq. (31)

    def state_derivative(self, law, xc, delta_c):
        """[ĉ̇m (eq. 31), Ω̇ (eq. 32)]; Ω̇ = 0 inside the dead zone (the usual case: Ω(0) = 0)."""
        out, inside = ppc_state_rate(law.chat_drive, xc, self._eta, self._zeta, self._Omega0, self._options.compensator)
        if not inside:
            out[3:] = self.omega_derivative(law, xc[3:], delta_c)
        return out

    def omega_derivative(self, law, Omega, delta_c):
        """Ω̇ of eq. (32); zero inside the dead zone ‖Ω‖ ≤ Ω0 and with the compensator off.
        ``delta_c()`` returns δc (read only outside the dead zone)."""
        p = self.params
        nO = math.sqrt(float(Omega @ Omega))
        if not p.compensator or nO <= p.Omega0:
            return np.zeros(self.n)
        sigma2 = law.sigma2 if p.omega_sigma2_from == "s" else switch_power(nO, 0.5 * p.alpha1)
        return omega_rate(Omega, law.s, sigma2, law.H0, np.asarray(delta_c(), float), self._b, p.beta1)


register("proposed", FixedTimePPCController)
