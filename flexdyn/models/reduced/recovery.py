"""The solid's L2 stress recovery on a large mesh without a global factorization, for a reduced run's peak stress.

:meth:`flexdyn.models.solid.SolidModel.recovered` is the L2 projection ``P = M^-1 B`` of a quadrature-point
field onto the nodes (``M`` the scalar consistent mass, ``B`` the moments ``int N_a f dV``).  A reduced run
on a large mesh needs it in two forms (:class:`flexdyn.models.reduced.outputs.PeakStress`):

- :class:`LocalRows`: the rows ``P[i]`` of a few nodes, exactly.  ``M^-1 e_i`` decays geometrically away
  from node ``i`` (a factor of about 6 an element layer for Hex2, measured), so it is solved on a patch of
  elements around the nodes, widened until the solution on the patch's outer layer is below
  :data:`DECAYED` of its largest value: the truncation leaves out less than the rows' own tail
  (``outputs.TAIL``, 1e-15 of a row's absolute sum).  The last patch's factors are kept, a few layers
  wider than its rows need, for the next rows near them (a watch widened by nearby nodes).
- :class:`RecoveredStrain`: the recovered Green strain ``P E(eta)`` at every node as a polynomial in the
  reduced coordinates, made once when the model is saved (one factorization of ``M`` there): with ``H = sum_j
  eta_j H_j`` at the points, ``E = sym(H) + 1/2 H^T H`` is ``sum_j eta_j sym(H_j) + sum_{j<=k} eta_j eta_k
  c_jk sym(H_j^T H_k)`` (``c_jj = 1/2``, ``c_jk = 1`` else), and its recovery the same sums of the recovered
  terms.  Its PK2 stress ``2 mu vm(P E)`` (Eq. 9's material) estimates every node's recovered Cauchy value
  at once, one product a state.

Both are read from a saved model's file, so that a run builds neither the solid nor a factorization.
"""

import numpy as np
import scipy.sparse as sp

from ...solvers import linear

__all__ = ["LocalRows", "RecoveredStrain", "SYMMETRIC"]

#: The 6 components ``xx, yy, zz, yz, xz, xy`` of a symmetric 3 x 3 tensor in its row-major 9.
SYMMETRIC = [0, 4, 8, 5, 2, 1]
#: A patch is wide enough when ``|M^-1 e_i|`` on its outer layer of elements is at most this share of its
#: largest value (the row's truncation then leaves out less than its own 1e-15 tail; measured on Example 1's
#: Hex2 meshes: 4.9e-16 on the outer layer gave a row within 2.6e-16 of the exact one, in absolute sum).
DECAYED = 1e-16
#: Element layers of the first patch around the nodes (Hex2 decays to 1.4e-17 in 22, measured), and the layers
#: added to the decay's geometric extrapolation while it is not wide enough.
LAYERS, MORE = 22, 4


