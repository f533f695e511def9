"""The full-field outputs of a reduced run over blocks of states, exact and at the cost of their arithmetic.

A reduced run reports two quantities of the expanded field ``u = Phi eta`` at
every step: the largest nodal displacement and the solid's peak stress.  Both
are maxima over the whole mesh; evaluated node by node at every step they cost
more than the reduced steps themselves.  Here they are computed for many
states at once, the largest displacement exactly (the same maximum as the full
field's, to round-off), not on a sample of nodes or steps, and the peak stress
exactly on a small mesh and, on a large one, exactly for the states it
recovers, which it chooses on stated assumptions:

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
  L2 nodal recovery ``P sigma`` is linear.  With ``P`` kept dense (small meshes) a
  bound from a few recovered states (:meth:`PeakStress._bounds`) leaves out the
  states that cannot hold the block's largest value, exactly.  On a large mesh
  (:meth:`PeakStress._screened`) a few nodes are watched: there the recovered Green
  strain is a quadratic in ``eta`` whose PK2 stress estimates every state's value
  at once, the Cauchy values of the watched rows of ``P`` are evaluated for the
  states the estimates cannot leave out, and only the states that can hold the
  largest are recovered in full (one sparse solve each); this rests on two stated
  assumptions (the peaks lie at the watched nodes, which each full recovery checks
  and widens, and the estimates' error varies little from state to state), not on
  a bound.  From a saved model of a large mesh (format 5 on) no global system is
  solved: the watched rows of ``P`` come from solves on patches of elements around
  their nodes (:class:`flexdyn.models.reduced.recovery.LocalRows`), and instead of
  its full recovery a state is checked at every node by the recovered Green strain,
  a polynomial in ``eta`` saved with the model
  (:class:`flexdyn.models.reduced.recovery.RecoveredStrain`, :meth:`PeakStress._checked`),
  on the second assumption (the ratio of the Cauchy value to its estimate varies
  little from node to node) in place of the first.
"""

import numpy as np

from . import kernels
from ...solvers.linalg import serial_blas
from ..solid.elasticity import pk2_stress, von_mises

__all__ = ["LargestDisplacement", "PeakStress", "node_groups"]

#: Doubles of the displacement gradients of the states evaluated at once by :class:`PeakStress`.
CHUNK = 1 << 22
#: Entries of the nodal recovery operator ``P`` (nnodes x quadrature points) that :class:`PeakStress`
#: keeps as a dense matrix (8 bytes each).
DENSE = 1 << 22
#: Stress fields of a block recovered exactly to bound the others (:meth:`PeakStress._bounds`).
SAMPLES = 16
#: At most this share of a block's fields are sampled (:meth:`PeakStress._bounds`).
SAMPLED = 1 / 16
#: States recovered at once once their bounds are sorted (:meth:`PeakStress.largest`).
BATCH = 8
#: The 6 components ``xx, yy, zz, yz, xz, xy`` of a symmetric 3 x 3 tensor in its row-major 9.
SYMMETRIC = [0, 4, 8, 5, 2, 1]
#: Nodes of the largest recovered values at the first state :class:`PeakStress` recovers on a large mesh that it
#: watches (:class:`_Watch`), with the quadrature point of the largest value.
WATCHED = 8
#: Share of a watched row's absolute sum left out of its exact values (:meth:`_Watch.values`) and of its
#: estimate (:meth:`_Watch.estimates`).
TAIL, ESTIMATE_TAIL = 1e-15, 1e-7
#: Relative slack on the largest ratio of a watched exact value to its estimate seen in a block
#: (:meth:`PeakStress._screened`): the estimates of the states not yet evaluated may be this much further off;
#: the ratios seen must lie within it of one another.
SLACK = 1e-3
#: States whose watched values are evaluated at once (:meth:`PeakStress._screened`).
SCREENED = 32
#: Relative round-off between a watched value and the full recovery's at the same node (the rows' tails,
#: :data:`TAIL` of their absolute sums of about 15, times stresses of the peak's order).
AGREE = 1e-9
#: States of a block :meth:`PeakStress._screened` recovers in full whatever their estimates, evenly spaced (the
#: middle one): a peak off the watched nodes there widens the watch.
CHECKS = 1
#: Nodes off the watch whose estimates can reach the largest value that :meth:`PeakStress._checked` adds to the
#: watch at once (those of the largest estimates): a row of the recovery is a dense vector over the points.
WIDEN = 64
#: Watches :meth:`PeakStress._screened` widens (a peak found off the watched nodes) before it recovers every state.
#: A widening costs a few checked states; recovering every state is a sparse solve each, and on a saved model of
#: a large mesh it builds the solid first: Example 1's 10^6-unknown model widened its first block 4 times
#: (9 to 24 watched places; 16 allowed: the whole 0-20 s run in 8.2 s and 4.7 GB, against more than 10 min and
#: 18.9 GB when the fourth widening fell back to the full recovery).
RESTARTS = 16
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


