"""The time loop compiled (numba) for small dense models: many steps in one call.

With a few dozen unknowns a step is a few microseconds of arithmetic, and the
Python of the Newton and run loops costs several times that.  :func:`advance`
takes up to a block of steps of the generalized-alpha scheme of
:mod:`flexdyn.solvers.integrator` (Newmark, HHT, generalized-alpha) or of the
AVF step of :mod:`flexdyn.solvers.avf`, each with the Newton loop of
:func:`flexdyn.solvers.newton.solve` and the compiled LU of
:mod:`flexdyn.solvers.linalg`: a fresh tangent every iteration (Newton's method,
what the Python path does with a dense tangent by default), or with ``reuse`` the
rule of :class:`flexdyn.solvers.newton.Tangent` (modified Newton: the factors kept
over iterations and steps, renewed when the step's coefficients change or the
corrections contract by less than ``Tangent.REFRESH_RATE``; the iterations on kept
factors evaluate the residual alone).  A step stops by the Python loop's own rule,
:func:`flexdyn.solvers.newton.stop`, compiled here.  The operations are those of the
Python steppers in the same order, so both paths give the same states to round-off.

A model takes part through a compiled kernel of the signature
:data:`flexdyn.solvers.kernel.KERNEL` (its residual and combined tangent at a
time ``t``, from its own packed arrays) and a compiled accept of the signature
:data:`flexdyn.solvers.kernel.ACCEPT`, called on each accepted step (the 3D
beam's sections turn there; :func:`flexdyn.solvers.kernel.keep` for the others);
the entries of ``data`` that the accept moves are kept after each step, for
that step's outputs.

When Newton fails on a step, :func:`advance` stops before it and reports the
residual history and the reason; the caller (:mod:`flexdyn.solvers.blocks`)
hands that step to the Python path, which halves it and words the error.
"""

import math

import numpy as np

try:
    from numba import njit, types
except ImportError:
    njit = None

from .kernel import ACCEPT, KERNEL
from .avf import GAUSS
from .linalg import _compiled as lu_solve, _lu_factor as lu_factor, _lu_substitute as lu_substitute
from .newton import Tangent, ratio as _ratio, stop as _stop

__all__ = ["available", "advance", "OK", "NON_FINITE_RESIDUAL", "SINGULAR", "NON_FINITE_CORRECTION",
           "NOT_CONVERGED", "ALPHA", "AVF", "KEPT", "KEY", "RATE", "RATIOS", "KEPT_SIZE"]

available = njit is not None and lu_solve is not None

#: Statuses of :func:`advance`: all steps taken, or why Newton failed on the next one.
OK, NON_FINITE_RESIDUAL, SINGULAR, NON_FINITE_CORRECTION, NOT_CONVERGED = 0, 1, 2, 3, 4
#: Schemes of :func:`advance`: the generalized-alpha family, or the AVF step.
ALPHA, AVF = 0, 1
#: Counters of :func:`advance` (indices of its ``counters`` array).
STEPS, ITERATIONS, SOLVES, STATUS, RESIDUALS, FACTORIZATIONS = 0, 1, 2, 3, 4, 5
#: Entries of :func:`advance`'s ``kept`` array: whether factors are kept, the two floats of their key, and
#: their stop history (:attr:`flexdyn.solvers.newton.Tangent.history`: the largest ratio, the number of ratios).
KEPT, KEY, RATE, RATIOS, KEPT_SIZE = 0, 1, 3, 4, 5
REFRESH_RATE = Tangent.REFRESH_RATE


def _max_abs(x, weights):
    """``max_i |x_i| weights_i`` with numpy's rule for nan (it propagates); ``weights`` None for ones."""
    m = 0.0
    for i in range(x.size):
        value = abs(x[i]) if weights is None else abs(x[i]) * weights[i]
        if value != value:
            return value
        if value > m:
            m = value
    return m


