"""``ffsm sweep``: variants, grids and Monte Carlo over any scenario field, on Dask.

Output folder::

    sweep.yaml            the spec as resolved
    manifest.json         ffsm version, git commit, drake and Python versions, the law's mode (resume refuses to mix)
    cases/<id>/           scenario.yaml, metrics.json and (unless --no-logs) log.npz of each case
    summary.csv           one row per case: id, variant, status, cause, t, varied fields, scalar metrics
    summary.parquet       the same table
    plots/                each chosen metric against each varied field, per variant; histograms

Python API: ``sweep(spec, out=..., client=None)`` returns the summary as a DataFrame.
"""

import json
from pathlib import Path

import numpy as np

from ffsm.diagrams.files import atomic_write, check_writable
from ffsm.diagrams.metrics import PER_JOINT_METRICS, RUN_KEYS
from ffsm.diagrams.plots import subplots
from ffsm.diagrams.provenance import METRICS_SCHEMA_VERSION, run_versions
from ffsm.diagrams.scenario import load_scenario
from ffsm.diagrams.sweeps.analysis import write_analysis
from ffsm.diagrams.sweeps.engine import Outcome, Task, _cluster_client, is_complete, run_tasks
from ffsm.diagrams.sweeps.spec import SweepSpec, case_id, describe, expand, load_spec, spec_from_dict, varied_keys
from ffsm.systems.params import ParameterError

MANIFEST_KEYS = ("ffsm", "git_commit", "drake", "python", "law")
SKIP_METRICS = set(RUN_KEYS)  # metrics.json's keys that describe the run, not its result


class Interrupted(Exception):
    """Ctrl-C during a sweep (the finished cases and the summary are kept)."""

    def __init__(self, summary):
        super().__init__("interrupted")
        self.summary = summary


def manifest() -> dict:
    """What made a sweep's cases (``run_versions()``: the law's mode included, so that a resumed
    sweep never mixes compiled and uncompiled cases) and the metrics' schema."""
    return {**run_versions(), "metrics_schema_version": METRICS_SCHEMA_VERSION}


def check_manifest(out: Path, resume: bool) -> None:
    path = Path(out) / "manifest.json"
    if not resume or not path.is_file():
        return
    try:
        old = json.loads(path.read_text())
    except ValueError:
        old = None
    if not isinstance(old, dict):  # not JSON, or JSON that is no mapping ([], null, a number)
        raise ParameterError(
            "--out",
            f"{path} is not a sweep manifest (a JSON mapping of the versions that made "
            "the cases); use another folder or --no-resume",
        ) from None
    new = manifest()
    old.setdefault("law", "numpy")  # a manifest older than the compiled law: its cases ran uncompiled
    diff = [k for k in (*MANIFEST_KEYS, "metrics_schema_version") if old.get(k) != new.get(k)]
    if diff:
        what = ", ".join(f"{k} {old.get(k)} -> {new.get(k)}" for k in diff)
        raise ParameterError(
            "--out",
            f"holds cases made by other versions ({what}); refusing to mix them: "
            "use another folder or --no-resume to recompute every case",
        )


def flatten_metrics(m: dict | None) -> dict:
    """Scalar metrics by name; per-joint lists (``PER_JOINT_METRICS``, n entries) as name_j1 …
    name_j<n> plus name_max; nested dicts (simulator, invariants) as dotted names."""
    row = {}
    if not m:
        return row

    def put(name, v):
        if isinstance(v, bool) or v is None or isinstance(v, (int, float)):
            row[name] = v
        elif isinstance(v, str):
            row[name] = v
        elif (
            name in PER_JOINT_METRICS
            and isinstance(v, list)
            and v
            and all(isinstance(x, (int, float)) or x is None for x in v)
        ):
            vals = [x for x in v if x is not None]
            for i, x in enumerate(v):
                row[f"{name}_j{i + 1}"] = x
            row[f"{name}_max"] = max(vals) if vals else None
        elif isinstance(v, dict):
            for k, sub in v.items():
                put(f"{name}.{k}", sub)

    for key, value in m.items():
        if key not in SKIP_METRICS:
            put(key, value)
    return row


