"""The linear-algebra layer: one ``solve(J, r)`` for every tangent a model returns.

* dense, at most ``SMALL`` unknowns: LU with partial pivoting compiled by numba
  (LAPACK's call overhead is several times its arithmetic at this size);
* dense, larger: LAPACK ``gesv``;
* scipy sparse: SuperLU.

A singular matrix raises :class:`numpy.linalg.LinAlgError`.  Factorizations
kept over several solves, and the choice among back ends, are the linear-solver
seam's: :mod:`flexdyn.solvers.linear`.  :func:`serial_blas` keeps a block of
small products on one BLAS thread.
"""

from contextlib import contextmanager

import numpy as np
from scipy.linalg import lapack

try:
    from numba import njit
except ImportError:
    njit = None

__all__ = ["solve", "serial_blas", "SMALL"]

#: Largest dense system solved by the compiled LU.
SMALL = 64


def _lu_factor(J, pivots):
    """LU factors of ``J`` with partial pivoting, in place: ``U`` on and above the diagonal, the
    multipliers of ``L`` (unit diagonal) below it, row ``k`` swapped with row ``pivots[k]`` at step ``k``.

    Returns False when a pivot is zero or not finite (a singular matrix).
    """
    n = pivots.size
    for k in range(n):
        p, big = k, abs(J[k, k])
        for i in range(k + 1, n):
            if abs(J[i, k]) > big:
                p, big = i, abs(J[i, k])
        if not big > 0.0 or big == np.inf:
            return False
        pivots[k] = p
        if p != k:
            for j in range(n):
                J[k, j], J[p, j] = J[p, j], J[k, j]
        inv = 1.0 / J[k, k]
        for i in range(k + 1, n):
            f = J[i, k] * inv
            J[i, k] = f
            if f != 0.0:
                for j in range(k + 1, n):
                    J[i, j] -= f * J[k, j]
    return True


def _lu_substitute(LU, pivots, r, x):
    """Solve with the factors of :func:`_lu_factor`: ``x`` from ``r`` (overwritten)."""
    n = r.size
    for k in range(n):
        p = pivots[k]
        if p != k:
            r[k], r[p] = r[p], r[k]
    for k in range(n):
        for i in range(k + 1, n):
            f = LU[i, k]
            if f != 0.0:
                r[i] -= f * r[k]
    for i in range(n - 1, -1, -1):
        s = r[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * x[j]
        x[i] = s / LU[i, i]


def _lu_solve(J, r, x):
    """Solve ``J x = r`` by Gaussian elimination with partial pivoting; J and r are overwritten.

    Returns False when a pivot is zero or not finite (a singular matrix).
    """
    pivots = np.empty(r.size, dtype=np.int64)
    if not _lu_factor(J, pivots):
        return False
    _lu_substitute(J, pivots, r, x)
    return True


if njit:
    _lu_factor = njit("boolean(float64[:, ::1], int64[::1])", cache=True)(_lu_factor)
    _lu_substitute = njit("void(float64[:, ::1], int64[::1], float64[::1], float64[::1])", cache=True)(_lu_substitute)
_compiled = njit("boolean(float64[:, ::1], float64[::1], float64[::1])", cache=True)(_lu_solve) if njit else None


def solve(J, r):
    """Solution of ``J x = r`` for a dense ndarray or a scipy sparse ``J``; neither is modified."""
    if isinstance(J, np.ndarray):
        if _compiled is not None and r.size <= SMALL and J.flags.c_contiguous:
            x = np.empty_like(r)
            if not _compiled(J.copy(), r.copy(), x):
                raise np.linalg.LinAlgError("singular tangent (zero or non-finite pivot)")
            return x
        _, _, x, info = lapack.dgesv(J, r)
        if info != 0:
            raise np.linalg.LinAlgError(f"singular tangent (LAPACK gesv info {info})")
        return x
    from scipy.sparse import csc_matrix
    from scipy.sparse.linalg import splu

    try:  # SuperLU with the seam's default ordering (flexdyn.solvers.linear.SuperLU), which builds on this module
        return splu(csc_matrix(J), permc_spec="MMD_AT_PLUS_A").solve(r)
    except RuntimeError as exc:  # SuperLU reports a singular matrix this way
        raise np.linalg.LinAlgError(f"singular tangent ({exc})") from exc


_blas = []  #: the threadpoolctl controller of the loaded BLAS libraries, made at the first use


@contextmanager
def serial_blas():
    """One BLAS thread inside the block, the thread count restored after it (a no-op without threadpoolctl).

    For products of a few million operations among compiled code: BLAS splits them over threads that
    then wait for the cores the loop needs, and spin while they wait.  Example 1's beam, the section
    strains of a block of 2000 steps (``BeamModel.largest_peak_stress``): 0.19 s wall and 0.10 s CPU
    for the whole run with OpenBLAS's two threads, 0.097 s and 0.050 s with one (2 cores, load 3).
    """
    if not _blas:
        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:
            _blas.append(None)
        else:
            _blas.append(ThreadpoolController())
    if _blas[0] is None:
        yield
        return
    with _blas[0].limit(limits=1, user_api="blas"):
        yield
