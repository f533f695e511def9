"""Gravity and base translation (Eqs. 36, 44) on both paths, against closed forms."""

import numpy as np
import pytest

import flexdyn
from flexdyn.solvers.equilibrium import static_equilibrium
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

EX1 = "examples/weng1992_ex1.toml"
RHO_A, EI, L = 1.2, 1.4e4, 10.0


LOADS = ["loads.gravity=[0.0, -9.81, 0.0]", "motion.base_acceleration=[0.0, 9.81, 0.0]"]
SAG = -RHO_A * 9.81 * L**4 / (8 * EI)  # Euler-Bernoulli tip deflection under a uniform load


def sag(model, load, *extra):
    scene = flexdyn.load_scene(EX1, overrides=["motion.kind='none'", "terms.strain='linear'", load, *extra])
    m = build_model(scene, model, build_motion(scene))
    assert ("gravity" if "gravity" in load else "base_translation") in m.terms
    return m.probe(static_equilibrium(m))[0, 1]


@pytest.mark.parametrize("load", LOADS)
def test_beam_sags_under_gravity_or_an_accelerating_base(load):
    """A uniform inertial load rho A g on a fixed base: tip v = -q L^4 / 8 EI.

    Gravity -9.81 along y and a base accelerating at +9.81 along y load the beam alike
    (Eq. 44).  Linear strain; the Timoshenko shear adds 4 EI / (k G A L^2) = 6.7e-5.
    """
    assert sag("beam", load) == pytest.approx(SAG, rel=1e-4)


@pytest.mark.parametrize("load", LOADS)
def test_solid_sags_under_gravity_or_an_accelerating_base(load):
    """The same on the solid (sliding clamp, hex2): measured -0.226 % at 20 elements and
    -0.068 % at 40 (order 1.7, as for the tip load): the error falls and ends below 0.1 %."""
    errors = [sag("solid", load, f"solid.elements={n}", 'solid.clamp="sliding"') / SAG - 1 for n in (20, 40)]
    assert -1e-3 < errors[1] < 0 and abs(errors[1]) < 0.5 * abs(errors[0])


@pytest.mark.parametrize("model", ["beam", "solid"])
def test_gravity_turns_with_the_frame(model):
    """A quarter turn about z brings the body's x axis onto inertial Y: gravity -9.81 along Y
    then has body components A g = (-9.81, 0, 0), and the frame acceleration of Eq. (44),
    A r_G'' - A g, is (+9.81, 0)."""
    scene = flexdyn.load_scene(EX1, overrides=["motion.kind='constant'", "motion.omega=0.5",
                                              "loads.gravity=[0.0, -9.81, 0.0]", "solid.elements=4"])
    m = build_model(scene, model, build_motion(scene))
    t = (np.pi / 2) / 0.5
    e = m.frame_acceleration(t) if model == "beam" else m._frame_matrices(t)[3]
    assert np.allclose(np.asarray(e)[:2], [9.81, 0.0], atol=1e-12)
