"""A model parsed for drawing only: its visual geometry, without its collision geometry.

ffsm simulates no contact, and the replay draws visual geometry only. Drake's ``SceneGraph``
gives every collision mesh a convex hull, which it computes for .obj, .vtk and .gltf files
only: a URDF or SDFormat file with STL (or DAE) collision meshes does not parse into a plant
that has a SceneGraph. :func:`visual_only_text` is the file's text with its ``<collision>``
elements removed and its relative mesh paths (URDF ``filename``, SDFormat ``<uri>``) made
absolute ``file://`` URIs, so that Drake parses it from a string as it would the file (``package://`` URIs
resolve through the same package map). MJCF is not rewritten: Drake's MJCF parser reads .obj
meshes only, for visual geometry too.
"""

from __future__ import annotations

import re
from pathlib import Path

from pydrake.multibody.parsing import Parser

from ffsm.models.errors import ParameterError
from ffsm.models.robot import FIELD, _one_line, _package_map, model_file

#: the text of a Drake parse error for collision geometry SceneGraph cannot take
CONVEX_HULL_ERROR = "MakeConvexHull"
FORMATS = {".urdf": "urdf", ".sdf": "sdf"}

_COLLISION = re.compile(r"<collision\b[^>]*/>|<collision\b.*?</collision\s*>", re.S)
_URDF_FILENAME = re.compile(r"""(\bfilename\s*=\s*)(["'])(.*?)\2""", re.S)
_SDF_URI = re.compile(r"(<uri>\s*)(.*?)(\s*</uri>)", re.S)


def _absolute(ref: str, folder: Path) -> str:
    """A relative file reference made absolute against ``folder``; a URI (``package://``,
    ``file://``, ``model://``, ...) or an absolute path unchanged."""
    if "://" in ref or Path(ref).is_absolute() or not ref.strip():
        return ref
    return (folder / ref).resolve().as_uri()


def visual_only_text(path: Path) -> tuple[str, str]:
    """(text, format) of the model file ``path`` without its collision elements, its relative
    mesh paths made absolute; ParameterError (``model.url``) for a format it cannot rewrite."""
    path = Path(path)
    fmt = FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise ParameterError("model.url", f"its collision geometry cannot be left out of a {path.suffix} file for "
                             "drawing (URDF and SDFormat only)", str(path))
    text = _COLLISION.sub("", path.read_text())
    folder = path.parent
    if fmt == "urdf":
        text = _URDF_FILENAME.sub(lambda m: f"{m.group(1)}{m.group(2)}{_absolute(m.group(3), folder)}{m.group(2)}",
                                  text)
    else:
        text = _SDF_URI.sub(lambda m: f"{m.group(1)}{_absolute(m.group(2), folder)}{m.group(3)}", text)
    return text, fmt


def add_visual_model(plant, url: str, packages=()) -> list:
    """Parses the model's visual geometry only (:func:`visual_only_text`) into ``plant``,
    registered with a SceneGraph and not finalised, strictly and with the package map of
    ``ffsm.models.robot.add_model``; returns its model instances."""
    path = model_file(url, packages)
    if path is None or not path.is_file():
        raise ParameterError(FIELD, "no such model file", url)
    text, fmt = visual_only_text(path)
    parser = Parser(plant)
    parser.SetStrictParsing()
    _package_map(parser, url, packages)
    try:
        return list(parser.AddModelsFromString(text, fmt))
    except Exception as err:
        raise ParameterError(FIELD, f"cannot load its visual geometry: {_one_line(err)}", url) from None
