"""Numerical faults keep what was computed; invariants; determinism; atomic writes."""

import json
import os
import re
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams import load_scenario, simulate
from ffsm.diagrams.cli import main
from ffsm.systems.ppc_controller import FixedTimePPCController


def inject(monkeypatch, after, kind):
    original = FixedTimePPCController.compute

    def faulty(self, *args):
        law = original(self, *args)
        if self.evaluations > after:
            if kind == "raise":
                raise RuntimeError("injected integrator fault")
            law.u_c = law.u_c * np.nan
            # a fault that ignores the inputs is not the pure function the law cache assumes:
            # forget the kept laws, so that no stage is served one computed before the fault
            self._last = self._anchor = None
        return law

    monkeypatch.setattr(FixedTimePPCController, "compute", faulty)


@pytest.mark.parametrize("kind,cause", [("raise", "injected integrator fault"), ("nan", "non-finite torque")])
def test_fault_keeps_partial_log(tmp_path, monkeypatch, capsys, kind, cause):
    inject(monkeypatch, 600, kind)
    out = tmp_path / "f"
    code = main(["run", "healthy-proposed", "--horizon", "1", "--out", str(out), "--no-plots"])
    err = capsys.readouterr().err
    assert code == 3
    assert "simulation failed at t =" in err and cause in err
    m = json.loads((out / "metrics.json").read_text())
    assert m["partial"] is True and cause in m["failure"]["cause"]
    if kind == "raise":  # raised in a system's Python: the line, and the traceback kept
        line = next(
            i
            for i, text in enumerate(open(__file__).read().splitlines(), 1)
            if 'raise RuntimeError("injected integrator fault")' in text
        )
        assert m["failure"]["where"] == f"{__file__}:{line} in faulty"
        assert f"(at test_robustness.py:{line} in faulty)" in err
        assert m["failure"]["traceback"].rstrip().endswith("RuntimeError: injected integrator fault")
    else:  # caught by the monitor at an accepted step: no Python frame to show
        assert "where" not in m["failure"]
    log = np.load(out / "log.npz")
    assert 0.02 < log["t"][-1] < 1.0
    assert m["failure"]["t"] >= log["t"][-1] - 1e-3
    assert np.all(np.isfinite(log["x"]))


def test_stall_guard_ends_run(tmp_path):
    s = load_scenario("healthy-proposed", {"horizon": 1.0, "stall_guard.steps": 50, "stall_guard.min_advance_s": 10.0})
    r = simulate(s, handle_sigint=False)
    assert not r.ok and "stalled" in r.failure["cause"]
    assert r.metrics["partial"] and abs(r.metrics["simulator"]["steps"] - 50) <= 1


def test_stop_on_bound_violation(tmp_path):
    """Tighten ρ: l0 = 20 1/s instead of 2.5, so ρ(0) = 0.15 still holds the start but the
    error cannot follow. With the paper's bound the proposed controller keeps |e1| < ρ over
    the same 30 ms; with the tightened one and ``on_bound_violation: stop`` the run stops at
    the crossing (t ≈ 0.018 s), and the state it stopped in is outside ρ(t) recomputed by
    hand from the tightened formula."""
    from section4 import reference

    common = {"horizon": 0.03, "on_bound_violation": "stop"}
    paper = simulate(load_scenario("healthy-proposed", common), handle_sigint=False)
    assert paper.ok and paper.metrics["bound_held"] is True and paper.metrics["t_end_s"] == pytest.approx(0.03)

    def rho_tight(t):
        return (0.15 - 5e-6) * np.exp(-20.0 * t) + 5e-6

    r = simulate(load_scenario("healthy-proposed", {**common, "bound.l0": 20.0}), handle_sigint=False)
    assert_allclose(r.logs["rho"], np.outer(rho_tight(r.logs["t"]), np.ones(7)), rtol=1e-14)  # ρ really tightened
    assert not r.ok and "prescribed bound crossed" in r.failure["cause"]
    t = r.failure["t"]
    assert 0.01 < t < 0.025
    assert r.metrics["first_violation_t"] == t and r.metrics["bound_held"] is False
    assert r.logs["t"][-1] <= t < 0.03  # stopped there
    joint = int(re.search(r"\|z_(\d)\|", r.failure["cause"]).group(1)) - 1
    q = np.array(r.failure["last_state"])[7:14]
    z = (q - reference(t)[0]) / rho_tight(t)
    assert abs(z[joint]) >= 1.0 and abs(z[joint]) == pytest.approx(np.abs(z).max())
    reported = float(re.search(r"= ([0-9.e+-]+) >= 1", r.failure["cause"]).group(1))
    assert reported == pytest.approx(abs(z[joint]), rel=1e-5)


def test_deterministic_bit_identical_logs(tmp_path):
    s = load_scenario("saturated-proposed", {"horizon": 0.2})
    simulate(s, tmp_path / "a", plots=False, handle_sigint=False)
    simulate(s, tmp_path / "b", plots=False, handle_sigint=False)
    assert (tmp_path / "a" / "log.npz").read_bytes() == (tmp_path / "b" / "log.npz").read_bytes()


