"""The reduced solid (--model reduced) against numbers from outside the code.

* Hodges & Rutkowski (1981): the flapwise (out of the plane of rotation, w) frequency of a uniform
  rotating cantilever, from the reduced model of Example 1's square-section solid spun about z,
  against the published table (the same values and non-dimensionalization as tests/test_modes.py);
* the gyroscopic flap of a spinning blade under a steady yaw rate (issue 12) on the reduced path:
  the quasi-static 1/rev amplitude 11 rho A p Omega L^5 / (60 EI), and the full solid's run on the
  same mesh.
"""

import math
from pathlib import Path

import numpy as np
import pytest

import flexdyn
from test_modes import ETA, FLAP1, nondimensional

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1 = EXAMPLES / "weng1992_ex1.toml"


@pytest.mark.parametrize("k", [2, 4, 6])
def test_rotating_cantilever_flapwise_from_the_reduced_solid(k):
    """40 hex2 elements, sliding clamp, the basis about the steady spin at the speed of the table's
    ``eta`` (``reduced.speed``).  Flapwise motion (z) is not coupled to the axial and in-plane motion
    by the Coriolis force of a spin about z, so the basis's flap mode is the full solid's linearized
    one and the reduced frequency is the solid's: tolerance 0.05 %, the solid's discretization error
    at rest on 40 elements (0.036 %, tests/test_modes.py), plus the table's rounding.  The in-plane
    mode (the first frequency) against sqrt(flap^2 - eta^2) at eta = 2 and 4 with the solid's
    tolerance (plus 1e-4 for the Coriolis shift, which grows with the speed)."""
    scale = nondimensional(10.0)
    eta = ETA[k]
    scene = flexdyn.load_scene(EX1, **{"solid.elements": 40, "solid.clamp": "sliding",
                                       "reduced.speed": eta / scale, "reduced.modes": 4})
    r = flexdyn.modes(scene, model="reduced", omegas=[eta / scale], count=2)
    assert r.dofs <= 30
    flap, in_plane = FLAP1[k], np.sqrt(FLAP1[k] ** 2 - eta ** 2)
    assert r.frequencies[0, 1] * scale == pytest.approx(flap, rel=5e-4 + 0.5e-4 / flap)
    if eta <= 4:
        assert r.frequencies[0, 0] * scale == pytest.approx(in_plane, rel=6e-4 + 0.5e-4 / in_plane)


def _yaw_amplitude(model):
    """Example yawing_blade (8 hex2, linear strain), the last revolution before 3.26 s: the 1/rev tip
    flap amplitude (m), the formula's value (m) and the run's coordinate count."""
    scene = flexdyn.load_scene(EXAMPLES / "yawing_blade.toml", ["terms.strain=linear", "time.end=3.26",
                                                                "output.plot=false"])
    m, rho_a, ei, length = scene.motion, 7800 * 4e-4, 2e11 * scene.body.inertia, scene.body.length
    result = flexdyn.run(scene, model=model)
    assert result.status == "ok"
    t, w = result.t, result.probes["tip"][:, 2]
    last = t >= t[-1] - 2 * math.pi / m.omega
    omega_f = 1.8751040687 ** 2 * math.sqrt(ei / (rho_a * length ** 4))
    expected = 11 * rho_a * m.precession_rate * m.omega * length ** 5 / (60 * ei) / (1 - (m.omega / omega_f) ** 2)
    return (w[last].max() - w[last].min()) / 2, expected, result.summary["dofs"]


