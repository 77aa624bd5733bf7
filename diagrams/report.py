"""``ffsm reproduce``: every Section-4 scenario, then ``report.md`` and ``report.html``.

Runs each shipped scenario at its own accuracy; with ``check_accuracy`` (``--check-accuracy``)
again at 10× tighter accuracy, and a bound verdict then stands only when the two agree (else
it is marked inconclusive). Without it each verdict rests on one accuracy and says so. Adds the
"half-peak" saturated scenarios when the paper's limits never bind in the 1 ms log
(u_max,i = ½ × peak |u_c,i| of the healthy proposed run, a rule fixed in advance), draws
figures in the manner of Figs. 5-13, sets Tables 4-6 beside the paper's numbers, and marks
each claim of Section 4 holds / does not hold / inconclusive.
"""

import datetime as _dt
import html
import sys
from pathlib import Path

import numpy as np

from ffsm.diagrams.metrics import error_indices
from ffsm.diagrams.runner import tighter
from ffsm.diagrams.scenario import load_scenario
from ffsm.diagrams.simulate import check_writable
from ffsm.systems.params import PAPER_U_MAX, ParameterError, positive
from ffsm.systems.sliding_surface import remark2_T1, remark2_T2, settling_time_bound

SECTION4 = ["healthy-proposed", "healthy-afsmtc", "saturated-proposed", "saturated-no-compensator",
            "saturated-ftsmc", "saturated-anftsmc"]
#: Section-4 scenario -> its half-peak twin (shipped files, limits frozen: diagrams/halfpeak.py)
HALF_PEAK = {"saturated-proposed": "halfpeak-proposed", "saturated-no-compensator": "halfpeak-no-compensator",
             "saturated-ftsmc": "halfpeak-ftsmc", "saturated-anftsmc": "halfpeak-anftsmc"}
TIGHT = "@tight"
#: The other reading of each baseline choice that decides a claim (issue 14): run beside the
#: shipped scenario, and the report gives Tables 4-6 and claims (d), (e) under both.
ALTERNATIVES = {
    "saturated-ftsmc-u2-abs": ("saturated-ftsmc", {"controller.ftsmc.u2_form": "abs_2ma"}),
    "saturated-ftsmc-unit-vector": ("saturated-ftsmc", {"controller.ftsmc.boundary_layer": "0.0"}),
}
#: Beyond the paper: a controller of the extension point (controller.kind by name) in the same
#: loop, reported beside the proposed one and in no claim.
BEYOND = ["saturated-computed-torque"]
#: Runs the report links a 3-D replay of (``ffsm replay``, written into the run's folder).
REPLAYED = ["healthy-proposed", "saturated-proposed"]
#: Measured wall time (s) of each run of the reproduction and of its tight twin
#: (--check-accuracy), two at a time on this 2-core machine (the check run of the committed
#: diagrams/studies/results/reproduce-check-report.md): the queue runs the slowest first, so
#: that few workers do not end on a long run, and the progress line's time left weighs the
#: runs by it. (The printed-s/‖s‖ FTSMC reading's tight twin stalls at 0.87 s.)
EXPECTED_S = {
    "saturated-ftsmc-unit-vector": 63, "halfpeak-anftsmc": 60, "halfpeak-no-compensator": 37,
    "halfpeak-proposed": 36, "healthy-proposed": 29, "saturated-proposed": 28, "saturated-no-compensator": 27,
    "halfpeak-ftsmc": 8, "healthy-afsmtc": 5, "saturated-anftsmc": 5, "saturated-ftsmc-u2-abs": 5,
    "saturated-ftsmc": 4, "saturated-computed-torque": 3,
    "halfpeak-anftsmc@tight": 68, "halfpeak-no-compensator@tight": 43, "halfpeak-proposed@tight": 43,
    "healthy-proposed@tight": 37, "saturated-no-compensator@tight": 37, "saturated-proposed@tight": 36,
    "saturated-ftsmc-unit-vector@tight": 15, "halfpeak-ftsmc@tight": 14, "saturated-ftsmc@tight": 9,
    "saturated-anftsmc@tight": 8, "healthy-afsmtc@tight": 6, "saturated-ftsmc-u2-abs@tight": 6,
    "saturated-computed-torque@tight": 5}
UNMEASURED_S = 10   # a run without a measurement (none of the shipped ones)


#: The proposed-controller runs that read the barrier treatment (``barrier_margin``).
TREATED = ["healthy-proposed", "saturated-proposed", "saturated-no-compensator", "halfpeak-proposed",
           "halfpeak-no-compensator"]
TREATMENT_KEY = "controller.proposed.barrier_margin"