class LocalRows:
    """Rows of the L2 recovery ``P = M^-1 B`` at a few nodes by solves on patches of elements.

    Parameters
    ----------
    moments : (nel, nloc, nqp) array
        ``B`` element by element: ``w_p N_a(x_p)`` of local node ``a`` at quadrature point ``p``
        (:meth:`SolidModel.recovery_moments`); the points are numbered ``e * nqp + p``.
    connectivity : (nel, nloc) int array
        The elements' nodes.
    nodes : int
        Nodes of the mesh.
    """

    def __init__(self, moments, connectivity, nodes):
        self.moments, self.connectivity, self.nodes = moments, np.asarray(connectivity, dtype=np.int64), int(nodes)
        nel, nloc = self.connectivity.shape
        # node -> elements (CSR): the patches grow by elements sharing a node
        self._of_node = sp.csr_matrix((np.ones(nel * nloc), (self.connectivity.ravel(), np.repeat(np.arange(nel), nloc))),
                                      shape=(self.nodes, nel))
        self.cache = {}  # node -> its row (nel x nqp,)
        self._patch = None  # the last patch factored (_factored)

    def _grow(self, elements):
        """The elements sharing a node with ``elements`` (sorted), themselves included."""
        nodes = np.unique(self.connectivity[elements])
        return np.unique(self._of_node[nodes].indices)

    def _ball(self, seeds, layers):
        """The elements within ``layers`` element layers of the nodes ``seeds`` (sorted)."""
        inner = np.unique(self._of_node[seeds].indices)
        for _ in range(layers - 1):
            inner = self._grow(inner)
        return inner

    def _solve(self, seeds, layers):
        """``M^-1 e_i`` for the nodes ``seeds`` on a patch holding the ``layers`` element layers around them
        (the last patch factored when it does, else one of ``layers + MORE`` layers, factored and kept):
        ``(patch nodes, the elements touching them, solutions (patch nodes, len(seeds)), decayed share on the
        outer layer per seed)``."""
        ball = self._ball(seeds, layers)
        if self._patch is None or not np.isin(ball, self._patch[0], assume_unique=True).all():
            self._patch = self._factored(self._ball(seeds, layers + MORE))
        inner, patch, outer, index, edge, lu = self._patch
        unit = np.zeros((patch.size, len(seeds)))
        unit[index[seeds], np.arange(len(seeds))] = 1.0
        x = lu.solve(unit)
        if edge.size == 0:  # the whole mesh
            return patch, outer, x, np.zeros(len(seeds))
        return patch, outer, x, np.abs(x[index[edge]]).max(axis=0) / np.abs(x).max(axis=0)

    def _factored(self, inner):
        """``(elements, patch nodes, the elements touching them, node -> patch index, the nodes where the patch
        is cut, factors of M[patch, patch])`` of the patch of the elements ``inner``."""
        outer = self._grow(inner)  # every element touching a patch node: M[patch, patch] exactly
        patch = np.unique(self.connectivity[inner])
        B = self.moments[outer]
        weights = B.sum(axis=1)  # sum_a w_p N_a(x_p) = w_p
        local = np.einsum("eap,ebp->eab", B / weights[:, None, :], B)
        rows = np.broadcast_to(self.connectivity[outer][:, :, None], local.shape).ravel()
        cols = np.broadcast_to(self.connectivity[outer][:, None, :], local.shape).ravel()
        index = np.full(self.nodes, -1)
        index[patch] = np.arange(patch.size)
        keep = (index[rows] >= 0) & (index[cols] >= 0)
        M = sp.csc_matrix((local.ravel()[keep], (index[rows[keep]], index[cols[keep]])), shape=(patch.size,) * 2)
        edge = np.intersect1d(patch, self.connectivity[np.setdiff1d(outer, inner)])  # where the patch is cut
        # SuperLU's minimum degree ordering of M + M^T (linear.SuperLU's default; the mass is symmetric positive
        # definite): 3.8x less fill than splu's own default, COLAMD, on a 31k-node patch of Example 1's 10^6 mesh,
        # 2.9 s against 13.8 s
        return inner, patch, outer, index, edge, linear.SuperLU().factorize(M)

    def rows(self, nodes):
        """The rows ``P[nodes]`` (len(nodes), nel x nqp), as :meth:`SolidModel.recovery_rows`."""
        nodes = [int(i) for i in nodes]
        missing = sorted({i for i in nodes if i not in self.cache})
        layers = LAYERS
        while missing:
            patch, outer, x, share = self._solve(np.array(missing), layers)
            done = share <= DECAYED
            full, nqp = np.zeros(self.nodes), self.moments.shape[2]
            for column in np.flatnonzero(done):  # P[i] = (M^-1 e_i)^T B: on the elements touching the patch
                full[patch] = x[:, column]
                row = np.zeros((self.connectivity.shape[0], nqp))
                row[outer] = np.einsum("ea,eap->ep", full[self.connectivity[outer]], self.moments[outer])
                self.cache[missing[column]] = row.ravel()
            missing = [i for i, d in zip(missing, done) if not d]
            if missing:  # the decay seen, extrapolated geometrically to DECAYED, and MORE layers
                worst = float(share[~done].max())
                layers = max(layers, int(np.ceil(layers * np.log(DECAYED) / np.log(worst))) if worst < 1.0 else 0) + MORE
        return np.array([self.cache[i] for i in nodes]).reshape(len(nodes), -1)


