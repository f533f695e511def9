"""A free-floating 3D solid: the body frame's position and attitude as coordinates (Eq. 51).

The body frame is attached to the solid where it is clamped (its supports fix
the frame, so that the elastic displacements ``d`` exclude rigid motion); its
origin G has the inertial position ``r_G`` and its attitude ``R = A^T`` is
kept on the rotation group as in :mod:`flexdyn.models.rigid` (a reference rotation
times ``exp(psi~)``, rebased after each step by :meth:`FreeSolidModel.accept`).
Coordinates: the solid's nodal ``d``, then ``r_G`` (3) and ``psi`` (3);
speeds ``d'``, ``r_G'`` (inertial) and ``omega`` (body).

With ``rho = r0 + d`` the body-frame acceleration of a material point is
``a = A r_G'' + w' x rho + w x (w x rho) + 2 w x d' + d''`` (Eq. 42); Eq.
(51) for the velocity coefficients ``gamma_j = N_j`` (the elastic rows, the
solid model's own residual with this frame), ``gamma^G_j = e_j`` (the
translation rows, inertial) and ``beta_j = e_j`` (the rotation rows, body)
gives, with the first moment ``s = int rho rho dV``, its rates ``s' =
int rho d'``, ``s'' = int rho d''`` and the inertia dyadic ``I = tr(P) 1 - P``,
``P = int rho rho rho^T dV`` of the deformed body,

    m r_G'' + A^T (w' x s + w x (w x s) + 2 w x s' + s'') = 0
    s x A r_G'' + I w' + w x I w + 2 int rho rho x (w x d') + int rho rho x d'' = 0,

the rigid body's Eq. (59) when ``d = 0``.  Every integral is a combination of
the solid's scalar mass ``M`` and moments ``m0 = int rho N``, ``m1 = int rho N r0``
(``int rho r0 r0^T = m1^T X`` for isoparametric elements).

Loads reach every row.  Gravity ``g`` (inertial) is a base acceleration ``-g``
(Eq. 36): ``A r_G''`` becomes ``A (r_G'' - g)`` in the elastic, translation and
rotation rows alike.  The follower loads (the solid's ``tractions`` and
``body_force``, body components) are nodal forces ``f_a``; their generalized
forces are ``sum_a f_a`` on the translation rows (turned to inertial components,
``A^T sum_a f_a``) and their moment about the frame origin,
``sum_a (r0_a + d_a) x f_a`` (body components), on the rotation rows: exact for
a traction or body force uniform over its boundary or volume, whose moment
``int rho x t dA`` the interpolated positions ``rho = sum_a N_a rho_a`` give as
``sum_a rho_a x f_a``.  Then the rates of the momenta are the applied force and
moment, ``P' = m g + A^T sum_a f_a`` and ``H' = m r_c x g + sum_a r_a x A^T f_a``
about the inertial origin (tests/test_solid_free.py).  Dead loads (inertial
components on a frame whose attitude is an unknown) are refused.
"""

import numpy as np

from ...kinematics import motion as motions
from ...kinematics.rotations import rotation, skew, skews, tangent_operator
from ..protocol import FRAME_TERMS, VectorSpaceDefaults

__all__ = ["FreeSolidModel"]


