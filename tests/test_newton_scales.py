"""Newton's convergence test on scaled coordinates (flexdyn.solvers.newton): one tolerance means
the same whatever unit a coordinate is written in.

Checks: a constraint written with its rows multiplied by 1e-6 (so its multiplier, the constraint
force, is 1e6 times larger in the unknowns) converges in the same Newton iterations to the same
motion and the same force as the plain one, which the unscaled test (a correction in "metres"
that adds newtons) does not; and a pure-displacement model keeps the plain test exactly.
"""

import numpy as np
import pytest
from beam_helpers import span, table1_section
from test_free_body import free_body

from flexdyn.kinematics.motion import SpinUp
from flexdyn.models.beam.model import BeamModel
from flexdyn.models.constraints import KnifeEdge, VelocityConstraints
from flexdyn.solvers import newton
from flexdyn.solvers.integrator import Scheme, StepStats, integrate


class Rescaled:
    """A constraint with its rows multiplied by ``factor``: the same constraint, its multiplier
    ``1 / factor`` times as large."""

    def __init__(self, constraint, factor):
        self.constraint, self.factor, self.count = constraint, factor, constraint.count

    def matrix(self, t, q):
        return self.factor * self.constraint.matrix(t, q)

    def rhs(self, t):
        return self.factor * self.constraint.rhs(t)

    def rhs_rate(self, t):
        return self.factor * self.constraint.rhs_rate(t)

    def velocity_gradient(self, t, q, v):
        return self.factor * self.constraint.velocity_gradient(t, q, v)

    def force_gradient(self, t, q, lam):
        return self.factor * self.constraint.force_gradient(t, q, lam)


def sleigh(factor, unit_scales=False):
    """Chaplygin's sleigh of test_constraints (the stiff free body on a knife edge) for 1 s at
    h = 0.01 s: (Newton iterations, step halvings, final q, the constraint force in N)."""
    body = free_body(stiffening=1e4)
    body.velocity = np.array([1.0, 0.0])
    model = VelocityConstraints(body, Rescaled(KnifeEdge(body.ndof), factor))
    if unit_scales:  # the old test: every unknown counted as if it were metres
        model.coordinate_scales = np.ones(model.ndof)
    q0, v0 = model.initial_state()
    stats = StepStats()
    *_, last = integrate(model, Scheme.newmark(), q0, v0, 0.0, 1.0, 0.01, stats=stats)
    return stats.newton_iterations, stats.step_reductions, last.q[:body.ndof], factor * last.a[-1]


def test_a_multiplier_in_other_units_converges_alike():
    """Rows times 1e-6 and 1e6: the multiplier's scale follows (``M^-1 A^T``), and the runs take the
    same 400 iterations to the same motion (1e-12 m) and the same blade force (-814 N, to 1e-9).
    With unit scales the 1e6 times larger multiplier corrections hold Newton back: measured 543
    iterations and 5 step halvings."""
    iterations, halvings, q, force = sleigh(1.0)
    assert halvings == 0 and abs(force) > 100.0
    for factor in (1e-6, 1e6):
        its, halved, q2, force2 = sleigh(factor)
        assert (its, halved) == (iterations, halvings)
        assert np.abs(q2 - q).max() < 1e-12
        assert force2 == pytest.approx(force, rel=1e-9)
    unscaled = sleigh(1e-6, unit_scales=True)
    assert unscaled[:2] != (iterations, halvings)


def test_the_multiplier_scale_is_the_force_that_moves_the_body_by_one_unit():
    """``lambda_k`` counts as one unit when ``M^-1 A^T lambda`` is one scaled unit of acceleration:
    on the sleigh the blade's row is ``-sin(theta) Y' ... = Y'`` at theta = 0, so its scale is the
    force per m/s^2 of G's lateral acceleration, between the free body's mass and the hub's alone."""
    body = free_body(stiffening=1e4)
    model = VelocityConstraints(body, KnifeEdge(body.ndof))
    assert model.coordinate_kinds[-1] == "multiplier"
    q0, v0 = model.model.initial_state()
    M = model.model.evaluate(0.0, q0, v0, np.zeros(body.ndof), 0.0, 0.0, 1.0)[1]
    force = model.coordinate_scales[-1] * model.constraint.matrix(0.0, q0)[0]
    reach = np.abs(np.linalg.solve(M, force)) / body.coordinate_scales
    assert reach.max() == pytest.approx(1.0, rel=1e-6)  # M is ill-conditioned (stiff beam): 4e-10 measured


def test_a_pure_displacement_model_keeps_the_plain_test():
    """Every scale 1 m: no weights, so the correction is ``cq max|da|`` in metres as before."""
    beam = BeamModel(span("modes", 6, 10.0), table1_section(), SpinUp(6.0, 15.0), probes={"tip": 10.0})
    assert set(beam.coordinate_kinds) == {"displacement"}
    assert newton.weights(beam.coordinate_scales) is None