@pytest.mark.slow
def test_yawing_blade_flap_on_the_reduced_path():
    """The gyroscopic flap of tests/test_motion_verification.py on the reduced path, same scene and
    the same 1 % tolerance against 11 rho A p Omega L^5 / (60 EI) times the first mode's dynamic
    factor (the formula is the quasi-static Euler-Bernoulli flap; the run keeps the transients of the
    spin-up and the yaw ramp, shear and the mesh's discretization).  Against the full solid on the
    same mesh: the basis holds the first two flap modes, so the static response to the triangular
    gyroscopic load misses the higher modes' share, below (omega_1 / omega_3)^2 = 3.3e-3 times the
    third mode's participation: tolerance 1e-3 (measured 1.6e-4; 0.56 % and 0.54 % short of the
    formula)."""
    reduced, expected, dofs = _yaw_amplitude("reduced")
    solid, _, _ = _yaw_amplitude("solid")
    assert dofs <= 30
    assert reduced / expected - 1 == pytest.approx(0.0, abs=1e-2)
    assert reduced / solid - 1 == pytest.approx(0.0, abs=1e-3)


def _peaks(path, model, probe, **overrides):
    """The run's largest |u|, |v|, |w| of ``probe`` (signed, m) and its coordinate count."""
    result = flexdyn.run(flexdyn.load_scene(path, **{"output.plot": False, **overrides}), model=model)
    assert result.status == "ok"
    history = result.probes[probe]
    return history[np.abs(history).argmax(axis=0), [0, 1, 2]], result.summary["dofs"]


@pytest.mark.slow
def test_example2_peak_against_the_full_solid():
    """Example 2 (pinned-pinned, the spin-up to 2.219 rad/s, HHT) on 8 hex2 elements, step 0.02 s,
    0-10 s (the peak at 7.6 s): the reduced peak mid-span v within 0.1 % of the full solid's on the
    same mesh and step (issue 14's goal for Example 1), with 6 and 8 modes (measured 4.6e-4 and
    6.1e-5).  The default 4 modes are 1.0 % off: the spin-up's Euler load, linear in x, excites the
    pinned beam's antisymmetric second bending mode, whose lag needs the third pair."""
    overrides = {"solid.elements": 8, "time.step": 0.02, "time.end": 10.0}
    EX2 = EXAMPLES / "weng1992_ex2.toml"
    full = _peaks(EX2, "solid", "mid", **overrides)[0][1]
    errors = [_peaks(EX2, "reduced", "mid", **overrides, **{"reduced.modes": m})[0][1] / full - 1 for m in (6, 8)]
    assert np.all(np.abs(errors) < 1e-3)
    assert abs(errors[1]) < abs(errors[0])


TWISTED = EXAMPLES / "twisted_blade.toml"


@pytest.mark.slow
def test_twisted_plate_run_against_the_full_solid():
    """The pre-twisted plate (meshes/twisted_plate_hex.msh, 3240 unknowns) spun up to 30 rad/s, 0-0.6 s:
    the twist couples the in-plane Euler load into flap, and the reduced tip's peak lag (v) and flap
    (w) are within 0.1 % of the full solid's (the issue's standard for Example 1)."""
    full, _ = _peaks(TWISTED, "solid", "tip", **{"time.end": 0.6})
    reduced, dofs = _peaks(TWISTED, "reduced", "tip", **{"time.end": 0.6})
    assert dofs <= 30
    np.testing.assert_allclose(reduced[1:], full[1:], rtol=1e-3)


@pytest.mark.slow
def test_twisted_plate_campbell_against_the_full_solid():
    """The twisted plate's Campbell diagram, its four lowest frequencies at 0, 20, 40 and 60 rad/s
    (past the first flap frequency at rest, 52 rad/s): the reduced model (8 modes about rest) against
    the full solid's sweep on the same mesh, within 1e-4 (measured 1.5e-5 at 60 rad/s, 3e-9 at rest;
    the full solid's conditioning floor is ~1e-5)."""
    scene = flexdyn.load_scene(TWISTED, **{"reduced.modes": 8})
    full = flexdyn.modes(scene, model="solid", omegas="0:60:4", count=4).frequencies
    reduced = flexdyn.modes(scene, model="reduced", omegas="0:60:4", count=4)
    assert reduced.dofs <= 50
    np.testing.assert_allclose(reduced.frequencies, full, rtol=1e-4)
