"""An energy-conserving step: the average-vector-field (AVF) discrete gradient (``integrator.kind = "energy"``).

At a constant spin the residual of Eq. (50) is ``R = M a + G v + f(q)`` with
``M`` symmetric, ``G`` skew (Coriolis, 2 [w~] on the solid, Eq. 44) and ``f =
dV/dq`` the gradient of the potential ``V = U - T0 - Q.q`` (strain energy,
centrifugal potential, body-fixed loads).  The AVF scheme (Quispel & McLaren
2008) with the unknown ``a = (v1 - v0)/h``,

    q1 = q0 + h (v0 + v1)/2,   int_0^1 R(t_n + s h, q0 + s (q1 - q0), (v0 + v1)/2, a) ds = 0,

conserves the Jacobi integral ``T2 + V`` exactly: the integral of ``f`` along
the chord is ``(V(q1) - V(q0))`` over ``q1 - q0``, the Coriolis term does no work
on ``(v0 + v1)/2``, and ``M a . (v0 + v1)/2 = (T2(v1) - T2(v0))/h``.  The
integrand is a cubic polynomial in ``s`` on both paths: the Saint
Venant-Kirchhoff force ``F S`` is cubic in the displacement gradient (``F``
linear, ``S`` linear in the quadratic Green strain, Eqs. 7, 9, 46), the beam's
membrane force ``EA eps (1 + u', v')`` of Eq. (67) is cubic in ``q`` and all
inertia terms are affine; so 2-point Gauss-Legendre in ``s`` integrates it
exactly, and the Jacobi integral is kept to the Newton tolerance.  On linear
problems the scheme is the trapezoidal rule (second order, spectral radius 1).
Under a varying spin the same formula is a second-order scheme without the
conservation property (nothing is conserved then).

The Newton tangent is the Gauss-weighted sum of the model's combined tangents,
``sum_g w_g (s_g h^2/2 dR/dq + h/2 dR/dv + dR/da)``; only ``model.evaluate``
is used.
"""

import math

from . import newton
from .newton import State

__all__ = ["avf_step", "GAUSS"]

#: 2-point Gauss-Legendre nodes on [0, 1] (weights 1/2 each): exact for cubics in s.
GAUSS = (0.5 - math.sqrt(3.0) / 6.0, 0.5 + math.sqrt(3.0) / 6.0)


def avf_step(model, scheme, state, h, tolerance=1e-10, max_iterations=10, tangent=None, fresh=False,
             line_search=False, weights=None):
    """Advance ``state`` by one AVF step ``h``; the signature of :func:`flexdyn.solvers.integrator.newton_step`.

    ``scheme`` is not used (the scheme has no constants); the returned state's
    ``a`` (and ``x``) is the step's mean acceleration ``(v1 - v0)/h``.
    """
    t0, q0, v0 = state.t, state.q, state.v
    half = 0.5 * h * h

    def evaluate(a, refresh):
        chord = h * v0 + half * a  # q1 - q0
        (r0, J0), (r1, J1) = (model.evaluate(t0 + s * h, q0 + s * chord, v0 + (0.5 * h) * a, a, s * half,
                                             0.5 * h, 1.0, tangent=refresh) for s in GAUSS)
        return 0.5 * (r0 + r1), None if J0 is None or J1 is None else 0.5 * (J0 + J1)

    a, iterations = newton.solve(evaluate, state.a.copy(), half, ("avf", h), t0 + h, h, tolerance,
                                 max_iterations, tangent, fresh, line_search, weights)
    return State(t0 + h, q0 + h * v0 + half * a, v0 + h * a, a, a.copy()), iterations
