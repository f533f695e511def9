"""A symmetric positive definite stiffness solved without its factors: conjugate gradients on blocks of
right-hand sides and subspace iteration, both preconditioned by the two-level cycle of :class:`flexdyn.solvers.linear.TwoLevel`.

A reduction basis (:mod:`flexdyn.models.reduced.basis`) needs the lowest modes of ``K x = w^2 M x`` and
a few dozen solves with ``K``; on a solid of 10^6 unknowns the factors of ``K`` take ~40 GB.  Here:

* :class:`StiffnessCG` solves ``K X = B`` for all the columns of ``B`` at once, each column by its own
  preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad, Iterative Methods for Sparse
  Linear Systems, 2nd ed., Algorithm 9.1) run side by side, so that each iteration reads ``K`` once
  for every column still short of its tolerance (a product with a block, not one per column);
* :func:`lowest_modes` finds the lowest modes by subspace iteration on those block solves, from the
  modes of the Galerkin coarse problem ``P^T K P, P^T M P`` on the preconditioner's own coarse space,
  which for a slender body holds its beam motions at full resolution along the axis (so the start is
  already close), each solve started from the current Ritz vectors over their Ritz values and stopped at a
  fixed reduction of that start's residual (inexact inverse subspace iteration).  (scipy's LOBPCG with
  the same preconditioner and start broke down on Example 1's 20 x 2 x 2 solid: residuals of 5e-2 after
  200 iterations.)

The preconditioner is one two-level cycle (Chebyshev smoothing, the coarse correction, Chebyshev again):
symmetric and positive definite for a symmetric positive definite ``K``, as conjugate gradients need.
"""

import time

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError
from . import multigrid
from .linear import LinearSolver, TwoLevel

__all__ = ["StiffnessCG", "lowest_modes", "RTOL", "EIGEN_TOLERANCE", "SOLVE_REDUCTION"]

#: Relative residual ``|b - K x| / |b|`` a column of :meth:`StiffnessCG.solve` reaches.
RTOL = 1e-10
#: Relative change of each wanted Ritz value between two subspace iterations at which :func:`lowest_modes`
#: stops.  It is the floor of the products with ``K``: their round-off, ``eps |K| |x|``, is ``eps`` times the
#: condition number relative to a low mode's ``|K x|`` (the residual of a direct solve is 1e-6 of its
#: right-hand side on Example 1's 40 x 1 x 1 solid), and the Ritz values of the lowest modes wander by
#: 1e-7 to 1.5e-6 from one iteration to the next there.  (The residual ``|K x - w^2 M x| / |K x|`` is no
#: test for the same reason.)
EIGEN_TOLERANCE = 3e-6
#: Ratio of two successive largest changes of the Ritz values above which the subspace iteration has reached
#: that floor and stops (converging, the changes fall by ``(kappa_count / kappa_(block+1))^2`` an iteration, a
#: factor of ten or more on a beam's bending modes; at the floor they wander).
STALLED = 0.5
#: Reduction of each column's residual, from its start ``X / kappa`` (the eigen-residual), at which the subspace
#: iteration's solves stop (or at :data:`RTOL` of the right-hand side, whichever is larger): inexact inverse
#: subspace iteration converges as the exact one when the solve error falls with the eigen-residual (Robbe,
#: Sadkane & Spence 2009).  On Example 1's 40 x 1 x 1 and 80 x 4 x 4 solids, the frequencies against ARPACK's
#: 3.6e-7 and 1.0e-5 (with solves to RTOL: 2.6e-7 and 1.1e-5), the bending planes 3.7e-8 and 2.0e-7
#: (2.1e-8 and 1.5e-7), in half the conjugate-gradient iterations (8 against 16, 26 against 55).
SOLVE_REDUCTION = 1e-4
#: Extra vectors the subspace iteration carries beyond those asked for: the last wanted mode converges
#: at the rate of its gap to the first one not in the block.
GUARD = 4


