"""Every control law against its oracle: the outputs of the law as it was before its
arithmetic became kernels (``ffsm.systems.kernels``), saved at 990 random states that cover
every branch (``law_oracle.py`` says which; ``tests/data/law-oracle.npz``, made at commit
2e24277). Run as numpy (no numba, or NUMBA_DISABLE_JIT=1) the law must give the same bytes;
compiled, the same to rounding: |Δ| ≤ 1e-12 · max(1, ‖u‖) per output (norm-relative with an
absolute floor), NaN where NaN, and the same flags."""

from pathlib import Path

import numpy as np
import pytest
from law_oracle import INPUT_NAMES, configs, controller, evaluate

from ffsm.models import jit

ORACLE = Path(__file__).resolve().parents[1] / "data" / "law-oracle.npz"
FLAGS = ("bound_crossed", "guarded")


@pytest.fixture(scope="module")
def oracle():
    return dict(np.load(ORACLE))


def _compare(name, key, want, got):
    """Bytes in numpy mode (and for the flags); rounding (1e-12 of the output's norm, floor 1)
    when compiled."""
    if not jit.ENABLED or key in FLAGS:
        assert want.shape == got.shape and np.array_equal(want.view(np.uint64), got.view(np.uint64)), (
            f"{name} {key}: not the oracle's bytes"
        )
        return
    assert np.array_equal(np.isnan(want), np.isnan(got)), f"{name} {key}: NaN pattern"
    ok = ~np.isnan(want)
    scale = np.maximum(1.0, np.linalg.norm(np.where(np.isfinite(want), want, 0.0), axis=-1, keepdims=True))
    err = np.abs(np.where(ok, want - got, 0.0)) / scale
    assert np.nanmax(err, initial=0.0) <= 1e-12, f"{name} {key}: {np.nanmax(err):.3g} relative"


@pytest.mark.parametrize("name", list(configs()))
def test_law_matches_its_oracle(oracle, name):
    kind, params = configs()[name]
    ctl = controller(kind, params)
    keys = [k.split("/")[-1] for k in oracle if k.startswith(f"{name}/out/")]
    n = len(oracle[f"{name}/in/x"])
    got = {k: [] for k in keys}
    for i in range(n):
        inputs = [oracle[f"{name}/in/{k}"][i].copy() for k in INPUT_NAMES]
        with np.errstate(all="ignore"):
            out = evaluate(ctl, inputs)
        for k in keys:
            got[k].append(out[k])
    kinds = set(oracle[f"{name}/kind"])
    assert {"unit", "on_target", "near_clamp", "past_bound", "e2_zero", "nonfinite"} <= kinds
    for k in keys:
        _compare(name, k, oracle[f"{name}/out/{k}"], np.array(got[k]))


def test_oracle_covers_every_branch(oracle):
    """The states reach what they claim: ‖e1‖ on both sides of 1 and on it, joints at +0.0 and
    −0.0, the linear branch of s_ρ, |z| past the clamp and past the bound, e2 = 0, NaN/inf."""
    x, q_d, rho = oracle["proposed/in/x"], oracle["proposed/in/q_d"], oracle["proposed/in/rho"]
    qd_dot = oracle["proposed/in/qdot_d"]
    e1 = x[:, 7:14] - q_d
    norm = np.linalg.norm(e1, axis=1)
    assert (norm < 1).any() and (norm > 1).any() and (norm == 1).any()
    assert (e1 == 0).any() and np.signbit(e1[e1 == 0]).any() and (~np.signbit(e1[e1 == 0])).any()
    assert ((np.abs(e1) < 1e-3) & (e1 != 0)).any()
    z = np.abs(e1 / rho)
    assert ((z > 1 - 1e-4) & (z < 1)).any() and (z > 1).any()
    assert (x[:, 20:27] - qd_dot == 0).any()
    assert (~np.isfinite(x)).any() and oracle["proposed/out/guarded"].any()
