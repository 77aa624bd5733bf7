"""``ffsm reproduce``: every Section-4 scenario, then ``report.md`` and ``report.html``.

Runs each shipped scenario at its own accuracy; with ``check_accuracy`` (``--check-accuracy``)
again at 10× tighter accuracy, and a bound verdict then stands only when the two agree (else
it is marked inconclusive). Without it each verdict rests on one accuracy and says so. Adds the
"half-peak" saturated scenarios when the paper's limits never bind in the 1 ms log
(u_max,i = ½ × peak |u_c,i| of the healthy proposed run, a rule fixed in advance), draws
figures in the manner of Figs. 5-13, sets Tables 4-6 beside the paper's numbers, and marks
each claim of Section 4 holds / does not hold / inconclusive.
"""

import json
import shutil
import sys
from pathlib import Path

from ffsm.diagrams.files import atomic_write, check_writable
from ffsm.diagrams.paper.figures import make_figures, treatment_figure
from ffsm.diagrams.paper.runs import (
    ALTERNATIVES,
    BEYOND,
    EXPECTED_S,
    HALF_PEAK,
    REPLAYED,
    SECTION4,
    TIGHT,
    UNMEASURED_S,
    Run,
)
from ffsm.diagrams.paper.treatment import load_treatment_study
from ffsm.diagrams.paper.writer import markdown_to_html, treatment_section, write_markdown
from ffsm.diagrams.provenance import run_versions
from ffsm.diagrams.replay import replay
from ffsm.diagrams.scenario import load_scenario, tighter
from ffsm.diagrams.sweeps.engine import Task, is_complete, run_tasks
from ffsm.diagrams.yamlio import yaml_load
from ffsm.systems.params import ParameterError, positive


def reproduction_runs(overrides: dict, check_accuracy: bool) -> list[tuple[str, str, dict]]:
    """(key, scenario, overrides) of every run of the reproduction: the Section-4 scenarios,
    the half-peak ones, the alternative baseline readings, and with ``check_accuracy`` each
    again at 10x tighter accuracy. Bad names or overrides raise ParameterError here."""
    runs = [(name, name, dict(overrides)) for name in [*SECTION4, *HALF_PEAK.values()]]
    runs += [(key, scen, {**over, **overrides}) for key, (scen, over) in ALTERNATIVES.items()]
    runs += [(name, name, dict(overrides)) for name in BEYOND]
    if check_accuracy:
        runs += [
            (key + TIGHT, scen, tighter(over, load_scenario(scen, over).simulator_config.accuracy))
            for key, scen, over in list(runs)
        ]
    return runs


