"""The tutorials (MyST notebooks, docs/tutorials/*.md) execute cell by cell, once, with their
tiny horizons; a cell that raises fails. The site renders them without executing them again.
The four run at once, each in its own kernel and folder: a kernel's start is mostly waiting
(~1 s of its ~2.5 s), which the others' work fills."""

import asyncio
from pathlib import Path

import blocks as B

NOTEBOOKS = sorted((B.ROOT / "docs" / "tutorials").glob("*.md"))


def client(path: Path, cwd: Path):
    import jupytext
    import nbclient
    return nbclient.NotebookClient(jupytext.read(path), timeout=600, kernel_name="python3",
                                   resources={"metadata": {"path": str(cwd)}}, allow_errors=False)


def execute_all(paths, folder: Path) -> dict:
    """Executes the notebooks concurrently (one kernel each, cwd ``folder/<stem>``): for each
    path its executed notebook, or the exception its execution raised."""
    clients = {}
    for p in paths:
        (folder / p.stem).mkdir(parents=True)
        clients[p] = client(p, folder / p.stem)

    async def run():
        return await asyncio.gather(*(c.async_execute() for c in clients.values()), return_exceptions=True)
    return dict(zip(clients, asyncio.run(run())))


def test_tutorials_execute(tmp_path):
    results = execute_all(NOTEBOOKS, tmp_path)
    failed = {p.stem: r for p, r in results.items() if isinstance(r, BaseException)}
    assert not failed, "\n\n".join(f"{stem}: {type(e).__name__}: {e}" for stem, e in failed.items())
    for p, nb in results.items():
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert len(code) >= 3 and all(c.get("execution_count") for c in code), p.stem


def test_the_four_tutorials_exist():
    assert [p.stem for p in NOTEBOOKS] == ["end-effector-path", "first-run", "own-controller", "own-robot"]


def test_a_cell_that_raises_fails(tmp_path):
    import nbclient
    page = tmp_path / "nb.md"
    header = (B.ROOT / "docs" / "tutorials" / "first-run.md").read_text().split("\n---\n")[0] + "\n---\n"
    page.write_text(header + "\n# t\n\n```{code-cell} ipython3\nx = 1\n```\n\n"
                    "```{code-cell} ipython3\nraise ValueError('cell fails')\n```\n")
    results = execute_all([page], tmp_path / "run")
    assert isinstance(results[page], nbclient.exceptions.CellExecutionError) and "cell fails" in str(results[page])
