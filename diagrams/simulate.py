"""One run function: scenario → diagram → Simulator → logs, metrics and files.

Nothing is written before the scenario has been validated and the diagram built. Output
files go to a temporary sibling folder that replaces ``out`` in one rename at the end, so
a killed run never leaves a half-written ``log.npz`` nor a folder that mixes two runs.
A failed run (integrator failure, NaN/inf, the bound crossed under ``on_bound_violation:
stop``, SIGINT) keeps its log up to that moment and ``metrics.json`` says ``partial``. A
task_space path that cannot be followed fails before the closed loop starts: the log holds
the plan's samples up to where it stopped (``plan_*``).
"""

import dataclasses as dc
import json
import os
import shutil
import signal
import tempfile
import threading
import time
import traceback
from collections.abc import Callable
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import EventStatus

from ffsm.diagrams import metrics as metrics_mod
from ffsm.diagrams import plots as plots_mod
from ffsm.diagrams.build import build_diagram, collect_logs
from ffsm.diagrams.files import UMASK, check_writable, json_default, save_npz  # noqa: F401 (re-exported)
from ffsm.diagrams.replay import replay as write_replay
from ffsm.diagrams.scenario import Scenario
from ffsm.models.dynamics import all_finite
from ffsm.models.jit import check_env
from ffsm.systems.task_space import plan_logs


@dc.dataclass
class RunResult:
    """What ``simulate`` returns: the scenario, the logs, the metrics and the failure (None
    when the run reached its horizon), and the folder it was written to."""

    scenario: Scenario
    logs: dict  # name -> time-major array; "t" is (N,)
    metrics: dict
    failure: dict | None  # None, or {"cause": ..., "t": ..., "last_state": [...]}
    out: Path | None = None
    replay_error: str | None = None  # why replay.html was not written, when it was asked for

    @property
    def ok(self) -> bool:
        return self.failure is None


