"""Plots of one run (matplotlib, PNG): errors with ±ρ(t), joint positions and rates with the
model file's limits, velocity errors, torques with limits, controller states, base drift; for a
task_space trajectory the end-effector path (planned and actual) and the base's attitude. One
row per joint, labelled with the joint's name and
its units (rad or m).

The figures are matplotlib ``Figure`` objects drawn straight to PNG, without pyplot: no
backend is chosen for the process (a notebook keeps its own) and no figure is left open.
matplotlib is imported when a plot is drawn, not with this module, so a process that draws
none (``--no-plots``, a sweep's worker, ``ffsm list``) starts ~0.5 s sooner."""

from pathlib import Path

import numpy as np

from ffsm.diagrams.metrics import base_attitude_change


def subplots(nrows: int = 1, ncols: int = 1, *, figsize, **kwargs):
    """(figure, axes) as ``pyplot.subplots`` gives them, on a pyplot-free ``Figure``."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def joint_color(i: int):
    """The colour of joint i in every plot (tab10, then tab20's lighter shades, then cycling)."""
    from matplotlib import colormaps

    if i < 10:
        return colormaps["tab10"](i)
    return colormaps["tab20"]((2 * (i - 10) + 1) % 20)


def _joints(ax, t, y, names):
    for i in range(y.shape[1]):
        ax.plot(t, y[:, i], color=joint_color(i), lw=0.9, label=names[i] if i < len(names) else str(i + 1))


def _legend(ax, n):
    ax.legend(ncol=min(n, 7), fontsize=7)


def plot_run(scenario, logs, out: Path, figures=None) -> list[Path]:
    """Draws a run's figures into the folder ``out``; returns the PNG files written.

    Parameters
    ----------
    scenario : Scenario
        The run's scenario (its robot names the rows; its limits and controller kind say what
        the torque and controller-state figures show).
    logs : dict of numpy arrays
        The run's logs (``RunResult.logs`` or a ``log.npz``).
    out : Path
        An existing folder.
    figures : iterable of str, optional
        Names from ``FIGURES`` (default: all). ``controller_states`` is drawn only for a
        controller kind with continuous states, ``end_effector_path`` and ``base_attitude``
        only for a task_space trajectory.

    Returns
    -------
    list of Path
        The files written; none when the log holds fewer than two samples.
    """
    names = FIGURES if figures is None else tuple(figures)
    unknown = sorted(set(names) - set(FIGURES))
    if unknown:
        raise ValueError(f"figures: unknown {', '.join(unknown)}; allowed: {', '.join(FIGURES)}")
    out = Path(out)
    if len(logs["t"]) < 2:
        return []
    files = []
    for name, draw in _DRAW.items():
        if name in names:
            fig = draw(scenario, logs)
            if fig is not None:
                files.append(_save(fig, out / f"{name}.png"))
    return files


def crossings(logs) -> list[tuple[int, int, int]]:
    """The crossings of the bound on the log: (joint, first, last sample index) of each run of
    consecutive samples with |e1i| ≥ ρi, by joint, then time."""
    outside = np.abs(logs["e1"]) >= logs["rho"]
    out = []
    for i in range(outside.shape[1]):
        edges = np.diff(np.concatenate(([0], outside[:, i].astype(np.int8), [0])))
        out += [(i, int(a), int(b) - 1) for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1))]
    return out


def _crossing_title(logs, names) -> str:
    found = crossings(logs)
    if not found:
        return "no crossing of ±ρ on the log"
    t, z = logs["t"], np.abs(logs["e1"]) / logs["rho"]
    first = min(found, key=lambda c: c[1])
    joints = ", ".join(dict.fromkeys(names[i] for i, _, _ in found))
    return (
        f"bound crossed (red) on {joints}: first at t = {t[first[1]]:.4g} s, {len(found)} crossing(s), "
        f"max |z| {z.max():.6g}"
    )


def _position_errors(scenario, logs):
    t, robot = logs["t"], scenario.robot()
    n, names, units = robot.n, robot.joint_names, robot.units
    fig, axes = subplots(n, 2, figsize=(11, _height(n)), sharex=True, squeeze=False)
    for i in range(n):
        ax = axes[i, 0]
        ax.plot(t, logs["e1"][:, i], color=joint_color(i), lw=0.9)
        ax.plot(t, logs["rho"][:, i], "k--", lw=0.7)
        ax.plot(t, -logs["rho"][:, i], "k--", lw=0.7)
        ax.set_ylabel(f"e1 {names[i]} ({units[i]})")
        ax = axes[i, 1]
        ax.semilogy(t, np.abs(logs["e1"][:, i]) + 1e-16, color=joint_color(i), lw=0.9)
        ax.semilogy(t, logs["rho"][:, i], "k--", lw=0.7)
        ax.set_ylabel(f"|e1 {names[i]}|")
    marked = set()
    for i, a, b in crossings(logs):  # each crossing's samples in red; a joint's first, a red line too
        for ax, y in ((axes[i, 0], logs["e1"][a : b + 1, i]), (axes[i, 1], np.abs(logs["e1"][a : b + 1, i]))):
            ax.plot(t[a : b + 1], y, "o", color="r", ms=3, zorder=5)
            if i not in marked:
                ax.axvline(t[a], color="r", lw=0.8, alpha=0.6)
        marked.add(i)
    axes[0, 0].set_title("position error and ±ρ(t)")
    axes[0, 1].set_title("|position error| and ρ(t), log scale")
    fig.suptitle(_crossing_title(logs, names), fontsize=9, color="r" if crossings(logs) else "k")
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    return fig