def _varied_columns(case) -> dict:
    out = {}
    for key, v in case.varied.items():
        if isinstance(v, list):
            for i, x in enumerate(v):
                out[f"{key}[{i + 1}]"] = x
        else:
            out[key] = v
    return out


def summary_row(case, outcome) -> dict:
    row = {"id": case.id, "variant": case.variant, "draw": case.draw}
    if case.invalid is not None:
        row.update(status="invalid", cause=case.invalid, t_fail=None)
    elif outcome is None:
        row.update(status="not run", cause="interrupted before it ran", t_fail=None)
    else:
        m = outcome.metrics
        f = (m or {}).get("failure")
        if m is None:
            row.update(status="failed", cause=outcome.error, t_fail=None)
        elif f is None:
            row.update(status="ok", cause=None, t_fail=None)
        else:
            row.update(status="failed", cause=f["cause"], t_fail=f["t"])
    row.update(_varied_columns(case))
    if outcome is not None:
        row.update(flatten_metrics(outcome.metrics))
    return row


def write_summary(df, out: Path) -> None:
    import io

    atomic_write(out / "summary.csv", df.to_csv(index=False))
    buf = io.BytesIO()
    df.to_parquet(buf, index=False)
    atomic_write(out / "summary.parquet", buf.getvalue())


def sweep(
    spec,
    out,
    *,
    client=None,
    workers: int | None = None,
    scheduler: str | None = None,
    logs: bool = True,
    resume: bool = True,
    plots: bool = True,
    label: str = "ffsm sweep",
    connect_timeout: float = 10.0,
    report_only: bool = False,
):
    """Runs every case of ``spec`` (a SweepSpec, a dict, a shipped study name or a YAML path)
    into ``out``; returns the summary DataFrame. A case that fails is a row, never the end
    of the sweep. Raises ParameterError for a bad spec (nothing written) and
    :class:`Interrupted` (with the summary of the finished cases) on Ctrl-C. With
    ``report_only`` nothing runs: the summary, plots and analysis are rebuilt from the cases
    already complete in ``out`` (whatever versions made them; the others are 'not run').

    Parameters
    ----------
    spec : dict, str, Path or SweepSpec
        The study: ``scenario``, ``overrides``, ``variants``, ``grid``, ``random``, ``metrics``,
        ``analysis`` (docs/guides/studies.md), or a shipped study's name, or a YAML file.
    out : str or Path
        The sweep's folder (cases, summary, plots, analysis, manifest).
    client : distributed.Client, optional
        Run on this Dask client.
    workers : int, optional
        Workers of the LocalCluster started here (default: one per core); 0 runs the cases
        one after another in this process, without Dask.
    scheduler : str, optional
        Run on an existing Dask scheduler (``tcp://host:port``).
    logs, plots : bool
        Keep each case's ``log.npz``; draw the plots.
    resume : bool
        Keep the cases already complete in ``out`` (same versions; see the manifest).
    report_only : bool
        Run nothing; rebuild the summary, plots and analysis from the cases on disk.

    Returns
    -------
    pandas.DataFrame
        The summary, one row per case (also ``summary.csv`` and ``summary.parquet``).
    """
    import pandas as pd

    if isinstance(spec, dict):
        spec = spec_from_dict(spec)
    elif not isinstance(spec, SweepSpec):
        spec = load_spec(spec)
    out = Path(out)
    check_writable(out, field="--out")
    cases = expand(spec)  # a bad spec fails here, before anything is written
    if report_only:
        return _report_only(spec, cases, out, logs, plots, label)
    check_manifest(out, resume)
    if workers is not None and scheduler is not None:
        raise ParameterError("--workers", "cannot be combined with --scheduler (the cluster has its own workers)")
    if client is None and scheduler is not None:
        client, _ = _cluster_client(None, scheduler, connect_timeout)  # unreachable: ParameterError, nothing written
        own_client = client
    else:
        own_client = None
    (out / "cases").mkdir(parents=True, exist_ok=True)
    atomic_write(out / "sweep.yaml", spec.to_yaml())
    atomic_write(out / "manifest.json", json.dumps(manifest(), indent=2) + "\n")
    runnable = {}
    for c in cases:
        if c.invalid is None and c.id not in runnable:
            runnable[c.id] = Task(c.id, c.resolved.to_yaml(), out / "cases" / c.id, log=logs)
    on_disk = sum(resume and is_complete(t.out, t.log) for t in runnable.values())
    print(
        f"{label}: {describe(spec)} ({len(runnable) - on_disk} to run, {on_disk} complete on disk, "
        f"{sum(c.invalid is not None for c in cases)} invalid) -> {out}",
        flush=True,
    )
    try:
        outcomes, interrupted = run_tasks(
            list(runnable.values()), client=client, workers=workers, resume=resume, label=label
        )
    finally:
        if own_client is not None:
            own_client.close()
    by_id = {o.key: o for o in outcomes}
    df = pd.DataFrame([summary_row(c, by_id.get(c.id)) for c in cases])
    write_summary(df, out)
    n_fail = int((df["status"] != "ok").sum())
    reused = sum(o.reused for o in outcomes)
    print(
        f"{label}: {len(df)} cases, {int((df['status'] == 'ok').sum())} ok, {n_fail} failed or invalid, "
        f"{reused} reused from {out / 'cases'}; wrote {out / 'summary.csv'}",
        flush=True,
    )
    if plots and not interrupted:
        plot_summary(df, spec, out / "plots")
    if spec.analysis and not interrupted:
        print(f"{label}: wrote {write_analysis(out, df, spec, spec.analysis)}", flush=True)
    if interrupted:
        raise Interrupted(df)
    df.attrs["recomputed"] = len(outcomes) - reused
    return df


