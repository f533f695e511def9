"""A solid reduced to a few coordinates, ``u = Phi eta``: the Galerkin projection of Eqs. (44)-(50).

The coordinates ``eta`` are the amplitudes of the basis vectors of
:mod:`flexdyn.models.reduced.basis`, the paper's assumed deflection forms
``gamma_j`` (Eq. 30) built from the mesh.  Every inertia term of Eq. (44) on the
solid is the scalar mass (or its moments) times a 3x3 factor of the frame
(:meth:`flexdyn.models.solid.SolidModel.frame_factors`), so it projects to
constant reduced operators, with ``X_c`` the component-``c`` nodal fields of the
basis (nnodes, N), ``M_s`` the scalar mass and ``m0, m1`` its moments:

    G_cd = X_c^T M_s X_d   (N x N; a factor B acts as sum_cd B_cd G_cd),
    h_cd = X_c^T m1[:, d]  (N; the terms on r0),
    b_c  = X_c^T m0        (N; base translation and gravity),

and the residual is

    R = sum_cd (G_cd a [relative inertia] + (2[w~])_cd G_cd eta' + ([w~'] + [w~]^2)_cd G_cd eta
                + ([w~'] + [w~]^2)_cd h_cd) + sum_c base_c b_c + f(eta) - Phi^T Q,

with the mass ``sum_c G_cc = I`` (the basis is mass-orthonormal), ``Phi^T Q`` the
projected follower loads plus the dead loads ``sum_cd A_cd D_cd`` with ``D_cd = X_c^T f_d``
(the inertial component ``d`` of the nodal dead forces turned onto body axis ``c`` by the
attitude ``A(t)``; the basis holds their static responses), and ``f`` the exact
projection of the SVK force (:mod:`flexdyn.models.reduced.tensors`).  The
outputs are those of the full solid on the expanded field ``Phi eta``: probes,
the largest displacement, the inverted-element test, the peak stress and the VTK
fields with strains and stresses; the largest displacement and the peak stress
of many states at once (:mod:`flexdyn.models.reduced.outputs`: exactly, and on a large
mesh the peak stress exactly for the few states recovered, chosen on stated assumptions).  About a fixed axis with a compiled rate law the model
steps on the compiled time loop (:mod:`flexdyn.models.reduced.kernels`).
"""

from collections import Counter

import numpy as np

from ...errors import SceneError
from ...solvers.equilibrium import deflected_equilibrium
from ..damping import structural_damping
from ..protocol import VectorSpaceDefaults
from ...kinematics.motion import AxisSpin, axis_attitude
from ...kinematics.translation import ConstantAcceleration
from ...kinematics.rotations import cross, skew
from ..solid.frame_factors import FrameFactors
from . import kernels
from .basis import FrameAxes, build_basis
from .ecsw import ecsw_kernel, ecsw_warnings
from .expansion import Expansion
from .outputs import LargestDisplacement, PeakStress
from .residual import frame_operators, residual
from .tensors import operators, project

__all__ = ["ReducedModel", "operators", "ORTHONORMAL"]

#: Largest entry of ``Phi^T M Phi - I`` for which the reduced mass is taken as the identity.
ORTHONORMAL = 1e-10
#: The gradient bound ``s`` below which :meth:`ReducedModel.smallest_jacobian` returns ``(1 - s)^3``.
PROVEN = 0.5