def _limit_lines(ax, y, limits) -> None:
    """The finite ``limits`` (lower, upper) of one joint as red dotted lines; a limit far outside
    the signal ``y`` (more than its own span away) is written in the corner instead, so that
    the signal stays readable."""
    lo, hi = float(np.min(y)), float(np.max(y))
    span = max(hi - lo, 1e-3 * max(abs(lo), abs(hi), 1.0))
    off = []
    for v in limits:
        if not np.isfinite(v):
            continue
        if lo - span <= v <= hi + span:
            ax.axhline(v, color="r", ls=":", lw=0.8)
        else:
            off.append(f"{v:.4g}")
    if off:
        ax.text(
            0.99,
            0.03,
            "limit " + ", ".join(off) + " (off scale)",
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            fontsize=6,
            color="r",
            bbox={"facecolor": "white", "alpha": 0.8, "lw": 0, "pad": 1},
        )


def _joint_motion(scenario, logs):
    """q_i with q_d,i and the file's position limits; q̇_i with its velocity limits (dotted)."""
    t, robot = logs["t"], scenario.robot()
    n, names, units = robot.n, robot.joint_names, robot.units
    q, v = logs["x"][:, robot.joint_q], logs["x"][:, robot.joint_v_in_x]
    fig, axes = subplots(n, 2, figsize=(11, _height(n)), sharex=True, squeeze=False)
    for i, j in enumerate(robot.joints):
        ax = axes[i, 0]
        ax.plot(t, logs["qd"][:, i], color="0.6", lw=0.7)
        ax.plot(t, q[:, i], color=joint_color(i), lw=0.9)
        _limit_lines(ax, q[:, i], j.position_limits)
        ax.set_ylabel(f"q {names[i]} ({units[i]})")
        ax = axes[i, 1]
        ax.plot(t, v[:, i], color=joint_color(i), lw=0.9)
        _limit_lines(ax, v[:, i], j.velocity_limits)
        ax.set_ylabel(f"q̇ {names[i]} ({units[i]}/s)")
    axes[0, 0].set_title("joint positions (q_d grey; the file's limits dotted)")
    axes[0, 1].set_title("joint rates (the file's limits dotted)")
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    return fig


def _velocity_errors(scenario, logs):
    t, robot = logs["t"], scenario.robot()
    fig, ax = subplots(figsize=(9, 4))
    _joints(ax, t, logs["x"][:, robot.joint_v_in_x] - logs["dqd"], robot.joint_names)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("e2 (rad/s or m/s)" if "m" in robot.units else "e2 (rad/s)")
    ax.set_title("velocity errors")
    _legend(ax, robot.n)
    return fig


def _torques(scenario, logs):
    t, robot = logs["t"], scenario.robot()
    n, names = robot.n, robot.joint_names
    torque = ["N·m" if u == "rad" else "N" for u in robot.units]
    fig, axes = subplots(n, 1, figsize=(9, _height(n)), sharex=True, squeeze=False)
    axes = axes[:, 0]
    u_max = scenario.actuators.u_max
    for i in range(n):
        ax = axes[i]
        ax.plot(t, logs["u_c"][:, i], color="0.6", lw=0.7, label="u_c (command)")
        ax.plot(t, logs["u"][:, i], color=joint_color(i), lw=0.9, label="u (applied)")
        if u_max is not None:
            ax.axhline(u_max[i], color="r", ls=":", lw=0.8)
            ax.axhline(-u_max[i], color="r", ls=":", lw=0.8)
        ax.set_ylabel(f"u {names[i]} ({torque[i]})")
    axes[0].legend(fontsize=7)
    axes[0].set_title(_limits_title(u_max, logs["u_c"], names))
    axes[-1].set_xlabel("t (s)")
    return fig


def _limits_title(u_max, u_c, names) -> str:
    """The torque figure's title: whether the limits bind on the log (some |u_c,i| > u_max,i)."""
    if u_max is None:
        return "torques (no limits: healthy actuators)"
    ratio = np.abs(u_c).max(axis=0) / np.asarray(u_max, float)
    bind = [names[i] for i in np.flatnonzero(ratio > 1)]
    if not bind:
        return f"torques (limits dotted): the limits never bind on the log, peak |u_c|/u_max ≤ {ratio.max():.2g}"
    return f"torques (limits dotted): the limits bind on {', '.join(bind)}"


