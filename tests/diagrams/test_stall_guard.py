"""The stall guard (``stall_guard.steps``, ``stall_guard.min_advance_s``) on runs whose step
times are known: a baseline at fixed 1 ms steps (runge_kutta3 without error control, max
step 1 ms: every step ends on a 1 ms log sample, t_k = k ms), and a run whose step collapses.

How the guard counts (diagrams/simulate.py, ``_Watch``): every monitor call after an
integrator step is a step; the one call ``Simulator.Initialize()`` makes at t = 0 is not (it
was counted once, so the first window held N − 1 steps and ``steps: 1`` marked a run
stalled at t = 0). So every window holds N integrator steps, the first one too.
"""

import json
import re
import sys

import numpy as np
import pytest

from ffsm.diagrams import load_scenario, simulate
from ffsm.diagrams.cli import main

N = 10
DT = 1e-3
HORIZON = 0.05
COUNTS_INITIALIZE_CALL = False  # the monitor call from Initialize() is not a step
FIRST_WINDOW_STEPS = N - 1 if COUNTS_INITIALIZE_CALL else N  # integrator steps in the first window


def fixed_steps(**overrides):
    return {
        "horizon": HORIZON,
        "simulator_config.use_error_control": False,
        "simulator_config.max_step_size": DT,
        **overrides,
    }


def test_fixed_step_baseline_steps_on_the_log_grid():
    r = simulate(load_scenario("saturated-ftsmc", fixed_steps(**{"stall_guard.steps": 0})), handle_sigint=False)
    assert r.ok
    assert r.metrics["simulator"]["steps"] == 50 and r.metrics["simulator"]["step_shrinkages"] == 0
    np.testing.assert_allclose(r.logs["t"], np.arange(51) * DT, rtol=0, atol=1e-15)


def test_min_advance_just_below_the_window_advance_completes():
    advance = FIRST_WINDOW_STEPS * DT  # the smallest window advance of the run (later ones: N ms)
    s = load_scenario(
        "saturated-ftsmc", fixed_steps(**{"stall_guard.steps": N, "stall_guard.min_advance_s": advance * (1 - 1e-6)})
    )
    r = simulate(s, handle_sigint=False)
    assert r.ok, r.failure
    assert r.metrics["t_end_s"] == pytest.approx(HORIZON) and r.metrics["simulator"]["steps"] == 50


def test_min_advance_just_above_stops_at_the_window_end_exit_3(tmp_path, capsys):
    advance = FIRST_WINDOW_STEPS * DT
    out = tmp_path / "stall"
    code = main(
        [
            "run",
            "saturated-ftsmc",
            "--out",
            str(out),
            "--no-plots",
            "--horizon",
            str(HORIZON),
            "--set",
            "simulator_config.use_error_control=false",
            "--set",
            f"simulator_config.max_step_size={DT}",
            "--set",
            f"stall_guard.steps={N}",
            "--set",
            f"stall_guard.min_advance_s={advance * (1 + 1e-6)!r}",
        ]
    )
    err = capsys.readouterr().err
    assert code == 3
    assert f"simulation failed at t = {advance:.6g} s" in err and "stalled" in err
    m = json.loads((out / "metrics.json").read_text())
    assert m["partial"] is True and "stall_guard" in m["failure"]["cause"]
    assert m["failure"]["t"] == pytest.approx(advance, abs=1e-12)
    assert m["simulator"]["steps"] == FIRST_WINDOW_STEPS
    log = np.load(out / "log.npz")
    assert log["t"][-1] == pytest.approx(advance, abs=1e-12) and len(log["t"]) == FIRST_WINDOW_STEPS + 1


def test_steps_zero_disables_the_guard():
    """min_advance 10 s cannot be met by any window: with steps 0 the run still completes,
    with steps N it stops at the end of the first window."""
    off = simulate(
        load_scenario("saturated-ftsmc", fixed_steps(**{"stall_guard.steps": 0, "stall_guard.min_advance_s": 10.0})),
        handle_sigint=False,
    )
    assert off.ok and off.metrics["t_end_s"] == pytest.approx(HORIZON)
    on = simulate(
        load_scenario("saturated-ftsmc", fixed_steps(**{"stall_guard.steps": N, "stall_guard.min_advance_s": 10.0})),
        handle_sigint=False,
    )
    assert not on.ok and on.failure["t"] == pytest.approx(FIRST_WINDOW_STEPS * DT, abs=1e-12)