def _same(x, y):
    """``math.isclose(x, y, rel_tol=1e-9)``: the keys' test of :class:`flexdyn.solvers.newton.Tangent`."""
    return x == y or abs(x - y) <= 1e-9 * max(abs(x), abs(y))


def _newton(kernel, data, header, t, q0, v0, cq, cv, scheme, h, a, tolerance, max_iterations, weights, scale,
            reuse, key, tangent, buffers, residuals, counters):
    """Newton's method on one step, the rule of :func:`flexdyn.solvers.newton.solve`: returns the status.

    ``a`` (the start) is overwritten with the solution; the step's unknown ``a``
    gives ``q = q0 + cq a``, ``v = v0 + cv a`` (generalized-alpha) or the AVF
    chord (``scheme == AVF``, ``q0, v0`` the step's start).  ``tangent`` is
    ``(factors, pivots, kept)``, kept over the steps: with ``reuse`` the factors
    serve while ``kept[KEPT]`` is set and ``kept[KEY:]`` equals ``key`` (the
    step's two coefficients).  ``residuals`` gets the max-norm of each
    iteration's residual, ``counters[RESIDUALS]`` their number.
    """
    r, J, x, q, v, r1, J1 = buffers
    factors, pivots, kept = tangent
    n = a.size
    previous = -1.0  # no correction yet
    counters[RESIDUALS] = 0
    refresh = not (reuse and kept[KEPT] != 0.0 and _same(kept[KEY], key[0]) and _same(kept[KEY + 1], key[1]))
    own = refresh  # the factors in use were taken in this step
    rate, ratios, step_ratios = (0.0, 0, 0) if refresh else (kept[RATE], int(kept[RATIOS]), 0)
    _residual(kernel, data, header, t, q0, v0, cq, cv, scheme, h, a, q, v, r, factors if refresh else J, r1, J1,
              refresh)
    for iteration in range(1, max_iterations + 1):
        norm = _max_abs(r, None)
        residuals[iteration - 1] = norm
        counters[RESIDUALS] = iteration
        if not math.isfinite(norm):
            return NON_FINITE_RESIDUAL, iteration
        counters[SOLVES] += 1
        if refresh:  # flexdyn.solvers.newton.Tangent.solve
            counters[FACTORIZATIONS] += 1
            kept[KEPT] = 0.0
            if not lu_factor(factors, pivots):
                return SINGULAR, iteration
            kept[KEPT] = 1.0 if reuse else 0.0
            kept[KEY] = key[0]
            kept[KEY + 1] = key[1]
            own = True
            if reuse:  # new kept factors: their history starts with their own corrections
                rate, ratios, step_ratios, previous = 0.0, 0, 0, -1.0
        lu_substitute(factors, pivots, r, x)
        for i in range(n):
            a[i] -= x[i]
        correction = scale * _max_abs(x, weights)  # the largest displacement correction
        if not math.isfinite(correction):
            return NON_FINITE_CORRECTION, iteration
        last = -1.0
        if previous >= 0.0:
            last = _ratio(previous, correction)
            rate, ratios, step_ratios = max(rate, last) if reuse else last, ratios + 1, step_ratios + 1
        if _stop(correction, rate, step_ratios, ratios, own, tolerance):
            if reuse:
                kept[RATE], kept[RATIOS] = rate, float(ratios)
            return OK, iteration
        if not refresh and last > REFRESH_RATE:
            kept[KEPT] = 0.0
        previous = correction
        refresh = not (reuse and kept[KEPT] != 0.0 and _same(kept[KEY], key[0]) and _same(kept[KEY + 1], key[1]))
        _residual(kernel, data, header, t, q0, v0, cq, cv, scheme, h, a, q, v, r, factors if refresh else J, r1,
                  J1, refresh)
    return NOT_CONVERGED, max_iterations


