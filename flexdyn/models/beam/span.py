"""Assumed deflection forms along the span of a beam (Eqs. 62-63).

Each field of the beam, axial ``u``, bending ``v_b`` and shear ``v_s``, is a sum
of assumed deflection forms ``phi_j(s)`` times generalized coordinates.  Two
refinable families are offered; each checks the other:

``FiniteElementSpan``
    Finite elements along the span on scikit-fem line elements: cubic Hermite
    (``ElementLineHermite``) for the C1 bending field ``v_b``, quadratic
    Lagrange (``ElementLineP2``) for ``v_s`` and Lagrange of degree
    ``axial_degree`` (``ElementLinePp``, default 4) for ``u``.
``ModalSpan``
    Global polynomial modes: Legendre polynomials on the whole span, reduced to
    the subspace that satisfies the supports and orthonormalised in L2.  A free
    end keeps every derivative free, so the axial field can carry the strain
    ``u' = -v'^2/2`` of foreshortening there.

Both give the values and derivatives of every form at one shared set of
quadrature points ``s`` with weights ``w`` (the model integrates with those),
and at arbitrary points (probes).
"""

import numpy as np
from scipy.linalg import null_space
from skfem import Basis, ElementLineHermite, ElementLineP2, ElementLinePp, MeshLine

__all__ = ["FIELDS", "support_constraints", "FiniteElementSpan", "ModalSpan"]

#: Fields and the highest derivative the model needs of each.
FIELDS = {"u": 1, "vb": 2, "vs": 1}


def support_constraints(root, tip, length):
    """Essential conditions ``(field, s, derivative)`` for the end supports.

    ``clamped`` fixes ``u``, ``v_b``, ``v_b'`` (section rotation) and ``v_s``;
    ``pinned`` fixes ``u``, ``v_b`` and ``v_s`` (both translations, Example 2);
    ``free`` fixes nothing.  Fixing ``v_b`` and ``v_s`` separately (not only
    their sum ``v``) removes the split ``(c, -c)`` that carries neither energy
    nor mass.
    """
    fixed = {
        "clamped": [("u", 0), ("vb", 0), ("vb", 1), ("vs", 0)],
        "pinned": [("u", 0), ("vb", 0), ("vs", 0)],
        "free": [],
    }
    out = []
    for kind, s in ((root, 0.0), (tip, length)):
        out += [(field, s, k) for field, k in fixed[kind]]
    return out


class _Span:
    """Shared part: quadrature matrices per field, with ``n`` free coordinates."""

    def __init__(self, length, fields):
        self.length = float(length)
        self.fields = tuple(fields)
        self.n = {}  # free coordinates per field
        self.at_quadrature = {}  # (field, derivative) -> (nq, n_field) matrix

    def project(self, field, values):
        """L2 projection of values given at the quadrature points onto a field."""
        N = self.at_quadrature[field, 0]
        gram = N.T @ (self.w[:, None] * N)
        return np.linalg.solve(gram, N.T @ (self.w * values))


