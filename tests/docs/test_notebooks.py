"""The tutorials (MyST notebooks, docs/tutorials/*.md) execute cell by cell, once, with their
tiny horizons; a cell that raises fails. The site renders them without executing them again."""

from pathlib import Path

import pytest

import blocks as B

NOTEBOOKS = sorted((B.ROOT / "docs" / "tutorials").glob("*.md"))


def execute(path: Path, cwd: Path):
    import jupytext
    import nbclient
    nb = jupytext.read(path)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(cwd)}},
                            allow_errors=False).execute()
    return nb


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_tutorial_executes(path, tmp_path):
    nb = execute(path, tmp_path)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert len(code) >= 3 and all(c.get("execution_count") for c in code)


def test_the_three_tutorials_exist():
    assert [p.stem for p in NOTEBOOKS] == ["first-run", "own-controller", "own-robot"]


def test_a_cell_that_raises_fails(tmp_path):
    import nbclient
    page = tmp_path / "nb.md"
    header = (B.ROOT / "docs" / "tutorials" / "first-run.md").read_text().split("\n---\n")[0] + "\n---\n"
    page.write_text(header + "\n# t\n\n```{code-cell} ipython3\nx = 1\n```\n\n"
                    "```{code-cell} ipython3\nraise ValueError('cell fails')\n```\n")
    with pytest.raises(nbclient.exceptions.CellExecutionError, match="cell fails"):
        execute(page, tmp_path)