# Tables 4-6 of the paper (Table 6 is titled EC; its rows say ITAE).
PAPER = {
    "IAE": {"proposed": [44.6329, 18.7291, 35.7641, 46.7035, 20.7131, 46.0976, 23.8957],
            "ftsmc": [59.8012, 27.4211, 39.0169, 72.8579, 45.1611, 66.0547, 40.8324],
            "anftsmc": [61.2166, 28.3564, 39.6325, 73.2816, 35.2228, 65.6735, 33.5227]},
    "ITAE": {"proposed": [17.3168, 4.6532, 12.6477, 15.6069, 5.6454, 15.5378, 5.5794],
             "ftsmc": [32.2647, 9.6328, 14.6702, 34.4396, 23.233, 30.2576, 15.2854],
             "anftsmc": [36.1364, 11.9463, 16.5088, 39.6196, 12.2935, 31.1518, 10.6605]},
    "EC": {"proposed": [845770, 211200, 82180, 17180, 48370, 11290, 660],
           "ftsmc": [4153800, 1400400, 713900, 302300, 291900, 66700, 4500],
           "anftsmc": [901320, 283810, 127840, 37020, 59980, 13730, 800]},
}
COMPARED = [("proposed", "saturated-proposed"), ("ftsmc", "saturated-ftsmc"), ("anftsmc", "saturated-anftsmc")]


class Run:
    """One finished run of the reproduction, read back from its folder."""

    def __init__(self, outcome):
        self.key = outcome.key
        self.outcome = outcome
        self.metrics = outcome.metrics
        log = Path(outcome.out) / "log.npz"
        self.logs = dict(np.load(log)) if log.exists() else None

    @property
    def usable(self):
        return self.metrics is not None and self.logs is not None and len(self.logs["t"]) > 1

    def crossed(self):
        if self.metrics is None or self.metrics["bound_held"] is None:
            return None
        return not self.metrics["bound_held"]

    def status(self):
        if self.metrics is None:
            return f"no result ({self.outcome.error or f'exit {self.outcome.exit_code}'})"
        f = self.metrics["failure"]
        return "complete" if f is None else f"stopped at t = {f['t']:.4g} s: {f['cause']}"


def reproduction_runs(overrides: dict, check_accuracy: bool) -> list[tuple[str, str, dict]]:
    """(key, scenario, overrides) of every run of the reproduction: the Section-4 scenarios,
    the half-peak ones, the alternative baseline readings, and with ``check_accuracy`` each
    again at 10x tighter accuracy. Bad names or overrides raise ParameterError here."""
    runs = [(name, name, dict(overrides)) for name in [*SECTION4, *HALF_PEAK.values()]]
    runs += [(key, scen, {**over, **overrides}) for key, (scen, over) in ALTERNATIVES.items()]
    runs += [(name, name, dict(overrides)) for name in BEYOND]
    if check_accuracy:
        runs += [(key + TIGHT, scen, tighter(over, load_scenario(scen, over).simulator_config.accuracy))
                 for key, scen, over in list(runs)]
    return runs


def reproduce(out: Path, jobs: int | None = None, horizon: float | None = None,
              check_accuracy: bool = False, overrides: dict | None = None, run_plots: bool = True,
              study: Path | None = None, scheduler: str | None = None, client=None,
              only: list[str] | None = None, figures: bool = True) -> int:
    """Runs the whole reproduction on the sweep engine (a Dask LocalCluster of ``jobs``
    workers, or ``scheduler``) and writes report.md/.html. Returns 0 when every run reached
    its horizon, 3 when one failed, 130 when interrupted."""
    from ffsm.diagrams.engine import Task, run_tasks

    out = Path(out)
    check_writable(out)
    base = dict(overrides or {})
    if horizon is not None:
        positive("--horizon", horizon)
        base["horizon"] = repr(float(horizon))
    treatment = load_treatment_study(study) if study is not None else None
    plan = reproduction_runs(base, check_accuracy)
    if only:
        known = [k for k, _, _ in plan if TIGHT not in k]
        for name in only:
            if name not in known:
                raise ParameterError("--only", f"must name runs of the reproduction: {', '.join(known)}", name)
        plan = [p for p in plan if p[0].replace(TIGHT, "") in only]
    runs_dir = out / "runs"
    tasks = []
    for key, scen, over in plan:
        scenario = load_scenario(scen, over)
        scenario.name = key.replace(TIGHT, "-tight")
        tasks.append(Task(key, scenario.to_yaml(), runs_dir / key.replace(TIGHT, "-tight"), log=True,
                          plots=run_plots and TIGHT not in key, cost=EXPECTED_S.get(key, UNMEASURED_S)))
    tasks.sort(key=lambda t: -t.cost)   # longest first (stable: equal costs in plan order)
    accuracies = "2 accuracies" if check_accuracy else "their own accuracy (--check-accuracy adds 10x tighter)"
    print(f"ffsm reproduce: {len(plan)} runs at {accuracies} -> {out}", flush=True)
    outcomes, interrupted = run_tasks(tasks, client=client, workers=jobs, scheduler=scheduler, resume=False,
                                      label="ffsm reproduce")
    canon = [k for k, _, _ in plan]
    runs = {o.key: Run(o) for o in sorted(outcomes, key=lambda o: canon.index(o.key))}
    if interrupted:
        print("ffsm reproduce: interrupted; no report written", flush=True)
        return 130
    drawn = make_figures(runs, out / "figures") if figures else None
    replays = write_replays(runs)
    md = write_markdown(runs, drawn, horizon, check_accuracy, treatment, replays)
    _atomic_write(out / "report.md", md)
    _atomic_write(out / "report.html", markdown_to_html(md, title="ffsm: reproduction of Section 4"))
    print(f"wrote {out / 'report.md'} and {out / 'report.html'}")
    return 3 if any(o.failed for o in outcomes) else 0


