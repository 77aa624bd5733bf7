"""`ffsm bench`: the accuracy comparison against hand values, and the command end to end.

No timing is asserted (a benchmark, not a test): only what the table is made of.
"""

import json

import numpy as np
from numpy.testing import assert_allclose

from ffsm.diagrams.bench import compare
from ffsm.diagrams.cli import main
from ffsm.diagrams.simulate import save_npz


def _fake_run(folder, t, e1, rho, z, metrics):
    folder.mkdir()
    save_npz(folder / "log.npz", {"t": t, "e1": e1, "rho": rho, "z": z})
    (folder / "metrics.json").write_text(json.dumps(metrics))


def test_compare_against_hand_values(tmp_path):
    t = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    rho = np.full((5, 7), 0.1)
    e1 = np.zeros((5, 7))
    e1_ref = e1.copy()
    e1_ref[1, 2] = 0.004  # |Δe1|/ρ = 0.04 at t = 0.5
    e1_ref[3, 6] = -0.007  # 0.07 at t = 1.5: the largest
    z = e1 / rho
    z[2, 0], z[4, 3] = 0.9, -0.8  # t = 1.0 is not "after 1 s"; t = 2.0 is
    z_ref = z.copy()
    z_ref[3, 1] = 0.95
    base = {"IAE": [1.0] * 7, "ITAE": [2.0] * 7, "EC": [3.0] * 7, "bound_held": True}
    _fake_run(tmp_path / "a", t, e1, rho, z, base)
    # IAE differs in the 4th digit only (agrees to 3 s.d.), EC in the 3rd (does not)
    _fake_run(
        tmp_path / "b",
        t[:4],
        e1_ref[:4],
        rho[:4],
        z_ref[:4],
        {**base, "IAE": [1.0004] * 7, "EC": [3.02] * 7, "bound_held": False},
    )
    c = compare(tmp_path / "a", tmp_path / "b")
    assert_allclose(c["max_rel_e1_diff"], 0.07, rtol=1e-12)
    assert c["t_common_s"] == 1.5  # the shorter run sets the common window
    assert c["max_z_after_1s"] == 0.0 and c["max_z_after_1s_ref"] == 0.95  # only t = 1.5 counts
    assert c["bound_held"] is True and c["bound_held_ref"] is False and c["verdict_agrees"] is False
    assert c["metrics_agree_3sd"] == {"IAE": True, "ITAE": True, "EC": False}


def test_bench_with_set_check_accuracy_and_json(tmp_path, capsys):
    out = tmp_path / "bench.json"
    code = main(
        [
            "bench",
            "healthy-afsmtc",
            "--horizon",
            "0.05",
            "--set",
            "simulator_config.accuracy=1e-4",
            "--check-accuracy",
            "--json",
            str(out),
        ]
    )
    assert code == 0
    [row] = json.loads(out.read_text())
    assert row["t_end_s"] == 0.05 and row["complete"] and row["exit_code"] == 0
    assert row["accuracy"] == 1e-4 and row["integrator"] == "runge_kutta3"  # --set reached the run
    assert row["law"] == "numpy"  # the suite runs the laws uncompiled (tests/conftest.py)
    assert row["law_evaluations_per_step"] == round(row["law_evaluations"] / row["steps"], 3)
    assert abs(row["realtime_factor"] * row["wall_s"] - 0.05) <= 5e-4 * row["realtime_factor"] + 1e-6  # wall_s rounded
    c = row["accuracy_check"]
    assert_allclose(c["accuracy_ref"], 1e-5, rtol=1e-12)  # 10x the overridden accuracy
    assert c["verdict_agrees"] and c["t_common_s"] == 0.05 and c["max_z_after_1s"] is None
    assert 0.0 <= c["max_rel_e1_diff"] < 1e-2  # steps bounded by the 1 ms log at both accuracies
    text = capsys.readouterr().out
    assert "healthy-afsmtc" in text and "vs 10x tighter (1e-05)" in text and text.startswith("law: numpy (")


def test_bench_reports_a_failed_run_and_exits_3(tmp_path, capsys):
    """AFSMTC crosses the bound at t ≈ 0.22 s: with on_bound_violation=stop the run fails."""
    out = tmp_path / "bench.json"
    code = main(["bench", "healthy-afsmtc", "--horizon", "0.3", "--set", "on_bound_violation=stop", "--json", str(out)])
    assert code == 3
    [row] = json.loads(out.read_text())
    assert row["exit_code"] == 3 and not row["complete"] and "prescribed bound crossed" in row["failure"]
    assert 0.2 < row["t_end_s"] < 0.25
    assert "stopped: prescribed bound crossed" in capsys.readouterr().out
