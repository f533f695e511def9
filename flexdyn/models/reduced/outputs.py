"""The full-field outputs of a reduced run over blocks of states, exact and at the cost of their arithmetic.

A reduced run reports two quantities of the expanded field ``u = Phi eta`` at
every step: the largest nodal displacement and the solid's peak stress.  Both
are maxima over the whole mesh; evaluated node by node at every step they cost
more than the reduced steps themselves.  Here they are computed for many
states at once and exactly (the same maximum as the full field's, to
round-off), not on a sample of nodes or steps:

- :class:`LargestDisplacement` bounds groups of nearby nodes.  With ``X_i`` the
  3 x N block of node ``i`` in the basis and ``r`` the representative node of
  its group, ``|X_i eta| <= |X_r eta| + sum_j rho_j |eta_j|``, ``rho_j = max_i
  |X_ij - X_rj|`` over the group (column ``j``: basis vector ``j`` at the node);
  a group whose bound does not exceed the largest value found is skipped without
  evaluating its nodes.  On a body that moves nearly rigidly over short distances
  (a beam's sections, a blade's chords) the vectors that carry the displacement
  change little within a group, and a step evaluates the representatives and a
  few groups.
- :class:`PeakStress` is :meth:`flexdyn.models.solid.SolidModel.peak_stress` for
  a block of states: the displacement gradients at the quadrature points are one
  product ``G eta`` of precomputed gradients of the basis (``G`` (9 points, N)),
  the Cauchy stresses and their von Mises values a compiled loop over the points
  (:func:`flexdyn.models.reduced.kernels.stresses`, the solid's formulas), and the
  L2 nodal recovery ``P sigma`` is linear: with ``P`` kept dense (small meshes)
  a bound from a few recovered states (:meth:`PeakStress._bounds`) leaves out the
  states that cannot hold the block's largest value, else every state is recovered
  by the solid's sparse solve.
"""

import numpy as np

from . import kernels
from ..solid.elasticity import pk2_stress, von_mises

__all__ = ["LargestDisplacement", "PeakStress", "node_groups"]

#: Doubles of the displacement gradients of the states evaluated at once by :class:`PeakStress`.
CHUNK = 1 << 22
#: Entries of the nodal recovery operator ``P`` (nnodes x quadrature points) that :class:`PeakStress`
#: keeps as a dense matrix (8 bytes each).
DENSE = 1 << 22
#: Unit columns of the quadrature points recovered a solve when :class:`PeakStress` forms ``P`` (one solve
#: of up to 2048 columns takes a third to half the time of nine columns a solve on Example 1's meshes).
RECOVERY = 2048
#: Stress fields of a block recovered exactly to bound the others (:meth:`PeakStress._bounds`).
SAMPLES = 16
#: At most this share of a block's fields are sampled (:meth:`PeakStress._bounds`).
SAMPLED = 1 / 16
#: States recovered at once once their bounds are sorted (:meth:`PeakStress.largest`).
BATCH = 8
#: The 6 components ``xx, yy, zz, yz, xz, xy`` of a symmetric 3 x 3 tensor in its row-major 9.
SYMMETRIC = [0, 4, 8, 5, 2, 1]
#: Relative margin on the bounds of :class:`LargestDisplacement` and :class:`PeakStress`: a group or a state is
#: skipped only when its bound is below the largest value found by more than the round-off of the two.
MARGIN = 1e-9


