"""A hub with its own inertia, driven by a torque law, carrying the planar beam (Eq. 51).

The hub angle ``theta`` joins the beam's elastic coordinates ``q`` as the
last generalized coordinate; the body frame turns with the hub, so the frame
rate of Eq. (67) is ``w = theta'`` and its derivative ``w' = theta''``.  The
angular velocity coefficient of ``theta`` is ``beta = k`` (Eqs. 33, 57) and
its velocity coefficient in the body frame is ``k x (r0 + d)``: Eq. (51) for
that coordinate is the balance of the angular momentum about the axis,

    d/dt [ w (J_hub + J(q)) + g(q) . q' ] = tau(t, theta, w) + M(q),

with the beam's inertia about the axis ``J(q) = int rho A ((X + u)^2 + v^2) ds
+ int I_m ds = J_0 + 2 c . q + q . S q``, its coupling ``g(q) = e + E q``
(``c``, ``S``, ``e``, ``E``: the beam model's centrifugal load, softening
matrix, Euler load and Euler stiffness, so that the coupling is exactly the
transpose of the Euler terms in the elastic rows), i.e.

    R_theta = w' (J_hub + J(q)) + 2 w (c + S q) . q' + g(q) . q'' - tau - M(q),

``M(q)`` the moment about the axis of the body-fixed loads (Eqs. 36, 39; the
beam model's ``load_moment``).

The elastic rows are Eq. (67) with ``w = theta'`` and ``w' = theta''``.  The
motion conserves ``E = T + U`` up to the work of the hub torque,
``T = q'.M q'/2 + w g(q).q' + w^2 (J_hub + J(q))/2`` (:meth:`HubBeamModel.energy`), and
of the loads (:meth:`HubBeamModel.load_power`).

Torque laws (:class:`TorqueLaw`): a constant, a table ``t, torque`` (linear
interpolation, ends held), or a PD law tracking a reference rotation (the
scene's ``[motion]``: the spin-up of Eq. 68, a table or a constant rate),
``tau = J_ff w_ref' + k_d (w_ref - w) + k_p (theta_ref - theta)``, with the
feed-forward inertia ``J_ff = J_hub + J_0`` of the undeformed assembly.
"""

import numpy as np

from ..kinematics import motion as motions
from ..errors import SceneError
from . import hub_kernels

__all__ = ["TorqueLaw", "HubBeamModel", "FreeBeamModel", "simulate_hub"]


class TorqueLaw:
    """Hub torque ``tau(t, theta, w)`` (N m) and its derivatives in ``theta`` and ``w``.

    Parameters
    ----------
    kind : {"constant", "table", "pd"}
    value : float
        The constant torque (N m).
    times, torques : array_like
        The table (s, N m).
    reference : flexdyn.kinematics.motion.AxisSpin
        The rotation a PD law tracks.
    kp, kd : float
        PD gains (N m/rad, N m s/rad).
    feedforward : float
        ``J_ff`` (kg m^2) multiplying the reference acceleration.
    """

    def __init__(self, kind, value=0.0, times=None, torques=None, reference=None, kp=0.0, kd=0.0,
                 feedforward=0.0):
        if kind not in ("constant", "table", "pd"):
            raise ValueError(f"unknown torque law {kind!r}")
        self.kind, self.value = kind, float(value)
        self.times = None if times is None else np.asarray(times, dtype=float)
        self.torques = None if torques is None else np.asarray(torques, dtype=float)
        self.reference, self.kp, self.kd, self.feedforward = reference, float(kp), float(kd), float(feedforward)

    def __call__(self, t, theta, w):
        """``(tau, dtau/dtheta, dtau/dw)``."""
        if self.kind == "constant":
            return self.value, 0.0, 0.0
        if self.kind == "table":
            return float(np.interp(t, self.times, self.torques)), 0.0, 0.0
        ref = self.reference
        tau = (self.feedforward * ref.acceleration(t) + self.kd * (ref.rate(t) - w)
               + self.kp * (ref.angle(t) - theta))
        return tau, -self.kp, -self.kd

    def describe(self):
        out = {"kind": self.kind}
        if self.kind == "constant":
            out["value"] = self.value
        elif self.kind == "pd":
            out.update(kp=self.kp, kd=self.kd, feedforward=self.feedforward, reference=self.reference.describe())
        return out


