"""``ffsm bench``: time scenarios, each in a fresh process. A benchmark, not a test.

Reports wall time of the simulation (excluding start-up and file writing), real-time factor
(simulated / wall), integrator steps, law evaluations per step and wall time per law
evaluation (the whole closed loop's cost divided by the number of law evaluations).
``--check-accuracy`` reruns each scenario at 10× tighter accuracy and compares: the largest
difference of e1 relative to ρ(t), max over t > 1 s of |e1i|/ρi, the bound verdict, and
IAE/ITAE/EC to 3 significant digits. ``--set`` overrides apply to every run (and the
reference is 10× tighter than the overridden accuracy), e.g. to time another integrator.
Returns 3 if any run failed, after printing the table of all of them.

Each timed run is a fresh ``python -m ffsm.diagrams run ...`` process, as a user would start
it, one at a time by default (``jobs``), writing its own folder, read back from disk: start-up
is excluded from the simulation's wall time but nothing of one run warms the next. (Studies
and the reproduction run on the Dask engine instead, ``ffsm.diagrams.sweeps.engine``.)
"""

import concurrent.futures as cf
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ffsm.diagrams.paper.runs import SECTION4
from ffsm.diagrams.scenario import load_scenario, tighter


@dataclass
class Job:
    key: str  # unique label, also the output folder name
    scenario: str  # shipped name or YAML path
    out: Path
    overrides: dict = field(default_factory=dict)
    plots: bool = True


@dataclass
class Done:
    job: Job
    returncode: int
    wall_s: float
    metrics: dict | None

    @property
    def failed(self) -> bool:
        return self.returncode != 0


def command(job: Job) -> list[str]:
    cmd = [sys.executable, "-m", "ffsm.diagrams", "run", str(job.scenario), "--out", str(job.out)]
    for key, value in job.overrides.items():
        cmd += ["--set", f"{key}={value}"]
    if not job.plots:
        cmd.append("--no-plots")
    return cmd


def run_one(job: Job) -> Done:
    """One job in a fresh process; its output (stdout and stderr) in ``<out>.log`` beside it."""
    job.out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with open(job.out.parent / f"{job.key}.log", "w") as log:
        proc = subprocess.run(command(job), stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ))
    wall = time.perf_counter() - t0
    metrics_file = job.out / "metrics.json"
    metrics = json.loads(metrics_file.read_text()) if metrics_file.exists() else None
    return Done(job, proc.returncode, wall, metrics)


def run_all(jobs: list[Job], n_workers: int | None = None, report=None) -> list[Done]:
    """Runs ``jobs`` on ``n_workers`` processes at a time; returns them in submission order."""
    n_workers = n_workers or os.cpu_count() or 1
    report = report or (lambda line: print(line, flush=True))
    order = {j.key: i for i, j in enumerate(jobs)}
    done = []
    with cf.ThreadPoolExecutor(max_workers=n_workers) as pool:
        for fut in cf.as_completed([pool.submit(run_one, j) for j in jobs]):
            d = fut.result()
            report(f"  {d.job.key}: {'ok' if not d.failed else f'exit {d.returncode}'} ({d.wall_s:.1f} s wall)")
            done.append(d)
    return sorted(done, key=lambda d: order[d.job.key])


def _sig3(a, b):
    return bool(np.all(np.abs(np.asarray(a) - np.asarray(b)) <= 5e-4 * np.maximum(np.abs(a), np.abs(b)) + 1e-300))


def compare(run_dir: Path, ref_dir: Path) -> dict:
    """Accuracy check of one run against its tighter reference (both folders on disk)."""
    A, B = np.load(run_dir / "log.npz"), np.load(ref_dir / "log.npz")
    ma = json.loads((run_dir / "metrics.json").read_text())
    mb = json.loads((ref_dir / "metrics.json").read_text())
    n = min(len(A["t"]), len(B["t"]))
    rel = np.abs(A["e1"][:n] - B["e1"][:n]) / A["rho"][:n]
    late = A["t"][:n] > 1.0
    z_a = float(np.max(np.abs(A["z"][:n][late]))) if late.any() else None
    z_b = float(np.max(np.abs(B["z"][:n][late]))) if late.any() else None
    agree = {k: _sig3(ma[k], mb[k]) for k in ("IAE", "ITAE", "EC")}
    return {
        "max_rel_e1_diff": float(rel.max()) if n else None,
        "max_z_after_1s": z_a,
        "max_z_after_1s_ref": z_b,
        "bound_held": ma["bound_held"],
        "bound_held_ref": mb["bound_held"],
        "verdict_agrees": ma["bound_held"] == mb["bound_held"],
        "metrics_agree_3sd": agree,
        "t_common_s": float(A["t"][n - 1]) if n else 0.0,
    }


