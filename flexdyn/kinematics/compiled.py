"""The prescribed spin rates compiled (numba), for compiled time loops.

A motion whose rate law has a compiled form gives its parameters with
:meth:`flexdyn.kinematics.motion.AxisSpin.spin_parameters`; :func:`spin`
evaluates the rate and the angular acceleration from them with the very
functions the Python motions use (so both paths agree to the last bit).
"""

try:
    from numba import njit
except ImportError:
    njit = None

from .motion import SPINUP, axis_rotation, spinup_acceleration, spinup_angle, spinup_rate

__all__ = ["available", "spin", "angle", "attitude"]

available = njit is not None


def _spin(parameters, t):
    """``(omega, omega')`` at time ``t`` (rad/s, rad/s^2) of the rate law ``parameters``."""
    kind, omega_s, Ts = parameters[0], parameters[1], parameters[2]
    if kind == SPINUP:
        return _rate(omega_s, Ts, t), _acceleration(omega_s, Ts, t)
    return omega_s, 0.0  # constant spin


def _angle(parameters, t):
    """The angle (rad) turned from t = 0 at time ``t`` by the rate law ``parameters``."""
    kind, omega_s, Ts = parameters[0], parameters[1], parameters[2]
    if kind == SPINUP:
        return _spinup_angle(omega_s, Ts, t)
    return omega_s * t


if available:
    _rate = njit("float64(float64, float64, float64)", cache=True, nogil=True)(spinup_rate)
    _acceleration = njit("float64(float64, float64, float64)", cache=True, nogil=True)(spinup_acceleration)
    _spinup_angle = njit("float64(float64, float64, float64)", cache=True, nogil=True)(spinup_angle)
    spin = njit("UniTuple(float64, 2)(float64[::1], float64)", cache=True, nogil=True)(_spin)
    angle = njit("float64(float64[::1], float64)", cache=True, nogil=True)(_angle)
    _rotation = njit(cache=True, nogil=True)(axis_rotation)

    @njit(cache=True, nogil=True)
    def attitude(axis, angle):
        """:func:`flexdyn.kinematics.motion.axis_attitude`, compiled."""
        return _rotation(axis, angle).T
else:
    spin = angle = attitude = None
