"""Mesh files converted for Drake's parsers: Drake's MJCF parser reads ``.obj`` meshes only,
and a stock MJCF arm ships STL meshes (``ffsm.models.parse``)."""

from __future__ import annotations

import atexit
import hashlib
import shutil
import struct
import tempfile
from pathlib import Path

import numpy as np

_MESHES: list = []  # the process's folder of converted meshes (removed at exit)


def stl_as_obj(path: Path) -> Path | None:
    """An STL mesh (binary or ASCII) written as an OBJ file, its repeated vertices merged (Drake's
    MJCF parser reads .obj meshes only: for the inertia of a body without an ``<inertial>`` and
    for its visuals); None when the file cannot be read. The copies live in one folder per
    process, so that a replay still finds them after the parse."""
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if not _MESHES:
        _MESHES.append(Path(tempfile.mkdtemp(prefix="ffsm-meshes-")))
        atexit.register(shutil.rmtree, _MESHES[0], True)
    out = _MESHES[0] / f"{hashlib.sha256(data).hexdigest()[:16]}_{path.stem}.obj"
    if out.is_file():
        return out
    count = struct.unpack("<I", data[80:84])[0] if len(data) >= 84 else -1
    if len(data) == 84 + 50 * count:  # binary: 80-byte header, count, 50 bytes per triangle
        rows = np.frombuffer(
            data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), count=count, offset=84
        )
        corners = rows["v"].reshape(-1, 3).astype(float)
    else:
        try:
            words = data.decode("ascii").split()
        except UnicodeDecodeError:
            return None
        corners = np.array(
            [
                [float(words[i + 1]), float(words[i + 2]), float(words[i + 3])]
                for i, w in enumerate(words)
                if w == "vertex"
            ]
        ).reshape(-1, 3)
    if len(corners) == 0 or len(corners) % 3:
        return None
    vertices, index = np.unique(corners, axis=0, return_inverse=True)
    faces = index.reshape(-1, 3) + 1
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in vertices] + [f"f {a} {b} {c}" for a, b, c in faces]
    out.write_text("\n".join(lines) + "\n")
    return out
