"""Adaptive steps (time.adaptive) and Newton's line search (integrator.line_search).

* on the hardening spring of test_integrator, the global error against solve_ivp follows the
  tolerance as a second-order method with local error control predicts (error ~ tol^(2/3));
* a first step far too long is rejected and shortened, one far too short is grown;
* a step the error estimate never accepts ends in a SolverError that says so;
* the line search converges a step that plain Newton cannot.
"""

import math

import numpy as np
import pytest

from flexdyn.errors import SolverError
from flexdyn.solvers.integrator import Scheme, StepStats, integrate
from flexdyn.solvers.newton import NewtonFailure, solve

from test_integrator import HardeningSpring, _reference


def _adaptive(model, tolerance, h0, t_end=2.0, scheme=None, stats=None):
    states = list(integrate(model, scheme or Scheme.newmark(), [1.0], [0.0], 0.0, t_end, h0, tolerance=1e-13,
                            stats=stats, error_tolerance=tolerance))
    return np.array([0.0] + [s.t for s in states]), np.array([1.0] + [s.q[0] for s in states])


@pytest.mark.parametrize("scheme", [Scheme.newmark(), Scheme.generalized_alpha(0.8), Scheme.energy()],
                         ids=["newmark", "generalized-alpha", "energy"])
def test_error_tracks_the_tolerance(scheme):
    model = HardeningSpring()
    exact = _reference(model, 2.0)
    errors, counts = [], []
    for tolerance in (1e-5, 1e-7):
        t, q = _adaptive(model, tolerance, 1e-3, scheme=scheme)
        assert t[-1] == 2.0
        errors.append(np.max(np.abs(q - exact(t)[0])))
        counts.append(t.size - 1)
    ratio = errors[0] / errors[1]
    assert 100 ** (2 / 3) / 3 < ratio < 100 ** (2 / 3) * 3, (errors, counts)  # 21.5 predicted
    assert counts[1] / counts[0] == pytest.approx(100 ** (1 / 3), rel=0.3)  # steps ~ tol^(-1/3)


def test_steps_are_reduced_and_grown():
    model = HardeningSpring()
    stats = StepStats()
    t, _ = _adaptive(model, 1e-6, 0.5, stats=stats)  # far too long a first step
    steps = np.diff(t)
    assert stats.step_reductions > 0 and steps[0] < 0.1
    t, _ = _adaptive(model, 1e-6, 1e-5)  # far too short a first step
    steps = np.diff(t)
    assert steps[0] == pytest.approx(1e-5) and steps.max() > 100 * steps[0]
    assert np.all(steps[1:] <= 2.0 * steps[:-1] * (1 + 1e-12))  # growth at most GROW per step


def test_unreachable_tolerance_fails_with_a_message():
    with pytest.raises(SolverError, match=r"local error estimate .* stays above time.tolerance 1e-30 m"):
        _adaptive(HardeningSpring(), 1e-30, 0.01)


def test_line_search_converges_where_plain_newton_does_not():
    """R(a) = atan(a - 3) from a = 0: Newton overshoots and diverges (|x| > 1.39 from the root);
    backtracking on |R| converges to a = 3."""
    def evaluate(a, tangent):
        x = float(a[0]) - 3.0
        return np.array([math.atan(x)]), np.array([[1.0 / (1.0 + x * x)]])

    with pytest.raises(NewtonFailure):
        solve(evaluate, np.array([0.0]), 1.0, None, 0.0, 1.0, tolerance=1e-12, max_iterations=20)
    a, iterations = solve(evaluate, np.array([0.0]), 1.0, None, 0.0, 1.0, tolerance=1e-12, max_iterations=20,
                          line_search=True)
    assert a[0] == pytest.approx(3.0, abs=1e-12) and iterations < 20
