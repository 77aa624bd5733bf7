"""Sphinx configuration of ffsm's documentation (``python -m sphinx -W docs docs/_build``)."""

from importlib.metadata import version as _version

project = "ffsm"
author = "the ffsm developers"
copyright = "2026, the ffsm developers"
release = _version("ffsm")
version = ".".join(release.split(".")[:2])

extensions = [
    "myst_nb",                  # Markdown pages (MyST) and the MyST-notebook tutorials
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",      # Parameters/Returns sections in the docstrings
    "sphinx.ext.mathjax",
    "sphinxarg.ext",            # the CLI reference from the argparse parser
]
source_suffix = {".md": "myst-nb", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "**/.ipynb_checkpoints", "performance-rule.md"]
myst_enable_extensions = ["colon_fence", "dollarmath"]
myst_heading_anchors = 3
# The notebooks are executed once, by the test suite (tests/docs/test_notebooks.py);
# the site renders their sources without running them a second time.
nb_execution_mode = "off"
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = False
napoleon_numpy_docstring = True
html_theme = "furo"
html_title = f"ffsm {release}"
html_static_path = []
suppress_warnings = ["myst.header"]
