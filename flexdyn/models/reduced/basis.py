"""The reduction basis of a solid: vibration modes, static load responses and static derivatives.

The basis ``Phi`` (columns in the solid's free coordinates) is built from the
tangents of the full model at the reference state ``u_s``: the rest state, or
the steady state at the constant spin ``reduced.speed`` (the centrifugal load
against the elastic force, with its geometric stiffness and the centrifugal
softening ``[w~]^2`` in ``K``).  With ``K`` and ``M`` there, the basis is, in order:

1. the ``modes`` lowest vibration modes, ``K phi = w^2 M phi`` (shift-invert about 0, with capped
   restarts and a dense fallback: :func:`flexdyn.solvers.eigen.lowest_modes`; or, on a mesh whose
   factors do not fit, ``reduced.solver``, subspace iteration on preconditioned conjugate gradients:
   :func:`flexdyn.solvers.iterative.lowest_modes`, as are then every solve with ``K`` below);
2. (``derivatives`` "static" or "loads") the static responses ``K^-1 f`` to the
   loads the frame puts on the undeformed body (Eq. 44's terms on ``r0``): the
   centrifugal loads ``m1 [w~]^2`` and the Euler loads ``m1 [w'~]`` over every
   direction the motion's ``w`` and ``w'`` take (:class:`FrameAxes`).  About a fixed
   axis ``k`` these are ``m1 [k~]^2`` and ``m1 [k~]`` (whatever the rate law, so that
   one basis serves a run and a mode sweep); when ``w`` spans the orthonormal
   directions ``u_i`` (a precession, a table of ``w``), ``[w~]^2 = sum_ij w_i w_j
   (u_i u_j^T - delta_ij 1)`` spans the symmetric factors ``sym(u_i u_j^T) -
   delta_ij 1``, ``i <= j``, and ``[w'~]`` the factors ``[v~]`` of the directions
   ``v`` of ``w'``: every frame load of the run is a combination of these, none left out;
   the base translation (three directions, when the base translates or gravity
   acts), the applied loads (a dead load's nodal field along each body axis, as ``A(t)``
   turns it), then for each of them the second Krylov vector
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

from ...errors import SceneError
from ...kinematics.motion import AxisSpin, FrameState
from ...kinematics.moving_axis import Precession
from ...kinematics.rotations import skew
from ...solvers import iterative
from ...solvers.eigen import lowest_modes
from ...solvers.equilibrium import static_equilibrium
from ...solvers.linear import factorize
from .tensors import LARGEST

__all__ = ["Basis", "FrameAxes", "build_basis", "stiffness_solver", "translates", "skew", "DERIVATIVES", "DEFLATION",
           "MAX_MODES", "SOLVERS", "ITERATIVE_FROM"]

#: Most vibration modes a basis whose count is chosen (``reduced.modes = 0``) takes (fewer when its
#: vectors would pass the tensors' :data:`~flexdyn.models.reduced.tensors.LARGEST`).
MAX_MODES = 8
#: Choices of ``reduced.derivatives``.
DERIVATIVES = ("static", "loads", "none")
#: Choices of ``reduced.solver``: how the basis solves with the stiffness (:func:`stiffness_solver`).
SOLVERS = ("auto", "direct", "iterative")
#: Free coordinates from which ``reduced.solver = "auto"`` solves without factors.  The direct
#: factorization of Example 1's refined solid took 5.3 GB of a 163 s reduction at 162k unknowns
#: and would take ~40 GB at 1.06M (the fill of a 3D mesh grows faster than its unknowns); the
#: iterative solves take memory in proportion to the stiffness.
ITERATIVE_FROM = 300_000
#: Relative M-norm below which a basis vector is linearly dependent on the previous ones.
DEFLATION = 1e-8
#: Times sampled over a run for the directions of a motion's ``w`` and ``w'`` (:meth:`FrameAxes.of`).
SAMPLES = 2001
#: Singular value of the samples, relative to the largest, below which a direction does not move.
STILL = 1e-9


@dataclass
class FrameAxes:
    """The directions (body components) the frame's angular velocity and acceleration take.

    Attributes
    ----------
    rates, accelerations : (k, 3) arrays
        Orthonormal directions spanning ``w(t)`` and ``w'(t)`` over the run (k = 0 to 3).
    spin : (3,) array or None
        The motion's spin axis, about which ``reduced.speed`` turns the reference state; None
        for a motion without one (a table or callable of ``w``).
    """

    rates: np.ndarray
    accelerations: np.ndarray
    spin: np.ndarray = None

    @classmethod
    def about(cls, axis):
        """A spin about the fixed ``axis``: its one direction, whatever the rate law."""
        k = np.asarray(axis, dtype=float)[None]
        return cls(k, k, k[0])

    @classmethod
    def of(cls, motion, end=None):
        """The directions of ``motion`` (a :class:`flexdyn.kinematics.motion.RigidMotion`) over ``[0, end]`` s.

        A fixed-axis spin has its axis (:meth:`about`).  Any other motion is sampled at
        :data:`SAMPLES` times (a spline table's ``w`` is a combination of its rows, so the samples
        span what the table does) and its directions are the singular vectors of the samples above
        :data:`STILL`; with ``end`` None (the Python API, no run length) all three directions.
        """
        if isinstance(motion, AxisSpin):
            return cls.about(motion.axis)
        spin = motion.axis if isinstance(motion, Precession) else None
        if end is None:
            return cls(np.eye(3), np.eye(3), spin)
        t = np.linspace(0.0, float(end), SAMPLES)
        return cls(_span([motion.omega(s) for s in t]), _span([motion.omega_dot(s) for s in t]), spin)

    def factors(self):
        """The factors ``B`` of the frame loads ``m1 B`` (module docstring): centrifugal, then Euler."""
        u = self.rates
        centrifugal = [0.5 * (np.outer(u[i], u[j]) + np.outer(u[j], u[i])) - (i == j) * np.eye(3)
                       for i in range(len(u)) for j in range(i, len(u))]
        return centrifugal + [skew(v) for v in self.accelerations]

    def describe(self):
        """Plain data for ``summary.json`` (``reduction``) and a saved model's fingerprint."""
        return {"rates": np.round(self.rates, 12).tolist(), "accelerations": np.round(self.accelerations, 12).tolist()}


