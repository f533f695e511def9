"""The probes' part of the full solid's Newton correction at an expanded state, without the full solid.

The a-posteriori estimate (:class:`flexdyn.models.reduced.estimate.RunEstimate`) takes at recorded
states the full solid's residual ``r = R(t, Phi q, Phi q', Phi q'')`` of Eq. (50) and its Newton
correction ``e = K^-1 r`` (``K`` the full tangent at the basis's reference state), and reports the
probes' values of ``e``.  With ``P`` the probes' rows (3 n_probes, ndof),

    P e = P K^-1 r = Y^T r,    Y = K^-T P^T    (3 n_probes vectors),

and ``Y^T R(Phi q, ...)`` is the ``Y`` rows of the residual projected on the basis ``[Phi, Y]`` at
``[q, 0]``: the inertia operators of :func:`flexdyn.models.reduced.tensors.operators` and the elastic
tensors of :func:`flexdyn.models.reduced.tensors.project` on that basis, both exact projections (to
round-off), kept for those rows and the columns of ``Phi``.  They are a few small arrays, which a saved
model's file holds: a run then estimates its error without assembling the full solid.
"""

import numpy as np

from ...kinematics.motion import FrameState
from ...kinematics.moving_axis import spin_axis
from ...solvers.linear import factorize
from .residual import frame_operators, residual
from .tensors import operators, project

__all__ = ["ProbeRows", "reference_tangent"]


def reference_tangent(model):
    """The full solid's tangent ``dR/dq`` at the basis's reference state (its steady state at the basis's
    speed about the motion's spin axis), sparse: the ``K`` of the module docstring."""
    solid = model.solid
    z = np.zeros(solid.ndof)
    axis = spin_axis(solid.motion)
    omega = np.zeros(3) if axis is None else model.recipe["speed"] * np.asarray(axis, dtype=float)
    frame = FrameState(0.0, omega, np.zeros(3), np.eye(3), np.zeros(3))
    return solid.evaluate_in_frame(frame, model.basis.steady, z, z, 1.0, 0.0, 0.0)[1]


class ProbeRows:
    """``Y^T R(t, Phi q, Phi q', Phi q'')`` of the module docstring for a reduced model's states.

    Parameters
    ----------
    arrays : dict
        :data:`NAMES` -> array: ``G`` (3, 3, r, N), ``h`` (3, 3, r), ``b`` (3, r), ``load`` (r,), ``dead``
        (3, 3, r), the rows ``Y`` of :func:`~flexdyn.models.reduced.tensors.operators` and of the dead load's
        projection on the columns ``Phi``; ``linear`` (r, N), ``quadratic`` (r, N, N) and ``cubic`` (r, N, P)
        the elastic force's, ``f_y = linear q + sum_jk quadratic_yjk q_j q_k + sum_jp cubic_yjp q_j (q q)_p``
        over the pairs ``p = (k <= l)`` (``numpy.triu_indices`` order), ``r = 3 n_probes``.
    """

    NAMES = ("G", "h", "b", "load", "dead", "linear", "quadratic", "cubic")

    def __init__(self, arrays):
        self.arrays = {name: np.asarray(arrays[name], dtype=float) for name in self.NAMES}
        G = self.arrays["G"]
        self.mass = np.einsum("ccyj->yj", G)
        self._G9, self._h9 = G.reshape(9, -1), self.arrays["h"].reshape(9, -1)  # residual.frame_operators'
        self._pairs = np.triu_indices(self.arrays["linear"].shape[1])

    @classmethod
    def of(cls, model, tangent=None):
        """The rows of a reduced model (:class:`~flexdyn.models.reduced.ReducedModel`) from its full solid;
        ``tangent``: the solid's :func:`reference_tangent` when known."""
        solid, Phi, n = model.solid, model.Phi, model.ndof
        K = reference_tangent(model) if tangent is None else tangent
        lu = factorize(K.T.tocsr())
        P = solid._probe  # (r, ndof): the solid's probe rows (SolidModel.probe is P q)
        Y = np.column_stack([lu.solve(p) for p in P]) if len(P) else np.zeros((solid.ndof, 0))
        basis = np.hstack([Phi, Y])
        G, h, b, load = operators(solid, basis)
        fields = np.stack([solid.field(basis[:, j]) for j in range(basis.shape[1])])  # (N + r, nnodes, 3)
        dead = np.zeros((3, 3, basis.shape[1])) if solid.dead_load is None else \
            np.einsum("jnc,nd->cdj", fields, solid.dead_load)
        tensors = project(solid.kernel, fields)
        I, J = np.triu_indices(basis.shape[1])
        index = np.empty((basis.shape[1],) * 2, dtype=int)
        index[I, J] = index[J, I] = np.arange(I.size)
        pairs = index[np.arange(n, basis.shape[1])[:, None], np.arange(n)[None, :]]  # (r, N): the pair (j, y)
        y = slice(n, None)
        return cls({"G": G[:, :, y, :n], "h": h[:, :, y], "b": b[:, y], "load": load[y], "dead": dead[:, :, y],
                    "linear": tensors.linear[y, :n], "quadratic": tensors.quadratic[pairs][:, :, :n],
                    "cubic": tensors._t[pairs][:, :, (I < n) & (J < n)]})

    def __call__(self, model, t, q, v, a, damping=(0.0, 0.0)):
        """``Y^T R`` (r,) at time ``t`` and the reduced state ``q, v, a``: the residual of
        :func:`flexdyn.models.reduced.residual.residual` on these rows; ``damping``: the full solid's Rayleigh
        ``(alpha, beta)`` (its damping ``(alpha M + beta K) u'`` projected: ``K`` the linear stiffness)."""
        A = self.arrays
        frame = model.motion.frame(t)
        applied = A["load"] + np.einsum("cd,cdy->y", frame.attitude, A["dead"])
        operators = frame_operators(model.solid.factors_in(frame), self._G9, self._h9, A["b"], applied,
                                    self.mass.shape)
        terms = model.terms
        inertia, elastic = "relative_inertia" in terms, "elastic" in terms
        r = residual(operators, q, v, a, self.mass if inertia else None, self._force if elastic else None)[0]
        alpha, beta = damping
        if alpha or beta:
            r += ((alpha * self.mass if inertia else 0.0) + (beta * A["linear"] if elastic else 0.0)) @ v
        return r

    def _force(self, q, tangent=False):
        """``(f_y, None)``: the rows' elastic force of :attr:`arrays` (its tangent is not needed)."""
        A = self.arrays
        qq = q[self._pairs[0]] * q[self._pairs[1]]
        return (A["linear"] @ q + np.einsum("yjk,j,k->y", A["quadratic"], q, q)
                + np.einsum("yjp,j,p->y", A["cubic"], q, qq)), None
