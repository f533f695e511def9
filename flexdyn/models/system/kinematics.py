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

Every array carries a leading batch axis of ``B`` states: the system composes its tree once for the
state and all the perturbed states its tangent differences (:mod:`flexdyn.models.system.model`).
"""

from typing import NamedTuple

import numpy as np

from ...kinematics.motion import FrameState
from ...kinematics.rotations import cross, skews

__all__ = ["Pose", "Relative", "STEP", "compose", "ground_pose", "rotations", "axis_rotations"]

#: Central-difference step (m, rad) of the composition's derivatives by the coordinates (the readable
#: form's, :class:`flexdyn.models.system.SystemModel`, and the compiled kernel's).
STEP = 1e-6


class Pose(NamedTuple):
    A: np.ndarray  # (B, 3, 3)
    r: np.ndarray  # (B, 3)
    rd: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray
    a0: np.ndarray
    P: np.ndarray  # (B, 6, k)

    def frame(self, t, i=0):
        """The :class:`flexdyn.kinematics.motion.FrameState` of state ``i`` that a body is evaluated in."""
        return FrameState(t, self.omega[i], self.alpha[i], self.A[i], self.a0[i], self.r[i], self.rd[i])

    def state(self):
        """``(omega, omega', a0)``, (B, 9): the frame state of :class:`flexdyn.models.protocol.FrameRows`."""
        return np.concatenate([self.omega, self.alpha, self.a0], axis=1)


class Relative(NamedTuple):
    R: np.ndarray  # (B, 3, 3)
    p: np.ndarray  # (B, 3)
    pd: np.ndarray
    pdd: np.ndarray
    w: np.ndarray
    wd: np.ndarray
    Dp: object = None  # (B, 3, k) or (3, k) or None: no speed
    Dw: object = None


def rotations(psi):
    """``exp(psi~)`` of each row of ``psi`` (B, 3) (Rodrigues, as :func:`flexdyn.kinematics.rotations.rotation`)."""
    phi2 = np.einsum("bi,bi->b", psi, psi)
    phi = np.sqrt(phi2)
    small = phi < 1e-8
    safe = np.where(small, 1.0, phi)
    a = np.where(small, 1.0, np.sin(safe) / safe)
    b = np.where(small, 0.5, (1.0 - np.cos(safe)) / (safe * safe))
    K = skews(psi)
    return np.eye(3) + a[:, None, None] * K + b[:, None, None] * (K @ K)


def axis_rotations(axis, angle):
    """Rotations by ``angle`` (B,) about the unit ``axis`` (3,): ``I + sin [k~] + (1 - cos) [k~]^2``."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(angle)[:, None, None] * k + (1.0 - np.cos(angle))[:, None, None] * (k @ k)


def ground_pose(frame, gravity, batch, k):
    """The ground's pose from the scene motion's frame state (no partial velocities), ``batch`` copies; or
    from a list of ``batch`` frame states, one a state (the recorded rows of a run, at their times)."""
    if isinstance(frame, list):
        A = np.array([f.attitude for f in frame])
        return Pose(A, np.array([f.origin for f in frame]), np.array([f.origin_velocity for f in frame]),
                    np.array([f.omega for f in frame]), np.array([f.omega_dot for f in frame]),
                    np.array([f.base_acceleration for f in frame]) - A @ gravity, np.zeros((batch, 6, k)))
    a0 = frame.base_acceleration - frame.attitude @ gravity

    def rows(x):
        return np.broadcast_to(np.asarray(x, dtype=float), (batch, *np.shape(x)))

    return Pose(rows(frame.attitude), rows(frame.origin), rows(frame.origin_velocity), rows(frame.omega),
                rows(frame.omega_dot), rows(a0), np.zeros((batch, 6, k)))


def compose(parent, rel, columns=None):
    """The child's :class:`Pose`; ``columns`` are the positions (in ``P``'s k columns) of the speeds
    that ``rel.Dp`` and ``rel.Dw`` are taken by."""
    R, p, wp = rel.R, rel.p, parent.omega
    Rt = np.swapaxes(R, 1, 2)

    def turn(x):
        return np.einsum("bij,bj->bi", Rt, x)

    omega = turn(wp + rel.w)
    alpha = turn(parent.alpha + rel.wd + cross(wp, rel.w))
    Pw = parent.P[:, 3:]
    still = not (p.any() or rel.pd.any() or rel.pdd.any())  # a joint's turn: the origin stays (p = 0)
    if still:
        a0, Pv = turn(parent.a0), parent.P[:, :3].copy()
    else:
        a0 = turn(parent.a0 + cross(parent.alpha, p) + cross(wp, cross(wp, p)) + 2.0 * cross(wp, rel.pd) + rel.pdd)
        Pv = parent.P[:, :3] - skews(p) @ Pw
    if columns is not None and len(columns):
        Pw = Pw.copy()
        if rel.Dp is not None:
            Pv[:, :, columns] += rel.Dp
        if rel.Dw is not None:
            Pw[:, :, columns] += rel.Dw
    At = np.swapaxes(parent.A, 1, 2)
    P = np.concatenate([Rt @ Pv, Rt @ Pw], axis=1)
    if still:
        return Pose(Rt @ parent.A, parent.r, parent.rd, omega, alpha, a0, P)
    return Pose(Rt @ parent.A, parent.r + np.einsum("bij,bj->bi", At, p),
                parent.rd + np.einsum("bij,bj->bi", At, rel.pd + cross(wp, p)), omega, alpha, a0, P)
