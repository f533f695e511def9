"""Shared pieces of the beam verification tests: the Table 1 section, spans, a static
Newton solver and the linearization about a (steady) state.

Only the model's public interface is used: ``evaluate(t, q, v, a, cq, cv, ca)``,
``mass``, ``ndof``, ``slices``, ``probe``.
"""

import numpy as np
from scipy.linalg import eig

from flexdyn.models.beam.model import Section
from flexdyn.models.beam.span import FiniteElementSpan, ModalSpan, support_constraints

#: Weng & Greenwood (1992), Table 1: rho, E, G, A, I, k.
RHO, E, G, AREA, INERTIA, KAPPA = 3000.0, 7e10, 2.5e10, 4e-4, 2e-7, 5 / 6


def table1_section():
    return Section(RHO, E, G, AREA, INERTIA, KAPPA)


def span(basis, n, length, root="clamped", tip="free", fields=("u", "vb", "vs")):
    """A FiniteElementSpan with ``n`` elements or a ModalSpan with ``n`` modes."""
    constraints = support_constraints(root, tip, length)
    if basis == "fe":
        return FiniteElementSpan(length, n, constraints, fields)
    return ModalSpan(length, n, constraints, fields)


def static_solve(model, t=0.0, q=None, rtol=1e-10, max_iterations=40):
    """Newton on residual(q) = 0 with v = a = 0; the tangent is evaluate(..., 1, 0, 0).

    Stops when the correction is below ``rtol`` times the largest coordinate (the
    round-off floor of the EA-dominated tangent is ~1e-11 relative).
    """
    q = np.zeros(model.ndof) if q is None else np.array(q, float)
    zero = np.zeros(model.ndof)
    for _ in range(max_iterations):
        r, K = model.evaluate(t, q, zero, zero, 1.0, 0.0, 0.0)
        dq = np.linalg.solve(K, -r)
        q = q + dq
        if np.max(np.abs(dq)) <= rtol * max(np.max(np.abs(q)), 1e-300):
            return q
    raise AssertionError(f"static Newton did not converge; last correction {np.max(np.abs(dq)):.3e}")


def linearization(model, q, t=0.0):
    """Stiffness K = dR/dq, gyroscopic C = dR/dv (both at v = a = 0) and M = dR/da."""
    zero = np.zeros(model.ndof)
    _, K = model.evaluate(t, q, zero, zero, 1.0, 0.0, 0.0)
    _, C = model.evaluate(t, q, zero, zero, 0.0, 1.0, 0.0)
    _, M = model.evaluate(t, q, zero, zero, 0.0, 0.0, 1.0)
    return K, C, M


def gyroscopic_frequencies(K, C, M):
    """Ascending natural frequencies (rad/s) of M x'' + C x' + K x = 0 (first-order form),
    and the largest |real part| of the eigenvalues relative to the largest |eigenvalue|
    (zero for a stable gyroscopic system, round-off in practice)."""
    n = K.shape[0]
    Z, I = np.zeros((n, n)), np.eye(n)
    lam = eig(np.block([[Z, I], [-K, -C]]), np.block([[I, Z], [Z, M]]), right=False)
    return np.sort(np.abs(lam.imag[lam.imag > 0])), float(np.max(np.abs(lam.real)) / np.max(np.abs(lam)))
