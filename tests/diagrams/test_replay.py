"""`ffsm replay`: one self-contained Meshcat HTML file whose recorded poses are the logged
motion (decoded from the file's embedded msgpack, checked against Pinocchio's forward
kinematics of the logged state), and bad input that writes nothing."""

import base64
import json
import re
import shutil

import msgpack
import numpy as np
import pytest
from numpy.testing import assert_allclose

from ffsm.diagrams.cli import main
from ffsm.models.plant import package_map_dir

BODIES = [f"B{i}" for i in range(8)]


def meshcat_commands(html: str) -> list[dict]:
    """Every command embedded in a Meshcat StaticHtml page (base64 msgpack in data: URLs)."""
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)', html)
    return [msgpack.unpackb(base64.b64decode(b), raw=False, strict_map_key=False) for b in blobs]


def pinocchio_pose(x: np.ndarray, body: str):
    """World position and rotation of ``body``'s frame at Drake state x, by Pinocchio."""
    import pinocchio

    model = pinocchio.buildModelFromUrdf(
        str(package_map_dir() / "space_manipulator.urdf"), pinocchio.JointModelFreeFlyer()
    )
    data = model.createData()
    q = np.concatenate([x[4:7], x[1:4], x[:1], x[7:14]])  # [p, qx qy qz qw, joints]
    pinocchio.framesForwardKinematics(model, data, q)
    X = data.oMf[model.getFrameId(body)]
    return X.translation.copy(), X.rotation.copy()


def quat_xyzw_to_matrix(q):
    x, y, z, w = np.asarray(q) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@pytest.fixture(scope="module")
def half_second_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("replay") / "run"
    assert main(["run", "healthy-afsmtc", "--horizon", "0.5", "--no-plots", "--out", str(out), "--replay"]) == 0
    return out


def test_replay_is_self_contained_and_records_the_logged_motion(half_second_run, tmp_path):
    out = tmp_path / "r.html"
    assert main(["replay", str(half_second_run), "--out", str(out), "--fps", "20"]) == 0
    html = out.read_text()
    assert (half_second_run / "replay.html").is_file()  # `ffsm run --replay` wrote its own
    assert not re.search(r'<script[^>]+src=["\']?https?:', html) and not re.search(
        r'<link[^>]+href=["\']?https?:', html
    )
    assert "<title>ffsm replay: healthy-afsmtc, 0-0.5 s, 11 frames at 20 fps; base at true scale</title>" in html
    cmds = meshcat_commands(html)
    objects = {c["path"] for c in cmds if c.get("type") == "set_object"}
    for b in BODIES:  # the eight bodies' visual geometry
        assert any(f"/space_manipulator/{b}/" in p for p in objects), b
    assert any("World" in p for p in objects) and "/ffsm/end_effector_path" in objects
    (anim,) = [c for c in cmds if c.get("type") == "set_animation"]
    tracks = {
        a["path"].rsplit("/", 1)[-1]: {t["name"]: t["keys"] for t in a["clip"]["tracks"]}
        for a in anim["animations"]
        if a["path"].rsplit("/", 1)[-1] in BODIES
    }
    assert set(tracks) == set(BODIES)
    keys = tracks["B7"]
    assert [k["time"] for k in keys[".position"]] == list(range(11))  # 0.5 s × 20 fps + 1
    L = np.load(half_second_run / "log.npz")
    for frame in (4, 10):  # t = 0.2 s and 0.5 s: samples of the 1 ms log
        x = L["x"][int(np.argmin(np.abs(L["t"] - frame / 20)))]
        p, R = pinocchio_pose(x, "B7")
        assert_allclose(keys[".position"][frame]["value"], p, atol=1e-5)
        assert_allclose(quat_xyzw_to_matrix(keys[".quaternion"][frame]["value"]), R, atol=1e-5)
    # the end-effector path: 0.6 m along B7's z (models/README.md) at every log sample
    (line,) = [c for c in cmds if c.get("type") == "set_object" and c["path"] == "/ffsm/end_effector_path"]
    geom = line["object"]["geometries"][0]["data"]["attributes"]["position"]
    raw = getattr(geom["array"], "data", geom["array"])  # a msgpack extension of float32 (little-endian)
    pts = np.frombuffer(raw, dtype="<f4").reshape(-1, 3)
    assert len(pts) == len(L["t"])
    for i in (0, len(pts) - 1):
        p, R = pinocchio_pose(L["x"][i], "B7")
        assert_allclose(pts[i], p + R @ [0.0, 0.0, 0.6], atol=1e-5)


