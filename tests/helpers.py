"""Shared test helpers (imported by the test modules; pytest puts tests/ on the path)."""

import numpy as np


def fd_jacobian(model, t, state, which, h):
    """Central differences of ``model.residual`` in ``state[which]`` (0: q, 1: v, 2: a), by column."""
    n = model.ndof
    D = np.empty((n, n))
    for j in range(n):
        plus, minus = [s.copy() for s in state], [s.copy() for s in state]
        plus[which][j] += h
        minus[which][j] -= h
        D[:, j] = (model.residual(t, *plus) - model.residual(t, *minus)) / (2 * h)
    return D


def assert_tangent(model, t, state, h, coupled, rtol=1e-9):
    """The combined tangent of each of q, v, a against :func:`fd_jacobian`.

    The rows and columns of the ``coupled`` coordinates (a slice) must agree to
    ``rtol`` of their largest entry, the whole matrix to ``rtol`` of its largest
    entry, both up to the round-off of the differences, ``10 eps max|R| / h``.
    """
    roundoff = 10 * np.finfo(float).eps * np.abs(model.residual(t, *state)).max() / h
    for which, coefficients in enumerate(np.eye(3)):
        J = model.evaluate(t, *state, *coefficients)[1]
        J = J if isinstance(J, np.ndarray) else J.toarray()
        D = fd_jacobian(model, t, state, which, h)
        for part in ((coupled, slice(None)), (slice(None), coupled)):
            assert np.abs(J[part] - D[part]).max() < rtol * np.abs(J[part]).max() + roundoff
        assert np.abs(J - D).max() < rtol * np.abs(J).max() + roundoff
