"""The reduction basis of a solid: vibration modes, static load responses and static derivatives.

The basis ``Phi`` (columns in the solid's free coordinates) is built from the
tangents of the full model at the reference state ``u_s``: the rest state, or
the steady state at the constant spin ``reduced.speed`` (the centrifugal load
against the elastic force, with its geometric stiffness and the centrifugal
softening ``[w~]^2`` in ``K``).  With ``K`` and ``M`` there, the basis is, in order:

1. the ``modes`` lowest vibration modes, ``K phi = w^2 M phi`` (shift-invert about 0);
2. (``derivatives`` "static" or "loads") the static responses ``K^-1 f`` to the
   loads the frame puts on the undeformed body: the centrifugal load ``m1 [k~]^2``
   and the Euler load ``m1 [k~]`` about the spin axis ``k`` (Eq. 44's terms on
   ``r0``, whatever the motion, so that one basis serves a run and a mode sweep),
   the base translation (three directions, when the base translates or gravity
   acts), the applied loads, then for each of them the second Krylov vector
   ``K^-1 M K^-1 f`` (load-dependent Ritz vectors, Wilson, Yuan & Dickens 1982:
   the first dynamic correction of the quasi-static response, and the spin
   softening ``(K - w^2 M)^-1 f`` to first order in ``w^2``), and the steady state ``u_s`` itself.  A
   spinning beam's stiffening is the axial stress of the centrifugal stretch; the
   stretch is axial, orthogonal to every low bending mode, so without these
   vectors the reduced body cannot carry it;
3. (``derivatives`` "static") the static derivatives of the modes,

       theta_ij = -K^-1 (dK/deta_j phi_i),

   the second-order shapes of the membrane-bending coupling: a bending mode
   deflected by ``eta`` shortens its fibres by ``eta^2/2 |phi'|^2``; ``theta``
   lets the body take up that shortening axially instead of straining against
   it (without them the reduced body is far too stiff at large deflection).

Static derivatives rather than modal derivatives (Idelsohn & Cardona 1985):
they need the one factorization of ``K`` that the load responses use, and no
derivative of the eigenproblem (which requires a bordered solve for each pair
and is ill-posed for the repeated frequencies of a square section); they are
symmetric (``theta_ij = theta_ji``, so ``n(n+1)/2`` of them) because the
tangent of a hyperelastic body is the Hessian of its energy; and they are the
quasi-static limit of modal derivatives, exact for slow bending, which spinning
bodies are (Weeger, Wever & Simeon 2016 compare both).  ``dK/deta_j phi_i`` is
evaluated exactly: the SVK tangent is quadratic in the displacement, so the
central difference ``(K(u_s + t phi_j) - K(u_s - t phi_j)) phi_i / (2 t)`` has
no truncation error.

The vectors are mass-orthonormalized in this order by Gram-Schmidt (twice);
a vector whose remainder after projection is below ``DEFLATION`` of its length
(in the M norm) adds nothing and is dropped.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, eigsh

from ...errors import SceneError
from ...kinematics.motion import FrameState
from ...kinematics.rotations import skew
from ...solvers.equilibrium import static_equilibrium
from ...solvers.linear import factorize

__all__ = ["Basis", "build_basis", "translates", "skew", "DERIVATIVES", "DEFLATION"]

#: Choices of ``reduced.derivatives``.
DERIVATIVES = ("static", "loads", "none")
#: Relative M-norm below which a basis vector is linearly dependent on the previous ones.
DEFLATION = 1e-8


@dataclass
class Basis:
    """A reduction basis and where it came from.

    Attributes
    ----------
    vectors : (ndof, N) array
        Mass-orthonormal columns in the solid's free coordinates.
    frequencies : (modes,) array
        The vibration modes' frequencies at the reference state (rad/s).
    kinds : list of str
        What each column is: ``mode``, ``load``, ``steady`` or ``derivative``.
    steady : (ndof,) array
        The reference state ``u_s``.
    """

    vectors: np.ndarray
    frequencies: np.ndarray
    kinds: list
    steady: np.ndarray


class _Frozen:
    """A solid seen in one fixed frame state: the ``evaluate`` that the static solvers call."""

    def __init__(self, solid, frame):
        self.solid, self.frame, self.ndof = solid, frame, solid.ndof

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        return self.solid.evaluate_in_frame(self.frame, q, v, a, cq, cv, ca, tangent)


def translates(solid):
    """Whether the frame's origin accelerates or gravity acts: the basis then answers base translation."""
    return bool(set(solid.terms) & {"base_translation", "gravity"})


