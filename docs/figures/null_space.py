"""Draws docs/figures/null-space.png, the figure of the guide End-effector paths, from the two
cases of the study task-space-null-space:

    python3 -m ffsm.diagrams sweep task-space-null-space --out results/sweeps/null-space
    python3 docs/figures/null_space.py results/sweeps/null-space docs/figures/null-space.png

Left, the base's attitude change, planned and in closed loop, under either null space (log
scale); right, the largest planned joint rate |q̇_d| and the largest planned torque |u_plan|.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from ffsm.diagrams.metrics import base_attitude_change  # noqa: E402


def draw(sweep_dir: Path, out: Path) -> None:
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6), dpi=110)
    colours = {"minimum_velocity": "tab:blue", "base_attitude": "tab:orange"}
    for case in sorted((Path(sweep_dir) / "cases").iterdir()):
        ns = yaml.safe_load((case / "scenario.yaml").read_text())["trajectory"]["null_space"]
        logs = np.load(case / "log.npz")
        t, c = logs["t"], colours[ns]
        a.semilogy(t, base_attitude_change(logs["base_planned"]) + 1e-12, "--", color=c, lw=1.0, label=f"{ns}, planned")
        a.semilogy(t, base_attitude_change(logs["x"]) + 1e-12, color=c, lw=1.0, label=f"{ns}, closed loop")
        b.plot(t, np.abs(logs["dqd"]).max(axis=1), color=c, lw=1.1, label=f"{ns}: max |q̇_d| (rad/s)")
        b.plot(t, np.abs(logs["u_plan"]).max(axis=1) / 10, ":", color=c, lw=1.1, label=f"{ns}: max |u_plan| / 10 (N·m)")
    a.set(xlabel="t (s)", ylabel="base attitude change (rad)", title="the base's rotation", ylim=(1e-8, 1e-2))
    b.set(xlabel="t (s)", title="planned joint rates and torques")
    a.legend(fontsize=7)
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    draw(Path(sys.argv[1]), Path(sys.argv[2]))