def _report_only(spec, cases, out, logs, plots, label):
    import pandas as pd

    if not (out / "cases").is_dir():
        raise ParameterError("--out", "holds no sweep cases to report on", str(out))
    # a case folder is matched by the id of its scenario.yaml resolved with today's schema, so
    # fields added since it ran (at their defaults) do not hide it
    folders = {}
    for folder in sorted((out / "cases").iterdir()):
        if not folder.name.startswith(".") and is_complete(folder, log=False):
            try:
                folders[case_id(load_scenario(folder / "scenario.yaml"))] = folder
            except ParameterError:
                continue
    by_id = {}
    for c in cases:
        # the folder of that name first: an edited user controller's older cases resolve to the
        # same id today (their scenario.yaml is the same) and must not stand in for it
        exact = out / "cases" / c.id
        folder = exact if is_complete(exact, log=False) else folders.get(c.id)
        if c.invalid is None and folder is not None:
            by_id[c.id] = Outcome.from_folder(c.id, folder, reused=True)
    df = pd.DataFrame([summary_row(c, by_id.get(c.id)) for c in cases])
    write_summary(df, out)
    print(f"{label}: report only: {len(by_id)} of {len(cases)} cases found complete in {out / 'cases'}", flush=True)
    if plots:
        plot_summary(df, spec, out / "plots")
    if spec.analysis:
        print(f"{label}: wrote {write_analysis(out, df, spec, spec.analysis)}", flush=True)
    df.attrs["recomputed"] = 0
    return df


# ---------------------------------------------------------------------- plots


def _metric_column(df, metric):
    for name in (f"{metric}_max", metric):  # a per-joint metric (its max) before a scalar of that name
        if name in df.columns:
            return name
    return None


