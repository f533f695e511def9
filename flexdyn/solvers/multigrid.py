"""Two-level multigrid's parts: the Galerkin coarse operator and the Chebyshev smoother of
:class:`flexdyn.solvers.linear.TwoLevel`, a preconditioner for GMRES on tangents whose factors do
not fit in memory.

The coarse level is a space of few unknowns given by the model as a
prolongation ``P`` from its unknowns to the fine ones
(:meth:`flexdyn.solvers.linear.TwoLevel.coarse_space`); its operator is Galerkin's, ``A_c = P^T A P``,
factored directly.  On the fine level a Chebyshev polynomial in the
Jacobi-preconditioned operator ``D^-1 A`` smooths what the coarse space does not
hold.  Two coarse spaces of a solid (:mod:`flexdyn.models.solid.prolongation`):

``sections`` (``solver.linear = "gmres-sections"``)
    polynomials of degree 3 on each node plane across a slender body's axis.
    Jacobi smoothing does not reach the errors that are smooth across the
    section, whatever they do along the axis (the elements are long along it:
    6-13 times their section size on Example 1's refined beams); this space
    holds them.
``linear`` (p-multigrid; ``GMRES(direct=TwoLevel("linear"))``)
    the linear elements on the same mesh.  On slender meshes their Galerkin
    operator locks in bending (the linear elements' shear locking) and the
    Jacobi smoother misses the errors smooth across the section: GMRES does not
    converge in 200 iterations on Example 1's 40 x 2 x 2 beam (elements 13 times
    longer than their section size) and takes 76 iterations against 15 on the
    160 x 4 x 4 one (6 times); on stocky blocks it takes 1.3-2.2 times the
    iterations of ``sections`` (benchmarks/RESULTS.md).

Smoothed aggregation builds its coarse spaces from piecewise-rigid aggregates,
which represent a slender beam's bending only over many levels (it does not
converge on Example 1's beam, :class:`flexdyn.solvers.linear.AMG`).
"""

import numpy as np
import scipy.sparse as sp

__all__ = ["galerkin", "chebyshev", "product", "BLOCK"]

#: Columns from which scipy's product of a CSR matrix with a block beats one product per column.  Its block
#: product (``csr_matvecs``) costs about the same for 2 to 6 columns, four single products, on Example 1's
#: 80 x 4 x 4 stiffness (6.3 M non-zeros, one thread, ms of processor time: one column 5.8; blocks of 2, 3, 4, 6,
#: 9 columns 24.9, 24.9, 25.4, 24.1, 28.7; column by column 12.1, 17.6, 23.1, 35.5, 52.1).
BLOCK = 4


def galerkin(A, P, rows=200_000):
    """``P^T A P`` in blocks of ``rows`` rows of ``A`` (the product ``A P`` whole would take as much
    memory as ``A``).

    Parameters
    ----------
    A : scipy.sparse matrix (n, n)
    P : scipy.sparse matrix (n, m)
    rows : int
        Rows of ``A`` a block.

    Returns
    -------
    scipy.sparse.csr_matrix (m, m)
    """
    A, P = sp.csr_matrix(A), sp.csr_matrix(P)
    coarse = sp.csr_matrix((P.shape[1], P.shape[1]))
    for start in range(0, A.shape[0], rows):
        block = slice(start, min(start + rows, A.shape[0]))
        coarse = coarse + (P[block].T @ (A[block] @ P)).tocsr()
    return coarse


def product(A, X):
    """``A @ X`` for a CSR matrix ``A`` and ``X`` (n,) or (n, k): column by column below :data:`BLOCK` columns."""
    if X.ndim == 1 or X.shape[1] >= BLOCK:
        return A @ X
    return np.column_stack([A @ X[:, c] for c in range(X.shape[1])])


def chebyshev(A, inverse_diagonal, b, x, degree, interval):
    """``degree`` steps of Chebyshev's iteration on ``D^-1 A x = D^-1 b`` from ``x`` (Saad, Iterative
    Methods for Sparse Linear Systems, 2nd ed., Algorithm 12.1), its polynomial smallest on
    ``interval = (low, high)`` of the spectrum of ``D^-1 A``.

    Returns the new ``x`` (a new array); ``x = None`` starts from zero (one matrix product fewer).
    """
    low, high = interval
    theta, delta = (high + low) / 2, (high - low) / 2
    sigma = theta / delta
    rho = 1 / sigma
    r = b.copy() if x is None else b - product(A, x)
    x = np.zeros_like(b) if x is None else x.copy()
    d = inverse_diagonal * r / theta
    for k in range(degree):
        x += d
        if k == degree - 1:
            break
        r -= product(A, d)
        rho_next = 1 / (2 * sigma - rho)
        d = rho_next * rho * d + (2 * rho_next / delta) * (inverse_diagonal * r)
        rho = rho_next
    return x
