"""Run scenarios in fresh processes (``python -m ffsm.diagrams run ...``), in parallel.

Used by ``ffsm reproduce`` and ``ffsm bench``: each run is its own process (a clean
interpreter, as a user would start it), writes its own folder, and is read back from disk.
"""

import concurrent.futures as cf
import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class Job:
    key: str                      # unique label, also the output folder name
    scenario: str                 # shipped name or YAML path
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


def tighter(overrides: dict, accuracy: float) -> dict:
    """``overrides`` for the reference twin of a run whose accuracy is ``accuracy``: the same
    run at 10× tighter integrator accuracy (``reproduce --check-accuracy``, ``bench --check-accuracy``)."""
    return {**overrides, "simulator_config.accuracy": repr(accuracy / 10)}


def command(job: Job) -> list[str]:
    cmd = [sys.executable, "-m", "ffsm.diagrams", "run", str(job.scenario), "--out", str(job.out)]
    for key, value in job.overrides.items():
        cmd += ["--set", f"{key}={value}"]
    if not job.plots:
        cmd.append("--no-plots")
    return cmd


def run_one(job: Job) -> Done:
    job.out.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with open(job.out.parent / f"{job.key}.log", "w") as log:
        proc = subprocess.run(command(job), stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ))
    wall = time.perf_counter() - t0
    metrics_file = job.out / "metrics.json"
    metrics = json.loads(metrics_file.read_text()) if metrics_file.exists() else None
    return Done(job, proc.returncode, wall, metrics)


def run_all(jobs: list[Job], n_workers: int | None = None, report=None, then=None) -> list[Done]:
    """Runs ``jobs`` on ``n_workers`` processes at a time; returns them in submission order.
    ``then(done)``, called as each run ends, may return more jobs: they go to the front of
    the queue, in the order returned (a run that needs another's result starts as soon as
    that one is done and a process is free, before jobs that were merely queued earlier)."""
    n_workers = n_workers or os.cpu_count() or 1
    report = report or (lambda line: print(line, flush=True))
    queue, done, order = list(jobs), [], [j.key for j in jobs]
    with cf.ThreadPoolExecutor(max_workers=n_workers) as pool:
        running = set()
        while queue or running:
            while queue and len(running) < n_workers:
                running.add(pool.submit(run_one, queue.pop(0)))
            finished, running = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for fut in finished:
                d = fut.result()
                status = "ok" if not d.failed else f"exit {d.returncode}"
                report(f"  {d.job.key}: {status} ({d.wall_s:.1f} s wall)")
                done.append(d)
                new = list(then(d) or []) if then is not None else []
                order += [j.key for j in new]
                queue[:0] = new
    rank = {key: i for i, key in enumerate(order)}
    return sorted(done, key=lambda d: rank[d.job.key])