def write_replays(runs) -> dict:
    """``replay.html`` in the folder of each REPLAYED run that has a log; key -> path
    relative to the report."""
    from ffsm.diagrams.replay import replay
    done = {}
    for key in REPLAYED:
        if key in runs and runs[key].usable:
            try:
                path = replay(runs[key].outcome.out)
            except Exception as err:  # the report matters more than its replays
                print(f"ffsm reproduce: warning: no replay of {key} ({type(err).__name__}: "
                      f"{' '.join(str(err).split())[:200]})", file=sys.stderr)
                continue
            done[key] = f"runs/{Path(runs[key].outcome.out).name}/{path.name}"
    return done


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    tmp.replace(path)


# ------------------------------------------------------------------------ figures

def make_figures(runs, folder: Path) -> dict:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    figs = {}

    def grid_errors(keys, labels, fname, title):
        usable = [(k, l) for k, l in zip(keys, labels) if k in runs and runs[k].usable]
        if not usable:
            return
        fig, axes = plt.subplots(7, len(usable), figsize=(4.2 * len(usable), 13), sharex=True, squeeze=False)
        for c, (k, label) in enumerate(usable):
            L = runs[k].logs
            for i in range(7):
                ax = axes[i, c]
                ax.semilogy(L["t"], np.abs(L["e1"][:, i]) + 1e-16, lw=0.8)
                ax.semilogy(L["t"], L["rho"][:, i], "k--", lw=0.7)
                if c == 0:
                    ax.set_ylabel(f"|e1{i + 1}| (rad)")
            axes[0, c].set_title(label)
            axes[-1, c].set_xlabel("t (s)")
        fig.suptitle(title)
        figs[fname] = _save(fig, folder / fname)

    def overlay(keys, labels, signal, fname, title, ylabel, limits=None, log=False):
        usable = [(k, l) for k, l in zip(keys, labels) if k in runs and runs[k].usable]
        if not usable:
            return
        fig, axes = plt.subplots(7, 1, figsize=(9, 13), sharex=True)
        for k, label in usable:
            L = runs[k].logs
            y = signal(L)
            for i in range(7):
                if log:
                    axes[i].semilogy(L["t"], np.abs(y[:, i]) + 1e-16, lw=0.8, label=label)
                else:
                    axes[i].plot(L["t"], y[:, i], lw=0.8, label=label)
        for i in range(7):
            axes[i].set_ylabel(f"{ylabel}{i + 1}")
            if limits is not None:
                axes[i].axhline(limits[i], color="r", ls=":", lw=0.7)
                axes[i].axhline(-limits[i], color="r", ls=":", lw=0.7)
        if log:  # ρ(t) from the longest run (a stopped run ends early)
            L = max((runs[k].logs for k, _ in usable), key=lambda lg: lg["t"][-1])
            for i in range(7):
                axes[i].semilogy(L["t"], L["rho"][:, i], "k--", lw=0.7, label="ρ(t)")
        axes[0].legend(fontsize=7, ncol=4)
        axes[-1].set_xlabel("t (s)")
        fig.suptitle(title)
        figs[fname] = _save(fig, folder / fname)

    e2 = lambda L: L["x"][:, 20:27] - L["dqd"]  # noqa: E731
    grid_errors(["healthy-afsmtc", "healthy-proposed"], ["AFSMTC (Fig. 5)", "proposed (Fig. 6)"],
                "fig05_06_position_errors.png", "Healthy actuators: |e1| and ρ(t)")
    overlay(["healthy-afsmtc", "healthy-proposed"], ["AFSMTC", "proposed"], e2, "fig07_velocity_errors.png",
            "Healthy actuators: velocity errors (Fig. 7)", "e2")
    overlay(["healthy-afsmtc", "healthy-proposed"], ["AFSMTC", "proposed"], lambda L: L["u"],
            "fig08_torques.png", "Healthy actuators: torques (Fig. 8)", "u")
    grid_errors(["saturated-no-compensator", "saturated-proposed"], ["without compensator (Fig. 9)",
                "with compensator (Fig. 10)"], "fig09_10_saturation_compensator.png",
                "Paper torque limits: |e1| and ρ(t)")
    overlay(["saturated-no-compensator", "saturated-proposed"], ["without compensator", "with compensator"],
            lambda L: L["u"], "fig09_10_torques.png", "Paper torque limits: applied torques", "u",
            limits=PAPER_U_MAX)
    if "saturated-proposed" in runs and runs["saturated-proposed"].usable:
        overlay(["saturated-proposed"], ["Ω"], lambda L: L["Omega"], "fig10_omega.png",
                "Auxiliary variable Ω (from Ω(0) = 0 it stays 0; see the notes)", "Ω")
    keys = ["saturated-proposed", "saturated-ftsmc", "saturated-anftsmc"]
    labels = ["proposed", "FTSMC", "ANFTSMC"]
    overlay(keys, labels, lambda L: L["e1"], "fig11_position_errors.png", "Three controllers: |e1| (Fig. 11)",
            "|e1", log=True)
    overlay(keys, labels, e2, "fig12_velocity_errors.png", "Three controllers: velocity errors (Fig. 12)", "e2")
    overlay(keys, labels, lambda L: L["u"], "fig13_torques.png", "Three controllers: torques (Fig. 13)", "u",
            limits=PAPER_U_MAX)
    hp = [HALF_PEAK[k] for k in HALF_PEAK]
    if any(k in runs for k in hp):
        grid_errors(hp, ["proposed", "no compensator", "FTSMC", "ANFTSMC"], "halfpeak_position_errors.png",
                    "Half-peak torque limits: |e1| and ρ(t)")
    return figs