class _Watch:
    """Simulator monitor: every step checks for NaN/inf and the bound, reports progress,
    and honours SIGINT. Ends the run by returning ReachedTermination (logs kept).

    Over the accepted steps it keeps the bound's excursions: an excursion is a run of
    consecutive steps with some |z_i| >= 1. ``excursions`` counts them; the first one's
    start (``first_crossing_t``), end and largest |z| are kept apart from the largest |z|
    before it and after it, so that the first crossing and the later ones can each be
    followed as a treatment varies."""

    def __init__(self, diagram, handles, scenario, progress):
        self.diagram, self.h, self.scenario, self.progress = diagram, handles, scenario, progress
        self.stop_on_bound = scenario.on_bound_violation == "stop"
        self.failure = None
        self.interrupted = False
        self.max_abs_z = 0.0
        self.peak_abs_u_c = np.zeros(handles.robot.n)
        self.first_crossing_t = None
        self.excursions = 0
        self.first_excursion_max_abs_z = None
        self.first_excursion_end_t = None
        self.max_abs_z_after_first_excursion = None
        self.max_abs_z_before_first_excursion = None
        self._outside = False
        self.steps = 0
        self.wall0 = time.perf_counter()
        self._next_report = 0.0
        self._guard = scenario.stall_guard
        self._window_t0 = float(scenario.simulator_config.start_time)
        self._initialize_call = True
        self._contexts = None  # (root, plant context, controller context), found on the first call
        self._x_port = handles.plant.get_state_output_port()
        #: sampled: the values are checked in the sample's update (``check``); the per-step
        #: monitor keeps SIGINT, the stall guard and progress, which must see an integrator
        #: that crawls between two samples (it may never reach the next one)
        self.at_samples = handles.controller.sampled is not None
        if self.at_samples:
            handles.controller.sampled.monitor = self.check

    def __call__(self, root):
        # Drake calls the monitor once from Simulator.Initialize() (no step taken): not a step
        if self._initialize_call:
            self._initialize_call = False
        else:
            self.steps += 1
        t = root.get_time()
        if self.at_samples:  # the values are checked at each sample (check): here only the step's
            return self._step_checks(root, t)
        # one Simulator per _Watch (simulate()): the same root context at every step
        if self._contexts is None or self._contexts[0] is not root:
            self._contexts = (
                root,
                self.h.plant.GetMyContextFromRoot(root),
                self.h.controller.GetMyContextFromRoot(root),
            )
        x = self._x_port.Eval(self._contexts[1])
        u_c, z, guarded = self.h.controller.monitor_values(self._contexts[2])
        cause = self.check(t, x, u_c, z, guarded)
        if cause is not None:
            return EventStatus.ReachedTermination(self.diagram, cause)
        return self._step_checks(root, t)

    def check(self, t, x, u_c, z, guarded):
        """The values' checks (finite state and command, the bound's excursions) at an accepted
        step (continuous) or at a sample (sampled: the sampled state, the command computed
        there); the failure's cause, or None."""
        if not all_finite(x):
            return self._fail("non-finite plant state (NaN or inf)", t, x)
        if guarded:
            return self._fail(
                "non-finite torque command u_c (NaN or inf) at an accepted "
                + ("sample" if self.at_samples else "step"),
                t,
                x,
            )
        np.maximum(self.peak_abs_u_c, np.abs(u_c), out=self.peak_abs_u_c)
        mz = float(np.maximum.reduce(np.abs(z)))
        prior = self.max_abs_z
        if mz > prior:
            self.max_abs_z = mz
        if self.excursions:
            self._excursion_step(mz, t)
        if mz >= 1.0 and self.first_crossing_t is None:
            self.first_crossing_t = t
            self.excursions, self._outside, self.first_excursion_max_abs_z = 1, True, mz
            self.max_abs_z_before_first_excursion = prior
            if self.stop_on_bound:
                joint = int(np.argmax(np.abs(z))) + 1
                return self._fail(f"prescribed bound crossed: |z_{joint}| = {mz:.6g} >= 1", t, x)
        return None

    def _step_checks(self, root, t):
        """Every accepted step: SIGINT, the stall guard, progress."""
        if self.interrupted:
            return self._terminate(root, "interrupted (SIGINT)", t)
        if self._guard.steps and self.steps and self.steps % self._guard.steps == 0:
            if t - self._window_t0 < self._guard.min_advance_s:
                return self._terminate(
                    root,
                    f"integrator stalled: {self._guard.steps} steps advanced only "
                    f"{t - self._window_t0:.3g} s (stall_guard)",
                    t,
                )
            self._window_t0 = t
        if self.progress is not None:
            wall = time.perf_counter() - self.wall0
            if wall >= self._next_report:
                self._next_report = wall + 0.5
                self.progress(t, self.scenario.horizon, wall)
        return EventStatus.DidNothing()

    def _terminate(self, root, cause, t):
        x = self._x_port.Eval(self.h.plant.GetMyContextFromRoot(root))
        self._fail(cause, t, x)
        return EventStatus.ReachedTermination(self.diagram, cause)

    def _excursion_step(self, mz, t):
        """Bookkeeping of the excursions after the first crossing (see the class docstring)."""
        outside = mz >= 1.0
        if self.excursions == 1 and self._outside:
            if outside:
                self.first_excursion_max_abs_z = max(self.first_excursion_max_abs_z, mz)
                return
            self.first_excursion_end_t = t
        elif outside and not self._outside:
            self.excursions += 1
        self._outside = outside
        if self.max_abs_z_after_first_excursion is None or mz > self.max_abs_z_after_first_excursion:
            self.max_abs_z_after_first_excursion = mz

    def _fail(self, cause, t, x):
        self.failure = {"cause": cause, "t": float(t), "last_state": [float(v) for v in x]}
        return cause