class ReducedModel(VectorSpaceDefaults):
    """Residual and dense tangents of a solid reduced to the basis ``Phi``.

    Parameters
    ----------
    solid : flexdyn.models.solid.SolidModel
        The full model on the same mesh: the frame factors, the outputs and the operators.
    Phi : (ndof, N) array
        Mass-orthonormal basis in the solid's free coordinates.
    elastic : flexdyn.models.reduced.tensors.ElasticTensors, optional
        The projected elastic force; computed from ``solid`` when omitted.
    ops : tuple, optional
        ``(G, h, b, load)`` of :func:`operators`; computed when omitted.
    warnings : list of str, optional
        Messages of the set-up (a rebuilt file ...), added to the solid's.
    expansion : flexdyn.models.reduced.expansion.Expansion, optional
        What the outputs read of the basis on the mesh; made from ``solid`` when omitted (a saved
        model's file holds it).
    """

    #: the structural damping of a run (:mod:`flexdyn.models.damping`; set by ``from_scene``), or None
    damping = None

    def __init__(self, solid, Phi, elastic=None, ops=None, warnings=(), expansion=None):
        self.solid, self.Phi, self.motion = solid, Phi, solid.motion
        self.ndof = Phi.shape[1]
        self.expansion = Expansion.of(solid, Phi) if expansion is None else expansion
        self.fields = self.expansion.fields  # (nnodes, 3, N)
        self.elastic = elastic or project(solid.kernel, np.moveaxis(self.fields, -1, 0))
        self.G, self.h, self.b, self.load = ops or operators(solid, Phi)
        # the dead load's projection D_cdj = X_c^T f_d (inertial component d on body axis c), or None
        self.dead = None if solid.dead_load is None else np.einsum("ncj,nd->cdj", self.fields, solid.dead_load)
        n = self.ndof
        self.mass = np.einsum("ccjk->jk", self.G)
        if np.abs(self.mass - np.eye(n)).max() <= ORTHONORMAL:  # the basis is mass-orthonormal: M = I exactly
            self.mass = np.eye(n)
        self._G9, self._h9 = self.G.reshape(9, n * n), self.h.reshape(9, n)  # one product per factor
        self.terms, self.probe_names = solid.terms, solid.probe_names
        self._on = set(self.terms)
        self._frame_key = None
        self.basis = self.hyper = self.recipe = None  # what built the basis, the ECSW selection, the recipe (see build)
        self.file = None  # the saved model it was read from (flexdyn.models.reduced.store)
        self.estimate = None  # the error estimate of a scene's run (flexdyn.models.reduced.estimate.RunEstimate)
        self._compiled = None  # (motion, compiled_kernel()'s result) of the last call
        self.warnings = list(solid.warnings) + list(warnings)
        self._probe, H = self.expansion.probe, self.expansion.gradients
        self._stress = PeakStress(solid, H)  # the full-field outputs over blocks of states
        self._gradient_norms = self._stress.gradient_norms  # max over the points of |H_j|_F
        self._largest = LargestDisplacement(self.fields, solid.X)

    @classmethod
    def build(cls, solid, modes, derivatives="static", speed=0.0, warnings=(), quadrature="exact", axes=None,
              solver="auto", progress=None):
        """Basis and tensors from the full solid (:func:`flexdyn.models.reduced.basis.build_basis`);
        ``quadrature``: the tensors on every element ("exact") or on the elements and weights of
        :func:`flexdyn.models.reduced.ecsw.ecsw_kernel` ("ecsw"), whose choice is in ``model.hyper``;
        ``axes``: the directions of the frame's rotation the basis answers (default
        :meth:`FrameAxes.of` the solid's motion, all three directions for a motion without a fixed axis);
        ``solver``, ``progress``: as :func:`~flexdyn.models.reduced.basis.build_basis`'s."""
        axes = FrameAxes.of(solid.motion) if axes is None else axes
        basis = build_basis(solid, modes, derivatives, speed, axes, solver, progress)
        say = progress or (lambda message: None)
        say(f"the basis: {basis.vectors.shape[1]} vectors")
        elastic, hyper = None, None
        if quadrature == "ecsw":
            fields = np.stack([solid.field(basis.vectors[:, j]) for j in range(basis.vectors.shape[1])])
            weighted, hyper = ecsw_kernel(solid.kernel, fields, solid.size)
            elastic = project(weighted, fields)
            say(f"ECSW: {hyper['elements']} of {hyper['of']} elements, training residual {hyper['residual']:.2e}")
        model = cls(solid, basis.vectors, elastic, warnings=list(warnings) + ecsw_warnings(hyper))
        model.basis, model.hyper = basis, hyper
        model.recipe = {"modes": len(basis.frequencies), "derivatives": derivatives, "speed": float(speed),
                        "quadrature": quadrature, "frame_axes": axes.describe()}
        return model

    @classmethod
    def from_scene(cls, scene, motion, frame_terms=None):
        """The reduced model of a scene's ``[reduced]`` table: a matching saved model, or built anew;
        ``frame_terms`` as :meth:`SolidModel.from_scene`'s (a system's body names every one)."""
        from .store import reduced_from_scene

        model = reduced_from_scene(cls, scene, motion, frame_terms)
        model.damping = structural_damping(model, scene.damping, scene.source)
        return model

    # -- the model interface --------------------------------------------------------------

    def _operator(self, B):
        """``sum_cd B_cd G_cd`` (N, N)."""
        return (B.ravel() @ self._G9).reshape(self.ndof, self.ndof)

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (N per coordinate) and the dense ``cq dR/dq + cv dR/dv + ca dR/da``."""
        if self._frame_key != (t, self.motion):  # Newton evaluates each time several times
            self._frame_key = (t, self.motion)
            frame = self.motion.frame(t)
            self._frame = self._frame_operators(self.solid.factors_in(frame), self.applied_load(frame.attitude))
        r, J = self._evaluate(self._frame, q, v, a, cq, cv, ca, tangent)
        return (r, J) if self.damping is None else self.damping.add(r, J, v, cv)

    def evaluate_in_frame(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """:meth:`evaluate` in a given :class:`flexdyn.kinematics.motion.FrameState`."""
        operators = self._frame_operators(self.solid.factors_in(frame), self.applied_load(frame.attitude))
        return self._evaluate(operators, q, v, a, cq, cv, ca, tangent)

    def applied_load(self, attitude):
        """The projected applied forces (N): the follower loads plus the dead loads turned by ``attitude``
        (``A``: body components = ``A @`` inertial ones), ``sum_cd A_cd D_cd`` (:meth:`SolidModel.applied_load`
        projected)."""
        return self.load if self.dead is None else self.load + np.einsum("cd,cdj->j", attitude, self.dead)

    def frame_rows(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """The reduced body in a system (:class:`flexdyn.models.protocol.FrameRows`), built with every frame
        term and without gravity (the system folds it into ``frame.base_acceleration``).

        With the first moment ``s = s0 + b q``, the inertia dyadic ``I = tr(P) 1 - P`` of
        ``P = int rho rho rho^T = P0 + E(q) + E(q)^T + Q(q, q)``, ``E(x)_cd = int rho d_c(x) r0_d = h_cd . x``
        and ``Q(x, y)_cd = int rho d_c(x) d_d(y) = x . G_cd y`` (the reduced operators), ``C = E(q')^T +
        Q(q, q')`` and ``D = E(q'')^T + Q(q, q'')``, Eq. (51) on the frame's partial velocities is the free
        solid's (:mod:`flexdyn.models.solid.free`):

            F = m a0 + w' x s + w x (w x s) + 2 w x s' + s'' - F_load
            M = s x a0 + I w' + w x I w + 2 (w tr C - C^T w) + eps : D - M_load(q).

        Every term is of degree two at most in ``(q, q', q'', s)`` jointly, so its derivatives are central
        differences of unit step, exact (as are those of the rows by ``s``).
        """
        from ..protocol import FrameRows

        if self.dead is not None:
            raise SceneError("a reduced body in a system takes body-fixed (follower) loads only; dead loads "
                             "(loads.frame = 'inertial') are not available there yet", key="loads.frame")
        r, J = self.evaluate_in_frame(frame, q, v, a, cq, cv, ca, tangent)
        s = np.concatenate([frame.omega, frame.omega_dot, frame.base_acceleration])
        if not tangent:
            return FrameRows(r, None, self._wrench(q[None], v[None], a[None], s[None])[0], None, None, None)
        n = self.ndof
        # the state, then q, v, a +- (cq, cv, ca) e_j, then s +- e_k: one batch of wrenches
        E, I9 = np.eye(n), np.eye(9)
        steps = np.concatenate([np.zeros((1, n)), E, -E, np.zeros((18, n))])
        S = np.concatenate([np.zeros((1 + 2 * n, 9)), I9, -I9]) + s
        W = self._wrench(q + cq * steps, v + cv * steps, a + ca * steps, S)
        WJ = 0.5 * (W[1:1 + n] - W[1 + n:1 + 2 * n]).T
        Ws = 0.5 * (W[1 + 2 * n:10 + 2 * n] - W[10 + 2 * n:]).T
        rs = np.column_stack([0.5 * (self._frame_part(q, v, s + I9[k]) - self._frame_part(q, v, s - I9[k]))
                              for k in range(9)])
        return FrameRows(r, J, W[0], WJ, rs, Ws)

    def _frame_part(self, q, v, s):
        """The rows' part that depends on the frame state ``s``: ``C v + D q + constant``."""
        C, D, constant = self._frame_operators(self.solid.frame_factors(s[:3], s[3:6], s[6:]))
        return C @ v + D @ q + constant

    def _wrench_constants(self):
        """``(m, s0, P0, F_load, M0, M1, Gj)`` of :meth:`_wrench` (computed once)."""
        if self._frame_constants is None:
            solid = self.solid
            fields, load = self.fields, solid.load
            moments = np.cross(fields.transpose(2, 0, 1), load[None]).sum(axis=1)  # (N, 3): sum_n X_nj x f_n
            self._frame_constants = (float(solid.m0.sum()), solid.m1.sum(axis=0), solid.m1.T @ solid.X,
                                     load.sum(axis=0), np.cross(solid.X, load).sum(axis=0), moments.T,
                                     self.G.transpose(2, 0, 1, 3).reshape(self.ndof, -1))  # (N, 9 N)
        return self._frame_constants

    def frame_kernel(self):
        """:meth:`frame_rows` compiled: ``(kind, data, header)`` of
        :func:`flexdyn.models.reduced.kernels.reduced_arrays`, or why not."""
        from ..protocol import FRAME_TERMS

        if not kernels.available:
            return "numba is not installed"
        missing = [t for t in FRAME_TERMS if t not in self._on]
        if missing or "gravity" in self._on and np.any(self.solid.gravity) or self.dead is not None:
            return "a system's reduced body is built with every frame term, without gravity or dead loads"
        m, s0, P0, F_load, M0, M1, _ = self._wrench_constants()
        return kernels.reduced_arrays(m, s0, P0, F_load, M0, M1, self.b, self.h, self.G, self.mass,
                                             self.load, self.elastic if "elastic" in self._on else None,
                                             "relative_inertia" in self._on)

    def _wrench(self, q, v, a, s):
        """The wrench ``(F, M)`` of a batch of states (rows of ``q, v, a`` and of the frame states ``s``)."""
        m, s0, P0, F_load, M0, M1, Gj = self._wrench_constants()
        w, wd, e = s[:, :3], s[:, 3:6], s[:, 6:]
        h, b = self.h, self.b

        def E(x):
            return np.einsum("cdj,bj->bcd", h, x)

        def Q(x, y):
            return np.einsum("bik,bk->bi", (x @ Gj).reshape(len(x), 9, -1), y).reshape(-1, 3, 3)

        def turn(A, x):
            return np.einsum("bij,bj->bi", A, x)

        first = s0 + q @ b.T
        Eq = E(q)
        P = P0 + Eq + np.swapaxes(Eq, 1, 2) + Q(q, q)
        trace = np.einsum("bii->b", P)
        inertia = trace[:, None, None] * np.eye(3) - P
        C = np.swapaxes(E(v), 1, 2) + Q(q, v)
        D = np.swapaxes(E(a), 1, 2) + Q(q, a)
        Iwd, Iw = turn(inertia, wd), turn(inertia, w)
        F = m * e + cross(wd, first) + cross(w, cross(w, first)) + 2.0 * cross(w, v @ b.T) + a @ b.T
        M = (cross(first, e) + Iwd + cross(w, Iw) + 2.0 * (w * np.einsum("bii->b", C)[:, None]
                                                              - np.einsum("bij,bi->bj", C, w))
             + np.stack([D[:, 1, 2] - D[:, 2, 1], D[:, 2, 0] - D[:, 0, 2], D[:, 0, 1] - D[:, 1, 0]], axis=1)
             - M0 - q @ M1.T)
        return np.concatenate([F - F_load, M], axis=1)

    _frame_constants = None

    def attachment(self, at, source=None, key=None):
        """The solid's attachment (:meth:`flexdyn.models.solid.SolidModel.attachment`: a material point or a
        named boundary's section) on the reduced coordinates, ``u = Phi eta``.  The basis holds no static
        response to the force and moment a child puts there: Example 1's reduced blade split at mid-span
        differs from the unsplit one by 5 % of the tip deflection with 4 modes, 2.4 % with 8 (the solid
        split: 0.27 %, tests/test_system_attachment.py)."""
        from ..protocol import Attachment

        att = self.solid.attachment(at, source, key)
        return Attachment(att.x0, att.N @ self.Phi, att.G @ self.Phi, att.S @ self.Phi)

    def evaluate_factors(self, factors, q, v, a, cq, cv, ca, tangent=True):
        """:meth:`evaluate` with the solid's frame factors (:meth:`SolidModel.frame_factors`) given, the
        follower loads only (as :meth:`SolidModel.evaluate_factors` without its ``load``)."""
        return self._evaluate(self._frame_operators(factors), q, v, a, cq, cv, ca, tangent)

    def _frame_operators(self, factors, load=None):
        """The reduced Coriolis operator, the operator on ``eta`` and the constant forces of a frame;
        ``load``: the projected applied forces (:meth:`applied_load`), the follower loads when omitted."""
        return frame_operators(factors, self._G9, self._h9, self.b, self.load if load is None else load,
                               (self.ndof, self.ndof))

    def _evaluate(self, frame, q, v, a, cq, cv, ca, tangent):
        """:func:`flexdyn.models.reduced.residual.residual` of the frame's operators."""
        return residual(frame, q, v, a, self.mass if "relative_inertia" in self._on else None,
                        self.elastic.force if "elastic" in self._on else None, cq, cv, ca, tangent)

    def residual(self, t, q, v, a):
        """Residual ``-(Q + Q* + Q^E)`` of Eq. (50), projected."""
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0, tangent=False)[0]

    def compiled_kernel(self):
        """``(kernel, data, header)`` of :mod:`flexdyn.models.reduced.kernels` for the compiled time loop,
        or a sentence saying why this model steps on the Python loop: a motion without a compiled rate
        law (tables, callables, moving axes) or a base path other than a constant acceleration; gravity
        and a constant base acceleration turn with the attitude as a dead load does.  Kept for the model's
        motion: a run asks twice (which loop, then the loop itself)."""
        if self._compiled is None or self._compiled[0] is not self.motion:
            self._compiled = (self.motion, self._compiled_kernel())
        return self._compiled[1]

    def _compiled_kernel(self):
        if self.damping is not None:
            return "structural damping (damping.*) has no compiled form"
        if kernels.evaluate is None:
            return "numba is not installed"
        parameters = self.motion.spin_parameters() if isinstance(self.motion, AxisSpin) else None
        if parameters is None:
            return f"the motion {type(self.motion).__name__} has no compiled form"
        translating = "base_translation" in self._on and self.motion.translating
        if translating and not isinstance(self.motion.path, ConstantAcceleration):
            return f"the reduced model's base motion {type(self.motion.path).__name__} has no compiled form"
        axis, zero = np.asarray(self.motion.axis, dtype=float), np.zeros(3)
        coriolis, on_d, on_r0, _ = self.solid.frame_factors(axis, zero, zero)  # the factors of w and w^2
        C1, D2, h2 = self._operator(coriolis), self._operator(on_d), on_r0.ravel() @ self._h9
        _, on_d, on_r0, _ = self.solid.frame_factors(zero, axis, zero)  # those of w'
        D1, h1 = self._operator(on_d), on_r0.ravel() @ self._h9
        # gravity and a constant base acceleration a0 act as the dead load (A (g - a0)) . b (Eq. 44's base term)
        inertial = (self.solid.gravity if "gravity" in self._on else zero) - (
            self.motion.path.acceleration(0.0) if translating else zero)
        dead = None
        if self.dead is not None or np.any(inertial):  # A(theta) = P + cos(theta) C + sin(theta) S
            at = [axis_attitude(axis, theta) for theta in (0.0, np.pi, 0.5 * np.pi)]
            P, C = 0.5 * (at[0] + at[1]), 0.5 * (at[0] - at[1])
            dead = np.stack([self.applied_load(X) - self.load + (X @ inertial) @ self.b for X in (P, C, at[2] - P)])
        data, header = kernels.pack(parameters, self.mass, C1, D2, D1, h2, h1, self.load,
                                    self.elastic if "elastic" in self._on else None,
                                    "relative_inertia" in self._on, dead)
        return kernels.evaluate, data, header

    # -- what runs report -------------------------------------------------------------------

    @property
    def reduction(self):
        """The reduction as a run's ``summary.json`` records it: the coordinates, the count of each kind of
        basis vector (``mode``: vibration modes, ``load``: frame-load responses, ``steady``: the steady
        state, ``derivative``: static derivatives), the recipe (``modes``, ``derivatives``, ``speed``
        rad/s, ``quadrature``, ``frame_axes``: the directions of ``w`` and ``w'`` whose frame loads the
        basis answers, :class:`~flexdyn.models.reduced.basis.FrameAxes`), the ECSW selection
        (``elements`` kept ``of`` all, the training ``residual`` against its ``tolerance``) or None,
        the saved file it came from or None (built for the run), and the error estimate of the run or None
        (:func:`flexdyn.models.reduced.estimate.estimate`: ``error``, its ``static`` and ``dynamic`` parts,
        relative to the largest displacement, against ``tolerance``), and ``full_solid``: ``"built"`` (the
        model built for the run, or read from a file without its outputs' arrays), ``"not built"``, or what
        first needed it (:class:`flexdyn.models.reduced.store.SavedSolid`)."""
        facts = {"coordinates": self.ndof, "kinds": dict(Counter(self.basis.kinds)) if self.basis else None,
                 **(self.recipe or {}), "ecsw": self.hyper, "file": self.file,
                 "estimate": self.estimate.facts() if self.estimate else None}  # before full_solid: it may build it
        return {**facts, "full_solid": getattr(self.solid, "full_solid", "built")}  # a SavedSolid says

    def observe(self, t, Q, V):
        """The recorded states to the error estimate (:class:`flexdyn.models.reduced.estimate.RunEstimate`),
        whose warning joins :attr:`warnings` once it exceeds ``reduced.tolerance``."""
        if self.estimate:
            self.estimate.observe(t, Q, V)

    @property
    def warnings(self):
        """The set-up's messages, and the error estimate's warning once the run has been observed."""
        late = self.estimate.warning() if self.estimate and self.estimate.observed else None
        return self._warnings + ([late] if late else [])

    @warnings.setter
    def warnings(self, value):
        self._warnings = list(value)

    def expand(self, q):
        """The solid's coordinates ``Phi q``."""
        return self.Phi @ q

    def probe(self, q):
        """Body-frame displacements ``(u, v, w)`` of each probe on the full field, (n_probes, 3), m."""
        return (self._probe @ q).reshape(-1, 3)

    def probe_history(self, Q):
        """:meth:`probe` of each row of ``Q`` (m, ndof): shape (m, n_probes, 3)."""
        return (np.asarray(Q) @ self._probe.T).reshape(len(Q), -1, 3)

    def max_displacement(self, q):
        """Largest nodal displacement magnitude of the full field (m)."""
        return float(self._largest(np.asarray(q, dtype=float)[None])[0])

    def max_displacement_history(self, Q):
        """:meth:`max_displacement` of each row of ``Q`` (m, ndof), shape (m,): exact, the groups of nodes
        that cannot hold the maximum skipped (:class:`flexdyn.models.reduced.outputs.LargestDisplacement`)."""
        return self._largest(Q)

    #: None, or the solid's message that an element has turned inside out, from :meth:`smallest_jacobian`.
    check_state = FrameFactors.check_state

    def first_inadmissible(self, t, Q):
        """:meth:`VectorSpaceDefaults.first_inadmissible`, with the bound of :meth:`smallest_jacobian`
        over all rows at once: only rows whose bound does not prove ``det F > 0`` are checked."""
        if self.solid.strain == "linear":
            return None
        for i in np.flatnonzero(np.abs(Q) @ self._gradient_norms >= PROVEN):
            message = self.check_state(float(t[i]), Q[i])
            if message:
                return int(i), message
        return None

    def smallest_jacobian(self, q):
        """The smallest ``det F`` over the quadrature points (:meth:`SolidModel.smallest_jacobian`), or a
        positive lower bound of it when no element can be inverted: with ``s = sum_j |q_j| max |H_j|_F``
        (the largest gradient norm of each basis vector over the points), ``|H|_2 <= s`` everywhere,
        and ``s < 1`` gives ``det F >= (1 - s)^3 > 0`` without evaluating the points."""
        if self.solid.strain == "linear":
            return None
        bound = float(self._gradient_norms @ np.abs(q))
        if bound < PROVEN:
            return (1.0 - bound) ** 3
        F = (self._stress.gradients @ q).reshape(-1, 3, 3) + np.eye(3)
        return float(np.linalg.det(F).min())

    @property
    def frame_motion(self):
        """The prescribed motion: the body frame follows it."""
        return self.motion

    @property
    def summary_facts(self):
        """``summary.json``'s ``reduction`` (:attr:`reduction`)."""
        return {"reduction": self.reduction}

    @property
    def size(self):
        """The largest extent of the undeformed body (m)."""
        return self.solid.size

    @property
    def coordinate_kinds(self):
        return ("displacement",) * self.ndof

    @property
    def coordinate_scales(self):
        """The change of each modal coordinate that moves the farthest node by 1 m: ``1 / max |phi_j|``
        (Newton's convergence test then measures the corrections in metres of the expanded field)."""
        return 1.0 / np.abs(self.fields).max(axis=(0, 1))

    def strain_energy(self, q):
        """Elastic energy (J), exact for the SVK body on the expanded field."""
        return self.elastic.energy(q)

    def jacobi_integral(self, q, v, omega):
        """``T2 - T0 + U - Q.q`` (J) at a constant rate ``omega`` (:meth:`SolidModel.jacobi_integral`)."""
        W = skew(self.solid.motion.axis * omega)
        W2 = W @ W
        T0 = -(W2.ravel() @ self._h9 @ q + 0.5 * q @ self._operator(W2) @ q)
        return 0.5 * v @ self.mass @ v - T0 + self.strain_energy(q) - self.load @ q

    @property
    def stress_measure(self):
        """The solid's (the stresses are recovered from the expanded field)."""
        return self.solid.stress_measure

    def peak_stress(self, q):
        """The solid's peak von Mises stress and where (:meth:`SolidModel.peak_stress`) on ``Phi q``."""
        return self._stress(q)

    def largest_peak_stress(self, Q, above):
        """``(k, value, position)`` of the first row of ``Q`` (m, ndof) with the largest :meth:`peak_stress`,
        if that exceeds ``above`` (Pa), else None: all rows at once
        (:meth:`flexdyn.models.reduced.outputs.PeakStress.largest`)."""
        return self._stress.largest(Q, above)

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: :meth:`initial_displacement` and zero velocities (the protocol's member)."""
        return self.initial_displacement(shape, amplitude, t), np.zeros(self.ndof)

    def initial_displacement(self, shape, amplitude, t=0.0):
        """The solid's initial deflection (:meth:`SolidModel.initial_displacement`) in the reduced space:
        the holding load and the measuring row projected on the basis."""
        if shape == "none" or amplitude == 0.0:
            return np.zeros(self.ndof)
        load, probe = self.solid.holding_load(shape)
        return deflected_equilibrium(self, self.Phi.T @ load, self.Phi.T @ probe, amplitude, t)

    def vtk_geometry(self):
        """The solid's mesh (:meth:`SolidModel.vtk_geometry`)."""
        return self.solid.vtk_geometry()

    def vtk_fields(self, q, v):
        """The solid's point and cell data of the expanded field ``Phi q``, ``Phi v``."""
        return self.solid.vtk_fields(self.Phi @ q, self.Phi @ v)
