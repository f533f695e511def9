"""A free-floating 3D solid (flexdyn.models.solid.free): the frame's position and attitude as coordinates.

Checks: the coupled tangent against finite differences (with gravity and
follower loads too); undeformed, the rigid rows are the rigid body's Eq. (59)
with the block's closed-form mass, centre and inertia; linear and angular
momentum and energy conserved to second order; under gravity and follower
loads, the momenta change by the applied impulse (closed form under gravity);
the intermediate-axis flip with the closed-form period, and the attitude of a
stiff block against the rigid special case falling as 1/E.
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


# -- loads on the rigid rows -----------------------------------------------------------------------

GRAVITY = np.array([0.3, -9.81, 1.2])  #: m/s^2, inertial


def loaded_block(young=1e9, gravity=(0.0, 0.0, 0.0), traction=None):
    """The block with a boundary ``tip`` at x = L, a follower ``traction`` on it (Pa, body) and ``gravity``."""
    L = example.SIZE[0]
    mesh = example.block_mesh().with_boundaries({"root": lambda x: np.abs(x[0]) < 1e-9 * L,
                                                 "tip": lambda x: np.abs(x[0] - L) < 1e-9 * L})
    return FreeSolidModel.build(SolidModel, mesh, "hex2", example.DENSITY, young, example.POISSON,
                                fixed={"root": "clamped"}, gravity=gravity,
                                tractions={"tip": traction} if traction is not None else None)


def test_tangent_with_gravity_and_follower_loads():
    """The rows the loads add (the resultant turned by the attitude, the moment of the loads on the
    deformed body, gravity through the attitude) against finite differences."""
    model = loaded_block(1e6, GRAVITY, (30.0, -50.0, 80.0))
    model.reference = rotation(np.array([0.3, -0.5, 1.0]))
    rng = np.random.default_rng(7)
    state = [1e-3 * rng.normal(size=model.ndof) for _ in range(3)]
    for x in state:
        x[-6:] = rng.normal(size=6)
    assert_tangent(model, 0.0, state, 1e-6, slice(model.ne, None))


def _history(model, step, end):
    """``(t, P, H, r, F, M, E)``: momenta, the centre of mass (inertial), the applied force and moment
    about the inertial origin (inertial) and the energy at each step, from the block tumbling as in
    ``drifts``."""
    c = example.box()[1]
    q0, v0 = np.zeros(model.ndof), np.zeros(model.ndof)
    v0[-3:], v0[-6:-3] = example.OMEGA0, -np.cross(example.OMEGA0, c)
    s = model.solid
    rows = []

    def record(t, q, v):
        R, rG, U = model.attitude(q), q[model.ne:model.ne + 3], s.field(q[:model.ne])
        positions = rG + (s.X + U) @ R.T  # the nodes, inertial
        forces = s.load @ R.T
        centre = rG + R @ (s.m1.sum(axis=0) + s.m0 @ U) / model.mass
        force = forces.sum(axis=0) + model.mass * GRAVITY * bool(np.any(model.gravity))
        moment = np.cross(positions, forces).sum(axis=0) + np.cross(centre, model.mass * model.gravity)
        rows.append((t, model.momentum(q, v), model.angular_momentum(q, v), centre, force, moment,
                     model.energy(q, v)))

    record(0.0, q0, v0)
    for state in integrate(model, Scheme.newmark(), q0, v0, 0.0, end, step):
        record(state.t, state.q, state.v)
    return [np.array(x) for x in zip(*rows)]


def _impulse_errors(model, step, end=1.0):
    """The largest error of ``P(t) - P(0) = int F`` and ``H(t) - H(0) = int M`` over the run, relative
    to the largest change of each, the integrals by the trapezoidal rule on the steps."""
    t, P, H, _, F, M, _ = _history(model, step, end)

    def integral(f):
        return np.concatenate([np.zeros((1, 3)), np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(t)[:, None], axis=0)])

    return (np.abs(P - P[0] - integral(F)).max() / np.abs(P - P[0]).max(),
            np.abs(H - H[0] - integral(M)).max() / np.abs(H - H[0]).max())


@pytest.mark.slow
def test_gravity_changes_the_momenta_by_the_closed_form_impulse():
    """The tumbling block under gravity for 1 s: ``P(t) = P0 + m g t`` and, the centre of mass falling
    as ``r_c = c0 + P0 t / m + g t^2 / 2``, ``H(t) = H0 + (m c0 t + P0 t^2 / 2) x g``, closed forms.
    Newmark conserves neither momentum exactly (``test_free_block_conserves_momentum...``), so the
    errors are the scheme's: measured 2.5e-3 and 6.2e-4 (P, of m |g| per second), 1.07e-2 and 2.7e-3
    (H, of its largest change) at h = 0.02 and 0.01 s, falling by 4; the energy with gravity's potential
    drifts by 1.2e-2 and 2.9e-3 of the initial (of 1e-4 of the 8.7 kJ the fall exchanges), falling by 4.2.  Gravity itself costs nothing: the run equals
    the weightless run with ``r_G`` shifted by ``g t^2 / 2`` to round-off (the free fall is exact)."""
    errors = []
    for step in (0.02, 0.01):
        model = loaded_block(gravity=GRAVITY)
        t, P, H, _, _, _, energy = _history(model, step, 1.0)
        m, c0 = model.mass, example.box()[1]
        expected_P = P[0] + m * np.outer(t, GRAVITY)
        expected_H = H[0] + np.cross(m * np.outer(t, c0) + np.outer(t * t / 2, P[0]), GRAVITY)
        errors.append((np.abs(P - expected_P).max() / (m * np.linalg.norm(GRAVITY)),
                       np.abs(H - expected_H).max() / np.abs(expected_H - H[0]).max(),
                       np.abs(energy - energy[0]).max() / energy[0]))
    (p2, h2, e2), (p1, h1, e1) = errors
    assert p1 < 7e-4 and h1 < 3e-3 and e1 < 3.5e-3
    assert p2 / p1 == pytest.approx(4.0, rel=0.15) and h2 / h1 == pytest.approx(4.0, rel=0.15)
    assert e2 / e1 == pytest.approx(4.0, rel=0.15)
    free, weighed = loaded_block(), loaded_block(gravity=GRAVITY)
    q0, v0 = np.zeros(free.ndof), np.zeros(free.ndof)
    v0[-3:] = example.OMEGA0
    for a, b in zip(integrate(free, Scheme.newmark(), q0, v0, 0.0, 0.2, 0.02),
                    integrate(weighed, Scheme.newmark(), q0, v0, 0.0, 0.2, 0.02)):
        shift = np.zeros(free.ndof)
        shift[free.ne:free.ne + 3] = GRAVITY * b.t ** 2 / 2
        assert np.abs(b.q - a.q - shift).max() < 1e-9


@pytest.mark.slow
def test_follower_loads_change_the_momenta_by_their_impulse():
    """A follower traction on the tip face of the tumbling block for 1 s: ``P(t) - P(0)`` equals the
    impulse of the turning resultant ``A^T sum f_a``, and ``H(t) - H(0)`` that of its moment about
    the inertial origin, both integrated along the run by the trapezoidal rule: errors measured
    5.8e-2 and 1.45e-2 (P) and 7.1e-2 and 1.76e-2 (H), of each largest change, at h = 0.02 and 0.01 s,
    falling by 4: the scheme's and the quadrature's of a force turning at 1 rev/s (without the
    loads on the rigid rows the error was the whole impulse)."""
    errors = [_impulse_errors(loaded_block(traction=(200.0, -300.0, 500.0)), step) for step in (0.02, 0.01)]
    (p2, h2), (p1, h1) = errors
    assert p1 < 1.6e-2 and h1 < 2e-2
    assert p2 / p1 == pytest.approx(4.0, rel=0.15) and h2 / h1 == pytest.approx(4.0, rel=0.15)
