"""A model file found and read: its path or ``package://`` / ``file://`` URI, the package map
(``ffsm_models``, ``model.packages``, a ``package.xml`` beside the file), the pre-pass of
``ffsm.models.parse`` and Drake's ``Parser`` (strict unless told), and their failures as
one-line :class:`~ffsm.models.errors.ParameterError` messages. ``ffsm.models.robot`` builds
and checks the robot from what this reads."""

from __future__ import annotations

import tempfile
from pathlib import Path

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from ffsm.models.errors import ParameterError
from ffsm.models.parse import ModelReport, clean_file, original_names

PACKAGE_NAME = "ffsm_models"
MODEL_DIR = Path(__file__).resolve().parent
FIELD = "model.url"


def is_url(url: str) -> bool:
    return url.startswith(("package://", "file://"))


def _package_map(parser: Parser, url: str, packages) -> None:
    pm = parser.package_map()
    pm.Add(PACKAGE_NAME, str(MODEL_DIR))
    for name, folder in packages:
        if not Path(folder).is_dir():
            raise ParameterError("model.packages", f"package {name!r}: no such folder", str(folder))
        try:
            pm.Add(name, str(Path(folder).resolve()))
        except RuntimeError as err:
            raise ParameterError("model.packages", _one_line(err), name) from None
    path = model_file(url, packages)
    beside = path.parent / "package.xml" if path is not None else None
    if beside is not None and beside.is_file() and beside.parent.resolve() != MODEL_DIR:
        try:
            pm.AddPackageXml(str(beside))
        except RuntimeError:
            pass  # a package of that name is already mapped (model.packages names it)


def model_file(url: str, packages=()) -> Path | None:
    """The model's file on disk (a package:// URI resolved through ffsm_models and
    ``packages``), or None when it cannot be found."""
    if url.startswith("file://"):
        return Path(url[len("file://") :])
    if url.startswith("package://"):
        name, _, rel = url[len("package://") :].partition("/")
        roots = dict(packages)
        root = MODEL_DIR if name == PACKAGE_NAME else Path(roots[name]) if name in roots else None
        return None if root is None else root / rel
    return Path(url)


def _one_line(err) -> str:
    """Drake's (multi-line) parser message as one line."""
    lines = [ln.strip() for ln in str(err).strip().splitlines() if ln.strip()]
    text = lines[0] if lines else type(err).__name__
    if any("triangle inequality" in ln for ln in lines):
        where = text.split(": error:")[0] if ": error:" in text else "the file"
        moments = next((lines[i + 1] for i, ln in enumerate(lines[:-1]) if "principal moments" in ln), "")
        text = (
            f"{where}: an inertia violates the triangle inequality (principal moments {' '.join(moments.split())} "
            "kg m^2)"
        )
    return " ".join(text.split())


def add_model(
    plant: MultibodyPlant,
    url: str,
    packages=(),
    *,
    strict: bool = True,
    field: str = FIELD,
    scope: str = "",
    locked=(),
    prefix: str = "",
    report: ModelReport | None = None,
) -> list:
    """Parses the model into ``plant`` (not finalised); returns every model instance it adds
    (an SDFormat ``<include>`` adds one per included model), the file's own first.

    With a ``report``, the file goes through the pre-pass first (``ffsm.models.parse``: what
    does not change the dynamics dropped and listed in ``report``, every refusal raised at
    once); Drake then parses strictly unless ``strict`` is False. ``scope`` prefixes the model
    instances' names (two copies of one file in one plant)."""
    parser = Parser(plant, scope) if scope else Parser(plant)
    if strict:
        parser.SetStrictParsing()
    _package_map(parser, url, packages)
    first = plant.num_model_instances()
    origin = {}
    try:
        path = model_file(url, packages)
        if not is_url(url) and (path is None or not path.is_file()):
            raise ParameterError(
                field, "no such model file (a URDF, SDFormat or MJCF path, or a package:// or file:// URI)", url
            )
        with tempfile.TemporaryDirectory(prefix="ffsm-model-") as workdir:
            if report is not None and path is not None and path.is_file():
                cleaned, found, origin = clean_file(path, Path(workdir), locked=locked, prefix=prefix)
                found.raise_refused(field, url)
                report.merge(found)
                instances = parser.AddModels(str(cleaned))
            elif is_url(url):
                instances = parser.AddModelsFromUrl(url)
            else:
                instances = parser.AddModels(str(path))
    except ParameterError:
        raise
    except Exception as err:  # parse errors, unknown packages, strict warnings
        raise ParameterError(
            field, f"cannot load the model: {_one_line(original_names(str(err), origin))}", url
        ) from None
    if not instances:
        raise ParameterError(field, "the file holds no model", url)
    top = list(instances)
    return top + [i for i in map(type(top[0]), range(first, plant.num_model_instances())) if i not in top]


def raise_problems(field: str, problems: list, url) -> None:
    """Every broken rule of a model in one ParameterError (when there is any)."""
    if len(problems) == 1:
        raise ParameterError(field, problems[0], url)
    if problems:
        raise ParameterError(field, f"{len(problems)} problems: " + "; ".join(problems), url)
