"""Modified Newton with a kept factorization: the error bound, the refresh rule, the counts.

A kept factorization of ``s K`` on the linear problem ``K a = f`` contracts the error by
exactly ``rho = |1 - 1/s|`` per iteration, which gives the iteration counts below by hand.
"""

import math

import numpy as np
import pytest

import flexdyn
from flexdyn.analysis.simulate import run
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.solvers.integrator import Scheme, StepStats, integrate
from flexdyn.solvers.linear import Dense
from flexdyn.solvers.newton import PricedTangent, solve

K = np.diag([4.0, 2.0, 1.0]) + 0.5 * np.eye(3, k=1)  # nonsymmetric, like a tangent with Coriolis terms
F = np.array([1.0, -2.0, 3.0])
KEY = (0.25, 0.5)


def _kept(s, refresh_cost=1e9):
    """A tangent that keeps the factorization of ``s K`` (a refresh priced at ``refresh_cost`` iterations)."""
    tangent = PricedTangent(reuse=True, linear=Dense())
    tangent.solve(s * K, np.zeros(3), KEY)
    tangent.refresh_cost = lambda: refresh_cost
    return tangent


def _linear(a, want):
    return K @ a - F, (K if want else None)


def test_a_rate_above_one_half_stops_only_when_the_error_is_below_the_tolerance():
    """rho = 0.6 (s = 2.5): the corrections are 0.4 e0 rho^(k-1); the bound c rho/(1 - rho)
    first falls below 0.05 at k = 6 (0.6 0.6^(k-1) <= 0.05), where the true error is 0.6^6 = 0.047."""
    exact = np.linalg.solve(K, F)
    start = exact + np.array([1.0, 0.0, 0.0])  # error e0 = 1 along the first unknown
    tangent = _kept(2.5)
    a, iterations = solve(_linear, start.copy(), 1.0, KEY, 1.0, 0.1, tolerance=0.05, tangent=tangent)
    assert iterations == 6
    assert tangent.factorizations == 1  # the kept one only
    assert np.abs(a - exact).max() == pytest.approx(0.6**6, rel=1e-12)
    assert np.abs(a - exact).max() <= 0.05


def test_growing_corrections_take_a_fresh_tangent_that_then_converges():
    """s = 0.3: rho = 7/3 > 1, so the second correction grows and the third iteration
    factorizes K itself; the fourth correction is zero: two factorizations, four iterations."""
    exact = np.linalg.solve(K, F)
    tangent = _kept(0.3)
    a, iterations = solve(_linear, exact + 1e-3, 1.0, KEY, 1.0, 0.1, tolerance=1e-12, tangent=tangent)
    assert (iterations, tangent.factorizations) == (4, 2)
    assert np.abs(a - exact).max() < 1e-12
    assert (tangent.work.tangents, tangent.work.residuals) == (1, 3)  # one evaluation an iteration


def test_refresh_rule_counts():
    """The refresh decisions from the rule's arithmetic (a refresh costs 12 iterations)."""
    tangent = _kept(1.0, refresh_cost=12.0)
    assert tangent.worth_refreshing(1e-6, 1.2, 1e-10, 1, 8)  # growing corrections
    # rate 1/2 from 1e-6 to 1e-10: n = ceil(log2(1e4)) = 14 iterations > 8 left
    assert tangent.worth_refreshing(1e-6, 0.5, 1e-10, 1, 8)
    assert not tangent.worth_refreshing(1e-6, 0.5, 1e-10, 1, 14)  # no life measured yet: keep it
    for _ in range(4):  # a life of 4 steps of 2 iterations: mean cost (12 + 8) / 4 = 5 a step
        tangent.lived(2, False)
    # rate 0.1 from 2e-7 to 1e-10: n = ceil(3.3) = 4 more; after 1 done 5 is not above the mean, after 2, 6 is
    assert not tangent.worth_refreshing(2e-7, 0.1, 1e-10, 1, 8)
    assert tangent.worth_refreshing(2e-7, 0.1, 1e-10, 2, 8)


def _solid(end):
    scene = flexdyn.load_scene("examples/weng1992_ex1.toml", overrides=[
        'solid.clamp="full"', f"time.end={end}", "time.step=0.02", "output.plot=false"])
    return scene, build_model(scene, "solid", build_motion(scene))


def _tip_history(scene, model, reuse, stats):
    scheme, n = Scheme.from_scene(scene.integrator), model.ndof
    return np.array([model.probe(s.q) for s in integrate(
        model, scheme, np.zeros(n), np.zeros(n), 0.0, scene.time.end, scene.time.step, 1e-10, 10,
        stats=stats, reuse_tangent=reuse)])


@pytest.mark.slow
def test_modified_newton_follows_full_newton_on_the_solid():
    """Example 1's solid (20 Hex2), 0-1.2 s at dt = 0.02 s, with the kept factorization and with
    a fresh tangent every iteration: each step is solved to 1e-10 m, so the histories differ by
    at most 2 N tol (N = 60 steps; the trapezoidal rule adds a step's error, it does not grow it)."""
    scene, model = _solid(1.2)
    kept, full = StepStats(), StepStats()
    v_kept = _tip_history(scene, model, True, kept)
    v_full = _tip_history(scene, model, False, full)
    assert kept.steps == full.steps == 60
    assert np.abs(v_kept - v_full).max() <= 2 * 60 * 1e-10
    assert full.factorizations == full.newton_iterations
    assert kept.factorizations < kept.steps / 2  # the point of keeping it


def test_summary_reports_the_work_of_the_cost_model(tmp_path):
    """One model evaluation an iteration (no line search): residuals + tangents = iterations,
    tangents = factorizations (each fresh tangent is factorized), solves = iterations."""
    scene, _ = _solid(0.2)
    summary = run(scene, "solid", out=tmp_path, progress=False).summary
    work, linear = summary["evaluations"], summary["linear_solver"]
    assert work["residuals"] + work["tangents"] == summary["newton_iterations"] == linear["solves"]
    assert work["tangents"] == summary["factorizations"] == linear["factorizations"]
    assert all(math.isfinite(work[k]) and work[k] > 0 for k in ("residual_s", "tangent_s"))
