"""Time integration in blocks of steps on the compiled loop, with the Python path for failed steps.

:func:`integrate_blocks` is :func:`flexdyn.solvers.integrator.integrate` for
models with a compiled kernel (:mod:`flexdyn.solvers.compiled`): the same
steps on the same grid, the states to round-off, the same counts, but yielded
a block of steps at a time (times and coordinates as arrays) so that the
caller's work per step is numpy's, not Python's.  A step on which Newton
fails goes to :class:`flexdyn.solvers.integrator.Advance` with the compiled
loop's residual history: it is halved there and, when that fails too, worded
there; the loop resumes compiled after it.

:func:`unsupported` says when a run must take the Python path instead.
"""

import math
import time
from dataclasses import dataclass

import numpy as np

from . import compiled
from .integrator import Advance, StepStats, initial_acceleration
from .kernel import keep
from .linalg import _lu_factor as compiled_lu_factor
from .linear import Dense
from .newton import NewtonFailure, State, Tangent

__all__ = ["Block", "unsupported", "integrate_blocks", "linear_solver"]

#: Words of :class:`NewtonFailure` for the statuses of :func:`flexdyn.solvers.compiled.advance`
#: (those of :func:`flexdyn.solvers.newton.solve`).
REASONS = {
    compiled.NON_FINITE_RESIDUAL: "met a non-finite residual",
    compiled.SINGULAR: "met a singular tangent (singular tangent (zero or non-finite pivot))",
    compiled.NON_FINITE_CORRECTION: "met a non-finite correction",
}
FIRST_BLOCK = 256  #: steps of the first compiled call
LARGEST_BLOCK = 1 << 14  #: steps of a compiled call at most (its states are kept)
MOVING_BYTES = 1 << 25  #: the attitudes kept of a compiled call's steps at most (bytes)
BLOCK_S = 0.1  #: wall time a block of steps aims at (s): the caller's progress and output cadence


@dataclass
class Block:
    """Consecutive steps: step numbers ``first, first + 1, ...``, their end times and states.

    ``states[i]`` holds ``q, v, a, x`` (:class:`flexdyn.solvers.newton.State`) after step ``first + i``;
    ``iterations[i]`` and ``factorizations[i]`` its Newton iterations and fresh tangents, followed by those
    of the compiled call's later steps that are not in the block (a block of one step of a call that moved
    a model's attitudes); ``solves`` and ``factorized`` the LU solves and factorizations of the call from
    the block's first step on, a failed attempt after its steps included (zeros for a step the Python path
    took: those counts went to the stats directly).
    """

    first: int
    t: np.ndarray
    states: np.ndarray
    iterations: np.ndarray
    factorizations: np.ndarray
    solves: int = 0
    factorized: int = 0

    @property
    def q(self):
        """Coordinates after each step, (m, n)."""
        return self.states[:, 0]

    def stop_after(self, i, stats):
        """The caller stops after the block's ``i``-th step: take the later steps (and a failed attempt
        after them) out of the counts, as when :func:`flexdyn.solvers.integrator.integrate` is not
        iterated further."""
        stats.steps -= self.iterations.size - 1 - i
        stats.newton_iterations -= int(self.iterations[i + 1:].sum())
        solves = self.solves - int(self.iterations[:i + 1].sum())
        factorizations = self.factorized - int(self.factorizations[:i + 1].sum())
        stats.factorizations -= factorizations
        for key, dropped in (("factorizations", factorizations), ("solves", solves),
                             ("compiled_factorizations", factorizations), ("compiled_solves", solves)):
            stats.linear_solver[key] -= dropped

    def state(self, i=-1):
        """The :class:`flexdyn.solvers.newton.State` after the block's ``i``-th step."""
        q, v, a, x = self.states[i].copy()
        return State(float(self.t[i]), q, v, a, x)


def linear_solver(linear, factorizations, solves):
    """``summary.json``'s ``linear_solver`` of a compiled loop's run: the counts of ``linear`` (the
    :class:`flexdyn.solvers.linear.Dense` of the Python path's solves) plus the compiled loop's LU
    factorizations and solves (untimed: the time fields are the Python path's alone)."""
    summary = linear.summary()
    summary["factorizations"] += factorizations
    summary["solves"] += solves
    summary["compiled_factorizations"], summary["compiled_solves"] = factorizations, solves
    return summary


class _CompiledTangent:
    """The compiled loop's kept tangent (:func:`flexdyn.solvers.compiled.advance`'s ``factors``,
    ``pivots`` and ``kept``), handed over to and taken back from the Python path's
    :class:`flexdyn.solvers.newton.Tangent` around the steps that path takes."""

    def __init__(self, n):
        self.factors, self.pivots = np.zeros((n, n)), np.zeros(n, dtype=np.int64)
        self.kept = np.zeros(compiled.KEPT_SIZE)

    def take(self, tangent):
        """After the Python path: the matrix its solver keeps (``LinearSolver.matrix``) factored here,
        with its key and stop history; nothing kept when it keeps nothing."""
        self.kept[compiled.KEPT] = 0.0
        if tangent.reuse and tangent.kept:
            self.factors[:] = tangent.linear.matrix
            if compiled_lu_factor(self.factors, self.pivots):
                key = [x for x in tangent.key if isinstance(x, float)] + [0.0]
                self.kept[:] = 1.0, key[0], key[1], *tangent.history


def unsupported(model, scheme, line_search=False, adaptive=False):
    """Why ``model`` cannot run on the compiled loop (a sentence), or None when it can."""
    if not compiled.available:
        return "numba is not installed"
    if line_search:
        return "integrator.line_search has no compiled form"
    if adaptive:
        return "adaptive steps (time.adaptive) have no compiled form"
    found = model.compiled_kernel()
    return found if isinstance(found, str) else None


