"""Newton's method on one time step, shared by every time integrator.

A stepper (:func:`flexdyn.solvers.integrator.newton_step`, :func:`flexdyn.solvers.avf.avf_step`)
writes its step as ``R(a) = 0`` for one unknown vector ``a`` with the state
affine in ``a``, and hands :func:`solve` a function ``evaluate(a, tangent) ->
(r, J)`` returning the residual and ``dR/da``.  :func:`solve` iterates until the
error left is bounded by the tolerance (:func:`stop`), optionally with a
backtracking line search on the residual's max-norm, and raises
:class:`NewtonFailure` with the residual history otherwise.

The convergence test is on scaled coordinates, so that one tolerance means the same
on every model.  The correction of an iteration is

    c = scale max_i |da_i| / s_i        (m)

with ``da`` the full Newton correction (a line search's damped step ``lam da`` is
not what is measured), ``scale`` the change of the coordinates per unit of ``a``
(``beta' = h^2 beta (1 - alpha_f)/(1 - alpha_m)`` for generalized-alpha, ``h^2/2``
for the AVF step) and ``s_i`` the model's coordinate scale
(:attr:`flexdyn.models.protocol.Model.coordinate_scales`): the change of coordinate ``i``
that counts as 1 m.  A displacement has ``s = 1`` (so a pure-displacement model is
tested on its largest displacement correction in metres); an angle ``1/reach`` (the
rotation that moves the body's farthest point by 1 m); a multiplier the force whose
acceleration moves the coordinates by one unit.  The stepper passes ``weights = 1/s``
(:func:`weights`; None when every scale is 1).

**The stop** (:func:`stop`, the one rule of both this loop and the compiled one,
:mod:`flexdyn.solvers.compiled`).  An iteration ``a <- a - P^-1 R(a)`` whose
corrections contract by at most ``rho`` an iteration leaves, after a correction
``c``, an error of at most the rest of the geometric series,

    |a - a*| <= c rho / (1 - rho),                                     (1)

in the scaled max-norm.  A step stops when ``c max(1, rho/(1 - rho)) <= tol``,
``tol`` the scene's ``integrator.tolerance`` (m): the error left and the last
correction are both below it.  ``rho`` must be a measured upper bound of the
contraction:

- a rate comes from two corrections, ``c_k / c_{k-1}``: a step's first correction
  never stops it, however small (its rate is unknown);
- with kept factors (modified Newton: linear convergence, at a rate that can be
  anything below 1) ``rho`` is the largest ratio of corrections made with these
  factors, not the last one: directions that contract at 0.01 and 0.9 show 0.01
  while the fast one dominates the corrections.  The factors carry their largest
  ratio and their count from step to step (:attr:`Tangent.history`; a
  factorization starts them afresh, the correction before it not counted).  Taken
  in an earlier step, they need two ratios (the first of a step can be the fast
  direction's alone); taken in this one (the chord iterations after a fresh
  tangent), one, for their contraction is then that of the step's own
  nonlinearity, proportional to the step's correction;
- with a fresh tangent every iteration (Newton's method) ``rho`` is the last ratio:
  the ratios of a quadratically converging iteration fall, and the first ones,
  before the iterate enters Newton's basin, can exceed 1;
- a line search that found no decrease is never converged.

The bound is as good as the tangent: a model whose tangent is wrong in a direction
that the step's first two corrections do not excite can still stop early.
"""

import math
import time
from dataclasses import dataclass

import numpy as np

from .linear import choose

__all__ = ["State", "Tangent", "PricedTangent", "Work", "NewtonFailure", "solve", "stop", "ratio", "weights",
           "BACKTRACKS", "ARMIJO"]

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


@dataclass
class Work:
    """Model evaluations of a run's Newton iterations: counts and wall times (s).

    ``residuals`` counts the evaluations without a tangent, ``tangents`` those with one;
    with the linear solver's :class:`flexdyn.solvers.linear.Statistics` they give the cost
    model ``residuals x residual + tangents x tangent + solves x solve + factorizations x
    factorization`` of a run, plus ``turn_s`` with co-rotated kept factors.
    """

    residuals: int = 0
    tangents: int = 0
    residual_s: float = 0.0
    tangent_s: float = 0.0
    turns: int = 0  #: solves on kept factors in co-rotated frames (:mod:`flexdyn.solvers.corotation`)
    turn_s: float = 0.0  #: their frames and turns, the solves themselves not included