def _save(fig, path):
    from ffsm.diagrams.plots import fixed_margins
    fixed_margins(fig, bottom=0.6, top=0.85)
    fig.savefig(path, dpi=100)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path.name


# ------------------------------------------------------------------------ claims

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
        return None, (f"at accuracy {a.metrics['simulator']['accuracy']:g}: {'crossed' if ca else 'held'}; "
                      f"at 10x tighter: {'n/a' if cb is None else ('crossed' if cb else 'held')}")
    complete = a.metrics["failure"] is None and (b.metrics["failure"] is None)
    if ca:
        fb = b.metrics["first_violation_t"]
        excess = max(a.metrics["max_excess_rad"] or [0.0])
        size = (f"; largest excess |e1i| − ρi on the 1 ms log {excess:.3g} rad" if excess > 0
                else "; on the 1 ms log never outside: the crossing lies between samples")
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
    worse = [f"{m} joint {i + 1}" for m in ("IAE", "ITAE") for i in range(7)
             if not (P[m][i] < F[m][i] and P[m][i] < A[m][i])]
    worse_ec = [f"joint {i + 1}" for i in range(7) if not (P["EC"][i] < F["EC"][i] and P["EC"][i] < A["EC"][i])]
    return [(CLAIM_D, not worse, prefix + ("lower on all 14" if not worse else "not lower on: " + ", ".join(worse))),
            (CLAIM_E, not worse_ec, prefix + ("least on every joint" if not worse_ec
                                              else "not least on: " + ", ".join(worse_ec)))]


def claims(runs):
    rows = []
    for key, label in (("healthy-proposed", "healthy"), ("saturated-proposed", "saturated")):
        crossed, text = bound_verdict(runs, key)
        v = None if crossed is None else (not crossed)
        rows.append((f"(a) proposed: |e1i| < ρi(t) at all times, {label}", v, f"{key}: {text}"))
    crossed, text = bound_verdict(runs, "healthy-afsmtc")
    rows.append(("(b) AFSMTC crosses the bound", crossed, f"healthy-afsmtc: {text}"))
    crossed, text = bound_verdict(runs, "saturated-no-compensator")
    rows.append(("(c) without the compensator the bound is crossed under saturation", crossed,
                 f"saturated-no-compensator: {text}"))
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
        rows.append(("(f) torque commands feasible (peak |u_c| ≤ u_max)", not over,
                     "saturated-proposed, peak |u_c| over every accepted step: "
                     + (", ".join(over) if over else "within limits")
                     + f"; 1 ms log peak {np.round(m['peak_abs_u_c'], 3).tolist()} N·m; time saturated per joint: {frac}"))
    return rows