def test_every_window_of_n_integrator_steps_is_measured():
    """Documented: N steps advancing less than min_advance_s. Every 1 ms step advances 1 ms,
    so steps 1 / min_advance 0.5 ms must complete, and steps N / min just below N ms too."""
    for steps, min_advance in ((1, 0.5 * DT), (N, N * DT * (1 - 1e-6))):
        s = load_scenario(
            "saturated-ftsmc", fixed_steps(**{"stall_guard.steps": steps, "stall_guard.min_advance_s": min_advance})
        )
        r = simulate(s, handle_sigint=False)
        assert r.ok, (steps, r.failure)


def test_window_restarts_at_each_window_end(monkeypatch):
    """healthy-proposed with a bound decaying at l0 = 20 1/s: the error reaches it at
    t ≈ 0.018 s and the step collapses from ~1 ms to ~1 µs. Windows of 100 steps, min advance
    1 ms: the first window advances ~18 ms; the guard must fire at the first window that
    advances less than 1 ms measured from the previous window's end (since t = 0 every window
    end is > 1 ms, so a guard that never restarts its window would not fire at all).
    The step times are recorded by wrapping the monitor (the guard itself is not replaced)."""
    sim_mod = sys.modules["ffsm.diagrams.simulate"]
    times = []
    original = sim_mod._Watch.__call__

    def observe(self, root):
        times.append(root.get_time())
        return original(self, root)

    monkeypatch.setattr(sim_mod._Watch, "__call__", observe)
    steps, min_advance = 100, 1e-3
    s = load_scenario(
        "healthy-proposed",
        {"horizon": 0.03, "bound.l0": 20.0, "stall_guard.steps": steps, "stall_guard.min_advance_s": min_advance},
    )
    r = simulate(s, handle_sigint=False)
    assert not r.ok and "stalled" in r.failure["cause"]
    calls = np.array(times)  # calls[0] is the Initialize() call at t = 0
    first_end = steps - 1 if COUNTS_INITIALIZE_CALL else steps  # index in calls of the first window's end
    ends = calls[first_end::steps]
    advances = np.diff(np.r_[0.0, ends])
    k = int(np.argmax(advances < min_advance))
    assert advances[k] < min_advance and k >= 1  # a later window, not the first
    assert np.all(ends > min_advance)  # a window that never restarts would not fire
    assert r.failure["t"] == ends[k]
    assert r.failure["t"] == calls[-1]  # the run ended there
    reported = float(re.search(r"advanced only ([0-9.e+-]+) s", r.failure["cause"]).group(1))
    assert reported == pytest.approx(advances[k], rel=5e-3)
    assert 0.01 < r.failure["t"] < 0.025


@pytest.mark.parametrize("above", [True, False])
def test_sampled_runs_keep_the_guard_per_step_between_samples(above):
    """Sampled, the guard still counts every integrator step, not only the samples: an
    integrator that crawls between two samples may never reach the next one. T = 20 ms over
    fixed 0.5 ms steps: the first window of N = 10 steps closes at 5 ms, between the samples
    at 0 and 20 ms; a min_advance just above 5 ms stops the run there, just below runs on."""
    advance = N * 0.5e-3
    r = simulate(
        load_scenario(
            "saturated-proposed",
            fixed_steps(
                **{
                    "simulator_config.max_step_size": 0.5e-3,
                    "controller.sample_period": 2e-2,
                    "horizon": 0.04,
                    "stall_guard.steps": N,
                    "stall_guard.min_advance_s": advance * (1 + 1e-6 if above else 1 - 1e-6),
                }
            ),
        ),
        plots=False,
    )
    if above:
        assert not r.ok and "stall_guard" in r.failure["cause"]
        assert r.failure["t"] == pytest.approx(advance, abs=1e-12) and r.metrics["simulator"]["steps"] == N
        assert r.metrics["simulator"]["samples"] == 1  # the one at t = 0
    else:
        assert r.ok and r.metrics["simulator"]["steps"] == 80


def test_sampled_run_stops_on_sigint_at_the_next_step():
    """Ctrl-C during a sampled run (sent from the progress line at t = 0): the next
    integrator step ends the run as interrupted, its log kept."""
    import os
    import signal

    sent = []

    def progress(t, horizon, wall):
        if not sent:
            sent.append(t)
            os.kill(os.getpid(), signal.SIGINT)

    sc = load_scenario("saturated-proposed", {"controller.sample_period": 1e-3, "horizon": 0.05})
    r = simulate(sc, plots=False, progress=progress)
    assert sent == [0.0]
    assert not r.ok and r.failure["cause"] == "interrupted (SIGINT)" and r.failure.get("interrupted")
    # after the first step (0.2 ms, the integrator's first trial), before the sample at 1 ms
    assert r.metrics["simulator"]["steps"] == 1 and 0.0 < r.failure["t"] < 1e-3 and r.metrics["partial"] is True
    assert len(r.logs["t"]) >= 1
