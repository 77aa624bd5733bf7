"""The compiled law (``ffsm[fast]``: numba) against the uncompiled one and the oracle, and a
cache folder that cannot be written. Each runs in a subprocess with ``FFSM_JIT=1`` (the rest
of the suite runs uncompiled, see tests/conftest.py) and a numba cache folder of this session,
so that the kernels compile once."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ffsm.models import jit

numba = pytest.importorskip("numba", reason="numba is not installed (pip install -e '.[fast]')")

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


@pytest.fixture(scope="session")
def numba_cache(tmp_path_factory):
    return tmp_path_factory.mktemp("numba-cache")


def run(code, env_extra, cwd):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]), **env_extra}
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


CLOSED_LOOP = r'''
import json, sys, numpy as np
from ffsm.models import jit
from ffsm.diagrams import load_scenario, simulate
runs = {"proposed": ("healthy-proposed", {"horizon": 0.1}),
        "omega": ("saturated-proposed", {"horizon": 0.05, "controller.proposed.Omega_init": 0.1}),
        "ftsmc": ("saturated-ftsmc", {"horizon": 0.05}),
        "anftsmc": ("saturated-anftsmc", {"horizon": 0.05})}
out = {}
for key, (name, over) in runs.items():
    r = simulate(load_scenario(name, over), out=None)
    assert r.ok, key
    out.update({f"{key}/{k}": v for k, v in r.logs.items()})
np.savez(sys.argv[1] if len(sys.argv) > 1 else "{path}", **out)
print(jit.MODE)
'''


ORACLE_COMPILED = r'''
import sys, pytest
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "-n", "0", sys.argv[1]]))
'''


def test_compiled_law_equals_the_oracle_and_the_uncompiled_closed_loop(numba_cache, tmp_path):
    """Compiled (one numba cache, so the kernels compile once for both parts):

    * test_law_oracle.py: every output of the nine configurations within 1e-12 of its norm
      (the uncompiled law gives the oracle's bytes);
    * short runs of the proposed law (Ω moving in one), FTSMC and ANFTSMC: every logged signal
      equals the uncompiled run's (NUMBA_DISABLE_JIT=1) to 1e-9 of its scale."""
    compiled = {"FFSM_JIT": "1", "NUMBA_CACHE_DIR": str(numba_cache)}
    p = subprocess.run([sys.executable, "-c", ORACLE_COMPILED, str(HERE / "test_law_oracle.py")], cwd=tmp_path,
                       capture_output=True, text=True, timeout=900, env={**os.environ, **compiled})
    assert p.returncode == 0 and "10 passed" in p.stdout, p.stdout[-3000:] + p.stderr[-2000:]
    logs = {}
    for mode, env in (("compiled", compiled), ("uncompiled", {"FFSM_JIT": "1", "NUMBA_DISABLE_JIT": "1"})):
        path = tmp_path / f"{mode}.npz"
        p = run(CLOSED_LOOP.replace("{path}", str(path)), env, tmp_path)
        assert p.returncode == 0, p.stderr[-3000:]
        assert p.stdout.split()[-1] == ("numpy" if mode == "uncompiled" else numba.__version__), p.stdout
        logs[mode] = dict(np.load(path))
    a, b = logs["compiled"], logs["uncompiled"]
    assert a.keys() == b.keys() and len(a) > 40
    for k in a:
        scale = max(1.0, float(np.max(np.abs(b[k]))))
        assert np.max(np.abs(a[k] - b[k])) <= 1e-9 * scale, k


UNWRITABLE = r'''
import numba.core.caching as caching
def refuse(self):
    raise PermissionError(13, "Permission denied", self.get_cache_path())
caching._CacheLocator.ensure_cache_path = refuse     # no folder numba may write to
from ffsm.diagrams import load_scenario, simulate
r = simulate(load_scenario("saturated-computed-torque", {"horizon": 0.02}), out=None)
print("ok" if r.ok else "failed")
'''


def test_an_unwritable_cache_compiles_in_memory_with_one_warning(tmp_path):
    p = run(UNWRITABLE, {"FFSM_JIT": "1"}, tmp_path)
    assert p.returncode == 0, p.stderr[-3000:]
    assert p.stdout.split()[-1] == "ok"
    warnings = [l for l in p.stderr.splitlines() if l.startswith("ffsm: warning: numba cache")]
    assert len(warnings) == 1 and "compiling in memory" in warnings[0], p.stderr[-2000:]


def test_a_failed_cache_write_warns_once_and_keeps_the_code():
    """The cache's save failing (disk full, permissions changed) after compiling: one warning,
    no exception (``jit._tolerant`` on a stand-in dispatcher)."""
    class Cache:
        def save_overload(self, sig, data):
            raise OSError(28, "No space left on device")

    class Dispatcher:
        _cache = Cache()

    d = jit._tolerant(Dispatcher())
    warned = []
    old, jit._warn_once = jit._warn_once, warned.append
    try:
        d._cache.save_overload("sig", "data")
        d._cache.save_overload("sig", "data")
    finally:
        jit._warn_once = old
    assert len(warned) == 2 and "No space left on device" in warned[0]   # _warn_once prints the first only
