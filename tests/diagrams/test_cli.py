"""The ffsm command as a user meets it: subprocesses for the entry points, in-process
``main`` for the table of bad inputs (same code path, faster)."""

import json
import signal
import subprocess
import sys

import numpy as np
import pytest

from ffsm.diagrams.cli import main


def ffsm(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "ffsm.diagrams", *args], capture_output=True, text=True, timeout=300, **kw
    )


def test_help_list_and_graph_ports(tmp_path, capsys):
    """In process (the console script and `python -m` are run by the tests below)."""
    with pytest.raises(SystemExit) as done:
        main(["run", "--help"])
    stdout = capsys.readouterr().out
    assert done.value.code == 0 and "--set" in stdout and "--horizon" in stdout and "--replay" in stdout
    assert main(["list"]) == 0
    out = capsys.readouterr().out.split("studies (ffsm sweep NAME):")
    scen = [ln.split()[0] for ln in out[0].splitlines()[1:] if ln.strip()]
    out = out[1].split("controller kinds (controller.kind; or an import path package.module:Class):")
    studies = [ln.split()[0] for ln in out[0].splitlines() if ln.strip()]
    kinds = {ln.split()[0]: ln for ln in out[1].splitlines() if ln.strip()}
    from ffsm.diagrams.scenario import shipped_scenarios
    from ffsm.diagrams.sweeps.spec import shipped_studies

    assert scen == list(shipped_scenarios()) and len(scen) == 16 and "halfpeak-anftsmc" in scen
    assert studies == list(shipped_studies()) and {"barrier-margin", "robustness-mc", "sample-rate"} <= set(studies)
    assert list(kinds)[:3] == ["proposed", "ftsmc", "anftsmc"]  # registered like any other, then entry points
    assert (
        "ffsm.systems.examples.computed_torque:ComputedTorqueController; entry point of ffsm"
        in kinds["computed-torque"]
    )
    assert main(["graph", "saturated-proposed", "--ports", "--out", str(tmp_path / "g.dot")]) == 0
    stdout = capsys.readouterr().out
    assert "ppc_controller" in stdout and "in  delta_c" in stdout and "out u_c" in stdout
    assert "digraph" in (tmp_path / "g.dot").read_text()


