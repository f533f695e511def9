"""A free-floating 3D solid (flexdyn.models.solid.free): the frame's position and attitude as coordinates.

Checks: the coupled tangent against finite differences; undeformed, the rigid
rows are the rigid body's Eq. (59) with the block's closed-form mass, centre
and inertia; linear and angular momentum and energy conserved to second
order; the intermediate-axis flip with the closed-form period, and the
attitude of a stiff block against the rigid special case falling as 1/E.
"""

import numpy as np
import pytest
from helpers import assert_tangent
from test_examples import load

from flexdyn.solvers.integrator import Scheme, integrate
from flexdyn.kinematics.rotations import rotation
from flexdyn.models.solid import SolidModel
from flexdyn.models.solid.free import FreeSolidModel

example = load("solid_dzhanibekov")


def block(young=1e9, attitude=None):
    return FreeSolidModel.build(SolidModel, example.block_mesh(), "hex2", example.DENSITY, young, example.POISSON,
                                fixed={"root": "clamped"}, attitude=attitude)


def test_tangent_matches_finite_differences():
    """Every block; the rigid rows and columns, the new part, to 1e-9 of the largest entry."""
    model = block(1e6, rotation(np.array([0.3, -0.5, 1.0])))
    rng = np.random.default_rng(0)
    state = [1e-3 * rng.normal(size=model.ndof) for _ in range(3)]
    for x in state:
        x[-6:] = rng.normal(size=6)
    assert_tangent(model, 0.0, state, 1e-6, slice(model.ne, None))


def test_undeformed_block_is_the_rigid_body_of_eq59():
    """At d = d' = d'' = 0 the six rigid rows equal RigidBody's with the box's closed-form inertia."""
    model, rigid = block(), example.rigid_twin()
    rigid.reference = model.reference = rotation(np.array([0.4, 1.1, -0.7]))
    rng = np.random.default_rng(1)
    q, v, a = (np.concatenate([np.zeros(model.ne), rng.normal(size=6)]) for _ in range(3))
    q[-3:] *= 0.1
    expected = rigid.residual(0.0, q[-6:], v[-6:], a[-6:])
    assert np.abs(model.residual(0.0, q, v, a)[-6:] - expected).max() < 1e-10 * np.abs(expected).max()


def drifts(step, end=1.0):
    model = block()
    c = example.box()[1]
    q0, v0 = np.zeros(model.ndof), np.zeros(model.ndof)
    v0[-3:], v0[-6:-3] = example.OMEGA0, -np.cross(example.OMEGA0, c)
    rows = [(model.momentum(q0, v0), model.angular_momentum(q0, v0), model.energy(q0, v0))]
    for s in integrate(model, Scheme.newmark(), q0, v0, 0.0, end, step):
        rows.append((model.momentum(s.q, s.v), model.angular_momentum(s.q, s.v), model.energy(s.q, s.v)))
    P, H, E = (np.array(x) for x in zip(*rows))
    scale = example.box()[0] * np.linalg.norm(v0[-6:-3])
    return np.abs(P - P[0]).max() / scale, np.abs(H - H[0]).max() / np.linalg.norm(H[0]), np.abs(E - E[0]).max() / E[0]


def test_free_block_conserves_momentum_and_energy_at_second_order():
    """One turn at h = 0.02 and 0.01 s: P drifts by 7.9e-3 and 2.0e-3 (of m |w x c|), H by 2.2e-2 and
    5.4e-3, both falling by 4; E by 1.7e-4 and 1.1e-5 (at least second order; over 6 s, 2.8e-4 and
    7.0e-5 at h = 0.01 and 0.005 s)."""
    coarse, fine = drifts(0.02), drifts(0.01)
    for c, f, bound in zip(coarse[:2], fine[:2], (3e-3, 7e-3)):
        assert f < bound
        assert c / f == pytest.approx(4.0, rel=0.15)
    assert fine[2] < 2e-5 and coarse[2] / fine[2] > 4.0


@pytest.mark.slow
def test_intermediate_axis_flip_of_a_stiff_and_a_stiffer_block():
    """6 s at h = 5 ms (about 30 s of wall time).

    The flip period of the E = 1 GPa block and of its rigid twin against the
    closed form 3.490069 s (measured 3.490069 and 3.490050 s); the largest
    attitude difference between the flexible block and the rigid twin,
    2.4e-4 rad at E = 1 GPa (the same at h = 2.5 ms: flexibility, not the step)
    and 2.4e-6 rad at 100 GPa: it falls as 1/E.  Drifts of P, H and E: 5.0e-4,
    1.4e-3, 7.0e-5.
    """
    stiff = example.run(1e9, 6.0, 0.005)
    stiffer = example.run(1e11, 6.0, 0.005)
    closed = stiff["flip_period_closed_form"]
    assert stiff["flip_period_flexible"] == pytest.approx(closed, rel=2e-5)
    assert stiff["flip_period_rigid"] == pytest.approx(closed, rel=2e-5)
    assert stiff["max_attitude_difference"] / stiffer["max_attitude_difference"] == pytest.approx(100.0, rel=0.1)
    for key in ("momentum_drift", "angular_momentum_drift", "energy_drift"):
        assert stiff[key] < 2e-3
