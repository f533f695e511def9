"""Frame indifference: the same physical motion described two ways gives the same motion of the body.

Both tests use the square-section solid of Example 1 (same EI about y and z; a structured mesh that a
quarter turn about x maps onto itself), shortened to a 1 s spin-up on 4 hex2 elements.
"""

import dataclasses
import math

import numpy as np
import pytest

from flexdyn.analysis.modes import modes
from flexdyn.analysis.simulate import run
from flexdyn.kinematics.motion import SpinUp, axis_rotation
from flexdyn.models.solid import SolidModel
from flexdyn.models.solid.mesh import beam_mesh, section
from flexdyn.scene import load_scene
from flexdyn.solvers.integrator import Scheme, StepStats, integrate

EX1 = "examples/weng1992_ex1.toml"
SHORT = ["time.end=0.3", "motion.spinup_time=1.0", "solid.elements=4", "solid.clamp=full",
         "output.plot=false"]


def test_spin_about_body_y_mirrors_the_spin_about_z():
    """A quarter turn about x takes y to z and z to -y, so a spin about +y is the spin about +z with
    (v, w) -> (-w, v) ... that is, the y run's tip w(t) is minus the z run's tip v(t), u the same."""
    scene = load_scene(EX1, SHORT)
    z = run(scene, model="solid").probes["tip"]
    y = run(scene.replace("motion.axis=[0.0, 1.0, 0.0]"), model="solid").probes["tip"]
    assert np.abs(z[:, 1]).max() > 1e-3
    scale = np.abs(z).max()
    np.testing.assert_allclose(y[:, 2], -z[:, 1], atol=1e-9 * scale)
    np.testing.assert_allclose(y[:, 0], z[:, 0], atol=1e-9 * scale)
    np.testing.assert_allclose(y[:, 1], z[:, 2], atol=1e-9 * scale)


def _history(scene, rotation):
    """Tip displacements of the scene's solid meshed turned by ``rotation``, spun about the turned z."""
    mesh = beam_mesh(scene)
    mesh = dataclasses.replace(mesh, doflocs=rotation @ mesh.doflocs)
    _, _, density = section(scene)
    motion = SpinUp(6.0, 1.0, axis=rotation @ [0.0, 0.0, 1.0])
    tip = rotation @ [scene.body.length, 0.0, 0.0]
    model = SolidModel(mesh, "hex2", density, scene.material.young, scene.poisson, motion,
                       {"root": "clamped"}, probes={"tip": ([tip], [1.0])})
    q0 = np.zeros(model.ndof)
    i = scene.integrator
    steps = integrate(model, Scheme.from_scene(i), q0, q0, 0.0, scene.time.end, scene.time.step, i.tolerance,
                      i.max_iterations, i.max_reductions, StepStats())
    return np.array([model.probe(s.q)[0] for s in steps])


def test_a_body_meshed_turned_with_its_axis_turned_moves_alike():
    """Turning the mesh and the spin axis by Q (40 degrees about (1, 2, 3)) turns the body-frame
    displacements by Q: u' = Q u at every step, to the Newton tolerance."""
    scene = load_scene(EX1, SHORT)
    Q = axis_rotation(np.array([1.0, 2.0, 3.0]) / math.sqrt(14), math.radians(40))
    plain, turned = _history(scene, np.eye(3)), _history(scene, Q)
    assert np.abs(plain[:, 1]).max() > 1e-4
    np.testing.assert_allclose(turned, plain @ Q.T, atol=1e-9 * np.abs(plain).max())


def test_modes_about_body_y_equal_those_about_z():
    """The square section's frequencies at a steady spin are the same whichever transverse axis it
    spins about (and differ from the fixed base's).  The yardstick is the eigensolver's own resolution:
    the split it reports of the two equal bending frequencies at rest (1e-6 to 1.5e-6 relative, measured,
    varying with the factorization's round-off), bounded by 1e-5 as in the whirl test below: two runs
    each within it agree within it too (2 x the measured split was too tight: 2.2e-6 against 2.0e-6 once)."""
    scene = load_scene(EX1, SHORT)
    z = modes(scene, "solid", omegas=[0.0, 4.0], count=4).frequencies
    y = modes(scene.replace("motion.axis=[0.0, 1.0, 0.0]"), "solid", omegas=[0.0, 4.0], count=4).frequencies
    resolution = abs(z[0, 1] - z[0, 0]) / z[0, 0]
    assert resolution < 1e-5
    np.testing.assert_allclose(y, z, rtol=1e-5)
    assert abs(z[1, 0] - z[0, 0]) > 1e-2 * z[0, 0]


def test_a_shaft_spun_about_its_own_axis_splits_into_forward_and_backward_whirl():
    """The square-section cantilever spun about its own axis x at Omega: in the rotating frame each pair
    of equal bending frequencies w splits into w - Omega and w + Omega (backward and forward whirl,
    zeta = v + i w obeys zeta'' + 2 i Omega zeta' + (w^2 - Omega^2) zeta = 0), the same w in inertial
    space -- up to the section's polar inertia, (r/L)^2 ~ 1e-6 here.  Measured: 8e-7 and 4e-6 of w,
    the eigensolver's resolution (it splits the pair at rest by 1.4e-6)."""
    scene = load_scene(EX1, SHORT + ["motion.axis=[1.0, 0.0, 0.0]"])
    omega = 1.5
    f = modes(scene, "solid", omegas=[0.0, omega], count=4).frequencies
    pair = f[0, 0]
    assert f[0, 1] == pytest.approx(pair, rel=1e-5)
    np.testing.assert_allclose(f[1, :2], [pair - omega, pair + omega], rtol=1e-5)
