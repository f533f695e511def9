"""Coarse spaces of a solid's displacements, as prolongations to its free coordinates.

The coarse level of :class:`flexdyn.solvers.linear.TwoLevel`, two kinds:

``linear``
    the linear Lagrange space on the same mesh (Hex1 on hexahedra, Tet1 on
    tetrahedra), contained in the quadratic one (Hex2, HexS2, Tet2): a linear
    field is carried over exactly by interpolating it at the quadratic
    element's nodes (p-multigrid);
``sections``
    piecewise polynomials on the slabs of nodes across a slender body's axis
    (:func:`section_prolongation`): a beam's motions at full resolution along it.
"""

import numpy as np
import scipy.sparse as sp
from skfem import ElementHex1, ElementTetP1, MeshHex
from skfem.assembly import Dofs

__all__ = ["linear_prolongation", "section_prolongation"]


def _scalar(mesh, basis):
    """(fine nodes, vertices) matrix: each linear hat function's values at the fine nodes, and for each
    vertex the fine node that sits on it."""
    coarse = ElementHex1() if isinstance(mesh, MeshHex) else ElementTetP1()
    fine = basis.elem
    reference = fine.doflocs.T  # (dim, fine local nodes): Lagrange nodes of the reference element
    local = np.array([coarse.lbasis(reference, i)[0] for i in range(coarse.doflocs.shape[0])]).T
    coarse_dofs = Dofs(mesh, coarse).element_dofs  # (coarse local, elements): the vertices
    rows = np.broadcast_to(basis.element_dofs[:, None, :], (*local.shape, mesh.nelements))
    cols = np.broadcast_to(coarse_dofs[None, :, :], (*local.shape, mesh.nelements))
    values = np.broadcast_to(local[:, :, None], rows.shape)
    keep = np.abs(values) > 1e-12
    keys, first = np.unique(rows[keep].astype(np.int64) * mesh.nvertices + cols[keep], return_index=True)
    P = sp.csr_matrix((values[keep][first], (keys // mesh.nvertices, keys % mesh.nvertices)),
                      shape=(basis.N, mesh.nvertices))
    on_vertex = P.tocoo()
    at = np.abs(on_vertex.data - 1.0) < 1e-12
    vertex_node = np.empty(mesh.nvertices, dtype=np.int64)
    vertex_node[on_vertex.col[at]] = on_vertex.row[at]
    return P, vertex_node


def linear_prolongation(mesh, basis, free):
    """The linear space's displacements on the free coordinates (node-major: ``3 node + component``).

    Parameters
    ----------
    mesh : skfem.Mesh
    basis : skfem.Basis
        The solid's quadratic Lagrange basis on ``mesh``.
    free : ndarray of int
        The free coordinates of ``basis``'s displacement field.

    Returns
    -------
    scipy.sparse.csr_matrix (free.size, m)
        Its columns: the linear hat functions times the unit vectors whose coordinate at their vertex
        is free (a support holds the coarse space as it holds the fine one).
    """
    P, vertex_node = _scalar(mesh, basis)
    vector = sp.kron(P, sp.identity(3), format="csr")
    is_free = np.zeros(3 * basis.N, dtype=bool)
    is_free[free] = True
    columns = np.flatnonzero(is_free[(3 * vertex_node[:, None] + np.arange(3)).ravel()])
    return vector[free][:, columns].tocsr()


def _slabs(X, nodes):
    """Each node's slab and its coordinates in the section, scaled to the section's size.

    The slabs are the node planes across the body's longest principal axis: the nodes'
    coordinates along it, split where consecutive ones differ by more than a thousandth of the
    shortest element's extent along it (a structured or swept mesh, graded or not, has one slab a
    plane).  Where that leaves fewer than four nodes a slab (an unstructured mesh), the slabs are
    bins of half the elements' median extent along the axis instead.
    """
    centred = X - X.mean(axis=0)
    axes = np.linalg.svd(centred, full_matrices=False)[2]  # rows: principal axes, longest first
    s, section = centred @ axes[0], centred @ axes[1:].T
    extent = np.ptp(s[nodes], axis=0)
    order = np.argsort(s)
    slab = np.empty(s.size, dtype=np.int64)
    slab[order] = np.cumsum(np.r_[0, np.diff(s[order]) > 1e-3 * extent.min()])
    if slab.max() + 1 > s.size / 4:
        slab = np.floor((s - s.min()) / (0.5 * np.median(extent)) + 0.5).astype(np.int64)
    return slab, section / np.ptp(section, axis=0).max()


def section_prolongation(X, element_nodes, free, degree=3):
    """Piecewise-polynomial sections: on each slab of nodes across the body's longest axis, each
    displacement component a polynomial of total ``degree`` in the section coordinates.

    The coarse space of :class:`flexdyn.solvers.linear.TwoLevel` on slender bodies: it holds every
    beam-like motion (each section's rigid motion, degree 1 and up; its stretching and bending,
    degree 2; the cubic part of its warping, degree 3) at the resolution of the node planes along
    the axis, which is where Jacobi smoothing does not reach on elements long along the axis.

    Parameters
    ----------
    X : ndarray (nodes, 3)
        Node positions.
    element_nodes : ndarray (nodes per element, elements)
        The elements' nodes (their extent along the axis sets the slabs' width).
    free : ndarray of int
        The free coordinates (node-major: ``3 node + component``).
    degree : int

    Returns
    -------
    scipy.sparse.csr_matrix (free.size, m)
        Orthonormal columns, each on one slab and one component.
    """
    node, component = np.divmod(free, 3)
    slab, section = _slabs(X, element_nodes)
    u, v = section[node].T
    monomials = np.column_stack([u ** i * v ** (k - i) for k in range(degree + 1) for i in range(k + 1)])
    group = slab[node] * 3 + component
    order = np.argsort(group, kind="stable")
    starts = np.flatnonzero(np.r_[True, np.diff(group[order]) != 0, True])
    rows, cols, values, m = [], [], [], 0
    for first, last in zip(starts[:-1], starts[1:]):
        members = order[first:last]
        q, r = np.linalg.qr(monomials[members])
        rank = np.abs(np.diag(r)) > 1e-10 * np.abs(r).max()
        q = q[:, rank]
        rows.append(np.repeat(members, q.shape[1]))
        cols.append(np.tile(m + np.arange(q.shape[1]), members.size))
        values.append(q.ravel())
        m += q.shape[1]
    return sp.csr_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(free.size, m))
