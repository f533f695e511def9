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

The torque laws are :class:`flexdyn.models.torque.TorqueLaw`; the free-floating
variant is :class:`flexdyn.models.free_beam.FreeBeamModel`; the driver that
integrates a hub and records its energy balance is
:func:`flexdyn.analysis.drivers.simulate_hub`.
"""

import math

import numpy as np

from ..kinematics import motion as motions
from .beam import BeamModel
from .protocol import ROTATION_TERMS, VectorSpaceDefaults
from .torque import TorqueLaw
from . import hub_kernels

__all__ = ["HubBeamModel"]


class HubBeamModel(VectorSpaceDefaults):
    """Beam of :class:`flexdyn.models.beam.BeamModel` on a hub whose angle is a coordinate (the last).

    Parameters
    ----------
    beam : flexdyn.models.beam.BeamModel
        Built with every spin and Euler term (``frame_terms=ROTATION_TERMS``; its motion only gives
        the initial rate).
    inertia : float
        ``J_hub`` (kg m^2), the hub's own moment of inertia about the axis.
    torque : TorqueLaw
        The applied hub torque.
    initial_speed : float
        Hub rate at t = 0 (rad/s).

    The hub angle's coordinate scale is ``1 / reach`` (rad), ``reach`` (m) the largest
    distance of the centre line from the axis: the rotation that moves it by 1 m.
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
        reach = max(abs(beam.root_offset), abs(beam.root_offset + span.length))
        self.coordinate_kinds = beam.coordinate_kinds + ("angle",)
        self.coordinate_scales = np.append(beam.coordinate_scales, 1.0 / reach)
        self.warnings, self.size = beam.warnings, beam.size

    @classmethod
    def from_scene(cls, scene, motion):
        """The hub model of a scene with ``hub.torque`` other than ``"prescribed"``; ``motion`` is the PD target."""
        hub = scene.hub
        beam = BeamModel.from_scene(scene, motions.ConstantSpin(hub.initial_speed), frame_terms=ROTATION_TERMS)
        model = cls(beam, hub.inertia, None, hub.initial_speed)
        model.torque = TorqueLaw.from_scene(scene, motion, hub.inertia + model.beam_inertia)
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
        """Residual (Eq. 67 rows, then the hub row) and ``cq dR/dq + cv dR/dv + ca dR/da`` (dense;
        None when ``tangent`` is False)."""
        b = self.beam
        qe, theta = self._split(q)
        ve, w = self._split(v)
        ae, wd = self._split(a)
        re, Jee = b.evaluate_in_frame(turning(t, theta, w, wd), qe, ve, ae, cq, cv, ca, tangent)
        g = self.coupling(qe)
        p = b.centrifugal_load + b.softening @ qe
        inertia = self.axis_inertia(qe)
        tau, dtau_dtheta, dtau_dw = self.torque(t, theta, w)
        n = self.ndof
        r = np.empty(n)
        r[:-1] = re
        moment, arm = b.load_moment  # of the body-fixed loads (Eqs. 36, 39) about the axis
        r[-1] = wd * inertia + 2.0 * w * (p @ ve) + g @ ae - tau - moment - arm @ qe
        if not tangent:
            return r, None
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

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: :meth:`initial_displacement` and :meth:`initial_velocity`."""
        return self.initial_displacement(shape, amplitude, t), self.initial_velocity()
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

    def vtk_geometry(self):
        return self.beam.vtk_geometry()

    def vtk_fields(self, q, v):
        return self.beam.vtk_fields(self._split(q)[0], self._split(v)[0])

    def peak_stress(self, q):
        return self.beam.peak_stress(self._split(q)[0])

    def largest_peak_stress(self, Q, above):
        return self.beam.largest_peak_stress(Q[:, :-1], above)

    @property
    def stress_measure(self):
        return self.beam.stress_measure


def turning(t, theta, w, wd):
    """The frame state of a body frame at angle ``theta`` (rad), rate ``w`` (rad/s) and its rate
    ``wd`` (rad/s^2) about ``z``, its origin at rest (:class:`flexdyn.kinematics.motion.FrameState`)."""
    c, s = math.cos(theta), math.sin(theta)
    attitude = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # A: inertial -> body
    return motions.FrameState(t, np.array([0.0, 0.0, w]), np.array([0.0, 0.0, wd]), attitude, np.zeros(3))
