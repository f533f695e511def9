"""The reference line of the 3D beam and its section frames, in the body frame.

A reference line is a curve ``r0(s)`` parametrized by arc length ``s`` from the root, with a twist
``tau(s)`` of the section about the tangent.  Straight (a length along ``x`` from the root) or
through key points ``[x, y, z, twist_deg]`` (``body.reference_line``, BeamDyn's key points: sweep,
prebend and pretwist), interpolated by a cubic spline in the chord length and re-parametrized by
the arc length.

The section frame ``[e1 e2 e3]`` at ``s``: ``e1`` the unit tangent; ``e3`` the body ``z`` axis
made normal to ``e1`` (out of the plane of rotation of a ``z`` spin: ``flap``), ``e2 = e3 x e1``
(in that plane: ``lag``); then both turned by the twist about ``e1``.  A straight line along ``x``
has ``e1, e2, e3 = x, y, z``: lag is ``v``, flap is ``w``.
"""

import numpy as np
from scipy.interpolate import CubicSpline

__all__ = ["ReferenceLine", "read_key_points"]


class ReferenceLine:
    """A reference line through key points (m, body frame) with twists (rad) at them.

    Parameters
    ----------
    points : (k, 3) array_like
        Key points from the root to the tip (at least two, distinct).
    twist : (k,) array_like, optional
        Twist of the section at each key point (rad), about the tangent; default zero.
    """

    SAMPLES = 400  #: samples per key interval for the arc length (Gauss points, exact for a cubic's |r'| to ~1e-12)

    def __init__(self, points, twist=None):
        points = np.asarray(points, float)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) < 2:
            raise ValueError("a reference line needs at least two key points [x, y, z]")
        chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
        if np.any(chords <= 0.0):
            raise ValueError("the key points of a reference line must be distinct")
        self.root = points[0].copy()
        twist = np.zeros(len(points)) if twist is None else np.asarray(twist, float)
        c = np.concatenate([[0.0], np.cumsum(chords)])
        self._curve = CubicSpline(c, points, bc_type="not-a-knot" if len(points) > 3 else "natural")
        self._twist_of_c = (c, twist)
        # arc length s(c) by Gauss quadrature of |r'(c)|, tabulated densely, and its inverse c(s)
        table = np.linspace(0.0, c[-1], self.SAMPLES * (len(points) - 1) + 1)
        g, w = np.polynomial.legendre.leggauss(8)
        mid, half = 0.5 * (table[1:] + table[:-1]), 0.5 * np.diff(table)
        at = (mid[:, None] + half[:, None] * g).ravel()
        speed = np.linalg.norm(self._curve(at, 1), axis=1).reshape(-1, 8)
        s = np.concatenate([[0.0], np.cumsum(half * (speed @ w))])
        self.length = float(s[-1])
        self._c_of_s = CubicSpline(s, table)

    @classmethod
    def straight(cls, length, root=(0.0, 0.0, 0.0), direction=(1.0, 0.0, 0.0)):
        """A straight line of ``length`` (m) from ``root`` along ``direction``."""
        root, direction = np.asarray(root, float), np.asarray(direction, float)
        return cls(np.stack([root, root + length * direction / np.linalg.norm(direction)]))

    def position(self, s):
        """``r0(s)`` (len(s), 3), m."""
        return self._curve(self._c_of_s(np.asarray(s, float)))

    def frames(self, s):
        """Section frames ``[e1 e2 e3]`` as columns, (len(s), 3, 3): the rotation section -> body."""
        c = self._c_of_s(np.asarray(s, float))
        e1 = self._curve(c, 1)
        e1 /= np.linalg.norm(e1, axis=1)[:, None]
        z = np.array([0.0, 0.0, 1.0])
        e3 = z - e1[:, 2:3] * e1
        size = np.linalg.norm(e3, axis=1)
        if np.any(size < 1e-6):
            raise ValueError("the reference line runs along the body z axis, where flap and lag are undefined")
        e3 /= size[:, None]
        e2 = np.cross(e3, e1)
        tau = np.interp(c, *self._twist_of_c)
        cos, sin = np.cos(tau)[:, None], np.sin(tau)[:, None]
        return np.stack([e1, cos * e2 + sin * e3, cos * e3 - sin * e2], axis=-1)


def read_key_points(value, source="body.reference_line"):
    """``(points (k, 3), twist (k,) rad)`` of a reference line given as rows ``[x, y, z, twist_deg]``
    (a list) or the name of a CSV file of such rows (a header line allowed); ValueError if malformed."""
    if isinstance(value, str):
        try:
            rows = np.genfromtxt(value, delimiter=",", skip_header=0)
        except OSError as exc:
            raise ValueError(f"cannot read {value!r}: {exc}") from None
        rows = np.atleast_2d(rows)
        rows = rows[~np.all(np.isnan(rows), axis=1)]  # a header line
    else:
        rows = np.asarray(value, dtype=float)
    if rows.ndim != 2 or rows.shape[1] != 4 or len(rows) < 2 or not np.all(np.isfinite(rows)):
        raise ValueError("expected at least two rows [x, y, z, twist_deg] of numbers")
    return rows[:, :3], np.radians(rows[:, 3])
