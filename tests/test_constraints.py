"""Constraints by generalized speeds (flexdyn.constraints, Eqs. 52-57).

Pinning G of the free-floating body recovers the hub model; prescribing the
hub angle as well recovers the prescribed-spin beam of Eq. (67); the
constraint's generalized force is then the hub torque the spin-up needs,
whose work balances the change of energy; a pinned rigid body through the
generic constraint is the rigid model's own pinned case.
"""

import numpy as np
import pytest
from beam_helpers import span, table1_section
from test_free_body import free_body
from test_hub import EX1, hub_model

from flexdyn.models.beam.model import BeamModel
from flexdyn.models.constraints import Held, PrescribedCoordinates
from flexdyn.models.torque import TorqueLaw
from flexdyn.solvers.integrator import Scheme, integrate
from flexdyn.kinematics.rotations import rotation
from flexdyn.models.rigid import RigidBody


def trajectory(model, q0, v0, t_end, step):
    return [(s.t, s.q.copy(), s.v.copy(), s.a.copy())
            for s in integrate(model, Scheme.newmark(), q0, v0, 0.0, t_end, step)]


def test_pinning_the_free_body_recovers_the_hub_model():
    """Torque-free hub at 2 rad/s with the beam released from 0.2 m: identical coordinates."""
    hub = free_body().hub
    pinned = PrescribedCoordinates(free_body(), {-2: Held(), -1: Held()})
    q0, v0 = hub.initial_displacement("cantilever", 0.2), hub.initial_velocity()
    a, b = trajectory(hub, q0, v0, 5.0, 0.01), trajectory(pinned, q0, v0, 5.0, 0.01)
    assert np.abs(np.array([x[1] for x in a]) - np.array([x[1] for x in b])).max() < 1e-12


def test_prescribed_hub_angle_recovers_the_prescribed_spin_and_gives_its_torque():
    """Example 1's spin-up as a constraint on the hub angle.

    The elastic coordinates equal those of ``BeamModel`` with the prescribed
    ``SpinUp``; the reaction is the hub torque of the spin-up (peak 328.6 N m
    on the 10 kg m^2 hub), and its work ``int tau omega dt`` equals the change
    of kinetic plus elastic energy, to 3.3e-3 J at h = 0.01 s and 8.3e-4 J at
    0.005 s (order 2; the energy reaches 7383 J).
    """
    beam = BeamModel(span("modes", 8, 10.0), table1_section(), EX1, probes={"tip": 10.0})
    zero = np.zeros(beam.ndof)
    balance = []
    for step in (0.01, 0.005):
        hub = hub_model(torque=TorqueLaw("constant", 0.0))
        spun = PrescribedCoordinates(hub, {-1: EX1})
        run = trajectory(spun, zero, zero, 20.0, step)
        if step == 0.01:
            plain = trajectory(beam, zero, zero, 20.0, step)
            assert np.abs(np.array([x[1] for x in plain]) - np.array([x[1] for x in run])).max() < 1e-12
        t = np.array([0.0] + [x[0] for x in run])
        tau = np.array([0.0] + [spun.reactions(*x)[0] for x in run])
        omega = np.array([EX1.rate(s) for s in t])
        energy = np.array([0.0] + [hub.energy(spun.full(x[0], x[1]), spun.full(x[0], x[2], 1)) for x in run])
        work = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(t) * (tau[1:] * omega[1:] + tau[:-1] * omega[:-1]))])
        balance.append(np.abs(energy - work).max())
        assert tau.max() == pytest.approx(328.6, abs=0.5)
    assert balance[1] < 1e-6 * energy.max()
    assert balance[0] / balance[1] == pytest.approx(4.0, rel=0.05)