class RecoveredStrain:
    """The recovered Green strain ``P E(eta)`` at every node, a quadratic in ``eta`` (module docstring).

    Parameters
    ----------
    linear : (nnodes, 6, N) array
        ``P sym(H_j)``, components ``xx, yy, zz, yz, xz, xy``.
    quadratic : (nnodes, 6, N (N + 1) / 2) array
        ``c_jk P sym(H_j^T H_k)`` for the pairs ``j <= k`` in the order of ``numpy.triu_indices(N)``; zero
        for the linear theory.
    shear : float
        The shear modulus ``mu`` (Pa): the estimate is ``2 mu vm(P E)``.

    Kept in float32 (half the memory: 245 MB at 162k unknowns and N = 18); the estimates' round-off,
    about 1e-7 of the linear and quadratic parts, which cancel to a small share of either on a body
    turning as a whole, stays well below the slack of the screen that reads them
    (:data:`flexdyn.models.reduced.outputs.SLACK`).
    """

    def __init__(self, linear, quadratic, shear):
        self.nodes, _, n = linear.shape
        self.pairs = np.triu_indices(n)
        self.linear, self.quadratic = (np.ascontiguousarray(a, dtype=np.float32) for a in (linear, quadratic))
        self.shear = float(shear)

    @classmethod
    def of(cls, solid, gradients, chunk=1 << 25):
        """Made from the solid's L2 recovery (:meth:`SolidModel.recovered`: its scalar mass and moments, one
        factorization, :func:`mass_solver`'s) and the basis's displacement gradients ``gradients`` (nel,
        nqp, 3, 3, N) at its quadrature points; ``chunk``: doubles of the pairs' terms recovered at once."""
        n = gradients.shape[-1]
        G = gradients.reshape(-1, 3, 3, n)
        j, k = np.triu_indices(n)
        step = max(1, chunk // (9 * len(G)))  # pairs at once
        mass = mass_solver().factorize(sp.csr_matrix(solid.scalar_mass / solid.density))
        moments = _moments_matrix(solid.recovery_moments(), solid._elastic.nodes, solid.nodes)

        def recovered(terms):  # (points, 6, k) -> (nnodes, 6, k)
            return mass.solve(moments @ terms.reshape(len(G), -1)).reshape(solid.nodes, 6, -1)

        linear_terms = 0.5 * (G + np.swapaxes(G, 1, 2)).reshape(-1, 9, n)[:, SYMMETRIC]  # (points, 6, N)
        quadratic = np.zeros((solid.nodes, 6, j.size), dtype=np.float32)  # filled a chunk at a time
        if solid.strain != "linear":
            for start in range(0, j.size, step):
                a, b = j[start:start + step], k[start:start + step]
                product = np.einsum("pcan,pcbn->pabn", G[..., a], G[..., b])  # (H_j^T H_k)_ab = H_cj,a H_ck,b
                term = np.where(a == b, 0.5, 1.0) * 0.5 * (product + np.swapaxes(product, 1, 2))
                quadratic[..., start:start + a.size] = recovered(term.reshape(-1, 9, a.size)[:, SYMMETRIC])
        return cls(recovered(linear_terms), quadratic, solid.lame[1])

    def at(self, nodes):
        """The recovered strain at the nodes ``nodes`` only."""
        return RecoveredStrain(self.linear[nodes], self.quadratic[nodes], self.shear)

    def strains(self, Q):
        """``P E`` (m, nnodes, 6) of the states ``Q`` (m, N), evaluated in float32."""
        Q = np.asarray(Q, dtype=float)
        pairs = (Q[:, self.pairs[0]] * Q[:, self.pairs[1]]).astype(np.float32)
        E = self.linear.reshape(-1, self.linear.shape[2]) @ Q.astype(np.float32).T
        E += self.quadratic.reshape(-1, pairs.shape[1]) @ pairs.T
        return np.moveaxis(E.reshape(self.nodes, 6, len(Q)), 2, 0).astype(float)


def mass_solver():
    """The solver of :meth:`RecoveredStrain.of`'s 6 (N + N (N + 1) / 2) right-hand sides (1134 at N = 18):
    PARDISO's Cholesky factors when it is installed (:class:`~flexdyn.solvers.linear.SymmetricPart`: the
    scalar mass is symmetric positive definite, its symmetric part itself), else SuperLU.  At 162k unknowns
    (54,249 nodes) SuperLU's solve took 91 ms a right-hand side (1134: 100 s), PARDISO's Cholesky 20 ms, with
    factorizations of 2.9 and 1.1 s (the machine loaded); the mass is well conditioned (15.6 Jacobi-scaled),
    so that either is accurate."""
    try:
        return linear.SymmetricPart()
    except linear.NotInstalled:
        return linear.SuperLU()


def _moments_matrix(moments, connectivity, nodes):
    """``B`` (nnodes, nel x nqp), sparse, of the element moments (nel, nloc, nqp)."""
    nel, nloc, nqp = moments.shape
    rows = np.broadcast_to(np.asarray(connectivity)[:, :, None], moments.shape).ravel()
    cols = np.broadcast_to(np.arange(nel * nqp).reshape(nel, 1, nqp), moments.shape).ravel()
    return sp.csr_matrix((moments.ravel(), (rows, cols)), shape=(nodes, nel * nqp))
