"""The rigid-body special case, Eq. (59): six coordinates and the inertia dyadic only.

A rigid body of mass ``m`` has a reference point G fixed in it, its centre of
mass at ``c`` (body components, the paper's ``rho_C``) and the inertia dyadic
``I`` about G (body components).  Eq. (59) with the generalized speeds
``u = (r_G', omega)`` (inertial velocity of G, body-frame angular velocity),
whose velocity coefficients are ``gamma^G_j = e_j, beta_j = 0`` for the first
three and ``gamma^G_j = 0, beta_j = e_j`` for the last three, reads

    m (r_G'' + A^T (omega' x c + omega x (omega x c))) = m g + F + A^T F_b
    I omega' + omega x I omega + m c x (A r_G'') = c x (A m g) + tau + M(A)

(``A`` inertial to body components, Eq. 16; ``g`` gravity and ``F`` the sum
of constant dead forces, inertial components; ``F_b`` the sum of follower
forces, fixed in the body, and ``tau`` a constant torque about G, body
components; ``M(A) = sum_n X_n x (A f_n)`` the moment about G of the dead
forces ``f_n`` acting at the body points ``X_n``: with their first moment
``Q = sum_n f_n X_n^T``, ``M~ = A Q - Q^T A^T``).  A pin at G
(``pinned=True``) is the constraint ``r_G'' = 0``; eliminating it through the
generalized speeds (Eqs. 52-57, with ``Phi`` selecting ``omega``) leaves the
last three rows and columns.

A base whose origin accelerates by ``a_b(t)`` (inertial, no rotation) carries
the body's coordinates: ``r_G`` is then measured from the base's origin and the
equations hold with ``g`` replaced by ``g - a_b(t)`` (the base frame's
inertial force, Eq. 44's ``A r_G''`` term for ``A = I``); a pinned body's pin
moves with the base.

Rotation parametrization: the attitude lives on the rotation group.  The model
keeps a reference rotation ``R_n = A^T`` (body to inertial) of the last
accepted step, and its rotational unknown is an incremental rotation vector
``psi`` with ``R = R_n exp(psi~)``; velocities and accelerations are the body
angular velocity and its derivative.  Because the integrator's ``q`` then
starts each step at ``psi = 0``, its update ``psi_{n+1} = h v_n + h^2 ((1/2 -
beta) x_n + beta x_{n+1})`` is the Lie-group generalized-alpha method of
Bruls & Cardona (2010) / Arnold, Bruls & Cardona (2012), second-order
accurate, and after the step :meth:`RigidBody.accept` moves ``R_n`` by
``exp(psi)`` and sets ``psi`` back to 0.  Why not quaternions: a unit
quaternion needs a normalization constraint (an index-3 algebraic equation
and a multiplier) and a kinematic equation for its derivative; the rotation
vector increment needs neither, never meets a singularity (``|psi|`` is one
step's rotation), and keeps any number of turns and any attitude valid.  The
tangent ``T(psi)`` of the exponential map (``exp(psi + dpsi) = exp(psi)
exp(T(psi) dpsi)``) enters the derivatives with respect to ``psi``.
"""

import numpy as np

from ..kinematics.rotations import rotation, skew, tangent_operator
from .protocol import RIGID_FRAME, VectorSpaceDefaults

__all__ = ["RigidBody", "RigidPart", "eq59_wrench", "rigid_arrays"]

_EYE = np.eye(3)


