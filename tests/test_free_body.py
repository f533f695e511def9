"""A free-floating planar flexible body (flexdyn.models.free_beam.FreeBeamModel) against conservation laws and Eq. (59).

The torque- and force-free body conserves linear and angular momentum and
energy (to the trapezoidal rule's second order); with a stiffer and stiffer
beam its attitude approaches that of the rigid special case, which
:class:`flexdyn.models.rigid.RigidBody` integrates with the same mass, centre of mass
and inertia (and which turns at exactly its initial rate).
"""

import numpy as np
import pytest
from beam_helpers import AREA, E, G, INERTIA, KAPPA, RHO
from helpers import assert_tangent
from test_examples import ROOT
from test_hub import hub_model

import flexdyn
from flexdyn.models.beam.model import Section
from flexdyn.errors import SceneError
from flexdyn.models.free_beam import FreeBeamModel
from flexdyn.models.torque import TorqueLaw
from flexdyn.solvers.integrator import Scheme, integrate
from flexdyn.analysis.drivers import simulate_rigid as simulate
from flexdyn.models.rigid import RigidBody

SCENE = ROOT / "examples" / "free_spinning_beam.toml"
SPIN, DRIFT = 2.0, (1.0, -2.0)


def free_body(stiffening=1.0, basis="modes", n=6, root=0.0, torque=0.0, **loads):
    """The body of free_spinning_beam.toml: 100 kg, 50 kg m^2 hub; the beam ``stiffening`` times stiffer."""
    section = Section(RHO, stiffening * E, stiffening * G, AREA, INERTIA, KAPPA)
    hub = hub_model(basis, n, section=section, torque=TorqueLaw("constant", torque), hub_inertia=50.0,
                    initial_speed=SPIN, root=root, **loads)
    return FreeBeamModel(hub, 100.0, DRIFT)


def histories(model, t_end, step):
    q, v = np.zeros(model.ndof), model.initial_velocity()
    rows = [(0.0, q, v)] + [(s.t, s.q, s.v) for s in integrate(model, Scheme.newmark(), q, v, 0.0, t_end, step)]
    return {"t": np.array([t for t, _, _ in rows]),
            "theta": np.array([q[-3] for _, q, _ in rows]),
            "P": np.array([model.momentum(q, v) for _, q, v in rows]),
            "H": np.array([model.angular_momentum(q, v) for _, q, v in rows]),
            "E": np.array([model.energy(q, v) for _, q, v in rows])}


@pytest.mark.parametrize("basis", ["fe", "modes"])
def test_tangent_matches_finite_differences(basis):
    model = free_body(basis=basis, n=4, root=0.5, torque=3.0, tip_force=(30.0, -20.0), line_load=(2.0, 5.0))
    rng = np.random.default_rng(0)
    state = [0.01 * rng.normal(size=model.ndof) for _ in range(3)]
    for x in state:
        x[-3:] = rng.normal(size=3)
    assert_tangent(model, 2.0, state, 1e-5, slice(-3, None))


def test_free_body_conserves_momentum_and_energy_at_second_order():
    """10 s (3.2 turns): drifts of P, H (about the inertial origin) and E at h = 0.02 and 0.01 s.

    Measured: 6.4e-4 / 1.6e-4 (P), 1.1e-3 / 2.8e-4 (H), 1.3e-4 / 3.2e-5 (E).
    """
    drift = []
    for step in (0.02, 0.01):
        run = histories(free_body(), 10.0, step)
        drift.append([np.abs(x - x[0]).max() / np.abs(x[0]).max() for x in (run["P"], run["H"], run["E"])])
    for coarse, fine in zip(*drift):
        assert fine < 5e-4
        assert coarse / fine == pytest.approx(4.0, rel=0.1)


def test_attitude_drift_of_a_stiff_body_against_the_rigid_special_case():
    """Max |theta_flexible - theta_rigid| over 10 s falls as 1/stiffness: 2.2e-4 rad, then 2.2e-6 at 100x.

    The rigid case is :class:`RigidBody` (six coordinates, Eq. 59) with the
    body's mass, centre of mass ``s0 / m`` and inertia about G; torque-free, it
    turns at exactly the initial rate.
    """
    drift = []
    for stiffening in (1.0, 100.0):
        model = free_body(stiffening)
        run = histories(model, 10.0, 0.01)
        J = model.hub.hub_inertia + model.hub.beam_inertia
        rigid = RigidBody(model.mass, np.diag([1.0, J, J]), center=(model.s0[0] / model.mass, 0.0, 0.0))
        turned = simulate(rigid, [*DRIFT, 0.0, 0.0, 0.0, SPIN], 10.0, 0.01)
        angle = np.unwrap(np.arctan2(turned["attitude"][:, 1, 0], turned["attitude"][:, 0, 0]))
        assert np.abs(angle - SPIN * turned["t"]).max() < 1e-12
        drift.append(np.abs(run["theta"] - angle).max())
    assert 1e-5 < drift[0] < 1e-3
    assert drift[0] / drift[1] == pytest.approx(100.0, rel=0.05)


