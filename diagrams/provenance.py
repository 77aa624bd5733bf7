"""What produced a result: versions written into every ``metrics.json`` and sweep manifest."""

import functools
import platform
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

#: Version of the layout of ``metrics.json`` (2: ``schema_version`` and ``versions`` added;
#: 3: the bound's excursions over steps, ``excursions_any_step`` and ``first_excursion_*``).
METRICS_SCHEMA_VERSION = 3


def _version(dist: str):
    try:
        return version(dist)
    except PackageNotFoundError:
        return None


@functools.lru_cache(maxsize=1)
def git_commit():
    """HEAD of the checkout ffsm runs from (None for an installed copy outside git)."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


@functools.lru_cache(maxsize=1)
def versions() -> dict:
    """ffsm, git commit (when run from a checkout), drake and Python versions."""
    return {
        "ffsm": _version("ffsm"),
        "git_commit": git_commit(),
        "drake": _version("drake"),
        "python": platform.python_version(),
    }


def run_versions() -> dict:
    """``versions()`` and how the law ran (``law``: ``"numba <version>"`` compiled, ``"numpy"``
    not; ``ffsm.models.jit.MODE``): what a run's ``metrics.json`` records."""
    from ffsm.models.jit import MODE

    return {**versions(), "law": MODE}
