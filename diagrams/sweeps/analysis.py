"""Built-in analyses of a sweep's summary: ``analysis.md`` (tables) and plots beside it.

A spec names one with ``analysis: NAME``; ``ffsm sweep`` then writes ``DIR/analysis.md``
after the summary. Each works on the summary DataFrame and the spec alone, so it can be
rerun on a finished sweep (``ffsm sweep SPEC --report-only``). Adding one: a function
``(df, spec) -> list of Markdown lines`` entered in ``ANALYSES``.

* ``distributions`` (Monte Carlo): per variant, median / 10th / 90th percentiles and the
  worst case of the graded measures, and the fraction of cases that held the bound.
* ``grid``: per variant, each chosen metric over the grid (one table per metric; with two
  grid fields, rows × columns).
* ``rate``: the sampled-data study: per variant, each sample rate's IAE relative to the
  continuous run of the same variant, max |z| after 1 s, time outside, final |e1|, peak |u|,
  stable or not; the rate below which IAE degrades by more than 10 % or the run diverges.
"""

from pathlib import Path

import numpy as np

from ffsm.diagrams.markdown import table as _table

GRADED = ["max_abs_z_after_1s_max", "time_outside_s", "IAE_sum1ms_max", "settling_time_s_max", "final_abs_e1_max"]


def _fmt(v, d=3):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "—"
    return f"{v:.{d}g}" if isinstance(v, (float, np.floating)) else str(v)


def distributions(df, spec) -> list[str]:
    L = ["## Distributions per variant (cases that ran to their horizon)", ""]
    for metric in [m for m in GRADED if m in df.columns]:
        rows = []
        for variant, sub in df.groupby("variant", sort=False):
            ok = sub[sub["status"] == "ok"][metric].dropna()
            if not len(ok):
                rows.append([variant, f"0/{len(sub)}", "—", "—", "—", "—"])
                continue
            rows.append(
                [
                    variant,
                    f"{len(ok)}/{len(sub)}",
                    _fmt(ok.quantile(0.1)),
                    _fmt(ok.median()),
                    _fmt(ok.quantile(0.9)),
                    _fmt(ok.max()),
                ]
            )
        L += [f"### {metric}", ""] + _table(["variant", "ran", "p10", "median", "p90", "worst"], rows) + [""]
    if "bound_held" in df.columns:
        rows = [
            [v, f"{int(s['bound_held'].fillna(False).astype(bool).sum())}/{len(s)}"]
            for v, s in df.groupby("variant", sort=False)
        ]
        L += ["### cases that kept |e1i| < ρi throughout", ""] + _table(["variant", "held"], rows) + [""]
    return L


def grid(df, spec) -> list[str]:
    keys = [k for k in spec.varied_keys() if k in df.columns or f"{k}[1]" in df.columns]
    L = ["## Metrics over the grid", ""]

    def label(row, key):
        if key in row:
            return _fmt(row[key])
        vals = [row[c] for c in sorted(c for c in row if c.startswith(f"{key}["))]
        return "[" + ", ".join(_fmt(v) for v in vals) + "]"

    for metric in spec.metrics:
        col = f"{metric}_max" if f"{metric}_max" in df.columns else metric if metric in df.columns else None
        if col is None:
            continue
        L += [f"### {col}", ""]
        for variant, sub in df.groupby("variant", sort=False):
            recs = sub.to_dict("records")
            if len(keys) == 2:
                a, b = keys
                cols = list(dict.fromkeys(label(r, b) for r in recs))
                rows = []
                for ra in dict.fromkeys(label(r, a) for r in recs):
                    cells = []
                    for cb in cols:
                        hit = [r for r in recs if label(r, a) == ra and label(r, b) == cb]
                        cells.append(_cell(hit[0], col) if hit else "—")
                    rows.append([ra] + cells)
                L += [f"{variant}: rows {a}, columns {b}", ""] + _table([a] + cols, rows) + [""]
            else:
                rows = [[", ".join(label(r, k) for k in keys), _cell(r, col), r["status"]] for r in recs]
                L += [f"{variant}", ""] + _table([", ".join(keys), col, "status"], rows) + [""]
    return L