def node_groups(positions, size):
    """Groups of at most ``size`` nodes near one another: recursive halving at the median of the longest
    extent.  Returns ``(order, starts)``: group ``g`` is ``order[starts[g]:starts[g + 1]]``."""
    groups, done = [np.arange(len(positions))], []
    while groups:
        nodes = groups.pop()
        if nodes.size <= size:
            done.append(nodes)
            continue
        x = positions[nodes]
        axis = int(np.argmax(x.max(axis=0) - x.min(axis=0)))
        half = np.argsort(x[:, axis], kind="stable")
        groups += [nodes[half[:nodes.size // 2]], nodes[half[nodes.size // 2:]]]
    return np.concatenate(done), np.cumsum([0] + [g.size for g in done])


class LargestDisplacement:
    """The largest nodal displacement ``max_i |X_i eta|`` of the expanded field, for many states at once.

    Parameters
    ----------
    fields : (nnodes, 3, N) array
        The basis vectors as nodal fields.
    positions : (nnodes, 3) array
        Undeformed node positions (m): which nodes are grouped.
    size : int, optional
        Nodes per group; default ``sqrt(nnodes)``, which balances the representatives' cost
        against the members' of the few groups evaluated.
    """

    def __init__(self, fields, positions, size=None):
        nnodes = fields.shape[0]
        size = size or max(1, int(np.sqrt(nnodes)))
        order, starts = node_groups(positions, size)
        X = np.ascontiguousarray(fields[order])
        representatives = np.empty(starts.size - 1, dtype=np.int64)
        radii = np.empty((starts.size - 1, X.shape[2]))  # rho_j of each group
        for g in range(starts.size - 1):  # the member nearest the group's centre represents it
            members = slice(starts[g], starts[g + 1])
            x = positions[order[members]]
            r = starts[g] + int(np.argmin(((x - x.mean(axis=0)) ** 2).sum(axis=1)))
            representatives[g] = r
            radii[g] = np.linalg.norm(X[members] - X[r], axis=1).max(axis=0)
        self.fields, self.starts, self.representatives = X, starts.astype(np.int64), representatives
        self.radii = radii * (1.0 + MARGIN)

    def __call__(self, Q):
        """The largest nodal ``|u|`` (m) of each row of ``Q`` (m, N), shape (m,)."""
        Q = np.ascontiguousarray(Q, dtype=float)
        out = np.empty(len(Q))
        if kernels.largest_in_groups is None:
            for k, q in enumerate(Q):
                U = self.fields @ q
                out[k] = np.sqrt(np.einsum("ij,ij->i", U, U).max())
            return out
        kernels.largest_in_groups(Q, self.fields, self.starts, self.representatives, self.radii, out)
        return out


def _unit_columns(n, columns):
    """The columns ``columns`` of the n x n identity."""
    out = np.zeros((n, len(columns)))
    out[columns, np.arange(len(columns))] = 1.0
    return out


class PeakStress:
    """:meth:`flexdyn.models.solid.SolidModel.peak_stress` of the expanded field for many states at once.

    Parameters
    ----------
    solid : flexdyn.models.solid.SolidModel
        The full model: its kernel's strain, its Lame constants, its Cauchy stress, its L2 recovery
        and its positions.
    gradients : (nel, nqp, 3, 3, N) array
        The displacement gradients of the basis vectors at the solid's quadrature points.

    Notes
    -----
    The stresses are kept as their 6 components ``xx, yy, zz, yz, xz, xy``.  The recovery is linear,
    ``P sigma`` with ``P = M^-1 B`` the solid's L2 projection; when ``P`` is small enough to keep (at
    most :data:`DENSE` entries) it is a dense product and the states are bounded before they are
    recovered, else the solid's sparse solve for each state.
    """

    def __init__(self, solid, gradients):
        self.solid = solid
        self.shape = gradients.shape[:2]
        self.points = int(self.shape[0]) * int(self.shape[1])
        self.gradients = np.ascontiguousarray(gradients.reshape(-1, gradients.shape[-1]))  # (points x 9, N)
        self.chunk = max(1, CHUNK // self.gradients.shape[0])
        self.positions = np.concatenate([solid.X, solid._qp_positions.reshape(-1, 3)])  # nodes, then points
        self.recovery = None
        if int(solid.nodes) * self.points <= DENSE:  # P, column block by column block of the identity
            self.recovery = np.ascontiguousarray(np.hstack([  # RECOVERY columns a solve: 2-3x faster than 9
                solid.recovered(_unit_columns(self.points, cols).reshape(*self.shape, -1))
                for cols in np.array_split(np.arange(self.points), -(-self.points // RECOVERY))]))
            self.norm = np.abs(self.recovery).sum(axis=1).max() * (1.0 + MARGIN)  # ||P||_inf

    def _qp_stresses(self, Q):
        """Cauchy stresses (m, points, 6) and their von Mises values (m, points) of the rows of ``Q``."""
        m = len(Q)
        H = np.ascontiguousarray(np.asarray(Q, dtype=float) @ self.gradients.T).reshape(m * self.points, 9)
        solid = self.solid
        if kernels.stresses is None:
            H = H.reshape(-1, 3, 3)
            sigma = solid.cauchy_stress(H, pk2_stress(solid.kernel.strain(H), *solid.lame))
            return sigma.reshape(-1, 9)[:, SYMMETRIC].reshape(m, self.points, 6), von_mises(sigma).reshape(m, self.points)
        sigma, vm = np.empty((len(H), 6)), np.empty(len(H))
        kernels.stresses(H, *solid.lame, solid.strain == "linear", sigma, vm)
        return sigma.reshape(m, self.points, 6), vm.reshape(m, self.points)

    def _nodal(self, sigma):
        """Recovered nodal von Mises values (m, nnodes) of quadrature-point stresses ``sigma`` (m, points, 6)."""
        m = len(sigma)
        values = np.moveaxis(sigma, 0, 1).reshape(self.points, m * 6)
        if self.recovery is not None:
            nodal = self.recovery @ values
        else:  # a state a solve: SuperLU's many-column solve is slow
            nodal = np.hstack([self.solid.recovered(values[:, 6 * k:6 * k + 6].reshape(*self.shape, 6))
                               for k in range(m)])
        return _von_mises(nodal.reshape(-1, m, 6)).T

    def largest(self, Q, above):
        """``(k, value, position)`` of the first row of ``Q`` (m, N) whose peak stress (Pa) is the largest of
        the rows, if that exceeds ``above``; else None.  ``position``: undeformed, body frame (m), a node's
        when the recovered nodal value is at least the quadrature points' (as the solid chooses).

        With the dense recovery only the rows whose bound (:meth:`_bounds`) reaches the largest value
        found are recovered, in the order of their bounds."""
        Q = np.asarray(Q, dtype=float)
        best = [above, None, None]  # value, row, index into self.positions
        for i in range(0, len(Q), self.chunk):
            sigma, at_qp = self._qp_stresses(Q[i:i + self.chunk])
            points = at_qp.argmax(axis=1)
            at_qp = at_qp[np.arange(len(points)), points]
            bounded = self.recovery is not None and len(sigma) > BATCH  # else recovering them all is as cheap
            bounds = np.maximum(self._bounds(sigma), at_qp) if bounded else np.full(len(points), np.inf)
            order = np.argsort(-bounds, kind="stable")
            for j in range(0, len(order), BATCH):
                rows = np.sort(order[j:j + BATCH])
                if bounds[order[j]] < best[0]:
                    break
                at_nodes = self._nodal(sigma[rows])
                nodes = at_nodes.argmax(axis=1)
                for row, node, value in zip(rows, nodes, at_nodes[np.arange(len(rows)), nodes]):
                    on_node = value >= at_qp[row]
                    value = value if on_node else at_qp[row]
                    if value > best[0] or (value == best[0] and best[1] is not None and i + row < best[1]):
                        best = [float(value), i + int(row), int(node) if on_node else self.solid.nodes + int(points[row])]
        if best[1] is None:
            return None
        return best[1], best[0], self.positions[best[2]].copy()

    def _bounds(self, sigma):
        """Upper bounds (m,) of the largest recovered nodal von Mises value of each of the stress fields
        ``sigma`` (m, points, 6), from a few of them recovered exactly.

        With ``Psi`` an orthonormal basis of some of the fields (:data:`SAMPLES`, evenly spaced), each
        field is ``Psi c + r``; its recovery ``(P Psi) c + P r``, and the von Mises value being a
        seminorm, at every node ``vm(P sigma) <= vm((P Psi) c) + ||P||_inf max_p vm(r_p)``.  The sampled
        fields have ``r = 0``; the others a small ``r`` when the fields change smoothly from row to row."""
        m = len(sigma)
        flat = sigma.reshape(m, -1)
        samples = np.unique(np.linspace(0, m - 1, min(SAMPLES, max(1, int(m * SAMPLED)))).astype(int))
        Psi = np.linalg.qr(flat[samples].T)[0]  # (points x 6, r)
        r = Psi.shape[1]
        c = flat @ Psi
        rest = _von_mises((flat - c @ Psi.T).reshape(m, self.points, 6)).max(axis=1)
        by_point = np.moveaxis(Psi.reshape(self.points, 6, r), 2, 1).reshape(self.points, r * 6)
        recovered = np.moveaxis((self.recovery @ by_point).reshape(-1, r, 6), 1, 0).reshape(r, -1)  # P Psi, by column
        linear = (c @ recovered).reshape(m, -1, 6)
        return (_von_mises(linear).max(axis=1) + self.norm * rest) * (1.0 + MARGIN)

    def __call__(self, q):
        """``(value, position)`` of one state, :meth:`SolidModel.peak_stress`'s result."""
        return self.largest(np.asarray(q, dtype=float)[None], -np.inf)[1:]


def _von_mises(s):
    """:func:`flexdyn.models.solid.elasticity.von_mises` of stresses given by their 6 components (..., 6)."""
    if kernels.von_mises is None:
        dev = s[..., :3] - s[..., :3].mean(axis=-1, keepdims=True)
        return np.sqrt(1.5 * ((dev * dev).sum(axis=-1) + 2.0 * (s[..., 3:] ** 2).sum(axis=-1)))
    out = np.empty(s.shape[:-1])
    kernels.von_mises(np.ascontiguousarray(s).reshape(-1, 6), out.reshape(-1))
    return out