def _controller_states(scenario, logs):
    t, robot = logs["t"], scenario.robot()
    states = [k for k in _state_outputs(scenario) if k in logs]
    if not states:
        return None
    fig, axes = subplots(len(states), 1, figsize=(9, 3 * len(states)), sharex=True, squeeze=False)
    for ax, k in zip(axes[:, 0], states):
        width = logs[k].shape[1]
        _joints(ax, t, logs[k], robot.joint_names if width == robot.n else [f"{k}{j + 1}" for j in range(width)])
        ax.set_ylabel(k)
        _legend(ax, width)
    axes[-1, 0].set_xlabel("t (s)")
    axes[0, 0].set_title("controller states")
    return fig


def _base_drift(scenario, logs):
    t, x = logs["t"], logs["x"]
    att = base_attitude_change(x)
    fig, axes = subplots(2, 1, figsize=(9, 5), sharex=True)
    axes[0].plot(t, np.degrees(att), "k", lw=0.9)
    axes[0].set_ylabel("base attitude change (deg)")
    for j, name in enumerate("xyz"):
        axes[1].plot(t, x[:, 4 + j] - x[0, 4 + j], lw=0.9, label=name)
    axes[1].set_ylabel("base position change (m)")
    axes[1].legend(fontsize=7)
    axes[1].set_xlabel("t (s)")
    axes[0].set_title("base drift (free-floating)")
    return fig


def _end_effector_path(scenario, logs):
    """task_space: each end effector's x, y, z planned (dashed) and actual, and its error."""
    if "ee_planned" not in logs:
        return None
    t, k = logs["t"], logs["ee_position_error"].shape[1]
    fig, axes = subplots(4, k, figsize=(5.5 * k, 8), sharex=True, squeeze=False)
    for j, path in enumerate(scenario.trajectory.paths):
        for c, name in enumerate("xyz"):
            ax = axes[c, j]
            ax.plot(t, logs["ee_planned"][:, 6 * j + c], "k--", lw=0.8, label="planned")
            ax.plot(t, logs["ee_actual"][:, 6 * j + c], color=joint_color(c), lw=0.9, label="actual")
            ax.set_ylabel(f"{name} (m)")
        axes[0, j].set_title(f"{path.body}: end effector in World")
        axes[0, j].legend(fontsize=7)
        ax = axes[3, j]
        ax.semilogy(t, logs["ee_position_error"][:, j] + 1e-16, "k", lw=0.9)
        ax.set_ylabel("|actual − planned| (m)")
        ax.set_xlabel("t (s)")
    return fig


def _base_attitude(scenario, logs):
    """task_space: the base's attitude change from its start, planned and actual."""
    if "base_planned" not in logs:
        return None
    t = logs["t"]
    fig, ax = subplots(figsize=(9, 3.5))
    ax.plot(t, np.degrees(base_attitude_change(logs["base_planned"])), "k--", lw=0.8, label="planned")
    ax.plot(t, np.degrees(base_attitude_change(logs["x"])), color=joint_color(0), lw=0.9, label="actual")
    ax.set_ylabel("base attitude change (deg)")
    ax.set_xlabel("t (s)")
    ax.set_title(f"base attitude (null_space: {scenario.trajectory.null_space})")
    ax.legend(fontsize=7)
    return fig


#: each figure of a run and the function that draws it, in the order ``plot_run`` draws them
#: (file ``<name>.png``)
_DRAW = {
    "position_errors": _position_errors,
    "joint_motion": _joint_motion,
    "velocity_errors": _velocity_errors,
    "torques": _torques,
    "controller_states": _controller_states,
    "base_drift": _base_drift,
    "end_effector_path": _end_effector_path,
    "base_attitude": _base_attitude,
}
#: the names of a run's figures (``plot_run``'s ``figures``)
FIGURES = tuple(_DRAW)


def _height(n: int) -> float:
    """The height (inches) of a figure with one row per joint."""
    return max(3.0, 1.85 * n)


def _state_outputs(scenario) -> list[str]:
    """The logged continuous states of the scenario's controller kind (its STATE_OUTPUTS:
    ĉm and Ω, ANFTSMC's ĉ, a user kind's own); none when the kind cannot be resolved."""
    from ffsm.systems.registry import resolve_kind

    try:
        return list(resolve_kind(scenario.controller.kind).cls.STATE_OUTPUTS)
    except Exception:  # e.g. a user kind no longer importable: the other plots still come
        return []


def fixed_margins(fig, left=1.05, right=0.2, bottom=0.55, top=0.75, hspace=0.3, wspace=0.38) -> None:
    """Margins in inches (titles and tick labels fit at the figure sizes used here): the
    tight_layout they replace measured ~45 % of the drawing time of the 7-row figures."""
    w, h = fig.get_figwidth(), fig.get_figheight()
    fig.subplots_adjust(
        left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h, hspace=hspace, wspace=wspace
    )


def _save(fig, path: Path) -> Path:
    longest = max((len(ax.get_ylabel()) for ax in fig.axes), default=0)
    fixed_margins(fig, left=max(1.05, 0.3 + 0.075 * longest))  # room for long joint names
    fig.savefig(path, dpi=110, pil_kwargs={"compress_level": 1})  # zlib's fastest: ~4 % larger, ~10 % less time
    return path
