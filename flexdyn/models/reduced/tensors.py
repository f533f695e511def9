"""The exact Galerkin projection of the Saint Venant-Kirchhoff force onto a basis (Eqs. 7, 9, 45-46).

With ``u = Phi eta`` the displacement gradient at a quadrature point is
``H = sum_j eta_j H_j`` (``H_j = grad phi_j``), so the Green strain of Eq. (7)
is a quadratic polynomial in ``eta``,

    E = sum_j eta_j L_j + 1/2 sum_jk eta_j eta_k Q_jk,
    L_j = sym(H_j),   Q_jk = (H_j^T H_k + H_k^T H_j)/2,

and, with ``S = C : E`` (Eq. 9, ``A : C : B = lambda tr A tr B + 2 mu A : B``),
the reduced elastic force ``f_i = int S : dE/deta_i dV`` of Eq. (46) is a cubic
polynomial with constant coefficients:

    f_i = K_ij eta_j + B_ijk eta_j eta_k + T_ijkl eta_j eta_k eta_l,
    K_ij   = int L_i : C : L_j,
    B_ijk  = sym_jk ( 1/2 L_i : C : Q_jk + Q_ik : C : L_j ) = (A_ijk + A_jik + A_kij)/2,
    T_ijkl = sym_jkl  1/2 Q_il : C : Q_jk = (D_ijkl + D_ikjl + D_iljk)/6,

with ``A_ijk = int L_i : C : Q_jk`` and ``D_iljk = int Q_il : C : Q_jk`` (both
tensors are fully symmetric: they are derivatives of the quartic energy).

They are summed over the quadrature points of the mesh (the elements' own
rule, so the projection is exact: ``f(eta) = Phi^T f_full(Phi eta)`` to
round-off), vectorized as matrix products over blocks of points.  Selective
reduced integration (:class:`flexdyn.models.solid.elasticity.SelectiveKernel`)
is the sum of its two parts, each on its rule.  The linear theory keeps only
``K``.  The reduced force derives from the energy
``W = K eta eta / 2 + B eta^3 / 3 + T eta^4 / 4``.

Cost: the cubic tensor has ``P^2 = (N(N+1)/2)^2`` distinct entries and takes
``~ 6 n_points P^2`` flops to build; :data:`LARGEST` is the largest ``N`` for
which it is built.
"""

import numpy as np

from ...errors import SceneError

__all__ = ["ElasticTensors", "operators", "project", "LARGEST"]

#: Largest number of reduced coordinates for the cubic tensor (1830^2 doubles: 27 MB).
LARGEST = 60
_BLOCK = 2.0e7  #: doubles per quadrature block of the Q products


class ElasticTensors:
    """The reduced SVK force ``f = K eta + B eta eta + T eta eta eta`` and its tangent.

    ``B`` and ``T`` derive from the quartic energy ``W``, so they are symmetric in all their
    indices: only the entries with ``i <= j`` (rows) and ``k <= l`` (columns) are kept, and the
    tangent ``J = K + 2 B eta + 3 T eta eta`` is assembled as a symmetric matrix from
    ``P = N(N+1)/2`` rows; the force is ``f = (K + B eta + T eta eta) eta``.  For ``N = 30`` that
    is a 465 x 465 product per evaluation instead of ``N^4 = 810 000`` multiplications.

    Parameters
    ----------
    linear : (N, N) array
        ``K``.
    quadratic : (P, N) array
        ``B_ijk`` for the pairs ``i <= j`` (``numpy.triu_indices`` order) and every ``k``.
    cubic : (P, P) array
        ``T_ijkl`` for the pairs ``i <= j`` and ``k <= l``.
    """

    def __init__(self, linear, quadratic, cubic):
        n = linear.shape[0]
        self.linear, self.quadratic, self.cubic = linear, quadratic, cubic
        self._i, self._j = np.triu_indices(n)
        twice = np.where(self._i == self._j, 1.0, 2.0)  # multiplicity of eta_k eta_l, k <= l
        self._t = np.ascontiguousarray(cubic * twice)
        self._n = n
        self._triples = None

    @property
    def triples(self):
        """``T`` by its sorted index triples, (N, N(N+1)(N+2)/6): ``T eta eta eta = triples @ z`` with ``z`` the
        monomials ``eta_a eta_b eta_c``, ``a <= b <= c`` (``c`` fastest), each entry ``T_iabc`` times the number
        of distinct orderings of ``(a, b, c)``: the residual alone without the ``P x P`` product of ``T eta eta``
        (:mod:`flexdyn.models.reduced.kernels`; made at the first call)."""
        if self._triples is None:
            n = self._n
            a, b, c = np.indices((n, n, n)).reshape(3, -1)  # c fastest
            sorted_ = (a <= b) & (b <= c)
            a, b, c = a[sorted_], b[sorted_], c[sorted_]
            index = np.empty((n, n), dtype=int)
            index[self._i, self._j] = index[self._j, self._i] = np.arange(self._i.size)
            orderings = np.where((a < b) & (b < c), 6.0, np.where(a == c, 1.0, 3.0))
            entries = self.cubic[index[a, b][None, :], index[np.arange(n)[:, None], c[None, :]]]  # T_(ab)(ic)
            self._triples = np.ascontiguousarray(entries * orderings)
        return self._triples

    def _parts(self, eta):
        """``B eta`` and ``T eta eta`` as (N, N) symmetric matrices."""
        n, i, j = self._n, self._i, self._j
        b, t = np.empty((n, n)), np.empty((n, n))
        b[i, j] = b[j, i] = self.quadratic @ eta
        t[i, j] = t[j, i] = self._t @ (eta[i] * eta[j])
        return b, t

    def force(self, eta, tangent=True):
        """Force ``f(eta)`` (N) and, if asked, its tangent ``df/deta`` (dense)."""
        b, t = self._parts(eta)
        f = (self.linear + b + t) @ eta
        return f, (self.linear + 2.0 * b + 3.0 * t) if tangent else None

    def energy(self, eta):
        """Strain energy ``W(eta)`` (J)."""
        b, t = self._parts(eta)
        return float(eta @ (0.5 * self.linear + b / 3.0 + t / 4.0) @ eta)


