"""Shipped scenarios load, build and run; files and shapes as docs/reference/outputs.md documents them."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams import build_diagram, load_scenario, shipped_scenarios, simulate

SHIPPED = [
    "healthy-proposed",
    "healthy-afsmtc",
    "saturated-proposed",
    "saturated-no-compensator",
    "saturated-ftsmc",
    "saturated-anftsmc",
]


# Section 4's six, and the four half-peak twins of the saturated ones (diagrams/halfpeak.py)
HALF_PEAK = ["halfpeak-proposed", "halfpeak-no-compensator", "halfpeak-ftsmc", "halfpeak-anftsmc"]


# the extension point's example (tests/diagrams/test_extension.py)
EXTENSION = ["saturated-computed-torque"]
# robots of their own (tests/diagrams/test_own_robot.py)
OWN_ROBOTS = ["planar-proposed", "dual-arm-proposed", "dual-arm-one-still"]
# end-effector paths (tests/diagrams/test_task_space_run.py)
TASK_SPACE = ["task-space-proposed", "dual-arm-paths"]


def test_shipped_names():
    assert sorted(shipped_scenarios()) == sorted(SHIPPED + HALF_PEAK + EXTENSION + OWN_ROBOTS + TASK_SPACE)


@pytest.mark.parametrize("name", SHIPPED)
def test_loads_and_builds(name):
    s = load_scenario(name)
    assert s.name == name and s.horizon == 10.0 and s.log_period == 1e-3
    diagram, h = build_diagram(s)
    names = {sys.get_name() for sys in diagram.GetSystems()}
    for required in ("plant", "trajectory", "bound", "saturation", "disturbance", "u_plus_d", h.controller.get_name()):
        assert required in names
    dot = diagram.GetGraphvizString(max_depth=1)
    for system in names:
        assert system in dot
    # the saturation loop is not algebraic: Build() would have thrown; and u_c ignores δc
    c = h.controller
    assert not c.HasDirectFeedthrough(c.GetInputPort("delta_c").get_index(), c.GetOutputPort("u_c").get_index())


def test_paper_defaults():
    s = load_scenario("saturated-proposed")
    assert s.actuators.u_max == [60, 50, 35, 25, 25, 20, 30]
    assert s.model.nominal_mass_scale == 0.9
    assert s.controller.proposed.K1 == [1.5, 1.8, 1.5, 1.6, 1.8, 1.8, 1.2]
    assert load_scenario("healthy-proposed").actuators.u_max is None
    assert load_scenario("healthy-afsmtc").controller.proposed.ppc_term is False
    assert load_scenario("saturated-no-compensator").controller.proposed.compensator is False


COMMON = {
    "t": (None,),
    "x": (27,),
    "qd": (7,),
    "dqd": (7,),
    "ddqd": (7,),
    "u_c": (7,),
    "u": (7,),
    "delta_c": (7,),
    "d": (7,),
    "s": (7,),
    "e1": (7,),
    "z": (7,),
    "rho": (7,),
}
OWN = {
    "proposed": {"chat": (3,), "Omega": (7,), "u_eq": (7,), "u_r": (7,), "u_s": (7,)},
    "ftsmc": {"u1": (7,), "u2": (7,), "u3": (7,)},
    "anftsmc": {"u1": (7,), "u2": (7,), "u3": (7,), "c_hat": (3,)},
}


@pytest.mark.parametrize("name", SHIPPED)
def test_short_run_writes_every_file(tmp_path, name):
    """0.15 s of each scenario; the PNGs in one of them only (they cost more than the run)."""
    s = load_scenario(name, {"horizon": 0.15})
    out = tmp_path / name
    plots = name == "saturated-proposed"
    r = simulate(s, out, handle_sigint=False, plots=plots)
    assert r.ok, r.failure
    files = {p.name for p in out.iterdir()}
    assert {"log.npz", "scenario.yaml", "metrics.json"} <= files
    pngs = {
        "position_errors.png",
        "joint_motion.png",
        "velocity_errors.png",
        "torques.png",
        "controller_states.png",
        "base_drift.png",
    }
    assert (pngs <= files) if plots else not (files & pngs)
    log = np.load(out / "log.npz")
    n = len(log["t"])
    assert n == 151 and log["t"][-1] == pytest.approx(0.15)
    for key, shape in {**COMMON, **OWN[s.controller.kind]}.items():
        assert log[key].shape == (n,) + shape[1:] if shape == (None,) else log[key].shape == (n,) + shape, key
    assert_allclose(log["u"], log["u_c"] + log["delta_c"], atol=1e-12)
    if "chat" in log:  # eq. (31) keeps ĉm >= 0 from ĉm(0) = 0, and it adapts
        assert np.all(log["chat"] >= 0) and np.all(log["chat"][-1] > 0)
        assert_allclose(log["Omega"], 0.0)  # Ω(0) = 0 stays 0 (notes point 4)
    assert_allclose(log["e1"], log["x"][:, 7:14] - log["qd"], atol=1e-15)
    m = json.loads((out / "metrics.json").read_text())
    for key in (
        "bound_held",
        "first_violation_t",
        "time_outside_s",
        "max_abs_z",
        "peak_abs_u_c",
        "peak_abs_u",
        "saturated_fraction",
        "partial",
        "failure",
        "simulator",
        "wall_time_s",
        "IAE",
        "ITAE",
        "EC",
        "invariants",
    ):
        assert key in m, key
    assert len(m["max_abs_z"]) == 7 and m["partial"] is False and m["failure"] is None
    assert m["simulator"]["steps"] > 0
    # the resolved scenario reruns to the same scenario
    again = load_scenario(out / "scenario.yaml")
    assert again.to_yaml() == s.to_yaml()


def test_metrics_bound_and_saturation_values(tmp_path):
    """Torque limits of 1 N·m, where the proposed law commands 2.1-17.7 N·m on J1-J6 and
    0.043 N·m on J7 at t = 0 (tests/diagrams/test_wiring.py computes u_c(0) by hand).
    Checked without δc: a clipped joint applies exactly ±1 N·m, so its peak |u| is 1.0
    exactly; the saturated fraction is the fraction of samples whose command exceeds the
    limit; the first sample is clipped on J1-J6 and passed through on J7."""
    s = load_scenario("saturated-proposed", {"horizon": 0.05, "actuators.u_max": "[1, 1, 1, 1, 1, 1, 1]"})
    r = simulate(s, handle_sigint=False)
    L, m = r.logs, r.metrics
    beyond = np.abs(L["u_c"]) > 1.0
    assert_allclose(m["saturated_fraction"], beyond.sum(axis=0) / len(L["t"]), rtol=0, atol=1e-15)
    assert beyond[0].tolist() == [True] * 6 + [False]
    assert_allclose(L["u"][0, :6], np.sign(L["u_c"][0, :6]), rtol=0, atol=0)
    assert L["u"][0, 6] == L["u_c"][0, 6] and 0.01 < abs(L["u"][0, 6]) < 0.1
    for i in range(7):
        if beyond[:, i].any():
            assert m["peak_abs_u"][i] == 1.0, i
        else:
            assert m["peak_abs_u"][i] == np.abs(L["u_c"][:, i]).max() < 1.0, i
    assert m["u_max"] == [1.0] * 7
    assert min(m["saturated_fraction"][:6]) > 0.5


def test_api_raises_value_error_with_the_cli_message():
    with pytest.raises(ValueError) as err:
        load_scenario("saturated-proposed", {"controller.proposed.q": "4"})
    assert str(err.value) == "controller.proposed.q: must be a positive odd integer (got 4)"
    with pytest.raises(ValueError, match=r"^scenario: unknown scenario name"):
        load_scenario("nope")


def test_no_sliver_steps_at_log_times():
    """The default max step (2 ms) is above the 1 ms log period, so the publish times bound
    the step and no one-ulp step is taken to reach them. With the max step equal to the
    period Drake clips the stretched step and then takes a sliver, from t = 1.001 s on
    (this is the regression the default avoids). ANFTSMC at accuracy 1e-5, started at
    t = 0.9 s and run to 1.1 s, takes 1 ms steps only after its first millisecond."""

    def steps(max_step):
        sc = load_scenario(
            "saturated-anftsmc",
            overrides={
                "horizon": 1.1,
                "simulator_config.start_time": 0.9,
                "simulator_config.accuracy": 1e-5,
                "simulator_config.max_step_size": max_step,
            },
        )
        return simulate(sc).metrics["simulator"]["steps"]

    assert load_scenario("saturated-anftsmc").simulator_config.max_step_size > 1e-3
    n_default, n_equal = steps(2e-3), steps(1e-3)
    assert 200 <= n_default <= 203
    assert n_equal >= n_default + 40  # slivers at 1.001, 1.003, ... (one per 2 ms)


PLOTS_LEAVE_MATPLOTLIB_ALONE = r"""
import sys
from pathlib import Path
from ffsm.diagrams.cli import main
assert main(["run", "planar-proposed", "--horizon", "0.02", "--no-plots", "--out", sys.argv[1] + "/a"]) == 0
print("matplotlib after --no-plots:", "matplotlib" in sys.modules)
import matplotlib
matplotlib.use("svg")                      # the user's own choice, e.g. a notebook's backend
assert main(["run", "planar-proposed", "--horizon", "0.02", "--out", sys.argv[1] + "/b"]) == 0
from ffsm.diagrams.sweeps.sweep import sweep
sweep({"scenario": "planar-proposed", "overrides": {"horizon": 0.02}, "grid": {"bound.l0": [2.0, 3.0]}},
      Path(sys.argv[1], "c"), workers=0)
print("backend:", matplotlib.get_backend(), "pyplot:", "matplotlib.pyplot" in sys.modules,
      "pngs:", len(list(Path(sys.argv[1], "b").glob("*.png"))),
      "sweep pngs:", len(list(Path(sys.argv[1], "c", "plots").glob("*.png"))) > 0)
"""


def test_plots_import_matplotlib_only_to_draw_and_keep_the_users_backend(tmp_path):
    """A run without plots never imports matplotlib (a sweep's worker, ``--no-plots``); a run
    with plots, and a sweep's summary plots, draw on pyplot-free figures: the process's
    backend stays the user's."""
    import subprocess
    import sys

    p = subprocess.run(
        [sys.executable, "-c", PLOTS_LEAVE_MATPLOTLIB_ALONE, str(tmp_path)], capture_output=True, text=True, timeout=300
    )
    assert p.returncode == 0, p.stderr[-3000:]
    lines = p.stdout.splitlines()
    assert "matplotlib after --no-plots: False" in lines
    assert "backend: svg pyplot: False pngs: 6 sweep pngs: True" in lines, p.stdout