def _span(samples):
    """Orthonormal directions (k, 3) spanning the rows of ``samples`` (singular values above :data:`STILL`)."""
    _, s, vt = np.linalg.svd(np.asarray(samples, dtype=float), full_matrices=False)
    if not s.size or s[0] == 0.0:
        return np.zeros((0, 3))
    kept = vt[s > STILL * s[0]]
    return np.eye(3) if len(kept) == 3 else kept  # all of space: the body axes, as plain to read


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
    next_frequency : float
        The frequency of the first mode left out (rad/s; inf when the mesh has no more), which bounds
        the reduction error (:mod:`flexdyn.models.reduced.estimate`).
    """

    vectors: np.ndarray
    frequencies: np.ndarray
    kinds: list
    steady: np.ndarray
    next_frequency: float = np.inf


class _Frozen:
    """A solid seen in one fixed frame state: the ``evaluate`` that the static solvers call."""

    def __init__(self, solid, frame):
        self.solid, self.frame, self.ndof = solid, frame, solid.ndof

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        return self.solid.evaluate_in_frame(self.frame, q, v, a, cq, cv, ca, tangent)


def translates(solid):
    """Whether the frame's origin accelerates or gravity acts: the basis then answers base translation."""
    return bool(set(solid.terms) & {"base_translation", "gravity"})