def test_pinned_rigid_body_through_the_constraint():
    """``RigidBody(pinned=True)`` and a free RigidBody with ``r_G`` held: the same equations and reactions.

    The pin force on a body spinning steadily about a principal axis through G
    off the centre of mass is the centripetal force ``m omega^2 |c|``.
    """
    m, c, w = 2.0, np.array([0.3, 0.0, 0.0]), 4.0
    body = RigidBody(m, np.diag([1.0, 2.0, 3.0]), center=c, attitude=rotation(np.array([0.0, 0.0, 0.5])))
    held = PrescribedCoordinates(body, {0: Held(), 1: Held(), 2: Held()})
    pinned = RigidBody(m, np.diag([1.0, 2.0, 3.0]), center=c, attitude=body.reference, pinned=True)
    rng = np.random.default_rng(2)
    state = [rng.normal(size=3) for _ in range(3)]
    for coefficients in np.eye(3):
        r1, J1 = held.evaluate(0.0, *state, *coefficients)
        r2, J2 = pinned.evaluate(0.0, *state, *coefficients)
        assert np.abs(r1 - r2).max() < 1e-14 and np.abs(J1 - J2).max() < 1e-14
    steady = (np.zeros(3), np.array([0.0, 0.0, w]), np.zeros(3))
    pin_force = held.reactions(0.0, *steady)
    assert np.allclose(pin_force, -m * w * w * (body.reference @ c), atol=1e-12)


def _sleigh(step, t_end=10.0):
    """The free body of test_free_body (beam 10^4 times stiffer) on a knife edge at its hub G, sliding
    at 1 m/s along the blade and turning at 2 rad/s: Chaplygin's sleigh, mass centre c ahead of G."""
    from flexdyn.models.constraints import KnifeEdge, VelocityConstraints

    body = free_body(stiffening=1e4)
    body.velocity = np.array([1.0, 0.0])
    model = VelocityConstraints(body, KnifeEdge(body.ndof))
    q0, v0 = np.zeros(model.ndof), model.initial_velocity(body.initial_velocity())
    rows = []
    for s in integrate(model, Scheme.newmark(), q0, v0, 0.0, t_end, step):
        q, v = s.q[:body.ndof], s.v[:body.ndof]
        theta, w = q[-3], v[-3]
        along, across = (np.cos(theta) * v[-2] + np.sin(theta) * v[-1], -np.sin(theta) * v[-2] + np.cos(theta) * v[-1])
        R = model.reactions(s.t, s.q, s.a)
        rows.append((s.t, along, across, w, body.energy(q, v), -np.sin(theta) * R[-2] + np.cos(theta) * R[-1]))
    return body, np.array(rows)


def test_knife_edge_is_chaplygins_sleigh():
    """Nonholonomic constraint: with I_P the inertia about G and E = (m u0^2 + I_P w0^2)/2 conserved,
    the speed along the blade is u(t) = V tanh(m c V t / I_P + atanh(u0 / V)), V = sqrt(2E/m), and the
    lateral force m u w (1 - m c^2 / I_P).  Measured over 10 s: u within 2.2e-4 and 3.4e-5 m/s at
    h = 0.01 and 0.005 s (order >= 2), no velocity across the blade (1e-14: the step enforces it),
    energy to 8.6e-5 and 1.0e-5, and the lateral impulse to 6e-6 relative (the stiff beam's own
    vibration, excited by the start, makes the instantaneous force swing by +-60 N about it)."""
    errors, energy = [], []
    for step in (0.01, 0.005):
        body, rows = _sleigh(step)
        t, along, across, w, E, lateral = rows.T
        m, c = body.mass, body.s0[0] / body.mass
        inertia = body.hub.hub_inertia + body.hub.beam_inertia
        E0 = 0.5 * m * 1.0**2 + 0.5 * inertia * 2.0**2
        V = np.sqrt(2 * E0 / m)
        errors.append(np.abs(along - V * np.tanh(m * c * V * t / inertia + np.arctanh(1.0 / V))).max())
        energy.append(np.abs(E / E0 - 1).max())
        assert np.abs(across).max() < 1e-12
    assert errors[1] < 5e-5 and errors[0] / errors[1] > 3.5
    assert energy[1] < 2e-5 and energy[0] / energy[1] > 3.5
    impulse = np.trapezoid(lateral, t)
    assert impulse == pytest.approx(np.trapezoid(m * along * w * (1 - m * c * c / inertia), t), rel=1e-4)
    assert along[-1] > 4.0 and abs(w[-1]) < 0.02  # the sleigh lines up with its path: u -> V, w -> 0
