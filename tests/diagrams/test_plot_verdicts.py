"""A run's figures show its verdict: each crossing of the bound on the log is marked on the
position-error plot, whose title says where the bound was crossed (or that it was not), and
the torque plot's title says whether the limits bind."""

import numpy as np

from ffsm.diagrams import load_scenario
from ffsm.diagrams.plots import _limits_title, _position_errors, _torques, crossings


def _logs(n=2, samples=11):
    t = np.linspace(0.0, 1.0, samples)
    rho = np.full((samples, n), 0.1)
    e1 = np.full((samples, n), 0.05)
    return {
        "t": t,
        "rho": rho,
        "e1": e1,
        "u_c": np.zeros((samples, n)),
        "u": np.zeros((samples, n)),
        "x": np.zeros((samples, 2 * n + 13)),
        "dqd": np.zeros((samples, n)),
    }


def test_crossings_are_the_runs_of_samples_outside_the_bound():
    logs = _logs()
    logs["e1"][[2, 3, 7], 1] = [0.1, -0.12, 0.2]  # |e1| = ρ counts as outside (|z| ≥ 1)
    logs["e1"][10, 0] = -0.1000001
    assert crossings(logs) == [(0, 10, 10), (1, 2, 3), (1, 7, 7)]
    assert crossings(_logs()) == []


def test_the_position_error_plot_marks_each_crossing_and_says_so():
    scenario = load_scenario("planar-proposed")
    logs = _logs(n=scenario.robot().n)
    logs["e1"][[2, 3, 7], 1] = [0.1, -0.12, 0.2]
    fig = _position_errors(scenario, logs)
    title = fig._suptitle.get_text()
    assert title.startswith(
        f"bound crossed (red) on {scenario.robot().joint_names[1]}: first at t = 0.2 s, 2 crossing(s), max |z| 2"
    )
    red = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_marker() == "o"]
    # the two crossings of joint 2, on the linear and the log column: samples 2-3 and 7
    assert sorted(tuple(np.round(ln.get_xdata(), 6)) for ln in red) == [(0.2, 0.3), (0.2, 0.3), (0.7,), (0.7,)]
    assert fig.axes[3].get_lines()[-1].get_ydata().tolist() == [0.2]  # |e1| on the log column
    held = _position_errors(scenario, _logs(n=scenario.robot().n))
    assert held._suptitle.get_text() == "no crossing of ±ρ on the log"


def test_the_torque_plot_says_whether_the_limits_bind():
    names = ["J1", "J2"]
    u_c = np.array([[10.0, -3.0], [-17.7, 1.0]])
    assert (
        _limits_title([25.0, 20.0], u_c, names)
        == "torques (limits dotted): the limits never bind on the log, peak |u_c|/u_max ≤ 0.71"
    )  # 17.7/25
    assert _limits_title([15.0, 2.0], u_c, names) == "torques (limits dotted): the limits bind on J1, J2"
    assert _limits_title([15.0, 20.0], u_c, names) == "torques (limits dotted): the limits bind on J1"
    assert _limits_title(None, u_c, names) == "torques (no limits: healthy actuators)"
    scenario = load_scenario("planar-proposed", {"actuators.u_max": "[1.0]"})
    logs = _logs(n=scenario.robot().n)
    logs["u_c"][4, 0] = 1.5
    assert (
        _torques(scenario, logs).axes[0].get_title()
        == f"torques (limits dotted): the limits bind on {scenario.robot().joint_names[0]}"
    )
