"""Implicit Newmark-family time integration with Newton iterations.

One scheme covers Newmark, HHT-alpha and generalized-alpha: the
generalized-alpha method in the form of Arnold & Bruls (2007), in which the
equations of motion hold at the end of each step,

    R(t_{n+1}, q_{n+1}, v_{n+1}, a_{n+1}) = 0,

and an auxiliary acceleration ``x`` carries the alpha-weighting,

    (1 - alpha_m) x_{n+1} + alpha_m x_n = (1 - alpha_f) a_{n+1} + alpha_f a_n
    q_{n+1} = q_n + h v_n + h^2 ((1/2 - beta) x_n + beta x_{n+1})
    v_{n+1} = v_n + h ((1 - gamma) x_n + gamma x_{n+1}).

On linear problems it is identical to Chung & Hulbert (1993); it is second-order
accurate when ``gamma = 1/2 + alpha_f - alpha_m``.  Constants:

* Newmark: ``alpha_m = alpha_f = 0``; ``beta = 1/4, gamma = 1/2`` is the
  trapezoidal rule (average acceleration): unconditionally stable on linear
  problems, no numerical damping (spectral radius 1 at all ``h omega``).
* HHT-alpha (Hilber, Hughes & Taylor 1977): ``alpha_m = 0``, ``alpha_f =
  alpha`` in ``[0, 1/3]``, ``gamma = 1/2 + alpha``, ``beta = (1 + alpha)^2 / 4``;
  spectral radius at infinity ``(1 - alpha) / (1 + alpha)``.
* Generalized-alpha (Chung & Hulbert 1993) from the spectral radius at
  infinity ``rho`` in ``[0, 1]``: ``alpha_m = (2 rho - 1)/(rho + 1)``,
  ``alpha_f = rho/(rho + 1)``, ``gamma = 1/2 + alpha_f - alpha_m``,
  ``beta = (gamma + 1/2)^2 / 4``; least low-frequency damping for that ``rho``.

Newton solves for ``a_{n+1}`` with the tangent
``dR/dq beta' + dR/dv gamma' + dR/da``, ``beta' = h^2 beta (1 - alpha_f)/(1 -
alpha_m)``, ``gamma' = h gamma (1 - alpha_f)/(1 - alpha_m)``; it stops when the
displacement correction ``beta' max|da|`` falls below the tolerance.  A step whose
Newton iterations fail is retried as two half steps, recursively.

The integrator sees only the model interface: ``evaluate(t, q, v, a, cq, cv, ca,
tangent=True)`` returning the residual and the combined tangent ``cq dR/dq + cv
dR/dv + ca dR/da`` (dense or scipy sparse); with ``tangent=False`` a model may
return None for the tangent (the integrator then reuses a kept factorization).
"""

import math
from dataclasses import dataclass, field

import numpy as np
from .errors import SolverError
from .linalg import factorize, solve

__all__ = ["Scheme", "State", "StepStats", "Tangent", "NewtonFailure", "initial_acceleration", "newton_step", "integrate"]


@dataclass(frozen=True)
class Scheme:
    """Constants of a generalized-alpha scheme (see the module docstring)."""

    name: str
    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float

    @classmethod
    def newmark(cls, beta=0.25, gamma=0.5):
        """Newmark's method; the default is the trapezoidal rule."""
        return cls("newmark", 0.0, 0.0, float(beta), float(gamma))

    @classmethod
    def hht(cls, alpha=0.05):
        """HHT-alpha with ``alpha`` in [0, 1/3]."""
        if not 0.0 <= alpha <= 1.0 / 3.0:
            raise ValueError(f"HHT alpha must lie in [0, 1/3], got {alpha}")
        return cls("hht", 0.0, float(alpha), (1.0 + alpha) ** 2 / 4.0, 0.5 + alpha)

    @classmethod
    def generalized_alpha(cls, rho_inf=0.9):
        """Chung-Hulbert generalized-alpha with spectral radius ``rho_inf`` at infinity."""
        if not 0.0 <= rho_inf <= 1.0:
            raise ValueError(f"rho_inf must lie in [0, 1], got {rho_inf}")
        am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
        af = rho_inf / (rho_inf + 1.0)
        gamma = 0.5 + af - am
        return cls("generalized-alpha", am, af, (gamma + 0.5) ** 2 / 4.0, gamma)

    @classmethod
    def from_scene(cls, integrator):
        """The scheme of a scene's ``[integrator]`` table."""
        if integrator.kind == "newmark":
            return cls.newmark(integrator.beta, integrator.gamma)
        if integrator.kind == "hht":
            return cls.hht(integrator.alpha)
        return cls.generalized_alpha(integrator.rho_inf)

    def describe(self):
        return {"name": self.name, "alpha_m": self.alpha_m, "alpha_f": self.alpha_f,
                "beta": self.beta, "gamma": self.gamma}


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


