"""A free-floating planar flexible body (flexdyn.hub.FreeBeamModel) against conservation laws and Eq. (59).

The torque- and force-free body conserves linear and angular momentum and
energy (to the trapezoidal rule's second order); with a stiffer and stiffer
beam its attitude approaches that of the rigid special case, which
:class:`flexdyn.rigid.RigidBody` integrates with the same mass, centre of mass
and inertia (and which turns at exactly its initial rate).
"""

import numpy as np
import pytest
from beam_helpers import AREA, E, G, INERTIA, KAPPA, RHO
from helpers import assert_tangent
from test_examples import ROOT
from test_hub import hub_model

import flexdyn
from flexdyn.beam.model import Section
from flexdyn.errors import SceneError
from flexdyn.hub import FreeBeamModel, TorqueLaw
from flexdyn.integrator import Scheme, integrate
from flexdyn.rigid import RigidBody, simulate

SCENE = ROOT / "examples" / "free_spinning_beam.toml"
SPIN, DRIFT = 2.0, (1.0, -2.0)


def free_body(stiffening=1.0, basis="modes", n=6, root=0.0, torque=0.0):
    """The body of free_spinning_beam.toml: 100 kg, 50 kg m^2 hub; the beam ``stiffening`` times stiffer."""
    section = Section(RHO, stiffening * E, stiffening * G, AREA, INERTIA, KAPPA)
    hub = hub_model(basis, n, section=section, torque=TorqueLaw("constant", torque), hub_inertia=50.0,
                    initial_speed=SPIN, root=root)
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
    model = free_body(basis=basis, n=4, root=0.5, torque=3.0)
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
