"""The energy-conserving AVF scheme (integrator.kind = "energy", flexdyn.avf).

* a Duffing oscillator (cubic force, the case 2-point Gauss integrates exactly): its energy
  kept to the Newton tolerance at h omega = 1, and observed second order against solve_ivp;
* the beam at constant spin with a large step on a stiff, strongly nonlinear motion: the
  Jacobi integral kept to 1e-9 relative over 40 bending periods, while the trapezoidal rule's
  grows by orders of magnitude until its Newton iterations fail (the demonstration the issue asks for);
* the solid path: the Jacobi integral kept at the tolerance level over several periods where the
  trapezoidal rule drifts by 1e-4.
"""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import flexdyn
from flexdyn.errors import SolverError
from flexdyn.solvers.integrator import Scheme, StepStats, integrate
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.protocol import DisplacementCoordinates

EX3 = str(Path(__file__).resolve().parents[1] / "examples" / "weng1992_ex3.toml")


class Duffing(DisplacementCoordinates):
    """m a + k q + k3 q^3 = 0; energy m v^2/2 + k q^2/2 + k3 q^4/4."""

    ndof = 1

    def __init__(self, m=1.0, k=(2 * math.pi) ** 2, k3=400.0):
        self.m, self.k, self.k3 = m, k, k3

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        r = np.array([self.m * a[0] + self.k * q[0] + self.k3 * q[0] ** 3])
        return r, np.array([[cq * (self.k + 3 * self.k3 * q[0] ** 2) + ca * self.m]])

    def energy(self, q, v):
        return 0.5 * self.m * v[0] ** 2 + 0.5 * self.k * q[0] ** 2 + 0.25 * self.k3 * q[0] ** 4


def test_duffing_energy_to_tolerance_and_second_order():
    model = Duffing()
    q0, v0 = [0.8], [0.0]
    E0 = model.energy(q0, v0)
    w = math.sqrt(model.k + 3 * model.k3 * 0.64)  # stiffness at the largest amplitude
    h = 1.0 / w
    energy = [model.energy(s.q, s.v) for s in integrate(model, Scheme.energy(), q0, v0, 0.0, 2000 * h, h,
                                                      tolerance=1e-13)]
    assert max(abs(e - E0) for e in energy) < 1e-10 * E0
    # and the trapezoidal rule on the same steps does not conserve it
    trapezoidal = [model.energy(s.q, s.v) for s in integrate(model, Scheme.newmark(), q0, v0, 0.0, 2000 * h, h,
                                                           tolerance=1e-13)]
    assert max(abs(e - E0) for e in trapezoidal) > 1e-4 * E0
    reference = solve_ivp(lambda t, y: [y[1], -(model.k * y[0] + model.k3 * y[0] ** 3) / model.m], (0, 1.0),
                          [0.8, 0.0], method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True).sol
    steps, errors = [], []
    for n in (200, 400, 800):
        states = list(integrate(model, Scheme.energy(), q0, v0, 0.0, 1.0, 1.0 / n, tolerance=1e-14))
        t = np.array([s.t for s in states])
        errors.append(np.max(np.abs(np.array([s.q[0] for s in states]) - reference(t)[0])))
        steps.append(1.0 / n)
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(order - 2.0) < 0.1, (order, errors)


def _jacobi_history(path, model, kind, *overrides):
    """(t, Jacobi integral, stats, error or None) of a constant-spin run."""
    scene = flexdyn.load_scene(path, overrides=[f"integrator.kind={kind}", *overrides])
    system = build_model(scene, model, build_motion(scene))
    q0 = system.initial_displacement(scene.initial.shape, scene.initial.amplitude)
    v0 = np.zeros_like(q0)
    omega, stats = scene.motion.omega, StepStats()
    t, J = [0.0], [system.jacobi_integral(q0, v0, omega)]
    try:
        for s in integrate(system, Scheme.from_scene(scene.integrator), q0, v0, 0.0, scene.time.end,
                           scene.time.step, scene.integrator.tolerance, stats=stats,
                           line_search=scene.integrator.line_search):
            t.append(s.t)
            J.append(system.jacobi_integral(s.q, s.v, omega))
    except SolverError as exc:
        return np.array(t), np.array(J), stats, exc
    return np.array(t), np.array(J), stats, None


#: Example 3's beam turned outward (root on the axis) at 3 rad/s, released from a 1 m tip
#: deflection, h = 0.02 s: the axial mode (760 rad/s) is resolved by h omega = 15 and the
#: Green-strain coupling of bending and stretch is strong.
STIFF_BEAM = ("body.root_radius=0", "body.pointing=outward", "motion.omega=3.0", "initial.amplitude=1.0",
              "time.step=0.02", "time.end=50", "integrator.line_search=true")


def test_beam_energy_scheme_keeps_the_jacobi_integral_where_the_trapezoidal_rule_blows_up():
    t, J, stats, error = _jacobi_history(EX3, "beam", "energy", *STIFF_BEAM)
    assert error is None and t[-1] == pytest.approx(50.0)
    assert np.abs(J - J[0]).max() < 1e-9 * abs(J[0])  # measured 1.2e-11
    t, J, stats, error = _jacobi_history(EX3, "beam", "newmark", *STIFF_BEAM)
    assert np.abs(J - J[0]).max() > 100 * abs(J[0])  # measured 6.6e4: the energy grows ...
    assert error is not None and t[-1] < 50.0  # ... until Newton fails (measured at t = 24 s)
    assert "did not converge" in str(error)


@pytest.mark.slow
def test_solid_energy_scheme_keeps_the_jacobi_integral():
    """4 Hex2 elements, 0.2 m tip deflection, 6 s (about 5 periods of the first bending mode)."""
    overrides = ("body.root_radius=0", "body.pointing=outward", "motion.omega=3.0", "initial.amplitude=0.2",
                 "time.step=0.05", "time.end=6", "solid.elements=4")
    t, J, _, error = _jacobi_history(EX3, "solid", "energy", *overrides)
    assert error is None and t[-1] == pytest.approx(6.0)
    assert np.abs(J - J[0]).max() < 1e-9 * abs(J[0])
    _, J_trap, _, _ = _jacobi_history(EX3, "solid", "newmark", *overrides)
    assert np.abs(J_trap - J_trap[0]).max() > 1e-5 * abs(J_trap[0])
