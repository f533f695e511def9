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
error left, bounded from the scaled corrections ``beta' max|da_i / s_i|`` and their measured
contraction, falls below the tolerance (``s_i`` the model's coordinate scales, 1 m for a
displacement: :func:`flexdyn.solvers.newton.stop`).  A step whose
Newton iterations fail is retried as two half steps, recursively.  The Newton
loop itself (tangent reuse, optional line search) is :func:`flexdyn.solvers.newton.solve`.

Two more options: ``Scheme.energy()``, the average-vector-field step of
:mod:`flexdyn.solvers.avf` that conserves the Jacobi integral at constant spin (it is
the trapezoidal rule on linear problems: spectral radius 1, no damping), and
adaptive steps from a local error estimate (:mod:`flexdyn.solvers.stepcontrol`).

The integrator sees only the model interface (:class:`flexdyn.models.protocol.Model`):
``evaluate(t, q, v, a, cq, cv, ca, tangent=True)`` returning the residual and the
combined tangent ``cq dR/dq + cv dR/dv + ca dR/da`` (dense or scipy sparse; with
``tangent=False`` a model may return None for it, and the integrator then reuses a
kept factorization), ``coordinate_scales`` and ``accept``.
"""

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from . import newton
from ..errors import SolverError
from .corotation import CorotatedTangent
from .linear import factorize, make
from .newton import NewtonFailure, PricedTangent, State, Tangent
from .stepcontrol import StepController

__all__ = ["Scheme", "State", "StepStats", "Tangent", "NewtonFailure", "initial_acceleration", "newton_step",
           "Advance", "integrate"]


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
    def energy(cls):
        """The energy-conserving average-vector-field scheme of :mod:`flexdyn.solvers.avf`.

        Its constants are the trapezoidal rule's, which it equals on linear
        problems: ``beta`` enters the local error estimate of adaptive steps.
        """
        return cls("energy", 0.0, 0.0, 0.25, 0.5)

    @classmethod
    def from_scene(cls, integrator):
        """The scheme of a scene's ``[integrator]`` table."""
        if integrator.kind == "energy":
            return cls.energy()
        if integrator.kind == "newmark":
            return cls.newmark(integrator.beta, integrator.gamma)
        if integrator.kind == "hht":
            return cls.hht(integrator.alpha)
        return cls.generalized_alpha(integrator.rho_inf)

    def stepper(self):
        """The one-step function: :func:`newton_step`, or :func:`flexdyn.solvers.avf.avf_step` for ``energy``."""
        if self.name == "energy":
            from .avf import avf_step

            return avf_step
        return newton_step

    def describe(self):
        return {"name": self.name, "alpha_m": self.alpha_m, "alpha_f": self.alpha_f,
                "beta": self.beta, "gamma": self.gamma}


def initial_acceleration(model, t, q, v, linear=None):
    """Consistent accelerations: the residual is linear in ``a``, so one solve gives R = 0.

    ``linear``: the :class:`flexdyn.solvers.linear.LinearSolver` to solve with;
    default :func:`flexdyn.solvers.linear.choose`'s.
    """
    r, M = model.evaluate(t, q, v, np.zeros_like(q), 0.0, 0.0, 1.0)
    return _accelerations(r, M, linear, t)


def _accelerations(r, M, linear, t):
    """``-M^-1 r``: :func:`initial_acceleration` from the evaluated residual and mass matrix.

    A start at rest and unloaded (``r = 0``) needs no factorization, which on a large
    mesh costs as much as a step; a singular ``M`` then shows in the first step's tangent.
    """
    if not np.any(r):
        return np.zeros_like(r)
    try:
        return -factorize(M, linear).solve(r)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"the mass matrix is singular at t = {t:g} s: {exc}") from exc


