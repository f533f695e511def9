"""The joints of a system: where a child frame sits on its parent and how it moves there.

A joint's child frame is reached in two steps (:mod:`flexdyn.models.system.kinematics`): the
attachment on the parent (a point of a rigid parent or the ground; on a flexible parent a material
point that moves with the parent's deformation ``x0 + N q`` and turns with its section's rotation: about
``z`` on the planar beam, by the rotation vector ``G q`` on a solid or reduced body, by ``exp((G q)~)`` on
the accepted turn of a 3D beam's section, :class:`flexdyn.models.protocol.Attachment`), then the joint's own
motion:

``fixed``
    the child frame turned by the joint's orientation ``R_o``; no coordinate.
``revolute``
    turned by ``theta`` about ``axis`` (attachment components) after ``R_o``:
    ``R = Rot(axis, theta) R_o``, ``w = axis theta'``.  ``theta`` is a coordinate (an angle) unless
    its drive prescribes it (an angle law with the kinds of ``[motion]``); a torque law (the hub's,
    :class:`flexdyn.models.torque.TorqueLaw`) or a spring and damper adds its generalized force to
    ``theta``'s row.
``free``
    six coordinates: the child origin ``x`` (attachment components) and the attitude on the rotation
    group (``R = R_ref exp(psi~)``, rebased after each step as :mod:`flexdyn.models.rigid`), speeds
    ``x'`` and the child's angular velocity relative to the parent in child components.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from ...kinematics.rotations import cross, rotation, skews
from .kinematics import Relative, axis_rotations, rotations

__all__ = ["Fixed", "Revolute", "Free", "Spring"]

_Z3 = np.zeros(3)
_Z = np.array([0.0, 0.0, 1.0])


def _still(R, p, batch):
    """A :class:`Relative` at rest: ``batch`` copies of the rotation ``R`` and the point ``p``."""
    zero = np.zeros((batch, 3))
    return Relative(np.broadcast_to(R, (batch, 3, 3)), np.broadcast_to(p, (batch, 3)), zero, zero, zero, zero)


def attachment_relative(att, q, v, a):
    """The :class:`Relative` of the attachment frame on its parent, with the parent's coordinates
    ``q, v, a`` ((B, n): the columns of ``att`` only; none for a rigid parent or the ground).

    A planar attachment (the beam's: rows x and y of ``G`` zero) turns by ``theta = atan2(b, c)``,
    ``b = G_z q``, ``c = 1 + S_x q``: with ``d = b^2 + c^2``, ``theta' = (c b' - b c') / d`` and
    ``theta'' = (c b'' - b c'') / d - (c b' - b c') 2 (b b' + c c') / d^2``.  Any other turns by the
    rotation vector ``G q`` (:func:`rotation_vector_relative`), or on the rotation group when ``att`` has a
    ``reference`` (:func:`rotation_group_relative`).
    """
    if att.N.shape[1] == 0:
        return _still(np.eye(3), att.x0, q.shape[0])
    if att.reference is not None:
        return rotation_group_relative(att, q, v, a)
    if att.G[:2].any():
        return rotation_vector_relative(att, q, v, a)
    G, S = att.G[2], att.S[0]
    b, c = q @ G, 1.0 + q @ S
    bd, cd, bdd, cdd = v @ G, v @ S, a @ G, a @ S
    d = b * b + c * c
    rate = (c * bd - b * cd) / d
    acc = (c * bdd - b * cdd) / d - rate * 2.0 * (b * bd + c * cd) / d
    Dw = np.zeros((len(q), 3, len(G)))
    Dw[:, 2] = (c[:, None] * G - b[:, None] * S) / d[:, None]
    return Relative(axis_rotations(_Z, np.arctan2(b, c)), att.x0 + q @ att.N.T, v @ att.N.T, a @ att.N.T,
                    np.outer(rate, _Z), np.outer(acc, _Z), att.N, Dw)


def rotation_vector_relative(att, q, v, a):
    """The :class:`Relative` of an attachment that turns by the rotation vector ``theta = G q`` (a solid's or a
    reduced body's section, :class:`flexdyn.models.protocol.Attachment`).

    The turn is the Cayley rotation of ``g = theta / 2`` (the rotation by ``2 atan(|theta| / 2)`` about
    ``theta``, ``exp(theta~)`` to third order in ``|theta|``): ``R = 1 + 2 (g~ + g~^2) / (1 + g.g)``, whose
    angular velocity (``R' R^T = w~``, parent components) and its rate are, with ``d = 1 + theta.theta / 4``,

        w  = (theta' + theta x theta' / 2) / d,
        w' = (theta'' + theta x theta'' / 2) / d - w (theta . theta') / (2 d),

    and ``dw/dq' = (1 + theta~ / 2) G / d``.
    """
    G = att.G
    theta, rate, acc = q @ G.T, v @ G.T, a @ G.T
    d = 1.0 + 0.25 * np.einsum("bi,bi->b", theta, theta)
    K = skews(0.5 * theta)
    R = np.eye(3) + 2.0 * (K + K @ K) / d[:, None, None]
    w = (rate + 0.5 * cross(theta, rate)) / d[:, None]
    wd = (acc + 0.5 * cross(theta, acc)) / d[:, None] - w * (np.einsum("bi,bi->b", theta, rate) / (2.0 * d))[:, None]
    Dw = (np.eye(3) + K) @ G / d[:, None, None]
    return Relative(R, att.x0 + q @ att.N.T, v @ att.N.T, a @ att.N.T, w, wd, att.N, Dw)


def rotation_group_relative(att, q, v, a):
    """The :class:`Relative` of an attachment on the rotation group (the 3D beam's section,
    :class:`flexdyn.models.protocol.Attachment` with a ``reference``): ``R = exp((G q)~) R_n``, its angular
    velocity ``w = G q'`` and rate ``w' = G q''`` (parent components: the beam's speeds of its rotation
    unknowns are the sections' spatial angular velocities), ``dw/dq' = G``."""
    G = att.G
    R = rotations(q @ G.T) @ att.reference
    return Relative(R, att.x0 + q @ att.N.T, v @ att.N.T, a @ att.N.T, v @ G.T, a @ G.T, att.N, G)


class Fixed:
    """The child frame fixed to the attachment, turned by ``orientation`` (child -> attachment)."""

    kind = "fixed"
    ndof = 0
    coordinate_kinds = ()

    def __init__(self, orientation):
        self.orientation = np.asarray(orientation, dtype=float)

    def relative(self, t, q, v, a):
        return _still(self.orientation, _Z3, q.shape[0])

    def generalized_force(self, t, q, v):
        return np.zeros(0), np.zeros((0, 0)), np.zeros((0, 0))

    def initial_state(self):
        return np.zeros(0), np.zeros(0)

    def accept(self, q):
        return q

    columns = ()

    def history(self, t, q, v, moment):
        return []

    def potential(self, q):
        return 0.0


class Revolute:
    """A turn ``theta`` about ``axis`` (unit, attachment components) after ``orientation``.

    Parameters
    ----------
    axis : (3,) array
    orientation : (3, 3) array
    name : str
    law : flexdyn.kinematics.motion.AxisSpin, optional
        A prescribed angle ``theta(t) = law.angle(t)``: no coordinate.
    torque : callable, optional
        ``torque(t, theta, rate) -> (tau, dtau/dtheta, dtau/drate)`` (N m): a torque law or a spring.
    angle, rate : float
        The initial angle (rad) and rate (rad/s) of a driven-by-force joint.
    """

    kind = "revolute"

    def __init__(self, axis, orientation, name, law=None, torque=None, angle=0.0, rate=0.0):
        self.axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        self.orientation = np.asarray(orientation, dtype=float)
        self.law, self.torque, self.angle0, self.rate0 = law, torque, float(angle), float(rate)
        self.ndof = 0 if law is not None else 1
        self.coordinate_kinds = ("angle",) * self.ndof
        self.columns = (f"{name}.angle", f"{name}.rate", f"{name}.torque")

    def _angles(self, t, q, v, a):
        """``theta, theta', theta''`` (B,) of the states ``q, v, a`` (B, ndof) at ``t`` (s; or (B,), a time a state)."""
        if self.law is None:
            return q[:, 0], v[:, 0], a[:, 0]
        laws = (self.law.angle, self.law.rate, self.law.acceleration)
        if np.ndim(t):
            return (np.array([law(x) for x in t.tolist()]) for law in laws)
        return (np.full(len(q), law(t)) for law in laws)

    def relative(self, t, q, v, a):
        theta, rate, acc = self._angles(t, q, v, a)
        R = axis_rotations(self.axis, theta) @ self.orientation
        D = None if self.law is not None else self.axis[:, None]
        zero = np.zeros((len(theta), 3))
        return Relative(R, zero, zero, zero, np.outer(rate, self.axis), np.outer(acc, self.axis), None, D)

    def generalized_force(self, t, q, v):
        """``(r, dr/dq, dr/dv)`` of the drive on ``theta``'s row: ``-tau``."""
        if self.ndof == 0 or self.torque is None:
            return np.zeros(self.ndof), np.zeros((self.ndof, self.ndof)), np.zeros((self.ndof, self.ndof))
        tau, dtheta, drate = self.torque(t, q[0], v[0])
        return np.array([-tau]), np.array([[-dtheta]]), np.array([[-drate]])

    def initial_state(self):
        if self.ndof == 0:
            return np.zeros(0), np.zeros(0)
        return np.array([self.angle0]), np.array([self.rate0])

    def accept(self, q):
        return q

    def potential(self, q):
        """The drive's stored energy (J): a spring's ``k (theta - theta0)^2 / 2``, else zero."""
        return self.torque.potential(q[0]) if isinstance(self.torque, Spring) else 0.0

    def history(self, t, q, v, moment):
        """A row of ``joints.csv``: ``angle (rad), rate (rad/s), torque (N m)``: the drive's torque law or
        spring (zero without a drive), or for a prescribed angle the torque that holds the law, ``moment``
        (the child subtree's inertia less applied moment about the axis, Eq. 51 on ``theta'``)."""
        if self.law is not None:
            return [self.law.angle(t), self.law.rate(t), moment]
        tau = self.torque(t, q[0], v[0])[0] if self.torque is not None else 0.0
        return [q[0], v[0], tau]


class Spring:
    """A torsion spring and damper: ``tau = -k (theta - theta0) - c theta'`` (N m)."""

    def __init__(self, stiffness, damping, angle0):
        self.k, self.c, self.angle0 = float(stiffness), float(damping), float(angle0)

    def __call__(self, t, theta, rate):
        return -self.k * (theta - self.angle0) - self.c * rate, -self.k, -self.c

    def potential(self, theta):
        """``k (theta - theta0)^2 / 2`` (J)."""
        return 0.5 * self.k * (theta - self.angle0) ** 2

    def describe(self):
        return {"kind": "spring", "stiffness": self.k, "damping": self.c, "angle0": self.angle0}


class Free:
    """Six coordinates: ``x`` (attachment components, m) and the rotation increment ``psi``.

    Parameters
    ----------
    orientation : (3, 3) array
        The initial attitude (child -> attachment).
    position, velocity, angular_velocity : (3,) arrays
        Initial ``x``, ``x'`` (attachment components) and the angular velocity relative to the
        parent (child components).
    """

    kind = "free"
    ndof = 6
    coordinate_kinds = ("displacement",) * 3 + ("angle",) * 3

    def __init__(self, orientation, name, position=(0.0, 0.0, 0.0), velocity=(0.0, 0.0, 0.0),
                 angular_velocity=(0.0, 0.0, 0.0)):
        self.reference = np.asarray(orientation, dtype=float).copy()
        self.position = np.asarray(position, dtype=float)
        self.velocity = np.asarray(velocity, dtype=float)
        self.angular_velocity = np.asarray(angular_velocity, dtype=float)
        self.columns = tuple(f"{name}.{c}" for c in ("x", "y", "z", "rx", "ry", "rz",
                                                     "vx", "vy", "vz", "wx", "wy", "wz"))

    _Dp = np.hstack([np.eye(3), np.zeros((3, 3))])

    def relative(self, t, q, v, a):
        R = self.reference @ rotations(q[:, 3:])
        Dw = np.concatenate([np.zeros((len(q), 3, 3)), R], axis=2)
        return Relative(R, q[:, :3], v[:, :3], a[:, :3], np.einsum("bij,bj->bi", R, v[:, 3:]),
                        np.einsum("bij,bj->bi", R, a[:, 3:]), self._Dp, Dw)

    def generalized_force(self, t, q, v):
        return np.zeros(6), np.zeros((6, 6)), np.zeros((6, 6))

    def initial_state(self):
        return np.concatenate([self.position, _Z3]), np.concatenate([self.velocity, self.angular_velocity])

    def accept(self, q):
        """Move the reference attitude by the step's ``psi`` and zero it."""
        self.reference = self.reference @ rotation(q[3:])
        q = q.copy()
        q[3:] = 0.0
        return q

    def attitude(self, q):
        return self.reference @ rotation(q[3:])

    def potential(self, q):
        return 0.0

    def history(self, t, q, v, moment):
        """A row of ``joints.csv``: ``x`` (m), the attitude's rotation vector (rad, child -> attachment),
        ``x'`` (m/s) and the relative angular velocity (rad/s, child components)."""
        return [*q[:3], *Rotation.from_matrix(self.attitude(q)).as_rotvec(), *v]