class Tangent:
    """The iteration matrix of Newton's method, optionally factorized once and reused.

    With ``reuse`` the factorization is kept across iterations and steps (a
    modified Newton method) and renewed when the step changes, or when the
    corrections contract by less than ``REFRESH_RATE`` per iteration or grow: the
    fixed rule, which the compiled loop (:mod:`flexdyn.solvers.compiled`) repeats
    step for step.  :class:`PricedTangent` renews by the run's measured costs
    instead.  Without ``reuse`` every iteration solves with a fresh tangent
    (Newton's method proper).

    A step stops by :func:`stop`; :attr:`history` holds, for kept factors, the largest
    ratio of successive corrections measured with them and the number of ratios (reset
    by each factorization), which the next step's stop leans on.

    ``linear`` (a :class:`flexdyn.solvers.linear.LinearSolver`) solves with the
    tangents; default: :func:`flexdyn.solvers.linear.choose` on the first one.
    ``factorizations`` counts the fresh tangents handed to it, ``work`` (:class:`Work`)
    the model evaluations.
    """

    REFRESH_RATE = 0.25
    #: Whether :meth:`solve` wants the coordinates ``q`` of the iterate (:mod:`flexdyn.solvers.corotation`).
    wants_coordinates = False

    def __init__(self, reuse=False, linear=None):
        self.reuse = reuse
        self.linear = linear
        self.kept = False
        self.key = None
        self.factorizations = 0
        self.work = Work()
        self.history = (0.0, 0)  #: the kept factors' (largest ratio, number of ratios) of earlier steps

    def evaluate(self, evaluate, a, tangent):
        """``evaluate(a, tangent)``, counted and timed in :attr:`work`."""
        start = time.perf_counter()
        out = evaluate(a, tangent)
        elapsed = time.perf_counter() - start
        if tangent:
            self.work.tangents += 1
            self.work.tangent_s += elapsed
        else:
            self.work.residuals += 1
            self.work.residual_s += elapsed
        return out

    def worth_refreshing(self, correction, rate, tolerance, done, left):
        """Whether to take a fresh tangent after ``done`` kept iterations (``left`` allowed): the fixed rule."""
        return rate > self.REFRESH_RATE

    def lived(self, iterations, fresh):
        """A finished step's ``iterations`` with the factorization in use (the fixed rule keeps none)."""

    def needs_refresh(self, key):
        """Whether ``key`` (the step's coefficients) needs another iteration matrix than the kept one.

        Keys equal to round-off count as equal: the steps of a fixed grid, ``t0 + k h - t``,
        differ in their last bits, and each difference cost a factorization.
        """
        return not self.reuse or not self.kept or not _same_key(self.key, key)

    def solve(self, J, r, key, q=None):
        """Solve with ``J`` (just evaluated; None to use the kept factors); ``q``, the iterate's
        coordinates, serves subclasses that :attr:`wants_coordinates`."""
        if J is None:
            return self.linear.solve(r)
        self.factorizations += 1
        self.linear = self.linear or choose(J)
        self.kept, self.history = False, (0.0, 0)  # until the factorization has succeeded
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


