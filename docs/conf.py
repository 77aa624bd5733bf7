"""Sphinx configuration of ffsm's documentation (``python -m sphinx -W docs docs/_build``)."""

from importlib.metadata import version as _version
from pathlib import Path

project = "ffsm"
author = "the ffsm developers"
copyright = "2026, the ffsm developers"
release = _version("ffsm")
version = ".".join(release.split(".")[:2])

extensions = [
    "myst_nb",  # Markdown pages (MyST) and the MyST-notebook tutorials
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",  # Parameters/Returns sections in the docstrings
    "sphinx.ext.mathjax",
    "sphinxarg.ext",  # the CLI reference from the argparse parser
]
source_suffix = {".md": "myst-nb", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "**/.ipynb_checkpoints", "performance-rule.md"]
myst_enable_extensions = ["colon_fence", "dollarmath"]
myst_heading_anchors = 3
# The tutorials' outputs come from a jupyter-cache of executed notebooks: the test suite executes
# each tutorial once and puts it in a cache that its build of the site reads
# (tests/docs/test_site.py); a build whose cache lacks a tutorial executes it (in a temporary
# folder) and caches it here. A tutorial that raises fails the build.
nb_execution_mode = "cache"
nb_execution_cache_path = str(Path(__file__).resolve().parent / "_build" / ".jupyter_cache")
nb_execution_in_temp = True
nb_execution_raise_on_error = True
nb_execution_timeout = 600
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = False
napoleon_numpy_docstring = True
html_theme = "furo"
html_title = f"ffsm {release}"
html_static_path = []
suppress_warnings = ["myst.header"]


def _field_table(app, what, name, obj, options, lines):
    """Each shipped parameter dataclass's fields with their meanings, from the comments the
    scenario-fields page is generated from (ffsm.diagrams.scenario_fields.field_list_rst)."""
    from ffsm.diagrams.scenario_fields import PARAMETER_CLASSES, field_list_rst

    if what == "class" and f"{obj.__module__}.{obj.__qualname__}" in PARAMETER_CLASSES:
        lines.extend(field_list_rst(obj))


def setup(app):
    app.connect("autodoc-process-docstring", _field_table)
