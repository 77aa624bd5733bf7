"""The barrier-treatment study (``ffsm sweep barrier-margin``) read by the report: its
summary; each claim at every value of the margin (the treated law's verdict there); the claims
about the bound and the commands decided in the limit of the treatment
(``ffsm.diagrams.paper.limit``), the first crossing apart from the later ones; and how much
Tables 4-6's indices move across the margins."""

import math
from pathlib import Path

import numpy as np

from ffsm.diagrams.paper.claims import de_claims
from ffsm.diagrams.paper.limit import Point, decide
from ffsm.diagrams.paper.runs import TREATMENT_KEY
from ffsm.systems.params import PAPER_U_MAX, ParameterError

ACCURACY_KEY = "simulator_config.accuracy"
#: the columns the report reads from every study: which run, did it complete, the margin, max |z|
STUDY_COLUMNS = ("variant", "status", TREATMENT_KEY, "max_abs_z_any_step")


def load_treatment_study(folder):
    """The summary of the barrier-treatment study (``ffsm sweep barrier-margin``): its
    summary.parquet, or summary.csv (what the shipped results in docs/studies/barrier-margin
    keep)."""
    import pandas as pd

    folder = Path(folder)
    if (folder / "summary.parquet").is_file():
        path, read = folder / "summary.parquet", pd.read_parquet
    elif (folder / "summary.csv").is_file():
        path, read = folder / "summary.csv", pd.read_csv
    else:
        raise ParameterError(
            "--study",
            "must be the output folder of `ffsm sweep barrier-margin` (no summary.parquet or summary.csv there)",
            str(folder),
        )
    try:
        df = read(path)
    except Exception as err:  # damaged, binary, cut before its header ends: pandas' and pyarrow's errors
        raise ParameterError(
            "--study",
            f"{path.name} cannot be read as a table ({type(err).__name__}: "
            f"{' '.join(str(err).split())[:120]}); `ffsm sweep barrier-margin --report-only --out "
            "DIR` writes it again from the cases",
            str(path),
        ) from None
    if TREATMENT_KEY not in df.columns:
        raise ParameterError(
            "--study", f"its summary has no column {TREATMENT_KEY}: not the treatment study", str(folder)
        )
    missing = [c for c in STUDY_COLUMNS if c not in df.columns]
    if missing:
        raise ParameterError(
            "--study",
            f"{path.name} has no column {', '.join(missing)} (a summary cut short, or not one of `ffsm sweep`)",
            str(path),
        )
    if df.empty:
        raise ParameterError("--study", f"{path.name} holds no cases (only its header)", str(path))
    for c in (TREATMENT_KEY, "max_abs_z_any_step"):
        if not pd.api.types.is_numeric_dtype(df[c]):
            raise ParameterError("--study", f"{path.name}'s column {c} must hold numbers", str(path))
    return df


def _joint(row, name):
    vals = [row.get(f"{name}_j{i + 1}") for i in range(7)]
    return None if any(v is None or (isinstance(v, float) and np.isnan(v)) for v in vals) else np.array(vals, float)


def base_rows(df):
    """The study's rows at each variant's own accuracy (the larger of an accuracy axis)."""
    if ACCURACY_KEY not in df.columns:
        return df
    keep = df.groupby("variant")[ACCURACY_KEY].transform("max")
    return df[np.isclose(df[ACCURACY_KEY], keep, rtol=1e-9)]