def simulate(
    scenario: Scenario,
    out=None,
    *,
    progress: Callable | None = None,
    plots: bool = True,
    handle_sigint: bool = True,
    replay: bool = False,
) -> RunResult:
    """Runs ``scenario`` to its horizon, or to its failure (integrator failure, a non-finite
    value, the stall guard, ``on_bound_violation: stop``, Ctrl-C), keeping what it computed.

    Parameters
    ----------
    scenario : Scenario
        The scenario to run (``load_scenario``).
    out : str or Path, optional
        A folder to write ``log.npz``, ``scenario.yaml``, ``metrics.json`` and the plots to
        (atomically: a killed run leaves no half-written folder); None writes nothing.
    progress : callable, optional
        Called as ``progress(t, horizon, wall_seconds)`` about every 0.5 s of wall time as
        the run advances; None reports nothing (``ffsm run`` passes its progress line).
    plots : bool
        Write the PNG plots (with ``out``).
    handle_sigint : bool
        Ctrl-C ends the run as interrupted, its log kept.
    replay : bool
        Also write ``replay.html`` (with ``out``); when it cannot be written the run stays, and
        ``RunResult.replay_error`` says why (``ffsm run`` prints it in its summary line).

    Returns
    -------
    RunResult
        ``logs`` (name → time-major array), ``metrics`` (as ``metrics.json``), ``failure``
        (None, or when and why), ``ok``.
    """
    check_env()  # a value of FFSM_JIT other than 0 and 1: bad input, not a silent default
    scenario.validate()
    if out is not None:
        check_writable(Path(out))
    diagram, handles = build_diagram(scenario)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    root = simulator.get_mutable_context()
    plant_ctx = handles.plant.GetMyMutableContextFromRoot(root)
    handles.plant.SetPositionsAndVelocities(plant_ctx, scenario.initial_state())
    plan = handles.plan  # a task_space path that cannot be followed: no closed loop, its plan is the result
    end = scenario.horizon if plan is None or plan.failure is None else float(scenario.simulator_config.start_time)
    watch = _Watch(diagram, handles, scenario, progress)
    simulator.set_monitor(watch)

    old_handler = None
    if handle_sigint and threading.current_thread() is threading.main_thread():

        def on_sigint(signum, frame):
            watch.interrupted = True

        old_handler = signal.signal(signal.SIGINT, on_sigint)
    # the compiled kernels load here, before the clock: start-up, not the run's cost
    handles.controller.warm_up(handles.controller.GetMyContextFromRoot(root))
    wall0 = time.perf_counter()
    # Wild trial stages of an error-controlled integrator overflow; they are rejected by
    # error control or caught by the monitor, so numpy's warnings would only be noise.
    old_err = np.seterr(over="ignore", invalid="ignore", divide="ignore")
    try:
        simulator.Initialize()
        simulator.AdvanceTo(end)
        if watch.failure is None and end < scenario.horizon:
            x = handles.plant.GetPositionsAndVelocities(plant_ctx)
            watch.failure = {**plan.failure, "last_state": [float(v) for v in x]}
    except Exception as err:  # integrator failure (minimum step, ...) or an error inside a system
        x = handles.plant.GetPositionsAndVelocities(handles.plant.GetMyContextFromRoot(root))
        text = str(err)
        kind = (
            ("integrator failed" if "step" in text.lower() else "simulation error")
            if isinstance(err, RuntimeError)
            else type(err).__name__
        )
        watch.failure = {
            "cause": f"{kind}: " + " ".join(text.split())[:300],
            "t": float(root.get_time()),
            "last_state": [float(v) for v in x],
        }
        inner = traceback.extract_tb(err.__traceback__)[-1:]
        if inner and Path(inner[0].filename).resolve() != Path(__file__).resolve():
            # raised in a system's Python (a controller's compute, ...): where, and the traceback
            f = inner[0]
            watch.failure["cause"] += f" (at {Path(f.filename).name}:{f.lineno} in {f.name})"
            watch.failure["where"] = f"{f.filename}:{f.lineno} in {f.name}"
            watch.failure["traceback"] = "".join(traceback.format_exception(err))[-4000:]
    finally:
        np.seterr(**old_err)
        if old_handler is not None:
            signal.signal(signal.SIGINT, old_handler)
    wall = time.perf_counter() - wall0
    if watch.interrupted and watch.failure is not None:
        watch.failure["interrupted"] = True

    logs = collect_logs(handles, root)
    if plan is not None:
        logs.update(plan_logs(plan, handles.plant, logs["t"], logs["x"]))
        logs.update(
            plan_t=plan.t,
            plan_q=plan.q,
            plan_qdot=plan.qdot,
            plan_sigma_min=plan.sigma_min,
            plan_path_error=plan.path_error,
        )
    integ = simulator.get_integrator()
    sim_stats = {
        "integrator": scenario.simulator_config.integration_scheme,
        "accuracy": scenario.simulator_config.accuracy,
        "max_step_size": scenario.simulator_config.max_step_size,
        "steps": int(integ.get_num_steps_taken()),
        "step_shrinkages": int(
            integ.get_num_step_shrinkages_from_error_control() + integ.get_num_step_shrinkages_from_substep_failures()
        ),
        "derivative_evaluations": int(integ.get_num_derivative_evaluations()),
        "law_evaluations": int(handles.controller.evaluations),
        "law_reused": int(handles.controller.reused),
        "guarded_law_evaluations": int(handles.controller.guarded),
        "sample_period_s": handles.controller.sample_period,
        "samples": int(handles.controller.samples) if handles.controller.sample_period else None,
        "law_evaluations_per_sample": (
            handles.controller.evaluations / handles.controller.samples
            if handles.controller.sample_period and handles.controller.samples
            else None
        ),
        "adaptation": handles.controller.adaptation,
        "law_wall_s": float(handles.controller.law_wall_s) if handles.controller.sample_period else None,
        "smallest_step_s": float(integ.get_smallest_adapted_step_size_taken()) if integ.get_num_steps_taken() else None,
        "largest_step_s": float(integ.get_largest_step_size_taken()) if integ.get_num_steps_taken() else None,
    }
    metrics = metrics_mod.compute(scenario, logs, handles.plant, watch, sim_stats, wall, handles.robot)
    result = RunResult(scenario, logs, metrics, watch.failure)
    if out is not None:
        result.out = write_run(result, Path(out), plots=plots, replay=replay)
    return result


