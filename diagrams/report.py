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
import json
import sys
from pathlib import Path

import numpy as np

from ffsm.diagrams.metrics import error_indices
from ffsm.diagrams.runner import Job, run_all, tighter
from ffsm.diagrams.scenario import load_scenario
from ffsm.diagrams.simulate import check_writable
from ffsm.systems.params import PAPER_U_MAX, positive
from ffsm.systems.sliding_surface import remark2_T1, remark2_T2, settling_time_bound

SECTION4 = ["healthy-proposed", "healthy-afsmtc", "saturated-proposed", "saturated-no-compensator",
            "saturated-ftsmc", "saturated-anftsmc"]
HALF_PEAK = {"saturated-proposed": "halfpeak-proposed", "saturated-no-compensator": "halfpeak-no-compensator",
             "saturated-ftsmc": "halfpeak-ftsmc", "saturated-anftsmc": "halfpeak-anftsmc"}
TIGHT = "@tight"
#: Integrator accuracy of every half-peak run (the proposed controller's). The baselines'
#: 1e-5 is justified by `ffsm bench --check-accuracy` on their smooth Section-4 runs; under
#: the half-peak limits they chatter and stall, and ANFTSMC at 1e-5 does not agree with
#: 1e-6 (stall at t = 6.72 s against 6.02 s, max |z| 5.9e5 against 2.8e5).
HALF_PEAK_ACCURACY = 1e-6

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
    def __init__(self, done):
        self.key = done.job.key
        self.done = done
        self.metrics = done.metrics
        log = done.job.out / "log.npz"
        self.logs = dict(np.load(log)) if log.exists() else None

    @property
    def usable(self):
        return self.metrics is not None and self.logs is not None and len(self.logs["t"]) > 1

    def crossed(self):
        return None if self.metrics is None else not self.metrics["bound_held"]

    def status(self):
        if self.metrics is None:
            return f"no result (exit {self.done.returncode})"
        f = self.metrics["failure"]
        return "complete" if f is None else f"stopped at t = {f['t']:.4g} s: {f['cause']}"


def reproduce(out: Path, jobs: int | None = None, horizon: float | None = None,
              check_accuracy: bool = False) -> int:
    out = Path(out)
    check_writable(out)
    if horizon is not None:
        positive("--horizon", horizon)
    base = {} if horizon is None else {"horizon": horizon}
    runs_dir = out / "runs"

    def pair(key, scenario, overrides):
        jobs = [Job(key, scenario, runs_dir / key, overrides)]
        if check_accuracy:
            acc = load_scenario(scenario, overrides).simulator_config.accuracy
            jobs.append(Job(key + TIGHT, scenario, runs_dir / (key + TIGHT), tighter(overrides, acc), plots=False))
        return jobs

    accuracies = "2 accuracies" if check_accuracy else "their own accuracy (--check-accuracy adds 10x tighter)"
    print(f"ffsm reproduce: {len(SECTION4)} scenarios at {accuracies} -> {out}", flush=True)
    half_peak = []  # filled once the healthy proposed run is done

    def half_peak_jobs(d):
        """The half-peak scenarios, queued as soon as the healthy proposed run has ended."""
        if d.job.key != "healthy-proposed" or d.returncode == 130:  # not after Ctrl-C
            return []
        healthy = Run(d)
        if not healthy.usable:
            return []
        peak = np.abs(healthy.logs["u_c"]).max(axis=0)
        if not np.all(peak < np.array(PAPER_U_MAX)):
            return []
        half_peak.extend(float(f"{0.5 * p:.6g}") for p in peak)
        print(f"paper limits never bind in the healthy 1 ms log: adding half-peak scenarios, "
              f"u_max = {half_peak}", flush=True)
        # Longest first: ANFTSMC crawls to its stall at t = 6.0 s (~40 s wall), the others
        # end within ~10 s, so on 2 processes it is the critical path.
        first = sorted(HALF_PEAK.items(), key=lambda item: item[0] != "saturated-anftsmc")
        return [j for src, key in first
                for j in pair(key, src, {**base, "name": key, "actuators.u_max": json.dumps(half_peak),
                                         "simulator_config.accuracy": repr(HALF_PEAK_ACCURACY)})]

    done = run_all([j for name in SECTION4 for j in pair(name, name, base)], jobs, then=half_peak_jobs)
    canon = [k for name in [*SECTION4, *HALF_PEAK.values()] for k in (name, name + TIGHT)]
    runs = {d.job.key: Run(d) for d in sorted(done, key=lambda d: canon.index(d.job.key))}
    half_peak = half_peak or None

    figures = make_figures(runs, out / "figures")
    md = write_markdown(runs, figures, half_peak, horizon, check_accuracy)
    _atomic_write(out / "report.md", md)
    _atomic_write(out / "report.html", markdown_to_html(md, title="ffsm: reproduction of Section 4"))
    print(f"wrote {out / 'report.md'} and {out / 'report.html'}")
    codes = {r.done.returncode for r in runs.values()}
    return 130 if 130 in codes else (3 if codes - {0} else 0)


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
    fig.tight_layout()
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
        rows += [("(d) proposed has lower IAE and ITAE than FTSMC and ANFTSMC on every joint", None, "runs missing"),
                 ("(e) proposed uses the least EC", None, "runs missing")]
    else:
        P, F, A = (idx[k] for k in keys)
        lower = all(np.all(P[m] < F[m]) and np.all(P[m] < A[m]) for m in ("IAE", "ITAE"))
        worse = [f"{m} joint {i + 1}" for m in ("IAE", "ITAE") for i in range(7) if not (P[m][i] < F[m][i] and P[m][i] < A[m][i])]
        rows.append(("(d) proposed has lower IAE and ITAE than FTSMC and ANFTSMC on every joint", lower,
                     f"over the common window 0-{T:.4g} s; " + ("lower on all 14" if lower else "not lower on: " + ", ".join(worse))))
        least = bool(np.all(P["EC"] < F["EC"]) and np.all(P["EC"] < A["EC"]))
        worse = [f"joint {i + 1}" for i in range(7) if not (P["EC"][i] < F["EC"][i] and P["EC"][i] < A["EC"][i])]
        rows.append(("(e) proposed uses the least EC", least, f"over 0-{T:.4g} s; " +
                     ("least on every joint" if least else "not least on: " + ", ".join(worse))))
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


