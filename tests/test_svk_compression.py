"""Saint Venant-Kirchhoff's known weakness in compression, and large rotation, shown, not hidden.

A unit cube (one hex2 element, sliding root: a homogeneous uniaxial state) under a nominal
compressive tip traction N/A.  SVK's uniaxial stress is S11 = E E11 with the Green strain
E11 = (l^2 - 1)/2, so the nominal stress is P11 = E l (l^2 - 1)/2: it peaks in compression at
the stretch l = 1/sqrt(3), at |P11| = E/(3 sqrt 3) = 0.192 E, and then falls to zero as
l -> 0.  Below the peak the static solution matches that closed form to round-off; past it
no physical equilibrium exists, and Newton converges to the spurious root l = -1.16: the
element turned inside out (det F < 0), which an SVK body admits.
"""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import flexdyn
from flexdyn.solvers.equilibrium import static_equilibrium
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

EX1 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex1.toml")
E = 7.0e10


def _cube(nominal):
    scene = flexdyn.load_scene(EX1, overrides=["motion.kind=none", "body.length=1", "body.area=1",
                                               f"body.inertia={1 / 12}", "solid.elements=1", "solid.clamp=sliding",
                                               "probes.tip.s=1.0", f"loads.tip_force=[{nominal * E}, 0.0]"])
    system = build_model(scene, "solid", build_motion(scene))
    q = static_equilibrium(system, 0.0, None, 1e-12, 50)
    return 1.0 + system.probe(q)[0, 0]  # the stretch of the unit cube


@pytest.mark.parametrize("nominal", [-0.05, -0.15, -0.19])
def test_compression_below_the_limit_matches_the_closed_form(nominal):
    exact = brentq(lambda s: s * (s * s - 1) / 2 - nominal, 1 / math.sqrt(3), 1.0)
    assert _cube(nominal) == pytest.approx(exact, rel=1e-9)


def test_past_the_limit_the_only_equilibrium_is_inverted():
    limit = 1 / (3 * math.sqrt(3))
    assert limit == pytest.approx(0.19245, rel=1e-4)
    stretch = _cube(-0.2)
    roots = np.roots([0.5, 0.0, -0.5, 0.2])  # l^3/2 - l/2 + 0.2 = 0: one real root, negative
    real = roots[np.abs(roots.imag) < 1e-12].real
    assert real.size == 1 and real[0] < 0
    assert stretch == pytest.approx(real[0], rel=1e-9)  # measured -1.1597: the cube turned inside out


def _elastica(P, EI, L):
    """Tip displacements (u, v) and rotation of the inextensible elastica under a fixed-direction tip load."""
    from scipy.integrate import solve_bvp

    s = np.linspace(0.0, L, 201)
    f = lambda s, y: np.vstack([y[1], -(P / EI) * np.cos(y[0]), np.sin(y[0]), np.cos(y[0]) - 1.0])
    bc = lambda a, b: np.array([a[0], b[1], a[2], a[3]])
    sol = solve_bvp(f, bc, s, np.zeros((4, s.size)), tol=1e-10)
    assert sol.success
    return sol.y[3, -1], sol.y[2, -1], sol.y[0, -1]


@pytest.mark.slow
def test_large_rotation_against_the_elastica():
    """Example 1's cantilever under a 300 N tip load: the elastica turns the tip by 46.8 degrees
    (v = 5.130 m, u = -1.752 m).  The solid on 20 hex2 elements is within 1.5 % in v and 3 % in u
    (measured -1.4 %, -2.9 %): bending keeps the fibre strains near 0.2 %, far from the SVK limit
    above.  The beam of Eq. (67) is a moderate-rotation model and is 32 % long in v (u 2.3 times
    the elastica's): this is where it stops being valid."""
    u, v, theta = _elastica(300.0, 7e10 * 2e-7, 10.0)
    assert math.degrees(theta) > 45.0
    tips = {}
    for model, extra in (("beam", []), ("solid", ["solid.elements=20"])):
        scene = flexdyn.load_scene(EX1, overrides=["motion.kind=none", "loads.tip_force=[0.0, 300.0]", *extra])
        system = build_model(scene, model, build_motion(scene))
        tips[model] = system.probe(static_equilibrium(system, 0.0, None, 1e-10, 100))[0]
    assert tips["solid"][1] == pytest.approx(v, rel=0.015) and tips["solid"][0] == pytest.approx(u, rel=0.03)
    assert tips["beam"][1] > 1.2 * v and tips["beam"][0] < 2 * u


def _suddenly_compressed_cube(nominal, tmp_path):
    """The unit cube loaded suddenly at its tip by the nominal stress ``nominal E``, 2 ms in time."""
    from flexdyn.cli import main

    return main(["run", EX1, "--model", "solid", "--out", str(tmp_path), "--quiet",
                 "--set", "motion.kind='none'", "--set", "body.length=1", "--set", "body.area=1",
                 "--set", f"body.inertia={1 / 12}", "--set", "solid.elements=1", "--set", "solid.clamp='sliding'",
                 "--set", "probes.tip.s=1.0", "--set", f"loads.tip_force=[{nominal * E}, 0.0]",
                 "--set", "time.end=0.002", "--set", "time.step=1e-5", "--set", "limits.max_displacement=5"])


def test_a_run_that_turns_an_element_inside_out_fails(tmp_path):
    """Past the compression limit (0.3 E > 0.192 E, suddenly applied) the cube collapses through zero
    stretch: without the check the run reported ``ok`` with the tip at -2.7 m on a 1 m cube.  It now
    fails (exit 3) at the step where det F first drops to or below zero, saying why; the history
    keeps the steps before it.  At 0.05 E, below the limit, the same run is ``ok``."""
    import json

    assert _suddenly_compressed_cube(-0.3, tmp_path / "past") == 3
    summary = json.loads((tmp_path / "past" / "summary.json").read_text())
    assert summary["status"] == "failed" and "inside out" in summary["message"]
    history = np.loadtxt(tmp_path / "past" / "history.csv", delimiter=",", skiprows=1)
    assert history[:, 1].min() > -1.0  # the recorded stretch 1 + u stayed positive
    assert _suddenly_compressed_cube(-0.05, tmp_path / "below") == 0
