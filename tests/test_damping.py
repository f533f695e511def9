"""Structural damping (flexdyn.models.damping) against the closed form of a damped oscillator.

A cantilever (L = 1 m, a 20 mm square of aluminium, first bending frequency w_1 = 1.875^2 sqrt(EI / rho A
L^4) = 103.4 rad/s) is released from a small tip deflection and rings freely with no spin; the
trapezoidal rule adds no numerical damping.  The envelope of the tip's ``v`` decays as
``exp(-zeta w_n t)``, with ``zeta = alpha / (2 w_n) + beta w_n / 2`` for Rayleigh damping, or the modal
ratio given: the test measures ``zeta w_n`` from the largest value of each cycle (a least-squares line
through their logarithms, after the first 0.2 s, when the start's transient has died out: from 0.1 s
the solid's Rayleigh decay reads 1.4 % fast, from 0.2 s 0.55 %) and ``w_n`` from the up-crossings
(the damped frequency ``w_d`` over ``sqrt(1 - zeta^2)``), so that neither number comes from the code's own eigenvalues.  The modal
ratios are given for the six lowest modes (the square's lag and flap pairs and the next), so that the
undamped higher modes (2.5 % of the start) do not come to dominate the late peaks.

In a frame spinning at 150 rad/s the decay rate stays that of the body at rest, since the damping
matrix is the reference state's and acts on velocities relative to the frame.
"""

import numpy as np
import pytest

from flexdyn.analysis.simulate import run
from flexdyn.errors import SceneError
from flexdyn.models.registry import build_model
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.scene.scene import scene_from_dict

SIDE = 0.02


def cantilever(model, damping, **more):
    data = {"material": {"density": 2700.0, "young": 7.0e10, "poisson": 0.3},
            "body": {"length": 1.0, "area": SIDE ** 2, "inertia": SIDE ** 4 / 12.0},
            "motion": {"kind": "none"}, "initial": {"shape": "cantilever", "amplitude": 0.005},
            "time": {"end": 0.6, "step": 1.2e-3}, "integrator": {"kind": "newmark", "beta": 0.25, "gamma": 0.5},
            "damping": damping, "probes": {"tip": {"s": 1.0}}, **more}
    if model in ("solid", "reduced"):
        data["solid"] = {"elements": 8, "section": "rectangle"}
    return scene_from_dict(data)


def decay(t, x, start=0.2):
    """``(zeta w_n, w_d)`` of a decaying oscillation: the envelope's rate from each cycle's largest value
    (cycles between up-crossings of zero, from ``start``) and the damped frequency from the up-crossings."""
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    damped = 2 * np.pi * (len(crossings) - 1) / (crossings[-1] - crossings[0])
    peaks = [a + int(np.argmax(x[a:b])) for a, b in zip(up[:-1], up[1:]) if t[a] >= start]
    slope = np.polyfit(t[peaks], np.log(x[peaks]), 1)[0]
    return -slope, damped


def measured_and_expected(model, damping):
    """The damping ratio the run shows and the one the closed form gives at the run's frequency."""
    r = run(cantilever(model, damping), model=model, progress=False)
    rate, damped = decay(r.t, r.probes["tip"][:, 1])
    zeta = 0.0
    for _ in range(20):  # w_n = w_d / sqrt(1 - zeta^2), zeta of w_n: a fixed point
        natural = damped / np.sqrt(1.0 - zeta ** 2)
        zeta = (damping.get("alpha", 0.0) / (2 * natural) + damping.get("beta", 0.0) * natural / 2
                + (damping["ratios"][0] if "ratios" in damping else 0.0))
    return rate / natural, zeta, natural


RAYLEIGH = {"alpha": 4.0, "beta": 4e-4}  # zeta_1 = 0.0194 + 0.0207 = 0.040
MODAL = {"ratios": [0.04] * 6}


@pytest.mark.parametrize("model, damping, tolerance", [
    ("beam", RAYLEIGH, 0.003),  # measured +0.08 %
    ("beam", MODAL, 0.003),  # measured -0.16 %
    pytest.param("beam3d", RAYLEIGH, 0.003, marks=pytest.mark.slow),  # measured +0.08 %
    pytest.param("beam3d", MODAL, 0.008, marks=pytest.mark.slow),  # measured -0.56 %
    pytest.param("solid", RAYLEIGH, 0.008, marks=pytest.mark.slow),  # measured +0.55 %
    pytest.param("reduced", RAYLEIGH, 0.008, marks=pytest.mark.slow),  # measured +0.55 %
    pytest.param("reduced", MODAL, 0.005, marks=pytest.mark.slow),  # measured -0.32 %
])
def test_logarithmic_decrement(model, damping, tolerance):
    """The free vibration's decay rate is the closed form's ``zeta w_n``, on every flexible path."""
    zeta, expected, natural = measured_and_expected(model, damping)
    assert natural == pytest.approx(103.4, rel=0.015)  # Euler-Bernoulli's w_1 (the solid's is 1 % higher)
    assert zeta == pytest.approx(expected, rel=tolerance)


