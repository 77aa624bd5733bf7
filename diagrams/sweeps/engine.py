"""Runs many resolved scenarios as tasks on a ``dask.distributed`` cluster.

Used by ``ffsm sweep`` and ``ffsm reproduce``. Each task simulates one scenario inside a
worker process and writes its folder atomically (``ffsm.diagrams.simulate.write_run``: a temporary
sibling renamed into place), so a folder that exists is complete and a worker killed in
mid-run leaves nothing that counts as complete; the scheduler then runs the task again on
another worker. Tasks are handed to the scheduler one per worker thread, the next in the
given order as one ends (so a list sorted longest first is scheduled longest first: Dask
would otherwise assign every submitted task to a worker at once, and a worker whose share
ran out sat idle while the other still had several queued — seen in ``ffsm reproduce``).
By default a ``LocalCluster`` of one single-threaded worker process per core is started
here; ``scheduler="tcp://host:port"`` uses an existing cluster instead
(every worker then needs ``ffsm`` installed and the output folder on a shared path);
``workers=0`` runs the tasks one after another in this process, without Dask (for a
debugger, a profiler, or a platform that cannot start worker processes; no retries).
"""

import contextlib
import dataclasses as dc
import json
import os
import shutil
import sys
import time
from collections.abc import Callable
from pathlib import Path

from ffsm.diagrams.scenario import CONTROLLER_KINDS, scenario_from_dict
from ffsm.diagrams.simulate import simulate, write_run
from ffsm.diagrams.yamlio import yaml_load
from ffsm.systems.params import ParameterError
from ffsm.systems.registry import kind_source_hash


@dc.dataclass
class Task:
    key: str  # unique label (sweep: the case id; reproduce: the run name)
    scenario_yaml: str  # the resolved scenario, as `Scenario.to_yaml()`
    out: Path  # the folder the run writes
    log: bool = True  # keep log.npz
    plots: bool = False  # PNG plots of the run
    cost: float = 1.0  # expected run time, relative to the other tasks (progress ETA only)


@dc.dataclass
class Outcome:
    key: str
    out: Path
    exit_code: int  # 0 ran to its horizon, 3 the simulation failed, 2 invalid
    metrics: dict | None
    error: str | None = None  # message of an invalid scenario or an unexpected error
    reused: bool = False  # complete on disk already (resume): not recomputed

    @property
    def failed(self) -> bool:
        return self.exit_code != 0

    @classmethod
    def from_folder(cls, key: str, out: Path, reused: bool = False) -> "Outcome":
        """The outcome of a run folder that is complete on disk (its metrics.json)."""
        metrics = json.loads((Path(out) / "metrics.json").read_text())
        if not isinstance(metrics, dict):
            raise ValueError(f"{Path(out) / 'metrics.json'} holds no mapping of metrics")
        return cls(key, Path(out), 0 if metrics.get("failure") is None else 3, metrics, reused=reused)


def is_complete(out: Path, log: bool = True) -> bool:
    """A run folder that a finished run wrote (exit 0 or 3), with its log when ``log``."""
    out = Path(out)
    return (
        (out / "metrics.json").is_file()
        and (out / "scenario.yaml").is_file()
        and (not log or (out / "log.npz").is_file())
    )


def clean_partial(folder: Path) -> int:
    """Removes the temporary folders a killed run leaves beside its target; returns how many."""
    n = 0
    if Path(folder).is_dir():
        for p in Path(folder).iterdir():
            if p.name.startswith(".") and (".tmp-" in p.name or ".old-" in p.name) and p.is_dir():
                shutil.rmtree(p, ignore_errors=True)
                n += 1
    return n


def run_task(task: Task) -> Outcome:
    """Worker side: one scenario, simulated and written (no SIGINT handler: a worker thread)."""
    try:
        scenario = scenario_from_dict(yaml_load(data=task.scenario_yaml))
        if scenario.controller.kind not in CONTROLLER_KINDS:
            kind_source_hash(scenario.controller.kind)  # a long-lived worker with an edited user kind: refused
        result = simulate(scenario, None, plots=False, handle_sigint=False)
    except ParameterError as err:
        return Outcome(task.key, task.out, 2, None, error=str(err))
    write_run(result, Path(task.out), plots=task.plots, log=task.log)
    return Outcome(task.key, task.out, 0 if result.ok else 3, result.metrics)


