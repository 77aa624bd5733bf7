"""`ffsm sweep` on a Dask LocalCluster: rows equal single runs, resume, failures, bad specs."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from ffsm.diagrams import load_scenario, simulate
from ffsm.diagrams.sweeps.spec import draws, expand, spec_from_dict
from ffsm.diagrams.sweeps.sweep import sweep
from ffsm.systems.params import ParameterError

WALL = {"wall_time_s", "realtime_factor"}


@pytest.fixture
def client(dask_client):
    return dask_client


def _same_metrics(a: dict, b: dict):
    keys = set(a) - WALL
    assert keys == set(b) - WALL
    for k in keys:
        assert a[k] == b[k], k


GRID = {
    "overrides": {"horizon": 0.06},
    "scenario": "healthy-afsmtc",
    "grid": {"disturbance.scale": [0.0, 2.0], "controller.proposed.gamma1": [0.8, 1.6]},
}


def test_grid_sweep_rows_equal_single_runs_and_resume(client, tmp_path, capsys):
    out = tmp_path / "sw"
    df = sweep(GRID, out, client=client, plots=False)
    assert len(df) == 4 and set(df["status"]) == {"ok"}
    assert sorted(zip(df["disturbance.scale"], df["controller.proposed.gamma1"])) == [
        (0.0, 0.8),
        (0.0, 1.6),
        (2.0, 0.8),
        (2.0, 1.6),
    ]
    assert df.attrs["recomputed"] == 4
    # each row's metrics equal an in-process run of the same case (all but wall time)
    for _, row in df.iloc[[0, 3]].iterrows():
        case = load_scenario(
            "healthy-afsmtc",
            {
                "horizon": 0.06,
                "disturbance.scale": row["disturbance.scale"],
                "controller.proposed.gamma1": row["controller.proposed.gamma1"],
            },
        )
        single = simulate(case, None, plots=False, handle_sigint=False).metrics
        ran = json.loads((out / "cases" / row["id"] / "metrics.json").read_text())
        single["scenario"] = ran["scenario"]  # the case's name is its variant
        _same_metrics(ran, single)
        assert row["IAE_j3"] == ran["IAE"][2] and row["IAE_max"] == max(ran["IAE"])
    # the disturbance scale really reached the runs: d = 0 with scale 0, 2x the paper's with 2
    d0 = np.load(out / "cases" / df.loc[df["disturbance.scale"] == 0.0, "id"].iloc[0] / "log.npz")["d"]
    d2 = np.load(out / "cases" / df.loc[df["disturbance.scale"] == 2.0, "id"].iloc[0] / "log.npz")["d"]
    assert np.all(d0 == 0.0) and abs(d2[10, 0] - 2 * (0.03 * np.sin(0.01) + 0.005 * np.sin(200 * np.pi * 0.01))) < 1e-12
    for name in ("sweep.yaml", "manifest.json", "summary.csv", "summary.parquet"):
        assert (out / name).is_file()
    man = json.loads((out / "manifest.json").read_text())
    assert man["drake"] and man["python"] and "git_commit" in man and man["ffsm"]
    assert json.loads((out / "cases" / df["id"][0] / "metrics.json").read_text())["versions"]["drake"] == man["drake"]

    # resume: nothing recomputed, files untouched; ids stable
    stamps = {p: p.stat().st_mtime_ns for p in (out / "cases").rglob("metrics.json")}
    again = sweep(GRID, out, client=client, plots=False)
    assert again.attrs["recomputed"] == 0 and list(again["id"]) == list(df["id"])
    assert {p: p.stat().st_mtime_ns for p in (out / "cases").rglob("metrics.json")} == stamps
    # delete one case: only it is recomputed
    import shutil

    shutil.rmtree(out / "cases" / df["id"][1])
    capsys.readouterr()
    third = sweep(GRID, out, client=client, plots=False)
    assert third.attrs["recomputed"] == 1 and (out / "cases" / df["id"][1] / "metrics.json").is_file()
    assert "(1 to run, 3 complete on disk, 0 invalid)" in capsys.readouterr().out
    # a manifest of other versions is refused (nothing recomputed), unless --no-resume: another
    # drake, or cases of the compiled law in a folder resumed uncompiled (the suite runs numpy)
    assert man["law"] == "numpy"
    for key, value, said in (
        ("law", "numba 0.68.1", "law numba 0.68.1 -> numpy"),
        ("drake", "0.0.1", "drake 0.0.1 ->"),
    ):
        (out / "manifest.json").write_text(json.dumps({**man, key: value}))
        with pytest.raises(ParameterError, match="refusing to mix") as err:
            sweep(GRID, out, client=client, plots=False)
        assert said in str(err.value)
    older = {k: v for k, v in man.items() if k != "law"}  # a manifest from before the compiled law: numpy
    (out / "manifest.json").write_text(json.dumps(older))
    assert sweep(GRID, out, client=client, plots=False).attrs["recomputed"] == 0
    (out / "manifest.json").write_text(json.dumps({**man, "drake": "0.0.1"}))
    fresh = sweep(GRID, out, client=client, plots=False, resume=False)
    assert fresh.attrs["recomputed"] == 4


def test_variants_naming_different_scenarios_and_failures_are_rows(client, tmp_path):
    spec = {
        "overrides": {"horizon": 0.35},
        "variants": {
            "afsmtc": {"scenario": "healthy-afsmtc", "on_bound_violation": "stop"},
            "ftsmc": {"scenario": "saturated-ftsmc", "controller.ftsmc.u2_form": "abs_2ma"},
        },
        "random": {"n": 2, "seed": 3, "fields": {"initial.q": {"offset": {"uniform": [-0.02, 0.02]}}}},
    }
    cases = expand(spec_from_dict(spec))
    # draw 0 and 1 are the same offsets in both variants (common random numbers)
    off = {(c.variant, c.draw): c.varied["initial.q.offset"] for c in cases}
    assert off[("afsmtc", 0)] == off[("ftsmc", 0)] and off[("afsmtc", 0)] != off[("afsmtc", 1)]
    df = sweep(spec, tmp_path / "sw", client=client, plots=False)
    assert set(df["variant"]) == {"afsmtc", "ftsmc"} and len(df) == 4
    for _, row in df.iterrows():
        if row["status"] == "ok":
            continue
        assert row["status"] == "failed"
        assert row["variant"] == "afsmtc" and "bound" in row["cause"] and 0.1 < row["t_fail"] < 0.35
    # a variant's row equals its single run
    row = df[df["variant"] == "ftsmc"].iloc[0]
    q = (np.array(load_scenario("saturated-ftsmc").initial.q) + np.array(off[("ftsmc", 0)])).tolist()
    single = simulate(
        load_scenario(
            "saturated-ftsmc", {"horizon": 0.35, "controller.ftsmc.u2_form": "abs_2ma", "initial.q": json.dumps(q)}
        ),
        None,
        plots=False,
        handle_sigint=False,
    ).metrics
    ran = json.loads((tmp_path / "sw" / "cases" / row["id"] / "metrics.json").read_text())
    single["scenario"] = ran["scenario"]
    _same_metrics(ran, single)


def test_invalid_draw_is_a_row_with_its_message(client, tmp_path):
    # the proposed controller needs |e1(0)| < rho(0) = 0.15: an offset of 0.5 rad breaks it
    spec = {
        "scenario": "healthy-proposed",
        "overrides": {"horizon": 0.02},
        "random": {"n": 6, "seed": 0, "fields": {"initial.q": {"offset": {"choice": [0, 0, 0, 0, 0, 0, 0.5]}}}},
    }
    df = sweep(spec, tmp_path / "sw", client=client, plots=False)
    bad = df[df["status"] == "invalid"]
    assert len(bad) >= 1 and all("initial error must lie inside the initial bound" in c for c in bad["cause"])
    assert set(df["status"]) == {"ok", "invalid"}
    assert not any(p.name.startswith("invalid") for p in (tmp_path / "sw" / "cases").iterdir())


def test_killed_worker_loses_no_case(dask_client, tmp_path):
    """A worker process killed while it runs a case: every case still completes, once (the
    scheduler reruns it on the other worker; the nanny restarts the killed one)."""
    c = dask_client
    spec = {
        "scenario": "healthy-afsmtc",
        "overrides": {"horizon": 0.5},
        "grid": {"disturbance.scale": [0.5, 1.0, 1.5, 2.0]},
    }
    result = {}
    thread = threading.Thread(
        target=lambda: result.setdefault("df", sweep(spec, tmp_path / "sw", client=c, plots=False))
    )
    thread.start()
    killed = None
    deadline = time.time() + 60
    while killed is None and time.time() < deadline:
        busy = [w for w, keys in c.processing().items() if keys]
        if busy:
            pid = c.run(os.getpid, workers=[busy[0]])[busy[0]]
            time.sleep(0.3)  # inside its case
            os.kill(pid, signal.SIGKILL)
            killed = pid
        time.sleep(0.05)
    thread.join(timeout=240)
    assert killed is not None and not thread.is_alive()
    df = result["df"]
    assert len(df) == 4 and set(df["status"]) == {"ok"} and df["id"].is_unique
    assert all((tmp_path / "sw" / "cases" / i / "metrics.json").is_file() for i in df["id"])
    assert not [p for p in (tmp_path / "sw" / "cases").iterdir() if p.name.startswith(".")]
    c.wait_for_workers(2, timeout=60)  # the cluster is shared: leave it whole


def test_draws_follow_their_distributions():
    rnd = spec_from_dict(
        {
            "random": {
                "n": 4000,
                "seed": 7,
                "fields": {
                    "model.nominal_mass_scale": {"uniform": [0.8, 1.0]},
                    "bound.rho_inf": {"loguniform": [1e-6, 1e-4]},
                    "horizon": {"normal": {"mean": 2.0, "std": 0.5, "low": 1.5}},
                    "controller.kind": {"choice": ["ftsmc", "anftsmc"]},
                    "initial.v": {"offset": {"normal": {"std": 0.01}, "clip": 0.005}},
                },
            }
        }
    ).random
    d = draws(rnd)
    m = np.array([x["model.nominal_mass_scale"] for x in d])
    r = np.log10([x["bound.rho_inf"] for x in d])
    h = np.array([x["horizon"] for x in d])
    v = np.array([x["initial.v"][1] for x in d])
    assert 0.8 <= m.min() and m.max() <= 1.0 and abs(m.mean() - 0.9) < 0.005
    assert -6 <= r.min() and r.max() <= -4 and abs(r.mean() + 5) < 0.03  # uniform in log10
    # truncated below at mean - 1 sd: median at z with Phi(z) = Phi(-1) + (1 - Phi(-1))/2 = 0.5793, z = 0.200
    assert h.min() >= 1.5 and abs(np.median(h) - (2.0 + 0.5 * 0.200)) < 0.02
    assert v.shape == (4000, 7) and np.abs(v).max() == 0.005 and 0.55 < np.mean(np.abs(v) == 0.005) < 0.65
    assert {x["controller.kind"] for x in d} == {"ftsmc", "anftsmc"}
    again = draws(rnd)  # the same seed gives the same draws
    assert again[5]["horizon"] == d[5]["horizon"] and np.array_equal(again[5]["initial.v"][1], d[5]["initial.v"][1])


@pytest.mark.parametrize(
    "body, message",
    [
        ("grid: {controller.proposed.nope: [1]}", "grid.controller.proposed.nope: unknown scenario key"),
        ("grid: {horizon: []}", "grid.horizon: must be a non-empty list"),
        ("random: {n: 3, fields: {horizon: {uniform: [2, 1]}}}", "random.fields.horizon.uniform: must have lo < hi"),
        ("random: {n: 0, fields: {horizon: {uniform: [1, 2]}}}", "random.n: must be an integer > 0"),
        ("random: {n: 2, fields: {horizon: {normal: {std: -1}}}}", "random.fields.horizon.normal.std: must be > 0"),
        ("random: {n: 2, fields: {horizon: {gamma: [1, 2]}}}", "unknown distribution 'gamma'"),
        ("wat: 1", "wat: unknown key"),
        ("variants: {a: {scenario: no-such-scenario}}", "variants.a.scenario: unknown scenario"),
        ("metrics: [IAE, nosuch]", "metrics: unknown metric 'nosuch'; allowed: horizon_s"),
        ("metrics: [IAE_j8]", "metrics: unknown metric 'IAE_j8': the spec's models have at most 7 joints"),
        ("metrics: [IAE_j0]", "metrics: unknown metric 'IAE_j0'"),
        ("metrics: [simulator.nosuch]", "metrics: unknown metric 'simulator.nosuch'"),
    ],
)
def test_bad_specs_exit_2_with_one_line_and_write_nothing(tmp_path, capsys, body, message):
    """In process (the CLI's main), so that eight cases cost no interpreter start-ups; the
    subprocess path is covered by the other CLI tests."""
    from ffsm.diagrams.cli import main

    spec = tmp_path / "spec.yaml"
    spec.write_text(body + "\n")
    code = main(["sweep", str(spec), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2, err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_cli_exits_0_and_says_how_many_failed(tmp_path, capsys):
    """In this process (--workers 0: no Dask), the same rows as on a cluster."""
    from ffsm.diagrams.cli import main

    spec = tmp_path / "spec.yaml"
    spec.write_text("scenario: healthy-afsmtc\noverrides: {horizon: 0.3}\ngrid: {on_bound_violation: [record, stop]}\n")
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--workers", "0"]) == 0
    assert "1 of 2 cases failed or were invalid" in capsys.readouterr().out
    import pandas as pd

    df = pd.read_csv(tmp_path / "out" / "summary.csv")
    assert sorted(df["status"]) == ["failed", "ok"]


def test_unreachable_scheduler_is_bad_input(tmp_path, capsys):
    from ffsm.diagrams.cli import main

    spec = tmp_path / "spec.yaml"
    spec.write_text("scenario: healthy-afsmtc\noverrides: {horizon: 0.01}\n")
    code = main(
        [
            "sweep",
            str(spec),
            "--out",
            str(tmp_path / "out"),
            "--scheduler",
            "tcp://127.0.0.1:9",
            "--connect-timeout",
            "0.2",
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "--scheduler: cannot reach the scheduler" in err, err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "out").exists()
    assert main(["sweep", str(spec), "--workers", "-1"]) == 2
    assert "--workers: must be an integer >= 0 (0: run in this process" in capsys.readouterr().err


def test_ctrl_c_stops_cleanly_with_exit_130(tmp_path):
    """SIGINT to `ffsm sweep` while two cases run: exit 130, the summary lists every case
    (unfinished ones as 'not run'), and no partial case folder counts as complete."""
    spec = tmp_path / "spec.yaml"
    spec.write_text(
        "scenario: healthy-afsmtc\noverrides: {horizon: 0.5}\n"
        "grid: {disturbance.scale: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]}\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-m", "ffsm.diagrams", "sweep", str(spec), "--out", str(tmp_path / "o"), "--workers", "1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=_default_sigint,
    )
    for line in proc.stdout:
        if "1/8 done" in line:
            break
    proc.send_signal(signal.SIGINT)
    rest = proc.communicate(timeout=120)[0]
    assert proc.returncode == 130, rest
    assert "interrupted" in rest
    import pandas as pd

    df = pd.read_csv(tmp_path / "o" / "summary.csv")
    assert len(df) == 8 and 1 <= (df["status"] == "ok").sum() < 8 and (df["status"] == "not run").sum() >= 1
    done = [p for p in (tmp_path / "o" / "cases").iterdir() if not p.name.startswith(".")]
    assert sorted(p.name for p in done) == sorted(df.loc[df["status"] == "ok", "id"])


def test_existing_scheduler_by_address(client, tmp_path):
    """--scheduler tcp://...: the same code on a cluster started elsewhere (here the module's)."""
    addr = client.scheduler.address
    df = sweep(
        {"scenario": "healthy-afsmtc", "overrides": {"horizon": 0.02}}, tmp_path / "sw", scheduler=addr, plots=False
    )
    assert list(df["status"]) == ["ok"] and df.attrs["recomputed"] == 1
    with pytest.raises(ParameterError, match="--workers: cannot be combined with --scheduler"):
        sweep({"scenario": "healthy-afsmtc"}, tmp_path / "sw2", scheduler=addr, workers=2)


def _default_sigint():
    """Child processes of a non-interactive shell's background job inherit SIGINT ignored (as
    under some CI runners); restore the default so that the child's Python turns it into
    KeyboardInterrupt, as a terminal's Ctrl-C would."""
    import signal as _signal

    _signal.signal(_signal.SIGINT, _signal.SIG_DFL)


def test_case_ids_ignore_unused_trajectory_fields_and_hash_file_contents(tmp_path):
    """A case id is the case, not its spelling: the exponential kind's id does not see the
    waypoint/file fields it does not read (so ids made before those fields existed still
    resume), and a file trajectory's id follows the file's bytes, not its path."""
    from ffsm.diagrams.sweeps.spec import case_id

    base = load_scenario("healthy-afsmtc")
    same = load_scenario("healthy-afsmtc", {"trajectory.times": "[0, 1]", "trajectory.end_velocity": "not_a_knot"})
    assert case_id(base) == case_id(same)
    assert case_id(base) != case_id(load_scenario("healthy-afsmtc", {"trajectory.rate": "[1.0, 2.0, 3.5]"}))
    q0 = [0.0, 1.0471976, 0.0, 0.7853982, 0.7853982, 0.0, 0.5235988]
    rows = "\n".join(",".join(str(v) for v in (t, *q0)) for t in (0.0, 1.0, 2.0))
    (tmp_path / "a").mkdir()
    for p in (tmp_path / "one.csv", tmp_path / "a" / "two.csv"):
        p.write_text(rows + "\n")
    ids = [
        case_id(load_scenario("healthy-afsmtc", {"trajectory.kind": "file", "trajectory.file": str(p)}))
        for p in (tmp_path / "one.csv", tmp_path / "a" / "two.csv")
    ]
    assert ids[0] == ids[1]
    (tmp_path / "one.csv").write_text(rows.replace("2.0,", "2.5,", 1) + "\n")
    assert (
        case_id(
            load_scenario("healthy-afsmtc", {"trajectory.kind": "file", "trajectory.file": str(tmp_path / "one.csv")})
        )
        != ids[0]
    )


class _Recording:
    """A client that records what the engine hands it: the order of the tasks and how many
    of them were in flight (submitted and not finished) at each submission, this one included."""

    def __init__(self, client):
        self.client, self.order, self.in_flight, self.futures = client, [], [], []

    def nthreads(self):
        return self.client.nthreads()

    def submit(self, fn, task, **kwargs):
        self.order.append(task.key)
        self.in_flight.append(1 + sum(not f.done() for f in self.futures))
        fut = self.client.submit(fn, task, **kwargs)
        self.futures.append(fut)
        return fut

    def cancel(self, futures):
        return self.client.cancel(futures)


def test_engine_keeps_one_task_per_worker_thread_in_the_given_order(client, tmp_path):
    """Five runs on the 2-worker cluster: handed over in the given order (so reproduce's
    longest-first list runs longest first), never more than two in flight. Dask, given all
    five at once, assigns them to workers up front, and a worker whose share ran out sat idle
    while the other still had several queued."""
    from ffsm.diagrams.sweeps.engine import Task, run_tasks

    yaml = load_scenario("healthy-afsmtc", {"horizon": 0.03}).to_yaml()
    tasks = [Task(f"t{i}", yaml, tmp_path / f"t{i}", log=False) for i in (4, 0, 3, 1, 2)]
    rec = _Recording(client)
    outcomes, interrupted = run_tasks(tasks, client=rec, resume=False)
    assert not interrupted and [o.key for o in outcomes] == ["t4", "t0", "t3", "t1", "t2"]
    assert all(o.exit_code == 0 for o in outcomes)
    assert rec.order == ["t4", "t0", "t3", "t1", "t2"]
    assert rec.in_flight[:2] == [1, 2] and max(rec.in_flight) == 2


def test_progress_time_left_weighs_tasks_by_their_cost(monkeypatch):
    """The time left is elapsed / cost finished here × cost still to run: after the 60-unit
    task of a 60 + 3 × 10 queue finished in 120 s, 60 s are left (the per-task mean would
    say 3 × 120 = 360 s); cases reused from disk (not in the cost to run) change nothing."""
    import io

    from ffsm.diagrams.sweeps import engine

    now = [1000.0]
    monkeypatch.setattr(engine.time, "perf_counter", lambda: now[0])
    out = io.StringIO()
    p = engine._Progress(5, "x", cost_to_run=90.0, stream=out)  # 5 cases, one reused
    assert p.eta(0.0) is None
    now[0] += 120.0
    p.finished(60.0)
    p(2, 2, 0)
    assert p.eta(120.0) == 60.0 and "~60 s left" in out.getvalue()
    p.finished(10.0)
    assert p.eta(150.0) == 150.0 / 70.0 * 20.0
    p.finished(10.0), p.finished(10.0)
    assert p.eta(200.0) == 0.0


def test_reproduce_queues_its_runs_longest_first_with_their_measured_costs(tmp_path, monkeypatch):
    """Every run of the reproduction (and with --check-accuracy its tight twin) has a measured
    wall time; reproduce hands the engine its tasks slowest first, each costed by it."""
    from ffsm.diagrams.paper import reproduce as report
    from ffsm.diagrams.paper import runs

    for check in (False, True):
        keys = [k for k, _, _ in report.reproduction_runs({}, check)]
        assert set(keys) <= set(runs.EXPECTED_S)
        seen = {}

        def fake(tasks, **kw):
            seen["tasks"] = list(tasks)
            return [], True  # "interrupted": no report

        monkeypatch.setattr(report, "run_tasks", fake)
        assert report.reproduce(tmp_path / f"r{check}", check_accuracy=check) == 130
        costs = [t.cost for t in seen["tasks"]]
        assert sorted(t.key for t in seen["tasks"]) == sorted(keys)
        assert costs == sorted(costs, reverse=True) and costs == [runs.EXPECTED_S[t.key] for t in seen["tasks"]]
        assert seen["tasks"][0].key == ("halfpeak-anftsmc@tight" if check else "saturated-ftsmc-unit-vector")


def test_time_left_counts_only_the_cases_run_here(tmp_path, monkeypatch):
    """run_tasks (in this process) gives the progress the cost of the cases it will run, not
    of those complete on disk, and marks each as finished with its own cost."""
    from ffsm.diagrams.sweeps import engine

    calls = {"to_run": None, "finished": []}

    class Recording(engine._Progress):
        def __init__(self, total, label, cost_to_run, stream=sys.stderr):
            calls["to_run"] = cost_to_run
            super().__init__(total, label, cost_to_run, stream)

        def finished(self, cost):
            calls["finished"].append(cost)
            super().finished(cost)

    monkeypatch.setattr(engine, "_Progress", Recording)
    yaml = load_scenario("healthy-afsmtc", {"horizon": 0.01}).to_yaml()
    first = engine.Task("a", yaml, tmp_path / "a", log=False, cost=7.0)
    engine.run_tasks([first], workers=0, resume=False)
    tasks = [first, engine.Task("b", yaml, tmp_path / "b", log=False, cost=2.5)]
    outcomes, _ = engine.run_tasks(tasks, workers=0, resume=True)
    assert [o.reused for o in outcomes] == [True, False]
    assert calls["to_run"] == 2.5 and calls["finished"] == [7.0, 2.5]


PROBE_KIND = (
    "from ffsm.systems.controller_base import JointSpaceController\n"
    "import dataclasses as dc\n"
    "GAIN = 1.0\n"
    "@dc.dataclass\nclass P:\n    k: float = 1.0\n"
    "class Mine(JointSpaceController):\n    Params = P\n"
    "    def __init__(self, params, **kw):\n        self.p = params\n        super().__init__(**kw)\n"
    "    def compute(self, x, q_d, qdot_d, qddot_d, rho, xc):\n"
    "        H0, c0 = self.nominal_dynamics(x)\n        return {'u_c': GAIN * c0}\n"
)


def _probe_module(tmp_path, monkeypatch, name):
    (tmp_path / f"{name}.py").write_text(PROBE_KIND)
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path / f"{name}.py", lambda over=None: load_scenario(
        "saturated-ftsmc", {"controller.kind": f"{name}:Mine", **(over or {})}
    )


def test_case_id_of_a_user_kind_follows_its_source_file(tmp_path, monkeypatch):
    """A user's kind (import path) is in its case id by the bytes of the file that defines
    it, as this process imported it: an edit without a reload is refused (the old code
    would run under the new code's id), a reload makes new cases, undoing the edit gives
    the old id back; a worker that runs a changed file refuses the case (exit 2). The
    shipped kinds' ids read no source."""
    import importlib

    from ffsm.diagrams.sweeps import spec as sweep_spec
    from ffsm.diagrams.sweeps.engine import Task, run_task
    from ffsm.diagrams.sweeps.spec import case_id

    path, scen = _probe_module(tmp_path, monkeypatch, "kind_src_probe")
    first = case_id(scen())
    assert case_id(scen()) == first
    path.write_text(PROBE_KIND.replace("GAIN = 1.0", "GAIN = 3.0"))
    with pytest.raises(ParameterError, match=r"controller\.kind.*changed since this process imported it"):
        case_id(scen())
    task = Task("t", scen({"horizon": "0.01"}).to_yaml(), tmp_path / "t", log=False)
    o = run_task(task)
    assert o.exit_code == 2 and "changed since this process imported it" in o.error and not (tmp_path / "t").exists()
    module = importlib.reload(sys.modules["kind_src_probe"])
    assert module.GAIN == 3.0
    edited = case_id(scen())
    assert edited != first
    path.write_text(PROBE_KIND)
    importlib.reload(module)
    assert case_id(scen()) == first
    monkeypatch.setattr(sweep_spec, "kind_source_hash", lambda name: pytest.fail(f"read the source of {name}"))
    case_id(load_scenario("saturated-ftsmc"))


def test_report_only_takes_the_folder_of_the_current_code(tmp_path, monkeypatch):
    """An edited (and reloaded) user kind resumed into the same folder runs anew beside its old
    cases; --report-only then reports the new code's folder, although the old one's
    scenario.yaml is the same text. Both ways (gain 1 -> 3 and 3 -> 1), so that neither
    order of the two folders' names can pass by chance."""
    import importlib

    path, _ = _probe_module(tmp_path, monkeypatch, "kind_src_probe_ro")
    spec = {
        "scenario": "saturated-ftsmc",
        "overrides": {"controller.kind": "kind_src_probe_ro:Mine", "horizon": 0.02},
        "grid": {"controller.params.k": [1.0]},
    }
    col = "peak_abs_u_c_j1"
    for before, after in (("1.0", "3.0"), ("3.0", "1.0")):
        path.write_text(PROBE_KIND.replace("GAIN = 1.0", f"GAIN = {before}"))
        importlib.reload(sys.modules["kind_src_probe_ro"]) if "kind_src_probe_ro" in sys.modules else None
        out = tmp_path / f"sw{before}"
        old = sweep(spec, out, workers=0, plots=False)
        path.write_text(PROBE_KIND.replace("GAIN = 1.0", f"GAIN = {after}"))
        importlib.reload(sys.modules["kind_src_probe_ro"])
        new = sweep(spec, out, workers=0, plots=False)
        assert new.attrs["recomputed"] == 1 and len(list((out / "cases").iterdir())) == 2
        assert new[col].iloc[0] == pytest.approx(float(after) / float(before) * old[col].iloc[0], rel=1e-9)
        again = sweep(spec, out, workers=0, plots=False, report_only=True)
        assert again[col].iloc[0] == new[col].iloc[0]


def test_temporaries_left_by_a_killed_writer_are_removed_when_the_cases_end(tmp_path, monkeypatch):
    """A worker killed inside write_run leaves its hidden temporary folder; the scheduler runs the
    case again elsewhere. When every case has ended, run_tasks removes such leftovers (the next
    sweep into the folder would too), so the folder holds the cases only."""
    from ffsm.diagrams.sweeps import engine

    real = engine.run_task

    def killed_once(task):
        (Path(task.out).parent / f".{Path(task.out).name}.tmp-killed").mkdir(parents=True)
        return real(task)

    monkeypatch.setattr(engine, "run_task", killed_once)
    yaml = load_scenario("healthy-afsmtc", {"horizon": 0.01}).to_yaml()
    outcomes, _ = engine.run_tasks([engine.Task("a", yaml, tmp_path / "c" / "a", log=False)], workers=0)
    assert outcomes[0].exit_code == 0
    assert sorted(p.name for p in (tmp_path / "c").iterdir()) == ["a"]


def test_metric_names_are_those_of_a_runs_metrics_file(tmp_path):
    """The names a spec's metrics: may use are exactly the keys of a run's metrics.json (and
    the summary columns made of them): a metric added to the file must be added to the list."""
    from ffsm.diagrams.metrics import NESTED_METRICS, PER_JOINT_METRICS, RUN_KEYS, SCALAR_METRICS, is_metric_name

    m = simulate(
        load_scenario("saturated-anftsmc", {"horizon": 1.05, "simulator_config.start_time": 0.95}), handle_sigint=False
    ).metrics  # samples after 1 s: max_abs_z_after_1s
    assert set(m) == set(SCALAR_METRICS) | set(PER_JOINT_METRICS) | set(NESTED_METRICS) | set(RUN_KEYS)
    assert {k for k, v in m.items() if isinstance(v, list) and len(v) == 7} == set(PER_JOINT_METRICS) | {
        "u_max",
        "joints",
        "joint_units",
        "position_limits",
        "velocity_limits",
    }
    assert all(list(m[b]) == list(keys) for b, keys in NESTED_METRICS.items())
    for name in ("IAE", "IAE_j7", "IAE_max", "EC_sum1ms_j1", "t_end_s", "simulator.steps", "invariants.com_drift_m"):
        assert is_metric_name(name), name
    for name in ("IAE_j0", "t_end_s_max", "simulator", "scenario", "u_max", "invariants.steps", "iae"):
        assert not is_metric_name(name), name
    # the shipped studies' metrics all pass the check
    from ffsm.diagrams.sweeps.spec import STUDY_DIR, load_spec

    for study in STUDY_DIR.glob("*.yaml"):
        load_spec(study)


def test_report_only_with_other_metrics_replaces_the_plots(tmp_path):
    """--report-only after the spec's metrics changed: the plots are the new metrics', the old
    metric's are gone (no stale figure beside them)."""
    spec = {
        "scenario": "healthy-afsmtc",
        "overrides": {"horizon": 0.02},
        "grid": {"bound.l0": [2.0, 3.0]},
        "metrics": ["IAE"],
    }
    out = tmp_path / "sw"
    sweep(spec, out, workers=0)
    assert sorted(p.name for p in (out / "plots").iterdir()) == ["IAE_max_vs_bound.l0.png"]
    sweep({**spec, "metrics": ["EC"]}, out, workers=0, report_only=True)
    assert sorted(p.name for p in (out / "plots").iterdir()) == ["EC_max_vs_bound.l0.png"]