def beyond_the_paper(runs) -> list[str]:
    """Markdown: each BEYOND run's indices (1 ms sums) beside the saturated proposed run's."""
    L = []
    for key in BEYOND:
        idx, T = window_indices(runs, ["saturated-proposed", key])
        if idx is None:
            continue
        r, p = runs[key].metrics, runs["saturated-proposed"].metrics
        if not L:
            L += ["## Beyond the paper: another controller in the same loop", "",
                  "Not in the paper and in no claim: a controller named by `controller.kind` through the extension "
                  "point (README, *Your own controller*), under the same limits, disturbance and trajectory.", ""]
        verdict = lambda m: ("held" if m["bound_held"] else "not judged (nothing logged)" if m["bound_held"] is None  # noqa: E731
                             else f"crossed at t = {m['first_violation_t']:.4g} s")
        L += [f"`{key}` ({r['controller']}, {runs[key].status()}): bound {verdict(r)}, max |z| "
              f"{max(r['max_abs_z']):.4g}, final |e1| max {max(r['final_abs_e1']):.3g} rad; saturated-proposed: bound "
              f"{verdict(p)}, max |z| {max(p['max_abs_z']):.4g}, final |e1| max {max(p['final_abs_e1']):.3g} rad. "
              f"Window 0-{T:.4g} s, 1 ms sums:", "",
              "| joint | IAE proposed | IAE " + key + " | ITAE proposed | ITAE " + key + " | EC proposed | EC " + key
              + " |", "|---|---|---|---|---|---|---|"]
        for i in range(7):
            cells = [f"{idx[k][m + '_sum1ms'][i]:.4g}" for m in ("IAE", "ITAE", "EC")
                     for k in ("saturated-proposed", key)]
            L.append(f"| {i + 1} | " + " | ".join(cells) + " |")
        L.append("")
    return L


def alternative_readings(runs) -> list[str]:
    """Markdown: Tables 4-6 (1 ms sums) and claims (d), (e) with FTSMC under each reading."""
    base = [k for _, k in COMPARED]
    variants = [("shipped reading", "saturated-ftsmc")] + [(f"`{k}`", k) for k in ALTERNATIVES]
    variants = [(label, k) for label, k in variants if k in runs and runs[k].usable]
    if len(variants) < 2:
        return []
    L = ["## FTSMC readings: which verdicts depend on them", ""]
    for key, (scen, over) in ALTERNATIVES.items():
        L.append(f"- `{key}`: {scen} with " + ", ".join(f"`{k} = {v}`" for k, v in over.items()))
    L += ["", "| FTSMC run | IAE (1 ms sums) | ITAE (1 ms sums) | EC (1 ms sums) | (d) | (e) |",
          "|---|---|---|---|---|---|"]
    verdicts = {}
    for label, k in variants:
        keys = [base[0], k, base[2]]
        idx, T = window_indices(runs, keys)
        if idx is None:
            continue
        (_, vd, ed), (_, ve, ee) = de_claims(*(idx[x] for x in keys))
        verdicts[k] = (vd, ve)
        F = idx[k]
        L.append(f"| {label} (0-{T:.4g} s) | {np.round(F['IAE_sum1ms'], 1).tolist()} | "
                 f"{np.round(F['ITAE_sum1ms'], 1).tolist()} | "
                 f"{np.round(F['EC_sum1ms'], 0).tolist()} | {verdict_word(vd)}: {_cell(ed)} | "
                 f"{verdict_word(ve)}: {_cell(ee)} |")
    L.append("")
    for i, claim in enumerate(("(d)", "(e)")):
        vs = {v[i] for v in verdicts.values()}
        L.append(f"- {claim}: " + ("the same under every reading." if len(vs) == 1 else
                                   "**depends on the FTSMC reading** (reported as depending on it)."))
    L.append("")
    return L


def load_treatment_study(folder):
    """The summary of the barrier-treatment study (``ffsm sweep barrier-margin``): its
    summary.parquet, or summary.csv (what the shipped results in diagrams/studies/results keep)."""
    import pandas as pd
    folder = Path(folder)
    if (folder / "summary.parquet").is_file():
        df = pd.read_parquet(folder / "summary.parquet")
    elif (folder / "summary.csv").is_file():
        df = pd.read_csv(folder / "summary.csv")
    else:
        raise ParameterError("--study", "must be the output folder of `ffsm sweep barrier-margin` "
                             "(no summary.parquet or summary.csv there)", str(folder))
    if TREATMENT_KEY not in df.columns:
        raise ParameterError("--study", f"its summary has no column {TREATMENT_KEY}: not the treatment study",
                             str(folder))
    return df


def _joint(row, name):
    vals = [row.get(f"{name}_j{i + 1}") for i in range(7)]
    return None if any(v is None or (isinstance(v, float) and np.isnan(v)) for v in vals) else np.array(vals, float)


