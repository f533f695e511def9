"""Prescribed rigid motion of the body frame.

A motion gives, at time ``t``, what the inertia forces of Eq. (44) need: the
body-frame angular velocity ``omega(t)``, its derivative ``omega_dot(t)``, the
attitude ``A(t)`` (inertial to body components, Eq. 16) and the base
acceleration ``A r_G''`` in body components.

Every motion is a :class:`RigidMotion`: a rotation (``omega``, ``omega_dot``,
``attitude``) and a path of the origin (:mod:`flexdyn.kinematics.translation`),
``r_G(t)``, ``r_G'(t)``, ``r_G''(t)`` in inertial components, all exact.  The
motions here turn about one axis fixed both in the body and in inertial
space, through the body-frame origin, so ``omega(t) = rate(t) * axis``.  The
scalar methods ``rate``, ``acceleration`` and ``angle`` are the fast path that
the planar beam model uses; the vector methods are what a 3D model uses.  The
general rotations (precession, a tabulated angular velocity, callables) are in
:mod:`flexdyn.kinematics.moving_axis`.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from .translation import ConstantAcceleration, PathSum

__all__ = [
    "FrameState",
    "RigidMotion",
    "AxisSpin",
    "Slew",
    "SpinUp",
    "ConstantSpin",
    "NoMotion",
    "TabulatedSpin",
    "CallableSpin",
]


@dataclass(frozen=True)
class FrameState:
    """The body frame's rigid motion at one instant: all a model needs of the base motion (Eq. 44).

    Attributes
    ----------
    t : float
        Time (s).
    omega, omega_dot : (3,) arrays
        Angular velocity (rad/s, Eq. 13) and its rate (rad/s^2), body components.
    attitude : (3, 3) array
        ``A`` of Eq. (16): body components = ``A @`` inertial components.
    base_acceleration : (3,) array
        The origin's acceleration ``A r_G''`` in body components (m/s^2).
    origin, origin_velocity : (3,) arrays
        ``r_G`` (m) and ``r_G'`` (m/s), inertial components; zero by default.
    """

    t: float
    omega: np.ndarray
    omega_dot: np.ndarray
    attitude: np.ndarray
    base_acceleration: np.ndarray
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3))
    origin_velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))


def axis_rotation(axis, angle):
    """Rotation matrix (Rodrigues) by ``angle`` (rad) about the unit vector ``axis``:
    ``I + sin(angle) [k~] + (1 - cos(angle)) [k~]^2``, written out (a run evaluates it every step)."""
    x, y, z = float(axis[0]), float(axis[1]), float(axis[2])
    s, c = math.sin(angle), math.cos(angle)
    v = 1.0 - c
    return np.array([[c + v * x * x, v * x * y - s * z, v * x * z + s * y],
                     [v * x * y + s * z, c + v * y * y, v * y * z - s * x],
                     [v * x * z - s * y, v * y * z + s * x, c + v * z * z]])


def axis_attitude(axis, angle):
    """``A`` of Eq. (16) after turning by ``angle`` (rad) about ``axis``: the transpose of :func:`axis_rotation`
    (also compiled, for the compiled time loop: :mod:`flexdyn.kinematics.compiled`)."""
    return axis_rotation(axis, angle).T


def unit(vector, what="axis"):
    """``vector`` normalized; ValueError for a zero or malformed one."""
    vector = np.asarray(vector, dtype=float)
    norm = np.linalg.norm(vector) if vector.shape == (3,) else 0.0
    if norm == 0.0:
        raise ValueError(f"{what} must be a non-zero 3-vector, got {vector.tolist()!r}")
    return vector / norm


class RigidMotion:
    """A prescribed rigid motion of the body frame: rotation and the path of its origin.

    Subclasses define ``omega(t)``, ``omega_dot(t)`` (body components) and
    ``attitude(t)`` (``A`` of Eq. 16, inertial to body components, ``A(0) = I`` for the
    motions of scenes) consistent with ``A' = -[w~] A``, and set ``spinning`` (omega
    not identically zero) and ``accelerating`` (omega' not identically zero) so that a
    model leaves out the terms a motion does not drive.  The origin path is none
    (at rest) until :meth:`with_base` or :meth:`with_base_acceleration` gives one.
    """

    spinning = True
    accelerating = True
    translating = False  # the origin of the body frame does not accelerate
    path = None  #: the origin's path (flexdyn.kinematics.translation), None: at rest at the inertial origin

    def with_base(self, path):
        """Add a path of the body-frame origin (:mod:`flexdyn.kinematics.translation`); returns self."""
        if path is None or not path.moving:
            return self
        self.path = path if self.path is None else PathSum([self.path, path])
        self.translating = True
        return self

    def with_base_acceleration(self, acceleration):
        """Give the body-frame origin a constant acceleration (inertial components, m/s^2); returns self."""
        return self.with_base(ConstantAcceleration(acceleration))

    def base_acceleration(self, t):
        """Body components ``A r_G''`` of the origin's acceleration (m/s^2), Eq. (44)."""
        if not self.translating:
            return np.zeros(3)
        return self.attitude(t) @ self.path.acceleration(t)

    def origin(self, t):
        """``(r_G, r_G', r_G'')`` at ``t``: the origin's position (m), velocity, acceleration, inertial."""
        if self.path is None:
            return np.zeros(3), np.zeros(3), np.zeros(3)
        return self.path.position(t), self.path.velocity(t), self.path.acceleration(t)

    def to_inertial(self, t, points):
        """Inertial positions ``r_G + A^T x`` (m) of body-frame positions ``x`` (rows, m)."""
        r = self.path.position(t) if self.path is not None else np.zeros(3)
        return r + np.asarray(points) @ self.attitude(t)

    def to_inertial_rows(self, T, points):
        """:meth:`to_inertial` at each time of ``T`` (m,) of the body-frame positions ``points[k]`` (m, rows, 3):
        a block of a run's output rows at once."""
        T = np.asarray(T, dtype=float).tolist()
        A = np.array([self.attitude(t) for t in T]).reshape(len(T), 3, 3)
        r = np.zeros(3) if self.path is None else np.array([self.path.position(t) for t in T]).reshape(len(T), 1, 3)
        return r + np.asarray(points) @ A

    def frame(self, t):
        """The frame's state at ``t`` (:class:`FrameState`)."""
        r, v, _ = self.origin(t)
        return FrameState(t, self.omega(t), self.omega_dot(t), self.attitude(t), self.base_acceleration(t), r, v)

    def describe(self):
        """Plain-data description for run summaries."""
        return {"kind": type(self).__name__, "base": self.path.describe() if self.path is not None else None}


class AxisSpin(RigidMotion):
    """Rotation about a fixed axis through the body-frame origin.

    Subclasses define ``rate(t)`` (rad/s), ``acceleration(t)`` (rad/s^2) and
    ``angle(t)`` (rad), and set ``spinning`` (the rate is not identically zero)
    and ``accelerating`` (the angular acceleration is not identically zero) so
    that a model can leave out the centrifugal, Coriolis and Euler terms a
    motion does not drive.
    """

    def __init__(self, axis=(0.0, 0.0, 1.0)):
        self.axis = unit(axis)

    def omega(self, t):
        """Body-frame angular velocity vector (rad/s), Eq. (13)."""
        return self.rate(t) * self.axis

    def omega_dot(self, t):
        """Body-frame angular acceleration vector (rad/s^2)."""
        return self.acceleration(t) * self.axis

    def attitude(self, t):
        """Matrix ``A`` of Eq. (16): body components = ``A @`` inertial components."""
        return axis_attitude(self.axis, self.angle(t))

    def spin_parameters(self):
        """``(kind, omega_s, T_s)`` of the rate law, for compiled time loops
        (:func:`flexdyn.kinematics.compiled.spin`); None when the rate has no compiled form."""
        return None

    def describe(self):
        """Plain-data description for run summaries."""
        return {**super().describe(), "axis": self.axis.tolist()}


#: Rate laws with a compiled form: the kinds of :meth:`AxisSpin.spin_parameters`.
CONSTANT, SPINUP = 0.0, 1.0


def spinup_rate(omega_s, Ts, t):
    """Rate (rad/s) of the spin-up of Eq. (68) at time ``t``."""
    if t >= Ts:
        return omega_s
    return omega_s / Ts * (t - Ts / (2 * math.pi) * math.sin(2 * math.pi * t / Ts))


def spinup_acceleration(omega_s, Ts, t):
    """Angular acceleration (rad/s^2) of the spin-up of Eq. (68): the derivative of :func:`spinup_rate`."""
    if t >= Ts:
        return 0.0
    return omega_s / Ts * (1.0 - math.cos(2 * math.pi * t / Ts))


def spinup_angle(omega_s, Ts, t):
    """Angle (rad) turned by the spin-up of Eq. (68) from t = 0: the integral of :func:`spinup_rate`."""
    if t >= Ts:
        return omega_s * (Ts / 2 + (t - Ts))
    c = Ts / (2 * math.pi)
    return omega_s / Ts * (t * t / 2 + c * c * (math.cos(2 * math.pi * t / Ts) - 1.0))


class SpinUp(AxisSpin):
    """Spin-up of Eq. (68): the rate rises smoothly from 0 to ``omega_s`` over ``T_s``.

    ``omega(t) = (omega_s/T_s) (t - (T_s/2 pi) sin(2 pi t/T_s))`` for ``t <= T_s``,
    ``omega_s`` after.
    """

    def __init__(self, omega_s, spinup_time, axis=(0.0, 0.0, 1.0)):
        super().__init__(axis)
        if spinup_time <= 0:
            raise ValueError(f"spin-up time must be > 0, got {spinup_time}")
        self.omega_s = float(omega_s)
        self.spinup_time = float(spinup_time)
        self.spinning = self.accelerating = self.omega_s != 0.0

    def rate(self, t):
        return spinup_rate(self.omega_s, self.spinup_time, t)

    def acceleration(self, t):
        return spinup_acceleration(self.omega_s, self.spinup_time, t)

    def spin_parameters(self):
        return np.array([SPINUP, self.omega_s, self.spinup_time])

    def angle(self, t):
        return spinup_angle(self.omega_s, self.spinup_time, t)

    def describe(self):
        return {**super().describe(), "omega_s": self.omega_s, "spinup_time": self.spinup_time}


class ConstantSpin(AxisSpin):
    """Constant rate ``omega`` (rad/s) from t = 0 on."""

    accelerating = False

    def __init__(self, omega, axis=(0.0, 0.0, 1.0)):
        super().__init__(axis)
        self.omega_s = float(omega)
        self.spinning = self.omega_s != 0.0

    def rate(self, t):
        return self.omega_s

    def acceleration(self, t):
        return 0.0

    def spin_parameters(self):
        return np.array([CONSTANT, self.omega_s, 0.0])

    def angle(self, t):
        return self.omega_s * t

    def describe(self):
        return {**super().describe(), "omega": self.omega_s}


class Slew(AxisSpin):
    """Rest-to-rest rotation by ``angle`` about a fixed axis in ``duration``, then at rest.

    The angle follows the versine profile of Eq. (68) integrated once more:
    ``theta = angle/T (t - (T/2 pi) sin(2 pi t/T))`` for ``t <= T``, so the rate
    ``angle/T (1 - cos(2 pi t/T))`` and the acceleration ``(2 pi angle/T^2) sin(2 pi t/T)``
    start and end at zero (the acceleration is continuous).  With ``A(0) = I`` the axis
    has the same components in the body and in inertial space.
    """

    def __init__(self, angle, duration, axis=(0.0, 0.0, 1.0)):
        super().__init__(axis)
        if duration <= 0:
            raise ValueError(f"slew time must be > 0, got {duration}")
        self.slew_angle, self.duration = float(angle), float(duration)
        self.spinning = self.accelerating = self.slew_angle != 0.0

    def rate(self, t):
        T = self.duration
        if t <= 0.0 or t >= T:
            return 0.0
        return self.slew_angle / T * (1.0 - math.cos(2 * math.pi * t / T))

    def acceleration(self, t):
        T = self.duration
        if t <= 0.0 or t >= T:
            return 0.0
        return 2 * math.pi * self.slew_angle / (T * T) * math.sin(2 * math.pi * t / T)

    def angle(self, t):
        T = self.duration
        if t <= 0.0:
            return 0.0
        if t >= T:
            return self.slew_angle
        return self.slew_angle / T * (t - T / (2 * math.pi) * math.sin(2 * math.pi * t / T))

    def describe(self):
        return {**super().describe(), "slew_angle": self.slew_angle, "slew_time": self.duration}


class NoMotion(ConstantSpin):
    """A fixed base: no rotation, no inertia forces from the frame."""

    def __init__(self, axis=(0.0, 0.0, 1.0)):
        super().__init__(0.0, axis)


class TabulatedSpin(AxisSpin):
    """Rate interpolated from a table ``(t, omega)`` by a C2 cubic spline.

    The angular acceleration is the spline's derivative and the angle its
    antiderivative, so the three are consistent.  Outside the table the first
    and last values are held (zero acceleration).
    """

    def __init__(self, times, rates, axis=(0.0, 0.0, 1.0), source=None):
        from scipy.interpolate import CubicSpline

        super().__init__(axis)
        times = np.asarray(times, dtype=float)
        rates = np.asarray(rates, dtype=float)
        if times.ndim != 1 or times.shape != rates.shape or times.size < 2:
            raise ValueError("a spin table needs at least two rows of (t, omega)")
        if np.any(np.diff(times) <= 0):
            raise ValueError("spin table times must increase strictly")
        self.source = source
        self._spline = CubicSpline(times, rates, bc_type="natural")
        self._dspline = self._spline.derivative()
        self._ispline = self._spline.antiderivative()
        self._t0, self._t1 = times[0], times[-1]
        self._w0, self._w1 = rates[0], rates[-1]
        self.spinning = bool(np.any(rates != 0.0))
        self.accelerating = bool(np.any(rates != rates[0]))

    @classmethod
    def from_csv(cls, path, axis=(0.0, 0.0, 1.0)):
        """Read a CSV file with a header naming columns ``t`` and ``omega``."""
        data = np.genfromtxt(path, delimiter=",", names=True)
        names = data.dtype.names or ()
        if "t" not in names or "omega" not in names:
            raise ValueError(f"{path}: expected a header with columns 't' and 'omega', got {names}")
        return cls(np.atleast_1d(data["t"]), np.atleast_1d(data["omega"]), axis, source=str(path))

    def rate(self, t):
        if t <= self._t0:
            return float(self._w0)
        if t >= self._t1:
            return float(self._w1)
        return float(self._spline(t))

    def acceleration(self, t):
        if t < self._t0 or t > self._t1:  # held constant outside; at its end times, the spline's own slope
            return 0.0
        return float(self._dspline(t))

    def angle(self, t):
        if t <= self._t0:
            return float(self._w0 * (t - self._t0))
        if t >= self._t1:
            return float(self._ispline(self._t1) + self._w1 * (t - self._t1))
        return float(self._ispline(t))

    def describe(self):
        return {**super().describe(), "table": self.source}


class CallableSpin(AxisSpin):
    """Rate given by Python callables (the Python API only; scenes run no code).

    Parameters
    ----------
    rate : callable
        ``rate(t)`` in rad/s.
    acceleration : callable
        ``acceleration(t)`` in rad/s^2; it must be the derivative of ``rate``.
    angle : callable, optional
        ``angle(t)`` in rad; integrated numerically (adaptive quadrature) when omitted.
    """

    def __init__(self, rate, acceleration, angle=None, axis=(0.0, 0.0, 1.0)):
        super().__init__(axis)
        self._rate, self._acceleration, self._angle = rate, acceleration, angle

    def rate(self, t):
        return float(self._rate(t))

    def acceleration(self, t):
        return float(self._acceleration(t))

    def angle(self, t):
        if self._angle is not None:
            return float(self._angle(t))
        from scipy.integrate import quad

        return quad(self._rate, 0.0, t)[0]
