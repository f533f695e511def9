"""Newton's stop bounds the error left (flexdyn.solvers.newton.stop, the rule of both loops).

The oracle is the exact solution of each step's equations: the solve of the linear map itself
(numpy), or Newton's method with fresh tangents iterated to round-off.  An iteration with kept
factors ``P`` on ``R(a) = A a - f`` has the error ``e_{k+1} = (I - P^-1 A) e_k``, so the
contraction rates are the eigenvalues of ``G = I - P^-1 A``, chosen here.

Measured with the rule before this one (main at 3107703): the two-rate map below stopped at the
second iteration with 4.7 times the tolerance 0.03 left (and at 1e-8 could not stop before the
corrections reached round-off, 307 iterations, its rate above 1/2); the slow map's small first
correction stopped the step at once with 8.1 times the tolerance left; the flat residual was
converged at the first iteration.
"""

import numpy as np
import pytest

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.solvers import newton
from flexdyn.solvers.blocks import integrate_blocks
from flexdyn.solvers.corotation import CorotatedTangent
from flexdyn.solvers.integrator import Scheme, StepStats, integrate, newton_step
from flexdyn.solvers.linear import Dense, SuperLU
from flexdyn.solvers.newton import NewtonFailure, State, Tangent, solve

KEY = (0.25, 0.5)
TURN = 0.5  # rad: the rates' directions are not coordinate axes
V = np.array([[np.cos(TURN), -np.sin(TURN)], [np.sin(TURN), np.cos(TURN)]])
A = V @ np.diag([3.0, 0.5]) @ V.T  # the map's own matrix (symmetric positive definite)
F = np.array([1.0, -2.0])
EXACT = np.linalg.solve(A, F)


def _map(a, want):
    return A @ a - F, (A if want else None)


def _wrong(rates):
    """A tangent keeping the factors ``P = A (I - G)^-1`` of ``G = V diag(rates) V^T``, never refreshed:
    a fixed-point iteration whose corrections contract by ``rates`` along the columns of ``V``."""
    G = V @ np.diag(rates) @ V.T
    tangent = Tangent(reuse=True, linear=Dense())
    tangent.solve(A @ np.linalg.inv(np.eye(2) - G), np.zeros(2), KEY)
    tangent.worth_refreshing = lambda *args: False
    return tangent


def _error(a):
    return float(np.abs(a - EXACT).max())


@pytest.mark.parametrize("tolerance", [0.03, 1e-8])
def test_two_rates_stop_only_when_the_slow_direction_is_converged(tolerance):
    """Rates 0.01 and 0.9; the start's error 1 along the fast direction and 0.2 along the slow one, so the
    first correction is the fast direction's and the second the slow one's: their ratio, 0.02, hides
    the 0.9.  The stop needs two ratios on kept factors, and bounds the error with the largest, c 0.9/0.1,
    exact once the slow direction dominates: at 0.03 it stops at iteration 17 with 0.0293 left, at 1e-8
    at 159 with 9.3e-9 (measured)."""
    tangent = _wrong([0.01, 0.9])
    start = EXACT + V @ np.array([1.0, 0.2])
    a, iterations = solve(_map, start, 1.0, KEY, 1.0, 0.1, tolerance=tolerance, max_iterations=400,
                          tangent=tangent)
    assert iterations > 2
    assert _error(a) <= tolerance
    assert _error(a) > tolerance / 1.1  # and no further than needed: 1.02-1.07 times below, measured
    rate, ratios = tangent.history
    assert rate == pytest.approx(0.9, rel=1e-6) and ratios == iterations - 1


def test_the_kept_factors_history_bounds_the_next_step():
    """The next step on the same factors starts from the history (rate 0.9, measured in the first): its
    first ratio, the fast direction's again, does not stop it early either."""
    tangent = _wrong([0.01, 0.9])
    solve(_map, EXACT + V @ np.array([1.0, 0.2]), 1.0, KEY, 1.0, 0.1, tolerance=1e-6, max_iterations=400,
          tangent=tangent)
    assert tangent.history[0] == pytest.approx(0.9, rel=1e-6)
    start = EXACT + V @ np.array([1e-3, 2e-6])  # the second correction (1.8e-7) is below the tolerance
    a, iterations = solve(_map, start, 1.0, KEY, 1.0, 0.1, tolerance=1e-6, max_iterations=400, tangent=tangent)
    assert iterations > 2 and _error(a) <= 1e-6


def test_a_small_first_correction_does_not_stop_a_step():
    """Rate 0.9 in every direction and a first correction of 0.9 tol: the error after it is 8.1 tol.
    The rule stops at iteration 21 with 0.98 tol left (measured)."""
    tolerance = 1e-6
    tangent = _wrong([0.9, 0.9])
    a, iterations = solve(_map, EXACT + V @ np.array([9e-6, 0.0]) / np.abs(V[:, 0]).max(), 1.0, KEY, 1.0, 0.1,
                          tolerance=tolerance, max_iterations=100, tangent=tangent)
    assert iterations > 1 and _error(a) <= tolerance


def test_newton_with_an_exact_tangent_stops_at_the_second_iteration():
    """A fresh exact tangent on the linear map: the first correction is the whole error, the second zero
    (its ratio 0): two iterations, the least the rule allows, and the solution to round-off."""
    a, iterations = solve(_map, EXACT + 1.0, 1.0, KEY, 1.0, 0.1, tolerance=1e-10)
    assert iterations == 2 and _error(a) < 1e-15