class PricedTangent(Tangent):
    """A kept factorization renewed when a fresh one is cheaper, by the run's own measured costs.

    For large sparse tangents, where a refresh (a tangent and a factorization) costs tens
    of iterations (a residual and a solve): at 162k unknowns about 39.

    - **Stopping**: :func:`stop`, as every tangent.
    - **Refreshing** (:meth:`worth_refreshing`): when the corrections grow, when the rate
      predicts more iterations than are left, or by the classical replacement rule for a
      cost that grows with age.

    The costs are wall times, so two runs of one scene may refresh at other steps; each
    step is still solved to the tolerance.
    """

    def __init__(self, reuse=False, linear=None):
        super().__init__(reuse, linear)
        self._life = [0, 0.0]  # the kept factorization's steps and its cost so far, in iterations

    def refresh_cost(self):
        """A refresh (tangent instead of residual, plus a factorization) in iterations (residual plus solve).

        From the run's own timings; None until a residual, a tangent, a factorization and a
        solve have been timed.
        """
        w, stats = self.work, getattr(self.linear, "stats", None)
        if not (w.residuals and w.tangents and stats and stats.factorizations and stats.solves):
            return None
        residual = w.residual_s / w.residuals
        iteration = residual + stats.solve_s / stats.solves
        return (w.tangent_s / w.tangents - residual + stats.factorize_s / stats.factorizations) / iteration

    def worth_refreshing(self, correction, rate, tolerance, done, left):
        """Whether to take a fresh tangent now, after ``done`` kept iterations of this step.

        The corrections grow (``rate >= 1``), or the kept factorization would need more
        than the ``left`` iterations allowed: ``n`` iterations at ``rate`` bring the bound
        ``correction rate^n max(1, rate/(1 - rate))`` below ``tolerance``.  Otherwise the
        classical replacement rule for a cost that grows with age: renew when this step's
        cost with the kept factorization, ``done + n`` iterations, exceeds the mean cost of a
        step over the factorization's life so far (its refresh included), in units of an
        iteration (:meth:`refresh_cost`).  Until the costs are known, the fixed rule.
        """
        if rate >= 1.0:
            return True
        if rate <= 0.0:
            return False
        n = max(1, math.ceil(math.log(tolerance / (correction * max(1.0, rate / (1.0 - rate)))) / math.log(rate)))
        if n > left:
            return True
        cost = self.refresh_cost()
        if cost is None:
            return rate > self.REFRESH_RATE
        steps, spent = self._life
        return steps > 0 and done + n > (cost + spent) / steps

    def lived(self, iterations, fresh):
        """Book a finished step's ``iterations`` with the factorization in use (``fresh``: taken in this step)."""
        if fresh:
            self._life = [0, 0.0]
        self._life[0] += 1
        self._life[1] += iterations


def weights(scales):
    """``1 / scales`` for the convergence test, or None when every scale is 1 (the plain test)."""
    scales = np.asarray(scales, dtype=float)
    return None if np.all(scales == 1.0) else 1.0 / scales


def ratio(previous, correction):
    """The contraction ``correction / previous`` of two successive corrections (``previous`` >= 0);
    0 when both are zero (nothing left), infinite when a correction follows a zero one."""
    if previous > 0.0:
        return correction / previous
    return 0.0 if correction == 0.0 else math.inf


def stop(correction, rate, step_ratios, ratios, own, tolerance):
    """Whether a step stops after ``correction``: the bound (1) of the module docstring.

    Parameters
    ----------
    correction : float
        The last full correction ``c`` (m, scaled).
    rate : float
        ``rho`` (:func:`ratio`): with kept factors the largest ratio of successive corrections made
        with them, in this step and the earlier ones they served; with Newton's method the last.
    step_ratios, ratios : int
        The ratios measured in this step, and with the factors in use in all.
    own : bool
        The factors were taken in this step (Newton's method, or chord iterations after a fresh
        tangent): one ratio suffices; factors kept from earlier steps need two.
    tolerance : float
        Bound on the error left (m, scaled).

    A pure function of the corrections' history, compiled by :mod:`flexdyn.solvers.compiled`
    for its loop: both loops stop by this one rule.
    """
    needed = 1 if own else 2
    return (step_ratios >= 1 and ratios >= needed and rate < 1.0
            and correction * max(1.0, rate / (1.0 - rate)) <= tolerance)


def _same_key(a, b):
    """Tuples equal, their floats to a relative 1e-9."""
    return len(a) == len(b) and all(
        x == y or isinstance(x, float) and isinstance(y, float) and math.isclose(x, y, rel_tol=1e-9)
        for x, y in zip(a, b))


def _norm(r):
    return float(np.abs(r).max())  # max-norm: cannot overflow, nan/inf propagate


