"""A system's states at rest in its moving ground (the steady state of its modes, its static run) with its
rigid-body coordinates held.

A system's rigid-body coordinates are the joint coordinates (those of no body,
:meth:`flexdyn.models.protocol.Model.body_frames`) whose rows and columns of the stiffness ``K = dR/dq``
vanish at rest: a free hub's angle about the spin axis, a floating base.  ``K`` is singular along them, so
the equilibrium ``R(t, q, 0, 0) = 0`` is solved on the other coordinates with these held at their values
(:class:`flexdyn.models.constraints.PrescribedCoordinates`); their own rows, the generalized forces the
holding would take, must vanish there too, or the system has no such state (a floating base under an
unbalanced load accelerates: a SolverError, exit 3).
"""

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError
from ..models.constraints import Held, PrescribedCoordinates

__all__ = ["rigid_coordinates", "held_rigid", "check_held"]

#: Largest entry of a rigid-body coordinate's row and column of ``K``, relative to ``K``'s largest.
RIGID = 1e-12
#: Largest generalized force on a held coordinate at a state at rest, relative to the system's load.
UNBALANCED = 1e-8


def rigid_coordinates(system, t, q):
    """The system's rigid-body coordinates at ``(t, q)`` at rest (the module's docstring), ascending."""
    own = np.zeros(system.ndof, dtype=bool)
    for frame in system.body_frames(t, q):
        own[frame.coordinates] = True
    z = np.zeros(system.ndof)
    K = system.evaluate(t, q, z, z, 1.0, 0.0, 0.0)[1]
    K = np.abs(K.toarray() if sp.issparse(K) else np.asarray(K))
    small = RIGID * max(float(K.max()), 1e-300)
    return [int(k) for k in np.flatnonzero(~own) if K[k].max() <= small and K[:, k].max() <= small]


def held_rigid(system, t, q):
    """``(held, rigid)``: the system with its rigid-body coordinates held at their values in ``q``
    (:class:`~flexdyn.models.constraints.PrescribedCoordinates`) and their indices."""
    rigid = rigid_coordinates(system, t, q)
    return PrescribedCoordinates(system, {k: Held(q[k]) for k in rigid}), rigid


def check_held(held, t, u, what):
    """SolverError when the held coordinates' rows at the state ``u`` (the free coordinates) at rest are not
    zero against the system's load: no ``what`` (a steady state, a static equilibrium) with them at rest."""
    if not len(held.fixed):
        return
    z = np.zeros(held.ndof)
    reactions = held.reactions(t, u, z, z)
    load = float(np.abs(held.model.evaluate(t, held.full(t, z), np.zeros(held.model.ndof),
                                            np.zeros(held.model.ndof), 0.0, 0.0, 0.0, tangent=False)[0]).max())
    if np.abs(reactions).max() > UNBALANCED * max(load, 1.0):
        raise SolverError(f"no {what} with the joints at rest: their rigid-body coordinates carry the unbalanced "
                          f"generalized forces {np.round(reactions, 9).tolist()} (N, N m)")