def _cluster_client(workers: int | None, scheduler: str | None, connect_timeout: float = 10.0):
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            with dask.config.set({"distributed.comm.timeouts.connect": f"{connect_timeout}s"}):
                client = Client(scheduler, timeout=connect_timeout)
        except (OSError, TimeoutError) as err:
            raise ParameterError(
                "--scheduler", f"cannot reach the scheduler ({' '.join(str(err).split())[:120]})", scheduler
            ) from None
        except ValueError as err:
            raise ParameterError("--scheduler", f"not a scheduler address: {err}", scheduler) from None
        return client, None
    n = workers or os.cpu_count() or 1
    # The workers' own processes must not inherit a numpy/BLAS thread pool per core.
    env = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    # no dashboard (nothing would show its address) and no statistical profiler sampling each
    # worker's stack every 10 ms: a case is one long Python-heavy call that nobody profiles there
    with dask.config.set(
        {
            "distributed.worker.daemon": False,
            "distributed.admin.tick.limit": "1h",
            "distributed.logging.distributed": "error",
            "distributed.worker.profile.enabled": False,
        }
    ):
        cluster = LocalCluster(
            n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, env=env, silence_logs=50
        )
        client = Client(cluster)
    return client, cluster


class _Progress:
    """Progress: a bar on a terminal; a line per 10 % of the cases otherwise. The time left
    is the elapsed time per unit of ``Task.cost`` finished here (cases reused from disk
    took none) times the cost still to run, so that a queue ordered longest first does not
    read as slower than it is."""

    def __init__(self, total: int, label: str, cost_to_run: float, stream=None):
        # the stream of the moment (sys.stderr is replaced under pytest's capture, say)
        self.total, self.label, self.stream = total, label, stream or sys.stderr
        self.tty = self.stream.isatty()
        self.t0 = time.perf_counter()
        self.next = 0.0
        self.cost_left, self.cost_done = float(cost_to_run), 0.0

    def finished(self, cost: float) -> None:
        self.cost_left -= cost
        self.cost_done += cost

    def eta(self, elapsed: float) -> float | None:
        if self.cost_done <= 0.0:
            return None
        return elapsed / self.cost_done * max(self.cost_left, 0.0)

    def __call__(self, done, running, failed, final=False):
        el = time.perf_counter() - self.t0
        frac = done / self.total if self.total else 1.0
        eta = self.eta(el)
        text = f"{self.label}: {done}/{self.total} done, {running} running, {failed} failed, elapsed {el:.0f} s" + (
            f", ~{eta:.0f} s left" if eta is not None and done < self.total else ""
        )
        if self.tty:
            bar = "#" * int(24 * frac) + "." * (24 - int(24 * frac))
            self.stream.write(f"\r[{bar}] {text}   ")
            if final:
                self.stream.write("\n")
            self.stream.flush()
        elif running and frac >= self.next or final and done == self.total and self.next <= 1.0:
            self.next = (int(frac * 10) + 1) / 10
            print(text, file=self.stream, flush=True)


def run_tasks(
    tasks: list[Task],
    *,
    client=None,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = True,
    label: str = "ffsm",
    on_done: Callable | None = None,
    retries: int = 2,
    connect_timeout: float = 10.0,
) -> tuple[list[Outcome], bool]:
    """Runs ``tasks``; returns (outcomes in task order, interrupted). Tasks whose folder is
    complete are not recomputed when ``resume``. A task whose worker died is run again by
    the scheduler (``retries`` times more); one that still fails is an Outcome with its error."""
    outcomes: dict[str, Outcome] = {}
    todo = []
    for parent in {Path(t.out).parent for t in tasks}:  # once per folder, not once per case
        clean_partial(parent)
    for t in tasks:
        if resume and is_complete(t.out, t.log):
            try:
                outcomes[t.key] = Outcome.from_folder(t.key, t.out, reused=True)
                continue
            except (OSError, ValueError):  # a damaged metrics.json: the case runs again
                pass
        todo.append(t)
    tick = _Progress(len(tasks), label, sum(t.cost for t in todo))
    failed = sum(o.failed for o in outcomes.values())
    own = None
    interrupted = False
    if todo and client is None and workers == 0 and scheduler is None:
        interrupted = _run_here(todo, outcomes, tick, on_done)
        failed = sum(o.failed for o in outcomes.values())
    elif todo:
        if client is None:
            client, own = _cluster_client(workers, scheduler, connect_timeout)
            own = (client, own)
        feeder = _Feeder(
            client,
            todo,
            lambda t: client.submit(
                run_task, t, key=f"ffsm-{t.key}-{os.getpid()}-{time.time_ns()}", retries=retries, pure=False
            ),
        )
        try:
            n_threads = feeder.fill()
            tick(len(outcomes), min(len(feeder.pending), n_threads), failed)
            while feeder.pending:
                finished = feeder.wait(timeout=1.0)
                n_threads = feeder.fill()  # the freed threads first, then the bookkeeping
                for fut in finished:
                    t = feeder.items[fut]
                    try:
                        o = fut.result()
                    except Exception as err:  # e.g. KilledWorker after the retries, or a bug
                        o = Outcome(
                            t.key,
                            Path(t.out),
                            3,
                            None,
                            error=f"{type(err).__name__}: {' '.join(str(err).split())[:300]}",
                        )
                    outcomes[t.key] = o
                    failed += o.failed
                    tick.finished(t.cost)
                    if on_done is not None:
                        on_done(o)
                tick(len(outcomes), min(len(feeder.pending), n_threads), failed)
        except KeyboardInterrupt:
            interrupted = True
            with contextlib.suppress(Exception):
                client.cancel(list(feeder.items))
        finally:
            if own is not None:
                with contextlib.suppress(Exception):
                    own[0].close(timeout=10)
                if own[1] is not None:
                    with contextlib.suppress(Exception):
                        own[1].close(timeout=10)
    if interrupted:  # a case that finished while the sweep was being stopped is complete on disk
        for t in todo:
            if t.key not in outcomes and is_complete(t.out, t.log):
                outcomes[t.key] = Outcome.from_folder(t.key, t.out)
    elif todo:  # every case ended: what a worker killed while writing left (its case ran again)
        for parent in {Path(t.out).parent for t in todo}:
            clean_partial(parent)
    tick(len(outcomes), 0, failed, final=True)
    return [outcomes[t.key] for t in tasks if t.key in outcomes], interrupted