def treatment_claims(df, runs) -> list[tuple[str, dict, str]]:
    """Per claim that reads the treatment: {margin: verdict} and a word on whether it depends
    on it. Verdicts are None where the run that decides it did not reach its horizon."""
    margins = sorted(df[TREATMENT_KEY].dropna().unique(), reverse=True)
    rows = {v: {m: r for m, r in zip(sub[TREATMENT_KEY], sub.to_dict("records"))}
            for v, sub in df.groupby("variant")}
    base = {}
    for key in ("saturated-ftsmc", "saturated-anftsmc"):
        r = runs.get(key)
        if r is not None and r.metrics is not None and r.metrics["failure"] is None:
            base[key] = {m: r.metrics[m + "_sum1ms"] for m in ("IAE", "ITAE", "EC")}

    def complete(r):
        return r is not None and r.get("status") == "ok"

    out = []

    def add(claim, fn, needs):
        verdicts = {}
        for m in margins:
            r = rows.get(needs, {}).get(m)
            verdicts[m] = fn(r) if complete(r) else None
        decided = {v for v in verdicts.values() if v is not None}
        word = ("holds at every value that completes" if decided == {True} else
                "does not hold at any value that completes" if decided == {False} else
                "**depends on the treatment**" if len(decided) == 2 else "no run completed")
        out.append((claim, verdicts, word))

    add("(a) proposed keeps |e1i| < ρi, healthy", lambda r: bool(r["bound_held"]), "healthy-proposed")
    add("(a) proposed keeps |e1i| < ρi, saturated", lambda r: bool(r["bound_held"]), "saturated-proposed")
    add("(c) without the compensator the bound is crossed", lambda r: not bool(r["bound_held"]),
        "saturated-no-compensator")

    def de(i):
        def fn(r):
            if len(base) < 2:
                return None
            P = {m: _joint(r, m + "_sum1ms") for m in ("IAE", "ITAE", "EC")}
            if any(v is None for v in P.values()):
                return None
            return de_claims(P, base["saturated-ftsmc"], base["saturated-anftsmc"])[i][1]
        return fn
    add("(d) lower IAE and ITAE than FTSMC and ANFTSMC, every joint (0-10 s)", de(0), "saturated-proposed")
    add("(e) least EC (0-10 s)", de(1), "saturated-proposed")

    def feasible(r):
        peak = _joint(r, "peak_abs_u_c_any_step")
        return None if peak is None else bool(np.all(peak <= np.array(PAPER_U_MAX)))
    add("(f) torque commands feasible (peak |u_c| over steps ≤ u_max)", feasible, "saturated-proposed")
    return out


