"""The compiled law (``ffsm[fast]``: numba) against the oracle and the uncompiled law, with a
cache folder that cannot be written, and the on-disk cache written and read back. The compiled
law runs in subprocesses with ``FFSM_JIT=1``; the uncompiled reference is this process's (the
suite runs the law uncompiled, see tests/conftest.py). One numba compilation of every kernel
serves the first three checks: it happens in memory, because that process's cache folder
cannot be written."""

import importlib.metadata
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ffsm.models import jit

if importlib.util.find_spec("numba") is None:  # found, not imported: this process runs uncompiled
    pytest.skip("numba is not installed (pip install -e '.[fast]')", allow_module_level=True)
NUMBA_VERSION = importlib.metadata.version("numba")

HERE = Path(__file__).resolve().parent


def run(code, env_extra, cwd, *args):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]), **env_extra}
    return subprocess.run(
        [sys.executable, "-c", code, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=900
    )


CLOSED_LOOP = r"""
import sys, numpy as np
from ffsm.diagrams import load_scenario, simulate
def closed_loop():
    runs = {"proposed": ("healthy-proposed", {"horizon": 0.1}),
            "omega": ("saturated-proposed", {"horizon": 0.05, "controller.proposed.Omega_init": 0.1}),
            "ftsmc": ("saturated-ftsmc", {"horizon": 0.05}),
            "anftsmc": ("saturated-anftsmc", {"horizon": 0.05})}
    out = {}
    for key, (name, over) in runs.items():
        r = simulate(load_scenario(name, over), out=None)
        assert r.ok, key
        out.update({f"{key}/{k}": v for k, v in r.logs.items()})
    return out
if __name__ == "__main__":
    np.savez(sys.argv[1], **closed_loop())
"""

UNWRITABLE_THEN_ALL = (
    r"""
import sys
import numba.core.caching as caching
def refuse(self):
    raise PermissionError(13, "Permission denied", self.get_cache_path())
caching._CacheLocator.ensure_cache_path = refuse     # no folder numba may write to
from ffsm.diagrams import load_scenario, simulate
r = simulate(load_scenario("saturated-computed-torque", {"horizon": 0.02}), out=None)
print("run", "ok" if r.ok else "failed")
"""
    + CLOSED_LOOP
    + r"""
import pytest
from ffsm.models import jit
print("oracle", pytest.main(["-q", "-p", "no:cacheprovider", "-n", "0", sys.argv[2]]))
print("mode", jit.MODE)
import numba
import ffsm.models.dynamics, ffsm.systems.kernels
kernels = list({id(f): f for m in (jit, ffsm.models.dynamics, ffsm.systems.kernels) for f in vars(m).values()
                if isinstance(f, numba.core.registry.CPUDispatcher)}.values())   # each once (re-imported names)
print("opt", int(numba.config.OPT), "kernels", len(kernels), "ieee", all(
    k.targetoptions.get("fastmath") is False and k.targetoptions.get("error_model") == "numpy" for k in kernels))
# the selections and assemblies that are loops compiled give numpy's bytes (NaN and -0.0 kept)
rng = np.random.default_rng(7)
a, b = rng.normal(size=9), rng.normal(size=9)
a[2], b[5], b[6] = np.nan, -0.0, np.nan
c = a > 0.0
A, B = rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
A[1, 2] = np.nan
pairs = [(jit.where(c, a, b), np.where(c, a, b)), (jit.where_sa(c, -0.0, b), np.where(c, -0.0, b)),
         (jit.where_as(c, a, np.nan), np.where(c, a, np.nan)), (jit.msub(A, B), A - B),
         (jit.augment(A, a[:4]), np.column_stack((A, a[:4]))), (jit.padded(b[:3], 7), np.r_[b[:3], np.zeros(4)])]
print("primitives", all(x.shape == y.shape and x.tobytes() == y.tobytes() for x, y in pairs))
"""
)


def test_compiled_law_with_an_unwritable_cache_equals_the_oracle_and_the_uncompiled_loop(tmp_path):
    """One process whose cache folder cannot be written (numba's cache locator patched to
    raise; CI runs as root, so chmod proves nothing) compiles every kernel in memory, once:

    * a computed-torque run completes, and ffsm prints one warning line;
    * test_law_oracle.py passes compiled: every output of the nine configurations within 1e-12
      of its norm (the uncompiled law gives the oracle's bytes);
    * ``ffsm.models.jit``'s compiled selections and assemblies give numpy's bytes;
    * short runs of the proposed law (Ω moving in one), FTSMC and ANFTSMC: every logged signal
      equals the uncompiled run's (this process, which runs the law uncompiled; a subprocess
      with ``FFSM_JIT=0`` when the suite runs compiled) to 1e-9 of its scale.

    One test, not three, so that pytest-xdist cannot split them and compile twice. The kernels
    compile at LLVM's -O0 here (``NUMBA_OPT=0``: ~12 s instead of ~18 s): numba's typing and
    lowering, where a kernel's arithmetic is decided, are those of the default -O3, and with
    fastmath off (checked on every kernel) LLVM's optimizations keep IEEE results bit for bit
    (the 82 logged arrays of these closed loops are byte-identical at -O0 and -O3, measured).
    The cache test below compiles at the default level."""
    p = run(
        UNWRITABLE_THEN_ALL,
        {"FFSM_JIT": "1", "NUMBA_OPT": "0"},
        tmp_path,
        str(tmp_path / "compiled.npz"),
        str(HERE / "test_law_oracle.py"),
    )
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-3000:]
    lines = p.stdout.splitlines()
    assert "run ok" in lines and f"mode numba {NUMBA_VERSION}" in lines, p.stdout[-2000:]
    warnings = [l for l in p.stderr.splitlines() if l.startswith("ffsm: warning: numba cache")]
    assert len(warnings) == 1 and "compiling in memory" in warnings[0], p.stderr[-2000:]
    assert "oracle 0" in lines and "10 passed" in p.stdout, p.stdout[-3000:]
    assert "primitives True" in lines, p.stdout[-2000:]
    opt = next(l for l in lines if l.startswith("opt ")).split()
    assert opt[1] == "0" and int(opt[3]) >= 20 and opt[5] == "True", opt

    if jit.MODE == "numpy":  # tests/conftest.py: FFSM_JIT=0 unless the suite is run with FFSM_JIT=1
        namespace = {"__name__": "uncompiled"}
        exec(CLOSED_LOOP, namespace)
        b = namespace["closed_loop"]()
    else:
        q = run(CLOSED_LOOP, {"FFSM_JIT": "0"}, tmp_path, str(tmp_path / "uncompiled.npz"))
        assert q.returncode == 0, q.stderr[-3000:]
        b = dict(np.load(tmp_path / "uncompiled.npz"))
    a = dict(np.load(tmp_path / "compiled.npz"))
    assert a.keys() == b.keys() and len(a) > 40
    for k in a:
        scale = max(1.0, float(np.max(np.abs(b[k]))))
        assert np.max(np.abs(a[k] - b[k])) <= 1e-9 * scale, k


CACHED = r"""
from ffsm.systems.kernels import switch_power
print(switch_power(1.5, 0.25), len(switch_power.stats.cache_hits), len(switch_power.stats.cache_misses))
"""


def test_the_cache_is_written_then_read(tmp_path):
    """A kernel compiled in one process is on disk (NUMBA_CACHE_DIR) and the next process loads
    it instead of compiling: a cache miss, then a hit, the same result."""
    env = {"FFSM_JIT": "1", "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    first, second = (run(CACHED, env, tmp_path) for _ in range(2))
    assert first.returncode == 0 and second.returncode == 0, first.stderr + second.stderr
    assert first.stdout.split() == ["0.5", "0", "1"] and second.stdout.split() == ["0.5", "1", "0"], (
        first.stdout,
        second.stdout,
    )
    assert any((tmp_path / "cache").rglob("*.nbi")) and "warning" not in first.stderr + second.stderr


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
    assert len(warned) == 2 and "No space left on device" in warned[0]  # _warn_once prints the first only