class StiffnessCG(LinearSolver):
    """``K X = B`` by preconditioned conjugate gradients, one per column, side by side.

    Parameters
    ----------
    prolongation : callable
        The model's ``coarse_prolongation`` (:meth:`flexdyn.models.solid.SolidModel.coarse_prolongation`),
        the coarse space of the two-level cycle.
    rtol : float
        Relative residual of each column.
    max_iterations : int
        Iterations after which a column short of ``rtol`` is a :class:`flexdyn.errors.SolverError`.
    progress : callable, optional
        ``progress(message)``: a line after each solve (a long stage's console report).
    """

    name = "cg-sections"

    def __init__(self, prolongation, rtol=RTOL, max_iterations=2000, progress=None):
        super().__init__()
        self.cycle = TwoLevel("sections")
        self.cycle.coarse_space(prolongation)
        self.rtol, self.max_iterations, self.progress = rtol, max_iterations, progress

    def _factorize(self, A):
        self.A = sp.csr_matrix(A)
        self.cycle.factorize(self.A)

    def precondition(self, R):
        """One two-level cycle on each column of ``R`` (n, k) (or on ``R`` (n,))."""
        return self.cycle.solve(R)

    def _solve(self, b, rtol=None, start=None, reduction=0.0):
        """``K x = b`` (b (n,) or (n, k)) to the relative residual ``rtol`` (default and floor :attr:`rtol`) from
        ``start`` (default zero), each column stopping also at ``reduction`` times its start's residual."""
        B = b.reshape(b.shape[0], -1)
        X = None if start is None else np.array(start, dtype=float).reshape(B.shape)
        tolerance = self.rtol if rtol is None else max(rtol, self.rtol)
        return self._cg(B, tolerance * np.linalg.norm(B, axis=0), X, reduction).reshape(b.shape)

    def solve_to(self, b, rtol):
        """``K x = b`` to the relative residual ``max(rtol, self.rtol)`` (an inexact Newton step)."""
        return self.solve(b, rtol=rtol)

    def solve_from(self, b, start, reduction=0.0):
        """``K x = b`` (as :meth:`solve`, to the same relative residual ``rtol |b|``) from ``start``, an
        approximation of the solution of the shape of ``b``: a start whose residual ``|b - K start|`` is
        ``10^-d |b|`` saves about ``d / 10`` of the iterations from zero (conjugate gradients reduce the
        residual at a rate fixed by the preconditioned spectrum).  With ``reduction``, a column stops as soon
        as its residual is also below ``reduction`` times its start's (:data:`SOLVE_REDUCTION`)."""
        return self.solve(b, start=start, reduction=reduction)

    def _cg(self, B, target, X=None, reduction=0.0):
        """Conjugate gradients on every column of ``B`` from ``X`` (default zero; overwritten) until its
        residual is below ``target``, or ``reduction`` times its residual at the start."""
        X, R = (np.zeros_like(B), B.copy()) if X is None else (X, B - multigrid.product(self.A, X))
        target = np.maximum(target, reduction * np.linalg.norm(R, axis=0))
        active = np.flatnonzero(np.linalg.norm(R, axis=0) > target)
        Z = self.precondition(R[:, active])
        P = Z.copy()
        rz = np.einsum("ij,ij->j", R[:, active], Z)
        start, iterations, products = time.perf_counter(), 0, 0
        while active.size:
            if iterations == self.max_iterations:
                worst = float(np.max(np.linalg.norm(R[:, active], axis=0) / np.linalg.norm(B[:, active], axis=0)))
                raise SolverError(f"conjugate gradients on the stiffness did not reach a relative residual of "
                                  f"{self.rtol:g} in {iterations} iterations ({active.size} of {B.shape[1]} "
                                  f"right-hand sides short, the worst at {worst:.3e})")
            iterations, products = iterations + 1, products + active.size
            AP = multigrid.product(self.A, P)
            alpha = rz / np.einsum("ij,ij->j", P, AP)
            X[:, active] += alpha * P
            R[:, active] -= alpha * AP
            short = np.linalg.norm(R[:, active], axis=0) > target[active]
            active, P, rz = active[short], P[:, short], rz[short]
            if not active.size:
                break
            Z = self.precondition(R[:, active])
            rz_next = np.einsum("ij,ij->j", R[:, active], Z)
            P = Z + (rz_next / rz) * P
            rz = rz_next
        self.stats.iterations += iterations
        if self.progress:
            self.progress(f"{B.shape[1]} stiffness solves by preconditioned CG: {iterations} iterations "
                          f"({products} of single columns), {time.perf_counter() - start:.1f} s")
        return X

    def summary(self):
        return {**super().summary(), "preconditioner": self.cycle.name}