def plot_summary(df, spec: SweepSpec, folder: Path) -> list[Path]:
    """Each chosen metric against each varied field (scatter, per variant, log axes where the
    data span decades); a histogram per metric and variant when the spec has draws."""
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    ok = df[df["status"] == "ok"]
    fields = []
    for key in varied_keys(spec):
        if key in df.columns:
            fields.append((key, df[key]))
        elif f"{key}[1]" in df.columns:  # a vector offset: its largest entry in magnitude
            cols = [c for c in df.columns if c.startswith(f"{key}[")]
            fields.append((f"max |{key}|", df[cols].abs().max(axis=1)))
    for metric in spec.metrics:
        col = _metric_column(df, metric)
        if col is None:
            continue
        for fname, values in fields:
            if not np.issubdtype(np.asarray(values).dtype, np.number):
                continue
            fig, ax = subplots(figsize=(6, 4))
            for variant, sub in ok.groupby("variant", sort=False):
                x = values.loc[sub.index]
                if spec.random:  # a cloud of draws
                    ax.plot(x, sub[col], "o", ms=4, alpha=0.7, label=variant)
                else:  # a grid: one line per variant (other grid fields pooled)
                    order = np.argsort(np.asarray(x, float), kind="stable")
                    ax.plot(np.asarray(x)[order], np.asarray(sub[col])[order], "o-", ms=4, label=variant)
            failed = df[(df["status"] != "ok")]
            if len(failed):
                ax.set_title(f"{len(failed)} case(s) failed or invalid: not shown", fontsize=8)
            ax.set_xlabel(fname)
            ax.set_ylabel(col)
            _log_if_wide(ax, ok[col], "y")
            _log_if_wide(ax, values.loc[ok.index], "x")
            ax.grid(alpha=0.3)
            written.append(_save(fig, ax, folder / f"{col}_vs_{_slug(fname)}.png"))
        if spec.random and len(ok):
            fig, ax = subplots(figsize=(6, 4))
            data = [sub[col].dropna().to_numpy() for _, sub in ok.groupby("variant", sort=False)]
            names = [v for v, _ in ok.groupby("variant", sort=False)]
            allv = np.concatenate(data) if data else np.zeros(0)
            wide = len(allv) and np.all(allv > 0) and allv.max() / allv.min() > 100
            if not len(allv):
                continue
            lo, hi = float(allv.min()), float(allv.max())  # common bins for every variant
            bins = np.geomspace(lo, hi, 26) if wide else np.linspace(lo, hi if hi > lo else lo + 1.0, 26)
            for d, n in zip(data, names):
                ax.hist(d, bins=bins, alpha=0.5, label=n)
            if wide:
                ax.set_xscale("log")
            ax.set_xlabel(col)
            ax.set_ylabel("cases")
            written.append(_save(fig, ax, folder / f"hist_{col}.png"))
    for stale in set(folder.glob("*.png")) - set(written):  # of metrics or fields no longer in the spec
        stale.unlink()
    return written


def _save(fig, ax, path):
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    return path


def _log_if_wide(ax, values, axis):
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) and np.all(v > 0) and v.max() / v.min() > 100:
        (ax.set_yscale if axis == "y" else ax.set_xscale)("log")


def _slug(text: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in text).strip("_")


def describe_summary(df) -> str:
    """Per variant: cases ok/failed and median/90th percentile of the graded measures."""
    lines = []
    for variant, sub in df.groupby("variant", sort=False):
        ok = sub[sub["status"] == "ok"]
        parts = [f"{variant}: {len(ok)}/{len(sub)} ok"]
        for metric in ("max_abs_z_after_1s_max", "time_outside_s", "IAE_max", "settling_time_s_max"):
            if metric in ok.columns and ok[metric].notna().any():
                v = ok[metric].dropna()
                parts.append(f"{metric} median {v.median():.3g}, p90 {v.quantile(0.9):.3g}")
        lines.append("; ".join(parts))
    return "\n".join(lines)
