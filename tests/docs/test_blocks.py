"""Every Python and shell block of README.md and docs/ runs (blocks.py says how), or carries a
visible skip marker; the README's copy of the example controller is the file; the runner
fails on a block that raises or a command that fails."""

import blocks as B
import pytest

RUNNABLE = B.runnable()


@pytest.mark.parametrize("block", RUNNABLE, ids=[b.id for b in RUNNABLE])
def test_block_runs(block, tmp_path):
    marker = block.marker
    if marker and marker[0] == "skip":
        assert marker[1].startswith("(") and len(marker[1]) > 5, f"{block.id}: a skip says why"
        pytest.skip(f"{block.id}: {marker[1]}")
    if marker and marker[0] == "file":
        shown = block.code.split("\n", 1)[1]
        assert shown.strip("\n") + "\n" == B.module_code(marker[1]), (
            f"{block.id} differs from {marker[1]}: copy the file's code after its docstring"
        )
        return
    with B.scratch(tmp_path):
        if block.lang == "python":
            B.run_python(block.code, block.id)
        else:
            B.run_shell(block.code)


def test_the_docs_show_runnable_blocks():
    """The collector finds the blocks (a regex that matched nothing would pass everything)."""
    ids = {b.id.split(":")[0] for b in RUNNABLE}
    assert {"README.md", "docs/getting-started.md", "docs/guides/scenarios.md", "docs/reference/api.md"} <= ids
    assert sum(b.marker is None for b in RUNNABLE) >= 10


def test_a_block_that_raises_fails(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("text\n\n```python\nx = 1\nraise RuntimeError('boom')\n```\n\n```shell\nffsm run nope\n```\n")
    py, sh = B.blocks(page)
    with pytest.raises(RuntimeError, match="boom"):
        B.run_python(py.code, "page.md")
    with B.scratch(tmp_path / "s"), pytest.raises(AssertionError, match="exited 2"):
        B.run_shell(sh.code)
    with pytest.raises(ValueError, match="not an ffsm command"):
        B.shell_commands("pip install nothing\n")


def test_file_marker_catches_a_drifted_copy():
    """The README's example block against the file, and a one-character drift."""
    block = next(b for b in RUNNABLE if b.marker and b.marker[0] == "file")
    shown = block.code.split("\n", 1)[1]
    assert shown == B.module_code(block.marker[1])
    assert shown.replace("Kd * e2", "Kd * e1") != B.module_code(block.marker[1])


def test_blocks_run_without_drawing_the_plots(tmp_path):
    """A run in a block writes its log, metrics and scenario but no PNG (blocks.plots_not_drawn);
    the drawing function is ffsm's again afterwards."""
    from ffsm.diagrams import plots

    draw = plots.plot_run
    with B.scratch(tmp_path):
        B.run_shell("ffsm run healthy-afsmtc --horizon 0.02 --out o\n")
    assert plots.plot_run is draw
    files = {p.name for p in (tmp_path / "o").iterdir()}
    assert {"log.npz", "metrics.json", "scenario.yaml"} <= files and not any(f.endswith(".png") for f in files)
