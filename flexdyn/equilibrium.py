"""Static equilibria of a model in its moving frame: at rest relative to the frame.

``static_equilibrium`` solves ``R(t, q, 0, 0) = 0`` (the steady state at a given
spin: centrifugal load against elastic force); ``deflected_equilibrium`` adds a
lateral load ``lam P`` and finds ``lam`` so that one displacement ``c . q`` has
a given value (a bordered Newton method), which is how an initial deflection
"nonzero q, zero velocity" (Example 3) is made consistent: the body is held
deflected at speed and released.
"""

import numpy as np

from .errors import SolverError
from .linalg import factorize

__all__ = ["static_equilibrium", "deflected_equilibrium"]


def _residual(model, t, q):
    z = np.zeros_like(q)
    return model.evaluate(t, q, z, z, 1.0, 0.0, 0.0)


def static_equilibrium(model, t=0.0, q=None, tolerance=1e-12, max_iterations=50):
    """Coordinates with ``R(t, q, 0, 0) = 0`` by Newton's method, from ``q`` (default zero)."""
    return deflected_equilibrium(model, None, None, None, t, q, tolerance, max_iterations)


def deflected_equilibrium(model, load, probe, amplitude, t=0.0, q=None, tolerance=1e-12, max_iterations=50):
    """Equilibrium ``R(t, q, 0, 0) = lam load`` with ``probe . q = amplitude``.

    Parameters
    ----------
    model
        Anything with the model interface (``evaluate``, ``ndof``).
    load, probe : (ndof,) arrays or None
        The shape of the holding load and the row that measures the deflection;
        None for a plain static equilibrium.
    amplitude : float
        The prescribed value of ``probe . q`` (m).
    tolerance : float
        Stop when the largest correction is below ``tolerance`` times the
        largest displacement (or ``amplitude``).

    Raises
    ------
    SolverError
        When Newton does not converge.
    """
    q = np.zeros(model.ndof) if q is None else np.array(q, float)
    bordered = load is not None
    lam, history = 0.0, []
    for _ in range(max_iterations):
        r, K = _residual(model, t, q)
        lu = factorize(K)
        step = -lu.solve(r - lam * load if bordered else r)
        if bordered:  # K dq - dlam load = -(R - lam load), probe . (q + dq) = amplitude
            along = lu.solve(load)
            change = (amplitude - probe @ (q + step)) / (probe @ along)
            step += change * along
            lam += change
        q = q + step
        largest = float(np.abs(step).max())
        history.append(largest)
        if not np.isfinite(largest):
            break
        if largest <= tolerance * max(float(np.abs(q).max()), abs(amplitude) if bordered else 0.0, 1e-300):
            return q
    raise SolverError(f"no static equilibrium at t = {t:g} s: Newton corrections "
                      + ", ".join(f"{s:.3e}" for s in history))