def test_a_line_search_without_decrease_is_never_converged():
    """A residual that no step decreases, of 1e-12 below the tolerance 1e-10: the backtrack finds no
    decrease, so the step fails (the old rule took the first correction, 1e-12, as converged)."""
    def flat(a, want):
        return np.full(2, 1e-12), (np.eye(2) if want else None)

    with pytest.raises(NewtonFailure, match="did not converge"):
        solve(flat, np.zeros(2), 1.0, KEY, 1.0, 0.1, tolerance=1e-10, line_search=True)


def test_the_rule_of_a_first_correction_and_of_rates():
    """The pure rule: no ratio in the step, no stop; kept factors need two; a rate of 1 never stops."""
    assert not newton.stop(0.0, 0.0, 0, 5, False, 1.0)  # the step's first correction, whatever the history
    assert not newton.stop(1e-12, 0.1, 1, 1, False, 1e-10)  # kept factors, one ratio
    assert newton.stop(1e-12, 0.1, 1, 2, False, 1e-10) and newton.stop(1e-12, 0.1, 1, 1, True, 1e-10)
    assert not newton.stop(1e-11, 0.95, 3, 3, True, 1e-10)  # bound 1.9e-10
    assert newton.stop(5e-12, 0.95, 3, 3, True, 1e-10)  # bound 9.5e-11
    assert not newton.stop(0.0, 1.0, 3, 3, True, 1.0)
    assert newton.ratio(0.0, 0.0) == 0.0 and newton.ratio(0.0, 1e-3) == np.inf


# -- a nonlinear model: Example 1's solid, kept factors in co-rotated frames --------------------------------

def _solid():
    scene = flexdyn.load_scene("examples/weng1992_ex1.toml", overrides=['solid.clamp="full"', "output.plot=false"])
    return build_model(scene, "solid", build_motion(scene))


def _exact_step(model, scheme, state, h, iterations=8):
    """The Newmark step's ``q`` by Newton's method with fresh tangents, a fixed number of iterations
    (quadratic convergence: to round-off), whatever any stop rule says."""
    from scipy.sparse.linalg import spsolve

    cq, cv, t = h * h * scheme.beta, h * scheme.gamma, state.t + h
    q0 = state.q + h * state.v + h * h * (0.5 - scheme.beta) * state.a
    v0 = state.v + h * (1.0 - scheme.gamma) * state.a
    a = state.a.copy()
    for _ in range(iterations):
        r, J = model.evaluate(t, q0 + cq * a, v0 + cv * a, a, cq, cv, 1.0)
        a -= spsolve(J.tocsc(), r)
    return State(t, q0 + cq * a, v0 + cv * a, a, a.copy())


def test_the_error_left_on_a_nonlinear_model_is_below_the_tolerance():
    """Example 1's solid (20 Hex2, 1092 unknowns), 40 ms steps from 4 to 6 s of the spin-up, where the
    kept factors age by the turn of the sections: each step taken with the run's tangent (kept,
    co-rotated, priced) at tolerance 1e-7 m against the same step solved with fresh tangents to
    round-off.  Largest error left 4.1e-8 m over the 50 steps, in 127 iterations and 4 factorizations
    (measured)."""
    model, scheme, h, tolerance = _solid(), Scheme.newmark(), 0.04, 1e-7
    n = model.ndof
    states = integrate(model, scheme, np.zeros(n), np.zeros(n), 0.0, 4.0, h, tolerance=1e-12)
    *_, state = states
    tangent = CorotatedTangent(model.nodal_frames, True, SuperLU())
    worst, iterations = 0.0, 0
    for _ in range(50):
        start = State(state.t, state.q.copy(), state.v.copy(), state.a.copy(), state.x.copy())
        taken, its = newton_step(model, scheme, start, h, tolerance, 30, tangent)
        exact = _exact_step(model, scheme, start, h)
        worst, iterations = max(worst, float(np.abs(taken.q - exact.q).max())), iterations + its
        state = exact
    assert worst <= tolerance
    assert iterations >= 100  # two a step at least
    assert tangent.factorizations < 25  # and the factors kept: the point of the kept tangent


# -- both loops stop alike -----------------------------------------------------------------------------------

def test_both_loops_stop_at_the_same_iterations():
    """Example 1's beam with kept factors (the fixed rule), 0-3 s at 10 ms and a tolerance of 1e-12 m:
    the compiled loop and the Python loop take the same iterations at every step."""
    scene = flexdyn.load_scene("examples/weng1992_ex1.toml", overrides=["output.plot=false"])
    model = build_model(scene, "beam", build_motion(scene))
    zero, scheme = np.zeros(model.ndof), Scheme.newmark()
    compiled = np.concatenate([b.iterations for b in integrate_blocks(
        model, scheme, zero, zero, 0.0, 3.0, 0.01, 1e-12, reuse_tangent=True)])
    stats, python, done = StepStats(), [], 0
    for _ in integrate(model, scheme, zero, zero, 0.0, 3.0, 0.01, 1e-12, stats=stats, reuse_tangent=True):
        python.append(stats.newton_iterations - done)
        done = stats.newton_iterations
    assert compiled.size == 300
    assert np.array_equal(compiled, python)
    assert set(compiled) > {2}  # the steps differ: some need more than the least the rule allows