def test_console_script_installed():
    import shutil
    import sysconfig
    from pathlib import Path

    exe = Path(sysconfig.get_path("scripts")) / "ffsm"  # where pip puts console scripts
    exe = str(exe) if exe.exists() else shutil.which("ffsm")
    assert exe, "the `ffsm` console script is not installed (pip install -e .)"
    r = subprocess.run([exe, "list"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "saturated-proposed" in r.stdout


BAD = [
    (["--set", "controller.proposed.foo=1"], "controller.proposed.foo: unknown key"),
    (["--set", "horizon=abc"], "horizon: must be a number"),
    (["--set", "controller.proposed.K1=[1, 2]"], "controller.proposed.K1: must be a list of 7 numbers"),
    (["--set", "controller.proposed.eta=[1, 2]"], "controller.proposed.eta: must be a list of 3 numbers"),
    (["--set", "controller.proposed.p=12"], "controller.proposed.p: must be a positive odd integer"),
    (["--set", "controller.proposed.p=15"], "controller.proposed.p: must be < q"),
    (["--set", "controller.proposed.m1=5"], "controller.proposed.m1: must be > n1"),
    (["--set", "controller.proposed.gamma1=0"], "controller.proposed.gamma1: must be > 0"),
    (["--set", "controller.proposed.gamma2=.nan"], "controller.proposed.gamma2: must be a finite number"),
    (["--set", "bound.rho0=1e-6"], "bound.rho0: must be > rho_inf"),
    (["--set", "initial.q=[0.5, 1.047, 0, 0.785, 0.785, 0, 0.5236]"], "initial.q: initial error must lie inside"),
    (["--set", "actuators.u_max=[0, 1, 1, 1, 1, 1, 1]"], "actuators.u_max: must be 7 numbers > 0"),
    (["--set", "actuators.u_max=[.inf, 1, 1, 1, 1, 1, 1]"], "actuators.u_max[0]: must be a finite number"),
    (["--horizon", "0"], "horizon: must be > 0"),
    (["--horizon", "-2"], "horizon: must be > 0"),
    (["--set", "simulator_config.integration_scheme=rk9"], "simulator_config.integration_scheme: must be one of"),
    (["--set", "simulator_config.accuracy=-1"], "simulator_config.accuracy: must be > 0"),
    (["--set", "model.url=/nonexistent/robot.urdf"], "model.url: no such model file"),
    (
        ["--set", "controller.kind=pid"],
        "controller.kind: unknown kind; known: proposed, ftsmc, anftsmc, computed-torque; or an import path",
    ),
    (["--set", "controller.kind=no_such_module:C"], "controller.kind: cannot import 'no_such_module'"),
    (["--set", "controller.kind=ffsm.systems.params:vector"], "controller.kind: must name a JointSpaceController"),
    (
        ["--set", "controller.kind=computed-torque", "--set", "controller.params.Kq=1"],
        "controller.params.Kq: unknown key; allowed: Kp, Kd",
    ),
    (
        ["--set", "controller.kind=computed-torque", "--set", "controller.params.Kp=[3, 3]"],
        "controller.params.Kp: must be a list of 7 numbers",
    ),
    (["--set", "controller.proposed.K1=[1, 1]"], "controller.proposed.K1: must be a list of 7 numbers"),
    (
        ["--set", "controller.kind=computed-torque", "--set", "controller.params.Kd=[1, 1, 1, 1, 1, 1, -1]"],
        "controller.params.Kd: must be 7 numbers > 0",
    ),
    (["--set", "controller.params.Kp=1"], "controller.params: is for kinds that are not shipped"),
    (["--set", "trajectory.kind=spline"], "trajectory.kind: must be one of exponential, waypoints, file"),
    (
        ["--set", "trajectory.kind=file", "--set", "trajectory.file=/nonexistent.npz"],
        "trajectory.file: must name an existing .npz or .csv file",
    ),
    (
        [
            "--set",
            "trajectory.kind=waypoints",
            "--set",
            "trajectory.times=[0, 1, 1]",
            "--set",
            "trajectory.positions=[[0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0, 0]]",
        ],
        "trajectory.times: times must increase strictly (t[2] = 1 after t[1] = 1)",
    ),
    (["--set", "on_bound_violation=ignore"], "on_bound_violation: must be 'record' or 'stop'"),
    (["--set", "horizon"], "--set: must be key=value"),
]


@pytest.mark.parametrize("args,message", BAD, ids=[m.split(":")[0] for _, m in BAD])
def test_bad_input_exit_2_one_line_nothing_written(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    code = main(["run", "saturated-proposed", "--out", str(out), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and message in err and "Traceback" not in err, err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_bad_files(tmp_path, capsys):
    bad_urdf = tmp_path / "bad.urdf"
    bad_urdf.write_text("<robot name='x'><link name='B0'>")
    cases = [
        (["run", "no-such-scenario"], "scenario: unknown scenario name"),
        (["run", "saturated-proposed", "--set", f"model.url={bad_urdf}"], "model.url: cannot load the model"),
    ]
    bad_yaml = tmp_path / "broken.yaml"
    bad_yaml.write_text("controller: [unclosed\n")
    cases.append((["run", str(bad_yaml)], "scenario:"))
    a_file = tmp_path / "file"
    a_file.write_text("x")
    cases.append((["run", "healthy-proposed", "--horizon", "0.01", "--out", str(a_file / "sub")], "out:"))
    cases.append((["graph", "healthy-proposed", "--out", str(a_file / "g.dot")], "--out:"))
    cases.append((["reproduce", "--jobs", "-1", "--out", str(tmp_path / "r")], "--jobs: must be an integer >= 0"))
    cases.append((["bench", "--json", str(a_file / "b.json")], "--json:"))
    cases.append((["bench", "no-such-scenario"], "scenario: unknown scenario name"))
    cases.append((["bench", "healthy-afsmtc", "--set", "controller.proposed.gamma1=-1"], "controller.proposed.gamma1"))
    cases.append((["bench", "healthy-afsmtc", "--set", "gamma1"], "--set: must be key=value"))
    cases.append((["bench", "--horizon", "-1"], "--horizon: must be"))
    for args, message in cases:
        assert main(args) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err and "Traceback" not in err, err


def test_bad_input_through_a_real_subprocess(tmp_path):
    r = ffsm("run", "saturated-proposed", "--out", str(tmp_path / "o"), "--set", "controller.proposed.q=4")
    assert r.returncode == 2
    assert r.stderr.strip() == "ffsm: error: controller.proposed.q: must be a positive odd integer (got 4)"
    assert not (tmp_path / "o").exists()
    r = ffsm("run", "--bogus-flag")
    assert r.returncode == 2 and r.stderr.count("\n") == 1


def test_run_then_sigint_keeps_partial_log(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "ffsm.diagrams",
            "run",
            "healthy-afsmtc",
            "--out",
            str(out),
            "--horizon",
            "4",
            "--no-plots",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # wait for the first progress line (10 % of the horizon), then interrupt
    seen = []
    for line in proc.stderr:
        seen.append(line)
        if "t =" in line:
            break
    assert seen and "t =" in seen[-1], seen
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    m = json.loads((out / "metrics.json").read_text())
    assert m["partial"] is True and "interrupted" in m["failure"]["cause"]
    log = np.load(out / "log.npz")
    assert 0.4 <= log["t"][-1] < 4.0
    assert len(m["failure"]["last_state"]) == 27


def test_run_success_exit_0(tmp_path):
    out = tmp_path / "ok"
    r = ffsm("run", "healthy-afsmtc", "--horizon", "0.1", "--out", str(out), "--no-plots")
    assert r.returncode == 0, r.stderr
    assert "bound held" in r.stdout
    assert {p.name for p in out.iterdir()} == {"log.npz", "metrics.json", "scenario.yaml"}


def test_graph_svg_with_a_stand_in_dot_and_without_dot(tmp_path, capsys, monkeypatch):
    """`ffsm graph --out g.svg`: with a `dot` on PATH (here a stand-in script that records its
    arguments and writes a file) the SVG is made from the written .dot; without one, an SVG
    asked for is bad input (exit 2, nothing written) and a .dot alone gets the hint.
    In process, PATH set for each call."""
    bindir = tmp_path / "bin"
    bindir.mkdir()
    fake = bindir / "dot"
    fake.write_text(
        "#!/bin/sh\n"
        'echo "$@" > "$(dirname "$0")/args"\n'
        "for last; do :; done\n"
        'printf \'<svg xmlns="http://www.w3.org/2000/svg">stand-in</svg>\' > "$last"\n'
    )
    fake.chmod(0o755)
    monkeypatch.setenv("PATH", f"{bindir}:/usr/bin:/bin")
    assert main(["graph", "saturated-proposed", "--out", str(tmp_path / "g.svg")]) == 0
    capsys.readouterr()
    assert "stand-in" in (tmp_path / "g.svg").read_text() and "digraph" in (tmp_path / "g.dot").read_text()
    args = (bindir / "args").read_text().split()
    assert args[0] == "-Tsvg" and args[1] == str(tmp_path / "g.dot")
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    assert main(["graph", "saturated-proposed", "--out", str(tmp_path / "n" / "g.svg")]) == 2
    err = capsys.readouterr().err
    assert "needs Graphviz's `dot`" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "n").exists()
    assert main(["graph", "saturated-proposed", "--out", str(tmp_path / "m" / "g.dot")]) == 0
    assert "hint: install Graphviz" in capsys.readouterr().out and (tmp_path / "m" / "g.dot").is_file()
    assert not (tmp_path / "m" / "g.svg").exists()


def test_committed_diagram_svg_is_the_shipped_diagram():
    """The architecture page's figure (docs/figures/saturated-proposed.svg) is the `ffsm graph
    saturated-proposed` output: every system is in it."""
    from pathlib import Path

    from ffsm.diagrams import build_diagram, load_scenario

    svg = (Path(__file__).resolve().parents[2] / "docs" / "figures" / "saturated-proposed.svg").read_text()
    diagram, _ = build_diagram(load_scenario("saturated-proposed"))
    for system in diagram.GetSystems():
        assert system.get_name() in svg, system.get_name()