class PeakStress:
    """:meth:`flexdyn.models.solid.SolidModel.peak_stress` of the expanded field for many states at once.

    Parameters
    ----------
    solid : flexdyn.models.solid.SolidModel
        The full model: its kernel's strain, its Lame constants, its Cauchy stress, its L2 recovery
        and its positions.
    gradients : (nel, nqp, 3, 3, N) array
        The displacement gradients of the basis vectors at the solid's quadrature points.
    dense : bool, optional
        Whether to form the recovery ``P`` as a dense matrix; default: when it has at most :data:`DENSE`
        entries.

    Notes
    -----
    The stresses are kept as their 6 components ``xx, yy, zz, yz, xz, xy``.  The recovery is linear,
    ``P sigma`` with ``P = M^-1 B`` the solid's L2 projection; when ``P`` is small enough to keep (at
    most :data:`DENSE` entries) it is a dense product and the states are bounded before they are
    recovered, else the solid's sparse solve for each state.
    """

    def __init__(self, solid, gradients, dense=None):
        self.solid = solid
        self.shape = gradients.shape[:2]
        self.points = int(self.shape[0]) * int(self.shape[1])
        self.gradients = np.ascontiguousarray(gradients.reshape(-1, gradients.shape[-1]))  # (points x 9, N)
        self.chunk = max(1, CHUNK // self.gradients.shape[0])
        self.positions = np.concatenate([solid.X, solid._qp_positions.reshape(-1, 3)])  # nodes, then points
        self.recovery = self._watch = None
        self.recovered_strain = None  # the recovered Green strain at every node (:meth:`use_recovered_strain`)
        self._row_parts = {}  # what the watches keep of a row of the recovery (_row_parts), by index into positions
        # max over the points of |H_j|_F, basis vector by basis vector: |H| <= sum_j norms_j |eta_j|
        by_point = gradients.reshape(-1, 9, gradients.shape[-1])
        self.gradient_norms = np.sqrt(np.einsum("pcj,pcj->pj", by_point, by_point).max(axis=0))  # no squares kept
        if int(solid.nodes) * self.points <= DENSE if dense is None else dense:  # P: every node's row
            self.recovery = solid.recovery_rows(np.arange(solid.nodes))
            self.norm = np.abs(self.recovery).sum(axis=1).max() * (1.0 + MARGIN)  # ||P||_inf

    def use_recovered_strain(self, recovered):
        """Check a state's peak at every node by the polynomial ``recovered``
        (:class:`flexdyn.models.reduced.recovery.RecoveredStrain`) instead of recovering it in full
        (:meth:`_peak`): a saved model's, so that a run on a large mesh solves no global system."""
        self.recovered_strain, self._watch, self._row_parts = recovered, None, {}  # the watches' estimates change

    def _qp_stresses(self, Q):
        """Cauchy stresses (m, points, 6) and their von Mises values (m, points) of the rows of ``Q``."""
        m = len(Q)
        sigma, vm = _stresses(self.solid, np.asarray(Q, dtype=float) @ self.gradients.T)
        return sigma.reshape(m, self.points, 6), vm.reshape(m, self.points)

    def _nodal(self, sigma):
        """Recovered nodal von Mises values (m, nnodes) of quadrature-point stresses ``sigma`` (m, points, 6); a
        zero field (the state at rest) is not solved for, its recovery being zero."""
        out = np.zeros((len(sigma), self.solid.nodes))
        live = np.flatnonzero(sigma.reshape(len(sigma), -1).any(axis=1))  # a zero field recovers to zero: no solve
        if live.size == 0:
            return out
        m = live.size
        values = np.moveaxis(sigma[live], 0, 1).reshape(self.points, m * 6)
        if self.recovery is not None:
            nodal = self.recovery @ values
        else:  # a state a solve: SuperLU's many-column solve is slow
            nodal = np.hstack([self.solid.recovered(values[:, 6 * k:6 * k + 6].reshape(*self.shape, 6))
                               for k in range(m)])
        out[live] = _von_mises(nodal.reshape(-1, m, 6)).T
        return out

    def largest(self, Q, above):
        """``(k, value, position)`` of the first row of ``Q`` (m, N) whose peak stress (Pa) is the largest of
        the rows, if that exceeds ``above``; else None.  ``position``: undeformed, body frame (m), a node's
        when the recovered nodal value is at least the quadrature points' (as the solid chooses).

        With the dense recovery only the rows whose bound (:meth:`_bounds`) reaches the largest value
        found are recovered, in the order of their bounds; without it (a large mesh) and for more than
        :data:`BATCH` rows, :meth:`_screened`."""
        Q = np.asarray(Q, dtype=float)
        with serial_blas():  # products of a few million operations: BLAS's threads only wait
            if self.recovery is None and (len(Q) > BATCH or self.recovered_strain is not None):
                return self._screened(Q, above)
            return self._recovered(Q, above)

    def _recovered(self, Q, above):
        """:meth:`largest` recovering every state, with the dense recovery's bounds when it is kept."""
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

    def _peak(self, q, memo=None):
        """``(value, where, hot, off)`` of one state: its peak stress and where (an index into ``positions``:
        the nodes' largest recovered value when it is at least the quadrature points', as
        :meth:`SolidModel.peak_stress`), the :data:`WATCHED` nodes of the largest values and the point of
        the largest (indices into ``positions``), and whether the peak may lie off the watch (then ``hot``
        is to be watched).  Recovered in full (one sparse solve), or checked by the recovered strain
        (:meth:`_checked`, with ``memo``) when the model has it."""
        if self.recovered_strain is not None:
            return self._checked(q, {} if memo is None else memo)
        sigma, at_qp = self._qp_stresses(q[None])
        at_nodes, at_qp = self._nodal(sigma)[0], at_qp[0]
        node, point = int(at_nodes.argmax()), int(at_qp.argmax())
        hot = [*np.argsort(-at_nodes, kind="stable")[:WATCHED], self.solid.nodes + point]
        where = node if at_nodes[node] >= at_qp[point] else self.solid.nodes + point
        off = self._watch is not None and where not in self._watch.where
        return float(max(at_nodes[node], at_qp[point])), where, hot, off

    def _checked(self, q, memo):
        """:meth:`_peak` of one state without its full recovery: the Cauchy values exactly at the watched
        nodes (:meth:`_Watch.each`) and at every quadrature point, and at every other node the estimate of
        :attr:`recovered_strain` (the PK2 stress of the recovered Green strain).  The peak may lie off the
        watch (``off``) when a node's estimate times the largest ratio of value to estimate at the watched
        nodes, with :data:`SLACK` and the spread of those ratios (largest over smallest, less one), reaches
        the largest value found: then ``hot`` holds such nodes (the :data:`WIDEN` of the largest estimates).

        This rests on the assumption stated in :meth:`_screened`: at every node the recovered Cauchy value
        exceeds its estimate by at most :data:`SLACK` more than at the watched nodes (the two differ by the
        strain's order, 6e-4 on Example 1, nearly the same at nearby nodes).

        ``memo`` (a dict) keeps for the state what does not depend on the watch, its largest value over the
        points and the nodes' estimates, for its next check against a wider watch."""
        nnodes, watch = self.solid.nodes, self._watch
        if not memo:
            sigma, at_qp = self._qp_stresses(q[None])
            memo["point"] = point = int(at_qp[0].argmax())
            memo["at_point"] = float(at_qp[0, point])
            memo["estimates"] = None if not sigma.any() else 2.0 * self.recovered_strain.shear * _von_mises(
                self.recovered_strain.strains(q[None])[0])
        point, at_point, estimates = memo["point"], memo["at_point"], memo["estimates"]
        if estimates is None:  # the state at rest: zero everywhere, the first node's (as the solid chooses)
            return 0.0, 0, [nnodes + point], False
        nodes = [w for w in watch.where if w < nnodes] if watch is not None else []
        if not nodes:  # no node watched yet (the first state, or only the rest state's point): its largest estimates
            return at_point, nnodes + point, [*np.argsort(-estimates, kind="stable")[:WATCHED], nnodes + point], True
        values = watch.each(q[None])[0, :len(nodes)]
        best_node = int(np.argmax(values))
        best = max(float(values[best_node]), at_point)
        known = estimates[nodes] > 0.0
        ratios = values[known] / estimates[nodes][known] if known.any() else np.ones(1)
        high = max(1.0, float(ratios.max()))  # the spread of the ratios seen widens the slack
        reach = estimates * (high * (1.0 + SLACK + high / max(float(ratios.min()), 1e-300) - 1.0)) >= best
        reach[nodes] = False
        off = bool(reach.any())
        reaching = np.flatnonzero(reach)
        reaching = reaching[np.argsort(-estimates[reaching], kind="stable")[:WIDEN]]
        hot = [*reaching, *np.argsort(-estimates, kind="stable")[:WATCHED], nnodes + point]
        if values[best_node] >= at_point:
            return float(values[best_node]), nodes[best_node], hot, off
        return at_point, nnodes + point, hot, off

    def _screened(self, Q, above):
        """:meth:`largest` on a large mesh, recovering a few states: three tiers.

        1. Every state: the largest estimate over the watched nodes and point (:class:`_Watch`), the PK2
           stress of their recovered Green strain, a quadratic in ``eta``; it differs from the Cauchy value
           by the strain's order (6e-4 on Example 1), nearly the same ratio from state to state (2e-5 apart
           over its 200 largest states).
        2. In the order of the estimates, the watched Cauchy values exactly (the recovery's rows at those
           nodes), until the next estimate times the largest ratio of value to estimate seen, with
           :data:`SLACK`, is below the largest value found, if the ratios seen are within :data:`SLACK` of
           one another (else every state's).
        3. In the order of the watched values, the states recovered in full (every node and point) while
           their watched value reaches the largest full value found, with :data:`CHECKS` states evenly
           spaced; a state recovered whose peak is off the watched nodes and point adds its :data:`WATCHED`
           largest nodes and its largest point to the watch, and the block starts again.

        The state and value returned are the full recovery's, as :meth:`SolidModel.peak_stress` finds
        them.  What the tiers skip, they skip on the two assumptions stated: the block's peaks lie at the
        watched nodes (those of the largest values at the first state recovered, widened by every peak
        found elsewhere), and the ratio of value to estimate varies by less than :data:`SLACK` beyond what
        was seen.  After :data:`RESTARTS` widenings every state is recovered.

        With the recovered strain (:meth:`use_recovered_strain`: a saved model of a large mesh) tier 3
        checks its states (:meth:`_checked`) instead of recovering them: the exact values at the watched
        nodes and points, the estimate at every other node; a node whose estimate can reach the largest
        value is watched and the block starts again, and what was checked before is checked again against
        the wider watch.  The first assumption is then replaced by the second, node by node: the ratio of a
        node's Cauchy value to its estimate exceeds the largest ratio at the watched nodes by less than
        :data:`SLACK` plus the spread of those ratios."""
        m = len(Q)
        checks = sorted({int(k) for k in (np.arange(CHECKS) + 0.5) * m / CHECKS})
        recovered, made, memos = {}, {}, {}  # state: _peak's (value, where, hot, off), the watch it was made with,
        # and what _checked keeps of it whatever the watch
        checked = self.recovered_strain is not None  # then a state's peak is checked against the watch
        if self._watch is None:  # the state with the largest bound of |H| shows where to watch
            anchor = int(np.argmax(np.abs(Q) @ self.gradient_norms))
            self._watch = _Watch(self, self._peak(Q[anchor], memos.setdefault(anchor, {}))[2])

        def recover(k):
            if k not in recovered or (checked and made[k] is not self._watch):
                recovered[k], made[k] = self._peak(Q[k], memos.setdefault(k, {})), self._watch
            return recovered[k]

        for _ in range(RESTARTS):
            if checked:  # what was checked against a narrower watch, again against this one
                for k in [k for k in recovered if made[k] is not self._watch]:
                    recover(k)
            watch = self._watch
            missed = [recover(k)[2] for k in checks if recover(k)[3]]
            if missed:  # a sampled state's peak off the watch: watch its largest values too
                self._watch = _Watch(self, [*watch.where, *np.concatenate(missed)])
                continue
            estimates = watch.estimates(Q)
            order = np.argsort(-estimates, kind="stable")
            watched = np.full(m, -np.inf)
            floor = max(above, max(r[0] for r in recovered.values()))
            low = high = None  # the smallest and largest ratio of value to estimate seen
            for j in range(0, m, SCREENED):
                rows = order[j:j + SCREENED]
                if high is not None and high <= low * (1.0 + SLACK) and estimates[rows[0]] * high * (
                        1.0 + SLACK) < max(watched.max(), floor):
                    break
                watched[rows] = watch.values(Q[rows])
                known = estimates[rows] > 0.0
                if known.any():
                    ratios = watched[rows][known] / estimates[rows][known]
                    low = min(ratios.min(), low or np.inf)
                    high = max(ratios.max(), high or 0.0)
            widened = False
            for k in np.argsort(-watched, kind="stable"):
                if watched[k] == -np.inf or watched[k] < max(r[0] for r in recovered.values()) * (1.0 - AGREE):
                    break
                if recover(int(k))[3]:
                    self._watch, widened = _Watch(self, [*watch.where, *recovered[int(k)][2]]), True
                    break
            if not widened and checked and any(recover(k)[3] for k in list(recovered)):
                continue  # a state checked before the last widening now reaches off the watch: widened again
            if not widened:
                k = min(recovered, key=lambda k: (-recovered[k][0], k))  # the largest, the first state of equals
                value, where, _, _ = recovered[k]
                return (k, value, self.positions[where].copy()) if value > above else None
        return self._recovered(Q, above)  # every state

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


def _stresses(solid, H):
    """Cauchy stresses (n, 6) and their von Mises values (n,) of displacement gradients ``H`` (..., 9)."""
    H = np.ascontiguousarray(H).reshape(-1, 9)
    if kernels.stresses is None:
        H = H.reshape(-1, 3, 3)
        sigma = solid.cauchy_stress(H, pk2_stress(solid.kernel.strain(H), *solid.lame))
        return sigma.reshape(-1, 9)[:, SYMMETRIC], von_mises(sigma)
    sigma, vm = np.empty((len(H), 6)), np.empty(len(H))
    kernels.stresses(H, *solid.lame, solid.strain == "linear", sigma, vm)
    return sigma, vm


def _supports(row, *tails):
    """For each of ``tails``, the indices (sorted) of the largest ``|row|`` whose left-out rest sums to at most
    that share of ``sum |row|``."""
    nonzero = np.flatnonzero(row)  # a row solved on a patch is zero off it
    order = nonzero[np.argsort(-np.abs(row[nonzero]), kind="stable")]
    rest = np.cumsum(np.abs(row[order])[::-1])[::-1]  # rest[k]: the sum from the k-th largest on
    return [np.sort(order[:max(1, int(np.searchsorted(-rest, -tail * rest[0], side="right")))]) for tail in tails]


class _Watch:
    """The recovered stresses at a few nodes and quadrature points of a large mesh (:meth:`PeakStress._screened`).

    A watched node ``i`` is the row ``P[i]`` of the recovery (:meth:`SolidModel.recovery_rows`), a watched
    point the unit row at that point; its value at a state is ``vm(P[i] sigma)``, the recovered Cauchy
    stress's von Mises value, exactly (:meth:`values`, the row's smallest entries summing to :data:`TAIL`
    of its absolute sum left out), and its estimate (:meth:`estimates`) the PK2 stress of the recovered
    Green strain ``P[i] E``: with ``H_p = G_p eta`` at point ``p``,

        P[i] E = sym(L eta) + 1/2 eta . Qd eta,   L = sum_p P[i, p] G_p,
        (Qd_bc)_jk = sum_p P[i, p] sum_a G_p,abj G_p,ack,

    and ``vm(S) = 2 mu vm(E)`` for ``S = lam tr(E) 1 + 2 mu E`` (Eq. 9's material).

    Parameters
    ----------
    stress : PeakStress
    where : list of int
        Indices into ``stress.positions``: nodes, then ``nnodes + point``.
    """

    def __init__(self, stress, where):
        solid, n = stress.solid, stress.gradients.shape[1]
        self.solid, self.lame = solid, solid.lame
        nodes = sorted({int(w) for w in where if w < solid.nodes})
        points = sorted({int(w) for w in where if w >= solid.nodes})
        self.where = nodes + points
        G = stress.gradients.reshape(stress.points, 9, n)
        parts = stress._row_parts  # where -> (exact support, the row there, linear part, quadratic part)
        strain = stress.recovered_strain  # when given, the nodes' estimates are its own
        new = [w for w in nodes if w not in parts]
        for w, row in zip(new, solid.recovery_rows(new) if new else ()):
            parts[w] = _row_parts(row, G, estimate=strain is None)
        for w in points:
            if w not in parts:
                unit = np.zeros(stress.points)
                unit[w - solid.nodes] = 1.0
                parts[w] = _row_parts(unit, G)
        mine = [parts[w] for w in self.where]
        self.support = np.unique(np.concatenate([exact for exact, *_ in mine]))
        self.rows = np.zeros((len(self.where), self.support.size))
        for r, (exact, values, _, _) in enumerate(mine):
            self.rows[r, np.searchsorted(self.support, exact)] = values
        self.gradients = np.ascontiguousarray(G[self.support].reshape(-1, n))
        estimated = mine if strain is None else mine[len(nodes):]  # the rows whose estimate is made here
        self.node_strain = strain.at(nodes) if strain is not None and nodes else None
        self.linear_part = np.array([linear for *_, linear, _ in estimated]).reshape(len(estimated), 9, n)
        self.quadratic_part = np.array([quadratic for *_, quadratic in estimated]).reshape(len(estimated), 9, n, n)
        if solid.strain == "linear":
            self.quadratic_part[:] = 0.0

    def estimates(self, Q):
        """The largest estimate over the watched rows (Pa) of each state (row of ``Q``), shape (m,): at the
        nodes, the recovered strain's (:class:`~flexdyn.models.reduced.recovery.RecoveredStrain`) when the
        model has it, else the parts made of their rows."""
        m, r, n = len(Q), len(self.linear_part), Q.shape[1]
        H = np.einsum("rcj,mj->mrc", self.linear_part, Q).reshape(m, r, 3, 3)
        quadratic = np.einsum("mrck,mk->mrc", (Q @ self.quadratic_part.reshape(-1, n).T).reshape(m, r, 9, n), Q)
        E = (0.5 * (H + np.swapaxes(H, -1, -2)) + 0.5 * quadratic.reshape(m, r, 3, 3)).reshape(m, r, 9)[..., SYMMETRIC]
        if self.node_strain is not None:
            E = np.concatenate([self.node_strain.strains(Q), E], axis=1)
        return 2.0 * self.lame[1] * _von_mises(E).max(axis=1)

    def values(self, Q):
        """The largest watched value (Pa) of each state (row of ``Q``), shape (m,): ``vm(P[i] sigma)``."""
        return self.each(Q).max(axis=1)

    def each(self, Q):
        """The watched values (Pa) of each state (row of ``Q``), (m, watched rows: :attr:`where`'s order)."""
        chunk = max(1, CHUNK // self.gradients.shape[0])
        out = np.empty((len(Q), len(self.where)))
        for i in range(0, len(Q), chunk):
            q = Q[i:i + chunk]
            sigma = _stresses(self.solid, q @ self.gradients.T)[0].reshape(len(q), -1, 6)
            out[i:i + chunk] = _von_mises(np.matmul(self.rows, sigma))  # (m, rows, 6)
        return out


def _row_parts(row, G, estimate=True):
    """What :class:`_Watch` keeps of a row of the recovery (points,): its exact support (:data:`TAIL`), the row
    there, and the linear and quadratic parts of its estimate (:data:`ESTIMATE_TAIL`; None without ``estimate``),
    with ``G`` (points, 9, N) the basis's displacement gradients."""
    exact, kept = _supports(row, TAIL, ESTIMATE_TAIL)
    if not estimate:
        return exact, row[exact], None, None
    n = G.shape[-1]
    w, Gk = row[kept], G[kept]
    X = Gk.reshape(-1, 3 * n)  # rows (p, a), columns (b, j)
    Y = (X * np.repeat(w, 3)[:, None]).T @ X  # (b j, c k)
    return exact, row[exact], (w @ Gk.reshape(len(w), -1)).reshape(9, n), \
        Y.reshape(3, n, 3, n).transpose(0, 2, 1, 3).reshape(9, n, n)


def _von_mises(s):
    """:func:`flexdyn.models.solid.elasticity.von_mises` of stresses given by their 6 components (..., 6)."""
    if kernels.von_mises is None:
        dev = s[..., :3] - s[..., :3].mean(axis=-1, keepdims=True)
        return np.sqrt(1.5 * ((dev * dev).sum(axis=-1) + 2.0 * (s[..., 3:] ** 2).sum(axis=-1)))
    out = np.empty(s.shape[:-1])
    kernels.von_mises(np.ascontiguousarray(s).reshape(-1, 6), out.reshape(-1))
    return out