def treatment_claims(df, runs) -> list[tuple[str, dict, str]]:
    """Per claim that reads the treatment: {margin: verdict} and a word on whether it depends
    on it. Verdicts are None where the run that decides it did not reach its horizon."""
    df = base_rows(df)
    margins = sorted(df[TREATMENT_KEY].dropna().unique(), reverse=True)
    rows = {v: {m: r for m, r in zip(sub[TREATMENT_KEY], sub.to_dict("records"))} for v, sub in df.groupby("variant")}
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
        word = (
            "the same at every value that completes"
            if len(decided) == 1
            else "**depends on the treatment**"
            if len(decided) == 2
            else "no run completed"
        )
        out.append((claim, verdicts, word))

    add("(a) proposed keeps |e1i| < ρi, healthy", lambda r: bool(r["bound_held"]), "healthy-proposed")
    add("(a) proposed keeps |e1i| < ρi, saturated", lambda r: bool(r["bound_held"]), "saturated-proposed")
    add(
        "(c) without the compensator the bound is crossed",
        lambda r: not bool(r["bound_held"]),
        "saturated-no-compensator",
    )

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


# --------------------------------------------------------------------- in the limit


def _num(row, key):
    v = row.get(key)
    return None if v is None or (isinstance(v, float) and math.isnan(v)) else float(v)


def z_excess(row, key="max_abs_z_any_step"):
    v = _num(row, key)
    return None if v is None else v - 1.0


#: s: an excursion that starts within this of the first crossing at the loosest margin is that
#: crossing (the first crossing is followed by its time, so that a later crossing that becomes
#: the first one at a tighter margin is not mistaken for it)
EVENT_WINDOW_S = 0.01


def first_crossing_time(df, variant):
    """When the first crossing happens at the loosest margin that completes (its accuracy)."""
    rows = base_rows(df)
    rows = rows[(rows["variant"] == variant) & (rows["status"] == "ok")].sort_values(TREATMENT_KEY, ascending=False)
    for r in rows.to_dict("records"):
        t = _num(r, "first_excursion_start_t")
        if t is not None:
            return t
    return None


def crossing_events(t_c):
    """(event, excess) measures of the crossing at time ``t_c`` and of every crossing after it."""

    def near(row):
        start = _num(row, "first_excursion_start_t")
        return None if start is None else abs(start - t_c) <= EVENT_WINDOW_S

    def first(row):
        start = _num(row, "first_excursion_start_t")
        if start is None or start > t_c + EVENT_WINDOW_S:  # no crossing there: how close it came, up to the first
            return z_excess(row, "max_abs_z_before_first_excursion")
        return z_excess(row, "first_excursion_max_abs_z") if near(row) else None  # an earlier crossing: unresolved

    def later(row):
        if not near(row):  # no crossing at t_c: every crossing is a later one
            return z_excess(row)
        after = _num(row, "max_abs_z_after_first_excursion")
        return -1.0 if after is None else after - 1.0  # none when the first lasts to the end

    return [(f"the crossing at t = {t_c:.4g} s", first), ("the crossings after it", later)]


def command_excess(key, u_max=PAPER_U_MAX):
    """max_i peak |u_c,i| / u_max,i − 1 from the summary's per-joint columns ``key``_j<i>."""

    def fn(row):
        peaks = [_num(row, f"{key}_j{i + 1}") for i in range(len(u_max))]
        return None if any(p is None for p in peaks) else max(p / u for p, u in zip(peaks, u_max)) - 1.0

    return fn


#: (claim, the run that decides it, excess over steps, excess on the 1 ms log, the claim is the event)
LIMIT_CLAIMS = [
    (
        "(a) proposed keeps |e1i| < ρi, healthy",
        "healthy-proposed",
        z_excess,
        lambda r: z_excess(r, "max_abs_z_max"),
        False,
    ),
    (
        "(a) proposed keeps |e1i| < ρi, saturated",
        "saturated-proposed",
        z_excess,
        lambda r: z_excess(r, "max_abs_z_max"),
        False,
    ),
    (
        "(c) without the compensator the bound is crossed",
        "saturated-no-compensator",
        z_excess,
        lambda r: z_excess(r, "max_abs_z_max"),
        True,
    ),
    (
        "(f) torque commands feasible (peak |u_c| over steps ≤ u_max)",
        "saturated-proposed",
        command_excess("peak_abs_u_c_any_step"),
        command_excess("peak_abs_u_c"),
        False,
    ),
]


