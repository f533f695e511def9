"""A body frame's state composed from its parent's and a relative motion (Eqs. 13, 42 down a tree).

A frame's :class:`Pose` is its attitude ``A`` (inertial -> body), origin ``r`` and velocity ``r'``
(inertial), angular velocity ``omega``, its rate ``omega'`` and the origin's acceleration ``a0 = A
(r'' - g)`` (body components; gravity folded in, so that a uniform field is a base acceleration
``-g``, Eq. 36), and its partial velocities ``P`` (Eq. 57): the 6 x k matrix of the origin's velocity
and the angular velocity (body components) by the generalized speeds the tree's kinematics depend on.

A :class:`Relative` is a child frame seen from its parent: ``R`` (child -> parent components), the
child origin ``p`` and its first two derivatives taken in the parent frame, the relative angular
velocity ``w`` and its rate in the parent frame (parent components), and the partial derivatives of
``p'`` and ``w`` by the speeds (``Dp``, ``Dw``, 3 x k).  :func:`compose` is then

    omega_c = R^T (omega_p + w)
    omega_c' = R^T (omega_p' + w' + omega_p x w)
    a0_c = R^T (a0_p + omega_p' x p + omega_p x (omega_p x p) + 2 omega_p x p' + p'')
    P_c = [R^T (P_v - p~ P_w + Dp); R^T (P_w + Dw)].
"""

from typing import NamedTuple

import numpy as np

from ...kinematics.motion import FrameState
from ...kinematics.rotations import skew

__all__ = ["Pose", "Relative", "compose", "ground_pose"]


class Pose(NamedTuple):
    A: np.ndarray
    r: np.ndarray
    rd: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray
    a0: np.ndarray
    P: np.ndarray

    def frame(self, t):
        """The :class:`flexdyn.kinematics.motion.FrameState` a body is evaluated in."""
        return FrameState(t, self.omega, self.alpha, self.A, self.a0, self.r, self.rd)

    def state(self):
        """``(omega, omega', a0)``: the 9 numbers of :class:`flexdyn.models.protocol.FrameRows`' frame state."""
        return np.concatenate([self.omega, self.alpha, self.a0])


class Relative(NamedTuple):
    R: np.ndarray
    p: np.ndarray
    pd: np.ndarray
    pdd: np.ndarray
    w: np.ndarray
    wd: np.ndarray
    Dp: object = None  # (3, k) or None: no speed
    Dw: object = None


def ground_pose(frame, gravity, k):
    """The ground's pose from the scene motion's frame state at ``t`` (no partial velocities)."""
    a0 = frame.base_acceleration - frame.attitude @ gravity
    return Pose(frame.attitude, frame.origin, frame.origin_velocity, frame.omega, frame.omega_dot, a0,
                np.zeros((6, k)))


def compose(parent, rel, columns=None):
    """The child's :class:`Pose`; ``columns`` are the positions (in ``P``'s k columns) of the speeds
    that ``rel.Dp`` and ``rel.Dw`` are taken by."""
    R, p, wp = rel.R, rel.p, parent.omega
    Rt = R.T
    omega = Rt @ (wp + rel.w)
    alpha = Rt @ (parent.alpha + rel.wd + np.cross(wp, rel.w))
    a0 = Rt @ (parent.a0 + np.cross(parent.alpha, p) + np.cross(wp, np.cross(wp, p)) + 2.0 * np.cross(wp, rel.pd)
               + rel.pdd)
    Pv = parent.P[:3] - skew(p) @ parent.P[3:]
    Pw = parent.P[3:].copy()
    if columns is not None and len(columns):
        if rel.Dp is not None:
            Pv[:, columns] += rel.Dp
        if rel.Dw is not None:
            Pw[:, columns] += rel.Dw
    At = parent.A.T
    return Pose(Rt @ parent.A, parent.r + At @ p, parent.rd + At @ (rel.pd + np.cross(wp, p)), omega, alpha, a0,
                np.vstack([Rt @ Pv, Rt @ Pw]))
