"""Lagrange line elements of degree p on Gauss-Lobatto-Legendre nodes, and Gauss quadrature.

Every field of the 3D beam (the reference line, the displacement, the rotation increment and its
speeds) is interpolated by the same elements: degree ``p`` Lagrange polynomials whose nodes are
the ``p + 1`` Gauss-Lobatto-Legendre points of the element (the nodes of BeamDyn's Legendre
spectral elements, Wang et al. 2017), so that high degrees stay well conditioned.  The element
integrals are taken with ``n`` Gauss-Legendre points: ``n = p`` (reduced, the default) leaves the
shear strain free of locking; ``n = p + 1`` integrates the mass exactly.
"""

import numpy as np

__all__ = ["lobatto_points", "lagrange", "LineElements"]


def lobatto_points(p):
    """The ``p + 1`` Gauss-Lobatto-Legendre points on [-1, 1], ascending: the ends and the roots of P_p'."""
    inner = np.polynomial.legendre.Legendre.basis(p).deriv().roots() if p > 1 else np.array([])
    return np.concatenate([[-1.0], np.sort(inner.real), [1.0]])


def lagrange(nodes, x):
    """Values and first derivatives ``(N, dN)`` of the Lagrange polynomials on ``nodes`` at ``x``:
    two (len(x), len(nodes)) arrays."""
    nodes, x = np.asarray(nodes, float), np.atleast_1d(np.asarray(x, float))
    k = nodes.size
    N, dN = np.ones((x.size, k)), np.zeros((x.size, k))
    for j in range(k):
        others = np.delete(nodes, j)
        denominator = np.prod(nodes[j] - others)
        factors = x[:, None] - others[None, :]  # (nx, k-1)
        N[:, j] = np.prod(factors, axis=1) / denominator
        for m in range(k - 1):
            dN[:, j] += np.prod(np.delete(factors, m, axis=1), axis=1) / denominator
    return N, dN


class LineElements:
    """``count`` elements of degree ``degree`` splitting the arc length ``[0, length]`` evenly.

    Attributes
    ----------
    s_nodes : (count degree + 1,) array
        Arc lengths of the nodes (m); element ``e`` has the nodes ``e degree .. (e + 1) degree``.
    connectivity : (count, degree + 1) int array
    s_quadrature, weights : (count, n) arrays
        Quadrature points (m) and weights (m, the Jacobian included).
    N, dN : (n, degree + 1) arrays
        Shape functions at the quadrature points and their derivatives along the arc (1/m).
    """

    def __init__(self, length, count, degree, points=None):
        if degree < 1 or count < 1:
            raise ValueError(f"need at least one element of degree >= 1, got {count} of degree {degree}")
        self.length, self.count, self.degree = float(length), int(count), int(degree)
        self.points = int(points or degree)
        self.xi = lobatto_points(degree)
        h = self.length / count
        starts = h * np.arange(count)
        self.s_nodes = np.concatenate([starts[:, None] + 0.5 * h * (self.xi[:-1] + 1.0), [[self.length]]],
                                      axis=None)
        self.connectivity = degree * np.arange(count)[:, None] + np.arange(degree + 1)
        g, w = np.polynomial.legendre.leggauss(self.points)
        self.s_quadrature = starts[:, None] + 0.5 * h * (g + 1.0)
        self.weights = np.broadcast_to(0.5 * h * w, (count, self.points)).copy()
        self.N, dN = lagrange(self.xi, g)
        self.dN = dN * (2.0 / h)

    @property
    def nodes(self):
        """Number of nodes."""
        return self.s_nodes.size

    def at(self, s):
        """``(element, N, dN)`` of arc lengths ``s`` (m): each point's element and its shape functions
        (len(s), degree + 1) and their arc-length derivatives there."""
        s = np.atleast_1d(np.asarray(s, float)).ravel()
        h = self.length / self.count
        element = np.clip((s // h).astype(int), 0, self.count - 1)
        xi = 2.0 * (s - element * h) / h - 1.0
        N, dN = np.zeros((s.size, self.degree + 1)), np.zeros((s.size, self.degree + 1))
        for i, x in enumerate(xi):
            n, dn = lagrange(self.xi, [x])
            N[i], dN[i] = n[0], dn[0] * (2.0 / h)
        return element, N, dN
