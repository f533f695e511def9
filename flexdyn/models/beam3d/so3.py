"""Rotation vectors on stacks of points, real or complex: the exponential map and its tangent.

The same maps as :mod:`flexdyn.kinematics.rotations` (``exp(theta~)`` by Rodrigues' formula and
``T(theta)`` with ``exp(theta + d) = exp(theta) exp(T(theta) d)`` to first order), evaluated on
arrays ``(..., 3)`` at once and written through ``x = theta . theta`` only (never ``|theta|``),
so that they accept the complex arguments of a complex-step derivative (Squire & Trapp 1998):
near ``x = 0`` the coefficients are their Taylor series in ``x``.
"""

import numpy as np

__all__ = ["skew", "coefficients", "exp_map", "exp_step", "tangent", "axial"]

SERIES_BELOW = 1e-2  #: |x| under which the coefficients are summed as series (5 terms: error < x^5/11!)


def skew(x):
    """``x~`` of the last axis of ``x`` (..., 3) -> (..., 3, 3)."""
    out = np.zeros(x.shape + (3,), dtype=x.dtype)
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -x[..., 2], x[..., 1], -x[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = x[..., 2], -x[..., 1], x[..., 0]
    return out


def axial(S):
    """The vector of the skew part of ``S`` (..., 3, 3): ``axial(x~) = x``."""
    return 0.5 * np.stack([S[..., 2, 1] - S[..., 1, 2], S[..., 0, 2] - S[..., 2, 0], S[..., 1, 0] - S[..., 0, 1]],
                          axis=-1)


def coefficients(x):
    """``(sin p / p, (1 - cos p) / p^2, (p - sin p) / p^3)`` with ``p^2 = x`` (any shape, real or complex)."""
    small = np.abs(x) < SERIES_BELOW
    xs = np.where(small, 1.0, x)
    p = np.sqrt(xs)
    s, c = np.sin(p), np.cos(p)
    a, b, d = s / p, (1.0 - c) / xs, (p - s) / (xs * p)
    x2, x3, x4 = x * x, x * x * x, x * x * x * x
    a0 = 1.0 - x / 6.0 + x2 / 120.0 - x3 / 5040.0 + x4 / 362880.0
    b0 = 0.5 - x / 24.0 + x2 / 720.0 - x3 / 40320.0 + x4 / 3628800.0
    d0 = 1.0 / 6.0 - x / 120.0 + x2 / 5040.0 - x3 / 362880.0 + x4 / 39916800.0
    return np.where(small, a0, a), np.where(small, b0, b), np.where(small, d0, d)


def exp_map(theta):
    """``exp(theta~)`` (..., 3, 3) of rotation vectors ``theta`` (..., 3) (Rodrigues)."""
    a, b, _ = coefficients(np.einsum("...i,...i->...", theta, theta))
    K = skew(theta)
    return np.eye(3) + a[..., None, None] * K + b[..., None, None] * (K @ K)


def exp_step(theta):
    """``exp(theta~) - I`` (..., 3, 3), free of the cancellation of subtracting the identity."""
    a, b, _ = coefficients(np.einsum("...i,...i->...", theta, theta))
    K = skew(theta)
    return a[..., None, None] * K + b[..., None, None] * (K @ K)


def tangent(theta):
    """``T(theta)`` (..., 3, 3): ``exp(theta + d) = exp(theta) exp(T d)``; ``exp(theta) T = T^T``."""
    _, b, d = coefficients(np.einsum("...i,...i->...", theta, theta))
    K = skew(theta)
    return np.eye(3) - b[..., None, None] * K + d[..., None, None] * (K @ K)