# ------------------------------------------------------------------------ markdown

def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _pct(fractions) -> str:
    return ", ".join(f"{100 * f:.1f} %" for f in fractions)


def _fmt(v, digits=4):
    return "—" if v is None else f"{v:.{digits}g}"


def write_markdown(runs, figures, half_peak, horizon, check_accuracy=True) -> str:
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
    if half_peak is not None:
        add(f"On the 1 ms log the paper's limits are never reached, so the half-peak scenarios were added with the rule "
            f"fixed before looking at their outcome: u_max,i = ½ × peak |u_c,i| of the healthy proposed run = {half_peak} N·m; "
            f"every half-peak run at accuracy {HALF_PEAK_ACCURACY:g} (the proposed controller's: under these limits the "
            f"baselines chatter, and at their own 1e-5 ANFTSMC does not agree with 1e-6).")
        add("")
        add("| half-peak run | bound verdict | saturated fraction per joint |")
        add("|---|---|---|")
        for key in HALF_PEAK.values():
            r = runs.get(key)
            if r is None or r.metrics is None:
                continue
            crossed, text = bound_verdict(runs, key)
            add(f"| {key} | {_cell(text)} | {_pct(r.metrics['saturated_fraction'])} |")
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
    add("## Figures")
    add("")
    for name in figures.values():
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
    "Past the bound the tan barrier is evaluated at |z| = 1 − barrier_margin (1e-6) with the sign of z, so it keeps "
    "pushing inward with its largest gain; the crossing is flagged (`bound_crossed`, metrics).",
    "FTSMC and ANFTSMC are read as documented in systems/baselines.py (σ_i, Φ_i, μ_τ with τ = 0.01, |σe2|^(2−a) in "
    "u2, boundary layer 1e-3 on s/‖s‖, ANFTSMC's s_ρ with p1/q1 and ε0 = 0.001).",
    "Metrics: integrals by the trapezoidal rule on the 1 ms log; the 1 ms-sum form is integral / 1 ms.",
]


def markdown_to_html(md: str, title: str) -> str:
    """A small converter for the subset the report uses (headings, tables, lists, images)."""
    import re
    out = [f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
           "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;line-height:1.4}"
           "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:2px 6px;font-size:90%}"
           "img{max-width:100%}</style></head><body>"]

    def inline(text):
        text = html.escape(text).replace("\\|", "|")
        text = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", text)
        return re.sub(r"`(.+?)`", r"<code>\1</code>", text)

    lines = md.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            out.append(f"<h{level}>{inline(line[level:].strip())}</h{level}>")
        elif line.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append(lines[i])
                i += 1
            i -= 1
            out.append("<table>")
            for k, row in enumerate(rows):
                if k == 1 and set(row) <= set("|-: "):
                    continue
                cells = [c.strip() for c in re.split(r"(?<!\\)\|", row.strip())[1:-1]]
                tag = "th" if k == 0 else "td"
                out.append("<tr>" + "".join(f"<{tag}>{inline(c)}</{tag}>" for c in cells) + "</tr>")
            out.append("</table>")
        elif line.startswith("!["):
            m = re.match(r"!\[(.*?)\]\((.*?)\)", line)
            out.append(f"<p><img alt='{html.escape(m.group(1))}' src='{html.escape(m.group(2))}'></p>")
        elif line.startswith("- "):
            out.append("<ul>")
            while i < len(lines) and lines[i].startswith("- "):
                out.append(f"<li>{inline(lines[i][2:])}</li>")
                i += 1
            i -= 1
            out.append("</ul>")
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
        i += 1
    out.append("</body></html>")
    return "\n".join(out) + "\n"
