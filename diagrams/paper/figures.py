"""The report's figures, in the manner of the paper's Figs. 5-13, drawn from the runs' logs."""

from pathlib import Path

import numpy as np

from ffsm.diagrams.paper.runs import HALF_PEAK, TREATED, TREATMENT_KEY
from ffsm.diagrams.paper.treatment import ACCURACY_KEY
from ffsm.diagrams.plots import fixed_margins, subplots
from ffsm.systems.params import PAPER_U_MAX


def make_figures(runs, folder: Path) -> dict:
    folder.mkdir(parents=True, exist_ok=True)
    figs = {}

    def grid_errors(keys, labels, fname, title):
        usable = [(k, l) for k, l in zip(keys, labels) if k in runs and runs[k].usable]
        if not usable:
            return
        fig, axes = subplots(7, len(usable), figsize=(4.2 * len(usable), 13), sharex=True, squeeze=False)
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
        fig, axes = subplots(7, 1, figsize=(9, 13), sharex=True)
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
    grid_errors(
        ["healthy-afsmtc", "healthy-proposed"],
        ["AFSMTC (Fig. 5)", "proposed (Fig. 6)"],
        "fig05_06_position_errors.png",
        "Healthy actuators: |e1| and ρ(t)",
    )
    overlay(
        ["healthy-afsmtc", "healthy-proposed"],
        ["AFSMTC", "proposed"],
        e2,
        "fig07_velocity_errors.png",
        "Healthy actuators: velocity errors (Fig. 7)",
        "e2",
    )
    overlay(
        ["healthy-afsmtc", "healthy-proposed"],
        ["AFSMTC", "proposed"],
        lambda L: L["u"],
        "fig08_torques.png",
        "Healthy actuators: torques (Fig. 8)",
        "u",
    )
    grid_errors(
        ["saturated-no-compensator", "saturated-proposed"],
        ["without compensator (Fig. 9)", "with compensator (Fig. 10)"],
        "fig09_10_saturation_compensator.png",
        "Paper torque limits: |e1| and ρ(t)",
    )
    overlay(
        ["saturated-no-compensator", "saturated-proposed"],
        ["without compensator", "with compensator"],
        lambda L: L["u"],
        "fig09_10_torques.png",
        "Paper torque limits: applied torques",
        "u",
        limits=PAPER_U_MAX,
    )
    if "saturated-proposed" in runs and runs["saturated-proposed"].usable:
        overlay(
            ["saturated-proposed"],
            ["Ω"],
            lambda L: L["Omega"],
            "fig10_omega.png",
            "Auxiliary variable Ω (from Ω(0) = 0 it stays 0; see the notes)",
            "Ω",
        )
    keys = ["saturated-proposed", "saturated-ftsmc", "saturated-anftsmc"]
    labels = ["proposed", "FTSMC", "ANFTSMC"]
    overlay(
        keys,
        labels,
        lambda L: L["e1"],
        "fig11_position_errors.png",
        "Three controllers: |e1| (Fig. 11)",
        "|e1",
        log=True,
    )
    overlay(keys, labels, e2, "fig12_velocity_errors.png", "Three controllers: velocity errors (Fig. 12)", "e2")
    overlay(
        keys,
        labels,
        lambda L: L["u"],
        "fig13_torques.png",
        "Three controllers: torques (Fig. 13)",
        "u",
        limits=PAPER_U_MAX,
    )
    hp = [HALF_PEAK[k] for k in HALF_PEAK]
    if any(k in runs for k in hp):
        grid_errors(
            hp,
            ["proposed", "no compensator", "FTSMC", "ANFTSMC"],
            "halfpeak_position_errors.png",
            "Half-peak torque limits: |e1| and ρ(t)",
        )
    return figs


def _save(fig, path):
    fixed_margins(fig, bottom=0.6, top=0.85)
    fig.savefig(path, dpi=100)
    return path.name


def treatment_figure(df, folder: Path, name: str = "treatment_max_abs_z.png") -> str:
    """max |z| over accepted steps against the barrier margin, one panel per run of the study:
    max |z| − 1 on log-log axes where the bound was crossed (filled), 1 − max |z| where it was
    not (open triangles: a marker of its own, so that every margin shows), a cross where the
    run did not complete; solid at the scenario's accuracy, dashed at 10x tighter; grey dots:
    the run's first crossing alone (followed by its time, paper.treatment.crossing_events),
    at 10x tighter."""
    from ffsm.diagrams.paper.treatment import crossing_events, first_crossing_time

    folder.mkdir(parents=True, exist_ok=True)
    variants = [v for v in TREATED if v in set(df["variant"])]
    cols = 3
    rows = -(-len(variants) // cols)
    fig, axes = subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False, sharey=True)
    accs = sorted(df[ACCURACY_KEY].dropna().unique(), reverse=True) if ACCURACY_KEY in df.columns else [None]
    for ax, variant in zip(axes.flat, variants):
        sub = df[df["variant"] == variant]
        for acc, style in zip(accs, ("-", "--")):
            rows_ = sub if acc is None else sub[np.isclose(sub[ACCURACY_KEY], acc)]
            rows_ = rows_.sort_values(TREATMENT_KEY, ascending=False)
            m = rows_[TREATMENT_KEY].to_numpy(float)
            z = rows_["max_abs_z_any_step"].to_numpy(float)
            ok = (rows_["status"] == "ok").to_numpy()
            label = "max |z| − 1, accuracy " + (f"{acc:g}" if acc is not None else "")
            (line,) = ax.plot(m[ok], np.abs(z[ok] - 1.0), style, lw=0.8, label=label)
            c = line.get_color()
            up, down = ok & (z >= 1.0), ok & (z < 1.0)
            ax.plot(m[up], z[up] - 1.0, "o", color=c, ms=5)
            ax.plot(m[down], 1.0 - z[down], "v", mfc="none", color=c, ms=6)
            ax.plot(m[~ok], np.full((~ok).sum(), 3e1), "x", color=c, ms=6)
        t_c = first_crossing_time(df, variant)
        if t_c is not None:
            first = crossing_events(t_c)[0][1]
            rows_ = sub if accs[-1] is None else sub[np.isclose(sub[ACCURACY_KEY], accs[-1])]
            rows_ = rows_[rows_["status"] == "ok"].sort_values(TREATMENT_KEY, ascending=False)
            vals = np.array([first(r) for r in rows_.to_dict("records")], float)
            m = rows_[TREATMENT_KEY].to_numpy(float)
            ax.plot(
                m[vals > 0],
                vals[vals > 0],
                ":",
                marker=".",
                color="0.45",
                lw=0.8,
                label=f"the crossing at t = {t_c:.4g} s",
            )
            ax.plot(m[vals <= 0], -vals[vals <= 0], "v", mfc="none", color="0.45", ms=4)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.invert_xaxis()
        ax.set_title(variant, fontsize=9)
        ax.set_xlabel("barrier margin (tighter →)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=6, loc="lower left")
    for ax in axes.flat[len(variants) :]:
        ax.axis("off")
    for r in range(rows):
        axes[r, 0].set_ylabel("● max|z| − 1 (crossed)\n▽ 1 − max|z| (inside)")
    fig.suptitle("max |z| over accepted steps against the barrier margin (× = did not complete)", fontsize=10)
    fig.tight_layout()
    fig.savefig(folder / name, dpi=100)
    return name