def test_base_magnification_moves_the_base_k_times(half_second_run, tmp_path):
    """--base-scale 100: the base's recorded displacement from its start is 100 × the logged
    one; the title says so."""
    out = tmp_path / "m.html"
    assert main(["replay", str(half_second_run), "--out", str(out), "--fps", "10", "--base-scale", "100"]) == 0
    html = out.read_text()
    assert "base displacement and rotation magnified 100x about the start" in html
    (anim,) = [c for c in meshcat_commands(html) if c.get("type") == "set_animation"]
    tracks = {
        a["path"].rsplit("/", 1)[-1]: {t["name"]: t["keys"] for t in a["clip"]["tracks"]} for a in anim["animations"]
    }
    L = np.load(half_second_run / "log.npz")
    x0, x1 = L["x"][0], L["x"][-1]
    p0, p_end = x0[4:7], x1[4:7]
    assert np.linalg.norm(p_end - p0) > 1e-6
    assert_allclose(np.array(tracks["B0"][".position"][-1]["value"]) - p0, 100 * (p_end - p0), rtol=1e-6, atol=1e-9)
    # the base's rotation from its start: 100 × the logged angle about the same axis
    R0, R1 = (quat_xyzw_to_matrix(list(x[1:4]) + [x[0]]) for x in (x0, x1))
    angle = lambda R: np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))  # noqa: E731
    R1_shown = quat_xyzw_to_matrix(tracks["B0"][".quaternion"][-1]["value"])
    assert angle(R1 @ R0.T) > 1e-5
    assert_allclose(angle(R1_shown @ R0.T), 100 * angle(R1 @ R0.T), rtol=1e-6)

    # the joints stay true: B7's pose relative to B0 is the logged one
    def relative(tr, k):
        R = quat_xyzw_to_matrix(tr[".quaternion"][k]["value"])
        return R, np.array(tr[".position"][k]["value"])

    (Rb, pb), (R7, p7) = relative(tracks["B0"], -1), relative(tracks["B7"], -1)
    (Rb_log, pb_log), (R7_log, p7_log) = pinocchio_pose(x1, "B0")[::-1], pinocchio_pose(x1, "B7")[::-1]
    assert_allclose(Rb.T @ R7, Rb_log.T @ R7_log, atol=1e-6)
    assert_allclose(Rb.T @ (p7 - pb), Rb_log.T @ (p7_log - pb_log), atol=1e-6)


def test_frames_land_in_their_own_slot_and_quaternions_stay_continuous(half_second_run, tmp_path):
    """90 fps over 0.3 s: 28 frames, one key per frame index (k/fps can round below k);
    a log whose quaternion flips sign between samples interpolates through the rotation."""
    from ffsm.diagrams.replay import _frames

    out = tmp_path / "r90.html"
    assert main(["replay", str(half_second_run), "--out", str(out), "--fps", "90"]) == 0
    (anim,) = [c for c in meshcat_commands(out.read_text()) if c.get("type") == "set_animation"]
    (b7,) = [a for a in anim["animations"] if a["path"].endswith("/B7")]
    assert [k["time"] for k in b7["clip"]["tracks"][0]["keys"]] == list(range(46))  # 0.5 s × 90 + 1
    t = np.array([0.0, 1.0])
    q = np.zeros((2, 14))
    q[0, :4] = [np.cos(0.1), np.sin(0.1), 0, 0]
    q[1, :4] = -np.array([np.cos(0.2), np.sin(0.2), 0, 0])  # the same rotation as +(cos .2, sin .2)
    _, qf = _frames(t, q, 2.0)
    assert_allclose(qf[1, :4], [np.cos(0.15), np.sin(0.15), 0, 0], atol=1e-12)  # the half-way rotation