def _frame_loads(solid, axes):
    """The loads (free coordinates) the frame can put on the undeformed body, as ``-R(q = 0)``."""
    z, zero = np.zeros(solid.ndof), np.zeros((3, 3))
    rest = solid.evaluate_factors((zero, zero, zero, np.zeros(3)), z, z, z, 0, 0, 0, tangent=False)[0]
    factors = [(zero, zero, B, np.zeros(3)) for B in axes.factors()]
    if translates(solid):
        factors += [(zero, zero, zero, e) for e in np.eye(3)]
    loads = [rest - solid.evaluate_factors(f, z, z, z, 0, 0, 0, tangent=False)[0] for f in factors]
    return loads + ([-rest] if np.any(rest) else []) + _dead_loads(solid)


def _dead_loads(solid):
    """The body-frame loads a dead load can become: each inertial component's nodal field along each
    body axis (``A(t) e_d`` takes any direction; the dependent ones are dropped by Gram-Schmidt)."""
    if solid.dead_load is None:
        return []
    z, zero = np.zeros(solid.ndof), np.zeros((3, 3))
    rest = (zero, zero, zero, np.zeros(3))
    loads = []
    for d in np.flatnonzero(np.abs(solid.dead_load).max(axis=0)):
        for c in range(3):
            field = np.zeros_like(solid.dead_load)
            field[:, c] = solid.dead_load[:, d]
            loads.append(-solid.evaluate_factors(rest, z, z, z, 0, 0, 0, tangent=False, load=field)[0])
    return loads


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


def stiffness_solver(solid, solver="auto", progress=None):
    """The solver of the basis' stiffness solves: None for a direct factorization (:func:`factorize`),
    else a :class:`flexdyn.solvers.iterative.StiffnessCG` on the solid's section coarse space
    (``solver`` "iterative", or "auto" from :data:`ITERATIVE_FROM` free coordinates)."""
    if solver not in SOLVERS:
        raise SceneError(f"expected one of {', '.join(SOLVERS)}, got {solver!r}", key="reduced.solver")
    if solver == "iterative" or solver == "auto" and solid.ndof >= ITERATIVE_FROM:
        return iterative.StiffnessCG(solid.coarse_prolongation, progress=progress)
    return None


def _solve_all(lu, vectors):
    """``K^-1 x`` of each of ``vectors`` (a list), all in one block solve."""
    return list(lu.solve(np.column_stack(vectors)).T) if vectors else []


