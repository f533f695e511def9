"""The general motions against numbers from outside the code: the gyroscopic flap of a yawing blade,
a cantilever on a shaking base, and the residual vibration after a rest-to-rest slew."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.analysis.simulate import run
from flexdyn.kinematics.motion import Slew
from flexdyn.scene import load_scene
from flexdyn.solvers.integrator import Scheme, StepStats, integrate

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
L, RHO_A, EI = 10.0, 1.2, 1.4e4  # Example 1's beam


def cantilever_mode(n, length):
    """Euler-Bernoulli cantilever mode n (0-based): ``(beta, phi)``, phi(x) with phi(L) = +-2."""
    bl = brentq(lambda b: math.cos(b) * math.cosh(b) + 1, (n + 0.3) * math.pi, (n + 0.7) * math.pi)
    b = bl / length
    sigma = (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))
    return b, lambda x: np.cosh(b * x) - np.cos(b * x) - sigma * (np.sinh(b * x) - np.sin(b * x))


@pytest.mark.slow
def test_yawing_blade_flaps_by_the_quasi_static_gyroscopic_amplitude():
    """A spin Omega about z with a yaw p about inertial Y gives a point at radius x the out-of-plane
    acceleration 2 p Omega x cos(Omega t); for a stiff blade the 1/rev tip flap is the cantilever's static
    deflection under that triangular load, 11 rho A p Omega L^5 / (60 EI), times the dynamic factor
    1 / (1 - (Omega / omega_f)^2) (omega_f = 1.8751^2 sqrt(EI / rho A L^4)).  Linear strain (no
    centrifugal stiffening); measured 0.54 % short on 8 hex2 elements with the sliding clamp."""
    scene = load_scene(EXAMPLES / "yawing_blade.toml", ["terms.strain=linear", "time.end=3.26",
                                                        "output.plot=false"])
    m, rho_a, ei, length = scene.motion, 7800 * 4e-4, 2e11 * scene.body.inertia, scene.body.length
    result = run(scene, model="solid")
    t, w = result.t, result.probes["tip"][:, 2]
    last = t >= t[-1] - 2 * math.pi / m.omega
    amplitude = (w[last].max() - w[last].min()) / 2
    omega_f = 1.8751040687 ** 2 * math.sqrt(ei / (rho_a * length ** 4))
    expected = 11 * rho_a * m.precession_rate * m.omega * length ** 5 / (60 * ei) / (1 - (m.omega / omega_f) ** 2)
    assert amplitude / expected - 1 == pytest.approx(0.0, abs=1e-2)


def base_excitation(t, amplitude, frequency, modes=4):
    """Tip deflection of a cantilever from rest on a base moving by ``amplitude sin(2 pi f t)``: the modal
    sum of ``q'' + w^2 q = -Gamma a_base``, ``q = Gamma Y W^2 / (w^2 - W^2) (sin W t - (W / w) sin w t)``."""
    W, v = 2 * math.pi * frequency, np.zeros_like(t)
    for n in range(modes):
        b, phi = cantilever_mode(n, L)
        gamma = quad(phi, 0, L)[0] / quad(lambda x: phi(x) ** 2, 0, L)[0]
        w = b * b * math.sqrt(EI / RHO_A)
        v += phi(L) * gamma * amplitude * W ** 2 / (w ** 2 - W ** 2) * (np.sin(W * t) - W / w * np.sin(w * t))
    return v


@pytest.mark.parametrize("frequency, bound", [(0.3, 3e-3), (0.55, 3e-3)])
def test_shaken_cantilever_against_the_modal_base_excitation_response(frequency, bound):
    """Half and 91 % of the first resonance (0.6045 Hz): the beam path's tip v against the closed-form
    modal response (4 Euler-Bernoulli modes); measured 0.23 % and 0.25 % of the peak at h = 0.01 s
    (0.05 % and 0.06 % at h = 0.005 s: second order), the trapezoidal rule's phase error, (w h)^2 / 12
    per radian, 0.46 % of the free first mode's amplitude after 10 s."""
    scene = load_scene(EXAMPLES / "shaken_cantilever.toml", [f"base.frequency=[0.0, {frequency}, 0.0]",
                                                             "time.end=10.0", "time.step=0.01"])
    result = run(scene)
    exact = base_excitation(result.t, 0.01, frequency)
    assert "base_translation" in result.summary["terms"]
    assert np.abs(result.probes["tip"][:, 1] - exact).max() < bound * np.abs(exact).max()


