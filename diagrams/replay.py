"""``ffsm replay``: a run's logged plant state on the URDF's visual geometry, in Meshcat.

Drake's own tools only: the URDF parsed into a ``MultibodyPlant`` registered with a
``SceneGraph`` (visual geometry, illustration role), the logged positions fed frame by
frame into ``MultibodyPositionToGeometryPose``, a ``MeshcatVisualizer`` on the SceneGraph,
Meshcat's recording (``StartRecording`` at ``fps``, one frame per 1/fps s of simulated time,
the positions interpolated linearly between 1 ms log samples and the quaternion
renormalised), and ``Meshcat.StaticHtml()``: one self-contained HTML file (Meshcat's
JavaScript and every command inline) with the animation and its time slider. The World frame
is drawn as a triad; each end effector's path (``model.end_effectors``; the paper's model: the
point 0.6 m along B7's z; any other model: the origin of each body without a child, the end of
each arm), over every log sample, as a line; a ``task_space`` run's planned end-effector
paths (``ee_planned``, at true scale) as green lines beside them; the camera frames every body
over the run. The
model is the run's own (``model.url`` or its bus and arms, with its ``model.packages``): its
visual geometry, meshes included, parsed through the pre-pass whatever ``model.strict`` says
(``ffsm.models.robot.add_drawn_robot``: collision geometry dropped, so STL collision meshes,
which Drake's SceneGraph cannot take, do not stop the drawing).

The floating base drifts by millimetres and milliradians. ``base_scale`` k magnifies the
base's displacement and rotation about its initial pose (p0 + k (p − p0), and the rotation
R R0ᵀ of angle θ scaled to k θ about its axis); the joint angles stay true, so the drawn arm
and its end-effector path are those of the magnified base. The page's title states k.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from pathlib import Path

import numpy as np

from ffsm.diagrams.files import UMASK, check_writable
from ffsm.diagrams.model_config import ModelConfig, end_effectors
from ffsm.diagrams.scenario import load_raw, model_config
from ffsm.models.robot import load_robot
from ffsm.systems.params import ParameterError

DEFAULT_FPS = 30.0
MAX_PATH_POINTS = 4000  # the end-effector line: at most this many log samples (evenly strided)


def _load(run) -> tuple[dict, ModelConfig, str, Path | None]:
    """(logs, model block, name, folder) of a run folder or a ``RunResult``; ParameterError
    (field ``RUN_DIR``) for what cannot be replayed. Only the model block and the name are
    read from the folder's scenario.yaml (raw), so that a run replays even where its
    controller kind or trajectory file cannot be loaded any more."""
    if not isinstance(run, (str, os.PathLike)):  # a RunResult (ffsm.diagrams.simulate)
        if run.logs is None or "x" not in run.logs or len(run.logs.get("t", [])) < 1:
            raise ParameterError("RUN_DIR", "the run has no log of the plant state")
        return run.logs, run.scenario.model, run.scenario.name, run.out
    folder = Path(run)
    if not folder.is_dir() or not (folder / "scenario.yaml").is_file() or not (folder / "metrics.json").is_file():
        raise ParameterError("RUN_DIR", "is not a run folder (it needs scenario.yaml and metrics.json)", str(run))
    if not (folder / "log.npz").is_file():
        raise ParameterError("RUN_DIR", "has no log.npz (a sweep case run with --no-logs keeps metrics only)", str(run))
    try:
        logs = dict(np.load(folder / "log.npz"))
    except Exception as err:
        raise ParameterError("RUN_DIR", f"log.npz cannot be read ({type(err).__name__})", str(run)) from None
    if (
        "x" not in logs
        or "t" not in logs
        or logs["x"].ndim != 2
        or logs["x"].shape[1] < 15
        or (logs["x"].shape[1] - 13) % 2
        or not len(logs["t"])
    ):
        raise ParameterError("RUN_DIR", "log.npz holds no plant state x (13 + 2n per sample)", str(run))
    raw = load_raw(folder / "scenario.yaml")
    config = model_config(folder / "scenario.yaml")  # the model block alone: the rest need not load
    return logs, config, str(raw.get("name", folder.name)), folder


def check_fps(fps) -> float:
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not math.isfinite(fps) or not 0.0 < fps <= 1000.0:
        raise ParameterError("--fps", "must be a number in (0, 1000] (frames per simulated second)", fps)
    return float(fps)


def magnified_positions(q: np.ndarray, k: float) -> np.ndarray:
    """Plant positions [quaternion wxyz, position, n joints] (N×(7 + n)) with the base's
    displacement and rotation about the first sample magnified k times."""
    from pydrake.common.eigen_geometry import AngleAxis, Quaternion
    from pydrake.math import RotationMatrix

    if k == 1.0:
        return np.array(q, float)
    out = np.array(q, float)
    R0 = RotationMatrix(Quaternion(q[0, :4] / np.linalg.norm(q[0, :4])))
    p0 = q[0, 4:7]
    for i in range(len(q)):
        dR = RotationMatrix(Quaternion(q[i, :4] / np.linalg.norm(q[i, :4]))).multiply(R0.inverse())
        aa = dR.ToAngleAxis()
        R = RotationMatrix(AngleAxis(k * aa.angle(), aa.axis())).multiply(R0)
        out[i, :4] = R.ToQuaternion().wxyz()
        out[i, 4:7] = p0 + k * (q[i, 4:7] - p0)
    return out


def _frames(t: np.ndarray, q: np.ndarray, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """Frame times k/fps over [t0, t_end] and the positions there: linear between log
    samples, the quaternion's sign made continuous first (q and −q are one rotation, and
    ``ToQuaternion`` picks w ≥ 0) and the result renormalised."""
    n = int(math.floor((t[-1] - t[0]) * fps + 1e-9)) + 1
    times = t[0] + np.arange(n) / fps
    q = np.array(q, float)
    flips = np.cumsum(np.r_[0, np.sum(q[1:, :4] * q[:-1, :4], axis=1) < 0]) % 2 == 1
    q[flips, :4] *= -1.0
    qf = np.stack([np.interp(times, t, q[:, j]) for j in range(q.shape[1])], 1)
    qf[:, :4] /= np.linalg.norm(qf[:, :4], axis=1, keepdims=True)
    return times, qf


def _diagram(model: ModelConfig, meshcat):
    from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role, SceneGraph
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.rendering import MultibodyPositionToGeometryPose
    from pydrake.visualization import AddFrameTriadIllustration

    from ffsm.models.robot import add_drawn_robot

    builder = DiagramBuilder()
    scene_graph = builder.AddNamedSystem("scene_graph", SceneGraph())
    plant = MultibodyPlant(0.0)
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    instances, prefixes, _ = add_drawn_robot(plant, model.source())
    plant.Finalize()
    # long enough to reach out of the base body, whose centre starts at the World origin
    AddFrameTriadIllustration(scene_graph=scene_graph, body=plant.world_body(), name="World", length=1.6, radius=0.012)
    to_pose = builder.AddNamedSystem("positions_to_poses", MultibodyPositionToGeometryPose(plant))
    builder.Connect(to_pose.get_output_port(), scene_graph.get_source_pose_port(plant.get_source_id()))
    builder.ExportInput(to_pose.get_input_port(), "positions")
    MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration))
    bodies = {
        prefixes[inst] + plant.get_body(b).name(): plant.get_body(b)
        for inst in instances
        for b in plant.GetBodyIndices(inst)
    }  # by the robot's names
    return builder.Build(), plant, bodies


def body_points(plant, bodies, q: np.ndarray, point=(0.0, 0.0, 0.0)) -> np.ndarray:
    """World positions (N × len(bodies) × 3) of ``point`` (in each body's frame) at positions q (N×(7 + n))."""
    ctx = plant.CreateDefaultContext()
    out = np.empty((len(q), len(bodies), 3))
    for i, qi in enumerate(q):
        plant.SetPositions(ctx, qi)
        out[i] = [b.EvalPoseInWorld(ctx).multiply(np.asarray(point, float)) for b in bodies]
    return out


def check_base_scale(base_scale) -> float:
    if (
        isinstance(base_scale, bool)
        or not isinstance(base_scale, (int, float))
        or not math.isfinite(base_scale)
        or base_scale < 1.0
    ):
        raise ParameterError("--base-scale", "must be a number >= 1 (1: true scale)", base_scale)
    return float(base_scale)


def record(run, *, fps: float = DEFAULT_FPS, base_scale: float = 1.0, meshcat=None, loaded=None):
    """Builds the scene and records the animation on ``meshcat`` (a new ``Meshcat`` when
    None); returns (meshcat, info dict: frames, t_end, base_scale, name). ``loaded``: what
    ``_load(run)`` returned, when the caller has it already."""
    from pydrake.geometry import Meshcat, Rgba

    fps, base_scale = check_fps(fps), check_base_scale(base_scale)
    logs, model, name, _ = loaded or _load(run)
    robot = load_robot(source=model.source())
    t = np.asarray(logs["t"], float)
    if logs["x"].shape[1] != robot.nq + robot.nv:
        raise ParameterError(
            "RUN_DIR",
            f"log.npz's plant state has {logs['x'].shape[1]} entries per sample, but "
            f"the model {model.url} has {robot.nq + robot.nv}",
        )
    q = magnified_positions(np.asarray(logs["x"], float)[:, : robot.nq], float(base_scale))
    if meshcat is None:
        import logging

        drake_log = logging.getLogger("drake")
        level = drake_log.level
        drake_log.setLevel(logging.WARNING)  # no "listening at" line for a file that needs no server
        try:
            meshcat = Meshcat()
        finally:
            drake_log.setLevel(level)
    diagram, plant, bodies = _diagram(model, meshcat)
    ctx = diagram.CreateDefaultContext()
    times, qf = _frames(t, q, fps)
    idx = np.unique(np.r_[np.arange(0, len(t), max(1, int(math.ceil(len(t) / MAX_PATH_POINTS)))), len(t) - 1])
    effectors = end_effectors(model, robot)
    known, bodies = bodies, list(bodies.values())
    paths = []
    for k, (body, point) in enumerate(effectors):
        if body not in known:
            raise ParameterError("model.end_effectors", f"body {body!r} is not a body of the model", body)
        path = body_points(plant, [known[body]], q[idx], point)[:, 0]
        # the first one's name is the replay's since it had one end effector; the others numbered
        meshcat.SetLine(
            "/ffsm/end_effector_path" + ("" if k == 0 else f"_{k + 1}"),
            path.T,
            line_width=3.0,
            rgba=Rgba(0.9, 0.35, 0.05, 1.0) if k == 0 else Rgba(0.05, 0.45, 0.9, 1.0),
        )
        paths.append(path)
    planned = np.asarray(logs["ee_planned"], float) if "ee_planned" in logs else np.zeros((len(t), 0))
    for k in range(planned.shape[1] // 6):  # a task_space run: each path as planned (the base at true scale)
        path = planned[idx, 6 * k : 6 * k + 3]
        meshcat.SetLine(f"/ffsm/planned_path_{k + 1}", path.T, line_width=2.0, rgba=Rgba(0.1, 0.7, 0.2, 1.0))
        paths.append(path)
    pts = np.vstack([body_points(plant, bodies, qf[:: max(1, len(qf) // 50)]).reshape(-1, 3), *paths])
    lo, hi = pts.min(0), pts.max(0)
    target = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.3)
    direction = np.array([1.2, 1.0, 0.7]) / np.linalg.norm([1.2, 1.0, 0.7])  # x and y axes in view
    meshcat.SetCameraPose(target + direction * (2.1 * radius + 0.8), target)  # the base body reaches ~0.75 m below B0
    meshcat.StartRecording(frames_per_second=fps, set_visualizations_while_recording=False)
    port = diagram.get_input_port(0)
    for k, qk in enumerate(qf):
        # Meshcat files a frame under floor(t·fps): at t = k/fps rounding can land it in
        # frame k − 1, so publish a quarter frame in (the pose is the one at k/fps)
        ctx.SetTime(times[0] + (k + 0.25) / fps)
        port.FixValue(ctx, qk)
        diagram.ForcedPublish(ctx)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    info = {
        "name": name,
        "frames": len(times),
        "t_start": float(t[0]),
        "t_end": float(t[-1]),
        "base_scale": float(base_scale),
        "fps": fps,
        "end_effectors": effectors,
        "planned_paths": planned.shape[1] // 6,
    }
    return meshcat, info


def title(info: dict) -> str:
    scale = info["base_scale"]
    base = (
        "base at true scale"
        if scale == 1.0
        else f"base displacement and rotation magnified {scale:g}x about the start (joints true)"
    )
    return (
        f"ffsm replay: {info['name']}, {info['t_start']:.4g}-{info['t_end']:.4g} s, {info['frames']} frames at "
        f"{info['fps']:g} fps; {base}"
    )


def replay(run, out: str | Path | None = None, *, fps: float = DEFAULT_FPS, base_scale: float = 1.0) -> Path:
    """Writes the replay of ``run`` as one self-contained HTML file, atomically.

    Parameters
    ----------
    run : str, Path or RunResult
        A run folder with its ``log.npz`` (``ffsm run``, a reproduction's run, a sweep case
        that kept its log), or what ``simulate`` returned.
    out : str or Path, optional
        The ``.html`` file (default ``RUN_DIR/replay.html``; needed for a result not written
        to a folder).
    fps : float
        Frames per simulated second (positions interpolated between log samples).
    base_scale : float
        Magnifies the base's displacement and rotation about its start (the joints stay true).

    Returns
    -------
    Path
        The file written.
    """
    fps, base_scale = check_fps(fps), check_base_scale(base_scale)
    loaded = _load(run)  # bad input before anything is written
    folder = loaded[3]
    if out is None:
        if folder is None:
            raise ParameterError("--out", "is needed for a run that was not written to a folder")
        out = Path(folder) / "replay.html"
    out = Path(out)
    if out.suffix != ".html":
        raise ParameterError("--out", "must be an .html file", str(out))
    check_writable(out.parent, field="--out")
    out.parent.mkdir(parents=True, exist_ok=True)
    meshcat, info = record(run, fps=fps, base_scale=base_scale, loaded=loaded)
    html = meshcat.StaticHtml()
    del meshcat
    _release()
    html = re.sub(r"<title>.*?</title>", f"<title>{_escape(title(info))}</title>", html, count=1, flags=re.S)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=out.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(html)
        os.chmod(tmp, 0o666 & ~UMASK)  # mkstemp's 0600 otherwise
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def serve(run, *, fps: float = DEFAULT_FPS, base_scale: float = 1.0, stream=None) -> int:
    """``--meshcat``: the replay served live on localhost until Ctrl-C; prints the URL."""
    import sys
    import time

    from pydrake.geometry import Meshcat

    stream = stream or sys.stdout
    fps, base_scale = check_fps(fps), check_base_scale(base_scale)
    loaded = _load(run)  # bad input before a server starts
    meshcat, info = record(run, fps=fps, base_scale=base_scale, meshcat=Meshcat(), loaded=loaded)
    print(f"{title(info)}\nopen {meshcat.web_url()} (Ctrl-C to stop)", file=stream, flush=True)
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        return 0
    finally:
        del meshcat
        _release()


def _release() -> None:
    """Frees the Meshcat server (and the diagram that holds it, a reference cycle) now, on this
    thread: Drake's Meshcat aborts the process when it is destroyed on another thread, which
    is where a later garbage collection may run (e.g. a Dask client's thread)."""
    import gc

    gc.collect()


def _escape(text: str) -> str:
    import html

    return html.escape(text, quote=False)
