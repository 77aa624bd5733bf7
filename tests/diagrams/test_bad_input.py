"""Bad input on the surfaces of models, sweeps and reproductions: each class is exit 2 with one
line naming the field or file and what is allowed, checked before any run starts, with nothing
half-written; a run whose metrics are missing still gets its report, and a run that cannot
write its replay says so in its summary line."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from ffsm.diagrams import load_scenario
from ffsm.diagrams.cli import main
from ffsm.diagrams.paper.runs import TREATMENT_KEY
from ffsm.diagrams.paper.treatment import ACCURACY_KEY
from ffsm.diagrams.sweeps import engine
from ffsm.systems.params import ParameterError

DATA = Path(__file__).resolve().parent.parent / "data"
STUDY = Path(__file__).resolve().parents[2] / "docs" / "studies" / "barrier-margin" / "summary.csv"


def one_line_error(capsys, field) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"ffsm: error: {field}: "), err
    assert "Traceback" not in err
    return err


@pytest.fixture
def no_runs(monkeypatch):
    """Records every task the engine would run (none may start)."""
    ran = []
    monkeypatch.setattr(engine, "run_task", lambda task: ran.append(task.key))
    return ran


# ------------------------------------------------------------------ model.packages


@pytest.mark.parametrize("how", ["file", "set"])
def test_model_packages_that_is_no_mapping_is_named(how, tmp_path, capsys):
    if how == "file":
        path = tmp_path / "s.yaml"
        path.write_text("base: healthy-proposed\nmodel:\n  packages: [meshes]\n")
        args = ["run", str(path)]
    else:
        args = ["run", "healthy-proposed", "--set", "model.packages=./meshes"]
    assert main([*args, "--out", str(tmp_path / "out")]) == 2
    err = one_line_error(capsys, "model.packages")
    assert "must be a mapping of package name to folder" in err
    assert not (tmp_path / "out").exists()
    with pytest.raises(ParameterError, match="^model.packages: must be a mapping") as e:
        load_scenario("healthy-proposed", {"model.packages": "{meshes: [a]}"})  # a folder that is no string
    assert e.value.field == "model.packages"


# ------------------------------------------------------------------ resumes


@pytest.mark.parametrize("content", ["[]", "null", "3"])
def test_a_sweep_resumed_on_a_manifest_that_is_no_mapping_is_exit_2(content, tmp_path, capsys, no_runs):
    out = tmp_path / "sw"
    out.mkdir()
    (out / "manifest.json").write_text(content)
    spec = tmp_path / "spec.yaml"
    spec.write_text("scenario: healthy-afsmtc\noverrides: {horizon: 0.01}\nvariants: {a: {}}\n")
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "0"]) == 2
    err = one_line_error(capsys, "--out")
    assert f"{out / 'manifest.json'} is not a sweep manifest" in err and "--no-resume" in err
    assert no_runs == [] and sorted(p.name for p in out.iterdir()) == ["manifest.json"]
    assert (out / "manifest.json").read_text() == content


def test_a_damaged_metrics_file_of_a_resumed_case_runs_that_case_again(tmp_path):
    yaml = load_scenario("healthy-afsmtc", {"horizon": 0.01}).to_yaml()
    task = engine.Task("a", yaml, tmp_path / "a", log=False)
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "scenario.yaml").write_text(yaml)
    for damaged in ("[]", "{not json"):
        (tmp_path / "a" / "metrics.json").write_text(damaged)
        with pytest.raises(ValueError):
            engine.Outcome.from_folder("a", tmp_path / "a")
    outcomes, _ = engine.run_tasks([task], workers=0, resume=True)
    assert not outcomes[0].reused and outcomes[0].exit_code == 0
    assert json.loads((tmp_path / "a" / "metrics.json").read_text())["t_end_s"] == pytest.approx(0.01)


def test_reproduce_into_a_folder_whose_runs_is_a_file_is_exit_2_before_any_run(tmp_path, capsys, no_runs):
    out = tmp_path / "rep"
    out.mkdir()
    (out / "runs").write_text("not a folder")
    assert main(["reproduce", "--out", str(out), "--only", "healthy-afsmtc", "--jobs", "0"]) == 2
    assert "must be a folder, not a file" in one_line_error(capsys, "--out")
    assert no_runs == [] and sorted(p.name for p in out.iterdir()) == ["runs"]


def test_a_run_that_ends_without_metrics_still_gets_its_report(tmp_path, monkeypatch):
    """A run whose folder cannot be written (its worker's OSError) is a row with its cause."""
    from ffsm.diagrams.paper.reproduce import reproduce

    def unwritable(task):
        return engine.Outcome(task.key, task.out, 3, None, error=f"OSError: [Errno 20] Not a directory: '{task.out}'")

    monkeypatch.setattr(engine, "run_task", unwritable)
    out = tmp_path / "rep"
    assert reproduce(out, jobs=0, only=["healthy-afsmtc"], figures=False, run_plots=False) == 3
    rows = [ln for ln in (out / "report.md").read_text().splitlines() if ln.startswith("| healthy-afsmtc |")]
    cause = f"OSError: [Errno 20] Not a directory: '{out / 'runs' / 'healthy-afsmtc'}'"
    assert rows == [f"| healthy-afsmtc | no result ({cause}) | — | — | — | — | — | — |"]
    assert (out / "report.html").is_file()


# ------------------------------------------------------------------ --study


def damaged_studies(root: Path) -> dict:
    text = STUDY.read_text()
    header = text.splitlines()[0]
    cut = {
        "corrupt parquet": ("summary.parquet", b"PAR1 not a parquet file"),
        "binary csv": ("summary.csv", b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 8),  # a PNG by that name
        "cut inside its header": ("summary.csv", header[: header.index(TREATMENT_KEY) + len(TREATMENT_KEY)].encode()),
        "cut right after its header": ("summary.csv", (header + "\n").encode()),
    }
    out = {}
    for label, (name, data) in cut.items():
        folder = root / label.replace(" ", "-")
        folder.mkdir()
        (folder / name).write_bytes(data)
        out[label] = folder
    return out


@pytest.mark.parametrize(
    "label, said",
    [
        ("corrupt parquet", "summary.parquet cannot be read as a table (ArrowInvalid"),
        ("binary csv", "summary.csv cannot be read as a table (UnicodeDecodeError"),
        ("cut inside its header", "summary.csv has no column max_abs_z_any_step (a summary cut short"),
        ("cut right after its header", "summary.csv holds no cases (only its header)"),
    ],
)
def test_a_damaged_study_is_exit_2_before_any_run(label, said, tmp_path, capsys, no_runs):
    study = damaged_studies(tmp_path)[label]
    out = tmp_path / "rep"
    assert main(["reproduce", "--out", str(out), "--only", "healthy-afsmtc", "--jobs", "0", "--study", str(study)]) == 2
    assert said in one_line_error(capsys, "--study")
    assert no_runs == [] and not out.exists()


def test_a_study_the_report_cannot_read_is_refused_before_any_run(tmp_path, capsys, no_runs):
    """Columns and rows present, but an accuracy that is no number: the report's treatment
    section is tried on it first."""
    df = pd.read_csv(STUDY).head(8)
    df[ACCURACY_KEY] = "fast"
    (tmp_path / "study").mkdir()
    df.to_csv(tmp_path / "study" / "summary.csv", index=False)
    assert (
        main(
            [
                "reproduce",
                "--out",
                str(tmp_path / "rep"),
                "--only",
                "healthy-afsmtc",
                "--jobs",
                "0",
                "--study",
                str(tmp_path / "study"),
            ]
        )
        == 2
    )
    assert "its summary cannot be read as the treatment study (TypeError" in one_line_error(capsys, "--study")
    assert no_runs == []


# ------------------------------------------------------------------ FFSM_JIT


def _ffsm(env_update, *args):
    env = {k: v for k, v in os.environ.items() if k not in ("FFSM_JIT", "NUMBA_DISABLE_JIT")}
    env.update(env_update)
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, timeout=120)