def test_undamped_scene_builds_no_damping():
    """Without [damping] no matrix is built and the residual is the model's own."""
    scene = cantilever("beam", {})
    assert build_model(scene, "beam", build_motion(scene)).damping is None


def test_damping_refusals():
    """The solid takes no modal ratios, a torque-driven hub and the rigid body no damping: exit 2 naming
    the key."""
    for model, damping, more, key in (("solid", MODAL, {}, "damping.ratios"),
                                      ("beam", {"alpha": 1.0}, {"hub": {"torque": "constant", "torque_value": 1.0,
                                                                       "inertia": 1.0}}, "damping.alpha")):
        scene = cantilever(model, damping, **more)
        with pytest.raises(SceneError) as info:
            build_model(scene, model, build_motion(scene))
        assert info.value.key == key


@pytest.mark.parametrize("damping, tolerance", [(MODAL, 0.005), (RAYLEIGH, 0.025)])
def test_spin_keeps_the_decay_rate_of_the_body_at_rest(damping, tolerance):
    """At a constant 150 rad/s the lag frequency rises from 103.1 to 119.9 rad/s, and the envelope's decay
    rate ``zeta w`` stays the body at rest's (``C`` is the reference state's): measured +0.04 % (modal) and
    +1.6 % (Rayleigh: the rotating mode shape's higher stiffness quotient), where a damping on the current
    tangent would decay at ``alpha / 2 + beta w(Omega)^2 / 2``, 18 % faster; the ratio falls as ``w_0 / w(Omega)``."""
    rest = run(cantilever("beam", damping), model="beam", progress=False)
    spin = run(cantilever("beam", damping, motion={"kind": "constant", "omega": 150.0}), model="beam", progress=False)
    (rate_rest, w_rest), (rate_spin, w_spin) = (decay(r.t, r.probes["tip"][:, 1]) for r in (rest, spin))
    assert w_spin / w_rest == pytest.approx(1.163, rel=2e-3)
    assert rate_spin == pytest.approx(rate_rest, rel=tolerance)
    if "alpha" in damping:
        current = damping["alpha"] / 2 + damping["beta"] * w_spin ** 2 / 2
        assert rate_spin < current / 1.1


def test_planar_beam_damps_on_the_compiled_loop():
    """The planar beam's compiled kernel carries ``C v``: it gives the numpy oracle's residual and tangent
    (to round-off, measured 2e-16), the frame states handed in (modes, a hub) stay undamped, and a damped
    run steps on the compiled loop."""
    scene = cantilever("beam", {**RAYLEIGH, "ratios": [0.01, 0.02]})
    model = build_model(scene, "beam", build_motion(scene))
    rng = np.random.default_rng(1)
    q, v, a = (1e-3 * rng.standard_normal(model.ndof) for _ in range(3))
    r, J = model.evaluate(0.3, q, v, a, 1.0, 2.0, 3.0)
    r_numpy, J_numpy = model.evaluate_reference(0.3, q, v, a, 1.0, 2.0, 3.0)
    kernel, data, header = model.compiled_kernel()
    r_loop, J_loop = np.empty(model.ndof), np.empty((model.ndof, model.ndof))
    kernel(0.3, q, v, a, 1.0, 2.0, 3.0, data, header, r_loop, J_loop)
    for other, J_other in ((r_numpy, J_numpy), (r_loop, J_loop)):
        assert np.abs(other - r).max() <= 1e-14 * np.abs(r).max()
        assert np.abs(J_other - J).max() <= 1e-14 * np.abs(J).max()
    undamped = model.evaluate_in_frame(model.motion.frame(0.3), q, v, a, 1.0, 2.0, 3.0)[0]
    assert np.abs(r - undamped - model.damping.C @ v).max() <= 1e-14 * np.abs(r).max()
    assert run(scene, model="beam", progress=False).summary["loop"] == "compiled"