class FiniteElementSpan(_Span):
    """Finite elements along the span (scikit-fem ``MeshLine``).

    Parameters
    ----------
    length : float
        Span (m).
    elements : int
        Number of equal elements.
    constraints : list of (field, s, derivative)
        Essential conditions, from :func:`support_constraints`.
    fields : iterable of str
        Which of ``u``, ``vb``, ``vs`` to build.
    intorder : int
        Exactness order of the Gauss rule per element (default 8: 5 points).
    axial_degree : int
        Polynomial degree of the axial field.  The membrane strain
        ``u' + v'^2/2`` must be able to vanish when the beam bends without
        stretching; with Hermite ``v`` (``v'^2`` quartic per element) a quadratic
        ``u`` cannot follow and the beam locks: on Example 1 the peak tip
        deflection is off by 1.3e-2 m (P2) against 1.3e-4 m (P4) with 4 elements,
        and by 1.4e-3 m against 1.3e-5 m with 8.
    """

    def __init__(self, length, elements, constraints, fields=("u", "vb", "vs"), intorder=8, axial_degree=4):
        super().__init__(length, fields)
        mesh = MeshLine(np.linspace(0.0, self.length, int(elements) + 1))
        self.elements = int(elements)
        self._bases = {}
        self._free = {}
        for field in self.fields:
            element = {"u": ElementLinePp(axial_degree), "vb": ElementLineHermite(), "vs": ElementLineP2()}[field]
            basis = Basis(mesh, element, intorder=intorder)
            fixed = []
            for f, s, k in constraints:
                if f == field:
                    dofs = basis.get_dofs(lambda x, s=s: np.isclose(x[0], s)).nodal
                    fixed.append(dofs["u_x" if k == 1 else "u"])
            fixed = np.concatenate(fixed) if fixed else np.zeros(0, dtype=int)
            self._free[field] = np.setdiff1d(np.arange(basis.N), fixed)
            self._bases[field] = basis
            self.n[field] = self._free[field].size
            for k in range(FIELDS[field] + 1):
                self.at_quadrature[field, k] = self._quadrature_matrix(basis, k)[:, self._free[field]]
        self.s = basis.mapping.F(basis.X)[0].ravel()
        self.w = basis.dx.ravel()

    @staticmethod
    def _quadrature_matrix(basis, derivative):
        """Dense (n_elements * n_points, N) matrix of a derivative at the Gauss points."""
        nel, nqp = basis.dx.shape
        out = np.zeros((nel * nqp, basis.N))
        rows = np.arange(nel * nqp).reshape(nel, nqp)
        for i, (field,) in enumerate(basis.basis):
            if derivative == 0:
                values = np.asarray(field)
            elif derivative == 1:
                values = field.grad[0]
            else:
                values = field.hess[0, 0]
            np.add.at(out, (rows, basis.element_dofs[i][:, None]), values)
        return out

    def evaluate(self, field, s, derivative=0):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        h = self.length / self.elements
        element = np.clip(np.floor(s / h).astype(int), 0, self.elements - 1)
        local = np.clip(s / h - element, 0.0, 1.0)  # reference coordinate in [0, 1]
        basis = self._bases[field]
        at_points = Basis(basis.mesh, basis.elem, quadrature=(local[None, :], np.ones(s.size)))
        full = self._quadrature_matrix(at_points, derivative)
        return full[element * s.size + np.arange(s.size)][:, self._free[field]]


class ModalSpan(_Span):
    """Global polynomial modes on the whole span.

    Each field gets ``modes`` forms: the Legendre polynomials of degree up to
    ``modes + c - 1`` (``c`` the number of the field's essential conditions)
    reduced to the null space of those conditions and orthonormalised in
    ``L2(0, L)``.

    Parameters
    ----------
    length : float
        Span (m).
    modes : int
        Forms per field.
    constraints : list of (field, s, derivative)
        Essential conditions, from :func:`support_constraints`.
    fields : iterable of str
        Which of ``u``, ``vb``, ``vs`` to build.
    points : int, optional
        Gauss points on the span; default ``2 * modes + 8``, exact for the
        Green-strain tangent.
    """

    def __init__(self, length, modes, constraints, fields=("u", "vb", "vs"), points=None):
        super().__init__(length, fields)
        self.modes = int(modes)
        points = points or 2 * self.modes + 8
        xi, wxi = np.polynomial.legendre.leggauss(points)
        self.s = (xi + 1.0) * self.length / 2
        self.w = wxi * self.length / 2
        self._coefficients = {}
        for field in self.fields:
            conditions = [(s, k) for f, s, k in constraints if f == field]
            degree = self.modes + len(conditions) - 1
            C = np.array([self._legendre(np.array([s]), k, degree)[0] for s, k in conditions])
            Z = null_space(C) if conditions else np.eye(degree + 1)
            gram = Z.T @ np.diag(self.length / (2 * np.arange(degree + 1) + 1)) @ Z
            Z = Z @ np.linalg.inv(np.linalg.cholesky(gram)).T
            self._coefficients[field] = Z
            self.n[field] = Z.shape[1]
            for k in range(FIELDS[field] + 1):
                self.at_quadrature[field, k] = self.evaluate(field, self.s, k)

    def _legendre(self, s, derivative, degree):
        """Matrix of the ``derivative`` of Legendre polynomials 0..degree in ``s``."""
        xi = 2.0 * np.asarray(s, dtype=float) / self.length - 1.0
        V = np.polynomial.legendre.legvander(xi, degree)
        if derivative == 0:
            return V
        D = np.polynomial.legendre.legder(np.eye(degree + 1), derivative)
        D = np.vstack([D, np.zeros((derivative, degree + 1))])
        return V @ D * (2.0 / self.length) ** derivative

    def evaluate(self, field, s, derivative=0):
        Z = self._coefficients[field]
        return self._legendre(np.atleast_1d(s), derivative, Z.shape[0] - 1) @ Z
