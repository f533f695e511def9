"""Structural damping of a flexible body: Rayleigh and modal, on the velocities relative to the body frame.

The damping force ``C q'`` joins the residual of Eq. (50), ``R + C v``, and ``cv C`` its tangent.  ``C`` is
built once, from the mass ``M = dR/da`` and the tangent stiffness ``K = dR/dq`` of the undeformed body
(``q = 0``) in a frame at rest (no spin, no base acceleration): the reference state, not the current one.

- Rayleigh: ``C = alpha M + beta K``, so that a mode of the body at rest of angular frequency ``w_n``
  has the damping ratio ``zeta_n = alpha / (2 w_n) + beta w_n / 2``.
- Modal: ``C += sum_n 2 zeta_n w_n (M phi_n) (M phi_n)^T`` over the lowest modes given (``phi_n``
  mass-normalized eigenvectors of ``K phi = w^2 M phi``): mode ``n`` gets exactly ``zeta_n``, the others
  none of it.

Why the reference state.  ``C`` is then constant: the damping force is linear in the relative
velocity and leaves the tangent's structure alone.  The current tangent would carry the spin's
softening (``-Omega^2`` terms), which near a critical speed makes it indefinite and the "damping"
negative, and its stress stiffening, which would make the damping depend on the load.

What it means in a rotating frame.  ``v = q'`` are velocities relative to the body frame, so a rigid
motion of the frame (the spin itself) is not damped, and a steady spinning equilibrium (``v = 0``)
is not disturbed: the damping dissipates only the elastic vibration.  The ratios are those of the
modes at rest; at speed a mode's ratio is ``phi^T C phi / (2 w(Omega))`` (``phi`` its rotating mode shape,
mass-normalized, ``w(Omega)`` its stiffened frequency): the decay rate ``zeta w`` stays the body at rest's
to the change of the mode's shape, and the ratio falls as ``w_n / w(Omega)`` (tests/test_damping.py: at
150 rad/s the lag mode's rate moves by +0.04 % with modal damping, +1.6 % with Rayleigh damping).

What it is not: a damping of the large deflections' own geometry.  ``C`` is the linearized body's, in the
body frame's components; when the sections turn far from their reference attitudes (a roll-up, a tip
swinging through tens of degrees) it still damps the velocities as the undeformed body would, and so
damps a part of the motion that is locally rigid.  It is a model of small-amplitude structural
dissipation about the undeformed state, as Rayleigh damping is in linear codes.
"""

import numpy as np
import scipy.linalg
import scipy.sparse as sp

from ..errors import SceneError
from ..kinematics.motion import FrameState

__all__ = ["StructuralDamping", "structural_damping", "reference_matrices"]


class StructuralDamping:
    """A constant damping matrix ``C`` (N s per unit of each coordinate's speed; dense or sparse) and
    what it adds to a residual and its tangent.

    Attributes
    ----------
    C : (n, n) array or sparse matrix
    alpha, beta : float
        The Rayleigh coefficients (1/s, s).
    ratios : tuple of float
        The modal ratios given, and ``frequencies`` (rad/s) the reference modes they damp.
    """

    def __init__(self, C, alpha=0.0, beta=0.0, ratios=(), frequencies=()):
        self.C, self.alpha, self.beta = C, float(alpha), float(beta)
        self.ratios, self.frequencies = tuple(ratios), tuple(float(w) for w in frequencies)

    def add(self, r, J, v, cv):
        """``(r + C v, J + cv C)``; ``J`` None stays None."""
        r = r + self.C @ v
        if J is not None and cv:
            J = J + cv * self.C
        return r, J


def reference_matrices(model):
    """``(M, K)``: ``dR/da`` and ``dR/dq`` of ``model`` (anything with ``evaluate_in_frame``) at ``q = v = 0``
    in a frame at rest (dense arrays or sparse matrices, as the model's tangent is)."""
    z, still = np.zeros(model.ndof), np.zeros(3)
    frame = FrameState(0.0, still, still.copy(), np.eye(3), still.copy())
    K = model.evaluate_in_frame(frame, z, z, z, 1.0, 0.0, 0.0)[1]
    M = model.evaluate_in_frame(frame, z, z, z, 0.0, 0.0, 1.0)[1]
    return M, K


def _modal(M, K, ratios, source):
    """``(C, w)``: the modal damping matrix of the lowest ``len(ratios)`` modes and their frequencies."""
    if len(ratios) > M.shape[0]:
        raise SceneError(f"{len(ratios)} modal damping ratios for a model of {M.shape[0]} coordinates",
                         source=source, key="damping.ratios")
    M, K = np.asarray(M, float), np.asarray(K, float)
    K = 0.5 * (K + K.T)  # symmetric to round-off (the complex-step tangent of beam3d)
    w2, phi = scipy.linalg.eigh(K, 0.5 * (M + M.T), subset_by_index=(0, len(ratios) - 1))
    w = np.sqrt(np.maximum(w2, 0.0))
    Mphi = M @ phi
    return (Mphi * (2.0 * np.asarray(ratios) * w)) @ Mphi.T, w


def structural_damping(model, damping, source=None, modal=True):
    """The :class:`StructuralDamping` of a scene's ``[damping]`` table (``damping``: its section) on
    ``model`` (undamped), or None when it damps nothing.  ``modal`` False: a model whose modal damping
    the ledger refuses (the solid: its coordinates are too many for the dense eigenproblem)."""
    alpha, beta, ratios = float(damping.alpha), float(damping.beta), tuple(damping.ratios if modal else ())
    if not (alpha or beta or any(ratios)):
        return None
    M, K = reference_matrices(model)
    C = alpha * M + beta * K
    frequencies = ()
    if any(ratios):
        dense = M.toarray() if sp.issparse(M) else M
        modal_C, frequencies = _modal(dense, K.toarray() if sp.issparse(K) else K, ratios, source)
        C = C + modal_C
    if sp.issparse(C):
        C = C.tocsr()
    return StructuralDamping(C, alpha, beta, ratios, frequencies)
