"""The report's writer: ``report.md`` (Markdown) and ``report.html`` from finished runs,
their verdicts and the treatment study. Adding a section: a function returning Markdown
lines, called from ``write_markdown``."""

import datetime as _dt
import html
import sys
from importlib.metadata import version

import numpy as np

from ffsm.diagrams.markdown import table
from ffsm.diagrams.paper.claims import _pct, bound_verdict, claims, de_claims, verdict_word, window_indices
from ffsm.diagrams.paper.limit import FAILS, HOLDS, UNDECIDED, read
from ffsm.diagrams.paper.runs import ALTERNATIVES, BEYOND, COMPARED, HALF_PEAK, PAPER, TIGHT, TREATED, TREATMENT_KEY
from ffsm.diagrams.paper.treatment import ACCURACY_KEY, event_claims, index_spread, limit_claims, treatment_claims
from ffsm.systems.params import PAPER_U_MAX, SurfaceParams
from ffsm.systems.sliding_surface import remark2_T1, remark2_T2, settling_time_bound


def beyond_the_paper(runs) -> list[str]:
    """Markdown: each BEYOND run's indices (1 ms sums) beside the saturated proposed run's."""
    L = []
    for key in BEYOND:
        idx, T = window_indices(runs, ["saturated-proposed", key])
        if idx is None:
            continue
        r, p = runs[key].metrics, runs["saturated-proposed"].metrics
        if not L:
            L += [
                "## Beyond the paper: another controller in the same loop",
                "",
                "Not in the paper and in no claim: a controller named by `controller.kind` through the extension "
                "point (docs/guides/extending.md), under the same limits, disturbance and trajectory.",
                "",
            ]

        def verdict(m):
            if m["bound_held"]:
                return "held"
            if m["bound_held"] is None:
                return "not judged (nothing logged)"
            return f"crossed at t = {m['first_violation_t']:.4g} s"

        L += [
            f"`{key}` ({r['controller']}, {runs[key].status()}): bound {verdict(r)}, max |z| "
            f"{max(r['max_abs_z']):.4g}, final |e1| max {max(r['final_abs_e1']):.3g} rad; saturated-proposed: bound "
            f"{verdict(p)}, max |z| {max(p['max_abs_z']):.4g}, final |e1| max {max(p['final_abs_e1']):.3g} rad. "
            f"Window 0-{T:.4g} s, 1 ms sums:",
            "",
        ]
        L += table(
            ["joint"] + [f"{m} {k}" for m in ("IAE", "ITAE", "EC") for k in ("proposed", key)],
            [
                [i + 1]
                + [
                    f"{idx[k][m + '_sum1ms'][i]:.4g}"
                    for m in ("IAE", "ITAE", "EC")
                    for k in ("saturated-proposed", key)
                ]
                for i in range(7)
            ],
        )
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
    L.append("")
    verdicts, rows = {}, []
    for label, k in variants:
        keys = [base[0], k, base[2]]
        idx, T = window_indices(runs, keys)
        if idx is None:
            continue
        (_, vd, ed), (_, ve, ee) = de_claims(*(idx[x] for x in keys))
        verdicts[k] = (vd, ve)
        F = idx[k]
        rows.append(
            [
                f"{label} (0-{T:.4g} s)",
                np.round(F["IAE_sum1ms"], 1).tolist(),
                np.round(F["ITAE_sum1ms"], 1).tolist(),
                np.round(F["EC_sum1ms"], 0).tolist(),
                f"{verdict_word(vd)}: {ed}",
                f"{verdict_word(ve)}: {ee}",
            ]
        )
    L += table(["FTSMC run", "IAE (1 ms sums)", "ITAE (1 ms sums)", "EC (1 ms sums)", "(d)", "(e)"], rows)
    L.append("")
    for i, claim in enumerate(("(d)", "(e)")):
        vs = {v[i] for v in verdicts.values()}
        L.append(
            f"- {claim}: "
            + (
                "the same under every reading."
                if len(vs) == 1
                else "**depends on the FTSMC reading** (reported as depending on it)."
            )
        )
    L.append("")
    return L


def limit_word(outcome: str) -> str:
    """How the report writes an outcome of the decision rule (``paper.limit``)."""
    return {HOLDS: "**holds in the limit**", FAILS: "**does not hold**", UNDECIDED: "**not decided**"}[outcome]


def margin_word(v) -> str:
    """How the per-margin table writes the treated law's verdict at one margin."""
    return "—" if v is None else ("holds" if v else "does not hold")


