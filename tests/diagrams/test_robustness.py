"""Numerical faults keep what was computed; invariants; determinism; atomic writes."""

import json

import numpy as np
import pytest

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
    """Tighten ρ so the start is inside but the error cannot follow: the run stops at the crossing."""
    s = load_scenario("healthy-afsmtc", {"horizon": 1.0, "on_bound_violation": "stop"})
    r = simulate(s, handle_sigint=False)
    assert not r.ok and "prescribed bound crossed" in r.failure["cause"]
    assert r.metrics["first_violation_t"] == pytest.approx(r.failure["t"])
    assert r.metrics["bound_held"] is False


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
    simulate(s, out, handle_sigint=False)
    (out / "stale.txt").write_text("from an older run")
    simulate(s, out, plots=False, handle_sigint=False)
    assert not (out / "stale.txt").exists()  # the folder holds one run only
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]  # no temporary left behind