def initial_acceleration(model, t, q, v):
    """Consistent accelerations: the residual is linear in ``a``, so one solve gives R = 0."""
    r, J = model.evaluate(t, q, v, np.zeros_like(q), 0.0, 0.0, 1.0)
    try:
        return -solve(J, r)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"the mass matrix is singular at t = {t:g} s: {exc}") from exc


class Tangent:
    """The iteration matrix of Newton's method, optionally factorized once and reused.

    With ``reuse`` the factorization is kept across iterations and steps (a
    modified Newton method) and renewed when the step changes, when the
    corrections contract by less than ``REFRESH_RATE`` per iteration, or when
    they grow; a sparse tangent of a few thousand unknowns costs ten times more
    to factorize than to assemble a residual.  Without it every iteration
    solves with a fresh tangent (Newton's method proper).
    """

    REFRESH_RATE = 0.25

    def __init__(self, reuse=False):
        self.reuse = reuse
        self.factors = None
        self.key = None
        self.factorizations = 0

    def needs_refresh(self, key):
        return not self.reuse or self.factors is None or self.key != key

    def solve(self, J, r, key):
        """Solve with ``J`` (just evaluated; None to use the kept factors)."""
        if J is None:
            return self.factors.solve(r)
        self.factorizations += 1
        if not self.reuse:
            return solve(J, r)
        self.factors, self.key = factorize(J), key
        return self.factors.solve(r)

    def invalidate(self):
        self.factors = None


def newton_step(model, scheme, state, h, tolerance=1e-10, max_iterations=10, tangent=None, fresh=False):
    """Advance ``state`` by one step ``h``.

    ``tangent`` (a :class:`Tangent`) decides whether factorizations are reused;
    by default, or with ``fresh``, each iteration uses a fresh tangent.

    Returns
    -------
    (State, int)
        The new state and the number of Newton iterations.

    Raises
    ------
    NewtonFailure
        When the corrections do not fall below ``tolerance`` within
        ``max_iterations`` or a residual is not finite.
    """
    am, af, beta, gamma = scheme.alpha_m, scheme.alpha_f, scheme.beta, scheme.gamma
    ratio = (1.0 - af) / (1.0 - am)
    cq, cv = h * h * beta * ratio, h * gamma * ratio
    t = state.t + h
    q_pred = state.q + h * state.v + (h * h * (0.5 - beta)) * state.x
    v_pred = state.v + (h * (1.0 - gamma)) * state.x
    x_shift = (af * state.a - am * state.x) / (1.0 - am)
    # q and v as affine functions of the unknown a: q = q0 + cq a, v = v0 + cv a
    q0 = q_pred + (h * h * beta) * x_shift
    v0 = v_pred + (h * gamma) * x_shift
    a = state.a.copy()
    tangent = tangent or Tangent()
    key = (cq, cv)
    residuals, previous = [], None
    for iteration in range(1, max_iterations + 1):
        refresh = fresh or tangent.needs_refresh(key)
        r, J = model.evaluate(t, q0 + cq * a, v0 + cv * a, a, cq, cv, 1.0, tangent=refresh)
        residuals.append(float(np.abs(r).max()))  # max-norm: cannot overflow, nan/inf propagate
        if not math.isfinite(residuals[-1]):
            raise NewtonFailure(t, h, residuals, "met a non-finite residual")
        try:
            da = tangent.solve(J if refresh else None, r, key)
        except np.linalg.LinAlgError as exc:
            raise NewtonFailure(t, h, residuals, f"met a singular tangent ({exc})") from exc
        a -= da
        correction = cq * float(np.abs(da).max())  # the largest displacement correction
        if not math.isfinite(correction):
            raise NewtonFailure(t, h, residuals, "met a non-finite correction")
        rate = correction / previous if previous else 0.0
        if correction <= tolerance and rate <= 0.5:  # with rate <= 1/2 the error is below the correction
            return State(t, q0 + cq * a, v0 + cv * a, a, ratio * a + x_shift), iteration
        if not refresh and rate > Tangent.REFRESH_RATE:
            tangent.invalidate()
        previous = correction
    raise NewtonFailure(t, h, residuals, f"did not converge in {max_iterations} iterations")


