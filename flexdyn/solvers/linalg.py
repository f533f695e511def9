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


def _lu_solve(J, r, x):
    """Solve ``J x = r`` by Gaussian elimination with partial pivoting; J and r are overwritten.

    Returns False when a pivot is zero or not finite (a singular matrix).
    """
    n = r.size
    for k in range(n):
        p, big = k, abs(J[k, k])
        for i in range(k + 1, n):
            if abs(J[i, k]) > big:
                p, big = i, abs(J[i, k])
        if not big > 0.0 or big == np.inf:
            return False
        if p != k:
            for j in range(k, n):
                J[k, j], J[p, j] = J[p, j], J[k, j]
            r[k], r[p] = r[p], r[k]
        inv = 1.0 / J[k, k]
        for i in range(k + 1, n):
            f = J[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, n):
                    J[i, j] -= f * J[k, j]
                r[i] -= f * r[k]
    for i in range(n - 1, -1, -1):
        s = r[i]
        for j in range(i + 1, n):
            s -= J[i, j] * x[j]
        x[i] = s / J[i, i]
    return True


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
    strains of a block of 2000 steps (``BeamModel.peak_stress_history``): 0.19 s wall and 0.10 s CPU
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
