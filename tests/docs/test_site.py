"""The documentation site builds offline with warnings as errors (Sphinx, MyST, myst-nb with
the notebooks not executed, sphinx-argparse, autodoc)."""

import blocks as B


def test_sphinx_builds_with_warnings_as_errors(tmp_path):
    from sphinx.cmd.build import build_main
    out = tmp_path / "html"
    rc = build_main(["-W", "--keep-going", "-q", "-b", "html", "-d", str(tmp_path / "doctrees"),
                     str(B.ROOT / "docs"), str(out)])
    assert rc == 0, "sphinx -W failed: see the warnings above"
    for page in ("index", "getting-started", "tutorials/own-robot", "reference/cli", "reference/api",
                 "paper/report/report", "guides/scenario-fields", "model"):
        assert (out / f"{page}.html").is_file(), page
    cli = (out / "reference" / "cli.html").read_text()
    assert "check-model" in cli and "--check-accuracy" in cli        # the parser itself, rendered
    api = (out / "reference" / "api.html").read_text()
    assert "load_scenario" in api and "Parameters" in api
