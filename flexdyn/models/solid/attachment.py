"""Where a joint sits on a solid: a material point or a named boundary's section, moving and turning with the
deformation there (:class:`flexdyn.models.protocol.Attachment`, on the nodal displacements ``U``).

At a material point ``x`` the attachment moves with the displacement ``u(x) = sum_a N_a(x) U_a`` and turns
by the infinitesimal rotation of the field there, ``theta = curl u / 2``.  On a named boundary (a face
``S`` of area ``A``, centroid ``c``) it is the face's least-squares rigid motion: the mean displacement
``int u dA / A`` at the centroid, and ``theta = J^-1 int (x - c) x u dA`` with ``J = int (|r|^2 1 - r r^T) dA``,
``r = x - c`` (the rotation that minimizes ``int |u - u_bar - theta x r|^2 dA``).  Both are linear in ``U``:
the rows ``N`` and ``G`` (3, 3 nodes), node-major like the solid's coordinates.
"""

import numpy as np
from skfem import FacetBasis, LinearForm

from ...errors import SceneError

__all__ = ["point_rows", "boundary_rows"]

#: The Levi-Civita symbol: ``(a x b)_i = EPS[i, j, k] a_j b_k``.
EPS = np.zeros((3, 3, 3))
EPS[0, 1, 2] = EPS[1, 2, 0] = EPS[2, 0, 1] = 1.0
EPS[0, 2, 1] = EPS[2, 1, 0] = EPS[1, 0, 2] = -1.0


def point_rows(basis, x, source=None, key=None):
    """``(N, G)`` at the material point ``x`` (3,): the interpolation of the displacement and of its curl
    over two, each (3, 3 nodes); a SceneError naming ``source`` and ``key`` when ``x`` is outside the mesh."""
    x = np.asarray(x, dtype=float).reshape(3, 1)
    try:
        cells = basis.mesh.element_finder(mapping=basis.mapping)(*x)
    except (ValueError, IndexError) as exc:  # scikit-fem's finder: not in any element
        raise SceneError(f"the point {x.ravel().tolist()} lies outside the solid's mesh ({exc})", source=source,
                         key=key) from None
    local = basis.mapping.invF(x[:, :, None], tind=cells)
    nodes = basis.element_dofs[:, cells[0]]
    N, G = np.zeros((3, 3 * basis.N)), np.zeros((3, 3 * basis.N))
    for k, node in enumerate(nodes):
        phi = basis.elem.gbasis(basis.mapping, local, k, tind=cells)[0]
        value, grad = float(np.asarray(phi).ravel()[0]), np.asarray(phi.grad).reshape(3)
        N[:, 3 * node:3 * node + 3] += value * np.eye(3)
        # theta_i = eps_ijk d_j u_k / 2
        G[:, 3 * node:3 * node + 3] += 0.5 * np.einsum("ijk,j->ik", EPS, grad)
    return N, G


def boundary_rows(basis, facets, order=2):
    """``(c, N, G)`` of the face ``facets`` (a named boundary's facet indices): its centroid (m) and the rows
    of its mean displacement and of its least-squares rotation, each (3, 3 nodes)."""
    fb = FacetBasis(basis.mesh, basis.elem, facets=facets, intorder=order)
    area = LinearForm(lambda v, w: v).assemble(fb)  # int N_a dA
    first = np.column_stack([LinearForm(lambda v, w, i=i: w.x[i] * v).assemble(fb) for i in range(3)])
    A = area.sum()
    c = first.sum(axis=0) / A
    w = fb.dx.ravel()
    r = np.asarray(fb.global_coordinates()).reshape(3, -1).T - c
    J = np.einsum("q,qi,qi->", w, r, r) * np.eye(3) - r.T @ (r * w[:, None])
    moments = first - np.outer(area, c)  # int (x - c) N_a dA, (nodes, 3)
    cross = np.einsum("ijk,aj->iak", EPS, moments).reshape(3, -1)  # int r x u dA on U, node-major
    N = np.kron(area, np.eye(3)) / A
    return c, N, np.linalg.solve(J, cross)
