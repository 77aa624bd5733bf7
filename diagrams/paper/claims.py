"""The claims of Section 4 and their verdicts, from finished runs (``runs.Run``).

A verdict is True (holds), False (does not hold) or None (inconclusive); ``verdict_word``
is how the report writes it. Adding a claim: a row in ``claims``.
"""

import numpy as np

from ffsm.diagrams.metrics import error_indices
from ffsm.diagrams.paper.runs import COMPARED, TIGHT
from ffsm.systems.params import PAPER_U_MAX


def _pct(fractions) -> str:
    return ", ".join(f"{100 * f:.1f} %" for f in fractions)


def bound_verdict(runs, key):
    """(crossed: True/False/None, text) from the scenario run and its tight twin; from the
    run alone (and saying so) when no twin was asked for."""
    a, b = runs.get(key), runs.get(key + TIGHT)
    if a is None or a.metrics is None:
        return None, "not run"
    ca = a.crossed()
    fa = a.metrics["first_violation_t"]
    if b is None:
        acc = f"at accuracy {a.metrics['simulator']['accuracy']:g} only (--check-accuracy repeats it 10x tighter)"
        if ca:
            excess = max(a.metrics["max_excess_rad"] or [0.0])
            return True, f"crossed {acc}, first at t = {fa:.4g} s; largest excess on the 1 ms log {excess:.3g} rad"
        if a.metrics["failure"] is not None:
            return None, f"held while it ran ({acc}), but the run stopped before the horizon"
        return False, f"held over the whole horizon {acc}"
    cb = None if b.metrics is None else b.crossed()
    if cb is None or ca != cb:
        return None, (
            f"at accuracy {a.metrics['simulator']['accuracy']:g}: {'crossed' if ca else 'held'}; "
            f"at 10x tighter: {'n/a' if cb is None else ('crossed' if cb else 'held')}"
        )
    complete = a.metrics["failure"] is None and (b.metrics["failure"] is None)
    if ca:
        fb = b.metrics["first_violation_t"]
        excess = max(a.metrics["max_excess_rad"] or [0.0])
        size = (
            f"; largest excess |e1i| − ρi on the 1 ms log {excess:.3g} rad"
            if excess > 0
            else "; on the 1 ms log never outside: the crossing lies between samples"
        )
        return True, f"crossed at both accuracies (first at t = {fa:.4g} s and {fb:.4g} s){size}"
    if not complete:
        return None, "held while it ran, but a run stopped before the horizon"
    return False, "held at both accuracies over the whole horizon"


def verdict_word(v):
    return {True: "**holds**", False: "**does not hold**", None: "**inconclusive**"}[v]


def window_indices(runs, keys):
    """IAE/ITAE/EC over the common simulated window of ``keys``."""
    usable = [runs[k] for k in keys if k in runs and runs[k].usable]
    if len(usable) < len(keys):
        return None, None
    T = min(float(r.logs["t"][-1]) for r in usable)
    out = {}
    for k, r in zip(keys, usable):
        m = r.logs["t"] <= T + 1e-12
        out[k] = error_indices(r.logs["t"][m], r.logs["e1"][m], r.logs["u"][m])
    return out, T


CLAIM_D = "(d) proposed has lower IAE and ITAE than FTSMC and ANFTSMC on every joint"
CLAIM_E = "(e) proposed uses the least EC"


def de_claims(P, F, A, prefix=""):
    """Claims (d) and (e) from per-joint indices (dicts with IAE, ITAE, EC: 7 values each) of
    the proposed controller P, FTSMC F and ANFTSMC A: (claim, verdict, evidence) rows."""
    P, F, A = ({m: np.asarray(d[m], float) for m in ("IAE", "ITAE", "EC")} for d in (P, F, A))
    worse = [
        f"{m} joint {i + 1}" for m in ("IAE", "ITAE") for i in range(7) if not (P[m][i] < F[m][i] and P[m][i] < A[m][i])
    ]
    worse_ec = [f"joint {i + 1}" for i in range(7) if not (P["EC"][i] < F["EC"][i] and P["EC"][i] < A["EC"][i])]
    return [
        (CLAIM_D, not worse, prefix + ("lower on all 14" if not worse else "not lower on: " + ", ".join(worse))),
        (
            CLAIM_E,
            not worse_ec,
            prefix + ("least on every joint" if not worse_ec else "not least on: " + ", ".join(worse_ec)),
        ),
    ]


def claims(runs):
    rows = []
    for key, label in (("healthy-proposed", "healthy"), ("saturated-proposed", "saturated")):
        crossed, text = bound_verdict(runs, key)
        v = None if crossed is None else (not crossed)
        rows.append((f"(a) proposed: |e1i| < ρi(t) at all times, {label}", v, f"{key}: {text}"))
    crossed, text = bound_verdict(runs, "healthy-afsmtc")
    rows.append(("(b) AFSMTC crosses the bound", crossed, f"healthy-afsmtc: {text}"))
    crossed, text = bound_verdict(runs, "saturated-no-compensator")
    rows.append(
        (
            "(c) without the compensator the bound is crossed under saturation",
            crossed,
            f"saturated-no-compensator: {text}",
        )
    )
    keys = [k for _, k in COMPARED]
    idx, T = window_indices(runs, keys)
    if idx is None:
        rows += [(CLAIM_D, None, "runs missing"), (CLAIM_E, None, "runs missing")]
    else:
        rows += de_claims(*(idx[k] for k in keys), f"over the common window 0-{T:.4g} s; ")
    r = runs.get("saturated-proposed")
    if r is None or r.metrics is None:
        rows.append(("(f) torque commands feasible", None, "not run"))
    else:
        m = r.metrics
        peak = np.array(m["peak_abs_u_c_any_step"])
        over = [f"J{i + 1} {peak[i]:.3g} > {PAPER_U_MAX[i]:g}" for i in range(7) if peak[i] > PAPER_U_MAX[i]]
        frac = _pct(m["saturated_fraction"])
        rows.append(
            (
                "(f) torque commands feasible (peak |u_c| ≤ u_max)",
                not over,
                "saturated-proposed, peak |u_c| over every accepted step: "
                + (", ".join(over) if over else "within limits")
                + f"; 1 ms log peak {np.round(m['peak_abs_u_c'], 3).tolist()} N·m; time saturated per joint: {frac}",
            )
        )
    return rows