def integrate_blocks(model, scheme, q0, v0, t0, t_end, h, tolerance=1e-10, max_iterations=10,
                     max_reductions=6, stats=None, weights=None, reuse_tangent=False):
    """Integrate from ``t0`` to ``t_end`` with nominal step ``h`` on the compiled loop; yield :class:`Block` s.

    The arguments are those of :func:`flexdyn.solvers.integrator.integrate`;
    ``reuse_tangent`` keeps factorizations over iterations and steps (modified Newton,
    :class:`flexdyn.solvers.newton.Tangent`), else each iteration takes a fresh
    tangent (the Python path's default for a dense tangent).  The model must pass
    :func:`unsupported`.  ``weights`` (one per coordinate, default ones) scale the
    Newton corrections in the convergence test ``scale max_i(weights_i |da_i|) <= tolerance``.

    Raises
    ------
    SolverError
        When a step fails after all halvings (from :class:`flexdyn.solvers.integrator.Advance`).
    """
    stats = stats if stats is not None else StepStats()
    kernel, data, header, *moves = model.compiled_kernel()  # an accept when the model moves on accept
    # a model that moves on accept (the 3D beam's sections) holds the attitudes of its last accepted step in
    # data[moving], which its outputs of a recorded step read (section forces, stresses, VTK frames): the call
    # keeps them after each step, and its steps go to the caller one at a time, each with its own attitudes
    accept, moving = moves if moves else (keep, slice(0, 0))
    span = np.array([moving.start, moving.stop], dtype=np.int64)
    width = moving.stop - moving.start
    linear = Dense()  # the Python path's solves: the initial accelerations and the halved steps
    a0 = initial_acceleration(model, t0, q0, v0, linear)
    linear.refresh()
    state = np.ascontiguousarray(np.stack([q0, v0, a0, a0]), dtype=float)
    n = state.shape[1]
    weights = np.ones(n) if weights is None else np.ascontiguousarray(weights, dtype=float)
    constants = np.array([compiled.AVF if scheme.name == "energy" else compiled.ALPHA,
                          scheme.alpha_m, scheme.alpha_f, scheme.beta, scheme.gamma, float(reuse_tangent)])
    tangent, kept = Tangent(reuse_tangent, linear), _CompiledTangent(n)
    python_step = Advance(model, scheme, stats, tangent, tolerance, max_iterations, max_reductions)
    residuals, counters = np.empty(max_iterations), np.zeros(6, dtype=np.int64)
    n_steps = max(0, math.ceil((t_end - t0) / h - 1e-9))
    t, k, size, factorized, solves = float(t0), 1, FIRST_BLOCK, 0, 0
    while k <= n_steps:
        m = min(size, n_steps - k + 1, max(1, MOVING_BYTES // (8 * width)) if width else LARGEST_BLOCK)
        out_t, out_states, out_moving = np.empty(m), np.empty((m, 4, n)), np.empty((m, width))
        out_iterations, out_factorizations = np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64)
        start = time.perf_counter()
        t = compiled.advance(kernel, accept, data, header, constants, t0, h, t_end, k, t, state, tolerance,
                             max_iterations, weights, kept.factors, kept.pivots, kept.kept, out_t, out_states,
                             out_iterations, out_factorizations, span, out_moving, residuals, counters)
        elapsed = time.perf_counter() - start
        done = int(counters[compiled.STEPS])
        stats.steps += done
        stats.newton_iterations += int(counters[compiled.ITERATIONS])
        tangent.factorizations += int(counters[compiled.FACTORIZATIONS])
        stats.factorizations = tangent.factorizations
        factorized += int(counters[compiled.FACTORIZATIONS])
        solves += int(counters[compiled.SOLVES])
        stats.linear_solver = linear_solver(linear, factorized, solves)
        solved, factorized_here = int(counters[compiled.SOLVES]), int(counters[compiled.FACTORIZATIONS])
        if done and not width:
            yield Block(k, out_t[:done], out_states[:done], out_iterations[:done], out_factorizations[:done],
                        solved, factorized_here)
        for i in range(done if width else 0):  # the model's attitudes those of step k + i while it is recorded
            data[moving] = out_moving[i]
            yield Block(k + i, out_t[i:i + 1], out_states[i:i + 1], out_iterations[i:done],
                        out_factorizations[i:done], solved, factorized_here)
            solved -= int(out_iterations[i])
            factorized_here -= int(out_factorizations[i])
        k += done
        status = int(counters[compiled.STATUS])
        if status != compiled.OK:
            t_next = min(t0 + k * h, t_end)
            step = t_next - t
            reason = REASONS.get(status, f"did not converge in {max_iterations} iterations")
            failure = NewtonFailure(t + step, step, residuals[:counters[compiled.RESIDUALS]].tolist(), reason)
            q, v, a, x = state.copy()
            try:
                new = python_step(State(t, q, v, a, x), step, failure=failure)
            finally:
                stats.linear_solver = linear_solver(linear, factorized, solves)
                stats.factorizations = tangent.factorizations  # a failed step's attempts too
            kept.take(tangent)
            t = t_next
            state[:] = new.q, new.v, new.a, new.x
            stats.steps += 1
            yield Block(k, np.array([t]), state[None].copy(), np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64))
            k += 1
        elif elapsed > 0.0:
            size = max(FIRST_BLOCK, min(LARGEST_BLOCK, int(m * BLOCK_S / elapsed)))
