"""Loads in 3D on the solid: any direction, follower or dead, tractions on named boundaries (Eqs. 36, 39)."""

import numpy as np
import pytest

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.solvers.equilibrium import static_equilibrium

EX1 = "examples/weng1992_ex1.toml"
RHO_A, EI, L = 1.2, 1.4e4, 10.0
SIDE = (12 * 2e-7) ** 0.25  # the generated square section of the same EI
EA = 7e10 * SIDE ** 2
FIXED = ["motion.kind='none'", "terms.strain='linear'", 'solid.clamp="sliding"', "solid.elements=20"]


def tip(*overrides, t=0.0):
    scene = flexdyn.load_scene(EX1, overrides=[*FIXED, *overrides])
    m = build_model(scene, "solid", build_motion(scene))
    return m, m.probe(static_equilibrium(m, t))[0]


def test_gravity_along_z_sags_the_solid():
    """The case the planar beam refuses: gravity along Z (the spin axis) sags the square section
    along z by the Euler-Bernoulli -rho A g L^4 / (8 EI) (hex2 at 20 elements: 0.23 % short, as along y)."""
    m, d = tip("loads.gravity=[0.0, 0.0, -9.81]")
    assert "gravity" in m.terms
    assert d[2] / (-RHO_A * 9.81 * L ** 4 / (8 * EI)) - 1 == pytest.approx(-2.3e-3, abs=1e-3)
    assert abs(d[1]) < 1e-9 * abs(d[2])


def test_three_component_tip_force_and_a_named_traction():
    """A tip force along z: w = F L^3 / (3 EI); the same force as a traction on the boundary "tip" is the
    same load (the generated mesh's section is 12 I ^ 1/4 square)."""
    F = 0.01
    _, d = tip(f"loads.tip_force=[0.0, 0.0, {F}]")
    assert d[2] / (F * L ** 3 / (3 * EI)) - 1 == pytest.approx(0.0, abs=3e-3)
    _, e = tip(f"loads.traction={{tip = [0.0, 0.0, {F / SIDE ** 2}]}}")
    np.testing.assert_allclose(e, d, rtol=1e-10, atol=1e-15)


def test_dead_load_stays_put_while_the_body_turns():
    """After a rest-to-rest slew of 90 degrees about z the body's x axis lies along inertial Y: a dead
    force F along inertial Y pulls the tip axially (u = F L / EA of the square section, no bending) while
    the same follower force bends it (v = F L^3 / (3 EI))."""
    F = 0.01
    slew = ["motion.kind='slew'", f"motion.slew_angle={np.pi / 2}", "motion.slew_time=1.0",
            f"loads.tip_force=[0.0, {F}, 0.0]"]
    _, follower = tip(*slew, t=2.0)
    _, dead = tip(*slew, "loads.frame='inertial'", t=2.0)
    assert follower[1] / (F * L ** 3 / (3 * EI)) - 1 == pytest.approx(0.0, abs=3e-3)
    assert dead[0] / (F * L / EA) - 1 == pytest.approx(0.0, abs=3e-3)
    assert abs(dead[1]) < 1e-6 * abs(follower[1])


def test_traction_on_an_unknown_boundary_names_the_key():
    with pytest.raises(flexdyn.SceneError) as error:
        tip("loads.traction={top = [0.0, 0.0, 1.0]}")
    assert error.value.key == "loads.traction.top" and "root, tip" in error.value.message