class HubBeamModel:
    """Beam of :class:`flexdyn.models.beam.BeamModel` on a hub whose angle is a coordinate (the last).

    Parameters
    ----------
    beam : flexdyn.models.beam.BeamModel
        Built with every spin and Euler term (its motion only gives the initial rate).
    inertia : float
        ``J_hub`` (kg m^2), the hub's own moment of inertia about the axis.
    torque : TorqueLaw
        The applied hub torque.
    initial_speed : float
        Hub rate at t = 0 (rad/s).
    """

    def __init__(self, beam, inertia, torque, initial_speed=0.0):
        self.beam, self.hub_inertia, self.torque = beam, float(inertia), torque
        self.initial_speed = float(initial_speed)
        self.ndof = beam.ndof + 1
        self.terms = beam.terms + ("hub",)
        self.probe_names = beam.probe_names
        span, section = beam.span, beam.section
        X = beam.root_offset + span.s
        rotary = section.rhoI * span.w.sum() if "rotary_inertia" in beam.terms else 0.0
        self.beam_inertia = float(section.rhoA * span.w @ (X * X) + rotary)  # J_0

    @classmethod
    def from_scene(cls, scene, motion):
        """The hub model of a scene with ``hub.torque`` other than ``"prescribed"``; ``motion`` is the PD target."""
        from .beam import BeamModel

        hub = scene.hub
        for key, given, why in (
                ("loads.gravity", any(scene.loads.gravity) and not hub.free, "gravity needs hub.free = true"),
                ("motion.base_acceleration", any(scene.motion.base_acceleration), "G moves only with hub.free")):
            if given:
                raise SceneError(f"not supported with a torque-driven hub (hub.torque = {hub.torque!r}): {why}",
                                 source=scene.source, key=key)
        frame = motions.ConstantSpin(hub.initial_speed)
        frame.spinning = frame.accelerating = True  # the rate is an unknown: every inertia term is needed
        beam = BeamModel.from_scene(scene, frame)
        model = cls(beam, hub.inertia, None, hub.initial_speed)
        if hub.torque == "constant":
            law = TorqueLaw("constant", hub.torque_value)
        elif hub.torque == "table":
            try:
                data = np.genfromtxt(hub.torque_table, delimiter=",", names=True)
                law = TorqueLaw("table", times=np.atleast_1d(data["t"]), torques=np.atleast_1d(data["torque"]))
            except (OSError, ValueError, TypeError) as exc:
                raise SceneError(f"cannot read the torque table (columns t,torque): {exc}",
                                 source=scene.source, key="hub.torque_table") from None
        else:
            law = TorqueLaw("pd", reference=motion, kp=hub.kp, kd=hub.kd,
                            feedforward=(hub.inertia + model.beam_inertia) if hub.feedforward else 0.0)
        model.torque = law
        return model

    # -- pieces of the hub row ----------------------------------------------------------

    def _split(self, x):
        return x[:-1], x[-1]

    def axis_inertia(self, q):
        """``J_hub + J(q)`` (kg m^2): moment of inertia of hub and deformed beam about the axis."""
        b = self.beam
        return self.hub_inertia + self.beam_inertia + 2.0 * b.centrifugal_load @ q + q @ b.softening @ q

    def coupling(self, q):
        """``g(q) = e + E q``: the hub-beam inertia coupling (kg m, per coordinate)."""
        return self.beam.euler_load + self.beam.euler_stiffness @ q

    # -- the model interface ------------------------------------------------------------

    def residual(self, t, q, v, a):
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (Eq. 67 rows, then the hub row) and ``cq dR/dq + cv dR/dv + ca dR/da`` (dense)."""
        b = self.beam
        qe, theta = self._split(q)
        ve, w = self._split(v)
        ae, wd = self._split(a)
        re, Jee = b.evaluate_spin(t, w, wd, qe, ve, ae, cq, cv, ca)
        g = self.coupling(qe)
        p = b.centrifugal_load + b.softening @ qe
        inertia = self.axis_inertia(qe)
        tau, dtau_dtheta, dtau_dw = self.torque(t, theta, w)
        n = self.ndof
        r = np.empty(n)
        r[:-1] = re
        moment, arm = b.load_moment  # of the body-fixed loads (Eqs. 36, 39) about the axis
        r[-1] = wd * inertia + 2.0 * w * (p @ ve) + g @ ae - tau - moment - arm @ qe
        J = np.empty((n, n))
        J[:-1, :-1] = Jee
        J[:-1, -1] = cv * (b.gyroscopic @ ve - 2.0 * w * p) + ca * g
        J[-1, :-1] = (cq * (2.0 * wd * p + 2.0 * w * (b.softening @ ve) + b.euler_stiffness.T @ ae - arm)
                      + cv * 2.0 * w * p + ca * g)
        J[-1, -1] = -cq * dtau_dtheta + cv * (2.0 * (p @ ve) - dtau_dw) + ca * inertia
        return r, J

    def compiled_kernel(self):
        """``(kernel, data, header)`` for the compiled time loop (:mod:`flexdyn.models.hub_kernels`), or a
        sentence saying why this model has none (numba missing, frame loads, a PD law tracking a
        motion without a compiled form)."""
        law = self.torque
        if hub_kernels.evaluate is None:
            return "numba is not installed"
        if self.beam._frame_loads:
            return "the frame loads (base translation, gravity) have no compiled form"
        if law.kind == "constant":
            torque = (hub_kernels.CONSTANT, [law.value])
        elif law.kind == "table":
            torque = (hub_kernels.TABLE, np.concatenate([law.times, law.torques]))
        else:
            reference = law.reference.spin_parameters()
            if reference is None:
                return f"the PD law's reference {type(law.reference).__name__} has no compiled form"
            torque = (hub_kernels.PD, [law.kp, law.kd, law.feedforward, *reference])
        moment, arm = self.beam.load_moment
        data, header = hub_kernels.pack(self.beam._packed, self.hub_inertia + self.beam_inertia, moment, arm,
                                        torque)
        return hub_kernels.evaluate, data, header

    # -- what runs report ---------------------------------------------------------------

    def energy(self, q, v):
        """Kinetic energy of hub and beam plus the beam's elastic energy (J)."""
        qe, _ = self._split(q)
        ve, w = self._split(v)
        T = 0.5 * ve @ self.beam.mass @ ve + w * (self.coupling(qe) @ ve) + 0.5 * w * w * self.axis_inertia(qe)
        return float(T + self.beam.strain_energy(qe))

    rigid_columns = ("theta", "omega", "torque", "energy")

    def rigid_history(self, t, q, v):
        """A row of ``rigid.csv``: hub angle (rad), rate (rad/s), torque (N m), kinetic plus elastic energy (J)."""
        return [q[-1], v[-1], self.torque(t, q[-1], v[-1])[0], self.energy(q, v)]

    def load_power(self, q, v):
        """Power of the body-fixed loads (W): ``Q . q'`` on the beam and their moment times ``w``."""
        qe, _ = self._split(q)
        ve, w = self._split(v)
        moment, arm = self.beam.load_moment
        return float(self.beam.applied_load @ ve + w * (moment + arm @ qe))

    def angular_momentum(self, q, v):
        """``H = w (J_hub + J(q)) + g(q) . q'`` (N m s) about the axis: ``H' = tau + M`` is the hub row."""
        qe, _ = self._split(q)
        ve, w = self._split(v)
        return float(w * self.axis_inertia(qe) + self.coupling(qe) @ ve)

    def strain_energy(self, q):
        return self.beam.strain_energy(self._split(q)[0])

    def probe(self, q):
        return self.beam.probe(self._split(q)[0])

    def max_displacement(self, q):
        return self.beam.max_displacement(self._split(q)[0])

    def probe_history(self, Q):
        return self.beam.probe_history(Q[:, :-1])

    def max_displacement_history(self, Q):
        return self.beam.max_displacement_history(Q[:, :-1])

    def initial_displacement(self, shape, amplitude, t=0.0):
        """The beam's initial deflection (at the initial hub speed) and ``theta = 0``."""
        return np.append(self.beam.initial_displacement(shape, amplitude, t), 0.0)

    def initial_velocity(self):
        """Zero elastic velocities and the initial hub speed."""
        v = np.zeros(self.ndof)
        v[-1] = self.initial_speed
        return v

    def vtk_geometry(self, points=None):
        return self.beam.vtk_geometry(points)

    def vtk_fields(self, q, v):
        return self.beam.vtk_fields(self._split(q)[0], self._split(v)[0])