def treatment_section(df, runs) -> list[str]:
    margins = sorted(df[TREATMENT_KEY].dropna().unique(), reverse=True)
    L = ["## The barrier treatment: what the conclusions do as it varies", "",
         "From the treatment study (`ffsm sweep barrier-margin`): every run that reads `barrier_margin`, at each "
         "value. Past |z| = 1 − margin the tan barrier is held at its value there (sign of z kept). A run that "
         "stops (stall guard) is reported as such, and a verdict is given only where its run completed.", "",
         "| run | margin | status | reaches (s) | bound held | first crossing (s) | max \\|z\\| log / steps | "
         "max excess (rad) | time outside (s) | IAE / ITAE / EC (1 ms sums, max over joints) | saturated (max) | "
         "peak \\|u_c\\| steps / \\|u\\| (max, N·m) | steps | wall (s) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for variant in TREATED:
        sub = df[df["variant"] == variant].sort_values(TREATMENT_KEY, ascending=False)
        for r in sub.to_dict("records"):
            def g(k, d=3):
                v = r.get(k)
                return "—" if v is None or (isinstance(v, float) and np.isnan(v)) else f"{v:.{d}g}"
            status = r["status"] if r["status"] == "ok" else f"{r['status']}: {str(r.get('cause'))[:60]}"
            L.append(f"| {variant} | {r[TREATMENT_KEY]:g} | {_cell(status)} | {g('t_end_s', 4)} | "
                     f"{r.get('bound_held')} | {g('first_violation_t', 4)} | {g('max_abs_z_max')} / "
                     f"{g('max_abs_z_any_step')} | {g('max_excess_rad_max')} | {g('time_outside_s')} | "
                     f"{g('IAE_sum1ms_max')} / {g('ITAE_sum1ms_max')} / {g('EC_sum1ms_max')} | "
                     f"{g('saturated_fraction_max', 2)} | {g('peak_abs_u_c_any_step_max')} / {g('peak_abs_u_max')} | "
                     f"{g('simulator.steps', 6)} | {g('wall_time_s')} |")
    L += ["", "| claim | " + " | ".join(f"margin {m:g}" for m in margins) + " | across the treatment |",
          "|---|" + "---|" * len(margins) + "---|"]
    for claim, verdicts, word in treatment_claims(df, runs):
        cells = ["—" if verdicts[m] is None else ("holds" if verdicts[m] else "does not hold") for m in margins]
        L.append(f"| {_cell(claim)} | " + " | ".join(cells) + f" | {word} |")
    L += ["", "— : the run deciding the claim did not reach its horizon at that value.", ""]
    return L


# ------------------------------------------------------------------------ markdown

def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _pct(fractions) -> str:
    return ", ".join(f"{100 * f:.1f} %" for f in fractions)


def _fmt(v, digits=4):
    return "—" if v is None else f"{v:.{digits}g}"


def write_markdown(runs, figures, horizon, check_accuracy=True, treatment=None, replays=None) -> str:
    from importlib.metadata import version
    from ffsm.systems.params import SurfaceParams
    sp = SurfaceParams()
    L = []
    add = L.append
    add("# ffsm: reproduction of Section 4 (Yan, Cui and Han)")
    add("")
    add(f"Generated {_dt.datetime.now().isoformat(timespec='seconds')} with drake {version('drake')}, "
        f"Python {sys.version.split()[0]}. Horizon: {horizon if horizon else 'each scenario (10 s)'}.")
    add("")
    add("What the simulation shows is reported as it is: where it contradicts the paper, that is a finding.")
    add("")
    add("## Runs")
    add("")
    add("| run | status | wall (s) | steps | bound held | first crossing (s) | max \\|z\\| (1 ms log) | max \\|z\\| (any step) |")
    add("|---|---|---|---|---|---|---|---|")
    for key, r in runs.items():
        m = r.metrics
        if m is None:
            add(f"| {key} | {r.status()} | {r.done.wall_s:.1f} | — | — | — | — | — |")
            continue
        add(f"| {key} | {r.status()} | {m['wall_time_s']:.1f} | {m['simulator']['steps']} | {m['bound_held']} | "
            f"{_fmt(m['first_violation_t'])} | {_fmt(max(m['max_abs_z']), 7)} | {_fmt(m['max_abs_z_any_step'], 7)} |")
    add("")
    if check_accuracy:
        add(f"`{TIGHT}` runs repeat a scenario at 10× tighter integrator accuracy. A claim about the bound is decided "
            "only when both agree (after ~4 s the bound is ~1e-5 rad, comparable to integration error).")
    else:
        add("Each run is at its scenario's accuracy only; `ffsm reproduce --check-accuracy` repeats every run at 10× "
            "tighter accuracy and decides a bound claim only when both agree (after ~4 s the bound is ~1e-5 rad, "
            "comparable to integration error).")
    add("")
    add("## Claims of Section 4")
    add("")
    add("| claim | verdict | evidence |")
    add("|---|---|---|")
    for claim, v, evidence in claims(runs):
        add(f"| {_cell(claim)} | {verdict_word(v)} | {_cell(evidence)} |")
    add("")
    add("## Saturation: do the paper's limits bind?")
    add("")
    h = runs.get("healthy-proposed")
    if h is not None and h.metrics is not None:
        add(f"Healthy proposed run, peak |u_c| on the 1 ms log: {np.round(h.metrics['peak_abs_u_c'], 3).tolist()} N·m; "
            f"over every accepted integrator step: {np.round(h.metrics['peak_abs_u_c_any_step'], 1).tolist()} N·m; "
            f"paper limits {PAPER_U_MAX} N·m.")
        add("")
    hp = runs.get("halfpeak-proposed")
    if hp is not None and hp.metrics is not None:
        add("On the 1 ms log the paper's limits are never reached, so half-peak scenarios are run too, with limits "
            "from a rule fixed before their outcome was seen (diagrams/halfpeak.py): u_max,i = ½ × peak |u_c,i| of "
            "the healthy proposed run on its 1 ms log, computed once (healthy-proposed at barrier_margin 1e-6, the "
            "tightest value of the treatment study; scenarios/halfpeak-provenance.json) and frozen in the "
            f"halfpeak-*.yaml files: u_max = {hp.metrics['u_max']} N·m. Every half-peak run at accuracy 1e-6.")
        add("")
        add("| half-peak run | status | bound verdict | saturated fraction per joint |")
        add("|---|---|---|---|")
        for key in HALF_PEAK.values():
            r = runs.get(key)
            if r is None or r.metrics is None:
                continue
            crossed, text = bound_verdict(runs, key)
            add(f"| {key} | {_cell(r.status())} | {_cell(text)} | {_pct(r.metrics['saturated_fraction'])} |")
        add("")
    add("## Tables 4-6: IAE, ITAE, EC")
    add("")
    add("The paper defines each index as a mean over the N samples, (1/N) Σ |e1i(j)|; its numbers cannot be means "
        "(|e1i| ≤ 0.15 rad). They fit sums over 1 ms samples, i.e. the integral ∫|e1i|dt divided by 1 ms, for IAE and "
        "ITAE. They cannot fit EC: with |u1| ≤ 60 N·m over 10 s, ∫|u1|dt ≤ 600 N·m·s, i.e. at most 600,000 as a 1 ms "
        "sum, yet Table 6 lists 845,770 (proposed) and 4,153,800 (FTSMC). Below: the paper's number, ours as a 1 ms sum "
        "(integral / 1 ms), and ours as the paper's literal mean.")
    add("")
    idx, T = window_indices(runs, [k for _, k in COMPARED])
    if idx is None:
        add("(a comparison run is missing)")
    else:
        add(f"Window: 0-{T:.4g} s (the common simulated time of the three saturated runs).")
        add("")
        for metric in ("IAE", "ITAE", "EC"):
            add(f"### {metric}")
            add("")
            add("| joint | " + " | ".join(f"{c} paper | {c} ours (1 ms sum) | {c} ours (mean)" for c, _ in COMPARED) + " |")
            add("|---" * (1 + 3 * len(COMPARED)) + "|")
            for i in range(7):
                cells = []
                for c, k in COMPARED:
                    cells += [f"{PAPER[metric][c][i]:.6g}", f"{idx[k][metric + '_sum1ms'][i]:.6g}",
                              f"{idx[k][metric + '_paper'][i]:.4g}"]
                add(f"| {i + 1} | " + " | ".join(cells) + " |")
            add("")
    alt = alternative_readings(runs)
    if alt:
        L.extend(alt)
    L.extend(beyond_the_paper(runs))
    if treatment is not None:
        L.extend(treatment_section(treatment, runs))
    add("## Settling-time bounds (Table 2 gains)")
    add("")
    add(f"- eq. (16): T_s ≤ {settling_time_bound(sp):.4f} s")
    add(f"- Remark 2: T1 = {remark2_T1(sp):.4f} s (Huang et al.), T2 = {remark2_T2(sp):.4f} s (Ni et al.); "
        "T_s < T2 < T1 as the paper states.")
    add("- Lemma 4's proof splits each joint's integral at |e1i| = 1 while σ1 switches on ‖e1‖, so the bound does not "
        "cover every multi-joint start: all e1i(0) = 1 with K1 = 1, K2 = 0.01, s_m = 0.01 takes longer than its bound "
        "(tests/systems/test_sliding_surface.py). With Table 2's gains the tested starts settle within T_s.")
    add("")
    add("## Reading choices and errata that affect results")
    add("")
    for item in READING_CHOICES:
        add(f"- {item}")
    add("")
    if replays:
        add("## 3-D replays")
        add("")
        add("The logged motion on the URDF's geometry (Meshcat, one self-contained HTML file each, true scale; "
            "`ffsm replay RUN_DIR --base-scale 100` magnifies the base's drift):")
        add("")
        for key, rel in replays.items():
            add(f"- [{key}]({rel})")
        add("")
    add("## Figures")
    add("")
    if figures is None:
        add("(not drawn: `--no-figures`)")
        add("")
    for name in (figures or {}).values():
        add(f"![{name}](figures/{name})")
        add("")
    return "\n".join(L) + "\n"


READING_CHOICES = [
    "Table 1 is reconstructed (models/README.md); Fig. 4 is missing, the joint axes alternate z, x, z, x, z, x, z.",
    "u_eq keeps N(e1) on its K-terms as eq. (24) has it (eq. 27 drops it); only then does eq. (33) hold "
    "(`ueq_with_N`). Eq. (33) is read with ĉm where c̃m is printed.",
    "Ω(0) = 0 (default): eq. (32) is zero inside the dead zone ‖Ω‖ ≤ Ω0 and ‖Ω‖ only shrinks outside it "
    "(b4 < 2 b3), so Ω stays 0 for ever and the compensator acts only through its −H0 s/2 term. "
    "'Without compensator' removes u_s whole (that −H0 s/2 term included), so the two saturated runs differ by "
    "that damping term, not by Ω.",
    "Past |z| = 1 − barrier_margin the tan barrier is held at its value there with the sign of z (the treatment: "
    "default 1e-4, the tightest value of the barrier-margin study at which every run of the reproduction completes "
    "within its budget; the law is eqs. 26-30 exactly below it), so it keeps pushing inward with its largest gain; "
    "the crossing is flagged (`bound_crossed`, metrics).",
    "FTSMC and ANFTSMC are read as documented in systems/baselines.py (σ_i, Φ_i, μ_τ with τ = 0.3 — the smallest "
    "value of the ftsmc-tau study at which every FTSMC run completes and agrees at 10x tighter accuracy —, u2 in "
    "its fixed-time form |σe2|^(1−a), boundary layer 1e-3 on s/‖s‖, ANFTSMC's s_ρ with p1/q1 and ε0 = 0.001, "
    "ANFTSMC's switching slope capped at 1e5 1/s, the largest value of its study at which every run completes).",
    "Metrics: integrals by the trapezoidal rule on the 1 ms log; the 1 ms-sum form is integral / 1 ms.",
]


def markdown_to_html(md: str, title: str) -> str:
    """The report's Markdown as a standalone HTML page (markdown-it-py, CommonMark + tables)."""
    from markdown_it import MarkdownIt
    body = MarkdownIt("commonmark", {"html": False}).enable("table").render(md)
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;line-height:1.4}"
            "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:2px 6px;font-size:90%}"
            "img{max-width:100%}code{background:#f4f4f4}</style></head><body>\n" + body + "</body></html>\n")