def build_basis(solid, modes, derivatives="static", speed=0.0, axes=None, solver="auto", progress=None):
    """The reduction basis of ``solid`` (see the module docstring).

    Parameters
    ----------
    solid : flexdyn.models.solid.SolidModel
    modes : int or callable
        Vibration modes, at most ``ndof - 1``; or ``modes(frequencies)``, the count chosen from the
        frequencies (rad/s, ascending) of the lowest ``k + 1`` modes at the reference state, ``k`` at most
        :data:`MAX_MODES` (it returns at most ``k``).
    derivatives : {"static", "loads", "none"}
        What follows the modes: load responses and static derivatives, load responses only, nothing.
    speed : float
        Constant spin (rad/s) about ``axes.spin`` of the reference state.
    axes : FrameAxes, optional
        The directions of the frame's ``w`` and ``w'`` (default: a spin about body z).
    solver : {"auto", "direct", "iterative"}
        How the stiffness is solved with (:func:`stiffness_solver`): its factors, or preconditioned
        conjugate gradients and subspace iteration (:mod:`flexdyn.solvers.iterative`).
    progress : callable, optional
        ``progress(message)``, called after each long stage (the console of ``flexdyn reduce``).

    Returns
    -------
    Basis

    Raises
    ------
    SceneError
        When ``modes`` exceeds what the mesh has (``reduced.modes``), or ``speed`` is not zero on a
        motion without a spin axis (``reduced.speed``).
    """
    axes = FrameAxes.about((0.0, 0.0, 1.0)) if axes is None else axes
    n = solid.ndof
    say = progress or (lambda message: None)
    linear = stiffness_solver(solid, solver, progress)
    choose = modes if callable(modes) else None
    if choose:
        modes = min(MAX_MODES, n - 2)
    if not 1 <= modes <= n - 1:
        raise SceneError(f"{modes} modes asked for, but the mesh has {n} free coordinates: at most {n - 1} "
                         "modes are available", key="reduced.modes")
    if derivatives not in DERIVATIVES:
        raise SceneError(f"expected one of {', '.join(DERIVATIVES)}, got {derivatives!r}", key="reduced.derivatives")
    if speed and not set(solid.terms) & {"centrifugal_r0", "centrifugal_d"}:
        raise SceneError(f"a basis about the spin at {speed:g} rad/s needs the centrifugal terms, which this "
                         "motion or terms.drop leaves out", key="reduced.speed")
    if speed and axes.spin is None:
        raise SceneError(f"a basis about the spin at {speed:g} rad/s needs a spin axis, which a motion given "
                         "as a table or callable of omega has not; set reduced.speed = 0", key="reduced.speed")
    spin = np.zeros(3) if axes.spin is None else np.asarray(axes.spin, float)
    frame = FrameState(0.0, speed * spin, np.zeros(3), np.eye(3), np.zeros(3))
    frozen = _Frozen(solid, frame)
    z = np.zeros(n)
    steady, K = static_equilibrium(frozen, 0.0, tangent=True, linear=linear) if speed else (z, None)
    if K is None:
        K = frozen.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)[1]
    say(f"stiffness at the reference state ({speed:g} rad/s): {n} unknowns, {K.nnz} non-zeros")
    M = frozen.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1]
    K, M = sp.csr_matrix(K), sp.csr_matrix(M)
    lu = factorize(K) if linear is None else linear.factorize(K)
    first, krylov = [], []
    if derivatives != "none":
        first = _solve_all(lu, _frame_loads(solid, axes))
        krylov = [M @ x for x in first]  # the second Krylov vectors' right-hand sides: solved with the derivatives'
        say(f"{len(first)} load responses")
    steady_kept = bool(speed) and derivatives != "none"  # the steady state u_s follows the load responses
    responses = 2 * len(first) + steady_kept  # the load responses, their second Krylov vectors, the steady state
    if choose:  # at most the coordinates the tensors are built for (before deflation)
        while modes > 1 and modes + responses + (derivatives == "static") * modes * (modes + 1) // 2 > LARGEST:
            modes -= 1
    count = min(modes + 1, n - 1)  # one more: the first mode left out
    w2, phi = lowest_modes(K, M, count, lu) if linear is None else iterative.lowest_modes(K, M, count, linear)
    say(f"{count} lowest modes: " + ", ".join(f"{np.sqrt(abs(k)):.6g}" for k in w2) + " rad/s")
    frequencies = np.sign(w2) * np.sqrt(np.abs(w2))
    if choose:
        modes = int(min(max(choose(frequencies), 1), modes))
    next_frequency = frequencies[modes] if modes < len(w2) else np.inf
    w2, phi = w2[:modes], phi[:, :modes]
    products = []  # dK/deta_j phi_i, i <= j: one tangent at a time in memory
    if derivatives == "static":
        for j in range(modes):
            t = 0.01 * solid.size / np.abs(phi[:, j]).max()
            sides = [frozen.evaluate(0.0, steady + s * t * phi[:, j], z, z, 1.0, 0.0, 0.0)[1] @ phi[:, :j + 1]
                     for s in (1.0, -1.0)]
            products += list(((sides[0] - sides[1]) / (2 * t)).T)
            say(f"tangent derivative {j + 1} of {modes}")
    solved = _solve_all(lu, krylov + products)  # one block: an iterative solver reads K once an iteration for all
    loads = first + solved[:len(krylov)] + ([steady] if steady_kept else [])
    vectors = list(phi.T) + loads + [-x for x in solved[len(krylov):]]
    kinds = (["mode"] * modes + ["load"] * (len(loads) - steady_kept) + (["steady"] if steady_kept else [])
             + ["derivative"] * len(products))
    Phi, kinds = _orthonormal(vectors, M, kinds)
    return Basis(Phi, frequencies[:modes], kinds, steady, float(next_frequency))