def write_run(result: RunResult, out: Path, *, plots: bool = True, log: bool = True, replay: bool = False) -> Path:
    """Writes every file of a run into ``out`` atomically: into a temporary sibling folder,
    then renamed into place. A previous ``out`` is first moved aside (into a fresh hidden
    sibling) and deleted only once the new folder is in place; if anything fails before
    that, the previous folder is put back and no temporary folder is left."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    os.chmod(tmp, 0o777 & ~UMASK)  # as a folder made by mkdir (mkdtemp's 0700 hid it from others)
    aside = None  # holder folder of the previous run while the new one is renamed in
    try:
        if log:  # a sweep with --no-logs keeps scenario and metrics only
            save_npz(tmp / "log.npz", result.logs)
        (tmp / "scenario.yaml").write_text(result.scenario.to_yaml())
        (tmp / "metrics.json").write_text(json.dumps(result.metrics, indent=2, default=json_default) + "\n")
        if plots:
            plots_mod.plot_run(result.scenario, result.logs, tmp)
        if replay and len(result.logs["t"]):
            try:
                write_replay(result, tmp / "replay.html")
            except Exception as err:  # e.g. no free port for Meshcat: the run itself stays, and says why
                result.replay_error = f"{type(err).__name__}: {' '.join(str(err).split())}"
        if out.exists():
            aside = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
            os.replace(out, aside / out.name)
        try:
            os.replace(tmp, out)
        except BaseException:
            if aside is not None and (aside / out.name).exists() and not out.exists():
                os.replace(aside / out.name, out)  # put the previous run back
            raise
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if aside is not None and not (aside / out.name).exists():  # empty: nothing to keep
            shutil.rmtree(aside, ignore_errors=True)
        raise
    if aside is not None:
        shutil.rmtree(aside, ignore_errors=True)
    return out


def restart_overrides(run_dir, t: float) -> dict:
    """Dotted overrides that restart a run from its logged state at the log sample nearest
    ``t``: start time, plant state and (proposed controller) ĉm and Ω. The integrator's own
    history is not restored, so the continuation is not bit-identical to the original run.

    Parameters
    ----------
    run_dir : str or Path
        A run folder with its ``log.npz``.
    t : float
        The time (s) to restart from.

    Returns
    -------
    dict
        Overrides for ``load_scenario`` (or a sweep's ``overrides``).
    """
    logs = np.load(Path(run_dir) / "log.npz")
    i = int(np.argmin(np.abs(logs["t"] - t)))
    x = np.array(logs["x"][i], float)
    n = (len(x) - 13) // 2
    nq = 7 + n
    x[0:4] /= np.linalg.norm(x[0:4])
    out = {
        "simulator_config.start_time": float(logs["t"][i]),
        "initial.base_pose": x[0:7].tolist(),
        "initial.q": x[7:nq].tolist(),
        "initial.base_velocity": x[nq : nq + 6].tolist(),
        "initial.v": x[nq + 6 :].tolist(),
    }
    if "chat" in logs:
        out["controller.proposed.chat_init"] = np.maximum(logs["chat"][i], 0.0).tolist()
        out["controller.proposed.Omega_init"] = logs["Omega"][i].tolist()
    if "c_hat" in logs:
        out["controller.anftsmc.chat_init"] = np.maximum(logs["c_hat"][i], 0.0).tolist()
    return out