def _pair_cell(values, digits=3) -> str:
    return " / ".join("—" if v is None else f"{v:+.{digits}g}" for v in values)


def _points_table(points, measure: str, with_log: bool) -> list[str]:
    header = (
        ["margin", "status", f"{measure} over steps (accuracy A / A/10)"]
        + ([f"{measure} on the 1 ms log (A / A/10)"] if with_log else [])
        + ["reading"]
    )
    rows = []
    for p in points:
        if all(p.complete):
            r = read(p)
            reading = (
                r.state
                + (" (between log samples)" if r.between_samples else "")
                + ("" if r.size is None or r.state == "absent" else f", {r.size:.3g} ± {r.error:.2g}")
                + (f" (a crossing of up to {r.below:.2g} below the resolution)" if r.below is not None else "")
            )
            status = "complete"
        else:
            reading, status = "—", p.note
        rows.append(
            [f"{p.treatment:g}", status, _pair_cell(p.steps)] + ([_pair_cell(p.log)] if with_log else []) + [reading]
        )
    return table(header, rows)


def _margin_of(runs) -> str:
    """The barrier margin of the reproduction's proposed runs (as the report writes it)."""
    margins = sorted({r.margin for r in runs.values() if r.margin is not None})
    return " and ".join(f"{m:g}" for m in margins) or "(no proposed-controller run)"


def limit_column(df):
    """claim text of ``claims`` -> the cell "in the limit of the treatment" of the main table."""
    decided = {(d["claim"][:3], "saturated" in d["claim"]): d["verdict"] for d in limit_claims(df)}

    def cell(claim: str) -> str:
        key = (claim[:3], "saturated" in claim)
        if key in decided:
            return limit_word(decided[key].outcome)
        if claim.startswith("(b)"):
            return "— (AFSMTC has no barrier)"
        return "see the per-margin table"

    return cell


