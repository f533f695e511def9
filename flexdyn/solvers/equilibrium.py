"""Static equilibria of a model in its moving frame: at rest relative to the frame.

``static_equilibrium`` solves ``R(t, q, 0, 0) = 0`` (the steady state at a given
spin: centrifugal load against elastic force); ``deflected_equilibrium`` adds a
lateral load ``lam P`` and finds ``lam`` so that one displacement ``c . q`` has
a given value (a bordered Newton method), which is how an initial deflection
"nonzero q, zero velocity" (Example 3) is made consistent: the body is held
deflected at speed and released.
"""

import numpy as np

from ..errors import SolverError
from .linear import factorize
from .newton import State

__all__ = ["static_equilibrium", "deflected_equilibrium", "stepped_equilibrium", "FORCING"]

#: Largest forcing term of :func:`static_equilibrium`'s inexact Newton steps: an iterative ``linear`` solves each
#: correction only to the relative residual ``min(FORCING, |R(q)| / |R(0)|)`` (Eisenstat & Walker 1996: a
#: forcing term in proportion to the residual keeps Newton's quadratic convergence); a direct one exactly.
FORCING = 0.1


def _residual(model, t, q):
    z = np.zeros_like(q)
    return model.evaluate(t, q, z, z, 1.0, 0.0, 0.0)


def static_equilibrium(model, t=0.0, q=None, tolerance=1e-10, max_iterations=30, tangent=False,
                       step_tolerance=1e-12, rest=None, linear=None):
    """Coordinates with ``R(t, q, 0, 0) = rest`` (default 0) by Newton's method, from ``q`` (default zero).

    Converged when either test passes, since each fails where the other holds:
    the residual, ``|R(q)| <= tolerance |R(0)|`` (``R(0)`` is the load:
    centrifugal, applied, gravity), which near a critical speed is at its floor
    after two iterations while round-off keeps corrections along the nearly
    singular buckling mode large; or the last correction,
    ``max|dq| <= step_tolerance max|q|``, which holds on an ill-conditioned solid
    (condition number 5e11) whose residual floor is 1e-6 of the load.  With
    ``tangent``, returns ``(q, K)``, the tangent at the solution as well.  ``linear``: the
    :class:`flexdyn.solvers.linear.LinearSolver` of the corrections (default a direct factorization,
    :func:`flexdyn.solvers.linear.factorize`).
    """
    z = np.zeros(model.ndof)
    q = z.copy() if q is None else np.array(q, float)
    load = float(np.linalg.norm(model.evaluate(t, z, z, z, 0.0, 0.0, 0.0, tangent=False)[0]))
    history, step = [], np.inf
    for _ in range(max_iterations + 1):
        r, K = _residual(model, t, q)
        r = r if rest is None else r - rest
        size = float(np.linalg.norm(r))
        history.append(size)
        if size <= tolerance * load or size == 0.0 or step <= step_tolerance * float(np.abs(q).max()):
            return (q, K) if tangent else q
        if not np.isfinite(size):
            break
        dq = factorize(K, linear).solve_to(r, min(FORCING, size / load) if load else 0.0)
        step = float(np.abs(dq).max())
        q = q - dq
    raise SolverError(f"no static equilibrium at t = {t:g} s: residual norms "
                      + ", ".join(f"{h:.3e}" for h in history) + f" (load {load:.3e} N)")


def deflected_equilibrium(model, load, probe, amplitude, t=0.0, q=None, tolerance=1e-12, max_iterations=50):
    """Equilibrium ``R(t, q, 0, 0) = lam load`` with ``probe . q = amplitude``.

    Parameters
    ----------
    model
        Anything with the model interface (``evaluate``, ``ndof``).
    load, probe : (ndof,) arrays
        The shape of the holding load and the row that measures the deflection.
    amplitude : float
        The prescribed value of ``probe . q`` (m).
    tolerance : float
        Stop when the largest correction is below ``tolerance`` times the
        largest displacement (or ``amplitude``); the amplitude constraint keeps
        the bordered system regular, so corrections are a sound test here.

    Raises
    ------
    SolverError
        When Newton does not converge.
    """
    q = np.zeros(model.ndof) if q is None else np.array(q, float)
    lam, history = 0.0, []
    for _ in range(max_iterations):
        r, K = _residual(model, t, q)
        lu = factorize(K)
        # K dq - dlam load = -(R - lam load), probe . (q + dq) = amplitude
        step = -lu.solve(r - lam * load)
        along = lu.solve(load)
        change = (amplitude - probe @ (q + step)) / (probe @ along)
        step += change * along
        lam += change
        q = q + step
        largest = float(np.abs(step).max())
        history.append(largest)
        if not np.isfinite(largest):
            break
        if largest <= tolerance * max(float(np.abs(q).max()), abs(amplitude)):
            return q
    raise SolverError(f"no deflected equilibrium at t = {t:g} s: Newton corrections "
                      + ", ".join(f"{s:.3e}" for s in history))


def stepped_equilibrium(model, steps, t=0.0, q=None, tolerance=1e-10, max_iterations=30, progress=None):
    """The static equilibrium ``R(t, q, 0, 0) = 0`` reached in ``steps`` steps of a load homotopy, for a load
    too large for Newton from the start: step ``k`` solves ``R(t, q, 0, 0) = (1 - k / steps) R_0`` from the
    last, with ``R_0`` the residual at the start ``q`` (default zero), i.e. the load there (dead loads are
    applied in equal increments), so the last step is the equilibrium itself.  The model's ``accept``
    sees each converged state (a model on the rotation group moves its reference attitudes there, so
    that each step's rotation increments stay small).  ``progress(k, steps)``, when given, is called after
    each step.  Returns the coordinates.
    """
    z = np.zeros(model.ndof)
    q = z.copy() if q is None else np.array(q, float)
    start = model.evaluate(t, q, z, z, 0.0, 0.0, 0.0, tangent=False)[0]
    for k in range(1, steps + 1):
        q = static_equilibrium(model, t, q, tolerance, max_iterations, rest=(1.0 - k / steps) * start)
        q = model.accept(State(t, q, z.copy(), z.copy(), z.copy())).q
        if progress is not None:
            progress(k, steps)
    return q
