"""A kept factorization applied in the nodes' co-rotated frames: modified Newton for slender solids.

**Why a kept tangent ages on a slender body.**  The total-Lagrangian internal force of
Eqs. (45)-(46) is ``f_a = int P g_a dV`` with ``P = F S``.  Superpose a rigid rotation
``Q`` on a configuration, ``x -> Q x``: then ``F -> Q F``, the Green strain and ``S`` do
not change, ``P -> Q P`` and every nodal force turns, ``f -> Q^ f`` with ``Q^`` the
block-diagonal matrix of ``Q`` at every node.  Differentiating,

    K_T(Q x) = Q^ K_T(x) Q^T,                                         (1)

and the mass term ``M (x) I_3`` of a step's tangent commutes with ``Q^``.  So for a
rigid rotation the tangent of the turned state is the old one seen in turned frames,
and its inverse is ``Q^ J^-1 Q^T`` exactly.  On a slender body the sections turn as
the body bends, and a tangent kept from an earlier state is wrong by the turn of its
axial stiffness, which is ``(L/r)^2`` times the bending stiffness: a kept
factorization of Example 1's solid stops contracting after 1-3 steps of 0.04 s.

**The correction.**  Let ``R_n`` be the rotation of node ``n`` (the polar factor of
the node's mean deformation gradient, :meth:`flexdyn.models.protocol.Model.nodal_frames`),
``R_n'`` its value at the kept factorization's state and ``Q_n = R_n R_n'^T`` the turn
since.  Newton's correction with the kept factors ``P = J'`` is taken in turned frames,

    da = Q^ P^-1 Q^T r,                                               (2)

which by (1) is Newton's exact correction wherever the change since the factorization
is a rotation of the nodes, and stays a modified Newton iteration otherwise: the
iteration converges to the same solution (the residual is exact), to the same tolerance
(the bound of :func:`flexdyn.solvers.newton.stop`), only faster.  On Example 1's
solid (80 x 3 x 3, dt = 0.04 s, 0-8 s) it cut the factorizations from 93 to 17 and the
residual evaluations from 712 to 552; at 162k unknowns the whole 0-20 s run took 28
factorizations for 500 steps and 17.7 min against 59-61 min (benchmarks/RESULTS.md).

The Newmark-family step (:func:`flexdyn.solvers.integrator.newton_step`) hands Newton the
coordinates of its iterates, which the frames need; the energy (AVF) step does not, and keeps
the plain kept factors: on a stiff case there the co-rotated ones converged worse (RESULTS.md).
"""

import time

import numpy as np

from ..errors import SolverError
from ..kinematics.rotations import cross
from .newton import PricedTangent

__all__ = ["NodalFrames", "CorotatedTangent", "polar_rotations"]


def polar_rotations(F, tolerance=1e-14, iterations=50):
    """The rotations ``R`` of the polar decompositions ``F = R U`` of a stack (..., 3, 3) (``det F > 0``).

    Newton's iteration for the polar factor (Higham 1986), ``X <- (X + X^-T)/2`` from ``X = F``, which
    converges quadratically to ``R`` for every nonsingular ``F`` (to a rotation when ``det F > 0``);
    ``X^-T`` is the cofactor matrix over the determinant (rows ``x1 x x2``, ``x2 x x0``, ``x0 x x1``).
    It stops when no entry changes by more than ``tolerance``: from a strain of 1e-2, four
    iterations (``F`` should be of the scale of a rotation: a mean, not a sum).
    """
    X = np.array(F, dtype=float)
    for _ in range(iterations):
        cofactor = np.stack([cross(X[..., 1, :], X[..., 2, :]), cross(X[..., 2, :], X[..., 0, :]),
                             cross(X[..., 0, :], X[..., 1, :])], axis=-2)
        det = np.einsum("...j,...j->...", X[..., 0, :], cofactor[..., 0, :])
        new = 0.5 * (X + cofactor / det[..., None, None])
        change = np.abs(new - X).max() if X.size else 0.0
        X = new
        if change <= tolerance:
            return X
    raise SolverError(f"the polar decomposition of the nodes' deformation did not converge in {iterations} "
                      "iterations (a degenerate or non-finite deformation)")


class NodalFrames:
    """Rotations of a model's nodes, for a model with three displacement coordinates a node.

    Parameters
    ----------
    rotations : (nodes, 3, 3) array
        ``R_n``: node ``n``'s rotation (body components).
    prolongation : (3 nodes, ndof) sparse matrix
        ``T``, orthonormal columns: the nodal displacements (body components, ``3 node + component``)
        of the coordinates, ``u = T q`` (a selection of components where supports eliminate them).
    """

    def __init__(self, rotations, prolongation):
        self.rotations, self.prolongation = rotations, prolongation

    def turn(self, x, since, transpose=False):
        """``T^T Q^ T x`` (``Q^T`` with ``transpose``) for coordinates ``x``, ``Q_n = R_n R_n'^T`` with
        ``R'`` the frames ``since``: the held directions of a node count as zero, and the turned
        vector's components along them are dropped."""
        Q = self.rotations @ np.swapaxes(since.rotations, 1, 2)
        full = (self.prolongation @ x).reshape(-1, 3)
        spec = "nji,nj->ni" if transpose else "nij,nj->ni"
        return self.prolongation.T @ np.einsum(spec, Q, full).ravel()


class CorotatedTangent(PricedTangent):
    """:class:`flexdyn.solvers.newton.PricedTangent` with its kept factors applied in co-rotated frames (2).

    ``frames(q)`` gives the :class:`NodalFrames` of the coordinates ``q``.  A fresh
    tangent is solved with as it is, and its state's frames are kept with its factors.
    """

    wants_coordinates = True

    def __init__(self, frames, reuse=False, linear=None):
        super().__init__(reuse, linear)
        self.frames = frames
        self._kept_frames = None  # the frames of the kept factorization's state

    def solve(self, J, r, key, q=None):
        """Solve with ``J`` (just evaluated; None: the kept factors in turned frames) at coordinates ``q``
        (None: as :class:`flexdyn.solvers.newton.PricedTangent`, no turn).  The frames and turns are
        timed in ``work.turn_s``."""
        if q is None:
            return super().solve(J, r, key)
        now = self._timed(self.frames, q)
        if J is not None:
            da = super().solve(J, r, key)
            self._kept_frames = now
            return da
        if self._kept_frames is None:
            return super().solve(None, r, key)
        self.work.turns += 1
        turned = self.linear.solve(self._timed(now.turn, r, self._kept_frames, True))
        return self._timed(now.turn, turned, self._kept_frames)

    def _timed(self, f, *args):
        start = time.perf_counter()
        out = f(*args)
        self.work.turn_s += time.perf_counter() - start
        return out
