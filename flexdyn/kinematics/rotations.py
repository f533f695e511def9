"""Rotations: the skew matrix, the rotation vector's exponential map and its tangent operator.

A rotation vector ``psi`` turns by ``|psi|`` about ``psi / |psi|``; its rotation
matrix is the exponential ``exp(psi~)`` of the skew matrix (Rodrigues' formula).
The tangent operator ``T(psi)`` maps a change of ``psi`` to the body-frame
rotation increment: ``exp(psi + dpsi) = exp(psi) exp(T(psi) dpsi)`` to first
order (Bruls & Cardona 2010).  The rigid body (:mod:`flexdyn.models.rigid`), the
free solid (:mod:`flexdyn.models.solid.free`), the solid's frame terms of Eq. (44)
and the motions' attitude of Eq. (16) all use these.
"""

import math

import numpy as np

__all__ = ["cross", "skew", "skews", "rotation", "tangent_operator"]


def cross(a, b):
    """``a x b`` over the last axis, of two 3-vectors or of stacks (..., 3) (``numpy.cross`` costs tens of
    microseconds a call and copies strided inputs first)."""
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1], a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def skew(x):
    """The matrix ``x~`` of ``x~ y = x cross y`` for a 3-vector ``x``."""
    return np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])


def skews(x):
    """Stacked ``x~`` of the rows of ``x`` (n, 3) -> (n, 3, 3)."""
    out = np.zeros((x.shape[0], 3, 3))
    out[:, 0, 1], out[:, 0, 2], out[:, 1, 2] = -x[:, 2], x[:, 1], -x[:, 0]
    out[:, 1, 0], out[:, 2, 0], out[:, 2, 1] = x[:, 2], -x[:, 1], x[:, 0]
    return out


def rotation(psi):
    """``exp(psi~)``: rotation by ``|psi|`` (rad) about ``psi`` (Rodrigues)."""
    phi = math.sqrt(psi @ psi)
    K = skew(psi)
    if phi < 1e-8:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + (math.sin(phi) / phi) * K + ((1.0 - math.cos(phi)) / phi ** 2) * K @ K


def tangent_operator(psi):
    """``T(psi)`` with ``exp(psi + dpsi) = exp(psi) exp(T(psi) dpsi)`` to first order."""
    phi = math.sqrt(psi @ psi)
    K = skew(psi)
    if phi < 1e-5:
        return np.eye(3) - 0.5 * K + K @ K / 6.0
    return np.eye(3) - ((1.0 - math.cos(phi)) / phi ** 2) * K + ((phi - math.sin(phi)) / phi ** 3) * K @ K
