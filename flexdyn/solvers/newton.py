"""Newton's method on one time step, shared by every time integrator.

A stepper (:func:`flexdyn.solvers.integrator.newton_step`, :func:`flexdyn.solvers.avf.avf_step`)
writes its step as ``R(a) = 0`` for one unknown vector ``a`` with the state
affine in ``a``, and hands :func:`solve` a function ``evaluate(a, tangent) ->
(r, J)`` returning the residual and ``dR/da``.  :func:`solve` iterates until the
correction falls below the tolerance with a contraction rate of at most 1/2 (then
the remaining error is below the last correction), optionally with a backtracking
line search on the residual's max-norm, and raises :class:`NewtonFailure` with the
residual history otherwise.

The convergence test is on scaled coordinates, so that one tolerance means the same
on every model.  The correction of an iteration is

    lam scale max_i |da_i| / s_i        (m)

with ``scale`` the change of the coordinates per unit of ``a`` (``beta' = h^2 beta
(1 - alpha_f)/(1 - alpha_m)`` for generalized-alpha, ``h^2/2`` for the AVF step),
``lam`` the line search's step, and ``s_i`` the model's coordinate scale
(:attr:`flexdyn.models.protocol.Model.coordinate_scales`): the change of coordinate ``i``
that counts as 1 m.  A displacement has ``s = 1`` (so a pure-displacement model is
tested on its largest displacement correction in metres, as always); an angle
``1/reach`` (the rotation that moves the body's farthest point by 1 m); a multiplier the
force whose acceleration moves the coordinates by one unit.  The stepper passes
``weights = 1/s`` (:func:`weights`; None when every scale is 1).
"""

import math
from dataclasses import dataclass

import numpy as np

from .linear import choose

__all__ = ["State", "Tangent", "NewtonFailure", "solve", "weights", "BACKTRACKS", "ARMIJO"]

BACKTRACKS = 6  #: halvings of a Newton correction the line search tries
ARMIJO = 1e-4  #: sufficient decrease: accept ``lam`` when |r(a - lam da)| <= (1 - ARMIJO lam) |r(a)|


@dataclass
class State:
    """Time, coordinates, velocities, accelerations and the auxiliary acceleration ``x``."""

    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    x: np.ndarray


class NewtonFailure(Exception):
    """Newton did not converge on one step; carries the time, the step and the residual max-norms."""

    def __init__(self, t, h, residuals, reason):
        self.t, self.h, self.residuals, self.reason = t, h, list(residuals), reason
        history = ", ".join(f"{r:.3e}" for r in self.residuals)
        super().__init__(f"Newton {reason} at t = {t:.6g} s (step {h:.3g} s); residual norms: {history}")


class Tangent:
    """The iteration matrix of Newton's method, optionally factorized once and reused.

    With ``reuse`` the factorization is kept across iterations and steps (a
    modified Newton method) and renewed when the step changes, when the
    corrections contract by less than ``REFRESH_RATE`` per iteration, or when
    they grow; a sparse tangent of a few thousand unknowns costs ten times more
    to factorize than to assemble a residual.  Without it every iteration
    solves with a fresh tangent (Newton's method proper).

    ``linear`` (a :class:`flexdyn.solvers.linear.LinearSolver`) solves with the
    tangents; default: :func:`flexdyn.solvers.linear.choose` on the first one.
    ``factorizations`` counts the fresh tangents handed to it.
    """

    REFRESH_RATE = 0.25

    def __init__(self, reuse=False, linear=None):
        self.reuse = reuse
        self.linear = linear
        self.kept = False
        self.key = None
        self.factorizations = 0

    def needs_refresh(self, key):
        """Whether ``key`` (the step's coefficients) needs another iteration matrix than the kept one.

        Keys equal to round-off count as equal: the steps of a fixed grid, ``t0 + k h - t``,
        differ in their last bits, and each difference cost a factorization.
        """
        return not self.reuse or not self.kept or not _same_key(self.key, key)

    def solve(self, J, r, key):
        """Solve with ``J`` (just evaluated; None to use the kept factors)."""
        if J is None:
            return self.linear.solve(r)
        self.factorizations += 1
        self.linear = self.linear or choose(J)
        self.kept = False  # until the factorization has succeeded
        self.linear.factorize(J)
        self.kept, self.key = self.reuse, key
        return self.linear.solve(r)

    def invalidate(self):
        """The next iteration takes a fresh tangent."""
        self.kept = False

    def restart(self):
        """After a failed step: a fresh tangent, and nothing kept by the solver either."""
        self.invalidate()
        if self.linear is not None:
            self.linear.refresh()