def slew_modal_model(slew, t_end, modes=2, length=L, rho_a=RHO_A, ei=EI, root=0.0):
    """The slewing cantilever (root at ``root`` from the axis, the axis normal to the span) on its first
    ``modes`` Euler-Bernoulli modes, integrated by solve_ivp:
    ``q'' + (w^2 - theta'^2) q = -theta'' int rho A (R + x) phi / int rho A phi^2`` (the Euler load and
    the centrifugal softening of the linear theory).  Returns the dense solution, the modal masses and
    frequencies and the tip values of the shapes."""
    shapes = [cantilever_mode(n, length) for n in range(modes)]
    mass = np.array([rho_a * quad(lambda x: phi(x) ** 2, 0, length)[0] for _, phi in shapes])
    load = np.array([rho_a * quad(lambda x: (root + x) * phi(x), 0, length)[0] for _, phi in shapes]) / mass
    w2 = np.array([b ** 4 * ei / rho_a for b, _ in shapes])

    def rhs(t, y):
        q, p = y[:modes], y[modes:]
        return np.concatenate([p, -(w2 - slew.rate(t) ** 2) * q - slew.acceleration(t) * load])

    sol = solve_ivp(rhs, (0.0, t_end), np.zeros(2 * modes), method="DOP853", rtol=1e-11, atol=1e-13,
                    dense_output=True)
    return sol.sol, mass, w2, np.array([phi(length) for _, phi in shapes])


def test_slew_residual_vibration_against_an_independent_modal_model():
    """A rest-to-rest slew of 0.5 rad in 4 s (2.4 first periods) about z: the tip's residual vibration
    after the slew and its energy against two Euler-Bernoulli modes integrated by solve_ivp.  The beam's
    energy, 1/2 v M v + U, is constant once the base is at rest (trapezoidal rule, linear theory) and
    equals the modal model's 1/2 sum m (q'^2 + w^2 q^2) (the third mode's share is what is missing)."""
    scene = load_scene(EXAMPLES / "shaken_cantilever.toml", [
        "base.kind=none", "motion.kind=slew", "motion.slew_angle=0.5", "motion.slew_time=4.0",
        "time.end=10.0", "time.step=0.005"])
    motion = build_motion(scene)
    assert isinstance(motion, Slew)
    model = build_model(scene, "beam", motion)
    i, q0 = scene.integrator, np.zeros(model.ndof)
    states = list(integrate(model, Scheme.from_scene(i), q0, q0, 0.0, scene.time.end, scene.time.step,
                            i.tolerance, i.max_iterations, i.max_reductions, StepStats()))
    t = np.array([s.t for s in states])
    tip = np.array([model.probe(s.q)[0, 1] for s in states])
    energy = np.array([model.jacobi_integral(s.q, s.v, 0.0) for s in states])
    sol, mass, w2, at_tip = slew_modal_model(motion, scene.time.end)
    y = sol(t)
    modal_tip = at_tip @ y[:2]
    modal_energy = 0.5 * (mass[:, None] * (y[2:] ** 2 + w2[:, None] * y[:2] ** 2)).sum(axis=0)
    after = t > 4.0
    residual = np.abs(modal_tip[after]).max()
    assert residual > 0.1  # a real residual vibration, 0.148 m
    assert np.abs(tip - modal_tip).max() < 2e-3 * np.abs(modal_tip).max()  # measured 5.2e-4
    assert np.ptp(energy[after]) < 1e-8 * energy[after].mean()  # measured 1e-12
    assert energy[after].mean() / modal_energy[after].mean() - 1 == pytest.approx(0.0, abs=1e-3)  # -1.1e-4


@pytest.mark.slow
def test_satellite_slew_about_a_skew_axis_against_the_modal_model():
    """The example's slew about (0, 1, 1)/sqrt 2 on the solid: the axis is normal to the boom, so the
    boom bends along n x e_x = (0, 1, -1)/sqrt 2 as the planar modal model (root 1 m off the axis)
    predicts, with v = -w to round-off.  Measured: the residual amplitude after the slew 0.85 % above
    the modal model's, the history within 2.5 % of the peak at 12 s -- a phase drift: 16 hex2 elements
    put the first frequency 0.13 % above Euler-Bernoulli's (3.1449 rad/s at 12 elements, 3.1398 at 24,
    3.1378 the beam's), 0.05 rad after 12 s."""
    scene = load_scene(EXAMPLES / "satellite_slew.toml", ["output.plot=false"])
    result = run(scene, model="solid")
    b = scene.body
    rho_a, ei = scene.material.density * b.area, scene.material.young * b.inertia
    sol, _, _, at_tip = slew_modal_model(build_motion(scene), scene.time.end, length=b.length, rho_a=rho_a,
                                         ei=ei, root=b.root_radius)
    modal = at_tip @ sol(result.t)[:2]
    tip = result.probes["tip"]
    along = (tip[:, 1] - tip[:, 2]) / math.sqrt(2)  # the component along (0, 1, -1)/sqrt 2
    np.testing.assert_allclose(tip[:, 1], -tip[:, 2], atol=1e-9 * np.abs(tip).max())
    after = result.t > scene.motion.slew_time
    assert np.abs(along[after]).max() / np.abs(modal[after]).max() - 1 == pytest.approx(0.0, abs=2e-2)
    assert np.abs(along - modal).max() < 3e-2 * np.abs(modal).max()