def _cell(r, col):
    if r["status"] != "ok":
        t = r.get("t_fail")
        return f"{r['status']}" + (f" at {t:.3g} s" if isinstance(t, float) and np.isfinite(t) else "")
    v = r.get(col)
    # a |z| near 1 (a crossing of a few ppm) needs more digits than 3 to be read
    return _fmt(v, 7 if isinstance(v, float) and "abs_z" in col and abs(v - 1.0) < 0.01 else 3)


def _joint_values(row, name) -> np.ndarray:
    """A per-joint metric's columns name_j1 … name_j<n> of one summary row (as many as it has)."""
    vals, i = [], 1
    while (
        f"{name}_j{i}" in row
        and row[f"{name}_j{i}"] is not None
        and not (isinstance(row[f"{name}_j{i}"], float) and np.isnan(row[f"{name}_j{i}"]))
    ):
        vals.append(row[f"{name}_j{i}"])
        i += 1
    return np.array(vals, float)


#: the columns a case has in the rate tables (``rate``, ``adaptation``), after its own
RATE_COLUMNS = ["IAE ratio", "max |z| after 1 s", "time outside (s)", "final |e1| (rad)", "peak |u| (N·m)", "stable"]


def _rate_cells(r, ratio) -> list:
    """A case's ``RATE_COLUMNS``: its IAE ratio, the measures of its run, and whether it ran
    stable (else the cause in full and its time)."""
    stable = "yes" if r["status"] == "ok" else f"no: {r.get('cause')} at t = {_fmt(r.get('t_fail'))} s"
    return [
        _fmt(ratio),
        _fmt(r.get("max_abs_z_after_1s_max")),
        _fmt(r.get("time_outside_s")),
        _fmt(r.get("final_abs_e1_max")),
        _fmt(r.get("peak_abs_u_max")),
        stable,
    ]


def rate(df, spec, folder: Path | None = None) -> list[str]:
    """Sampled-data rate study: IAE relative to each variant's continuous run."""
    key = "controller.sample_period"
    L = [
        "## Sample rate",
        "",
        "IAE ratio = max over joints of IAE(T) / IAE(continuous) of the same variant. "
        "'degrades below' = the highest rate at which the IAE ratio exceeds 1.1 or the run fails "
        "(every slower rate then degrades too unless noted).",
        "",
    ]
    rows, summary = [], []
    curves = {}
    for variant, sub in df.groupby("variant", sort=False):
        recs = sub.to_dict("records")
        cont = [r for r in recs if r.get(key) is None or (isinstance(r.get(key), float) and np.isnan(r.get(key)))]
        base = cont[0] if cont and cont[0]["status"] == "ok" else None
        iae0 = _joint_values(base, "IAE_sum1ms") if base else None
        pts = []
        for r in sorted(recs, key=lambda r: -np.inf if r in cont else -float(r[key])):
            T = r.get(key)
            rate_hz = "continuous" if r in cont else f"{1 / T:g} Hz"
            ratio = None
            if r["status"] == "ok" and iae0 is not None:
                ratio = float(np.max(_joint_values(r, "IAE_sum1ms") / iae0))
            rows.append([variant, rate_hz, *_rate_cells(r, ratio)])
            if r not in cont:
                pts.append((1 / T, ratio, r.get("max_abs_z_after_1s_max"), r["status"] == "ok"))
        curves[variant] = sorted(pts, reverse=True)
        bad = [p for p in curves[variant] if not p[3] or (p[1] is not None and p[1] > 1.1)]
        worst_ok = [p for p in curves[variant] if p[3] and (p[1] is None or p[1] <= 1.1)]
        summary.append(
            [
                variant,
                "no continuous reference"
                if base is None
                else (f"{bad[0][0]:g} Hz" if bad else "never (down to the slowest rate run)"),
                f"{min(p[0] for p in worst_ok):g} Hz" if worst_ok else "—",
            ]
        )
    L += _table(
        ["variant", "rate", *RATE_COLUMNS],
        rows,
    ) + [""]
    L += ["### Answer: the rate each variant needs", ""]
    L += _table(["variant", "degrades (>10 % IAE) or fails at or below", "slowest rate within 10 %"], summary) + [""]
    if folder is not None:
        _plot_rate(curves, folder)
        L += [
            "![IAE ratio against rate](plots/rate_iae_ratio.png)",
            "",
            "![max |z| after 1 s against rate](plots/rate_max_z.png)",
            "",
        ]
    return L