def _residual(kernel, data, header, t, q0, v0, cq, cv, scheme, h, a, q, v, r, J, r1, J1, tangent):
    """The step's residual and, with ``tangent``, its tangent in ``a`` (see :func:`_newton`), into ``r`` and
    ``J``; without it the kernel gets zero coefficients (:data:`flexdyn.solvers.kernel.KERNEL`)."""
    n = a.size
    c = 1.0 if tangent else 0.0
    if scheme == ALPHA:
        for i in range(n):
            q[i] = q0[i] + cq * a[i]
            v[i] = v0[i] + cv * a[i]
        kernel(t, q, v, a, c * cq, c * cv, c, data, header, r, J)
        return
    half = 0.5 * h * h  # AVF: t, q0, v0 are the step's start (flexdyn.solvers.avf.avf_step)
    for i in range(n):
        v[i] = v0[i] + (0.5 * h) * a[i]
    for g in range(2):
        s = GAUSS[g]
        for i in range(n):
            q[i] = q0[i] + s * (h * v0[i] + half * a[i])
        if g == 0:
            kernel(t + s * h, q, v, a, c * s * half, c * 0.5 * h, c, data, header, r, J)
        else:
            kernel(t + s * h, q, v, a, c * s * half, c * 0.5 * h, c, data, header, r1, J1)
    for i in range(n):
        r[i] = 0.5 * (r[i] + r1[i])
    if tangent:
        for i in range(n):
            for j in range(n):
                J[i, j] = 0.5 * (J[i, j] + J1[i, j])