def _backtrack(evaluate, a, da, norm):
    """Largest ``lam`` in 1, 1/2, ... 2^-BACKTRACKS with sufficient decrease of the residual.

    Returns ``(lam, (r, J), decreased)`` at ``a - lam da``; when none decreases enough, the
    trial with the smallest finite residual (the full step if none is finite) and ``decreased``
    False: such a step is never converged.
    """
    best = None
    lam = 1.0
    for _ in range(BACKTRACKS + 1):
        trial = evaluate(a - lam * da, False)
        value = _norm(trial[0])
        if value <= (1.0 - ARMIJO * lam) * norm:
            return lam, trial, True
        if math.isfinite(value) and (best is None or value < best[0]):
            best = (value, lam, trial)
        lam *= 0.5
    if best is None:
        return 1.0, None, False
    return best[1], best[2], False


def solve(evaluate, a, scale, key, t, h, tolerance=1e-10, max_iterations=10, tangent=None, fresh=False,
          line_search=False, weights=None, coordinates=None):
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
    coordinates : callable, optional
        ``coordinates(a) -> q``, the model's coordinates at ``a``, for a ``tangent`` that
        :attr:`Tangent.wants_coordinates`.

    Raises
    ------
    NewtonFailure
        When the corrections do not fall below ``tolerance`` within
        ``max_iterations``, or a residual or correction is not finite.
    """
    tangent = tangent or Tangent()
    with np.errstate(over="ignore", invalid="ignore"):  # a diverging iterate is reported, not warned about
        return _iterate(evaluate, a, scale, key, t, h, tolerance, max_iterations, tangent, fresh, line_search,
                        weights, coordinates if tangent.wants_coordinates else None)


def _iterate(evaluate, a, scale, key, t, h, tolerance, max_iterations, tangent, fresh, line_search, weights,
             coordinates):
    """The loop of :func:`solve`: the stop is :func:`stop`."""
    residuals, previous = [], None
    proper = fresh or not tangent.reuse  # Newton's method: a fresh tangent every iteration
    refresh = fresh or tangent.needs_refresh(key)
    since = 1 if refresh else None  # the iteration that took the factorization in use, if this step did
    rate, ratios = (0.0, 0) if refresh else tangent.history  # the stop's history of the factors in use
    step_ratios = 0
    r, J = tangent.evaluate(evaluate, a, refresh)
    for iteration in range(1, max_iterations + 1):
        residuals.append(_norm(r))
        if not math.isfinite(residuals[-1]):
            raise NewtonFailure(t, h, residuals, "met a non-finite residual")
        try:
            da = tangent.solve(J if refresh else None, r, key, None if coordinates is None else coordinates(a))
        except np.linalg.LinAlgError as exc:
            raise NewtonFailure(t, h, residuals, f"met a singular tangent ({exc})") from exc
        if refresh and not proper:  # new kept factors: their history starts with their own corrections
            rate, ratios, step_ratios, previous = 0.0, 0, 0, None
        lam, trial, decreased = _backtrack(lambda x, want: tangent.evaluate(evaluate, x, want), a, da,
                                           residuals[-1]) if line_search else (1.0, None, True)
        a -= lam * da
        scaled = da if weights is None else weights * da
        correction = scale * float(np.abs(scaled).max())  # the largest scaled full correction (m)
        if not math.isfinite(correction):
            raise NewtonFailure(t, h, residuals, "met a non-finite correction")
        last = None if previous is None else ratio(previous, correction)
        if last is not None:
            rate, ratios, step_ratios = last if proper else max(rate, last), ratios + 1, step_ratios + 1
        if decreased and stop(correction, rate, step_ratios, ratios, since is not None, tolerance):
            if tangent.reuse:
                tangent.history = (rate, ratios)
            tangent.lived(iteration if since is None else iteration - since + 1, since is not None)
            return a, iteration
        if not refresh and last is not None and tangent.worth_refreshing(correction, last, tolerance, iteration,
                                                                         max_iterations - iteration - 1):
            tangent.invalidate()
        previous = correction
        refresh = fresh or tangent.needs_refresh(key)
        since = iteration + 1 if refresh else since
        if trial is not None and (trial[1] is not None or not refresh):
            r, J = trial
        else:
            r, J = tangent.evaluate(evaluate, a, refresh)
    raise NewtonFailure(t, h, residuals, f"did not converge in {max_iterations} iterations")
