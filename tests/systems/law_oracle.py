"""The control laws' oracle: their outputs at random states that cover every branch.

``python tests/systems/law_oracle.py OUT.npz --states N`` evaluates every controller
configuration of ``CONFIGS`` (the proposed law and its options, FTSMC's readings, ANFTSMC
with and without its cap) at N states in all, drawn by ``draw_inputs``, and saves inputs and
outputs. ``tests/data/law-oracle.npz`` is such a file (1,600 states), made from the law as it
was before its kernels were compiled; ``test_law_oracle.py`` compares today's law with it.

The states cover (per configuration, in equal shares of each kind):

* ‖e1‖ below 1 (σ1 = 0), above 1, and exactly 1 (the switch's sphere);
* joints exactly on target (e1i = +0.0) and at −0.0, and |e1i| below ε0 (s_ρ's linear branch);
* e2i = 0 exactly (FTSMC's singular factor, μ_τ's limit);
* |z| near the barrier's clamp (1 − margin ± 1e-3 … 1e-9) and past the bound (1 < |z| < 10);
* ‖s‖ below and above 1 (σ2), Ω inside and outside the dead zone, random ĉm;
* NaN and ±inf entries in the state, the inputs or the controller's state (the guards).
"""

from __future__ import annotations

import argparse

import numpy as np

N_JOINTS = 7
NX = 7 + N_JOINTS + 6 + N_JOINTS  # the plant state: base pose, joints, base twist, joint rates
JQ, JV = slice(7, 7 + N_JOINTS), slice(20, 20 + N_JOINTS)
KINDS = (
    "small",
    "large",
    "unit",
    "on_target",
    "near_eps0",
    "e2_zero",
    "near_clamp",
    "past_bound",
    "fast",
    "omega_out",
    "nonfinite",
)


def configs():
    """name -> (controller kind, params): the configurations whose laws are compared."""
    from ffsm.systems.baselines import ANFTSMCParams, FTSMCParams
    from ffsm.systems.params import PPCParams

    return {
        "proposed": ("proposed", PPCParams()),
        "proposed_margin1e-8": ("proposed", PPCParams(barrier_margin=1e-8)),
        "proposed_printed_ueq": ("proposed", PPCParams(ueq_with_N=False, omega_sigma2_from="Omega")),
        "afsmtc": ("proposed", PPCParams(ppc_term=False)),
        "no_compensator": ("proposed", PPCParams(compensator=False)),
        "ftsmc": ("ftsmc", FTSMCParams()),
        "ftsmc_abs_2ma_printed_u3": ("ftsmc", FTSMCParams(u2_form="abs_2ma", boundary_layer=0.0)),
        "anftsmc": ("anftsmc", ANFTSMCParams()),
        "anftsmc_uncapped": ("anftsmc", ANFTSMCParams(switch_gain_cap=None)),
    }


def controller(kind, params):
    from ffsm.systems.baselines import ANFTSMCController, FTSMCController
    from ffsm.systems.ppc_controller import FixedTimePPCController

    return {"proposed": FixedTimePPCController, "ftsmc": FTSMCController, "anftsmc": ANFTSMCController}[kind](params)