def bench(scenarios, overrides=None, json_path=None, check_accuracy=False, jobs=1) -> int:
    """Runs ``scenarios`` (default: all of Section 4) with dotted ``overrides`` (values as
    YAML text, as ``--set`` takes them); prints the table, writes ``json_path`` if given."""
    names = list(scenarios) or SECTION4
    base = dict(overrides or {})
    loaded = [load_scenario(name, base) for name in names]  # bad names and overrides fail first
    work = Path(tempfile.mkdtemp(prefix="ffsm-bench-"))
    keys = [f"{i:02d}-{Path(name).stem}" for i, name in enumerate(names)]  # a name twice: two runs
    todo = []
    for name, key, scenario in zip(names, keys, loaded):
        todo.append(Job(key, name, work / key, base, plots=False))
        if check_accuracy:
            todo.append(
                Job(
                    key + "@ref",
                    name,
                    work / (key + "@ref"),
                    tighter(base, scenario.simulator_config.accuracy),
                    plots=False,
                )
            )
    try:  # one process at a time by default: timings are not disturbed by a concurrent run
        done = {d.job.key: d for d in run_all(todo, jobs, report=lambda s: None)}
        rows = _rows(names, keys, done, work, check_accuracy)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    _print(rows)
    if json_path:
        Path(json_path).write_text(json.dumps(rows, indent=2) + "\n")
        print(f"wrote {json_path}")
    return 0 if all(r["exit_code"] == 0 for r in rows) else 3


def _rows(names, keys, done, work, check_accuracy) -> list[dict]:
    rows = []
    for name, key in zip(names, keys):
        d = done[key]
        m = d.metrics
        if m is None:
            rows.append({"scenario": Path(name).stem, "error": f"exit {d.returncode}", "exit_code": d.returncode})
            continue
        sim = m["simulator"]
        row = {
            "scenario": Path(name).stem,
            "t_end_s": m["t_end_s"],
            "wall_s": round(m["wall_time_s"], 3),
            "realtime_factor": round(m["t_end_s"] / m["wall_time_s"], 4) if m["wall_time_s"] else None,
            "steps": sim["steps"],
            "law_evaluations": sim["law_evaluations"],
            "law_evaluations_per_step": round(sim["law_evaluations"] / max(sim["steps"], 1), 3),
            "us_per_law_evaluation": round(1e6 * m["wall_time_s"] / max(sim["law_evaluations"], 1), 1),
            "samples": sim.get("samples"),
            "adaptation": sim.get("adaptation"),
            **_per_sample(m["wall_time_s"], sim),
            "integrator": sim["integrator"],
            "accuracy": sim["accuracy"],
            "law": m["versions"].get("law", "numpy"),
            "complete": m["failure"] is None,
            "failure": m["failure"] and m["failure"]["cause"],
            "exit_code": d.returncode,
        }
        if check_accuracy and done.get(key + "@ref") and done[key + "@ref"].metrics:
            row["accuracy_check"] = {
                "accuracy_ref": done[key + "@ref"].metrics["simulator"]["accuracy"],
                **compare(work / key, work / (key + "@ref")),
            }
        rows.append(row)
    return rows


def _per_sample(wall, sim) -> dict:
    """A sampled run's wall time per sample: all of it, the law's part (inputs, ``compute``
    and its checks, ``law_wall_s``) and the rest (the integrator's stages, the events, the
    logs); empty for a continuous run."""
    if not sim.get("samples"):
        return {}
    per, law = 1e6 * wall / sim["samples"], 1e6 * (sim.get("law_wall_s") or 0.0) / sim["samples"]
    return {
        "us_per_sample": round(per, 1),
        "law_us_per_sample": round(law, 1),
        "rest_us_per_sample": round(per - law, 1),
    }


def _g(value) -> str:
    return "—" if value is None else f"{value:.6g}"


def _print(rows) -> None:
    modes = sorted({r["law"] for r in rows if "law" in r})
    if modes:
        print(f"law: {', '.join(modes)} (numba: compiled, pip install 'ffsm[fast]'; numpy: not compiled)")
    print(
        f"{'scenario':26s} {'t_end':>6s} {'wall s':>8s} {'x real':>7s} {'steps':>7s} {'law/step':>8s} "
        f"{'us/law':>7s}  status"
    )
    for r in rows:
        if "error" in r:
            print(f"{r['scenario']:26s} {r['error']}")
            continue
        status = "complete" if r["complete"] else f"stopped: {r['failure']}"
        print(
            f"{r['scenario']:26s} {r['t_end_s']:6.3g} {r['wall_s']:8.2f} {r['realtime_factor']:7.3f} "
            f"{r['steps']:7d} {r['law_evaluations_per_step']:8.2f} {r['us_per_law_evaluation']:7.1f}  {status}"
        )
        if "us_per_sample" in r:
            print(
                f"{'':26s} sampled ({r['adaptation']}): {r['samples']} samples, {r['us_per_sample']:.1f} us per sample "
                f"(law {r['law_us_per_sample']:.1f}, rest {r['rest_us_per_sample']:.1f})"
            )
        if "accuracy_check" in r:
            c = r["accuracy_check"]
            print(
                f"{'':26s} vs 10x tighter ({c['accuracy_ref']:g}): max |Δe1|/ρ = {_g(c['max_rel_e1_diff'])}, "
                f"max|z| after 1 s {_g(c['max_z_after_1s'])} vs {_g(c['max_z_after_1s_ref'])}, "
                f"verdict agrees: {c['verdict_agrees']}, "
                f"IAE/ITAE/EC agree to 3 s.d.: {c['metrics_agree_3sd']}"
            )
