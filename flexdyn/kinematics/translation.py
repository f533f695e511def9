"""Prescribed paths of the body-frame origin: ``r_G(t)``, ``r_G'(t)``, ``r_G''(t)`` in inertial components.

A path enters the equations of motion through the base-translation term ``A r_G''`` of
Eq. (44); its position and velocity serve the outputs (the probes' inertial positions).
Every path gives the three exactly (closed form or spline derivatives, no finite
differences).
"""

import math

import numpy as np

__all__ = ["ConstantAcceleration", "HarmonicBase", "TabulatedBase", "PathSum"]


class ConstantAcceleration:
    """``r_G = a t^2 / 2`` from rest at the inertial origin: a constant acceleration ``a`` (m/s^2)."""

    def __init__(self, acceleration):
        self.value = np.asarray(acceleration, dtype=float).reshape(3)
        self.moving = bool(np.any(self.value))

    def position(self, t):
        return 0.5 * t * t * self.value

    def velocity(self, t):
        return t * self.value

    def acceleration(self, t):
        return self.value

    def describe(self):
        return {"kind": "constant_acceleration", "acceleration": self.value.tolist()}


class HarmonicBase:
    """Shaking ``X_i(t) = a_i sin(2 pi f_i t)`` along each inertial axis.

    The path starts at the origin with zero acceleration (the sine), so a body at rest in
    the frame at t = 0 is not struck by a sudden inertia force.

    Parameters
    ----------
    amplitude : (3,) array_like
        ``a_i`` (m).
    frequency : (3,) array_like
        ``f_i`` (Hz).
    """

    def __init__(self, amplitude, frequency):
        self.amplitude = np.asarray(amplitude, dtype=float).reshape(3)
        self.frequency = np.asarray(frequency, dtype=float).reshape(3)
        self._w = 2.0 * math.pi * self.frequency
        self.moving = bool(np.any(self.amplitude * self.frequency))

    def position(self, t):
        return self.amplitude * np.sin(self._w * t)

    def velocity(self, t):
        return self.amplitude * self._w * np.cos(self._w * t)

    def acceleration(self, t):
        return -self.amplitude * self._w ** 2 * np.sin(self._w * t)

    def describe(self):
        return {"kind": "harmonic", "amplitude": self.amplitude.tolist(), "frequency": self.frequency.tolist()}


class TabulatedBase:
    """A path through a table ``(t, X, Y, Z)`` by C2 cubic splines (natural ends).

    Velocity and acceleration are the spline's derivatives; outside the table the end
    positions are held (zero velocity and acceleration).
    """

    def __init__(self, times, positions, source=None):
        from scipy.interpolate import CubicSpline

        times = np.asarray(times, dtype=float)
        positions = np.asarray(positions, dtype=float)
        if times.ndim != 1 or times.size < 2 or positions.shape != (times.size, 3):
            raise ValueError("a base table needs at least two rows of (t, X, Y, Z)")
        if np.any(np.diff(times) <= 0):
            raise ValueError("base table times must increase strictly")
        self.source, self.positions = source, positions
        self._spline = CubicSpline(times, positions, bc_type="natural", axis=0)
        self._d1, self._d2 = self._spline.derivative(1), self._spline.derivative(2)
        self._t0, self._t1 = times[0], times[-1]
        self._ends = positions[0], positions[-1]
        self.moving = bool(np.any(positions != positions[0]))

    @classmethod
    def from_csv(cls, path):
        """Read a CSV file with a header naming the columns ``t``, ``X``, ``Y`` and ``Z``."""
        data = np.genfromtxt(path, delimiter=",", names=True, case_sensitive=True)
        names = data.dtype.names or ()
        missing = [c for c in ("t", "X", "Y", "Z") if c not in names]
        if missing:
            raise ValueError(f"{path}: expected a header with columns t,X,Y,Z; missing {', '.join(missing)}")
        positions = np.column_stack([np.atleast_1d(data[c]) for c in "XYZ"])
        return cls(np.atleast_1d(data["t"]), positions, source=str(path))

    def _inside(self, t):
        return self._t0 < t < self._t1

    def position(self, t):
        if self._inside(t):
            return self._spline(t)
        return np.array(self._ends[0] if t <= self._t0 else self._ends[1])

    def velocity(self, t):
        return self._d1(t) if self._inside(t) else np.zeros(3)

    def acceleration(self, t):
        return self._d2(t) if self._inside(t) else np.zeros(3)

    def describe(self):
        return {"kind": "table", "table": self.source}


class PathSum:
    """The sum of several paths (a constant acceleration plus a shaking, say)."""

    def __init__(self, paths):
        self.paths = list(paths)
        self.moving = any(p.moving for p in self.paths)

    def position(self, t):
        return sum(p.position(t) for p in self.paths)

    def velocity(self, t):
        return sum(p.velocity(t) for p in self.paths)

    def acceleration(self, t):
        return sum(p.acceleration(t) for p in self.paths)

    def describe(self):
        return {"kind": "sum", "paths": [p.describe() for p in self.paths]}