def test_ffsm_jit_other_than_0_or_1_is_exit_2_naming_it():
    p = _ffsm({"FFSM_JIT": "off"}, "-m", "ffsm.diagrams", "list")
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr == (
        "ffsm: error: FFSM_JIT: must be 0 (the law as numpy) or 1 (compiled when numba is "
        "installed), or unset (the same as 1) (got 'off')\n"
    )


def test_ffsm_jit_unset_compiles_when_numba_is_installed():
    import importlib.util

    p = _ffsm({}, "-c", "from ffsm.models import jit; print(jit.MODE, jit.ENV_ERROR)")
    assert p.returncode == 0, p.stderr
    if importlib.util.find_spec("numba") is not None:
        import numba

        assert p.stdout == f"numba {numba.__version__} None\n"
    else:
        assert p.stdout == "numpy None\n"


def test_simulate_refuses_a_bad_ffsm_jit(monkeypatch):
    from ffsm.diagrams import simulate
    from ffsm.models import jit

    monkeypatch.setattr(jit, "ENV_ERROR", ParameterError("FFSM_JIT", "must be 0 or 1", "no"))
    with pytest.raises(ParameterError, match="^FFSM_JIT: "):
        simulate(load_scenario("healthy-afsmtc", {"horizon": 0.01}))


# ------------------------------------------------------------------ replay


def test_a_run_that_cannot_write_its_replay_says_why_in_its_summary_line(tmp_path, capsys):
    model = tmp_path / "nomesh.urdf"
    model.write_text(
        (DATA / "models" / "one_joint.urdf")
        .read_text()
        .replace('<box size="0.5 0.5 0.5"/>', '<mesh filename="nowhere.obj"/>')
    )
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"""model: {{url: {model}}}
controller: {{kind: proposed, proposed: {{K1: 1.5, K2: 1.0, Gamma4: 2.0}}}}
trajectory: {{offset: [0.6], amplitude: [[-0.3, 0.15, 0.0]]}}
horizon: 0.005
""")
    assert main(["run", str(scenario), "--out", str(tmp_path / "run"), "--replay", "--no-plots"]) == 0
    summary = capsys.readouterr().out.strip().splitlines()
    assert len(summary) == 1 and summary[0].startswith("s: t_end = 0.005 s")
    said = "; no replay.html: ParameterError: model.url: cannot load the model: "
    mesh = tmp_path / "nowhere.obj"  # the pre-pass makes the relative path absolute
    assert said in summary[0] and summary[0].split(said)[1].startswith(
        f"{model}:6: error: URI '{mesh}' resolved to '{mesh}' which does not exist. (got "
    )
    assert summary[0].endswith(f"; wrote {tmp_path / 'run'}")
    assert (tmp_path / "run" / "metrics.json").is_file() and not (tmp_path / "run" / "replay.html").exists()