class _Feeder:
    """Hands ``items`` to a Dask client in order, one per worker thread in flight (the
    thread count read again at each fill, so a cluster that grows or loses a worker is
    followed); ``submit(item)`` returns its future. ``items`` maps future -> item."""

    def __init__(self, client, items: list, submit: Callable):
        self.client, self.submit = client, submit
        self.queue = list(reversed(items))  # popped from the end: in the given order
        self.pending: set = set()
        self.items: dict = {}

    def fill(self) -> int:
        n_threads = max(sum(self.client.nthreads().values()), 1)
        while self.queue and len(self.pending) < n_threads:
            item = self.queue.pop()
            fut = self.submit(item)
            self.items[fut] = item
            self.pending.add(fut)
        return n_threads

    def wait(self, timeout: float) -> set:
        """The futures that finished (none after ``timeout`` s without one)."""
        from distributed import wait

        try:
            finished, self.pending = wait(self.pending, timeout=timeout, return_when="FIRST_COMPLETED")
        except TimeoutError:
            return set()
        return finished


def _run_here(todo: list[Task], outcomes: dict, tick: "_Progress", on_done: Callable | None) -> bool:
    """``workers=0``: the tasks in this process, in order; returns True when interrupted
    (Ctrl-C: the running case writes nothing, the finished ones stay complete on disk)."""
    failed = sum(o.failed for o in outcomes.values())
    for i, t in enumerate(todo):
        tick(len(outcomes), 1, failed)
        try:
            o = run_task(t)
        except KeyboardInterrupt:
            return True
        except Exception as err:  # as on a worker: one failed case, not a stopped sweep
            o = Outcome(t.key, Path(t.out), 3, None, error=f"{type(err).__name__}: {' '.join(str(err).split())[:300]}")
        outcomes[t.key] = o
        failed += o.failed
        tick.finished(t.cost)
        if on_done is not None:
            on_done(o)
    return False


def _noop(i):
    return i


def scheduler_overhead(n_tasks: int = 400, workers: int = 2) -> dict:
    """Wall time per task of ``n_tasks`` empty tasks on a fresh LocalCluster, handed over as
    ``run_tasks`` does (one per worker thread in flight, the next as one ends): submission,
    scheduling, transfer of the result, the round trip: what the engine adds to each case."""
    client, cluster = _cluster_client(workers, None)
    try:
        client.submit(_noop, -1).result()  # warm the workers
        t0 = time.perf_counter()
        feeder = _Feeder(client, list(range(n_tasks)), lambda i: client.submit(_noop, i, pure=False))
        feeder.fill()
        while feeder.pending:
            for fut in feeder.wait(timeout=60.0):
                fut.result()
            feeder.fill()
        wall = time.perf_counter() - t0
    finally:
        client.close()
        cluster.close()
    return {"tasks": n_tasks, "workers": workers, "wall_s": wall, "per_task_ms": 1e3 * wall / n_tasks}