class FreeSolidModel(VectorSpaceDefaults):
    """A :class:`flexdyn.models.solid.SolidModel` whose frame moves freely, under its follower loads and gravity.

    Parameters
    ----------
    solid : SolidModel
        Built with every frame term (``frame_terms=FRAME_TERMS``, see :meth:`build`).
    attitude : (3, 3) array_like, optional
        Initial rotation body -> inertial.

    Coordinate kinds: the solid's displacements, ``r_G`` (displacements, 1 m) and ``psi``
    (angles, scale ``1 / size`` rad with ``size`` the solid's largest extent).
    """

    rigid_columns = ("X", "Y", "Z", "H_X", "H_Y", "H_Z", "energy")

    def __init__(self, solid, attitude=None):
        if solid.dead_load is not None:
            raise ValueError("a free frame's attitude is an unknown: dead (inertial) loads are not supported")
        self.solid = solid
        self.reference = np.eye(3) if attitude is None else np.asarray(attitude, dtype=float).copy()
        self.ne = solid.ndof
        self.ndof = self.ne + 6
        self.terms = solid.terms + ("free_frame",)
        self.probe_names = solid.probe_names
        self.mass = float(solid.m0.sum())
        self._second = solid.m1.T @ solid.X  # int rho r0 r0^T
        self.gravity = solid.gravity if "gravity" in solid.terms else np.zeros(3)  # inertial, m/s^2
        self.loads = solid.load  # the nodal follower loads (nodes, 3), body components, N
        self._resultant = self.loads.sum(axis=0)
        self.coordinate_kinds = solid.coordinate_kinds + ("displacement",) * 3 + ("angle",) * 3
        self.coordinate_scales = np.concatenate([solid.coordinate_scales, np.ones(3), np.full(3, 1.0 / solid.size)])
        self.warnings, self.size = solid.warnings, solid.size

    @classmethod
    def build(cls, solid_class, *args, attitude=None, **kwargs):
        """``solid_class(*args, motion=<a frame at rest>, frame_terms=FRAME_TERMS, **kwargs)`` on a free frame."""
        return cls(solid_class(*args, motion=motions.NoMotion(), frame_terms=FRAME_TERMS, **kwargs), attitude)

    # -- state on the group (as flexdyn.rigid) ---------------------------------------------

    def attitude(self, q):
        return self.reference @ rotation(q[-3:])

    def accept(self, state):
        """Move the reference attitude by the step's ``psi`` and zero it (integrator hook)."""
        self.reference = self.reference @ rotation(state.q[-3:])
        state.q = state.q.copy()
        state.q[-3:] = 0.0
        return state

    def nodal_frames(self, q):
        """None: the coordinates include the body's attitude, which the frames would have to turn too."""
        return None

    def rigid_body_modes(self):
        """None: the rigid motion is in the coordinates themselves."""
        return None

    # -- integrals of the deformed body ----------------------------------------------------

    def _fields(self, x):
        return self.solid._full(x[:self.ne])

    def _moments(self, U):
        """``rho_a = m1_a + (M U)_a`` per node, the first moment ``s`` and ``P = int rho rho rho^T``."""
        s = self.solid
        rho = s.m1 + s.scalar_mass @ U
        first = s.m1.sum(axis=0) + s.m0 @ U
        P = self._second + s.m1.T @ U + U.T @ s.m1 + U.T @ (s.scalar_mass @ U)
        return rho, first, P

    # -- the model interface -----------------------------------------------------------

    def residual(self, t, q, v, a):
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0, tangent=False)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (elastic, translation, rotation rows) and the combined tangent (dense; None when
        ``tangent`` is False)."""
        s, ne = self.solid, self.ne
        w, wd, rdd, psi = v[-3:], a[-3:], a[ne:ne + 3], q[-3:]
        R = self.reference @ rotation(psi)
        T = tangent_operator(psi)
        # the solid's rows take A r_G'' and add -A g themselves; the rigid rows use e = A (r_G'' - g)
        re, Jee = s.evaluate_in_frame(motions.FrameState(t, w, wd, R.T, R.T @ rdd), q[:ne], v[:ne], a[:ne],
                                      cq, cv, ca, tangent)
        e = R.T @ (rdd - self.gravity)
        U, V, Acc = self._fields(q), self._fields(v), self._fields(a)
        rho, first, P = self._moments(U)
        MV, MA = s.scalar_mass @ V, s.scalar_mass @ Acc
        first_d, first_dd = s.m0 @ V, s.m0 @ Acc
        inertia = np.trace(P) * np.eye(3) - P
        C = rho.T @ V  # int rho rho d'^T
        D = rho.T @ Acc  # int rho rho d''^T
        W = skew(w)
        # the inertia of the relative motion less the follower loads' resultant, body components
        force = (np.cross(wd, first) + W @ (W @ first) + 2.0 * np.cross(w, first_d) + first_dd
                 - self._resultant)
        r_t = self.mass * (rdd - self.gravity) + R @ force
        moment = np.cross(s.X + U, self.loads).sum(axis=0)  # of the follower loads about the frame origin
        r_r = (np.cross(first, e) + inertia @ wd + np.cross(w, inertia @ w)
               + 2.0 * (w * np.trace(C) - C.T @ w) + _axial(D) - moment)
        r = np.concatenate([re, r_t, r_r])
        if not tangent:
            return r, None
        P, n_nodes, I3 = s.supports.prolongation, U.shape[0], np.eye(3)

        def columns(blocks):
            """(nodes, 3, 3) blocks, node a's 3 rows by 3 rigid columns -> (ne, 3): ``P^T`` of them, ``P``
            the supports' prolongation (:class:`flexdyn.models.solid.supports.Supports`)."""
            return P.T @ blocks.reshape(3 * n_nodes, 3)

        def rows(blocks):
            """(nodes, 3, 3) blocks, 3 rigid rows by node b's 3 columns -> (3, ne): times ``P``."""
            return (P.T @ blocks.transpose(1, 0, 2).reshape(3, 3 * n_nodes).T).T

        skew_rho = skews(rho)
        m0 = s.m0[:, None, None]
        # elastic rows: by r_G (through e), by psi, by omega, by omega'
        wr = (rho @ w)[:, None, None] * I3 + w[None, :, None] * rho[:, None, :] - 2.0 * rho[:, :, None] * w[None, None, :]
        J_e_psi = cq * m0 * (skew(e) @ T)
        J_e_w = cv * (-2.0 * skews(MV) + wr)
        J_e_wd = ca * (-skew_rho)
        J_e_r = ca * m0 * R.T
        # rigid columns: r_G enters through r_G'' (ca); the rotation through psi (cq), omega (cv), omega' (ca)
        J_er = np.hstack([columns(J_e_r), columns(J_e_psi + J_e_w + J_e_wd)])
        # translation rows
        Wd = skew(wd)
        J_t_e = R @ rows(cq * m0 * (Wd + W @ W)[None] + cv * m0 * (2.0 * W)[None] + ca * m0 * I3[None])
        J_t_r = ca * self.mass * I3
        J_t_rot = (cq * (-R @ skew(force) @ T)
                   + cv * R @ ((w @ first) * I3 + np.outer(w, first) - 2.0 * np.outer(first, w) - 2.0 * skew(first_d))
                   + ca * R @ (-skew(first)))
        # rotation rows

        def G(y):
            """Per node b, d(I y)/dU_b = 2 y rho_b^T - rho_b y^T - (rho_b . y) 1."""
            return 2.0 * y[None, :, None] * rho[:, None, :] - rho[:, :, None] * y[None, None, :] - (rho @ y)[:, None, None] * I3

        by_u = (-skew(e)[None] * m0 + G(wd) + W[None] @ G(w) + 2.0 * (w[None, :, None] * MV[:, None, :]
                                                                       - MV[:, :, None] * w[None, None, :])
                - skews(MA) + skews(self.loads))
        by_v = 2.0 * (w[None, :, None] * rho[:, None, :] - (rho @ w)[:, None, None] * I3)
        J_r_e = rows(cq * by_u + cv * by_v + ca * skew_rho)
        J_r_r = ca * skew(first) @ R.T
        J_r_rot = (cq * skew(first) @ skew(e) @ T
                   + cv * (W @ inertia - skew(inertia @ w) + 2.0 * (np.trace(C) * I3 - C.T)) + ca * inertia)
        J_rr = np.block([[J_t_r, J_t_rot], [J_r_r, J_r_rot]])
        # dense: the rigid rows and columns couple every coordinate, and Newton's method proper (a fresh
        # tangent each iteration, which the integrator uses for dense tangents) keeps up with the rotation
        # that a kept factorization does not; a large mesh would want a bordered sparse solve instead
        J = np.block([[Jee.toarray(), J_er], [np.vstack([J_t_e, J_r_e]), J_rr]])
        return r, J

    # -- what runs report ---------------------------------------------------------------

    def _kinematics(self, q, v):
        """``R, r_G, r_G', w``, the first moment ``s``, ``s' + w x s``, the inertia ``I`` and ``int rho rho x d'``."""
        s = self.solid
        U, V = self._fields(q), self._fields(v)
        rho, first, P = self._moments(U)
        C = rho.T @ V
        return (self.attitude(q), q[self.ne:self.ne + 3], v[self.ne:self.ne + 3], v[-3:], first,
                s.m0 @ V + np.cross(v[-3:], first), np.trace(P) * np.eye(3) - P,
                _axial(C))

    def momentum(self, q, v):
        """Linear momentum ``m r_G' + A^T (s' + w x s)`` (N s), inertial components."""
        R, _, rd, _, _, relative, _, _ = self._kinematics(q, v)
        return self.mass * rd + R @ relative

    def angular_momentum(self, q, v):
        """Angular momentum about the inertial origin (N m s), inertial components."""
        R, rG, rd, w, first, relative, inertia, spin = self._kinematics(q, v)
        return (self.mass * np.cross(rG, rd) + np.cross(rG, R @ relative) + np.cross(R @ first, rd)
                + R @ (inertia @ w + spin))

    def energy(self, q, v):
        """Kinetic plus elastic energy, plus the potential ``-g . (m r_G + A^T s)`` of gravity (J); the
        follower loads do work that no potential accounts for."""
        R, rG, rd, w, first, relative, inertia, spin = self._kinematics(q, v)
        V = self._fields(v)
        T = (0.5 * self.mass * rd @ rd + rd @ R @ relative + 0.5 * np.sum(V * (self.solid.scalar_mass @ V))
             + w @ spin + 0.5 * w @ inertia @ w)
        return float(T + self.solid.strain_energy(q[:self.ne]) - self.gravity @ (self.mass * rG + R @ first))

    def rigid_history(self, t, q, v):
        """A row of ``rigid.csv``: ``r_G`` (m), the angular momentum about the inertial origin (N m s)
        and the kinetic plus elastic energy (J)."""
        return [*q[self.ne:self.ne + 3], *self.angular_momentum(q, v), self.energy(q, v)]

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: the solid's initial deflection with ``r_G = psi = 0`` and zero speeds."""
        q0 = np.concatenate([self.solid.initial_displacement(shape, amplitude, t), np.zeros(6)])
        return q0, np.zeros(self.ndof)

    def check_state(self, t, q):
        return self.solid.check_state(t, q[:self.ne])

    @property
    def stress_measure(self):
        return self.solid.stress_measure

    def compiled_kernel(self):
        """The Python loop: the attitude moves its reference after each step (:meth:`accept`)."""
        return f"{type(self).__name__} moves its reference after each step (accept)"

    def peak_stress(self, q):
        return self.solid.peak_stress(q[:self.ne])

    def probe(self, q):
        return self.solid.probe(q[:self.ne])

    def probe_rotations(self, q):
        return self.solid.probe_rotations(q[:self.ne])

    def max_displacement(self, q):
        return self.solid.max_displacement(q[:self.ne])

    def vtk_geometry(self):
        """The solid's mesh in the body frame (undeformed)."""
        return self.solid.vtk_geometry()

    def vtk_fields(self, q, v):
        """The solid's fields of the elastic coordinates (body frame)."""
        return self.solid.vtk_fields(q[:self.ne], v[:self.ne])


def _axial(M):
    """The vector ``eps_kij M_ij``: ``int rho rho x y`` from ``M = int rho rho y^T``."""
    return np.array([M[1, 2] - M[2, 1], M[2, 0] - M[0, 2], M[0, 1] - M[1, 0]])