def test_a_stopped_run_replays_to_where_it_stopped(tmp_path):
    out = tmp_path / "stopped"
    assert (
        main(
            [
                "run",
                "healthy-afsmtc",
                "--horizon",
                "0.5",
                "--no-plots",
                "--out",
                str(out),
                "--set",
                "on_bound_violation=stop",
            ]
        )
        == 3
    )
    t_end = json.loads((out / "metrics.json").read_text())["t_end_s"]
    assert 0.2 < t_end < 0.25
    assert main(["replay", str(out), "--fps", "100"]) == 0
    (anim,) = [c for c in meshcat_commands((out / "replay.html").read_text()) if c.get("type") == "set_animation"]
    (b7,) = [a for a in anim["animations"] if a["path"].endswith("/B7")]
    assert len(b7["clip"]["tracks"][0]["keys"]) == int(np.floor(t_end * 100 + 1e-9)) + 1


def test_bad_input_exit_2_one_line_nothing_written(half_second_run, tmp_path, capsys):
    no_log = tmp_path / "case"  # a sweep case kept with --no-logs
    no_log.mkdir()
    for f in ("scenario.yaml", "metrics.json"):
        shutil.copy(half_second_run / f, no_log / f)
    no_x = tmp_path / "nox"
    shutil.copytree(no_log, no_x)
    np.savez(no_x / "log.npz", t=np.arange(3.0))
    not_a_run = tmp_path / "plain"
    not_a_run.mkdir()
    cases = [
        ([str(no_log)], "RUN_DIR: has no log.npz"),
        ([str(no_x)], "RUN_DIR: log.npz holds no plant state"),
        ([str(not_a_run)], "RUN_DIR: is not a run folder"),
        ([str(half_second_run), "--fps", "0"], "--fps: must be a number in (0, 1000]"),
        ([str(half_second_run), "--fps", "nan"], "--fps: must be a number in (0, 1000]"),
        ([str(half_second_run), "--base-scale", "0.5"], "--base-scale: must be a number >= 1"),
        ([str(half_second_run), "--out", str(tmp_path / "r.txt")], "--out: must be an .html file"),
    ]
    default = half_second_run / "replay.html"  # where a bad --fps or --base-scale would write
    stamp = default.stat().st_mtime_ns
    for args, message in cases:
        before = sorted(p.name for p in tmp_path.rglob("*"))
        assert main(["replay", *args]) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1, err
        assert sorted(p.name for p in tmp_path.rglob("*")) == before  # nothing written
        assert default.stat().st_mtime_ns == stamp and sorted(p.name for p in half_second_run.iterdir()) == [
            "log.npz",
            "metrics.json",
            "replay.html",
            "scenario.yaml",
        ]


def test_meshcat_serves_live_and_prints_the_url(half_second_run, monkeypatch, capsys):
    """--meshcat: the same recording on a live Meshcat server; the URL printed; Ctrl-C ends it
    with exit 0 (here the wait loop is interrupted at once), and nothing is written."""
    import time

    before = sorted(p.name for p in half_second_run.iterdir())

    def interrupted(_):
        raise KeyboardInterrupt

    monkeypatch.setattr(time, "sleep", interrupted)
    assert main(["replay", str(half_second_run), "--meshcat", "--fps", "10"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"open http://localhost:\d+ \(Ctrl-C to stop\)", out), out
    assert sorted(p.name for p in half_second_run.iterdir()) == before
    assert main(["replay", str(half_second_run), "--meshcat", "--out", "x.html"]) == 2