def test_momentum_invariant_saturated_1s():
    s = load_scenario("saturated-proposed", {"horizon": 1.0})
    r = simulate(s, handle_sigint=False)
    inv = r.metrics["invariants"]
    assert inv["momentum_scale"] > 1.0  # the arm moves (Σ m_i ‖v_i‖, kg·m/s)
    assert inv["linear_momentum_drift_rel"] < 1e-6
    assert inv["angular_momentum_drift_rel"] < 1e-6
    assert inv["quaternion_norm_drift"] < 1e-9
    assert inv["base_attitude_drift_rad"] > 1e-5  # the base really reacts (free-floating)


def test_rerun_replaces_folder_atomically(tmp_path):
    out = tmp_path / "r"
    s = load_scenario("healthy-afsmtc", {"horizon": 0.05})
    simulate(s, out, plots=False, handle_sigint=False)
    (out / "stale.txt").write_text("from an older run")
    simulate(s, out, plots=False, handle_sigint=False)
    assert not (out / "stale.txt").exists()  # the folder holds one run only
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]  # no temporary left behind
    # the folder has the mode mkdir gives under this umask (not mkdtemp's 0700: others on a
    # shared disk read the runs of a sweep), as its files have
    umask = os.umask(0o022)
    os.umask(umask)
    assert (out.stat().st_mode & 0o777) == 0o777 & ~umask
    assert ((out / "metrics.json").stat().st_mode & 0o777) == 0o666 & ~umask


def _snapshot(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.fixture(scope="module")
def two_runs():
    """Two short runs that differ (horizons 0.02 s and 0.03 s), nothing written."""
    runs = [simulate(load_scenario("healthy-afsmtc", {"horizon": h}), handle_sigint=False) for h in (0.02, 0.03)]
    assert runs[0].metrics["t_end_s"] != runs[1].metrics["t_end_s"]
    return runs


def test_plot_failure_mid_run_keeps_the_old_folder(tmp_path, monkeypatch):
    """plot_run raises after writing one PNG into the temporary folder: the previous run's
    folder is untouched (same files, same bytes) and no temporary folder is left."""
    from ffsm.diagrams import plots

    out = tmp_path / "r"
    simulate(load_scenario("healthy-afsmtc", {"horizon": 0.02}), out, plots=False, handle_sigint=False)
    before = _snapshot(out)
    original = plots.plot_run

    def half_then_fail(scenario, logs, folder):
        (folder / "position_errors.png").write_bytes(b"half a plot")
        raise RuntimeError("disk full while plotting")

    monkeypatch.setattr(plots, "plot_run", half_then_fail)
    with pytest.raises(RuntimeError, match="disk full"):
        simulate(load_scenario("healthy-afsmtc", {"horizon": 0.03}), out, handle_sigint=False)
    assert _snapshot(out) == before
    assert json.loads((out / "metrics.json").read_text())["t_end_s"] == pytest.approx(0.02)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]
    assert original is not plots.plot_run  # the patch was in force


@pytest.mark.parametrize("failing_call", [1, 2])
def test_rename_failure_restores_the_old_folder(tmp_path, monkeypatch, two_runs, failing_call):
    """write_run renames twice: the old folder aside (call 1), the new one in (call 2). If
    either fails, the old folder is back in place, intact, and nothing else is left."""
    write_run = sys.modules["ffsm.diagrams.simulate"].write_run
    out = tmp_path / "r"
    write_run(two_runs[0], out, plots=False)
    before = _snapshot(out)
    real_replace, calls = os.replace, []

    def replace(src, dst):
        calls.append((str(src), str(dst)))
        if len(calls) == failing_call:
            raise OSError(28, "No space left on device (injected)")
        return real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError, match="injected"):
        write_run(two_runs[1], out, plots=False)
    monkeypatch.setattr(os, "replace", real_replace)
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]
    assert calls[0][0] == str(out) and len(calls) == (1 if failing_call == 1 else 3)  # 3: the restore
    # and with the renames working again the new run replaces the old one
    write_run(two_runs[1], out, plots=False)
    assert json.loads((out / "metrics.json").read_text())["t_end_s"] == pytest.approx(0.03)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]


def test_saturated_proposed_runs_past_the_old_stall():
    """The shipped main scenario, restarted from its state at t = 4.3 s (a saved 1 ms log
    sample of a full run), runs past t = 4.5 s without stalling: with the barrier clamped at
    margin 1e-6 the stall guard ends it at t = 4.368 s (the barrier-margin study)."""
    import json
    from pathlib import Path

    from ffsm.diagrams import load_scenario, simulate

    data = json.loads((Path(__file__).parent.parent / "data" / "saturated-proposed-t4.3.json").read_text())
    over = {k: json.dumps(v) if isinstance(v, list) else v for k, v in data["overrides"].items()}
    r = simulate(load_scenario("saturated-proposed", {**over, "horizon": 4.55}), None, plots=False, handle_sigint=False)
    assert r.ok, r.failure
    assert r.logs["t"][0] == 4.3 and r.logs["t"][-1] == 4.55
    assert r.scenario.controller.proposed.barrier_margin == 1e-4
