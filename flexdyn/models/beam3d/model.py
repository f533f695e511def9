"""A geometrically exact (Simo-Reissner) beam in the moving body frame: Eq. (44) on 3D sections.

The beam is a reference line ``r0(s)`` (body frame, m) carrying rigid sections whose frames
``Lambda(s)`` (section -> body components) turn with the deformation.  Its unknowns at each node
are the displacement ``u`` (m, body components) and an increment ``theta`` of the section's
rotation, on the rotation group: ``Lambda = exp(theta~) Lambda_n`` with ``Lambda_n`` the attitude
of the last accepted step, which :meth:`Beam3DModel.accept` moves by ``exp(theta)`` before it
zeroes ``theta`` (the spatial form of the rigid body's update, :mod:`flexdyn.models.rigid`; the
integrator's step is then the Lie-group Newmark/generalized-alpha method of Bruls & Cardona
2010).  The speeds of the rotation unknowns are the sections' angular velocities ``w`` relative to
the body frame (body components), their rates ``w'``.

Strains (material, section frame; Simo & Vu-Quoc 1986, with the incremental update of the
curvature at the quadrature points):

    gamma = Lambda^T r' - Gamma_0,    kappa = K - K_0,    K = Lambda_n^T T(theta) theta' + K_n

(``r = r0 + u``, ``'`` the arc-length derivative, ``T`` the tangent of the exponential map,
``K_n`` the curvature of the accepted step, ``Gamma_0, K_0`` those of the undeformed line, so
that it is stress-free).  Section forces ``(N, M) = C (gamma, kappa)``, in the body frame
``n = Lambda N``, ``m = Lambda M``.  With the spatial virtual rotations ``dphi`` interpolated
like the displacements (the weak form of Simo & Vu-Quoc), the residual ``-(Q + Q* + Q^E)`` of
Eq. (50) reads at node ``j``

    R_u,j   = int N_j' n + N_j f* ds - F_j
    R_phi,j = int N_j' m - N_j (r' x n) + N_j m* ds - M_j,       R_theta,j = T(theta_j) R_phi,j

(``dphi_j = T(theta_j)^T dtheta_j``), with the inertia of Eq. (44) per unit length (ERRATA),
``x = r0 + u`` and ``Omega``, ``Omega'`` the frame's angular velocity and acceleration,

    f* = m ( A r_G'' - A g + [Omega~'] x + [Omega~]^2 x + 2 [Omega~] u' + u'' )
    m* = J (Omega' + w' + Omega x w) + (Omega + w) x J (Omega + w),    J = Lambda J_m Lambda^T

(``J_m`` the section's mass moments: the rotary inertia of the sections in the turning frame).
The tangent is the complex-step derivative of the element residuals (Squire & Trapp 1998):
exact to round-off, for any combination ``cq dR/dq + cv dR/dv + ca dR/da``, in one complex
evaluation per element coordinate.  With numba the residual, the tangent and :meth:`accept` are
the compiled kernels of :mod:`flexdyn.models.beam3d.kernels` on the model's packed arrays, which
also step on the compiled time loop (:meth:`Beam3DModel.compiled_kernel`).
"""

import os

import numpy as np
from scipy.spatial.transform import Rotation

from ...errors import SceneError
from ...kinematics.motion import AxisSpin
from ...kinematics.rotations import skew
from ...kinematics.translation import ConstantAcceleration
from ...solvers.equilibrium import deflected_equilibrium
from ..damping import structural_damping
from ..protocol import FRAME_TERMS, VectorSpaceDefaults, driven_terms
from . import frame as system_body, kernels
from .elements import LineElements
from .forces import SectionOutputs, body_rectangle
from .geometry import ReferenceLine, read_key_points
from .section import BeamSection
from .so3 import exp_map, exp_step, tangent as tangent_map

__all__ = ["Beam3DModel", "TERMS"]

#: Names of the generalized-force terms a 3D beam can assemble.
TERMS = ("relative_inertia", "rotary_inertia", "coriolis", "centrifugal_r0", "centrifugal_d", "euler_r0",
         "euler_d", "base_translation", "gravity", "elastic", "applied_load")
STEP = kernels.STEP  #: the complex step (any size below ~1e-20 gives the derivative to round-off)


def _log(R):
    """Rotation vectors (..., 3) of rotation matrices (..., 3, 3)."""
    return Rotation.from_matrix(np.asarray(R).reshape(-1, 3, 3)).as_rotvec().reshape(np.shape(R)[:-1])


