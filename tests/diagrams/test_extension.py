"""The extension point: a user's controller by import path and by entry point, its
parameters validated like the shipped ones, and the shipped computed-torque example."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams import load_scenario, simulate
from ffsm.diagrams.cli import main
from ffsm.diagrams.scenario import scenario_from_dict
from ffsm.systems.params import ParameterError

DATA = Path(__file__).resolve().parents[1] / "data"
USER_KIND = "user_controller:IntegralComputedTorque"


@pytest.fixture
def user_path(monkeypatch):
    monkeypatch.syspath_prepend(str(DATA))


def test_import_path_kind_runs_through_ffsm_run(user_path, tmp_path, capsys):
    """`ffsm run` with the kind named by import path: exit 0, its own output and state logged,
    ξ (the kind's continuous state, ξ̇ = e1) equal to the integral of the logged e1."""
    out = tmp_path / "run"
    assert (
        main(
            [
                "run",
                "saturated-ftsmc",
                "--horizon",
                "0.2",
                "--out",
                str(out),
                "--no-plots",
                "--set",
                f"controller.kind={USER_KIND}",
                "--set",
                "controller.params={Kp: 100, Kd: 20, Ki: 5}",
            ]
        )
        == 0
    )
    ran = load_scenario(str(out / "scenario.yaml"))  # the folder's scenario reloads as it ran
    assert ran.controller.kind == USER_KIND and ran.controller.params.Ki == 5.0
    L = np.load(out / "log.npz")
    assert {"xi", "e1", "z", "u_c"} <= set(L.files)
    t, e1, xi = L["t"], L["e1"], L["xi"]
    trapezoid = np.concatenate([np.zeros((1, 7)), np.cumsum(0.5 * (e1[1:] + e1[:-1]) * np.diff(t)[:, None], 0)])
    assert_allclose(xi, trapezoid, atol=2e-7)  # 1 ms trapezoid error ~ h² |ë1| t / 12
    assert np.abs(xi[-1]).min() > 1e-3  # a real integral, not zeros
    assert_allclose(L["e1"], L["x"][:, 7:14] - L["qd"], atol=1e-15)  # the base filled e1 and z
    assert_allclose(L["z"], L["e1"] / L["rho"], rtol=1e-12)


def test_import_path_kind_in_a_two_case_sweep(user_path, dask_client, tmp_path):
    """The same kind on the Dask workers (they import it by path too), one case per Ki."""
    from ffsm.diagrams.sweeps.sweep import sweep

    dask_client.run(lambda p=str(DATA): __import__("sys").path.insert(0, p))
    spec = {
        "scenario": "saturated-ftsmc",
        "overrides": {"horizon": 0.1, "controller.kind": USER_KIND},
        "grid": {"controller.params.Ki": [0.0, 50.0]},
    }
    df = sweep(spec, tmp_path / "sw", client=dask_client, plots=False)
    assert list(df["status"]) == ["ok", "ok"] and df["id"].is_unique
    iae = [np.load(tmp_path / "sw" / "cases" / i / "log.npz")["e1"] for i in df["id"]]
    assert not np.array_equal(iae[0], iae[1])  # Ki reached the controller


@pytest.mark.parametrize(
    "over, message",
    [
        ({"controller.params.Kq": 1}, "controller.params.Kq: unknown key; allowed: Kp, Kd, Ki, label"),
        ({"controller.params.Ki": "high"}, "controller.params.Ki: must be a number"),
        ({"controller.params.label": 3}, "controller.params.label: must be a string"),
        ({"controller.params": [1, 2]}, "controller.params: must be a mapping"),
    ],
)
def test_user_params_validated_like_shipped_ones(user_path, tmp_path, capsys, over, message):
    args = ["run", "saturated-ftsmc", "--out", str(tmp_path / "o"), "--set", f"controller.kind={USER_KIND}"]
    for k, v in over.items():
        args += ["--set", f"{k}={v}"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "o").exists()


def test_a_user_kind_sampled_at_200_hz(user_path):
    """controller.sample_period works for a user's kind with no code of its own: the law once
    per sample (plus the initial one), its command held between samples."""
    s = load_scenario(
        "saturated-ftsmc", {"horizon": 0.05, "controller.kind": USER_KIND, "controller.sample_period": 5e-3}
    )
    r = simulate(s, handle_sigint=False)
    assert r.ok and r.metrics["simulator"]["samples"] == 10
    assert r.metrics["simulator"]["law_evaluations"] == 11
    # the 1 ms log holds each command for five log samples; Drake publishes the log at kT
    # before the update at kT, so a new command shows from kT + 1 ms (k = 1 … 9 within 0.05 s)
    t, u = r.logs["t"], r.logs["u_c"]
    changed = t[1:][np.any(np.diff(u, axis=0) != 0, axis=1)]
    assert_allclose(changed, 5e-3 * np.arange(1, 10) + 1e-3, atol=1e-9)


def test_register_and_a_broken_entry_point(monkeypatch):
    from ffsm.systems import registry
    from ffsm.systems.examples.computed_torque import ComputedTorqueController

    class Broken:
        name, value, dist = "broken-ctl", "nowhere.module:X", None

        def load(self):
            raise ImportError("No module named 'nowhere'")

    monkeypatch.setattr(registry, "_entry_points", lambda: {"broken-ctl": Broken()})  # the cached scan, replaced
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))
    with pytest.raises(
        ParameterError,
        match=r"controller.kind: entry point 'broken-ctl' of an installed package "
        r"\(nowhere.module:X\) cannot be loaded \(ImportError",
    ):
        registry.resolve_kind("broken-ctl")
    listed = {k.name: k for k in registry.kinds()}
    assert listed["broken-ctl"].source == "broken entry point" and "cannot be loaded" in listed["broken-ctl"].summary
    registry.register("my-ct", ComputedTorqueController)
    s = load_scenario(
        "saturated-ftsmc",
        {"horizon": 0.01, "controller.kind": "my-ct", "controller.params.Kp": "[50, 50, 50, 50, 50, 50, 50]"},
    )
    assert s.controller.params.Kp == [50.0] * 7 and registry.resolve_kind("my-ct").source == "registered"


