"""The code blocks of README.md and docs/, and how the tests run them.

A fenced block whose info string is ``python`` or ``shell`` is run: a Python block with
``exec`` in a fresh namespace, a shell block line by line, each line an ``ffsm`` command (or
``python3 -m ffsm.diagrams``) run in this process through ``ffsm.diagrams.cli.main`` and
expected to exit 0. Both run in a scratch folder whose ``models``, ``diagrams``, ``systems``,
``docs`` and ``tests`` are the repository's, so that the paths the docs show resolve and what
the commands write stays out of the repository.

A run's PNG plots are not drawn while a block runs (``plots_not_drawn``): every other file is
written as the block asks, and the block still fails if the run would not have reached its
plots. Drawing them is tested where the figures are the subject (tests/diagrams/
test_build_and_run.py, test_own_robot.py, test_extension.py); in the blocks it would cost
~1.3 s per run of the 7-joint arm, most of the blocks' time.

A block whose first line is ``# docs-test: skip (why)`` is not run (the reason shows in the
rendered page); one whose first line is ``# docs-test: file PATH`` must equal that file's code
after its module docstring. Notebooks (``{code-cell}``) are run by ``test_notebooks.py``.
"""

from __future__ import annotations

import contextlib
import os
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RUN = ("python", "shell")
FENCE = re.compile(r"^(?P<indent> *)(?P<fence>`{3,}|~{3,})(?P<info>[^`\n]*)$")
LINKED = ("models", "diagrams", "systems", "docs", "tests")


@dataclass
class Block:
    path: Path
    line: int  # 1-based line of the opening fence
    lang: str
    code: str

    @property
    def id(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"

    @property
    def marker(self) -> tuple[str, str] | None:
        first = self.code.splitlines()[0].strip() if self.code.strip() else ""
        m = re.match(r"#\s*docs-test:\s*(skip|file)\s*(.*)$", first)
        return (m.group(1), m.group(2).strip()) if m else None


def blocks(path: Path) -> list[Block]:
    """The fenced blocks of one Markdown file (any info string), in order."""
    out, lines = [], Path(path).read_text().splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, info, start = m.group("fence"), m.group("info").strip(), i
        body = []
        i += 1
        while i < len(lines) and not lines[i].strip().startswith(fence):
            body.append(lines[i][len(m.group("indent")) :])
            i += 1
        lang = info.split()[0] if info else ""
        out.append(Block(Path(path), start + 1, lang, "\n".join(body) + "\n"))
        i += 1
    return out


def documents() -> list[Path]:
    """README.md and every Markdown page of docs/ (not the build, not the studies' generated
    analyses, which hold no code)."""
    docs = [p for p in sorted((ROOT / "docs").rglob("*.md")) if "_build" not in p.parts]
    return [ROOT / "README.md"] + docs


def runnable() -> list[Block]:
    return [b for p in documents() for b in blocks(p) if b.lang in RUN]


@contextlib.contextmanager
def scratch(folder: Path):
    """cwd = ``folder``, with the repository's folders linked in."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in LINKED:
        link = folder / name
        if not link.exists():
            link.symlink_to(ROOT / name)
    old = os.getcwd()
    os.chdir(folder)
    try:
        yield folder
    finally:
        os.chdir(old)


def module_code(path: Path) -> str:
    """A Python file's code after its module docstring."""
    import ast

    src = (ROOT / path).read_text()
    tree = ast.parse(src)
    first = tree.body[0]
    start = (
        first.end_lineno
        if isinstance(first, ast.Expr) and isinstance(getattr(first, "value", None), ast.Constant)
        else 0
    )
    return "\n".join(src.splitlines()[start:]).strip("\n") + "\n"


@contextlib.contextmanager
def plots_not_drawn():
    """``ffsm.diagrams.plots.plot_run`` writes no figure (and says it wrote none) meanwhile."""
    from ffsm.diagrams import plots

    draw = plots.plot_run
    plots.plot_run = lambda scenario, logs, out, figures=None: []
    try:
        yield
    finally:
        plots.plot_run = draw


def run_python(code: str, name: str) -> dict:
    """Executes a Python block in a fresh namespace; returns it. Raises what the block raises."""
    namespace = {"__name__": "__docs_block__"}
    with plots_not_drawn():
        exec(compile(code, name, "exec"), namespace)
    return namespace


def shell_commands(code: str) -> list[list[str]]:
    """The argv of each command line of a shell block (``ffsm`` or ``python3 -m ffsm.diagrams``);
    ValueError for a line that is neither (mark such a block ``# docs-test: skip (why)``)."""
    argvs = []
    for raw in code.splitlines():
        words = shlex.split(raw, comments=True)
        if not words:
            continue
        if words[0] == "ffsm":
            argvs.append(words[1:])
        elif words[:3] in (["python3", "-m", "ffsm.diagrams"], ["python", "-m", "ffsm.diagrams"]):
            argvs.append(words[3:])
        else:
            raise ValueError(f"not an ffsm command: {raw.strip()!r} (mark the block '# docs-test: skip (why)')")
    return argvs


def run_shell(code: str) -> None:
    """Runs each command of a shell block in this process; AssertionError on a non-zero exit."""
    from ffsm.diagrams import cli

    for argv in shell_commands(code):
        with plots_not_drawn():
            rc = cli.main(argv)
        assert rc == 0, f"`ffsm {shlex.join(argv)}` exited {rc}"


LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def _code_lines(path: Path) -> set[int]:
    lines = set()
    for b in blocks(path):
        lines.update(range(b.line, b.line + b.code.count("\n") + 2))
    return lines


def anchors(path: Path) -> set[str]:
    """The in-page anchors of a Markdown file: its headings' slugs as GitHub and MyST make them
    (lower case, punctuation dropped, spaces as hyphens; a repeated slug gets -1, -2, ...)
    and MyST's explicit targets, ``(name)=``."""
    found, seen = set(), {}
    code = _code_lines(path)
    for n, line in enumerate(Path(path).read_text().splitlines(), 1):
        if n in code:
            continue
        target = re.match(r"^\(([^)\s]+)\)=\s*$", line)
        if target:
            found.add(target.group(1))
            continue
        heading = re.match(r"^#{1,6} +(.+?) *#* *$", line)
        if heading:
            text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading.group(1))
            slug = re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")
            k = seen.get(slug, 0)
            seen[slug] = k + 1
            found.add(slug if k == 0 else f"{slug}-{k}")
    return found


def broken_links(path: Path) -> list[str]:
    """The relative links and images of a Markdown file that do not resolve, anchors included:
    ``page.md#section`` and ``#section`` must name a heading (or a MyST target) of that page.
    Links inside code blocks and URLs are not checked, nor anchors into other kinds of files."""
    path = Path(path)
    code = _code_lines(path)
    targets = {}  # anchors of each page linked to with a fragment, read once
    bad = []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if n in code:
            continue
        for target in LINK.findall(line):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):
                continue
            file, _, fragment = target.partition("#")
            dest = path.parent / file if file else path
            if not dest.exists():
                bad.append(f"{path}:{n}: {target}")
            elif fragment and dest.suffix == ".md":
                if dest not in targets:
                    targets[dest] = anchors(dest)
                if fragment not in targets[dest]:
                    bad.append(f"{path}:{n}: {target}")
    return bad