def _advance(kernel, accept, data, header, constants, t_start, h, t_end, first, t, state, tolerance, max_iterations,
             weights, factors, pivots, kept, out_t, out_states, out_iterations, out_factorizations, moving,
             out_moving, residuals, counters):
    """Take the steps ``first, first + 1, ...`` of the grid ``t_start + k h`` (the last one ending at ``t_end``).

    Parameters
    ----------
    kernel, accept, data, header
        The model's compiled kernel and accept, and its packed arrays (see the module docstring).
    constants : (6,) array
        ``scheme, alpha_m, alpha_f, beta, gamma, reuse``; ``scheme`` is :data:`ALPHA` or :data:`AVF`,
        ``reuse`` 1 to keep factorizations (:class:`flexdyn.solvers.newton.Tangent`), else 0.
    t : float
        Time of ``state`` (the end of step ``first - 1``).
    state : (4, n) array
        ``q, v, a, x`` (:class:`flexdyn.solvers.newton.State`), advanced in place.
    weights : (n,) array
        Per-coordinate factors of the convergence test ``scale max_i(weights_i |da_i|) <= tolerance``.
    factors, pivots, kept : (n, n), (n,) int and (KEPT_SIZE,) arrays
        The kept tangent's LU factors (:func:`flexdyn.solvers.linalg._lu_factor`), and whether they are
        kept, their key and their stop history (:data:`KEPT`, :data:`KEY`, :data:`RATE`, :data:`RATIOS`):
        in and out, kept from call to call.
    out_t, out_states : (m,) and (m, 4, n) arrays
        Time and state (as ``state``) after each step; at most ``m`` steps are taken.
    out_iterations, out_factorizations : (m,) int arrays
        Newton iterations and factorizations of each step.
    moving : (2,) int array
        ``start, stop``: the entries of ``data`` that ``accept`` moves (the 3D beam's reference attitudes and
        strains), ``0, 0`` for a model that moves nothing.
    out_moving : (m, stop - start) array
        Those entries of ``data`` after each step (what the step's outputs read).
    residuals : (max_iterations,) array
        The residual max-norms of a failed step.
    counters : (6,) int array
        Out: steps taken, Newton iterations of the steps taken, LU solves, the status
        (:data:`OK` or why the next step failed), the length of ``residuals`` and LU factorizations.

    Returns
    -------
    float
        The time of ``state``.
    """
    n = state.shape[1]
    scheme, am, af, beta, gamma = int(constants[0]), constants[1], constants[2], constants[3], constants[4]
    reuse = constants[5] != 0.0
    tangent, key = (factors, pivots, kept), np.empty(2)
    ratio = (1.0 - af) / (1.0 - am)
    q, v, a, x = state[0], state[1], state[2], state[3]
    q0, v0, x_shift, a_new = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    buffers = (np.empty(n), np.empty((n, n)), np.empty(n), np.empty(n), np.empty(n), np.empty(n),
               np.empty((n, n)))
    counters[STEPS] = counters[ITERATIONS] = counters[SOLVES] = counters[FACTORIZATIONS] = 0
    counters[STATUS] = OK
    n_steps = int(math.ceil((t_end - t_start) / h - 1e-9))
    for k in range(first, min(n_steps, first + out_t.size - 1) + 1):
        t_next = min(t_start + k * h, t_end)
        step = t_next - t
        for i in range(n):
            a_new[i] = a[i]
        factorized = counters[FACTORIZATIONS]
        if scheme == ALPHA:  # flexdyn.solvers.integrator.newton_step
            cq, cv = step * step * beta * ratio, step * gamma * ratio
            for i in range(n):
                q_pred = q[i] + step * v[i] + (step * step * (0.5 - beta)) * x[i]
                v_pred = v[i] + (step * (1.0 - gamma)) * x[i]
                x_shift[i] = (af * a[i] - am * x[i]) / (1.0 - am)
                q0[i] = q_pred + (step * step * beta) * x_shift[i]
                v0[i] = v_pred + (step * gamma) * x_shift[i]
            key[0], key[1] = cq, cv
            status, iterations = _newton(kernel, data, header, t + step, q0, v0, cq, cv, scheme, step, a_new,
                                         tolerance, max_iterations, weights, cq, reuse, key, tangent, buffers,
                                         residuals, counters)
        else:  # flexdyn.solvers.avf.avf_step
            key[0], key[1] = step, 0.0
            status, iterations = _newton(kernel, data, header, t, q, v, 0.0, 0.0, scheme, step, a_new,
                                         tolerance, max_iterations, weights, 0.5 * step * step, reuse, key,
                                         tangent, buffers, residuals, counters)
        if status != OK:
            counters[STATUS] = status
            return t
        if scheme == ALPHA:
            for i in range(n):
                q[i] = q0[i] + cq * a_new[i]
                v[i] = v0[i] + cv * a_new[i]
                a[i] = a_new[i]
                x[i] = ratio * a_new[i] + x_shift[i]
        else:
            half = 0.5 * step * step
            for i in range(n):
                q[i] = q[i] + step * v[i] + half * a_new[i]
                v[i] = v[i] + step * a_new[i]
                a[i] = x[i] = a_new[i]
        accept(q, data, header)  # flexdyn.solvers.integrator.Advance: the model sees the accepted step
        t = t_next
        row = counters[STEPS]
        for i in range(moving[1] - moving[0]):
            out_moving[row, i] = data[moving[0] + i]
        out_t[row] = t
        out_states[row] = state
        out_iterations[row] = iterations
        out_factorizations[row] = counters[FACTORIZATIONS] - factorized
        counters[STEPS] += 1
        counters[ITERATIONS] += iterations
    return t


if available:
    _vector, _matrix, _int = types.float64[::1], types.float64[:, ::1], types.int64[::1]
    _options = {"cache": True, "nogil": True}
    _max_abs = njit(**_options)(_max_abs)
    _ratio = njit(**_options)(_ratio)
    _stop = njit(**_options)(_stop)
    _same = njit(**_options)(_same)
    _residual = njit(**_options)(_residual)
    _newton = njit(**_options)(_newton)
    advance = njit(types.float64(types.FunctionType(KERNEL), types.FunctionType(ACCEPT), _vector, _int, _vector,
                                 types.float64, types.float64, types.float64, types.int64, types.float64, _matrix,
                                 types.float64, types.int64, _vector, _matrix, _int, _vector, _vector,
                                 types.float64[:, :, ::1], _int, _int, _int, _matrix, _vector, _int),
                  **_options)(_advance)
else:
    advance = None