def test_params_without_defaults_must_be_given(user_path, capsys, tmp_path):
    s = load_scenario(
        "saturated-ftsmc", {"controller.kind": "user_controller:RequiredGain", "controller.params.gain": "40"}
    )
    assert s.controller.params.gain == 40.0 and s.controller.params.Kd == 20.0
    assert (
        main(
            [
                "run",
                "saturated-ftsmc",
                "--out",
                str(tmp_path / "o"),
                "--set",
                "controller.kind=user_controller:RequiredGain",
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert "controller.params.gain: must be given (RequiredParams has no default for it)" in err, err


def test_registered_and_bad_kinds():
    from ffsm.systems.controller_base import JointSpaceController
    from ffsm.systems.registry import register, resolve_kind

    k = resolve_kind("computed-torque")
    assert k.source == "entry point of ffsm" and k.cls.__name__ == "ComputedTorqueController"
    with pytest.raises(ParameterError, match="controller.kind: .*Params must be a dataclass"):
        register("bad", type("NoParams", (JointSpaceController,), {}))
    with pytest.raises(ParameterError, match="has no 'Nope'"):
        resolve_kind("ffsm.systems.params:Nope")


# ------------------------------------------------------------------ the shipped example


def _example(**params):
    from ffsm.models.plant import make_nominal_plant
    from ffsm.systems.examples.computed_torque import ComputedTorqueController, ComputedTorqueParams

    return ComputedTorqueController(ComputedTorqueParams(**params), nominal=make_nominal_plant(0.9))


def test_example_command_equals_its_formula(rng):
    """u_c = H0 (q̈_d − Kd e2 − Kp e1) + c0 at two states, with per-joint gains; H0, c0 of the
    nominal model (cross-checked against Pinocchio in tests/models/test_dynamics.py)."""
    from ffsm.models.plant import BASE_POSE0, PAPER_Q0

    Kp, Kd = [100.0, 80, 60, 50, 40, 30, 20], [20.0, 18, 16, 14, 12, 10, 8]
    c = _example(Kp=Kp, Kd=Kd)
    ctx = c.CreateDefaultContext()
    for _ in range(2):
        q = np.asarray(PAPER_Q0) + rng.uniform(-0.1, 0.1, 7)
        x = np.concatenate([BASE_POSE0, q, rng.uniform(-0.05, 0.05, 6), rng.uniform(-0.3, 0.3, 7)])
        q_d, qd_d, qdd_d = q + rng.uniform(-0.05, 0.05, 7), rng.uniform(-0.2, 0.2, 7), rng.uniform(-1, 1, 7)
        for name, val in (
            ("x", x),
            ("q_d", q_d),
            ("qdot_d", qd_d),
            ("qddot_d", qdd_d),
            ("rho", np.full(7, 0.15)),
            ("delta_c", np.zeros(7)),
        ):
            c.GetInputPort(name).FixValue(ctx, val)
        e1, e2 = q - q_d, x[20:27] - qd_d
        H0, c0 = c.nominal_dynamics(x)
        expected = H0 @ (qdd_d - np.array(Kd) * e2 - np.array(Kp) * e1) + c0
        assert_allclose(c.GetOutputPort("u_c").Eval(ctx), expected, rtol=1e-12, atol=1e-12)
        assert_allclose(c.GetOutputPort("v_cmd").Eval(ctx), qdd_d - np.array(Kd) * e2 - np.array(Kp) * e1, rtol=1e-13)
        assert_allclose(c.GetOutputPort("z").Eval(ctx), e1 / 0.15, rtol=1e-13)


@pytest.mark.parametrize("scale, bound", [(1.0, 2e-4), (0.9, None)])
def test_example_closed_loop_is_the_linear_error_dynamics(scale, bound):
    """H0 = H*, healthy actuators, no disturbance: ë1 + Kd ė1 + Kp e1 = 0 along 0.2 s (central
    differences of ė1 = e2 on the 1 ms log; measured 4.9e-5 of max |Kp e1|). With the 90 %
    nominal model the identity breaks (measured 0.11)."""
    s = scenario_from_dict(
        {
            "name": "ct",
            "horizon": 0.2,
            "model": {"nominal_mass_scale": scale},
            "disturbance": {"enabled": False},
            "controller": {"kind": "computed-torque"},
            "simulator_config": {"accuracy": 1e-8, "max_step_size": 1e-3},
        }
    )
    L = simulate(s, handle_sigint=False).logs
    t, e1, e2 = L["t"], L["e1"], L["x"][:, 20:27] - L["dqd"]
    de2 = (e2[2:] - e2[:-2]) / (t[2:] - t[:-2])[:, None]
    r = np.abs(de2 + 20 * e2[1:-1] + 100 * e1[1:-1]).max() / np.abs(100 * e1).max()
    assert r < bound if bound else r > 1e-2, r


def test_law_as_a_mapping_gets_e1_and_z():
    """A compute() that returns a mapping without e1, z: the base completes it."""
    from ffsm.systems.controller_base import JointSpaceController

    c = _example()
    law = JointSpaceController._finish(
        c,
        {"u_c": np.ones(7)},
        (
            np.concatenate([np.zeros(7), np.arange(7.0), np.zeros(13)]),
            np.ones(7),
            np.zeros(7),
            np.zeros(7),
            np.full(7, 2.0),
            np.zeros(0),
        ),
    )
    assert isinstance(law, SimpleNamespace)
    assert_allclose(law.e1, np.arange(7.0) - 1)
    assert_allclose(law.z, (np.arange(7.0) - 1) / 2)
    assert law.bound_crossed[0] == 1.0 and not law.guarded


@pytest.mark.parametrize(
    "kind, message",
    [
        ("WrongCommand", "must return u_c of 7 numbers"),
        ("WrongExtra", "must return extra of 3 numbers (OUTPUTS), got shape (2,)"),
    ],
)
def test_wrong_output_sizes_stop_the_run_with_a_message(user_path, kind, message):
    """A compute() whose u_c or another declared output has the wrong size: the run stops at
    t = 0 with a message naming the output (exit 3), instead of logging shifted columns."""
    r = simulate(
        load_scenario("saturated-ftsmc", {"horizon": 0.01, "controller.kind": f"user_controller:{kind}"}),
        None,
        plots=False,
    )
    assert r.failure is not None and r.failure["t"] == 0.0
    assert message in r.failure["cause"], r.failure["cause"]
    assert r.metrics["bound_held"] is None and r.metrics["samples"] == 0  # no verdict without a log


def test_run_failing_at_t0_gives_no_bound_verdict(user_path, tmp_path, capsys):
    """`ffsm run` of a controller that fails at t = 0: exit 3, the failure on stderr, and no
    "bound held" claimed over a log without samples."""
    assert (
        main(
            [
                "run",
                "saturated-ftsmc",
                "--horizon",
                "0.01",
                "--no-plots",
                "--out",
                str(tmp_path / "r"),
                "--set",
                "controller.kind=user_controller:WrongCommand",
            ]
        )
        == 3
    )
    out, err = capsys.readouterr()
    assert "FAILED at t = 0 s" in out and "no bound verdict" in out and "bound held" not in out
    assert "simulation failed at t = 0 s" in err and "must return u_c of 7 numbers" in err


def test_reserved_output_names_and_state_slices_are_checked(user_path, capsys):
    """An output named like one of the diagram's logs, or a state output whose slice does not
    match its size: exit 2 naming controller.kind, before anything runs."""
    for kind, message in (
        ("ReservedName", "may not name an output 'u'"),
        ("BadStateSlice", "STATE_OUTPUTS['xi'] must be a slice of the 7 states"),
    ):
        assert (
            main(
                [
                    "run",
                    "saturated-ftsmc",
                    "--horizon",
                    "0.01",
                    "--no-plots",
                    "--set",
                    f"controller.kind=user_controller:{kind}",
                ]
            )
            == 2
        )
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "controller.kind" in err and message in err, err


def test_sampled_log_port_equals_the_output_ports():
    """Sampled at 4 ms with a 1 ms delay: the stacked log equals every output port, held
    and state ones, at times inside and at the ends of holds; e1 and z, rebuilt from the
    logged x, q_d and ρ (``live_log``), equal their live ports."""
    from pydrake.systems.analysis import Simulator

    from ffsm.diagrams import build_diagram
    from ffsm.models import initial_state

    sc = load_scenario(
        "saturated-proposed",
        {
            "controller.sample_period": 4e-3,
            "controller.compute_delay": 1e-3,
            "controller.proposed.Omega_init": "[0.5, 0, 0, 0, 0, 0, 0]",
        },
    )
    diagram, h = build_diagram(sc)
    sim = Simulator(diagram)
    root = sim.get_mutable_context()
    h.plant.SetPositionsAndVelocities(h.plant.GetMyMutableContextFromRoot(root), initial_state())
    sim.Initialize()
    c = h.controller
    changed = 0
    for t in (0.0025, 0.004, 0.005, 0.0113, 0.016):
        sim.AdvanceTo(t)
        ctx = c.GetMyContextFromRoot(root)
        log = c.GetOutputPort("log").Eval(ctx)
        for name, sl in c.log_layout.items():
            assert np.array_equal(log[sl], c.GetOutputPort(name).Eval(ctx)), (t, name)
        live = c.sampled.live_log(
            c.GetInputPort("x").Eval(ctx)[None],
            c.GetInputPort("q_d").Eval(ctx)[None],
            c.GetInputPort("rho").Eval(ctx)[None],
        )
        for name in ("e1", "z"):
            assert np.array_equal(live[name][0], c.GetOutputPort(name).Eval(ctx)), (t, name)
        changed += not np.array_equal(log[c.log_layout["Omega"]], [0.5, 0, 0, 0, 0, 0, 0])
    assert set(c.log_layout) == set(c.OUTPUTS) - {"bound_crossed", "e1", "z"} and changed  # Ω moved


def test_state_plot_shows_every_kinds_logged_states(user_path, tmp_path):
    """controller_states.png draws a kind's STATE_OUTPUTS: ĉm and Ω, ANFTSMC's ĉ, a user
    kind's own ξ; FTSMC (no states) has no such plot."""
    from ffsm.diagrams.plots import _state_outputs, plot_run

    assert _state_outputs(load_scenario("saturated-proposed")) == ["chat", "Omega"]
    assert _state_outputs(load_scenario("saturated-anftsmc")) == ["c_hat"]
    assert _state_outputs(load_scenario("saturated-ftsmc")) == []
    scen = load_scenario(
        "saturated-ftsmc", {"controller.kind": "user_controller:IntegralComputedTorque", "horizon": "0.02"}
    )
    assert _state_outputs(scen) == ["xi"]
    r = simulate(scen, out=None, handle_sigint=False)
    assert "xi" in r.logs
    assert plot_run(scen, r.logs, tmp_path, figures=["controller_states"]) == [tmp_path / "controller_states.png"]
    assert (tmp_path / "controller_states.png").stat().st_size > 10_000 and len(list(tmp_path.iterdir())) == 1
    assert plot_run(load_scenario("saturated-ftsmc"), r.logs, tmp_path / "none", figures=["controller_states"]) == []
    with pytest.raises(
        ValueError, match="figures: unknown states; allowed: position_errors, joint_motion, velocity_errors"
    ):
        plot_run(scen, r.logs, tmp_path, figures=["states"])