def newton_step(model, scheme, state, h, tolerance=1e-10, max_iterations=10, tangent=None, fresh=False,
                line_search=False, weights=None):
    """Advance ``state`` by one generalized-alpha step ``h``.

    ``tangent`` (a :class:`Tangent`) decides whether factorizations are reused;
    by default, or with ``fresh``, each iteration uses a fresh tangent;
    ``line_search`` backtracks each Newton correction and ``weights`` scales the convergence
    test (:func:`flexdyn.solvers.newton.solve`, :func:`flexdyn.solvers.newton.weights`).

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

    def evaluate(a, refresh):
        return model.evaluate(t, q0 + cq * a, v0 + cv * a, a, cq, cv, 1.0, tangent=refresh)

    a, iterations = newton.solve(evaluate, state.a.copy(), cq, (cq, cv), t, h, tolerance, max_iterations,
                                 tangent, fresh, line_search, weights, coordinates=lambda a: q0 + cq * a)
    return State(t, q0 + cq * a, v0 + cv * a, a, ratio * a + x_shift), iterations


@dataclass
class StepStats:
    """Counters of an integration, updated as it goes.

    ``work`` holds the model evaluations of the Newton iterations (:class:`flexdyn.solvers.newton.Work`),
    ``linear_solver`` the linear solver's counts and times.  ``step_reductions`` counts both
    the halvings after a Newton failure and, with adaptive stepping, the steps rejected by
    the local error estimate.
    """

    steps: int = 0
    newton_iterations: int = 0
    step_reductions: int = 0
    factorizations: int = 0
    failures: list = field(default_factory=list)
    linear_solver: dict = field(default_factory=dict)
    work: dict = field(default_factory=dict)


class Advance:
    """One step of :func:`integrate` with its failure path: ``advance(state, step)`` returns the new state.

    A step whose Newton iterations fail is split in halves, at most
    ``max_reductions`` times nested; then :class:`flexdyn.errors.SolverError`
    is raised.  ``failure`` (a :class:`NewtonFailure`) says that the step was
    already tried and failed (by the compiled loop of :mod:`flexdyn.solvers.blocks`,
    with the same tangent rule): with kept factorizations it is tried once more with
    fresh tangents, as a first try here would be, else the halving starts at once.
    Counts go to ``stats``.
    """

    def __init__(self, model, scheme, stats, tangent, tolerance=1e-10, max_iterations=10, max_reductions=6,
                 line_search=False):
        self.model, self.scheme, self.stats, self.tangent = model, scheme, stats, tangent
        self.tolerance, self.max_iterations, self.max_reductions = tolerance, max_iterations, max_reductions
        self.line_search = line_search
        self.stepper = scheme.stepper()
        self.weights = newton.weights(model.coordinate_scales)

    def _record_linear_solver(self):
        self.stats.work = asdict(self.tangent.work)
        if self.tangent.linear is not None:
            self.stats.linear_solver = self.tangent.linear.summary()

    def attempt(self, state, step, failed=None):
        """One step; when a kept factorization fails, once more with fresh tangents.  ``failed``: the
        :class:`NewtonFailure` of the first try, made already (by the compiled loop, with the same rule)."""
        options = (self.tolerance, self.max_iterations, self.tangent)
        try:
            if failed is not None:
                raise failed
            return self.stepper(self.model, self.scheme, state, step, *options, line_search=self.line_search,
                                weights=self.weights)
        except NewtonFailure as failure:
            self.tangent.restart()
            if not self.tangent.reuse:
                raise
            self.stats.failures.append(f"{failure} (kept tangent; retried with fresh ones)")
            return self.stepper(self.model, self.scheme, state, step, *options, fresh=True,
                                line_search=self.line_search, weights=self.weights)

    def __call__(self, state, step, depth=0, failure=None):
        try:
            new, iterations = self.attempt(state, step, failure)
        except NewtonFailure as caught:
            failure = caught
        else:
            self.stats.newton_iterations += iterations
            self.stats.factorizations = self.tangent.factorizations
            self._record_linear_solver()
            return self.model.accept(new)
        self.stats.failures.append(str(failure))
        if depth >= self.max_reductions:
            self._record_linear_solver()  # the failed attempts' solves too
            self.stats.factorizations = self.tangent.factorizations  # and their factorizations
            raise SolverError(
                f"{failure}; gave up after {depth} step halvings (smallest step {step:.3g} s)"
            ) from failure
        self.stats.step_reductions += 1
        half = self(state, step / 2, depth + 1)
        return self(half, step / 2, depth + 1)


def integrate(model, scheme, q0, v0, t0, t_end, h, tolerance=1e-10, max_iterations=10,
              max_reductions=6, stats=None, reuse_tangent=None, line_search=False, error_tolerance=None,
              linear=None, corotated=None):
    """Integrate from ``t0`` to ``t_end`` with nominal step ``h``; yield the state after each.

    The nominal grid is ``t0 + k h`` with the last step shortened to end at
    ``t_end``.  A step whose Newton iterations fail is split in halves, at most
    ``max_reductions`` times nested; then :class:`flexdyn.errors.SolverError`
    is raised with the time, the step and the residual history.

    ``reuse_tangent`` keeps factorizations across iterations and steps (see
    :class:`Tangent`); default: when the model's tangent is sparse and the
    linear solver keeps factors (a direct one: modified Newton; GMRES takes a
    fresh tangent every iteration and keeps its preconditioner instead).
    ``linear`` solves with the tangents: a back end's name or a
    :class:`flexdyn.solvers.linear.LinearSolver` (:func:`flexdyn.solvers.linear.make`);
    its statistics land in ``stats.linear_solver``.
    ``corotated`` applies kept sparse factors in the nodes' co-rotated frames
    (:mod:`flexdyn.solvers.corotation`); default: when the model has nodal frames
    (``model.nodal_frames``, the solid).

    The model's ``accept(state)`` sees every accepted (sub)step and returns the
    state to continue from: a model on a Lie group moves its reference attitude
    by the step's rotation increment and zeroes that increment there (see
    :mod:`flexdyn.models.rigid`).  Newton's test is on the model's scaled
    coordinates (``coordinate_scales``, :mod:`flexdyn.solvers.newton`).

    ``line_search`` backtracks Newton corrections.  ``error_tolerance`` (m)
    replaces the fixed grid by adaptive steps that keep the local error estimate
    below it (:class:`flexdyn.solvers.stepcontrol.StepController`), ``h`` the first step.
    """
    stats = stats if stats is not None else StepStats()
    r0, M = model.evaluate(t0, q0, v0, np.zeros_like(q0), 0.0, 0.0, 1.0)
    solver = make(linear, M)
    a0 = _accelerations(r0, M, solver, t0)
    solver.refresh()  # the mass matrix is no preconditioner for a step's tangent
    if reuse_tangent is None:
        reuse_tangent = not isinstance(M, np.ndarray) and solver.reuse_tangents
    state = State(t0, np.array(q0, float), np.array(v0, float), a0, a0.copy())
    priced = reuse_tangent and not isinstance(M, np.ndarray)  # large: a refresh costs tens of iterations
    if priced and corotated is None:
        corotated = model.nodal_frames(q0) is not None
    if priced and corotated:
        tangent = CorotatedTangent(model.nodal_frames, reuse_tangent, solver)
    else:
        tangent = (PricedTangent if priced else Tangent)(reuse_tangent, solver)
    advance = Advance(model, scheme, stats, tangent, tolerance, max_iterations, max_reductions, line_search)
    if error_tolerance is not None:
        yield from StepController(error_tolerance, scheme.beta).run(advance, state, t_end, h, stats)
        return
    n = max(0, math.ceil((t_end - t0) / h - 1e-9))
    for k in range(1, n + 1):
        t_next = min(t0 + k * h, t_end)
        state = advance(state, t_next - state.t)
        state.t = t_next
        stats.steps += 1
        yield state