def _unit_quaternion(rng):
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def draw_inputs(rng: np.random.Generator, kind: str, margin: float, n_state: int):
    """One set of the law's inputs (x, q_d, qdot_d, qddot_d, rho, xc, delta_c) of ``kind``."""
    n = N_JOINTS
    x = np.zeros(NX)
    x[:4] = _unit_quaternion(rng)
    x[4:7] = rng.normal(size=3)
    x[JQ] = rng.uniform(-np.pi, np.pi, n)
    x[14:20] = rng.normal(scale=0.05, size=6)
    x[JV] = rng.normal(scale=0.2, size=n)
    e1 = rng.uniform(-0.3, 0.3, n) * 10.0 ** rng.uniform(-4, 0, n)
    e2 = rng.normal(scale=0.1, size=n)
    xc = np.zeros(n_state)
    if n_state:
        xc[:3] = rng.uniform(0, 5, 3) * (rng.random() < 0.8)
    if kind == "large":
        e1 = rng.uniform(-2.0, 2.0, n)
    elif kind == "near_eps0":
        e1 = rng.uniform(-1.0, 1.0, n) * 10.0 ** rng.uniform(-6, -2.5, n)
    elif kind == "e2_zero":
        e2[rng.random(n) < 0.6] = 0.0
    elif kind == "fast":
        e2 = rng.normal(scale=3.0, size=n)
    elif kind == "omega_out" and n_state > 3:
        xc[3:] = rng.normal(scale=0.1, size=n)
    q_d = x[JQ] - e1
    qdot_d = x[JV] - e2
    qddot_d = rng.normal(scale=0.5, size=n)
    if kind == "unit":  # ‖e1‖ = 1 exactly: one joint at ±1, the others on target
        q_d = x[JQ].copy()
        i = rng.integers(n)
        x[JQ.start + i], q_d[i] = rng.choice([-1.0, 1.0]), 0.0
    elif kind == "on_target":  # e1i = q − q_d = +0.0 (q_d = q) or −0.0 (−0.0 − 0.0)
        for i in np.flatnonzero(rng.random(n) < 0.6):
            if rng.random() < 0.5:
                q_d[i] = x[JQ.start + i]
            else:
                x[JQ.start + i], q_d[i] = -0.0, 0.0
    e1 = x[JQ] - q_d
    rho = np.where(e1 != 0.0, np.abs(e1) / rng.uniform(0.02, 0.98, n), 10.0 ** rng.uniform(-5, 0, n))
    if kind == "near_clamp":
        zc = (1.0 - margin) + rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-9, -3, n)
        rho = np.where(e1 != 0.0, np.abs(e1) / zc, rho)
    elif kind == "past_bound":
        rho = np.where(e1 != 0.0, np.abs(e1) / rng.uniform(1.0, 10.0, n), rho)
    delta_c = rng.normal(scale=0.5, size=n) * (rng.random(n) < 0.5)
    inputs = [x, q_d, qdot_d, qddot_d, rho, xc, delta_c]
    if kind == "nonfinite":
        which = rng.integers(len(inputs) - 1)  # never δc alone: it reaches no output
        target = inputs[which] if which != 5 or n_state else x  # FTSMC has no state
        target[rng.integers(len(target))] = rng.choice([np.nan, np.inf, -np.inf])
    return inputs


def evaluate(ctl, inputs):
    """The law (as the cache entry completes it) and the state derivative at ``inputs``."""
    x, q_d, qdot_d, qddot_d, rho, xc, delta_c = inputs
    args = (x, q_d, qdot_d, qddot_d, rho, xc)
    law = ctl._finish(ctl.compute(*args), args)
    out = {name: np.array(getattr(law, name), float).ravel() for name in ctl.log_layout}
    out["bound_crossed"] = np.array(law.bound_crossed, float)
    out["guarded"] = np.array([float(law.guarded)])
    if ctl._nx:
        with np.errstate(all="ignore"):
            out["xc_dot"] = np.asarray(ctl.state_derivative(law, xc, lambda: delta_c), float)
    return out


INPUT_NAMES = ("x", "q_d", "qdot_d", "qddot_d", "rho", "xc", "delta_c")


def make(n_states: int, seed: int = 20261218) -> dict[str, np.ndarray]:
    """Inputs and outputs of every configuration, ``n_states`` in all, as flat arrays
    named ``<config>/<input or output>`` (one row per state)."""
    rng = np.random.default_rng(seed)
    table = configs()
    per = n_states // len(table)
    data = {}
    for name, (kind, params) in table.items():
        ctl = controller(kind, params)
        margin = getattr(params, "barrier_margin", 1e-4)
        rows_in, rows_out = [], []
        for i in range(per):
            inputs = draw_inputs(rng, KINDS[i % len(KINDS)], margin, ctl._nx)
            with np.errstate(all="ignore"):
                rows_out.append(evaluate(ctl, [a.copy() for a in inputs]))
            rows_in.append(inputs)
        for j, key in enumerate(INPUT_NAMES):
            data[f"{name}/in/{key}"] = np.array([r[j] for r in rows_in])
        for key in rows_out[0]:
            data[f"{name}/out/{key}"] = np.array([r[key] for r in rows_out])
        data[f"{name}/kind"] = np.array([KINDS[i % len(KINDS)] for i in range(per)])
    return data


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--states", type=int, default=30000)
    ap.add_argument("--seed", type=int, default=20261218)
    a = ap.parse_args(argv)
    np.savez_compressed(a.out, **make(a.states, a.seed))
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