def simulate_hub(model, scheme, t_end, step, q0=None, tolerance=1e-10):
    """Integrate a hub model; histories of the hub and the energy balance.

    Returns
    -------
    dict
        ``t``, ``theta`` (rad), ``omega`` (rad/s), ``torque`` (N m), ``probes``
        (n, n_probes, 3 body-frame displacements, m), ``energy`` (J, kinetic plus
        elastic), ``work`` (J, of the hub torque and the body-fixed loads, by the
        trapezoidal rule on the step's end points, the quadrature of the trapezoidal scheme),
        ``angular_momentum`` (N m s, about the axis).
    """
    from ..solvers.integrator import integrate

    q0 = np.zeros(model.ndof) if q0 is None else np.asarray(q0, dtype=float)
    v0 = model.initial_velocity()
    out = {key: [] for key in ("t", "theta", "omega", "torque", "probes", "energy", "work", "angular_momentum")}
    power = []

    def record(t, q, v):
        tau = model.torque(t, q[-1], v[-1])[0]
        power.append(tau * v[-1] + model.load_power(q, v))
        work = out["work"][-1] + 0.5 * (t - out["t"][-1]) * (power[-1] + power[-2]) if out["t"] else 0.0
        values = (t, q[-1], v[-1], tau, model.probe(q), model.energy(q, v), work, model.angular_momentum(q, v))
        for key, value in zip(out, values):
            out[key].append(value)

    record(0.0, q0, v0)
    for state in integrate(model, scheme, q0, v0, 0.0, t_end, step, tolerance):
        record(state.t, state.q, state.v)
    return {key: np.array(value) for key, value in out.items()}