def eq59_wrench(mass, first_moment, inertia, omega, omega_dot, acceleration):
    """Eq. (59)'s inertia forces at the frame origin G and their derivatives, body components.

    ``F = m e + omega' x s + omega x (omega x s)``, ``M = I omega' + omega x I omega + s x e``, with ``s = m c``
    the first moment (kg m) and ``I`` the inertia dyadic about G, ``e = A (r_G'' - g)`` the origin's
    acceleration (gravity folded in).

    Returns
    -------
    W : (6,) array
        ``(F, M)`` (N, N m).
    Ws : (6, 9) array
        ``dW / d(omega, omega', e)``.
    """
    s, w = first_moment, omega
    S, Wk, Iw = skew(s), skew(w), inertia @ w  # cross products as skew products: 3-vectors, called per evaluation
    W = np.concatenate([mass * acceleration - S @ omega_dot + Wk @ (Wk @ s),
                        inertia @ omega_dot + Wk @ Iw + S @ acceleration])
    Ws = np.zeros((6, 9))
    Ws[:3, :3] = (w @ s) * _EYE + w[:, None] * s - 2.0 * s[:, None] * w
    Ws[:3, 3:6] = -S
    Ws[:3, 6:] = mass * _EYE
    Ws[3:, :3] = Wk @ inertia - skew(Iw)
    Ws[3:, 3:6] = inertia
    Ws[3:, 6:] = S
    return W, Ws


