"""The sampled-data controller (controller.sample_period): held commands, sample instants,
law computations counted exactly, no algebraic loop, bad periods and delays."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams import build_diagram, load_scenario, simulate
from ffsm.diagrams.cli import main
from ffsm.models import initial_state
from ffsm.systems.baselines import FTSMCController
from ffsm.systems.ppc_controller import FixedTimePPCController


def test_held_command_changes_only_at_samples_and_equals_the_law_there():
    """T = 4 ms, 1 ms log. Drake publishes the log at kT before the update at kT, so the log
    shows at t = kT + 1, 2, 3 ms the command computed at kT, and at (k+1)T still that one.
    At two samples the held u_c equals the continuous law evaluated at that sample's state and
    the controller's states the sample wrote (discrete adaptation: logged from kT + 1 ms)."""
    sc = load_scenario("healthy-proposed", {"horizon": 0.1, "controller.sample_period": 4e-3})
    r = simulate(sc, None, plots=False, handle_sigint=False)
    t, u = r.logs["t"], r.logs["u_c"]
    k = np.rint(t / 1e-3).astype(int)
    for j in range(len(t) - 1):
        same_hold = (k[j] - 1) // 4 == (k[j + 1] - 1) // 4
        if k[j] >= 1 and same_hold:
            assert np.array_equal(u[j], u[j + 1]), t[j]
    changes = [k[j + 1] for j in range(len(t) - 1) if not np.array_equal(u[j], u[j + 1])]
    assert changes and all((c - 1) % 4 == 0 for c in changes)  # first new value one log sample after kT
    assert r.metrics["simulator"]["samples"] == 25  # t = 0, 4, ..., 96 ms
    assert r.metrics["simulator"]["law_evaluations"] == 25 + 1  # + the initialization event
    # the command at samples k = 5 (20 ms) and 12 (48 ms): the continuous law at the logged state
    ctrl = FixedTimePPCController(nominal=None)
    for ks in (5, 12):
        i = int(np.flatnonzero(k == 4 * ks)[0])  # the state at t = kT (published before the update)
        x = r.logs["x"][i]
        ctx = ctrl.CreateDefaultContext()
        for name, key in (("x", "x"), ("q_d", "qd"), ("qdot_d", "dqd"), ("qddot_d", "ddqd"), ("rho", "rho")):
            ctrl.GetInputPort(name).FixValue(ctx, r.logs[key][i] if key != "x" else x)
        ctrl.GetInputPort("delta_c").FixValue(ctx, np.zeros(7))
        ctx.SetContinuousState(np.r_[r.logs["chat"][i + 1], r.logs["Omega"][i + 1]])
        assert_allclose(u[i + 1], ctrl.GetOutputPort("u_c").Eval(ctx), rtol=1e-9, atol=1e-10)


def test_initial_command_is_the_law_at_the_initial_state_and_delay_shifts_the_hold():
    sc = load_scenario(
        "saturated-ftsmc", {"horizon": 0.02, "controller.sample_period": 4e-3, "controller.compute_delay": 2e-3}
    )
    r = simulate(sc, None, plots=False, handle_sigint=False)
    ctrl = FTSMCController(sc.controller.ftsmc)
    ctx = ctrl.CreateDefaultContext()
    for name, key in (("x", "x"), ("q_d", "qd"), ("qdot_d", "dqd"), ("qddot_d", "ddqd"), ("rho", "rho")):
        ctrl.GetInputPort(name).FixValue(ctx, r.logs[key][0])
    ctrl.GetInputPort("delta_c").FixValue(ctx, np.zeros(7))
    assert_allclose(r.logs["u_c"][0], ctrl.GetOutputPort("u_c").Eval(ctx), rtol=1e-12)  # not zero
    k = np.rint(r.logs["t"] / 1e-3).astype(int)
    u = r.logs["u_c"]
    changes = [int(k[j + 1]) for j in range(len(k) - 1) if not np.array_equal(u[j], u[j + 1])]
    assert changes and all(c % 4 == 3 for c in changes), changes  # applied from kT + 2 ms, logged 1 ms later
    assert r.metrics["simulator"]["law_evaluations"] == r.metrics["simulator"]["samples"] + 1 == 6


def test_no_algebraic_loop_and_delta_c_reaches_only_derivatives():
    sc = load_scenario("saturated-proposed", {"controller.sample_period": 1e-3})
    diagram, h = build_diagram(sc)
    c = h.controller
    for i in range(c.num_output_ports()):
        for j in range(c.num_input_ports()):
            if c.get_input_port(j).get_name() == "delta_c":
                assert not c.HasDirectFeedthrough(j, i)
        if c.get_output_port(i).get_name() not in (*c.LIVE_OUTPUTS, "log"):  # log stacks e1, z
            # held outputs do not feed through from x either: a hold breaks every loop
            assert not c.HasDirectFeedthrough(0, i), c.get_output_port(i).get_name()
    ctx = diagram.CreateDefaultContext()
    h.plant.SetPositionsAndVelocities(h.plant.GetMyMutableContextFromRoot(ctx), initial_state())
    diagram.EvalTimeDerivatives(ctx)  # evaluates without a loop error


@pytest.mark.parametrize(
    "args, message",
    [
        (["--set", "controller.sample_period=0"], "controller.sample_period: must be > 0"),
        (["--set", "controller.sample_period=.nan"], "controller.sample_period: must be a finite number"),
        (["--set", "controller.sample_period=.inf"], "controller.sample_period: must be a finite number"),
        (["--set", "controller.sample_period=-1e-3"], "controller.sample_period: must be > 0"),
        (["--set", "controller.sample_period=20", "--horizon", "1"], "controller.sample_period: must be <= horizon"),
        (
            ["--set", "controller.sample_period=1e-3", "--set", "controller.compute_delay=2e-3"],
            "controller.compute_delay: must lie in [0, sample_period",
        ),
        (["--set", "controller.compute_delay=1e-3"], "controller.compute_delay: must be 0 unless"),
        (["--set", "controller.adaptation=discrete"], "controller.adaptation: must be null unless"),
        (["--set", "controller.adaptation=continuous"], "controller.adaptation: must be null unless"),
        (
            ["--set", "controller.sample_period=1e-3", "--set", "controller.adaptation=euler"],
            "controller.adaptation: must be one of discrete, continuous",
        ),
        (
            [
                "--set",
                "controller.sample_period=1e-3",
                "--set",
                "controller.adaptation=discrete",
                "--set",
                "controller.compute_delay=1.5e-3",
            ],
            "controller.compute_delay: must lie in [0, sample_period",
        ),
    ],
)
def test_bad_period_or_delay_is_bad_input(tmp_path, capsys, args, message):
    """Through the command's main (a real subprocess of the same path: tests/diagrams/test_cli.py)."""
    code = main(["run", "saturated-ftsmc", "--out", str(tmp_path / "o"), *args])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert not (tmp_path / "o").exists()