@dataclass
class StepStats:
    """Counters of an integration, updated as it goes."""

    steps: int = 0
    newton_iterations: int = 0
    step_reductions: int = 0
    factorizations: int = 0
    failures: list = field(default_factory=list)


def integrate(model, scheme, q0, v0, t0, t_end, h, tolerance=1e-10, max_iterations=10,
              max_reductions=6, stats=None, reuse_tangent=None):
    """Integrate from ``t0`` to ``t_end`` with nominal step ``h``; yield the state after each.

    The nominal grid is ``t0 + k h`` with the last step shortened to end at
    ``t_end``.  A step whose Newton iterations fail is split in halves, at most
    ``max_reductions`` times nested; then :class:`flexdyn.errors.SolverError`
    is raised with the time, the step and the residual history.

    ``reuse_tangent`` keeps factorizations across iterations and steps (see
    :class:`Tangent`); default: when the model's tangent is sparse.

    A model that defines ``accept(state)`` sees every accepted (sub)step and
    returns the state to continue from: a model on a Lie group moves its
    reference attitude by the step's rotation increment and zeroes that
    increment there (see :mod:`flexdyn.rigid`).
    """
    stats = stats if stats is not None else StepStats()
    a0 = initial_acceleration(model, t0, q0, v0)
    if reuse_tangent is None:
        reuse_tangent = not isinstance(model.evaluate(t0, q0, v0, a0, 0.0, 0.0, 1.0)[1], np.ndarray)
    tangent = Tangent(reuse_tangent)
    accept = getattr(model, "accept", lambda state: state)
    state = State(t0, np.array(q0, float), np.array(v0, float), a0, a0.copy())
    n = max(0, math.ceil((t_end - t0) / h - 1e-9))

    def attempt(state, step):
        """One step; when a kept factorization fails, once more with fresh tangents."""
        try:
            return newton_step(model, scheme, state, step, tolerance, max_iterations, tangent)
        except NewtonFailure as failure:
            tangent.invalidate()
            if not tangent.reuse:
                raise
            stats.failures.append(f"{failure} (kept tangent; retried with fresh ones)")
            return newton_step(model, scheme, state, step, tolerance, max_iterations, tangent, fresh=True)

    def advance(state, step, depth):
        try:
            new, iterations = attempt(state, step)
        except NewtonFailure as failure:
            stats.failures.append(str(failure))
            if depth >= max_reductions:
                raise SolverError(
                    f"{failure}; gave up after {depth} step halvings (smallest step {step:.3g} s)"
                ) from failure
            stats.step_reductions += 1
            half = advance(state, step / 2, depth + 1)
            return advance(half, step / 2, depth + 1)
        stats.newton_iterations += iterations
        stats.factorizations = tangent.factorizations
        return accept(new)

    for k in range(1, n + 1):
        t_next = min(t0 + k * h, t_end)
        state = advance(state, t_next - state.t, 0)
        state.t = t_next
        stats.steps += 1
        yield state
