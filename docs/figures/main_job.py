"""Draws docs/figures/main-job.png, the README's figure, from a run folder of the main job:

    python3 -m ffsm.diagrams run saturated-proposed
    python3 docs/figures/main_job.py results/saturated-proposed docs/figures/main-job.png

Left, the position errors e1 of the seven joints and ±ρ(t) over the first 3 s; right,
|e1_i| against ρ(t) on a log scale over the whole run, each logged sample outside the bound
(|e1_i| ≥ ρ_i: a crossing) in red; the title says where the bound was first crossed.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def draw(run_dir: Path, out: Path) -> None:
    logs = np.load(Path(run_dir) / "log.npz")
    t, e1, rho = logs["t"], logs["e1"], logs["rho"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6), dpi=110)
    early = t <= 3.0
    a.fill_between(t[early], -rho[early, 0], rho[early, 0], color="0.88", label="±ρ(t)")
    for i in range(e1.shape[1]):
        a.plot(t[early], e1[early, i], lw=1.1, label=f"J{i + 1}")
    a.set(xlabel="t (s)", ylabel="e1 (rad)", title="position errors e1 and the prescribed bound ±ρ(t)")
    a.legend(ncol=4, fontsize=7, loc="upper right")
    for i in range(e1.shape[1]):
        b.semilogy(t, np.maximum(np.abs(e1[:, i]), 1e-9), lw=0.8)
    b.semilogy(t, rho[:, 0], "k--", lw=1.2, label="ρ(t)")
    out_t, out_j = np.nonzero(np.abs(e1) >= rho)
    if out_t.size:  # the crossings: the verdict the run's metrics give ("bound held: False")
        b.semilogy(t[out_t], np.abs(e1[out_t, out_j]), "o", color="r", ms=2.5, label="|e1| ≥ ρ (crossing)")
        first = out_t.min()
        joint = out_j[out_t == first][0]
        a.axvline(t[first], color="r", lw=0.8)
        a.text(
            t[first],
            0.3,
            f"first crossing, J{joint + 1}\nt = {t[first]:.3f} s ",
            color="r",
            fontsize=7,
            ha="right",
            va="top",
            transform=a.get_xaxis_transform(),
        )
    b.set(xlabel="t (s)", ylabel="|e1| (rad)", ylim=(1e-9, 0.5), title="|e1| against ρ(t), log scale")
    b.legend(fontsize=8, loc="upper right")
    fig.suptitle("saturated-proposed (Section 4.2): the proposed controller under the torque limits", fontsize=10)
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    draw(Path(sys.argv[1]), Path(sys.argv[2]))