def _pair(df, variant):
    """{margin: (row at the variant's accuracy, row at 10x tighter or None)}."""
    sub = df[df["variant"] == variant]
    out = {}
    for m, g in sub.groupby(TREATMENT_KEY):
        recs = g.to_dict("records")
        if ACCURACY_KEY in g.columns and g[ACCURACY_KEY].notna().any():
            recs.sort(key=lambda r: -r[ACCURACY_KEY])
            base = recs[0]
            tight = next(
                (r for r in recs[1:] if math.isclose(r[ACCURACY_KEY], base[ACCURACY_KEY] / 10, rel_tol=1e-6)), None
            )
        else:
            base, tight = recs[0], None
        out[float(m)] = (base, tight)
    return out


def _status(row):
    if row is None:
        return "not run"
    if row.get("status") == "ok":
        return "complete"
    t = _num(row, "t_fail")
    cause = str(row.get("cause") or row.get("status"))
    kind = "stalled" if "stall" in cause else row.get("status") or "failed"
    return f"{kind}" + (f" at t = {t:.4g} s" if t is not None else "")


def points(df, variant, steps, log=None) -> list[Point]:
    """The study's points of ``variant``: each margin at both accuracies."""
    out = []
    for m, (a, b) in sorted(_pair(df, variant).items(), reverse=True):
        complete = (a is not None and a.get("status") == "ok", b is not None and b.get("status") == "ok")
        note = (
            ""
            if all(complete)
            else "; ".join(
                f"{label} {_status(r)}"
                for label, r, c in (("scenario's accuracy", a, complete[0]), ("10x tighter", b, complete[1]))
                if not c
            )
        )
        value = lambda fn, r: None if r is None or fn is None else fn(r)  # noqa: E731
        out.append(
            Point(
                m,
                complete,
                (value(steps, a), value(steps, b)),
                (value(log, a), value(log, b)) if log is not None else (None, None),
                note,
            )
        )
    return out


def limit_claims(df) -> list[dict]:
    """Each claim of LIMIT_CLAIMS decided by the rule: claim, variant, verdict, points."""
    out = []
    for claim, variant, steps, log, is_event in LIMIT_CLAIMS:
        pts = points(df, variant, steps, log)
        out.append({"claim": claim, "variant": variant, "verdict": decide(pts, is_event), "points": pts})
    return out


def event_claims(df, variants=("healthy-proposed", "saturated-proposed", "saturated-no-compensator")) -> list[dict]:
    """Each run's first crossing (followed by its time at the loosest margin) and the crossings
    after it, each decided by the same rule (as a crossing that is a failure)."""
    out = []
    for variant in variants:
        t_c = first_crossing_time(df, variant)
        if t_c is None:
            continue
        for event, fn in crossing_events(t_c):
            pts = points(df, variant, fn)
            out.append({"variant": variant, "event": event, "verdict": decide(pts), "points": pts})
    return out


def index_spread(df, variant="saturated-proposed", n=7) -> dict:
    """How much IAE, ITAE and EC (1 ms sums, per joint) move across the margins at which the
    run completes at its own accuracy: {index: (largest relative spread over joints, margins)}."""
    rows = [r for r in base_rows(df)[lambda d: d["variant"] == variant].to_dict("records") if r.get("status") == "ok"]
    out = {}
    for name in ("IAE", "ITAE", "EC"):
        vals = np.array([[_num(r, f"{name}_sum1ms_j{i + 1}") or np.nan for i in range(n)] for r in rows], float)
        if len(vals) < 2 or not np.all(np.isfinite(vals)):
            out[name] = (None, [r[TREATMENT_KEY] for r in rows])
            continue
        spread = (vals.max(axis=0) - vals.min(axis=0)) / np.abs(vals).min(axis=0)
        out[name] = (float(spread.max()), sorted((float(r[TREATMENT_KEY]) for r in rows), reverse=True))
    return out