def _plot_rate(curves, folder):
    from matplotlib import colormaps

    from ffsm.diagrams.plots import subplots

    folder.mkdir(parents=True, exist_ok=True)
    for idx, name, ylabel in (
        (1, "rate_iae_ratio.png", "IAE(T) / IAE(continuous), max over joints"),
        (2, "rate_max_z.png", "max |z| after 1 s"),
    ):
        fig, ax = subplots(figsize=(7, 4.5))
        colors = colormaps["tab20"].colors
        top = max((p[idx] for pts in curves.values() for p in pts if p[3] and p[idx] is not None), default=1.0)
        for k, (variant, pts) in enumerate(curves.items()):
            style = dict(color=colors[(2 * k) % 20 if k < 10 else (2 * k + 1) % 20], ls="-" if k < 10 else "--")
            xs = [p[0] for p in pts if p[3] and p[idx] is not None]
            ys = [p[idx] for p in pts if p[3] and p[idx] is not None]
            fx = [p[0] for p in pts if not p[3]]
            ax.plot(xs, ys, "o", ms=4, label=variant, **style)
            if fx:  # failed runs: an x at the top, at their rate
                ax.plot(fx, [1.5 * top] * len(fx), "x", color=style["color"])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("sample rate (Hz); x = diverged / failed")
        ax.set_ylabel(ylabel)
        if idx == 1:
            ax.axhline(1.1, color="k", ls=":", lw=0.8)
        ax.legend(fontsize=6, ncol=2)
        ax.grid(alpha=0.3, which="both")
        fig.tight_layout()
        fig.savefig(folder / name, dpi=90)


def adaptation(df, spec, folder: Path | None = None) -> list[str]:
    """The digital controller's two adaptations (``controller.adaptation``) against the rate:
    each variant that sets ``controller.sample_period`` is compared with the variant of the
    same scenario and overrides without it (its continuous run): IAE ratio as ``rate``'s."""
    period, adapt = "controller.sample_period", "controller.adaptation"
    bodies = spec.variants or {}

    def base_of(name):
        return repr(sorted((k, repr(v)) for k, v in bodies.get(name, {}).items() if k not in (period, adapt)))

    recs = {r["variant"]: r for r in df.to_dict("records")}
    refs = {base_of(v): v for v in recs if bodies.get(v, {}).get(period) is None}
    L = [
        "## Discrete and continuous adaptation against the rate",
        "",
        "IAE ratio = max over joints of IAE(T) / IAE(continuous) of the same controller and scenario "
        "(IAE as 1 ms sums). discrete: the controller's states updated once per sample (forward Euler); "
        "continuous: integrated between samples with the latest sample's quantities.",
        "",
    ]
    rows = []
    for name, r in recs.items():
        body = bodies.get(name, {})
        T = body.get(period)
        ref_name = refs.get(base_of(name))
        ref = recs.get(ref_name) if ref_name else None
        ratio = None
        if T is not None and r["status"] == "ok" and ref is not None and ref["status"] == "ok":
            ratio = float(np.max(_joint_values(r, "IAE_sum1ms") / _joint_values(ref, "IAE_sum1ms")))
        rows.append(
            [
                ref_name or name,
                "continuous" if T is None else f"{1 / T:g} Hz",
                "—" if T is None else body.get(adapt) or "discrete",
                *_rate_cells(r, ratio),
            ]
        )
    return (
        L
        + _table(
            ["controller", "rate", "adaptation", *RATE_COLUMNS],
            rows,
        )
        + [""]
    )


ANALYSES = {"distributions": distributions, "grid": grid, "rate": rate, "adaptation": adaptation}


def write_analysis(out: Path, df, spec, name: str) -> Path:
    fn = ANALYSES[name]
    title = [f"# {spec.description or 'sweep'}: {name}", "", f"{len(df)} cases; summary in summary.csv.", ""]
    body = fn(df, spec, out / "plots") if name == "rate" else fn(df, spec)
    path = out / "analysis.md"
    tmp = path.with_name(".analysis.md.tmp")
    tmp.write_text("\n".join(title + body) + "\n")
    tmp.replace(path)
    return path
