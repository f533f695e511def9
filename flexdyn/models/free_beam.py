"""A free-floating planar body: a rigid hub at G carrying the beam, G free in the plane (Eq. 51).

The coordinates are the hub model's (:class:`flexdyn.models.hub.HubBeamModel`:
the beam's, then the hub angle) followed by the inertial position of G.
"""

import numpy as np

from .hub import HubBeamModel
from .protocol import VectorSpaceDefaults

__all__ = ["FreeBeamModel"]


_TURN = np.array([[0.0, -1.0], [1.0, 0.0]])  # k x, in the plane


def _planar(theta):
    """Rotation body -> inertial by ``theta`` about ``z``, in the plane."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


class FreeBeamModel(VectorSpaceDefaults):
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
        self.coordinate_kinds = hub.coordinate_kinds + ("displacement", "displacement")
        self.coordinate_scales = np.append(hub.coordinate_scales, [1.0, 1.0])
        self.warnings, self.size = hub.warnings, hub.size

    @classmethod
    def from_scene(cls, scene, motion):
        """The free body of a scene with ``hub.free = true`` (``hub.mass``, ``hub.initial_velocity``,
        the in-plane ``loads.gravity``)."""
        # gravity loads the body through the rows of r_G'' - g (the beam's elastic rows included): the beam
        # itself is built without it, or its elastic rows would count it twice
        hub = HubBeamModel.from_scene(scene.replace(**{"loads.gravity": [0.0, 0.0, 0.0]}), motion)
        return cls(hub, scene.hub.mass, scene.hub.initial_velocity, scene.loads.gravity[:2])

    def _parts(self, x):
        return x[:-2], x[-2:]

    def residual(self, t, q, v, a):
        return self.evaluate(t, q, v, a, 0.0, 0.0, 0.0)[0]

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        """Residual (elastic rows, hub row, the two momentum rows) and the combined tangent (dense;
        None when ``tangent`` is False)."""
        (qh, _), (vh, _), (ah, rdd) = self._parts(q), self._parts(v), self._parts(a)
        rh, Jh = self.hub.evaluate(t, qh, vh, ah, cq, cv, ca, tangent)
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
        if not tangent:
            return r, None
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

    def initial_state(self, shape="none", amplitude=0.0, t=0.0):
        """``(q0, v0)``: :meth:`initial_displacement` and :meth:`initial_velocity`."""
        return self.initial_displacement(shape, amplitude, t), self.initial_velocity()

    def initial_displacement(self, shape, amplitude, t=0.0):
        """The hub model's initial coordinates and ``r_G = 0``."""
        return np.append(self.hub.initial_displacement(shape, amplitude, t), [0.0, 0.0])

    def vtk_geometry(self):
        return self.hub.vtk_geometry()

    def vtk_fields(self, q, v):
        return self.hub.vtk_fields(q[:-2], v[:-2])

    @property
    def stress_measure(self):
        return self.hub.stress_measure

    def peak_stress(self, q):
        return self.hub.peak_stress(q[:-2])

    def probe(self, q):
        return self.hub.probe(q[:-2])

    def max_displacement(self, q):
        return self.hub.max_displacement(q[:-2])

    def strain_energy(self, q):
        return self.hub.strain_energy(q[:-2])