def _parts(kernel):
    """``(gradients, weights, lam, mu)`` of each quadrature of a kernel."""
    return [(p.g, p.w, p.lam, p.mu) for p in getattr(kernel, "parts", (kernel,))]


_VOIGT = (np.array([0, 1, 2, 0, 0, 1]), np.array([0, 1, 2, 1, 2, 2]))  #: components of a symmetric 3x3
_DOUBLE = np.array([1.0, 1.0, 1.0, 2.0, 2.0, 2.0])  #: A : B = sum_v A_v B_v DOUBLE_v


def _stress(E, lam, mu):
    """``C : E`` in the Voigt components of ``E`` (..., 6), off-diagonals doubled for the product."""
    return (2 * mu * E + lam * E[..., :3].sum(axis=-1, keepdims=True) * (_DOUBLE <= 1)) * _DOUBLE


def project(kernel, fields):
    """The reduced tensors of an elastic kernel on the basis ``fields``.

    Only the pairs ``j <= k`` of ``Q_jk`` are formed, in the six components of a
    symmetric tensor, so the cubic tensor costs ``~ 6 n_points P^2`` flops (``P = N(N+1)/2``).

    Parameters
    ----------
    kernel : flexdyn.models.solid.elasticity.ElasticKernel or SelectiveKernel
    fields : (N, nnodes, 3) array
        The basis vectors as nodal displacement fields (m per unit coordinate).

    Returns
    -------
    ElasticTensors
    """
    n = fields.shape[0]
    if n > LARGEST:
        raise SceneError(f"{n} reduced coordinates: the cubic tensor is built up to {LARGEST} "
                         "(N^4 entries); take fewer modes", key="reduced.modes")
    I, J = np.triu_indices(n)
    pairs = I.size
    index = np.empty((n, n), dtype=int)
    index[I, J] = index[J, I] = np.arange(pairs)
    K, A, D = np.zeros((n, n)), np.zeros((n, pairs)), np.zeros((pairs, pairs))
    for g, w, lam, mu in _parts(kernel):
        H = np.einsum("jeai,egak->jegik", fields[:, kernel.nodes], g, optimize=True).reshape(n, -1, 3, 3)
        w = w.ravel()
        block = max(1, int(_BLOCK // (6 * pairs)))
        for s in range(0, w.size, block):
            Hs, ws = H[:, s:s + block], w[s:s + block, None]
            L = 0.5 * (Hs + np.swapaxes(Hs, -1, -2))[..., _VOIGT[0], _VOIGT[1]]  # (N, b, 6)
            CLw = ws * _stress(L, lam, mu)
            K += CLw.reshape(n, -1) @ L.reshape(n, -1).T
            if kernel.linear:
                continue
            HtH = np.einsum("pqai,pqab->pqib", Hs[I], Hs[J], optimize=True)
            Q = 0.5 * (HtH + np.swapaxes(HtH, -1, -2))[..., _VOIGT[0], _VOIGT[1]]  # (P, b, 6): Q_jk, j <= k
            Qf = Q.reshape(pairs, -1)
            A += CLw.reshape(n, -1) @ Qf.T  # A_i(jk) = int L_i : C : Q_jk
            D += (ws * _stress(Q, lam, mu)).reshape(pairs, -1) @ Qf.T  # D_(il)(jk) = int Q_il : C : Q_jk
    # the fully symmetric B_ijk = (A_i(jk) + A_j(ik) + A_k(ij))/2, T_ijkl = (D_(ij)(kl) + D_(ik)(jl) + D_(il)(jk))/6
    k = np.arange(n)
    B = 0.5 * (A[I[:, None], index[J][:, k]] + A[J[:, None], index[I][:, k]] + A[:, index[I, J]].T)
    Ic, Jc, Kc, Lc = I[:, None], J[:, None], I[None, :], J[None, :]
    T = (D + D[index[Ic, Kc], index[Jc, Lc]] + D[index[Ic, Lc], index[Jc, Kc]]) / 6.0
    return ElasticTensors(K, B, T)


def operators(solid, Phi):
    """``(G, h, b, load)``, the constant reduced inertia operators of :mod:`flexdyn.models.reduced.model` for the
    basis ``Phi`` (free coordinates, (ndof, N)): ``G_cd = X_c^T M_s X_d``, ``h_cd = X_c^T m1[:, d]``,
    ``b_c = X_c^T m0`` and the projected follower load ``load = Phi^T Q``, with ``X_c`` the basis's component-``c``
    nodal fields, ``M_s`` the solid's scalar mass and ``m0, m1`` its moments."""
    X = np.stack([solid.field(Phi[:, j]) for j in range(Phi.shape[1])], axis=-1)  # (nnodes, 3, N)
    MX = np.stack([solid.scalar_mass @ X[:, c] for c in range(3)])  # (3, nnodes, N)
    G = np.einsum("ncj,dnk->cdjk", X, MX)
    h = np.einsum("ncj,nd->cdj", X, solid.m1)
    b = np.einsum("ncj,n->cj", X, solid.m0)
    load = np.einsum("ncj,nc->j", X, solid.load)
    return G, h, b, load