class RigidBody(VectorSpaceDefaults):
    """Residual and tangent of Eq. (59) for one rigid body, on the rotation group.

    Parameters
    ----------
    mass : float
        ``m`` (kg).
    inertia : (3, 3) array_like
        Inertia dyadic about the reference point G, body components (kg m^2).
    center : (3,) array_like
        Centre of mass relative to G, body components (m).
    attitude : (3, 3) array_like
        Initial rotation body -> inertial (``A^T``).
    position : (3,) array_like
        Initial position of G, inertial components (m).
    gravity, force : (3,) array_like
        Gravitational acceleration (m/s^2) and a constant force at the centre
        of mass (N), inertial components.
    torque : (3,) array_like
        Constant torque about G, body components (N m): the moment of the follower forces too.
    pinned : bool
        G held fixed in inertial space: three coordinates (the rotation) only.
    size : float, optional
        A length of the body (m): the divergence bound of a run and the reach that scales the
        rotation coordinates (``1 / size`` rad); default: the radius of gyration about G,
        ``sqrt(tr I / 2 m)``.
    follower_force : (3,) array_like, optional
        The sum ``F_b`` of the forces fixed in the body (N), body components.
    dead_loads : tuple, optional
        ``(F, Q)``: the sum (N, inertial components) and the first moment ``Q = sum_n f_n X_n^T``
        (N m, 3x3) of constant dead forces ``f_n`` at body points ``X_n`` (body components, m, from G),
        added to ``force`` (which acts at the centre of mass).
    base_acceleration : callable, optional
        ``a_b(t)`` (m/s^2, inertial): the acceleration of the non-rotating base the coordinates are
        measured in.

    Coordinates ``q``: ``(r_G, psi)``, or ``psi`` when pinned (kinds ``"displacement"`` and
    ``"angle"``); velocities ``(r_G', omega)``, or ``omega``.
    """

    warnings = ()

    def __init__(self, mass, inertia, center=(0.0, 0.0, 0.0), attitude=None, position=(0.0, 0.0, 0.0),
                 gravity=(0.0, 0.0, 0.0), force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0), pinned=False, size=None,
                 follower_force=(0.0, 0.0, 0.0), dead_loads=None, base_acceleration=None):
        self.mass = float(mass)
        self.inertia = np.asarray(inertia, dtype=float).reshape(3, 3)
        self.center = np.asarray(center, dtype=float)
        self.reference = np.eye(3) if attitude is None else np.asarray(attitude, dtype=float).copy()
        self.position = np.asarray(position, dtype=float).copy()  # r_G of a pinned body
        self.gravity = np.asarray(gravity, dtype=float)
        self.force = np.asarray(force, dtype=float)
        self.torque = np.asarray(torque, dtype=float)
        self.follower_force = np.asarray(follower_force, dtype=float)
        dead, first = (np.zeros(3), np.zeros((3, 3))) if dead_loads is None else dead_loads
        self.dead_force = self.force + np.asarray(dead, dtype=float)  # F: every dead force, inertial
        self.first_moment = np.outer(self.force, self.center) + np.asarray(first, dtype=float).reshape(3, 3)  # Q
        self.base_acceleration = base_acceleration
        self.terms = ("rigid_body",) + tuple(name for name, on in (
            ("gravity", any(self.gravity)), ("base_translation", base_acceleration is not None),
            ("applied_load", any(self.force) or any(self.torque) or any(self.follower_force) or np.any(dead)))
            if on)
        self.pinned = bool(pinned)
        self.ndof = 3 if self.pinned else 6
        self._rows = slice(3, 6) if self.pinned else slice(0, 6)
        self.size = float(size) if size else float(np.sqrt(np.trace(self.inertia) / (2.0 * self.mass)))
        self.coordinate_kinds = ("displacement",) * (self.ndof - 3) + ("angle",) * 3
        self.coordinate_scales = np.concatenate([np.ones(self.ndof - 3), np.full(3, 1.0 / self.size)])
        self.probe_names, self._probes = [], np.zeros((0, 3))
        self._geometry = (self.position[None, :].copy(), [("vertex", np.zeros((1, 1), dtype=int))])  # G
        self._speeds = np.zeros(self.ndof)

    @classmethod
    def from_scene(cls, scene, motion):
        """The scene's body declared rigid (``flexdyn run --model rigid``).

        Mass, centre of mass and inertia dyadic come from the solid path's mesh of the body (generated
        from ``[body]`` and ``[solid]``, or ``solid.mesh``; :meth:`SolidModel.mass_properties`), G at
        the frame origin.  It flies free, or turns about a pin at G (``rigid.pinned``), under
        ``loads.gravity`` and the resultants of the solid's nodal loads (``loads.tip_force``,
        ``loads.line_load``, ``loads.traction``: followers or, with ``loads.frame = "inertial"``,
        dead loads), from ``rigid.velocity`` and ``rigid.angular_velocity``, in the base frame of
        ``motion.base_acceleration`` and ``[base]``.  Its rotation is its own: the scene's
        ``motion.kind`` must be ``"none"`` (:mod:`flexdyn.scene.ledger`).  Probes report the
        displacement of their material point (a probe at ``s``: the centre line's point) in
        inertial components, relative to the base.
        """
        from .solid import SolidModel

        solid = SolidModel.from_scene(scene, motion)
        mass, center, inertia = solid.mass_properties()
        X, follower, dead = solid.X, solid.load, solid.dead_load  # nodal forces (nodes, 3), N
        base = (lambda t: motion.origin(t)[2]) if motion.translating else None
        body = cls(mass, inertia, center, gravity=scene.loads.gravity, pinned=scene.rigid.pinned, size=solid.size,
                   torque=np.cross(X, follower).sum(axis=0), follower_force=follower.sum(axis=0),
                   dead_loads=None if dead is None else (dead.sum(axis=0), dead.T @ X), base_acceleration=base)
        x0 = scene.root_x
        body.probe_names = list(scene.probes)
        body._probes = np.array([at if isinstance(at, tuple) else (x0 + at, 0.0, 0.0)
                                 for at in scene.probes.values()], dtype=float).reshape(-1, 3)
        body._geometry = solid.vtk_geometry()
        body._speeds = np.concatenate([[] if body.pinned else scene.rigid.velocity, scene.rigid.angular_velocity])
        return body

    # -- the state on the group ---------------------------------------------------------

    def _full(self, x, position=False):
        """A 6-vector ``(translation, rotation)`` from the model's coordinates."""
        if not self.pinned:
            return np.asarray(x, dtype=float)
        return np.concatenate([self.position if position else np.zeros(3), x])

    def attitude(self, q):
        """Rotation body -> inertial at coordinates ``q`` (``A^T`` of Eq. 16)."""
        return self.reference @ rotation(self._full(q)[3:])

    def accept(self, state):
        """Move the reference attitude by the step's increment ``psi`` and zero it (integrator hook)."""
        psi = state.q[-3:]
        self.reference = self.reference @ rotation(psi)
        state.q = state.q.copy()
        state.q[-3:] = 0.0
        return state

    def nodal_frames(self, q):
        """None: the coordinates include the body's attitude, which the frames would have to turn too."""
        return None

    def rigid_body_modes(self):
        """None: the rigid motion is in the coordinates themselves."""
        return None

    # -- the model interface used by the integrators ------------------------------------

    def residual(self, t, q, v, a):
        """Residual of Eq. (59): inertia forces minus applied forces (N, N m)."""
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual and ``cq dR/dq + cv dR/dv + ca dR/da`` (dense, 6x6 or 3x3 when pinned)."""
        q, v, a = self._full(q, True), self._full(v), self._full(a)
        m, I, c = self.mass, self.inertia, self.center
        psi, w, wd, rdd = q[3:], v[3:], a[3:], a[:3]
        R = self.reference @ rotation(psi)
        T = tangent_operator(psi)
        g = self.gravity if self.base_acceleration is None else self.gravity - self.base_acceleration(t)
        e = R.T @ (rdd - g)  # the acceleration of G less gravity, body components
        W, Ws = eq59_wrench(m, m * c, I, w, wd, e)
        B = R.T @ self.first_moment  # sum_n (A f_n) X_n^T: the dead forces' moment M~ = B - B^T
        dead_moment = np.array([B[2, 1] - B[1, 2], B[0, 2] - B[2, 0], B[1, 0] - B[0, 1]])
        r = np.concatenate([R @ (W[:3] - self.follower_force) - self.dead_force, W[3:] - self.torque - dead_moment])
        J = np.zeros((6, 6))  # the speeds' blocks are Ws's, turned; the attitude's through T
        spin = np.cross(wd, c) + np.cross(w, np.cross(w, c))  # body-frame acceleration of the centre rel. G
        J[:3, 3:] = cq * (-m * R @ skew(spin) + R @ skew(self.follower_force)) @ T + R @ (cv * Ws[:3, :3]
                                                                                          + ca * Ws[:3, 3:6])
        J[:3, :3] = ca * R @ Ws[:3, 6:] @ R.T
        J[3:, 3:] = cq * (skew(c) @ skew(m * e) - B + np.trace(B) * np.eye(3)) @ T + cv * Ws[3:, :3] + ca * Ws[3:, 3:6]
        J[3:, :3] = ca * Ws[3:, 6:] @ R.T
        rows = self._rows
        return r[rows], J[rows, rows]

    # -- what runs report ---------------------------------------------------------------

    def kinetic_energy(self, q, v):
        """``T = m |r_G'|^2 / 2 + m r_G' . A^T (omega x c) + omega . I omega / 2`` (J)."""
        v = self._full(v)
        R = self.attitude(q)
        return float(0.5 * self.mass * v[:3] @ v[:3] + self.mass * v[:3] @ R @ np.cross(v[3:], self.center)
                     + 0.5 * v[3:] @ self.inertia @ v[3:])

    def potential_energy(self, q):
        """``-m g . r_C`` (J): gravity on the centre of mass, zero at the inertial origin."""
        return float(-self.mass * self.gravity @ self.centre_of_mass(q))

    def centre_of_mass(self, q):
        """Inertial position of the centre of mass (m)."""
        return self._full(q, True)[:3] + self.attitude(q) @ self.center

    def angular_momentum(self, q, v):
        """Angular momentum about the inertial origin, inertial components (N m s)."""
        v = self._full(v)
        R, m, c = self.attitude(q), self.mass, self.center
        rG = self._full(q, True)[:3]
        velocity_c = v[:3] + R @ np.cross(v[3:], c)
        central = self.inertia - m * ((c @ c) * np.eye(3) - np.outer(c, c))  # about the centre of mass
        return m * np.cross(rG + R @ c, velocity_c) + R @ central @ v[3:]

    def linear_momentum(self, q, v):
        """``m r_C'`` (N s), inertial components."""
        v = self._full(v)
        return self.mass * (v[:3] + self.attitude(q) @ np.cross(v[3:], self.center))

    def strain_energy(self, q):
        """A rigid body stores no elastic energy."""
        return 0.0

    # -- what flexdyn run needs of a scene's rigid body (see from_scene) ---------------------

    def _displaced(self, q, points):
        """Displacements (m, inertial components) of body points given by their undeformed positions."""
        return (self._full(q, True)[:3] - self.position) + points @ (self.attitude(q).T - np.eye(3))

    def probe(self, q):
        """Displacements of the probes' material points, inertial components, (n_probes, 3), m."""
        return self._displaced(q, self._probes)

    def max_displacement(self, q):
        """How far G has moved (m): rotation is no divergence of a rigid body."""
        return float(np.linalg.norm(self._full(q, True)[:3] - self.position))

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: the body at its initial position and attitude (a rigid body has no deflected
        shape) with :meth:`initial_velocity`."""
        q0 = np.zeros(self.ndof)
        if not self.pinned:
            q0[:3] = self.position
        return q0, self.initial_velocity()

    def check_state(self, t, q):
        """Every attitude is admissible."""
        return None

    stress_measure = None  #: a rigid body has no stresses

    def compiled_kernel(self):
        """The Python loop: the attitude moves its reference after each step (:meth:`accept`)."""
        return f"{type(self).__name__} moves its reference after each step (accept)"

    def peak_stress(self, q):
        return None

    def initial_velocity(self):
        """``(r_G', omega)`` at t = 0 from ``rigid.velocity`` and ``rigid.angular_velocity`` (``omega`` if pinned)."""
        return self._speeds.copy()

    rigid_columns = ("omega_x", "omega_y", "omega_z", "H_X", "H_Y", "H_Z", "energy")

    def rigid_history(self, t, q, v):
        """A row of ``rigid.csv``: body angular velocity (rad/s), angular momentum about the inertial origin
        (N m s) and kinetic plus potential energy (J)."""
        return [*self._full(v)[3:], *self.angular_momentum(q, v), self.kinetic_energy(q, v) + self.potential_energy(q)]

    def vtk_geometry(self):
        """The solid mesh of the body (undeformed)."""
        return self._geometry

    def vtk_fields(self, q, v):
        """Point data: displacement and velocity (inertial components) of the mesh's vertices."""
        points = np.asarray(self._geometry[0], dtype=float)
        w = self._full(v)
        velocity = w[:3] + np.cross(w[3:], points) @ self.attitude(q).T
        return {"displacement": self._displaced(q, points), "velocity": velocity}, {}



class RigidPart:
    """A rigid body of a system (:mod:`flexdyn.models.system`): no coordinates of its own; its frame's
    motion is the joints'.  The wrench on its frame is Eq. (59)'s left side at G, the frame origin:

        F = m (a0 + omega' x c + omega x (omega x c)),   M = I omega' + omega x I omega + m c x a0 - tau

    (body components; ``a0 = A (r_G'' - g)``, gravity folded in by the system).

    Parameters
    ----------
    mass, inertia, center, torque
        As :class:`RigidBody`'s.
    size : float, optional
        A length of the body (m); default the radius of gyration about G.
    probes : dict, optional
        Name -> body-frame point (m) of the probes (their displacement is zero in the body frame).
    geometry : tuple, optional
        ``(points, cells)`` for VTK; default the point G.
    """

    ndof = 0
    coordinate_kinds = ()
    coordinate_scales = np.zeros(0)
    terms = ("rigid_body",)
    warnings = ()

    def __init__(self, mass, inertia, center=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0), size=None, probes=None,
                 geometry=None):
        self.mass = float(mass)
        self.inertia = np.asarray(inertia, dtype=float).reshape(3, 3)
        self.center = np.asarray(center, dtype=float)
        self.torque = np.asarray(torque, dtype=float)
        self.size = float(size) if size else float(np.sqrt(np.trace(self.inertia) / (2.0 * self.mass)))
        self.probe_names = list(probes or {})
        self.probe_points = np.array([probes[k] for k in self.probe_names], dtype=float).reshape(-1, 3)
        self._geometry = geometry or (np.zeros((1, 3)), [("vertex", np.zeros((1, 1), dtype=int))])

    def frame_rows(self, frame, q, v, a, cq, cv, ca, tangent=True):
        """:class:`flexdyn.models.protocol.FrameRows` with no rows: the wrench of Eq. (59)
        (:func:`eq59_wrench`) less the torque, and its derivatives by ``(omega, omega', a0)``."""
        from .protocol import FrameRows

        W, Ws = eq59_wrench(self.mass, self.mass * self.center, self.inertia, frame.omega, frame.omega_dot,
                            frame.base_acceleration)
        W[3:] -= self.torque
        if not tangent:
            return FrameRows(np.zeros(0), None, W, None, None, None)
        return FrameRows(np.zeros(0), np.zeros((0, 0)), W, np.zeros((6, 0)), np.zeros((0, 9)), Ws)

    def frame_kernel(self):
        """The compiled form of :meth:`frame_rows` (:func:`rigid_arrays`)."""
        return rigid_arrays(self.mass, self.mass * self.center, self.inertia, self.torque)

    def attachment(self, at, source=None, key=None):
        """Any point ``[x, y, z]`` (m, body components) of the rigid body: it does not move in the frame."""
        from ..errors import SceneError
        from .protocol import Attachment

        if isinstance(at, dict):
            raise SceneError(f"a rigid body has no named boundaries; give a point [x, y, z], got {at!r}",
                             source=source, key=key)
        points = np.asarray(self._geometry[0], dtype=float)
        x = np.asarray(at, dtype=float)
        if len(points) > 1:
            low, high = points.min(axis=0), points.max(axis=0)
            slack = 1e-9 * max(1.0, float(np.abs(points).max()))
            if np.any(x < low - slack) or np.any(x > high + slack):
                raise SceneError(f"the point {x.tolist()} lies outside the body (its box {low.tolist()} to "
                                 f"{high.tolist()} m)", source=source, key=key)
        return Attachment(x, np.zeros((3, 0)), np.zeros((3, 0)), np.zeros((3, 0)))

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        return np.zeros(0), np.zeros(0)

    def check_state(self, t, q):
        return None

    def probe(self, q):
        """Zero: material points do not move in a rigid body's frame."""
        return np.zeros((len(self.probe_names), 3))

    def max_displacement(self, q):
        return 0.0

    def probe_history(self, Q):
        """Zeros, (m, n_probes, 3)."""
        return np.zeros((len(Q), len(self.probe_names), 3))

    def max_displacement_history(self, Q):
        return np.zeros(len(Q))

    def first_inadmissible(self, t, Q):
        """Every state is admissible."""
        return None

    def strain_energy(self, q):
        return 0.0

    def vtk_geometry(self):
        return self._geometry

    def vtk_fields(self, q, v):
        n = len(self._geometry[0])
        return {"displacement": np.zeros((n, 3)), "velocity": np.zeros((n, 3))}, {}

    def kinetic_energy(self, omega, velocity):
        """``m |v|^2 / 2 + m v . (omega x c) + omega . I omega / 2`` (J), ``v`` the origin's velocity,
        both in body components."""
        return float(0.5 * self.mass * velocity @ velocity + self.mass * velocity @ np.cross(omega, self.center)
                     + 0.5 * omega @ self.inertia @ omega)


def rigid_arrays(mass, first_moment, inertia, torque):
    """``(RIGID_FRAME, data, header)`` of a rigid body: its mass (kg), first moment ``m c`` (kg m), inertia
    dyadic about the frame origin (kg m^2) and constant torque (N m), body components."""
    data = np.concatenate([[mass], first_moment, np.ravel(inertia), torque]).astype(float)
    return RIGID_FRAME, data, np.zeros(0, dtype=np.int64)