_TURN = np.array([[0.0, -1.0], [1.0, 0.0]])  # k x, in the plane


def _planar(theta):
    """Rotation body -> inertial by ``theta`` about ``z``, in the plane."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


class FreeBeamModel:
    """A free-floating planar body: a rigid hub at G with the beam clamped to it, G free in the plane.

    Coordinates: the beam's, the hub angle ``theta`` (as in
    :class:`HubBeamModel`), then ``r_G = (X, Y)`` (inertial, m).  With the
    velocity coefficients ``gamma^G`` of ``X`` and ``Y`` (Eq. 27) Eq. (51) adds
    the base-translation load ``rho A (A r_G'')`` to the elastic rows (the
    beam's own term), the moment ``(k x s) . A r_G''`` of the first moment
    ``s = int rho A (X + u, v) ds`` to the hub row, and two rows of linear
    momentum,

        m r_G'' + A^T (s'' + 2 w k x s' + w' k x s - w^2 s) = 0,

    ``m`` the hub's mass plus the beam's.  Gravity ``g`` (in the plane,
    inertial) enters as ``r_G'' - g`` in place of ``r_G''`` (Eq. 36: its
    generalized forces are those of a base acceleration ``-g``).  A rigid body is
    the limit of an infinitely stiff beam (compare :class:`flexdyn.models.rigid.RigidBody`,
    Eq. 59); pinning G (:mod:`flexdyn.models.constraints`) gives the hub, under gravity too.
    """

    def __init__(self, hub, hub_mass=0.0, velocity=(0.0, 0.0), gravity=(0.0, 0.0)):
        self.hub = hub
        beam = hub.beam
        self.ndof = hub.ndof + 2
        self.terms = hub.terms + ("free_translation",)
        self.probe_names = beam.probe_names
        self.first = beam._translation  # (2, n): s = s0 + B q
        self.s0 = np.array([beam.section.rhoA * beam.span.w @ (beam.root_offset + beam.span.s), 0.0])
        self.mass = float(hub_mass + beam.section.rhoA * beam.span.w.sum())
        self.velocity = np.asarray(velocity, dtype=float)
        self.gravity = np.asarray(gravity, dtype=float)
        if any(self.gravity):
            self.terms += ("gravity",)

    @classmethod
    def from_scene(cls, scene, motion):
        """The free body of a scene with ``hub.free = true`` (``hub.mass``, ``hub.initial_velocity``,
        the in-plane ``loads.gravity``)."""
        if scene.loads.gravity[2]:
            raise SceneError("the planar free body takes gravity in its plane (X, Y); the Z component must be 0",
                             source=scene.source, key="loads.gravity")
        return cls(HubBeamModel.from_scene(scene, motion), scene.hub.mass, scene.hub.initial_velocity,
                   scene.loads.gravity[:2])

    def _parts(self, x):
        return x[:-2], x[-2:]

    def residual(self, t, q, v, a):
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (elastic rows, hub row, the two momentum rows) and the combined tangent (dense)."""
        (qh, _), (vh, _), (ah, rdd) = self._parts(q), self._parts(v), self._parts(a)
        rh, Jh = self.hub.evaluate(t, qh, vh, ah, cq, cv, ca)
        B, S, m = self.first, _TURN, self.mass
        qe, ve, ae = qh[:-1], vh[:-1], ah[:-1]
        theta, w, wd = qh[-1], vh[-1], ah[-1]
        R = _planar(theta)
        s = self.s0 + B @ qe
        e = R.T @ (rdd - self.gravity)  # body components of r_G'' - g
        force = self.hub.beam.load_resultant  # body-fixed loads, body components
        moment = B @ ae + 2.0 * w * S @ (B @ ve) + wd * S @ s - w * w * s
        n, ne = self.ndof, qe.size
        r = np.empty(n)
        r[:-2] = rh
        r[:ne] += B.T @ e
        r[ne] += (S @ s) @ e
        r[-2:] = m * (rdd - self.gravity) + R @ (moment - force)
        J = np.zeros((n, n))
        J[:-2, :-2] = Jh
        J[:ne, ne] += cq * (-B.T @ (S @ e))
        J[:ne, -2:] = ca * B.T @ R.T
        J[ne, :ne] += cq * (B.T @ (S.T @ e))
        J[ne, ne] += cq * (-(s @ e))
        J[ne, -2:] = ca * R @ S @ s
        J[-2:, :ne] = R @ (cq * (wd * S @ B - w * w * B) + cv * 2.0 * w * S @ B + ca * B)
        J[-2:, ne] = cq * R @ S @ (moment - force) + cv * R @ (2.0 * S @ (B @ ve) - 2.0 * w * s) + ca * R @ S @ s
        J[-2:, -2:] = ca * m * np.eye(2)
        return r, J

    def momentum(self, q, v):
        """Linear momentum ``m r_G' + A^T (s' + w k x s)`` (N s), inertial components."""
        (qh, _), (vh, rd) = self._parts(q), self._parts(v)
        return self.mass * rd + _planar(qh[-1]) @ self._relative_momentum(qh, vh)

    def _relative_momentum(self, qh, vh):
        return self.first @ vh[:-1] + vh[-1] * _TURN @ (self.s0 + self.first @ qh[:-1])

    def angular_momentum(self, q, v):
        """Angular momentum about the inertial origin, about ``z`` (N m s)."""
        (qh, rG), (vh, rd) = self._parts(q), self._parts(v)
        R = _planar(qh[-1])
        s = self.s0 + self.first @ qh[:-1]
        return float(self.hub.angular_momentum(qh, vh) + self.mass * _cross(rG, rd)
                     + _cross(rG, R @ self._relative_momentum(qh, vh)) + _cross(R @ s, rd))

    def energy(self, q, v):
        """Kinetic plus elastic energy, plus the potential ``-g . (m r_G + A^T s)`` of gravity (J)."""
        (qh, rG), (vh, rd) = self._parts(q), self._parts(v)
        R = _planar(qh[-1])
        potential = -self.gravity @ (self.mass * rG + R @ (self.s0 + self.first @ qh[:-1]))
        return float(self.hub.energy(qh, vh) + 0.5 * self.mass * rd @ rd
                     + rd @ R @ self._relative_momentum(qh, vh) + potential)

    rigid_columns = HubBeamModel.rigid_columns + ("X", "Y", "Xdot", "Ydot")

    def rigid_history(self, t, q, v):
        """A row of ``rigid.csv``: the hub's, with the energy of the free body, then ``r_G`` and ``r_G'``."""
        row = self.hub.rigid_history(t, q[:-2], v[:-2])
        row[-1] = self.energy(q, v)
        return [*row, *q[-2:], *v[-2:]]

    def initial_velocity(self):
        """The hub's initial velocities and ``r_G'``."""
        return np.concatenate([self.hub.initial_velocity(), self.velocity])

    def initial_displacement(self, shape, amplitude, t=0.0):
        """The hub model's initial coordinates and ``r_G = 0``."""
        return np.append(self.hub.initial_displacement(shape, amplitude, t), [0.0, 0.0])

    def vtk_geometry(self, points=None):
        return self.hub.vtk_geometry(points)

    def vtk_fields(self, q, v):
        return self.hub.vtk_fields(q[:-2], v[:-2])

    def probe(self, q):
        return self.hub.probe(q[:-2])

    def max_displacement(self, q):
        return self.hub.max_displacement(q[:-2])

    def strain_energy(self, q):
        return self.hub.strain_energy(q[:-2])
