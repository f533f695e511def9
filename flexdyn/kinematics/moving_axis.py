"""Rotations of the body frame about axes that move: precession, tabulated and callable angular velocity.

Each class is a :class:`flexdyn.kinematics.motion.RigidMotion`: ``omega(t)`` and
``omega_dot(t)`` in body components and the attitude ``A(t)`` (inertial to body,
``A(0) = I``) satisfy ``A' = -[w~] A``.  :class:`Precession` gives all three in closed
form; :class:`TabulatedRotation` and :class:`CallableMotion` integrate the attitude from
``omega`` with :class:`AttitudeIntegral`.
"""


import numpy as np

from .motion import AxisSpin, ConstantSpin, RigidMotion, SpinUp, axis_rotation, unit

__all__ = ["Precession", "AttitudeIntegral", "TabulatedRotation", "CallableMotion", "spin_axis"]

#: Relative and absolute tolerance of the attitude integration (DOP853 on the unit quaternion).
ATTITUDE_TOLERANCE = 1e-12


class Precession(RigidMotion):
    """A spin about a body axis ``k`` while ``k`` turns about an inertial axis ``n``: a yawing rotor.

    The body-to-inertial rotation is ``R(t) = Rot(n, psi) Rot(k, phi)`` (``A = R^T``), with the
    spin angle ``phi`` and the precession angle ``psi``; then, in body components,

        omega  = phi' k + psi' s,                 s = Rot(k, phi)^T n,
        omega' = phi'' k + psi'' s - phi' psi' (k x s),

    exact.  ``phi`` and ``psi`` follow Eq. (68): ``phi'`` rises to ``omega`` over
    ``spinup_time`` (None: constant from t = 0), ``psi'`` to ``precession_rate`` over
    ``ramp`` (0: a sudden start).

    Parameters
    ----------
    omega : float
        Spin rate (rad/s).
    axis : (3,) array_like
        Spin axis ``k``, body components.
    precession_axis : (3,) array_like
        ``n``, inertial components.
    precession_rate : float
        Steady precession rate (rad/s).
    ramp : float, optional
        Ramp time of the precession rate (s), Eq. (68) profile; 0 for a sudden start.
    spinup_time : float, optional
        Spin-up time (s), Eq. (68); None for a constant spin.
    """

    def __init__(self, omega, axis, precession_axis, precession_rate, ramp=0.0, spinup_time=None):
        self.axis, self.precession_axis = unit(axis), unit(precession_axis, "precession axis")
        self._spin = SpinUp(omega, spinup_time) if spinup_time else ConstantSpin(omega)
        self._turn = SpinUp(precession_rate, ramp) if ramp else ConstantSpin(precession_rate)
        self.spinning = bool(omega or precession_rate)
        self.accelerating = bool(spinup_time and omega) or bool(ramp and precession_rate) or bool(
            omega and precession_rate and np.linalg.norm(np.cross(self.axis, self.precession_axis)) > 0)
        self._described = {"omega": float(omega), "precession_rate": float(precession_rate),
                           "precession_ramp": float(ramp), "spinup_time": spinup_time}

    def _s(self, t):
        return axis_rotation(self.axis, self._spin.angle(t)).T @ self.precession_axis

    def omega(self, t):
        return self._spin.rate(t) * self.axis + self._turn.rate(t) * self._s(t)

    def omega_dot(self, t):
        s = self._s(t)
        return (self._spin.acceleration(t) * self.axis + self._turn.acceleration(t) * s
                - self._spin.rate(t) * self._turn.rate(t) * np.cross(self.axis, s))

    def attitude(self, t):
        R = axis_rotation(self.precession_axis, self._turn.angle(t)) @ axis_rotation(self.axis, self._spin.angle(t))
        return R.T

    def describe(self):
        return {**super().describe(), "axis": self.axis.tolist(), "precession_axis": self.precession_axis.tolist(),
                **self._described}


def _quaternion_rate(q, w):
    """``q' = q (0, w) / 2`` for the body-to-inertial unit quaternion ``q = (q0, qv)`` and body ``w``."""
    q0, qv = q[0], q[1:]
    return 0.5 * np.concatenate(([-qv @ w], q0 * w + np.cross(qv, w)))


def _rotation_of(q):
    """The body-to-inertial rotation matrix of the quaternion ``q`` (normalized here)."""
    q0, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - q0 * z), 2 * (x * z + q0 * y)],
        [2 * (x * y + q0 * z), 1 - 2 * (x * x + z * z), 2 * (y * z - q0 * x)],
        [2 * (x * z - q0 * y), 2 * (y * z + q0 * x), 1 - 2 * (x * x + y * y)]])