def treatment_section(df, runs, figure=None) -> list[str]:
    """The claims decided in the limit of the treatment, each with its table against the
    margin; each crossing on its own trend; Tables 4-6 across the margins; the treated law's
    verdicts at each margin; the whole study."""
    margins = sorted(df[TREATMENT_KEY].dropna().unique(), reverse=True)
    decided = limit_claims(df)
    L = [
        "## Claims in the limit of the barrier treatment",
        "",
        "The law clamps z inside tan(πz/2) to ±(1 − margin): it is the paper's law exactly while every |z_i| < 1 − "
        "margin, and past that the barrier's gain is capped near 0.64 Γ4/margin. A verdict at one margin speaks of the "
        "treated law; about the paper's law a claim is decided as the margin goes to 0, by the decision rule "
        "(docs/paper/reading.md, 5; `ffsm.diagrams.paper.limit`): the claim's excess (max |z| − 1, "
        "or max peak |u_c|/u_max − 1) at every margin of the study (`ffsm sweep barrier-margin`), each at the "
        "scenario's accuracy A and at A/10; a value counts where both accuracies show it and it exceeds their "
        "difference, only margins at which both runs complete count, and three are needed.",
        "",
    ]
    L += table(
        ["claim", "run", "in the limit", "why"],
        [[d["claim"], d["variant"], limit_word(d["verdict"].outcome), d["verdict"].reason] for d in decided],
    )
    L.append("")
    for d in decided:
        measure = "max |u_c,i|/u_max,i − 1" if d["claim"].startswith("(f)") else "max |z| − 1"
        L += [f"### {d['claim']}: {d['variant']} against the margin", ""]
        L += _points_table(d["points"], measure, with_log=True)
        L += ["", f"In the limit: {limit_word(d['verdict'].outcome)} — {d['verdict'].reason}.", ""]
    if figure:
        L += [f"![max |z| against the margin](figures/{figure})", ""]
    L += [
        "### Each crossing on its own trend",
        "",
        "A run's first crossing (the excursion over the bound, a run of accepted steps with some |z_i| ≥ 1, that "
        "starts within 10 ms of the first crossing at the loosest margin; where the run does not cross there, "
        "how close it came: max |z| − 1 before its first excursion) and every crossing after it, each decided by "
        "the same rule as a failure of (a):",
        "",
    ]
    events = event_claims(df)
    L += table(
        ["run", "crossing", "in the limit", "why"],
        [[e["variant"], e["event"], limit_word(e["verdict"].outcome), e["verdict"].reason] for e in events],
    )
    L.append("")
    for e in events:
        L += [f"#### {e['variant']}: {e['event']}", ""] + _points_table(e["points"], "max |z| − 1", False) + [""]
    spread = index_spread(df)
    L += ["### Tables 4-6 and claims (d), (e) across the margins", ""]
    at = sorted({r.margin for r in runs.values() if getattr(r, "margin", None) is not None})
    if at:
        L.append(
            f"Tables 4-6 and claims (d), (e) above are computed from the reproduction's runs, at barrier_margin "
            f"{', '.join(f'{m:g}' for m in at)}."
        )
    parts = [f"{name} by at most {100 * v:.2g} %" for name, (v, _) in spread.items() if v is not None]
    ms = next((m for _, (v, m) in spread.items() if v is not None), [])
    L += [
        (
            "Across the margins at which saturated-proposed completes at its own accuracy ("
            + ", ".join(f"{m:g}" for m in ms)
            + "), its per-joint indices (1 ms sums) move: "
            + ", ".join(parts)
            + " (largest spread over joints, relative to the smallest value)."
        )
        if parts
        else "(the study has too few complete saturated-proposed runs to compare the indices)",
        "",
    ]
    L += [
        "### The treated law at each margin",
        "",
        "The verdict of each claim on the treated law at one margin (the scenario's accuracy; — : the run deciding "
        "the claim did not reach its horizon there). For (a), (c) and (f) these are not verdicts on the paper's law: "
        "the table above decides those.",
        "",
    ]
    limit = {d["claim"]: d["verdict"].outcome for d in decided}
    rows = [
        [claim]
        + [margin_word(verdicts[m]) for m in margins]
        + [f"in the limit: {limit_word(limit[claim])}" if claim in limit else word]
        for claim, verdicts, word in treatment_claims(df, runs)
    ]
    L += table(["claim"] + [f"margin {m:g}" for m in margins] + ["across the margins"], rows)
    L += ["", "### The study", ""]
    rows = []
    for variant in TREATED:
        sub = df[df["variant"] == variant]
        order = [TREATMENT_KEY] + ([ACCURACY_KEY] if ACCURACY_KEY in sub.columns else [])
        for r in sub.sort_values(order, ascending=False).to_dict("records"):

            def g(k, d=3):
                v = r.get(k)
                return "—" if v is None or (isinstance(v, float) and np.isnan(v)) else f"{v:.{d}g}"

            status = r["status"] if r["status"] == "ok" else f"{r['status']}: {r.get('cause')}"  # in full
            rows.append(
                [
                    variant,
                    f"{r[TREATMENT_KEY]:g}",
                    g(ACCURACY_KEY),
                    status,
                    g("t_end_s", 4),
                    g("first_violation_t", 4),
                    f"{g('max_abs_z_max')} / {g('max_abs_z_any_step')}",
                    f"{g('first_excursion_max_abs_z', 6)} / {g('max_abs_z_after_first_excursion')}",
                    g("max_excess_rad_max"),
                    g("time_outside_s"),
                    f"{g('IAE_sum1ms_max')} / {g('ITAE_sum1ms_max')} / {g('EC_sum1ms_max')}",
                    g("saturated_fraction_max", 2),
                    f"{g('peak_abs_u_c_any_step_max')} / {g('peak_abs_u_max')}",
                    g("simulator.steps", 6),
                    g("wall_time_s"),
                ]
            )
    L += table(
        [
            "run",
            "margin",
            "accuracy",
            "status",
            "reaches (s)",
            "first crossing (s)",
            "max |z| log / steps",
            "first excursion / after it",
            "max excess (rad)",
            "time outside (s)",
            "IAE / ITAE / EC (1 ms sums, max over joints)",
            "saturated (max)",
            "peak |u_c| steps / |u| (max, N·m)",
            "steps",
            "wall (s)",
        ],
        rows,
    )
    L.append("")
    return L


# ------------------------------------------------------------------------ markdown


def _fmt(v, digits=4):
    return "—" if v is None else f"{v:.{digits}g}"