def weights(scales):
    """``1 / scales`` for the convergence test, or None when every scale is 1 (the plain test)."""
    scales = np.asarray(scales, dtype=float)
    return None if np.all(scales == 1.0) else 1.0 / scales
def _same_key(a, b):
    """Tuples equal, their floats to a relative 1e-9."""
    return len(a) == len(b) and all(
        x == y or isinstance(x, float) and isinstance(y, float) and math.isclose(x, y, rel_tol=1e-9)
        for x, y in zip(a, b))


def _norm(r):
    return float(np.abs(r).max())  # max-norm: cannot overflow, nan/inf propagate


def _backtrack(evaluate, a, da, norm):
    """Largest ``lam`` in 1, 1/2, ... 2^-BACKTRACKS with sufficient decrease of the residual.

    Returns ``(lam, (r, J))`` at ``a - lam da``; when none decreases enough, the
    trial with the smallest finite residual (the full step if none is finite).
    """
    best = None
    lam = 1.0
    for _ in range(BACKTRACKS + 1):
        trial = evaluate(a - lam * da, False)
        value = _norm(trial[0])
        if value <= (1.0 - ARMIJO * lam) * norm:
            return lam, trial
        if math.isfinite(value) and (best is None or value < best[0]):
            best = (value, lam, trial)
        lam *= 0.5
    if best is None:
        return 1.0, None
    return best[1], best[2]


def solve(evaluate, a, scale, key, t, h, tolerance=1e-10, max_iterations=10, tangent=None, fresh=False,
          line_search=False, weights=None):
    """Solve ``R(a) = 0`` for one step; return ``(a, iterations)``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(a, tangent) -> (r, J)``; ``J`` = dR/da, or None when
        ``tangent`` is False and the model does not return it anyway.
    a : array
        Start (modified in place and returned).
    scale : float
        Change of the coordinates per unit of ``a``: the tolerance is on ``scale max|weights da|``.
    key : hashable
        Identifies the iteration matrix (a kept factorization is reused while it matches).
    t, h : float
        End time and length of the step, for messages.
    tangent : Tangent, optional
        Decides whether factorizations are reused; default: a fresh tangent each iteration.
    fresh : bool
        Fresh tangents even when ``tangent`` could reuse one.
    line_search : bool
        Backtrack each correction until the residual max-norm decreases (:func:`_backtrack`).
    weights : (n,) array, optional
        ``1 / coordinate scale`` per unknown (:func:`weights`); default: all 1 (displacements in m).

    Raises
    ------
    NewtonFailure
        When the corrections do not fall below ``tolerance`` within
        ``max_iterations``, or a residual or correction is not finite.
    """
    tangent = tangent or Tangent()
    with np.errstate(over="ignore", invalid="ignore"):  # a diverging iterate is reported, not warned about
        return _iterate(evaluate, a, scale, key, t, h, tolerance, max_iterations, tangent, fresh, line_search,
                        weights)


def _iterate(evaluate, a, scale, key, t, h, tolerance, max_iterations, tangent, fresh, line_search, weights):
    """The loop of :func:`solve`."""
    residuals, previous = [], None
    refresh = fresh or tangent.needs_refresh(key)
    r, J = evaluate(a, refresh)
    for iteration in range(1, max_iterations + 1):
        residuals.append(_norm(r))
        if not math.isfinite(residuals[-1]):
            raise NewtonFailure(t, h, residuals, "met a non-finite residual")
        try:
            da = tangent.solve(J if refresh else None, r, key)
        except np.linalg.LinAlgError as exc:
            raise NewtonFailure(t, h, residuals, f"met a singular tangent ({exc})") from exc
        lam, trial = _backtrack(evaluate, a, da, residuals[-1]) if line_search else (1.0, None)
        a -= lam * da
        scaled = da if weights is None else weights * da
        correction = lam * scale * float(np.abs(scaled).max())  # the largest scaled correction (m)
        if not math.isfinite(correction):
            raise NewtonFailure(t, h, residuals, "met a non-finite correction")
        rate = correction / previous if previous else 0.0
        if correction <= tolerance and rate <= 0.5:  # with rate <= 1/2 the error is below the correction
            return a, iteration
        if not refresh and rate > Tangent.REFRESH_RATE:
            tangent.invalidate()
        previous = correction
        refresh = fresh or tangent.needs_refresh(key)
        if trial is not None and (trial[1] is not None or not refresh):
            r, J = trial
        else:
            r, J = evaluate(a, refresh)
    raise NewtonFailure(t, h, residuals, f"did not converge in {max_iterations} iterations")
