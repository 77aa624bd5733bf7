"""The tutorials (MyST notebooks, docs/tutorials/*.md) execute cell by cell, once, with their
tiny horizons; a cell that raises fails. The three run at once, each in its own kernel and
folder: a kernel's start is mostly waiting (~1 s of its ~2.5 s), which the others' work fills.
The executed notebooks go into a jupyter-cache (``cache_executed``), from which the site build
takes their outputs without executing them again: tests/docs/test_site.py runs both."""

import asyncio
from pathlib import Path

import blocks as B

NOTEBOOKS = sorted((B.ROOT / "docs" / "tutorials").glob("*.md"))


def client(path: Path, cwd: Path):
    import jupytext
    import nbclient

    # no timing in the cells' metadata: jupyter-cache hashes it, and the site's notebook has none
    return nbclient.NotebookClient(
        jupytext.read(path),
        timeout=600,
        kernel_name="python3",
        record_timing=False,
        resources={"metadata": {"path": str(cwd)}},
        allow_errors=False,
    )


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


def executed_tutorials(folder: Path) -> dict:
    """Each tutorial executed once (``execute_all``): path -> its executed notebook; a tutorial
    that raises, or a code cell left unexecuted, fails the calling test."""
    results = execute_all(NOTEBOOKS, folder)
    failed = {p.stem: r for p, r in results.items() if isinstance(r, BaseException)}
    assert not failed, "\n\n".join(f"{stem}: {type(e).__name__}: {e}" for stem, e in failed.items())
    for p, nb in results.items():
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert len(code) >= 3 and all(c.get("execution_count") for c in code), p.stem
    return results


def cache_executed(results: dict, cache_path: Path):
    """The executed notebooks in a jupyter-cache at ``cache_path`` (myst-nb's
    ``nb_execution_cache_path``): the site build with ``nb_execution_mode = "cache"`` merges
    their outputs into the pages instead of executing the tutorials. Returns the cache."""
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    cache = get_cache(str(cache_path))
    for path, nb in results.items():
        cache.cache_notebook_bundle(CacheBundleIn(nb, str(path)), check_validity=True, overwrite=True)
    return cache


def test_the_tutorials_exist():
    assert [p.stem for p in NOTEBOOKS] == ["end-effector-path", "first-run", "own-controller", "own-robot", "stock-arm"]


def test_a_cell_that_raises_fails(tmp_path):
    import nbclient

    page = tmp_path / "nb.md"
    header = (B.ROOT / "docs" / "tutorials" / "first-run.md").read_text().split("\n---\n")[0] + "\n---\n"
    page.write_text(
        header + "\n# t\n\n```{code-cell} ipython3\nx = 1\n```\n\n"
        "```{code-cell} ipython3\nraise ValueError('cell fails')\n```\n"
    )
    results = execute_all([page], tmp_path / "run")
    assert isinstance(results[page], nbclient.exceptions.CellExecutionError) and "cell fails" in str(results[page])