class AttitudeIntegral:
    """The attitude ``A(t)`` of a body-frame angular velocity ``omega(t)``, with ``A(0) = I``.

    The unit quaternion of the body-to-inertial rotation obeys ``q' = q (0, omega) / 2``;
    it is integrated once over ``[0, horizon]`` by the 8th-order Dormand-Prince scheme
    (scipy's DOP853) with relative and absolute tolerances :data:`ATTITUDE_TOLERANCE`, and
    read back from its 7th-order dense output, normalized.  Measured against
    :class:`Precession`'s closed form (``tests/test_motion3d.py``: a spin-up to 6 rad/s with a
    ramped precession, 18 rad in 3 s): within 3e-10 in every entry of ``A``.  Beyond
    ``horizon``, with ``hold``, the last angular velocity is held:
    ``R(t) = R(horizon) Rot(w, |w| (t - horizon))``; without, asking for it is an error.
    """

    def __init__(self, omega, horizon, hold=True):
        from scipy.integrate import solve_ivp

        self.horizon, self.hold = float(horizon), hold
        if self.horizon > 0:
            solution = solve_ivp(lambda t, q: _quaternion_rate(q, omega(t)), (0.0, self.horizon),
                                 np.array([1.0, 0.0, 0.0, 0.0]), method="DOP853", dense_output=True,
                                 rtol=ATTITUDE_TOLERANCE, atol=ATTITUDE_TOLERANCE)
            if not solution.success:
                raise ValueError(f"the attitude integration failed: {solution.message}")
            self._dense = solution.sol
        self._end = self.rotation(self.horizon) if self.horizon > 0 else np.eye(3)
        w = np.asarray(omega(self.horizon), dtype=float)
        rate = float(np.linalg.norm(w))
        self._last = (w / rate, rate) if rate else None

    def rotation(self, t):
        """Body-to-inertial rotation ``R = A^T`` at ``t >= 0``."""
        if t <= 0.0:
            return np.eye(3)
        if t <= self.horizon:
            return _rotation_of(self._dense(t))
        if not self.hold:
            raise ValueError(f"the attitude was integrated up to t = {self.horizon:g} s only, asked at {t:g} s")
        if self._last is None:
            return self._end
        k, rate = self._last
        return self._end @ axis_rotation(k, rate * (t - self.horizon))

    def attitude(self, t):
        """``A(t)`` of Eq. (16), inertial to body components."""
        return self.rotation(t).T


class TabulatedRotation(RigidMotion):
    """Body-frame angular velocity from a table ``(t, wx, wy, wz)`` by C2 cubic splines (natural ends).

    ``omega_dot`` is the splines' derivative; outside the table the end values are held.
    The attitude is integrated from ``A(0) = I`` by :class:`AttitudeIntegral`; the splines'
    interpolation error in ``omega`` then dominates (measured 7e-10 in ``A`` from samples every 5 ms
    of a coning motion, 5e-8 within the last samples, where the natural end condition bites).
    """

    def __init__(self, times, rates, source=None):
        from scipy.interpolate import CubicSpline

        times, rates = np.asarray(times, dtype=float), np.asarray(rates, dtype=float)
        if times.ndim != 1 or times.size < 2 or rates.shape != (times.size, 3):
            raise ValueError("an angular-velocity table needs at least two rows of (t, wx, wy, wz)")
        if np.any(np.diff(times) <= 0):
            raise ValueError("angular-velocity table times must increase strictly")
        self.source = source
        self._spline = CubicSpline(times, rates, bc_type="natural", axis=0)
        self._dspline = self._spline.derivative()
        self._t0, self._t1 = times[0], times[-1]
        self._ends = rates[0], rates[-1]
        self.spinning = bool(np.any(rates))
        self.accelerating = bool(np.any(rates != rates[0]))
        self._attitude = AttitudeIntegral(self.omega, max(self._t1, 0.0))

    @classmethod
    def from_csv(cls, path):
        """Read a CSV file with a header naming the columns ``t``, ``wx``, ``wy`` and ``wz``."""
        data = np.genfromtxt(path, delimiter=",", names=True)
        names = data.dtype.names or ()
        missing = [c for c in ("t", "wx", "wy", "wz") if c not in names]
        if missing:
            raise ValueError(f"{path}: expected a header with columns t,wx,wy,wz; missing {', '.join(missing)}")
        rates = np.column_stack([np.atleast_1d(data[c]) for c in ("wx", "wy", "wz")])
        return cls(np.atleast_1d(data["t"]), rates, source=str(path))

    def omega(self, t):
        if t <= self._t0:
            return np.array(self._ends[0])
        if t >= self._t1:
            return np.array(self._ends[1])
        return self._spline(t)

    def omega_dot(self, t):
        if t < self._t0 or t > self._t1:  # held constant outside; at its end times, the spline's own slope
            return np.zeros(3)
        return self._dspline(t)

    def attitude(self, t):
        return self._attitude.attitude(t)

    def describe(self):
        return {**super().describe(), "table": self.source}


class CallableMotion(RigidMotion):
    """A rotation given by Python callables (the Python API only; scenes run no code).

    Parameters
    ----------
    omega, omega_dot : callable
        ``omega(t)`` (rad/s) and its derivative ``omega_dot(t)`` (rad/s^2), body components.
    attitude : callable, optional
        ``attitude(t)``, ``A`` of Eq. (16), consistent with ``omega``; when omitted it is
        integrated by :class:`AttitudeIntegral` over ``[0, horizon]`` (and refused past it).
    horizon : float, optional
        End of the attitude integration (s); required without ``attitude``.
    """

    def __init__(self, omega, omega_dot, attitude=None, horizon=None):
        self._omega, self._omega_dot = omega, omega_dot
        if attitude is None:
            if horizon is None:
                raise ValueError("a callable motion without attitude needs the horizon to integrate it over")
            attitude = AttitudeIntegral(self.omega, horizon, hold=False).attitude
        self._attitude = attitude

    def omega(self, t):
        return np.asarray(self._omega(t), dtype=float)

    def omega_dot(self, t):
        return np.asarray(self._omega_dot(t), dtype=float)

    def attitude(self, t):
        return np.asarray(self._attitude(t), dtype=float)


def spin_axis(motion):
    """The body axis ``motion`` spins about (an :class:`~flexdyn.kinematics.motion.AxisSpin` or a
    :class:`Precession`'s), or None for a motion without one."""
    return motion.axis if isinstance(motion, (AxisSpin, Precession)) else None
