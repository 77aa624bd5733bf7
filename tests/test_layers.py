"""The architecture as a test: ffsm's modules in layers, each importing only from its own
layer or below, with no import circle (imports inside functions count), and no module much
over 580 formatted lines (500 before the formatter) unless its docstring argues why.

The walk reads every module's source with ``ast``, resolves relative imports and
``from pkg import name`` (to the submodule ``pkg.name`` when it is one, and through a
package ``__init__``'s re-exports to the module that defines ``name``), and leaves out a
module's use of an enclosing package's ``__init__`` (which every import of a submodule runs).
An import through ``importlib.import_module`` (or ``__import__``) counts for the layers too: of
its argument when that is a string, else of every string in the module that names a module of
ffsm. It does not count for the circles: ``systems/registry.py`` imports the shipped kinds'
modules by name on the first lookup of a kind, and each registers itself with it (the plug-in
path a user's kind takes), a circle by design that no import statement closes.
"""

import ast
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: the installed packages and their folders (pyproject's package-dir)
PACKAGES = {"ffsm.models": ROOT / "models", "ffsm.systems": ROOT / "systems", "ffsm.diagrams": ROOT / "diagrams"}

#: bottom to top; a module belongs to the layer of the longest name listed that is it or
#: one of its packages
LAYERS = [
    ("models", ["ffsm.models"]),
    ("systems", ["ffsm.systems"]),
    (
        "one run",
        [
            "ffsm.diagrams",
            "ffsm.diagrams.scenario",
            "ffsm.diagrams.build",
            "ffsm.diagrams.files",
            "ffsm.diagrams.simulate",
            "ffsm.diagrams.metrics",
            "ffsm.diagrams.plots",
            "ffsm.diagrams.replay",
            "ffsm.diagrams.provenance",
            "ffsm.diagrams.scenarios",
            "ffsm.diagrams.studies",
        ],
    ),
    ("many runs", ["ffsm.diagrams.sweeps"]),
    ("the paper", ["ffsm.diagrams.paper"]),
    ("commands", ["ffsm.diagrams.bench", "ffsm.diagrams.cli", "ffsm.diagrams.__main__"]),
]
#: 500 lines as the code was written before ruff's formatter, which writes the same statements
#: in 1.16x the lines (11,961 -> 13,859 over the package, measured at the one-time reformat)
MAX_LINES = 580


def module_files(packages: dict) -> dict[str, Path]:
    """Module name -> source file, for every .py under each package folder."""
    out = {}
    for pkg, folder in packages.items():
        for path in sorted(Path(folder).rglob("*.py")):
            parts = list(path.relative_to(folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join([pkg, *parts])] = path
    return out


def _reexports(modules: dict[str, Path]) -> dict[str, dict[str, str]]:
    """For each package __init__: name -> the module it imports that name from."""
    out = {}
    for name, path in modules.items():
        if path.name != "__init__.py":
            continue
        names = {}
        for node in ast.parse(path.read_text()).body:
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                for alias in node.names:
                    names[alias.asname or alias.name] = node.module
        out[name] = names
    return out


def import_graph(packages: dict, dynamic: bool = True) -> dict[str, set[str]]:
    """Module -> the ffsm modules it imports (anywhere in its source); with ``dynamic``, also
    those it imports through ``importlib``."""
    modules = module_files(packages)
    exports = _reexports(modules)
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        edges = set()
        tree = ast.parse(path.read_text(), filename=str(path))
        named = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and n.value in modules}
        for node in ast.walk(tree):
            targets = []
            if dynamic and isinstance(node, ast.Call) and _dynamic_import(node):
                arg = node.args[0] if node.args else None
                targets = [arg.value] if isinstance(arg, ast.Constant) and isinstance(arg.value, str) else sorted(named)
            elif isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                    base = ".".join(anchor + ([base] if base else []))
                for alias in node.names:
                    sub = f"{base}.{alias.name}"
                    if sub in modules:
                        targets.append(sub)
                    elif alias.name in exports.get(base, {}):
                        targets.append(exports[base][alias.name])
                    else:
                        targets.append(base)
            for target in targets:
                while target and target not in modules:  # `import ffsm.x.y` names module ffsm.x.y
                    target = target.rpartition(".")[0]
                if not target or target == name:
                    continue
                if name.startswith(target + "."):  # an enclosing package's __init__
                    continue
                edges.add(target)
        graph[name] = edges
    return graph


def _dynamic_import(call: ast.Call) -> bool:
    """``importlib.import_module(...)``, ``import_module(...)`` or ``__import__(...)``."""
    f = call.func
    return (isinstance(f, ast.Attribute) and f.attr == "import_module") or (
        isinstance(f, ast.Name) and f.id in ("import_module", "__import__")
    )


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import circles: strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def layer_of(module: str) -> int:
    best, depth = None, -1
    for i, (_, names) in enumerate(LAYERS):
        for prefix in names:
            if (module == prefix or module.startswith(prefix + ".")) and prefix.count(".") > depth:
                best, depth = i, prefix.count(".")
    return best


def layer_violations(graph) -> list[str]:
    bad = []
    for a, targets in sorted(graph.items()):
        for b in sorted(targets):
            if layer_of(b) > layer_of(a):
                bad.append(f"{a} ({LAYERS[layer_of(a)][0]}) imports {b} ({LAYERS[layer_of(b)][0]})")
    return bad


# ---------------------------------------------------------------------------- ffsm itself


def test_every_module_has_a_layer():
    missing = [m for m in module_files(PACKAGES) if layer_of(m) is None]
    assert not missing, f"modules in no layer (add them to LAYERS): {missing}"


def test_no_module_imports_a_higher_layer():
    assert layer_violations(import_graph(PACKAGES)) == []


def test_no_import_circle():
    assert cycles(import_graph(PACKAGES, dynamic=False)) == []


def test_the_architecture_page_lists_these_layers():
    """docs/architecture.md's layer table names the layers of ``LAYERS``, in order, with the
    folders or modules each holds."""
    page = (ROOT / "docs" / "architecture.md").read_text()
    table = [ln for ln in page.split("| layer | where | holds |")[1].split("\n\n")[0].splitlines()[2:]]
    cells = [[c.strip() for c in ln.strip("|").split("|")] for ln in table]
    assert [c[0] for c in cells] == [str(i + 1) for i in range(len(LAYERS))]
    where = {
        "models": "`models/`",
        "systems": "`systems/`",
        "one run": "`diagrams/*.py`",
        "many runs": "`diagrams/sweeps/`",
        "the paper": "`diagrams/paper/`",
        "commands": "`diagrams/bench.py`, `diagrams/cli.py`, `diagrams/__main__.py`",
    }
    assert [(c[1]) for c in cells] == [where[name] for name, _ in LAYERS]


def test_modules_stay_small_unless_argued():
    long = []
    for name, path in module_files(PACKAGES).items():
        n = len(path.read_text().splitlines())
        doc = ast.get_docstring(ast.parse(path.read_text())) or ""
        if n > MAX_LINES * 1.1 and "lines because" not in doc:
            long.append(f"{name}: {n} lines")
    assert long == []


# ---------------------------------------------------------------------------- the checker


def _package(tmp_path, files: dict) -> dict:
    folder = tmp_path / "pkg"
    for rel, text in {"__init__.py": "", **files}.items():
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text(textwrap.dedent(text))
    return {"pkg": folder}


def test_checker_finds_a_circle_through_an_import_inside_a_function(tmp_path):
    pkgs = _package(
        tmp_path,
        {"a.py": "from pkg.b import g\n", "b.py": "def g():\n    from pkg import a\n", "c.py": "import pkg.a\n"},
    )
    assert cycles(import_graph(pkgs)) == [["pkg.a", "pkg.b"]]


def test_checker_would_have_caught_both_circles_of_the_flat_layout(tmp_path):
    """Two import circles of a flat diagrams/ folder (rebuilt here), by their import statements:
    simulate imported replay inside a function (``run --replay``) while replay imported
    simulate's UMASK; sweep_spec imported ANALYSES inside a function while analysis imported
    sweep_spec's varied_keys. A relative import and a package re-export are resolved too."""
    pkgs = _package(
        tmp_path,
        {
            "__init__.py": "from pkg.simulate import simulate\n",
            "simulate.py": (
                "def simulate():\n    pass\n\ndef write_run():\n    from pkg.replay import replay as write_replay\n"
            ),
            "replay.py": "from pkg.simulate import UMASK\n",
            "sweep_spec.py": "def spec_from_dict(raw):\n    from .analysis import ANALYSES\n",
            "analysis.py": "from pkg.sweep_spec import varied_keys\n",
            "report.py": "from pkg import simulate\n",
        },
    )
    graph = import_graph(pkgs)
    assert sorted(cycles(graph)) == [["pkg.analysis", "pkg.sweep_spec"], ["pkg.replay", "pkg.simulate"]]
    assert graph["pkg.report"] == {"pkg.simulate"}  # `from pkg import simulate`: the submodule


def test_checker_sees_imports_through_importlib(tmp_path):
    """An alias module that imports its target by name, and a registry that imports modules
    named in a dict, are edges of the graph like import statements."""
    pkgs = _package(
        tmp_path,
        {
            "low.py": "import importlib\n\ndef alias():\n    return importlib.import_module('pkg.high')\n",
            "reg.py": "from importlib import import_module\nKINDS = {'a': 'pkg.low', 'b': 'not.a.module'}\n\n"
            "def load():\n    for m in KINDS.values():\n        import_module(m)\n",
            "high.py": "x = 'pkg.low'   # a string, and no dynamic import: no edge\n",
        },
    )
    graph = import_graph(pkgs)
    assert graph["pkg.low"] == {"pkg.high"} and graph["pkg.reg"] == {"pkg.low"} and graph["pkg.high"] == set()


def test_checker_reports_an_upward_import():
    graph = {"ffsm.diagrams.build": {"ffsm.diagrams.sweeps.engine"}, "ffsm.diagrams.sweeps.engine": set()}
    assert layer_violations(graph) == ["ffsm.diagrams.build (one run) imports ffsm.diagrams.sweeps.engine (many runs)"]


@pytest.mark.parametrize(
    "module, layer",
    [
        ("ffsm.models.plant", "models"),
        ("ffsm.diagrams", "one run"),
        ("ffsm.diagrams.paper.claims", "the paper"),
        ("ffsm.diagrams.sweeps", "many runs"),
        ("ffsm.diagrams.cli", "commands"),
    ],
)
def test_layer_of(module, layer):
    assert LAYERS[layer_of(module)][0] == layer
