"""The documentation site builds offline with warnings as errors (Sphinx, MyST, myst-nb,
sphinx-argparse, autodoc), and its tutorial pages show the outputs of the suite's one
execution of the tutorials (tests/docs/test_notebooks.py), taken from a jupyter-cache."""

import re
from pathlib import Path

import blocks as B
from test_notebooks import NOTEBOOKS, cache_executed, executed_tutorials

OUTPUT = re.compile(r'<div class="cell_output docutils container">')
IMAGE = re.compile(r'<img[^>]*src="(\.\./_images/[^"]+\.png)"')


def build(src: Path, out: Path, doctrees: Path, *settings: str) -> int:
    from sphinx.cmd.build import build_main

    return build_main(
        [
            "-W",
            "--keep-going",
            "-q",
            "-b",
            "html",
            "-d",
            str(doctrees),
            *[f"-D{s}" for s in settings],
            str(src),
            str(out),
        ]
    )


def missing_outputs(html_dir: Path) -> list[str]:
    """What the built tutorial pages lack: a page without output cells, or with fewer than
    one per code cell that prints or plots; the first tutorial without its figure (a PNG of
    the page's own outputs, present in the build)."""
    missing = []
    for nb in NOTEBOOKS:
        page = html_dir / "tutorials" / f"{nb.stem}.html"
        text = page.read_text() if page.is_file() else ""
        cells = nb.read_text().count("```{code-cell}")
        n = len(OUTPUT.findall(text))
        if n < cells - 1:  # every code cell prints, plots or shows a value but one at most
            missing.append(f"{nb.stem}: {n} output cells for {cells} code cells")
        if nb.stem == "first-run":
            images = [src for src in IMAGE.findall(text) if (page.parent / src).is_file()]
            if not images:
                missing.append("first-run: no figure among its outputs")
    return missing


def test_the_site_builds_and_shows_the_tutorials_outputs(tmp_path):
    """One execution of the tutorials, cached; the site built from that cache (no second
    execution: the cache keeps exactly the notebooks put in it, none staged to run)."""
    results = executed_tutorials(tmp_path / "run")
    cache = cache_executed(results, tmp_path / "cache")
    out = tmp_path / "html"
    assert build(B.ROOT / "docs", out, tmp_path / "doctrees", f"nb_execution_cache_path={tmp_path / 'cache'}") == 0, (
        "sphinx -W failed: see the warnings above"
    )
    assert len(cache.list_cache_records()) == len(NOTEBOOKS) and cache.list_project_records() == []
    for page in (
        "index",
        "getting-started",
        "tutorials/own-robot",
        "reference/cli",
        "reference/api",
        "paper/report/report",
        "guides/scenario-fields",
        "model",
    ):
        assert (out / f"{page}.html").is_file(), page
    cli = (out / "reference" / "cli.html").read_text()
    assert "check-model" in cli and "--check-accuracy" in cli  # the parser itself, rendered
    api = (out / "reference" / "api.html").read_text()
    assert "load_scenario" in api and "Parameters" in api
    # the parameter dataclasses' fields with their meanings (docs/conf.py, field_list_rst)
    assert "capping the barrier gain at ~0.64 Γ4/margin" in api and "μ_τ threshold of eq. (57)" in api
    assert "Checks every field for a model of" in api  # PPCParams.validate
    assert missing_outputs(out) == []
    first = (out / "tutorials" / "first-run.html").read_text()
    assert "completed: True" in first and "steps:" in first  # the text the first cells print


def test_a_tutorial_page_built_without_outputs_fails(tmp_path):
    """The same check on a site whose tutorial is rendered from its source alone."""
    src = tmp_path / "src"
    (src / "tutorials").mkdir(parents=True)
    (src / "conf.py").write_text('extensions = ["myst_nb"]\nnb_execution_mode = "off"\n')
    (src / "index.md").write_text("# t\n\n```{toctree}\ntutorials/first-run\n```\n")
    (src / "tutorials" / "first-run.md").write_text((B.ROOT / "docs" / "tutorials" / "first-run.md").read_text())
    assert build(src, tmp_path / "html", tmp_path / "doctrees") == 0
    assert (tmp_path / "html" / "tutorials" / "first-run.html").is_file()
    missing = missing_outputs(tmp_path / "html")
    assert (
        "first-run: 0 output cells for 4 code cells" in missing and "first-run: no figure among its outputs" in missing
    )