def write_markdown(runs, figures, horizon, check_accuracy=True, treatment=None, replays=None) -> str:
    sp = SurfaceParams()
    L = []
    add = L.append
    add("# ffsm: reproduction of Section 4 (Yan, Cui and Han)")
    add("")
    laws = sorted({str((r.metrics.get("versions") or {}).get("law")) for r in runs.values() if r.metrics})
    add(
        f"Generated {_dt.datetime.now().isoformat(timespec='seconds')} with drake {version('drake')}, "
        f"Python {sys.version.split()[0]}, the law {' and '.join(laws) or 'of no run'} (`versions.law`). "
        f"Horizon: {horizon if horizon else 'each scenario (10 s)'}."
    )
    add("")
    add("What the simulation shows is reported as it is: where it contradicts the paper, that is a finding.")
    add("")
    add("## Runs")
    add("")
    rows = []
    for key, r in runs.items():
        m = r.metrics
        if m is None:
            rows.append([key, r.status()] + ["—"] * 6)  # no metrics: no wall time either
            continue
        rows.append(
            [
                key,
                r.status(),
                f"{m['wall_time_s']:.1f}",
                m["simulator"]["steps"],
                m["bound_held"],
                _fmt(m["first_violation_t"]),
                _fmt(max(m["max_abs_z"]), 7),
                _fmt(m["max_abs_z_any_step"], 7),
            ]
        )
    L.extend(
        table(
            [
                "run",
                "status",
                "wall (s)",
                "steps",
                "bound held",
                "first crossing (s)",
                "max |z| (1 ms log)",
                "max |z| (any step)",
            ],
            rows,
        )
    )
    add("")
    if check_accuracy:
        add(
            f"`{TIGHT}` runs repeat a scenario at 10× tighter integrator accuracy. A claim about the bound is decided "
            "only when both agree (after ~4 s the bound is ~1e-5 rad, comparable to integration error)."
        )
    else:
        add(
            "Each run is at its scenario's accuracy only; `ffsm reproduce --check-accuracy` repeats every run at 10× "
            "tighter accuracy and decides a bound claim only when both agree (after ~4 s the bound is ~1e-5 rad, "
            "comparable to integration error)."
        )
    add("")
    add("## Claims of Section 4")
    add("")
    margin = _margin_of(runs)
    if treatment is None:
        add(
            f"Each verdict is on the law as simulated, at barrier_margin {margin} (the treatment of the barrier). "
            "`--study` adds the verdicts on the paper's law, decided as the margin goes to 0."
        )
        add("")
        L.extend(
            table(
                ["claim", "verdict", "evidence"],
                [[claim, verdict_word(v), evidence] for claim, v, evidence in claims(runs)],
            )
        )
    else:
        limit = limit_column(treatment)
        add(
            f"*Verdict* is on the law as simulated, at barrier_margin {margin} (the treatment of the barrier). For "
            "(a), (c) and (f) the verdict on the paper's law is the one *in the limit* of the treatment, decided by "
            "the decision rule from the barrier-margin study (*Claims in the limit of the barrier treatment*)."
        )
        add("")
        L.extend(
            table(
                ["claim", "verdict", "in the limit of the treatment", "evidence"],
                [[claim, verdict_word(v), limit(claim), evidence] for claim, v, evidence in claims(runs)],
            )
        )
    add("")
    add("## Saturation: do the paper's limits bind?")
    add("")
    h = runs.get("healthy-proposed")
    if h is not None and h.metrics is not None:
        add(
            f"Healthy proposed run, peak |u_c| on the 1 ms log: {np.round(h.metrics['peak_abs_u_c'], 3).tolist()} N·m; "
            f"over every accepted integrator step: {np.round(h.metrics['peak_abs_u_c_any_step'], 1).tolist()} N·m; "
            f"paper limits {PAPER_U_MAX} N·m."
        )
        add("")
    hp = runs.get("halfpeak-proposed")
    if hp is not None and hp.metrics is not None:
        add(
            "On the 1 ms log the paper's limits are never reached, so half-peak scenarios are run too, with limits "
            "from a rule fixed before their outcome was seen (diagrams/paper/halfpeak.py): "
            "u_max,i = ½ × peak |u_c,i| of "
            "the healthy proposed run on its 1 ms log, computed once (healthy-proposed at barrier_margin 1e-6, "
            "a margin "
            "at which it completes at both accuracies of the treatment study; scenarios/halfpeak-provenance.json) and "
            "frozen in the "
            f"halfpeak-*.yaml files: u_max = {hp.metrics['u_max']} N·m. Every half-peak run at accuracy 1e-6."
        )
        add("")
        rows = [
            [key, runs[key].status(), bound_verdict(runs, key)[1], _pct(runs[key].metrics["saturated_fraction"])]
            for key in HALF_PEAK.values()
            if key in runs and runs[key].metrics is not None
        ]
        L.extend(table(["half-peak run", "status", "bound verdict", "saturated fraction per joint"], rows))
        add("")
    add("## Tables 4-6: IAE, ITAE, EC")
    add("")
    add(
        "The paper defines each index as a mean over the N samples, (1/N) Σ |e1i(j)|; its numbers cannot be means "
        "(|e1i| ≤ 0.15 rad). They fit sums over 1 ms samples, i.e. the integral ∫|e1i|dt divided by 1 ms, for IAE and "
        "ITAE. They cannot fit EC: with |u1| ≤ 60 N·m over 10 s, ∫|u1|dt ≤ 600 N·m·s, i.e. at most 600,000 as a 1 ms "
        "sum, yet Table 6 lists 845,770 (proposed) and 4,153,800 (FTSMC). "
        "Below: the paper's number, ours as a 1 ms sum "
        "(integral / 1 ms), and ours as the paper's literal mean."
    )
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
            header = ["joint"] + [
                f"{c} {what}" for c, _ in COMPARED for what in ("paper", "ours (1 ms sum)", "ours (mean)")
            ]
            L.extend(
                table(
                    header,
                    [
                        [i + 1]
                        + [
                            x
                            for c, k in COMPARED
                            for x in (
                                f"{PAPER[metric][c][i]:.6g}",
                                f"{idx[k][metric + '_sum1ms'][i]:.6g}",
                                f"{idx[k][metric + '_paper'][i]:.4g}",
                            )
                        ]
                        for i in range(7)
                    ],
                )
            )
            add("")
    alt = alternative_readings(runs)
    if alt:
        L.extend(alt)
    L.extend(beyond_the_paper(runs))
    if treatment is not None:
        L.extend(treatment_section(treatment, runs, (figures or {}).get("treatment_max_abs_z.png")))
    add("## Settling-time bounds (Table 2 gains)")
    add("")
    add(f"- eq. (16): T_s ≤ {settling_time_bound(sp):.4f} s")
    add(
        f"- Remark 2: T1 = {remark2_T1(sp):.4f} s (Huang et al.), T2 = {remark2_T2(sp):.4f} s (Ni et al.); "
        "T_s < T2 < T1 as the paper states."
    )
    add(
        "- Lemma 4's proof splits each joint's integral at |e1i| = 1 while σ1 switches on ‖e1‖, so the bound does not "
        "cover every multi-joint start: all e1i(0) = 1 with K1 = 1, K2 = 0.01, s_m = 0.01 takes longer than its bound "
        "(tests/systems/test_sliding_surface.py). With Table 2's gains the tested starts settle within T_s."
    )
    add("")
    add("## Reading choices and errata that affect results")
    add("")
    for item in READING_CHOICES:
        add(f"- {item}")
    add("")
    if replays:
        add("## 3-D replays")
        add("")
        add(
            "The logged motion on the URDF's geometry (Meshcat, one self-contained HTML file each, true scale; "
            "`ffsm replay RUN_DIR --base-scale 100` magnifies the base's drift):"
        )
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
    "default 1e-4, the tightest value of the barrier-margin study at which every run of the reproduction gives the "
    "same max |z| at its accuracy and 10x tighter; the law is eqs. 26-30 exactly below it; the claims on the paper's "
    "law are decided in the margin's limit), so it keeps pushing inward with its largest gain; "
    "the crossing is flagged (`bound_crossed`, metrics).",
    "FTSMC and ANFTSMC are read as documented in systems/baselines.py (σ_i, Φ_i, μ_τ with τ = 0.3 — the smallest "
    "value of the ftsmc-tau study at which every FTSMC run completes and agrees at 10x tighter accuracy —, u2 in "
    "its fixed-time form |σe2|^(1−a), boundary layer 1e-3 on s/‖s‖, ANFTSMC's s_ρ with p1/q1 and ε0 = 0.001, "
    "ANFTSMC's switching slope capped at 1e5 1/s, the largest value of its study at which every run completes).",
    "Metrics: integrals by the trapezoidal rule on the 1 ms log; the 1 ms-sum form is integral / 1 ms.",
]


def markdown_to_html(md: str, title: str) -> str:
    """The report's Markdown as a standalone HTML page (markdown-it-py, CommonMark + tables)."""
    from markdown_it import MarkdownIt  # only here: the rest of the report needs no HTML

    body = MarkdownIt("commonmark", {"html": False}).enable("table").render(md)
    return (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;line-height:1.4}"
        "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:2px 6px;font-size:90%}"
        "img{max-width:100%}code{background:#f4f4f4}</style></head><body>\n" + body + "</body></html>\n"
    )