def lowest_modes(K, M, count, solver, tolerance=EIGEN_TOLERANCE, max_iterations=30):
    """The ``count`` lowest eigenpairs of the symmetric positive definite ``K X = kappa M X`` by subspace
    iteration (Bathe & Wilson 1972; Bathe, Finite Element Procedures, Sec. 11.6): ``Y = K^-1 M X`` by
    ``solver`` (a :class:`StiffnessCG` that has factorized ``K``) from ``X / kappa`` (the current Ritz values:
    the start's residual is then the eigen-residual ``M X - K X / kappa``, which falls as the block converges, so
    each iteration's solve takes fewer conjugate-gradient iterations than the last; it stops at
    :data:`SOLVE_REDUCTION` of that residual), then the Rayleigh-Ritz problem
    ``Y^T K Y v = kappa Y^T M Y v`` (``K Y = M X``, so ``Y^T K Y = Y^T M X``), ``X = Y V``, until the Ritz
    values change by at most ``tolerance``, or by more than :data:`STALLED` times their last change (the
    floor of the products with ``K``, which grows with the mesh's condition number).

    The block has :data:`GUARD` vectors more than asked for; the error of the ``i``-th Ritz value falls by
    ``(kappa_i / kappa_(block+1))^2`` an iteration.  The start is the lowest modes of the Galerkin coarse
    pencil ``P^T K P, P^T M P`` on the cycle's coarse space, prolonged: on a slender body it holds the beam
    motions at full resolution along the axis, so the start is close and a few iterations converge.

    Returns
    -------
    (kappa, X)
        ``kappa`` (count,) ascending, ``X`` (n, count) ``M``-orthonormal columns.

    Raises
    ------
    SolverError
        When a wanted Ritz value still changes by more than ``tolerance`` (relative) after ``max_iterations``.
    """
    from scipy.linalg import eigh
    from scipy.sparse.linalg import eigsh

    P = solver.cycle.P
    block = min(count + GUARD, P.shape[1] - 1)
    Kc, Mc = multigrid.galerkin(K, P).tocsc(), multigrid.galerkin(M, P).tocsc()
    values, X = eigsh(Kc, k=block, M=Mc, sigma=0.0, which="LM", v0=np.ones(Kc.shape[0]))  # ARPACK's start: random
    X = P @ X
    previous, last = np.full(count, np.inf), np.inf
    for iteration in range(1, max_iterations + 1):
        MX = M @ X
        Y = solver.solve_from(MX, X / values, SOLVE_REDUCTION)  # K^-1 M x = x / kappa for an eigenpair
        MY = M @ Y
        length = np.sqrt(np.einsum("ij,ij->j", Y, MY))  # unit columns: Y^T M Y well conditioned
        Y, MY, MX = Y / length, MY / length, MX / length
        Kr, Mr = Y.T @ MX, Y.T @ MY
        values, V = eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T))
        X = Y @ V
        change = np.abs(values[:count] - previous) / np.abs(values[:count])
        previous = values[:count]
        if solver.progress:
            solver.progress(f"subspace iteration {iteration}: largest relative change of the {count} lowest "
                            f"eigenvalues {change.max():.2e}")
        if np.all(change <= tolerance) or change.max() > STALLED * last:  # converged, or at the floor
            return values[:count], X[:, :count]
        last = change.max()
    raise SolverError(f"subspace iteration did not converge on the lowest {count} modes of the stiffness in "
                      f"{max_iterations} iterations: relative changes " + ", ".join(f"{r:.2e}" for r in change))