class Beam3DModel(SectionOutputs, VectorSpaceDefaults):
    """Residual and tangent of the geometrically exact beam, clamped at its root, in a moving frame.

    Parameters
    ----------
    line : ReferenceLine
        The undeformed reference line (body frame) and its section frames.
    section : BeamSection
        Stiffness, mass and mass moments of the (uniform) section.
    motion : flexdyn.kinematics.motion.RigidMotion
        Prescribed motion of the body frame (any rotation and origin path).
    elements, degree : int
        Lagrange elements along the span and their degree ``p`` (:class:`LineElements`).
    points : int, optional
        Gauss points per element; default ``p`` (reduced: no shear locking).
    drop : iterable of str
        Terms to leave out (names in :data:`TERMS`).
    probes : dict
        Name -> arc length ``s`` (m) of points whose displacement and rotation are reported.
    tip_force, line_load, tip_moment : (3,) array_like
        Force at the tip (N), uniform load along the span (N/m) and moment at the tip (N m).
    dead_loads : bool
        The three loads are in inertial components (turned into the body frame by ``A(t)``); else
        body components, fixed in the body frame.
    gravity : (3,) array_like
        Gravitational acceleration (m/s^2), inertial components.
    frame_terms : iterable of str, optional
        The frame's inertia terms to assemble (:data:`flexdyn.models.protocol.FRAME_TERMS`); default:
        those the motion drives.
    rectangle : flexdyn.models.beam3d.forces.Rectangle, optional
        The section's shape, for the fibre stresses (:class:`~flexdyn.models.beam3d.forces.SectionOutputs`).

    Coordinates: six per node past the root, ``(u_x, u_y, u_z, theta_x, theta_y, theta_z)``, kinds
    ``"displacement"`` and ``"angle"`` (scale ``1 / length`` rad).
    """

    #: the structural damping of a run (:mod:`flexdyn.models.damping`; set by ``from_scene``), or None
    damping = None

    def __init__(self, line, section, motion, elements=4, degree=4, points=None, drop=(), probes=None,
                 tip_force=(0.0, 0.0, 0.0), line_load=(0.0, 0.0, 0.0), tip_moment=(0.0, 0.0, 0.0),
                 dead_loads=False, gravity=(0.0, 0.0, 0.0), frame_terms=None, rectangle=None):
        self.line, self.section, self.motion, self.rectangle = line, section, motion, rectangle
        self.mesh = mesh = LineElements(line.length, elements, degree, points)
        self.size = line.length
        loads = [np.asarray(x, float).reshape(3) for x in (tip_force, line_load, tip_moment)]
        frame = driven_terms(motion) if frame_terms is None else {t: t in frame_terms for t in FRAME_TERMS}
        active = {**frame, "relative_inertia": True, "rotary_inertia": bool(np.any(section.inertia)),
                  "elastic": True, "applied_load": any(np.any(x) for x in loads), "gravity": bool(np.any(gravity))}
        self.terms = tuple(t for t in TERMS if active[t] and t not in set(drop))
        self._on = set(self.terms)
        self._switches = [float(t in self._on) for t in ("coriolis", "centrifugal_d", "euler_d", "centrifugal_r0",
                                                        "euler_r0", "base_translation")]
        self._gravity_on = "gravity" in self._on
        self.gravity = np.asarray(gravity, float)
        self.dead_loads = bool(dead_loads)
        self._kernel_data = None  # (data, header) of the compiled kernels, packed at their first use
        self._attached = []  # (element, shape functions, reference turn) of the joints on it (frame.attachment)

        nn = mesh.nodes
        self.ndof = 6 * (nn - 1)
        self.coordinate_kinds = ("displacement",) * 3 + ("angle",) * 3
        self.coordinate_kinds = self.coordinate_kinds * (nn - 1)
        self.coordinate_scales = np.tile(np.r_[np.ones(3), np.full(3, 1.0 / line.length)], nn - 1)
        self._free = np.arange(6, 6 * nn)

        # the undeformed line, interpolated by the elements (isoparametric)
        conn = mesh.connectivity
        self.X = line.position(mesh.s_nodes)  # (nn, 3)
        self._node_frames = line.frames(mesh.s_nodes)  # Lambda_0 at the nodes
        N, dN = mesh.N, mesh.dN
        self._r0 = np.einsum("qk,ekc->eqc", N, self.X[conn])
        self._dr0 = np.einsum("qk,ekc->eqc", dN, self.X[conn])
        # Lambda_n at the quadrature points: the line's own section frames (the strains are changes from
        # them, so neither the initial curvature nor Lambda_0^T r0' enters)
        self._ref = line.frames(mesh.s_quadrature.ravel()).reshape(*mesh.s_quadrature.shape, 3, 3)
        # the strains of the accepted step, Lambda_n^T r0' - Gamma_0 and K_n - K_0 (zero: the line is stress-free)
        self._gamma_ref, self._kappa_ref = np.zeros_like(self._r0), np.zeros_like(self._r0)
        self._nodes_ref = self._node_frames.copy()  # Lambda_n at the nodes
        self._w = mesh.weights
        # the section at the quadrature points: C (e, q, 6, 6), mass (e, q), mass moments J_m (e, q, 3, 3)
        self._C, self._m, self._Jm = section.at(mesh.s_quadrature)
        # the mass centre's offset c (e, q, 3, section frame): the mass moments are about the reference line, the
        # sections turn about their mass centre with J_m - m (|c|^2 I - c c^T) (the parallel axes)
        self._c = section.mass_centre_at(mesh.s_quadrature)
        self._offset = bool(np.any(self._c))
        #: the compiled kernels; False: the numpy form
        self.compiled = kernels.available
        if self._offset:
            cc = np.einsum("eqi,eqj->eqij", self._c, self._c)
            self._Jm = self._Jm - self._m[..., None, None] * (np.einsum("eqii->eq", cc)[..., None, None] * np.eye(3) - cc)
        # the untwisted frames (tangent, lag, flap) at the quadrature points, and there the diagonal of the mass
        # moments, for the classification of the modes (mode_components)
        self._plane = _untwisted(self._ref)
        turn = np.swapaxes(self._plane, -1, -2) @ self._ref
        self._J_plane = np.einsum("eqii->eqi", turn @ self._Jm @ np.swapaxes(turn, -1, -2))

        # the element coordinates: (element, local node, 6) indices into the full vector of 6 nn
        self._edofs = (6 * conn[:, :, None] + np.arange(6)).reshape(len(conn), -1)
        nd = self._edofs.shape[1]
        free_index = np.full(6 * nn, -1)
        free_index[self._free] = np.arange(self.ndof)
        rows = free_index[self._edofs][:, :, None]
        cols = free_index[self._edofs][:, None, :]
        keep = (rows >= 0) & (cols >= 0)
        self._keep = keep.ravel()
        self._positions = (rows * self.ndof + cols + np.zeros_like(keep, dtype=int)).ravel()[self._keep]
        self._directions = (np.eye(nd) * 1j * STEP).reshape(nd, 1, degree + 1, 6)

        # loads: the tip node's force and moment, the line load's consistent nodal forces
        self._tip_force, self._tip_moment = loads[0], loads[2]
        self._line_weights = np.bincount(conn.ravel(), weights=np.einsum("qk,eq->ek", N, self._w).ravel(),
                                         minlength=nn)
        self._line_load = loads[1]

        self.probe_names = list((probes or {}).keys())
        at = np.array([probes[k] for k in self.probe_names], dtype=float)
        self._probe_element, self._probe_N, _ = mesh.at(at)
        self._probe_frames0 = line.frames(at)
        self._probe_ref = self._probe_frames0.copy()

    @classmethod
    def from_scene(cls, scene, motion, frame_terms=None):
        """The 3D beam of a scene: ``[body]`` (``length``, or ``reference_line``), ``[material]``, the
        section of :meth:`BeamSection.from_scene`, ``[beam3d]``, ``[loads]``, ``[terms]``."""
        b = scene.body
        if b.length is None:
            raise SceneError("the beam3d path needs body.length", source=scene.source, key="body.length")
        if b.reference_line is not None:
            given = b.reference_line
            if isinstance(given, str):
                given = os.path.join(scene.base_dir, given)
                if not os.path.isfile(given):
                    raise SceneError(f"no such file: {given}", source=scene.source, key="body.reference_line")
            try:
                points, twist = read_key_points(given)
                line = ReferenceLine(points + np.array([scene.root_x, 0.0, 0.0]), twist)
            except ValueError as exc:
                raise SceneError(str(exc), source=scene.source, key="body.reference_line") from None
            if abs(line.length - b.length) > 1e-3 * b.length:
                raise SceneError(f"the reference line is {line.length:.6g} m long along its arc, body.length "
                                 f"says {b.length:g} m: give the arc length", source=scene.source, key="body.length")
        section = BeamSection.from_scene(scene, b.length)
        if b.reference_line is None and section.twist is not None:  # an ElastoDyn blade's structural twist
            line = ReferenceLine(np.column_stack([scene.root_x + section.stations, np.zeros((2, section.stations.size)).T]),
                                 section.twist)
        elif b.reference_line is None:
            line = ReferenceLine.straight(b.length, (scene.root_x, 0.0, 0.0))
        elif section.twist is not None:
            raise SceneError("the blade file's structural twist and body.reference_line's twist: give one (drop "
                             "body.reference_line, or its twist column and use another section)", source=scene.source,
                             key="body.reference_line")
        for name, at in scene.probes.items():
            if isinstance(at, tuple):
                raise SceneError("a point probe needs the solid path; the beam3d path has probes at s",
                                 source=scene.source, key=f"probes.{name}.point")
        loads = scene.loads
        drop = tuple(t for t in scene.terms.drop if t != "shear")
        model = cls(line, section, motion, scene.beam3d.elements, scene.beam3d.degree,
                    scene.beam3d.quadrature or None, drop, scene.probes, _three(loads.tip_force),
                    _three(loads.line_load), loads.tip_moment, loads.frame == "inertial", loads.gravity, frame_terms,
                    body_rectangle(scene))
        model.damping = structural_damping(model, scene.damping, scene.source)
        return model

    # -- the state -----------------------------------------------------------------------

    def _full(self, x):
        """(nodes, 6) of a coordinate vector, the clamped root zero."""
        out = np.zeros((self.mesh.nodes, 6), dtype=np.result_type(x, float))
        out[1:] = np.asarray(x).reshape(-1, 6)
        return out

    def accept(self, state):
        """Move the sections' reference attitudes by the step's rotations ``exp(theta)`` (nodes, quadrature
        points, probes), take the step's curvature as the reference one, and zero ``theta``."""
        state.q = np.array(state.q, dtype=float)
        if self._attached:  # the joints on this body of a system turn with their sections
            system_body.turn_attachments(self, self._full(state.q))
        if self.compiled:  # the same in the compiled time loop
            kernels.accept(state.q, *self._packed())
            return state
        Q = self._full(state.q)
        theta = Q[:, 3:]
        conn, N, dN = self.mesh.connectivity, self.mesh.N, self.mesh.dN
        th_q = np.einsum("qk,ekc->eqc", N, theta[conn])
        dth_q = np.einsum("qk,ekc->eqc", dN, theta[conn])
        self._kappa_ref[:] = self._curvature_at(th_q, dth_q)  # in place: the compiled kernels' views
        turn = exp_step(th_q)  # exp(theta) - I
        self._gamma_ref += np.einsum("eqji,eqj->eqi", self._ref, np.einsum("eqji,eqj->eqi", turn, self._dr0))
        self._ref += turn @ self._ref
        th_p = np.einsum("pk,pkc->pc", self._probe_N, theta[conn[self._probe_element]])
        self._nodes_ref[:] = exp_map(theta) @ self._nodes_ref
        self._probe_ref[:] = exp_map(th_p) @ self._probe_ref
        state.q.reshape(-1, 6)[:, 3:] = 0.0
        return state

    def _curvature_at(self, th_q, dth_q):
        """``kappa = K - K_0 = Lambda_n^T T(theta) theta' + (K_n - K_0)`` at the quadrature points."""
        spatial = np.einsum("...ij,...j->...i", tangent_map(th_q), dth_q)
        return np.einsum("eqji,...eqj->...eqi", self._ref, spatial) + self._kappa_ref

    # -- the residual --------------------------------------------------------------------

    def frame_factors(self, frame):
        """``(2 [W~], [W~]^2 + [W~'] on u, the same on r0, base, W, W')`` of the frame state, inactive terms
        left out; ``base`` the origin's ``A r_G''`` less ``A g`` (body components, m/s^2)."""
        c = self._switches  # coriolis, centrifugal_d, euler_d, centrifugal_r0, euler_r0, base_translation
        W, Wd = np.asarray(frame.omega, float), np.asarray(frame.omega_dot, float)
        S, Sd = skew(W), skew(Wd)
        S2 = S @ S
        base = c[5] * np.asarray(frame.base_acceleration, float)
        if self._gravity_on:
            base = base - frame.attitude @ self.gravity
        return (2.0 * c[0]) * S, c[1] * S2 + c[2] * Sd, c[3] * S2 + c[4] * Sd, base, W, Wd

    def element_residuals(self, Q, V, A, factors):
        """``(R_u, R_phi)`` of every element's nodes, (..., elements, p + 1, 6), from element coordinates,
        speeds and accelerations (..., elements, p + 1, 6), real or complex (the leading axes broadcast, with
        those of the frame's ``factors`` (:meth:`frame_factors`): matrices (..., 1, 1, 3, 3) and vectors
        (..., 1, 1, 3) for a batch of frame states)."""
        N, dN, w = self.mesh.N, self.mesh.dN, self._w
        coriolis, on_d, on_r0, base, W, Wd = factors
        at = lambda M, X: np.einsum("qk,...ekc->...eqc", M, X)  # noqa: E731
        u, du, th, dth = at(N, Q[..., :3]), at(dN, Q[..., :3]), at(N, Q[..., 3:]), at(dN, Q[..., 3:])
        turn = exp_step(th)  # exp(theta) - I
        Lam = self._ref + turn @ self._ref
        r1 = self._dr0 + du
        out = np.zeros(np.broadcast_shapes(Q.shape, V.shape, A.shape), dtype=np.result_type(Q, V, A))
        if "elastic" in self._on:
            gamma, kappa = self._strains_at(du, th, dth, turn, r1)
            F = np.einsum("eqij,...eqj->...eqi", self._C, np.concatenate([gamma, kappa], axis=-1))
            n = np.einsum("...ij,...j->...i", Lam, F[..., :3])
            m = np.einsum("...ij,...j->...i", Lam, F[..., 3:])
            out[..., :3] += np.einsum("eq,qk,...eqc->...ekc", w, dN, n)
            out[..., 3:] += np.einsum("eq,qk,...eqc->...ekc", w, dN, m) - np.einsum("eq,qk,...eqc->...ekc", w, N,
                                                                                  np.cross(r1, n))
        ud, udd = at(N, V[..., :3]), at(N, A[..., :3])
        f = _times(on_d, u) + _times(coriolis, ud) + (_times(on_r0, self._r0) + base)
        if "relative_inertia" in self._on:
            f = f + udd
        if self._offset:  # the mass centre x + Lambda c: its speed u' + w x Lambda c, its acceleration
            om, al = at(N, V[..., 3:]), at(N, A[..., 3:])
            Lc = np.einsum("...ij,...j->...i", Lam, self._c)
            f = f + _times(on_d, Lc) + _times(coriolis, np.cross(om, Lc))
            if "relative_inertia" in self._on:
                f = f + np.cross(al, Lc) + np.cross(om, np.cross(om, Lc))
            # the inertia force acts at the mass centre: its moment about the line, Lambda c x m f
            out[..., 3:] += np.einsum("eq,qk,...eqc->...ekc", w * self._m, N, np.cross(Lc, f))
        out[..., :3] += np.einsum("eq,qk,...eqc->...ekc", w * self._m, N, f)
        if "rotary_inertia" in self._on:
            om, al = at(N, V[..., 3:]), at(N, A[..., 3:])
            J = Lam @ self._Jm @ np.swapaxes(Lam, -1, -2)
            total = W + om
            moment = (np.einsum("...ij,...j->...i", J, Wd + al + np.cross(W, om))
                      + np.cross(total, np.einsum("...ij,...j->...i", J, total)))
            out[..., 3:] += np.einsum("eq,qk,...eqc->...ekc", w, N, moment)
        return out

    def _strains_at(self, du, th, dth, turn, r1):
        """``(gamma, kappa)`` at the quadrature points, section components: ``gamma = Lambda^T r' - Gamma_0 =
        (Lambda_n^T r0' - Gamma_0) + Lambda_n^T (u' + (exp(theta) - I)^T r')``, the small strain of a small
        increment without the cancellation of subtracting O(1) terms, and :meth:`_curvature_at`."""
        gamma = self._gamma_ref + np.einsum("eqji,...eqj->...eqi", self._ref,
                                            du + np.einsum("...ji,...j->...i", turn, r1))
        return gamma, self._curvature_at(th, dth)

    def section_strains(self, q):
        """``(gamma, kappa)``: extension and shears, torsion and curvatures (section frame) at the quadrature
        points of :attr:`mesh`, two (elements, points, 3) arrays, at the coordinates ``q`` of the accepted
        state (:meth:`accept`); the section forces are the quadrature points' stiffness ``_C`` times them
        (:mod:`flexdyn.models.beam3d.forces`)."""
        Q, conn, N, dN = self._full(q), self.mesh.connectivity, self.mesh.N, self.mesh.dN
        at = lambda M, X: M @ X  # noqa: E731  (points, k) @ (elements, k, c): (elements, points, c)
        du = at(dN, Q[conn, :3])
        if not Q[:, 3:].any():  # an accepted state (accept zeroes theta): the curvature is the reference's
            return self._gamma_ref + (du[..., None, :] @ self._ref)[..., 0, :], self._kappa_ref.copy()
        th, dth = at(N, Q[conn, 3:]), at(dN, Q[conn, 3:])
        return self._strains_at(du, th, dth, exp_step(th), self._dr0 + du)

    def _element_terms(self, Qe, Ve, Ae, cq, cv, ca, tangent, factors):
        """Element residuals (ne, k, 6) and, with ``tangent``, their complex-step tangents (ne, 6k, 6k), by
        :meth:`element_residuals` on every complex direction at once."""
        if not tangent:
            return self.element_residuals(Qe, Ve, Ae, factors), None
        d = self._directions
        Re = self.element_residuals(Qe + cq * d, Ve + cv * d, Ae + ca * d, factors)  # (nd, ne, k, 6)
        Je = np.moveaxis(Re.imag.reshape(Re.shape[0], Re.shape[1], -1), 0, -1) / STEP  # (ne, nd, nd)
        return Re[0].real, Je

    def _loads(self, attitude):
        """Nodal applied forces and moments (nodes, 6), body components."""
        turn = attitude if self.dead_loads else np.eye(3)
        out = np.zeros((self.mesh.nodes, 6))
        if "applied_load" in self._on:
            out[:, :3] = np.outer(self._line_weights, turn @ self._line_load)
            out[-1, :3] += turn @ self._tip_force
            out[-1, 3:] += turn @ self._tip_moment
        return out

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (N, N m) and the dense ``cq dR/dq + cv dR/dv + ca dR/da`` in the prescribed motion, with
        the structural damping (:mod:`flexdyn.models.damping`) of a run."""
        r, J = self.evaluate_in_frame(self.motion.frame(t), q, v, a, cq, cv, ca, tangent)
        return (r, J) if self.damping is None else self.damping.add(r, J, v, cv)

    def evaluate_in_frame(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """:meth:`evaluate` in a frame state given (:class:`flexdyn.kinematics.motion.FrameState`)."""
        factors = self.frame_factors(frame)
        if self.compiled:
            return self._evaluate_compiled(frame, factors[3], q, v, a, cq, cv, ca, tangent)
        Q, V, A = self._full(q), self._full(v), self._full(a)
        conn = self.mesh.connectivity
        Re, Je = self._element_terms(Q[conn], V[conn], A[conn], cq, cv, ca, tangent, factors)
        R = np.zeros((self.mesh.nodes, 6))
        np.add.at(R, conn, Re)
        R -= self._loads(frame.attitude)
        theta = Q[1:, 3:]
        J = None
        if tangent:
            J = np.bincount(self._positions, weights=Je.ravel()[self._keep], minlength=self.ndof ** 2)
            J = J.reshape(-1, 6, self.ndof)
        T = tangent_map(theta)
        r = R[1:].copy()
        r[:, 3:] = np.einsum("nij,nj->ni", T, R[1:, 3:])
        if not tangent:
            return r.ravel(), None
        J[:, 3:, :] = np.einsum("nij,njc->nic", T, J[:, 3:, :])
        if cq:  # d(T(theta_j) R_phi,j) / d theta_j at fixed R_phi
            dT = np.moveaxis(tangent_map(theta[:, None, :] + 1j * STEP * np.eye(3)), 1, -1)  # (n, 3, 3, dir)
            block = np.einsum("nijd,nj->nid", dT.imag, R[1:, 3:]) / STEP
            nodes = np.arange(len(theta))[:, None]
            for i in range(3):
                J[nodes, 3 + i, 6 * nodes + 3 + np.arange(3)] += cq * block[:, i, :]
        return r.ravel(), J.reshape(self.ndof, self.ndof)

    def _evaluate_compiled(self, frame, base, q, v, a, cq, cv, ca, tangent):
        """:meth:`evaluate_in_frame` by :func:`flexdyn.models.beam3d.kernels.evaluate_frame` (``base``: that of
        :meth:`frame_factors`)."""
        turn = np.asarray(frame.attitude, float) if self.dead_loads else np.eye(3)
        state = np.concatenate([np.asarray(frame.omega, float), np.asarray(frame.omega_dot, float), base,
                                turn.ravel()])
        n, contiguous = self.ndof, np.ascontiguousarray
        if not tangent:
            cq = cv = ca = 0.0
        r, J = np.empty(n), (np.empty if cq or cv or ca else np.zeros)((n, n) if tangent else (1, 1))
        kernels.evaluate_frame(state, contiguous(q, float), contiguous(v, float), contiguous(a, float), cq, cv, ca,
                               *self._packed(), r, J)
        return r, (J if tangent else None)

    def _packed(self):
        """``(data, header)`` of :mod:`flexdyn.models.beam3d.kernels`, packed at the first call; the reference
        attitudes and strains of the sections (quadrature points, nodes, probes) become views of ``data``, so
        that the compiled time loop's accept and this model's move the same ones."""
        if self._kernel_data is None:
            C, M = self._point_sections()  # the kernels read M[0, 0] and M[3:, 3:], the mass centre from "centre"
            conn = self.mesh.connectivity
            loads = np.stack([self._line_load, self._tip_force, self._tip_moment])
            arrays = {"N": self.mesh.N, "dN": self.mesh.dN, "w": self._w, "dr0": self._dr0, "r0": self._r0,
                      "C": C, "M": M, "ref": self._ref, "gamma_ref": self._gamma_ref, "kappa_ref": self._kappa_ref,
                      "nodes_ref": self._nodes_ref, "probe_ref": self._probe_ref, "probe_N": self._probe_N,
                      "line_weights": self._line_weights, "loads": loads, "switches": self._switches,
                      "gravity": self.gravity, "law": np.zeros(3), "axis": np.zeros(3), "path": np.zeros(3),
                      "centre": self._c}
            dead = self.dead_loads and "applied_load" in self._on
            flags = {"elastic": "elastic" in self._on, "relative": "relative_inertia" in self._on,
                     "rotary": "rotary_inertia" in self._on, "applied": "applied_load" in self._on, "dead": dead,
                     "gravity": self._gravity_on,
                     "attitude": dead or self._gravity_on or "base_translation" in self._on, "offset": self._offset}
            data, header, views = kernels.pack(arrays, conn, self._probe_element, flags)
            self._ref, self._gamma_ref, self._kappa_ref = views["ref"], views["gamma_ref"], views["kappa_ref"]
            self._nodes_ref, self._probe_ref = views["nodes_ref"], views["probe_ref"]
            self._kernel_data = (data, header, views)
        return self._kernel_data[:2]

    def _point_sections(self):
        """The sections at the quadrature points: 6x6 stiffness ``C`` and 6x6 mass matrix ``M`` (section frame:
        ``m I`` and the mass moments on the diagonal blocks), (elements, points, 6, 6) each."""
        M = np.zeros(self._w.shape + (6, 6))
        M[..., :3, :3] = self._m[..., None, None] * np.eye(3)
        M[..., 3:, 3:] = self._Jm
        return np.ascontiguousarray(self._C), M

    def residual(self, t, q, v, a):
        """Residual ``-(Q + Q* + Q^E)`` of Eq. (50)."""
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0, tangent=False)[0]

    # -- a body of a system (flexdyn.models.protocol.Body) -------------------------------------

    def frame_rows(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """The beam as a body of a system (:class:`flexdyn.models.protocol.FrameRows`), built with every frame
        term and no gravity of its own: :func:`flexdyn.models.beam3d.frame.frame_rows`."""
        return system_body.frame_rows(self, frame, q, v, a, cq, cv, ca, tangent)

    def frame_kernel(self):
        """No compiled :meth:`frame_rows` yet: a system with a 3D beam steps on the Python loop."""
        return "a 3D beam body has no compiled form in a system yet"

    def attachment(self, at, source=None, key=None):
        """Where a joint sits on the beam: :func:`flexdyn.models.beam3d.frame.attachment` (a point of the
        reference line or the root or tip section, turning with the deformed section)."""
        return system_body.attachment(self, at, source, key)

    def strain_energy(self, q):
        """``U = 1/2 int (gamma, kappa) . C (gamma, kappa) ds`` (J) at the coordinates ``q`` (the strains of
        :meth:`section_strains`)."""
        eps = np.concatenate(self.section_strains(q), axis=-1)
        return float(0.5 * np.einsum("eq,eqi,eqij,eqj->", self._w, eps, self._C, eps))

    # -- what runs report ------------------------------------------------------------------

    mode_component_names = ("flap", "lag", "torsion", "axial")

    def mode_components(self, shape):
        """Shares of a mode shape's kinetic energy ``int m |u|^2 + theta^H J theta ds`` in the untwisted frame
        of the reference line (tangent ``t``; lag ``l``, in the plane of rotation of a body-z spin; flap
        ``f``, out of it): flap ``m |u.f|^2 + J_ll |theta.l|^2``, lag ``m |u.l|^2 + J_ff |theta.f|^2``,
        torsion ``J_tt |theta.t|^2``, axial ``m |u.t|^2`` (``J`` in that frame, its diagonal)."""
        X = self._full(np.asarray(shape))
        at = lambda columns: np.einsum("qk,ekc->eqc", self.mesh.N, X[self.mesh.connectivity][..., columns])  # noqa: E731
        u = np.abs(np.einsum("eqji,eqj->eqi", self._plane, at(slice(0, 3)))) ** 2
        theta = np.abs(np.einsum("eqji,eqj->eqi", self._plane, at(slice(3, 6)))) ** 2
        m, J, w = self._m, self._J_plane, self._w
        energy = np.array([np.sum(w * (m * u[..., 2] + J[..., 1] * theta[..., 1])),
                           np.sum(w * (m * u[..., 1] + J[..., 2] * theta[..., 2])),
                           np.sum(w * J[..., 0] * theta[..., 0]), np.sum(w * m * u[..., 0])])
        return energy / energy.sum()

    @property
    def summary_facts(self):
        """``section``: where the section's numbers come from."""
        return {"section": self.section.description}

    def _probe_rows(self, Q):
        conn = self.mesh.connectivity[self._probe_element]
        return np.einsum("pk,pkc->pc", self._probe_N, Q[conn])

    def probe(self, q):
        """Body-frame displacements ``(u, v, w)`` of the probes' points of the reference line, (n, 3), m."""
        return self._probe_rows(self._full(q))[:, :3]

    def probe_history(self, Q):
        """:meth:`probe` of each row of ``Q`` (m, ndof): (m, n_probes, 3), m."""
        Q = np.asarray(Q, float)
        U = np.zeros((len(Q), self.mesh.nodes, 3))
        U[:, 1:] = Q.reshape(len(Q), -1, 6)[:, :, :3]
        return np.einsum("pk,mpkc->mpc", self._probe_N, U[:, self.mesh.connectivity[self._probe_element]])

    def max_displacement_history(self, Q):
        """:meth:`max_displacement` of each row of ``Q`` (m, ndof): (m,), m."""
        U = np.asarray(Q, float).reshape(len(Q), -1, 6)[:, :, :3]
        return np.sqrt(np.max(np.einsum("mni,mni->mn", U, U), axis=1))

    def probe_rotations(self, q):
        """The probes' section rotations from the undeformed attitude: rotation vectors (n, 3), rad, body
        components (``Lambda = exp(rotation~) Lambda_0``)."""
        theta = self._probe_rows(self._full(q))[:, 3:]
        frames = exp_map(theta) @ self._probe_ref
        return _log(frames @ np.swapaxes(self._probe_frames0, -1, -2))

    def node_rotations(self, q):
        """Every node's section rotation from the undeformed attitude, (nodes, 3), rad."""
        frames = exp_map(self._full(q)[:, 3:]) @ self._nodes_ref
        return _log(frames @ np.swapaxes(self._node_frames, -1, -2))

    def positions(self, q):
        """Deformed positions of the nodes of the reference line, (nodes, 3), m, body frame."""
        return self.X + self._full(q)[:, :3]

    def max_displacement(self, q):
        """The largest nodal displacement (m)."""
        U = self._full(q)[:, :3]
        return float(np.sqrt(np.max(np.einsum("ij,ij->i", U, U))))

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: at rest, undeformed, or held deflected by ``amplitude`` (m of ``v``) at the tip
        (``"cantilever"``: a tip force along ``y``) or at mid-span (``"half-sine"``: a uniform ``y`` load),
        an equilibrium in the frame at ``t``."""
        z = np.zeros(self.ndof)
        if shape == "none" or amplitude == 0.0:
            return z, z.copy()
        load, probe = np.zeros((self.mesh.nodes, 6)), np.zeros((self.mesh.nodes, 6))
        if shape == "cantilever":
            load[-1, 1] = probe[-1, 1] = 1.0
        else:
            load[:, 1] = self._line_weights
            probe[np.argmin(np.abs(self.mesh.s_nodes - 0.5 * self.size)), 1] = 1.0
        return deflected_equilibrium(self, -load[1:].ravel(), probe[1:].ravel(), amplitude, t), z.copy()

    def vtk_geometry(self):
        """The nodes of the reference line and the segments between them."""
        n = self.mesh.nodes
        return self.X.copy(), [("line", np.column_stack([np.arange(n - 1), np.arange(1, n)]))]

    def vtk_fields(self, q, v):
        """Point data: displacement, velocity, the sections' angular velocity and rotation vector, and the
        section forces (and the von Mises stress of a rectangle: :meth:`section_fields`)."""
        Q, V = self._full(q), self._full(v)
        return {"displacement": Q[:, :3], "velocity": V[:, :3], "angular_velocity": V[:, 3:],
                "rotation": self.node_rotations(q), **self.section_fields(q)}, {}

    def compiled_kernel(self):
        """``(kernel, data, header, accept, moving)`` of :mod:`flexdyn.models.beam3d.kernels` for the compiled time
        loop (:data:`flexdyn.solvers.kernel.ACCEPT`: the sections turn after each step there as in :meth:`accept`;
        ``moving`` the slice of ``data`` it moves, :func:`flexdyn.models.beam3d.kernels.moving`),
        or a sentence saying why this model steps on the Python loop: a motion without a compiled rate law
        about a fixed axis (tables, callables, moving axes), or a base path other than a constant
        acceleration."""
        if not kernels.available:
            return "numba is not installed"
        if not self.compiled:
            return "the numpy form was asked for"
        if self.damping is not None:
            return "structural damping (damping.*) has no compiled form on the 3D beam"
        motion = self.motion
        parameters = motion.spin_parameters() if isinstance(motion, AxisSpin) else None
        if parameters is None:
            return f"the motion {type(motion).__name__} has no compiled form"
        path = np.zeros(3)
        if "base_translation" in self._on:
            if not isinstance(motion.path, ConstantAcceleration):
                return f"the base motion {type(motion.path).__name__} has no compiled form"
            path = motion.path.acceleration(0.0)
        data, header = self._packed()
        views = self._kernel_data[2]
        views["law"][:], views["axis"][:], views["path"][:] = parameters, motion.axis, path
        return kernels.evaluate_packed, data, header, kernels.accept, kernels.moving(header)


def _times(M, x):
    """``M x`` on the last axes, ``M`` (..., 3, 3) and ``x`` (..., 3) broadcast."""
    return np.einsum("...ij,...j->...i", M, x)


def _untwisted(frames):
    """The section frames (..., 3, 3) with their twist taken out: ``e1`` the tangent, ``e3`` the body ``z`` made
    normal to it (flap), ``e2 = e3 x e1`` (lag), as :class:`ReferenceLine` builds them before the twist."""
    e1 = frames[..., :, 0]
    e3 = np.array([0.0, 0.0, 1.0]) - e1[..., 2:3] * e1
    e3 /= np.linalg.norm(e3, axis=-1, keepdims=True)
    return np.stack([e1, np.cross(e3, e1), e3], axis=-1)


def _three(components):
    """A load of two (x, y) or three components as a 3-vector."""
    return np.concatenate([np.asarray(components, float), np.zeros(3 - len(components))])
