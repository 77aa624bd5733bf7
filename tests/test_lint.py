"""ruff (configured in pyproject.toml: lint rules E, W, F, I, UP; 120 columns) passes on the
repository, and its formatter leaves every file as it is. The configuration catches what it
is there for: a file with unsorted imports, an unused import, an old-style annotation and a
line too long fails."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "pyproject.toml"


def ruff(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "ruff", *args], cwd=cwd, capture_output=True, text=True)


def test_ruff_check_passes_on_the_repository():
    out = ruff("check", "--no-cache", ".")
    assert out.returncode == 0, out.stdout[-3000:]


def test_ruff_format_leaves_the_repository_as_it_is():
    out = ruff("format", "--check", "--no-cache", ".")
    assert out.returncode == 0, out.stdout[-3000:]


def test_the_configuration_finds_what_it_is_for(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import sys\nimport os\nfrom typing import Optional\n\n\n"
        "def f(x: Optional[int]) -> int:\n    return os.sep * " + "1 + " * 30 + "1\n"
    )
    out = ruff("check", "--no-cache", "--config", str(CONFIG), "--output-format", "concise", str(bad), cwd=tmp_path)
    codes = {line.split(" ")[1] for line in out.stdout.splitlines() if line.startswith("bad.py:")}
    assert out.returncode == 1 and codes == {"I001", "F401", "UP045", "E501"}, out.stdout
    good = tmp_path / "good.py"
    good.write_text("import os\n\n\ndef f(x: int | None) -> str:\n    return os.sep\n")
    assert ruff("check", "--no-cache", "--config", str(CONFIG), str(good), cwd=tmp_path).returncode == 0
    assert ruff("format", "--check", "--no-cache", "--config", str(CONFIG), str(good), cwd=tmp_path).returncode == 0
