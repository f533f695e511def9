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