def reproduce(
    out: Path,
    jobs: int | None = None,
    horizon: float | None = None,
    check_accuracy: bool = False,
    overrides: dict | None = None,
    run_plots: bool = True,
    study: Path | None = None,
    scheduler: str | None = None,
    client=None,
    only: list[str] | None = None,
    figures: bool = True,
    resume: bool = False,
) -> int:
    """Runs the whole reproduction on the sweep engine (a Dask LocalCluster of ``jobs``
    workers, or ``scheduler``) and writes report.md/.html. Returns 0 when every run reached
    its horizon, 3 when one failed, 130 when interrupted. With ``resume`` a run whose folder
    is complete, with the same scenario and the same code version (``reusable``), is kept.

    Parameters
    ----------
    out : Path
        The report's folder (``report.md``, ``report.html``, ``figures/``, ``runs/``).
    jobs : int, optional
        Workers of the local Dask cluster (default: one per core; 0: in this process).
    horizon : float, optional
        One horizon for every run (default: each scenario's, 10 s).
    check_accuracy : bool
        Repeat every run at 10× tighter accuracy; a bound verdict needs both to agree.
    overrides : dict, optional
        Dotted overrides applied to every run.
    study : Path, optional
        A finished ``ffsm sweep barrier-margin`` (or ``docs/studies/barrier-margin``): the
        claims decided in the limit of the treatment.
    only : list of str, optional
        Run only these runs of the reproduction.
    figures, run_plots : bool
        Draw the report's figures; each run's PNGs.

    Returns
    -------
    int
        The exit code: 0, 3 (a run failed) or 130 (interrupted).
    """
    out = Path(out)
    check_writable(out)
    base = dict(overrides or {})
    if horizon is not None:
        positive("--horizon", horizon)
        base["horizon"] = repr(float(horizon))
    check_writable(out / "runs", field="--out")  # every run writes under it
    treatment = check_study(load_treatment_study(study), study) if study is not None else None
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
        tasks.append(
            Task(
                key,
                scenario.to_yaml(),
                runs_dir / key.replace(TIGHT, "-tight"),
                log=True,
                plots=run_plots and TIGHT not in key,
                cost=EXPECTED_S.get(key, UNMEASURED_S),
            )
        )
    tasks.sort(key=lambda t: -t.cost)  # longest first (stable: equal costs in plan order)
    accuracies = "2 accuracies" if check_accuracy else "their own accuracy (--check-accuracy adds 10x tighter)"
    print(f"ffsm reproduce: {len(plan)} runs at {accuracies} -> {out}", flush=True)
    kept = [t for t in tasks if resume and reusable(t)]
    if resume:
        print(f"ffsm reproduce: {len(kept)} of {len(tasks)} runs kept from {runs_dir}", flush=True)
        for t in tasks:
            if t not in kept and Path(t.out).exists():
                shutil.rmtree(t.out)  # another scenario or code version: run again
    outcomes, interrupted = run_tasks(
        tasks, client=client, workers=jobs, scheduler=scheduler, resume=resume, label="ffsm reproduce"
    )
    canon = [k for k, _, _ in plan]
    runs = {o.key: Run(o) for o in sorted(outcomes, key=lambda o: canon.index(o.key))}
    if interrupted:
        print("ffsm reproduce: interrupted; no report written", flush=True)
        return 130
    drawn = make_figures(runs, out / "figures") if figures else None
    if drawn is not None and treatment is not None:
        drawn["treatment_max_abs_z.png"] = treatment_figure(treatment, out / "figures")
    replays = write_replays(runs)
    md = write_markdown(runs, drawn, horizon, check_accuracy, treatment, replays)
    atomic_write(out / "report.md", md)
    atomic_write(out / "report.html", markdown_to_html(md, title="ffsm: reproduction of Section 4"))
    print(f"wrote {out / 'report.md'} and {out / 'report.html'}")
    return 3 if any(o.failed for o in outcomes) else 0


def check_study(df, study):
    """The treatment study read as the report will read it, before any run starts: a summary
    that the report's treatment section cannot read is bad input (``--study``) now rather
    than after every run has finished."""
    try:
        treatment_section(df, {})
    except Exception as err:
        raise ParameterError(
            "--study",
            f"its summary cannot be read as the treatment study ({type(err).__name__}: "
            f"{' '.join(str(err).split())[:120]})",
            str(study),
        ) from None
    return df


def reusable(task: Task) -> bool:
    """A complete run folder (``is_complete``) written from the task's scenario by this code
    version (ffsm, git commit, Drake, Python)."""
    out = Path(task.out)
    if not is_complete(out, task.log):
        return False
    try:
        on_disk = yaml_load(filename=str(out / "scenario.yaml"))
        written = json.loads((out / "metrics.json").read_text()).get("versions")
    except Exception:
        return False
    return on_disk == yaml_load(data=task.scenario_yaml) and written == run_versions()


def write_replays(runs) -> dict:
    """``replay.html`` in the folder of each REPLAYED run that has a log; key -> path
    relative to the report."""
    done = {}
    for key in REPLAYED:
        if key in runs and runs[key].usable:
            try:
                path = replay(runs[key].outcome.out)
            except Exception as err:  # the report matters more than its replays
                print(
                    f"ffsm reproduce: warning: no replay of {key} ({type(err).__name__}: "
                    f"{' '.join(str(err).split())[:200]})",
                    file=sys.stderr,
                )
                continue
            done[key] = f"runs/{Path(runs[key].outcome.out).name}/{path.name}"
    return done
