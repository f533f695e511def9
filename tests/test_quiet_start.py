"""A quiet start (``initial.state = "static"`` or ``"steady"``): a run that begins in equilibrium stays there.

* a cantilever under a constant tip load P (L = 1 m, a 20 mm aluminium square, P = 5 N), started from
  its static equilibrium, does not ring: the tip's history is constant to round-off (measured spreads
  of 1e-15 to 1e-11 of the deflection; from rest it swings between 0 and twice the deflection), and
  equals Timoshenko's closed form ``P L^3 / 3 EI + P L / k G A`` (1.7863 mm) on the beams, the solid
  1.6 % stiffer (8 quadratic hexahedra, its root fully clamped);
* Example 1 at its constant 6 rad/s, started steady, stays steady, with and without structural
  damping (which acts on velocities relative to the body frame only): the tip's stretch is the
  spinning bar's ``rho A Omega^2 L^3 / 3 E A'`` (``A'`` the section that carries it: body.area on the
  beams, the solid's default square of side (12 I)^(1/4) with its density scaled to keep rho A) to
  the second-order terms it leaves out (rho Omega^2 L^2 / E = 1.5e-4).
"""

from pathlib import Path

import numpy as np
import pytest

from flexdyn.analysis.simulate import run
from flexdyn.errors import SceneError
from flexdyn.scene import load_scene
from flexdyn.scene.scene import scene_from_dict

EX1 = Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml"
E, RHO, SIDE, L, P = 7.0e10, 2700.0, 0.02, 1.0, 5.0
TIMOSHENKO = P * L ** 3 / (3 * E * SIDE ** 4 / 12) + P * L / (5 / 6 * E / 2.6 * SIDE ** 2)


def loaded_cantilever(model, state):
    data = {"material": {"density": RHO, "young": E, "poisson": 0.3},
            "body": {"length": L, "area": SIDE ** 2, "inertia": SIDE ** 4 / 12},
            "motion": {"kind": "none"}, "initial": {"state": state}, "loads": {"tip_force": [0.0, P]},
            "time": {"end": 0.1, "step": 1e-3}, "integrator": {"kind": "newmark", "beta": 0.25, "gamma": 0.5},
            "probes": {"tip": {"s": L}}}
    if model in ("solid", "reduced"):
        data["solid"] = {"elements": 8, "section": "rectangle"}
    return scene_from_dict(data)


@pytest.mark.parametrize("model, gap", [("beam", 1e-6), ("beam3d", 1e-5), ("solid", 0.02), ("reduced", 0.02)])
def test_static_start_stays_still(model, gap):
    """Beam 1.786271 mm (Timoshenko to 1e-7), beam3d -3e-6, the solid and the reduced solid -1.61 %; the
    spread of the history at most 1e-10 of the deflection (measured 6e-13, 4e-11, 7e-15, 7e-16)."""
    v = run(loaded_cantilever(model, "static"), model=model, progress=False).probes["tip"][:, 1]
    assert np.ptp(v) <= 1e-10 * abs(v[0])
    assert v[0] == pytest.approx(TIMOSHENKO, rel=gap)


def test_rest_start_rings():
    """The same load from rest swings the tip between 0 and about twice the static deflection."""
    v = run(loaded_cantilever("beam", "rest"), model="beam", progress=False).probes["tip"][:, 1]
    assert np.ptp(v) == pytest.approx(2 * TIMOSHENKO, rel=0.05)


@pytest.mark.parametrize("model", ["beam", "beam3d", "solid"])
@pytest.mark.parametrize("damping", [[], ["damping.alpha=0.5", "damping.beta=1e-3"]])
def test_steady_start_stays_steady(model, damping):
    """Tip stretch 5.1427e-4 m (beam), 5.1432e-4 m (beam3d), 1.3279e-4 m (solid), each within 1e-4 of the
    closed form; the spread of u and v at most 1e-15 m (measured 1e-17 and below)."""
    small = ["solid.elements=4"] if model == "solid" else []
    scene = load_scene(EX1, ["motion.kind='constant'", "initial.state='steady'", "time.end=2.0", "time.step=0.01",
                             *small, *damping])
    tip = run(scene, model=model, progress=False).probes["tip"]
    b, m = scene.body, scene.material
    carried = b.area if model != "solid" else np.sqrt(12.0 * b.inertia)
    stretch = m.density * b.area * scene.motion.omega ** 2 * b.length ** 3 / (3 * m.young * carried)
    assert tip[0, 0] == pytest.approx(stretch, rel=1e-4)
    assert np.ptp(tip[:, 0]) < 1e-15 and np.ptp(tip[:, 1]) < 1e-15


@pytest.mark.parametrize("overrides, key", [
    (["initial.state='steady'"], "initial.state"),  # Example 1 spins up from rest
    (["motion.kind='constant'", "initial.state='static'"], "initial.state"),
    (["initial.state='static'", "initial.shape='cantilever'", "initial.amplitude=0.1"], "initial.state"),
])
def test_quiet_start_refusals(overrides, key):
    with pytest.raises(SceneError) as info:
        run(load_scene(EX1, overrides), model="beam", progress=False)
    assert info.value.key == key


def test_a_system_refuses_a_quiet_start():
    scene = load_scene(EX1.parent / "rotor3.toml", ["initial.state='static'", "time.end=0.01"])
    with pytest.raises(SceneError) as info:
        run(scene, model="system", progress=False)
    assert info.value.key == "initial.state"