def _frame_loads(solid, axis):
    """The loads (free coordinates) the frame can put on the undeformed body, as ``-R(q = 0)``."""
    z, zero = np.zeros(solid.ndof), np.zeros((3, 3))
    rest = solid.evaluate_factors((zero, zero, zero, np.zeros(3)), z, z, z, 0, 0, 0, tangent=False)[0]
    K = skew(axis)
    factors = [(zero, zero, K @ K, np.zeros(3)), (zero, zero, K, np.zeros(3))]
    if translates(solid):
        factors += [(zero, zero, zero, e) for e in np.eye(3)]
    loads = [rest - solid.evaluate_factors(f, z, z, z, 0, 0, 0, tangent=False)[0] for f in factors]
    return loads + ([-rest] if np.any(rest) else [])


def _orthonormal(vectors, M, kinds):
    """M-orthonormal Gram-Schmidt (twice) in order, dropping dependent vectors (:data:`DEFLATION`)."""
    kept, names = [], []
    for x, kind in zip(vectors, kinds):
        length = np.sqrt(x @ (M @ x))
        if not length > 0:
            continue
        y = x / length
        for _ in range(2):
            if kept:
                Q = np.column_stack(kept)
                y = y - Q @ (Q.T @ (M @ y))
        rest = np.sqrt(y @ (M @ y))
        if rest > DEFLATION:
            kept.append(y / rest)
            names.append(kind)
    return np.column_stack(kept), names


def build_basis(solid, modes, derivatives="static", speed=0.0, axis=(0.0, 0.0, 1.0)):
    """The reduction basis of ``solid`` (see the module docstring).

    Parameters
    ----------
    solid : flexdyn.models.solid.SolidModel
    modes : int
        Vibration modes; at most ``ndof - 1``.
    derivatives : {"static", "loads", "none"}
        What follows the modes: load responses and static derivatives, load responses only, nothing.
    speed : float
        Constant spin (rad/s) about ``axis`` of the reference state.
    axis : (3,) array_like
        Unit spin axis (body components).

    Returns
    -------
    Basis

    Raises
    ------
    SceneError
        When ``modes`` exceeds what the mesh has (``reduced.modes``).
    """
    n = solid.ndof
    if not 1 <= modes <= n - 1:
        raise SceneError(f"{modes} modes asked for, but the mesh has {n} free coordinates: at most {n - 1} "
                         "modes are available", key="reduced.modes")
    if derivatives not in DERIVATIVES:
        raise SceneError(f"expected one of {', '.join(DERIVATIVES)}, got {derivatives!r}", key="reduced.derivatives")
    if speed and not set(solid.terms) & {"centrifugal_r0", "centrifugal_d"}:
        raise SceneError(f"a basis about the spin at {speed:g} rad/s needs the centrifugal terms, which this "
                         "motion or terms.drop leaves out", key="reduced.speed")
    axis = np.asarray(axis, float)
    frame = FrameState(0.0, speed * axis, np.zeros(3), np.eye(3), np.zeros(3))
    frozen = _Frozen(solid, frame)
    z = np.zeros(n)
    steady, K = static_equilibrium(frozen, 0.0, tangent=True) if speed else (z, None)
    if K is None:
        K = frozen.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)[1]
    M = frozen.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1]
    K, M = sp.csc_matrix(K), sp.csr_matrix(M)
    lu = factorize(K)
    start = np.random.default_rng(12345).standard_normal(n)
    inverse = LinearOperator(K.shape, matvec=lambda b: lu.solve(np.asarray(b).ravel()), dtype=float)
    w2, phi = eigsh(K, k=modes, M=M, sigma=0.0, which="LM", OPinv=inverse, v0=start, tol=1e-12)
    order = np.argsort(w2)
    w2, phi = w2[order], phi[:, order]
    vectors, kinds = list(phi.T), ["mode"] * modes
    if derivatives != "none":
        loads = [lu.solve(f) for f in _frame_loads(solid, axis)]
        loads += [lu.solve(M @ x) for x in loads]  # the second Krylov vectors: softening and first dynamic correction
        vectors += loads + ([steady] if speed else [])
        kinds += ["load"] * len(loads) + (["steady"] if speed else [])
    if derivatives == "static":
        for j in range(modes):
            t = 0.01 * solid.size / np.abs(phi[:, j]).max()
            dK = (frozen.evaluate(0.0, steady + t * phi[:, j], z, z, 1.0, 0.0, 0.0)[1]
                  - frozen.evaluate(0.0, steady - t * phi[:, j], z, z, 1.0, 0.0, 0.0)[1]) / (2 * t)
            for i in range(j + 1):
                vectors.append(-lu.solve(dK @ phi[:, i]))
                kinds.append("derivative")
    Phi, kinds = _orthonormal(vectors, M, kinds)
    return Basis(Phi, np.sign(w2) * np.sqrt(np.abs(w2)), kinds, steady)