def test_scene_runs_and_is_checked():
    result = flexdyn.run(flexdyn.load_scene(SCENE, ["time.end=1.0"]))
    assert result.status == "ok" and "free_translation" in result.summary["terms"]
    with pytest.raises(SceneError) as error:
        flexdyn.load_scene(SCENE, ['hub.torque="prescribed"'])
    assert error.value.key == "hub.free"
    falling = flexdyn.run(flexdyn.load_scene(SCENE, ["time.end=1.0", "loads.gravity=[0.0, -9.81, 0.0]"]))
    assert "gravity" in falling.summary["terms"]
    with pytest.raises(SceneError) as error:
        flexdyn.run(flexdyn.load_scene(SCENE, ["loads.gravity=[0.0, 0.0, -9.81]"]))
    assert error.value.key == "loads.gravity"


def falling_body(stiffening=1.0, gravity=9.81):
    """Example 1's beam (4 modes) on a massless hub at G, gravity -Y in the plane."""
    section = Section(RHO, stiffening * E, stiffening * G, AREA, INERTIA, KAPPA)
    hub = hub_model("modes", 4, section=section, torque=TorqueLaw("constant", 0.0), hub_inertia=0.0)
    return FreeBeamModel(hub, 0.0, gravity=(0.0, -gravity))


def test_tangent_with_gravity():
    model = falling_body()
    rng = np.random.default_rng(3)
    state = [0.01 * rng.normal(size=model.ndof) for _ in range(3)]
    for x in state:
        x[-3:] = rng.normal(size=3)
    assert_tangent(model, 1.0, state, 1e-5, slice(-3, None))


def test_pinned_stiff_beam_swings_as_a_compound_pendulum():
    """G pinned (flexdyn.constraints), the beam hanging and released 0.01 rad from the vertical.

    The period of the uniform rod about its end, ``2 pi / w`` with
    ``w^2 = m g (L/2) / (rho A L^3/3 + rho I L)``, times the amplitude correction
    ``1 + theta0^2/16`` and the trapezoidal rule's elongation ``(w h/2) / atan(w h/2)``:
    5.1797766 s predicted, 5.1797768 s measured (the beam 10^4 times stiffer than Table 1's).
    """
    from flexdyn.models.constraints import Held, PrescribedCoordinates

    g, L, h, theta0 = 9.81, 10.0, 0.01, 0.01
    free = falling_body(1e4, g)
    pinned = PrescribedCoordinates(free, {-2: Held(), -1: Held()})
    q0 = np.zeros(pinned.ndof)
    q0[-1] = -np.pi / 2 + theta0
    t, swing = [0.0], [theta0]
    for s in integrate(pinned, Scheme.newmark(), q0, np.zeros(pinned.ndof), 0.0, 16.0, h):
        t.append(s.t)
        swing.append(s.q[-1] + np.pi / 2)
    t, swing = np.array(t), np.array(swing)
    i = np.nonzero(np.sign(swing[:-1]) != np.sign(swing[1:]))[0]
    crossings = t[i] - swing[i] * (t[i + 1] - t[i]) / (swing[i + 1] - swing[i])
    w = np.sqrt(RHO * AREA * L * g * L / 2 / (RHO * AREA * L ** 3 / 3 + RHO * INERTIA * L))
    predicted = 2 * np.pi / w * (1 + theta0 ** 2 / 16) * (w * h / 2) / np.arctan(w * h / 2)
    assert 2 * np.mean(np.diff(crossings)) == pytest.approx(predicted, rel=1e-6)


def test_free_fall_gains_momentum_m_g_t():
    """A spinning flexible body thrown in gravity: ``P(t) = P(0) + m g t`` (to 6e-7 of m g t_end) while
    it tumbles and vibrates; kinetic, elastic and potential energy together stay within 1e-4."""
    model = falling_body()
    model.velocity = np.array([1.0, 2.0])
    model.hub.initial_speed = 0.5
    q0, v0 = np.zeros(model.ndof), model.initial_velocity()
    t, P, energy = [0.0], [model.momentum(q0, v0)], [model.energy(q0, v0)]
    for s in integrate(model, Scheme.newmark(), q0, v0, 0.0, 5.0, 0.01):
        t.append(s.t)
        P.append(model.momentum(s.q, s.v))
        energy.append(model.energy(s.q, s.v))
    t, P, energy = np.array(t), np.array(P), np.array(energy)
    gained = model.mass * np.outer(t, model.gravity)
    assert np.abs(P - P[0] - gained).max() < 2e-6 * model.mass * 9.81 * 5.0
    assert np.ptp(energy) < 1e-4 * np.abs(energy).max()
