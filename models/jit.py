"""Compiling the kernels (``ffsm.systems.kernels``, ``ffsm.models.dynamics.schur_complement``)
when numba is installed.

``pip install 'ffsm[fast]'`` adds numba; then every function decorated with ``@kernel`` is
compiled by ``numba.njit`` (``cache=True``: the machine code is kept on disk beside the
source, so only the first process of a machine compiles; ``error_model="numpy"``: 1/0 is inf
and 0/0 NaN, as in numpy; no fastmath, so IEEE arithmetic is kept). Without numba, or with
``NUMBA_DISABLE_JIT=1``, or ``FFSM_JIT=0``, the same functions run as Python on numpy:
one source, two ways to run it. ``FFSM_JIT`` takes ``0`` (numpy) or ``1`` (compiled when
numba is installed); unset, it is ``1``. Any other value (``off``, ``no``, an empty string)
is bad input: ``check_env`` raises it (``ffsm`` exits 2 naming the variable, ``simulate``
refuses to run), and the kernels meanwhile run as numpy.

The kernels call a few primitives whose best form differs between the two ways, so each has
two implementations here: the NaN-propagating ``vmax``/``vmin`` and NaN-ignoring ``vfmin``
reductions (numpy's ufunc reductions uncompiled; loops compiled), ``dot`` and ``matvec``
and ``mtm`` (Aᵀ B) (numpy's BLAS uncompiled; loops compiled, since numba's BLAS needs SciPy), and ``solve_spd``
(LAPACK's LU uncompiled; a Cholesky compiled, for the symmetric positive-definite blocks of
eq. 3). They agree to rounding (about 1e-16 relative), not bit for bit.

The selections ``where`` / ``where_sa`` / ``where_as`` (``np.where`` with two vectors, a
number then a vector, a vector then a number), ``msub`` (A − B of two matrices), ``augment``
([A | b]) and ``padded`` (a vector followed by zeros) give the same bytes both ways; they are
loops when compiled because numba's generic ``np.where``, 2-D broadcasting and slice
assignment compile their shape checks' error messages: about a third of the kernels'
compilation time (docs/performance.md, *Start-up*).

A cache folder that cannot be written never stops a run: the kernels are then compiled in
memory in each process, and ffsm prints one warning line.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

from ffsm.models.errors import ParameterError

#: the values of ``FFSM_JIT`` (unset: "1")
JIT_VALUES = {"0": "the kernels run as numpy", "1": "the kernels are compiled when numba is installed"}
_ENV = os.environ.get("FFSM_JIT", "1")
ENV_ERROR = (
    None
    if _ENV in JIT_VALUES
    else ParameterError(
        "FFSM_JIT",
        "must be 0 (the law as numpy) or 1 (compiled when numba is installed), or unset (the same as 1)",
        _ENV,
    )
)


def check_env() -> None:
    """Raises the ParameterError of a value of ``FFSM_JIT`` other than 0 and 1 (read at import)."""
    if ENV_ERROR is not None:
        raise ENV_ERROR


try:
    if _ENV != "1":
        raise ImportError(f"FFSM_JIT={_ENV}")
    import numba

    ENABLED = not numba.config.DISABLE_JIT
except ImportError:
    numba = None
    ENABLED = False

#: what ``kernel`` does: "numba <version>" (compiled) or "numpy" (not compiled)
MODE = f"numba {numba.__version__}" if ENABLED else "numpy"
_warned = []


def _warn_once(message: str) -> None:
    if not _warned:
        _warned.append(message)
        print(f"ffsm: warning: {message}", file=sys.stderr, flush=True)


def _tolerant(dispatcher):
    """The dispatcher, with its cache's writes made failure-tolerant: a write that fails
    (disk full, permissions changed) warns once and the compiled code stays in memory."""
    cache = getattr(dispatcher, "_cache", None)
    save = getattr(cache, "save_overload", None)
    if save is None:
        return dispatcher

    def save_overload(sig, data):
        try:
            save(sig, data)
        except OSError as err:
            _warn_once(f"numba cache not writable ({err}); compiling in memory")

    cache.save_overload = save_overload
    return dispatcher


def kernel(fn):
    """``@kernel``: compiled by numba when enabled (see the module docstring), else ``fn``."""
    if not ENABLED:
        return fn
    opts = dict(error_model="numpy", fastmath=False)
    try:
        return _tolerant(numba.njit(cache=True, **opts)(fn))
    except RuntimeError as err:  # no writable cache folder for this source file
        _warn_once(f"numba cache not available ({' '.join(str(err).split())[:160]}); compiling in memory")
        return numba.njit(cache=False, **opts)(fn)


_primitive = kernel


if ENABLED:

    @_primitive
    def vmax(x):
        """max of x, NaN if any entry is NaN (numpy's ``np.maximum.reduce``)."""
        m = x[0]
        for i in range(1, x.shape[0]):
            v = x[i]
            if v > m or v != v:
                m = v
                if v != v:
                    return v
        return m

    @_primitive
    def vmin(x):
        """min of x, NaN if any entry is NaN (``np.minimum.reduce``)."""
        m = x[0]
        for i in range(1, x.shape[0]):
            v = x[i]
            if v < m or v != v:
                m = v
                if v != v:
                    return v
        return m

    @_primitive
    def vfmin(x):
        """min of x ignoring NaN entries, NaN when all are (``np.fmin.reduce``)."""
        m = math.nan
        for i in range(x.shape[0]):
            v = x[i]
            if v < m or m != m:
                m = v
        return m

    @_primitive
    def dot(a, b):
        """a · b of two vectors."""
        acc = 0.0
        for i in range(a.shape[0]):
            acc += a[i] * b[i]
        return acc

    @_primitive
    def matvec(A, x):
        """A x."""
        n, m = A.shape
        out = np.empty(n)
        for i in range(n):
            acc = 0.0
            for j in range(m):
                acc += A[i, j] * x[j]
            out[i] = acc
        return out

    @_primitive
    def mtm(A, B):
        """Aᵀ B."""
        n, m = A.shape[1], B.shape[1]
        out = np.empty((n, m))
        for i in range(n):
            for j in range(m):
                acc = 0.0
                for k in range(A.shape[0]):
                    acc += A[k, i] * B[k, j]
                out[i, j] = acc
        return out

    @_primitive
    def solve_spd(A, B):
        """X with A X = B for a symmetric positive-definite A (n×n) and B (n×k): Cholesky.
        A matrix that is not positive definite gives NaN (as a failed step would)."""
        n = A.shape[0]
        L = np.zeros((n, n))
        for j in range(n):
            d = A[j, j]
            for k in range(j):
                d -= L[j, k] * L[j, k]
            L[j, j] = math.sqrt(d) if d > 0.0 else math.nan
            for i in range(j + 1, n):
                v = A[i, j]
                for k in range(j):
                    v -= L[i, k] * L[j, k]
                L[i, j] = v / L[j, j]
        X = B.copy()
        for c in range(B.shape[1]):
            for i in range(n):
                v = X[i, c]
                for k in range(i):
                    v -= L[i, k] * X[k, c]
                X[i, c] = v / L[i, i]
            for i in range(n - 1, -1, -1):
                v = X[i, c]
                for k in range(i + 1, n):
                    v -= L[k, i] * X[k, c]
                X[i, c] = v / L[i, i]
        return X

    @_primitive
    def where(cond, a, b):
        """``np.where(cond, a, b)`` for a boolean vector and two vectors of its length."""
        out = np.empty(cond.shape[0])
        for i in range(cond.shape[0]):
            out[i] = a[i] if cond[i] else b[i]
        return out

    @_primitive
    def where_sa(cond, a, b):
        """``np.where(cond, a, b)`` with a number ``a`` and a vector ``b``."""
        out = np.empty(cond.shape[0])
        for i in range(cond.shape[0]):
            out[i] = a if cond[i] else b[i]
        return out

    @_primitive
    def where_as(cond, a, b):
        """``np.where(cond, a, b)`` with a vector ``a`` and a number ``b``."""
        out = np.empty(cond.shape[0])
        for i in range(cond.shape[0]):
            out[i] = a[i] if cond[i] else b
        return out

    @_primitive
    def augment(A, b):
        """[A | b]: the matrix A with the vector b appended as its last column."""
        n, m = A.shape
        out = np.empty((n, m + 1))
        for i in range(n):
            for j in range(m):
                out[i, j] = A[i, j]
            out[i, m] = b[i]
        return out

    @_primitive
    def padded(v, n):
        """The vector v followed by zeros, n entries in all."""
        out = np.zeros(n)
        for i in range(v.shape[0]):
            out[i] = v[i]
        return out

    @_primitive
    def msub(A, B):
        """A − B of two matrices of one shape."""
        out = np.empty(A.shape)
        for i in range(A.shape[0]):
            for j in range(A.shape[1]):
                out[i, j] = A[i, j] - B[i, j]
        return out
else:
    vmax, vmin, vfmin = np.maximum.reduce, np.minimum.reduce, np.fmin.reduce
    dot = np.dot
    where = where_sa = where_as = np.where
    msub = np.subtract

    def augment(A, b):
        """[A | b]: the matrix A with the vector b appended as its last column."""
        return np.column_stack((A, b))

    def padded(v, n):
        """The vector v followed by zeros, n entries in all."""
        out = np.zeros(n)
        out[: v.shape[0]] = v
        return out

    def matvec(A, x):
        """A x."""
        return A @ x

    def mtm(A, B):
        """Aᵀ B."""
        return A.T @ B

    try:  # numpy's gufunc behind np.linalg.solve, without its ~8 µs of Python checks
        from numpy.linalg import _umath_linalg

        def solve_spd(A, B):
            """X with A X = B (LU; A symmetric positive definite here)."""
            return _umath_linalg.solve(A, B, signature="dd->d")

        solve_spd(np.eye(2), np.ones((2, 1)))
    except Exception:  # another numpy layout: the public function
        solve_spd = np.linalg.solve
