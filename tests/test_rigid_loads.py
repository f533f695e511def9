"""The rigid path's loads and base motion (``flexdyn run --model rigid``, Eq. 59) against closed forms.

The box of examples/rigid_box_flip.toml (1 m x 0.5 m x 0.25 m, 375 kg, G at the centre of the end
face x = 0, the tip face at x = 1 m) at rest: a force through the centre of mass translates it by
``F t^2 / 2m``; a follower force across the tip turns the pinned box at ``L F / I_zz``; a dead one
swings it as the pendulum ``I_zz theta'' = L F cos(theta)``; a base acceleration is gravity of the
opposite sign in the base's frame.
"""

from pathlib import Path

import numpy as np
import pytest
from helpers import fd_jacobian
from scipy.integrate import solve_ivp

import flexdyn
from flexdyn.kinematics.rotations import rotation
from flexdyn.models.rigid import RigidBody

SCENE = Path(__file__).resolve().parents[1] / "examples" / "rigid_box_flip.toml"
MASS, LENGTH = 375.0, 1.0
I_ZZ = MASS * (1 / 3 + 0.25 / 12)  # about G: L^2/3 + d^2/12, d = 0.5 m
AT_REST = ["rigid.angular_velocity=[0.0, 0.0, 0.0]", "time.end=1.0", "time.step=0.05", "probes.tip.s=1.0"]


def rigid_run(*overrides, pinned=False):
    scene = flexdyn.load_scene(SCENE, [*AT_REST, f"rigid.pinned={str(pinned).lower()}", *overrides])
    result = flexdyn.run(scene, model="rigid", progress=False)
    assert result.status == "ok"
    return result.t, result.probes["tip"]


def test_tangent_with_follower_and_dead_loads_and_a_moving_base_matches_finite_differences():
    rng = np.random.default_rng(2)
    for pinned in (False, True):
        body = RigidBody(2.5, np.diag([1.0, 2.0, 3.0]) + 0.2, center=(0.1, -0.2, 0.3),
                         attitude=rotation(np.array([0.7, -1.9, 2.4])), gravity=(0.0, 0.0, -9.81),
                         force=(1.0, 2.0, 3.0), torque=(0.1, 0.2, 0.3), pinned=pinned,
                         follower_force=(-2.0, 0.5, 1.5), dead_loads=((0.3, -1.0, 2.0), rng.normal(size=(3, 3))),
                         base_acceleration=lambda t: np.array([np.sin(t), 0.5, -1.0]))
        state = [0.5 * rng.normal(size=body.ndof) for _ in range(3)]
        for which, coefficients in enumerate(np.eye(3)):
            J = body.evaluate(0.7, *state, *coefficients)[1]
            D = fd_jacobian(body, 0.7, state, which, 1e-6)
            assert np.abs(J - D).max() < 1e-7 * max(1.0, np.abs(J).max())


@pytest.mark.parametrize("frame", ["body", "inertial"])
def test_an_axial_tip_force_translates_the_free_box_by_f_t2_over_2m(frame):
    """The force at the tip face's centre lies on the axis through the centre of mass: no moment.
    Measured: 7e-18 m against 2.7e-2 m (Newmark is exact for a constant acceleration)."""
    t, tip = rigid_run("loads.tip_force=[20.0, 0.0, 0.0]", f"loads.frame={frame}")
    np.testing.assert_allclose(tip[:, 0], 20.0 * t**2 / (2 * MASS), rtol=0, atol=1e-12)
    assert np.abs(tip[:, 1:]).max() < 1e-12


def test_a_line_load_translates_the_free_box_by_q_l_t2_over_2m():
    """The line load's resultant q L acts at the centre of mass; measured 1e-17 m against 4e-2 m."""
    t, tip = rigid_run("loads.line_load=[0.0, 0.0, -30.0]")
    np.testing.assert_allclose(tip[:, 2], -30.0 * LENGTH * t**2 / (2 * MASS), rtol=0, atol=1e-12)


def test_a_follower_tip_force_turns_the_pinned_box_at_l_f_over_i():
    """A follower force across the tip keeps its moment L F about the pin: theta = L F t^2 / (2 I_zz);
    the tip at (1, 0, 0) moves by (cos theta - 1, sin theta, 0).  Measured: 8e-16 relative."""
    force = 50.0
    t, tip = rigid_run(f"loads.tip_force=[0.0, {force}, 0.0]", pinned=True)
    theta = np.arctan2(tip[:, 1], LENGTH + tip[:, 0])
    np.testing.assert_allclose(theta, LENGTH * force * t**2 / (2 * I_ZZ), rtol=1e-9, atol=1e-14)


def test_a_dead_tip_force_swings_the_pinned_box_as_a_pendulum():
    """A dead force F along Y at the tip: I_zz theta'' = L F cos(theta), against scipy's solve_ivp
    (rtol 1e-11).  Measured with h = 0.01 s: 3.85e-5 rad (the trapezoidal rule, second order) over a
    1.4 rad swing; h = 0.005 s gives 9.6e-6 rad."""
    force = 400.0
    errors = []
    for step in (0.01, 0.005):
        t, tip = rigid_run(f"loads.tip_force=[0.0, {force}, 0.0]", "loads.frame=inertial", f"time.step={step}",
                           pinned=True)
        theta = np.unwrap(np.arctan2(tip[:, 1], LENGTH + tip[:, 0]))
        exact = solve_ivp(lambda _, y: [y[1], LENGTH * force * np.cos(y[0]) / I_ZZ], (0.0, t[-1]), [0.0, 0.0],
                          t_eval=t, rtol=1e-11, atol=1e-13).y[0]
        errors.append(np.abs(theta - exact).max())
        assert theta[-1] > 0.5
    assert errors[0] < 5e-5 and errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)


def test_a_base_acceleration_is_gravity_of_the_opposite_sign():
    """In a base falling with gravity the free box stays put; a base accelerating by a alone leaves it
    behind by -a t^2 / 2."""
    _, tip = rigid_run("loads.gravity=[0.0, 0.0, -9.81]", "motion.base_acceleration=[0.0, 0.0, -9.81]")
    assert np.abs(tip).max() < 1e-12
    t, tip = rigid_run("motion.base_acceleration=[2.0, 0.0, 0.0]")
    np.testing.assert_allclose(tip[:, 0], -2.0 * t**2 / 2, rtol=0, atol=1e-12)


def test_a_shaking_base_leaves_the_free_box_at_a_omega_t_minus_a_sin_omega_t():
    """Base path X = a sin(w t): the box at rest relative to the base at t = 0 moves by
    a w t - a sin(w t) in the base's frame, to the trapezoidal rule's second order: measured
    2.29e-5 m with h = 0.01 s and 5.73e-6 m with h = 0.005 s, against a 0.063 m motion."""
    a, w = 0.01, 2 * np.pi
    errors = []
    for step in (0.01, 0.005):
        t, tip = rigid_run("base.kind=harmonic", f"base.amplitude=[{a}, 0.0, 0.0]", "base.frequency=[1.0, 0.0, 0.0]",
                           f"time.step={step}")
        errors.append(np.abs(tip[:, 0] - (a * w * t - a * np.sin(w * t))).max())
    assert errors[0] < 3e-5 and errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
