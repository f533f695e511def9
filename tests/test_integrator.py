"""Verification of the generalized-alpha integrator and of the beam tangents it relies on.

* the beam tangent against central finite differences of the residual;
* observed second-order convergence on a damped oscillator with a closed-form solution;
* numerical dissipation: spectral radius at h omega = 1000 against rho_inf
  ((1 - alpha)/(1 + alpha) for HHT), and the trapezoidal rule's exact energy
  conservation on a linear oscillator;
* step halving when Newton fails, and the SolverError when it may not halve.
"""

import math
import re

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import flexdyn.solvers.integrator as integrator
from flexdyn.models.beam.model import BeamModel, Section
from flexdyn.errors import SolverError
from flexdyn.solvers.integrator import Scheme, State, StepStats, integrate, newton_step
from flexdyn.kinematics.motion import SpinUp
from flexdyn.models.protocol import DisplacementCoordinates
from helpers import fd_jacobian

from beam_helpers import span, table1_section

# -- (a) tangents against finite differences ----------------------------------------

L = 10.0
SOFT = Section(3000.0, 7e5, 2.5e5, 4e-4, 2e-7, 5 / 6)  # EA = 280 N: elastic and inertial terms of one size


@pytest.mark.parametrize("section", [table1_section(), SOFT], ids=["table1", "soft"])
@pytest.mark.parametrize("strain", ["green", "linear"])
@pytest.mark.parametrize("basis,n", [("fe", 4), ("modes", 6)])
def test_tangent_matches_finite_differences(section, strain, basis, n):
    """dR/dq, dR/dv, dR/da from evaluate(..., cq, cv, ca) against central differences, mid
    spin-up (omega and omega' both non-zero), loaded, at a random state with displacements
    of 0.5 m."""
    model = BeamModel(span(basis, n, L), section, SpinUp(6.0, 15.0), strain=strain,
                      tip_force=(3.0, -2.0), line_load=(0.5, 1.0))
    assert {"coriolis", "centrifugal_d", "euler_d", "euler_r0", "applied_load"} <= set(model.terms)
    t, size = 5.0, model.ndof
    rng = np.random.default_rng(7)
    q = rng.standard_normal(size)
    q *= 0.5 / model.max_displacement(q)
    v, a = rng.standard_normal(size), rng.standard_normal(size)
    state = [q, v, a]
    for k, coefficients in enumerate([(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]):
        _, J = model.evaluate(t, q, v, a, *coefficients)
        # q: nonlinear (cubic), small step; v, a: the residual is affine in them, so a larger
        # step only cuts the cancellation error of the large (K q) residual.
        h = (1e-6 if k == 0 else 1e-2) * max(1.0, np.max(np.abs(state[k])))
        fd = fd_jacobian(model, t, state, k, h)
        error = np.linalg.norm(fd - J) / np.linalg.norm(J)
        assert error < 1e-6, ("qva"[k], error)


# -- a one-degree-of-freedom oscillator ---------------------------------------------


class Oscillator(DisplacementCoordinates):
    """m a + c v + k q = 0, the model interface of the integrators."""

    ndof = 1

    def __init__(self, m=1.0, c=0.0, k=1.0):
        self.m, self.c, self.k = m, c, k

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        r = np.array([self.m * a[0] + self.c * v[0] + self.k * q[0]])
        return r, np.array([[cq * self.k + cv * self.c + ca * self.m]])  # fresh arrays: gesv may overwrite


def damped_free_vibration(m, c, k, q0, v0, t):
    """Closed-form q(t), v(t) of the underdamped oscillator."""
    w0, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    wd = w0 * math.sqrt(1 - zeta * zeta)
    A, B = q0, (v0 + zeta * w0 * q0) / wd
    e = np.exp(-zeta * w0 * t)
    q = e * (A * np.cos(wd * t) + B * np.sin(wd * t))
    v = e * wd * (-A * np.sin(wd * t) + B * np.cos(wd * t)) - zeta * w0 * q
    return q, v


SCHEMES = {"newmark": Scheme.newmark(), "hht(0.1)": Scheme.hht(0.1), "generalized_alpha(0.8)": Scheme.generalized_alpha(0.8)}


@pytest.mark.parametrize("name", list(SCHEMES))
def test_second_order_convergence(name):
    """Max error in q and v/omega over [0, 2] s against the closed form, 4 halvings of h;
    the slope of log error against log h is 2."""
    m, c, k = 1.0, 0.4, (2 * math.pi) ** 2  # 1 Hz, 3 % damping
    w0 = math.sqrt(k / m)
    steps, errors = [], []
    for n in (100, 200, 400, 800):
        h = 2.0 / n
        states = list(integrate(Oscillator(m, c, k), SCHEMES[name], [1.0], [0.5], 0.0, 2.0, h, tolerance=1e-14))
        t = np.array([s.t for s in states])
        qe, ve = damped_free_vibration(m, c, k, 1.0, 0.5, t)
        error = max(np.max(np.abs([s.q[0] for s in states] - qe)), np.max(np.abs([s.v[0] for s in states] - ve)) / w0)
        steps.append(h)
        errors.append(error)
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(order - 2.0) < 0.1, (order, errors)


# -- (c) numerical dissipation ---------------------------------------------------------


def amplification_matrix(scheme, h_omega):
    """One step of the scheme on q'' + q = 0 as a 3x3 map of (q, h v, h^2 x), a = -q consistent
    (the scaling keeps the predictor free of cancellation at large h).  Newton's absolute
    tolerance is set at the round-off of q = q0 + (h^2 beta') a, ~1e-16 (h omega)^2: the
    problem is linear, so the first iteration is already exact."""
    osc, h = Oscillator(1.0, 0.0, 1.0), h_omega
    A = np.zeros((3, 3))
    for j in range(3):
        q, v, x = np.eye(3)[j] / [1.0, h, h * h]
        new, _ = newton_step(osc, scheme, State(0.0, np.array([q]), np.array([v]), np.array([-q]), np.array([x])), h,
                             tolerance=max(1e-10, 1e-16 * h * h))
        A[:, j] = new.q[0], h * new.v[0], h * h * new.x[0]
    return A


DISSIPATIVE = [(Scheme.hht(0.1), 0.9 / 1.1), (Scheme.hht(1 / 3), 0.5), (Scheme.generalized_alpha(0.8), 0.8),
               (Scheme.generalized_alpha(0.5), 0.5)]


@pytest.mark.parametrize("scheme,rho_inf", DISSIPATIVE, ids=["hht0.1", "hht1/3", "ga0.8", "ga0.5"])
def test_spectral_radius_at_high_frequency(scheme, rho_inf):
    rho = max(abs(np.linalg.eigvals(amplification_matrix(scheme, 1000.0))))
    assert abs(rho - rho_inf) < 1e-2
    # It keeps approaching rho_inf: generalized-alpha has a triple root -rho_inf at
    # infinity, so the gap closes like (h omega)^(-2/3) (HHT: a double root, faster).
    assert abs(max(abs(np.linalg.eigvals(amplification_matrix(scheme, 1e6)))) - rho_inf) < 1e-3


@pytest.mark.parametrize("scheme,rho_inf", DISSIPATIVE, ids=["hht0.1", "hht1/3", "ga0.8", "ga0.5"])
def test_amplitude_ratio_per_step_at_high_frequency(scheme, rho_inf):
    """Integrated undamped oscillator at h omega = 1000: the amplitude sqrt(q^2 + (v/omega)^2)
    decays by rho_inf per step: geometric mean over steps 500..1000, late enough that the
    polynomial factor of the (nearly) repeated root, n^2 at most, moves it by < 0.3 %."""
    h = 1000.0
    amplitude = [math.hypot(s.q[0], s.v[0]) for s in integrate(Oscillator(), scheme, [1.0], [0.0], 0.0, 1000 * h, h)]
    assert amplitude[-1] > 0.0  # (0.82^1000 = 1e-87: no underflow)
    ratio = (amplitude[999] / amplitude[499]) ** (1 / 500)
    assert abs(ratio - rho_inf) < 1e-2


def test_trapezoidal_conserves_energy_exactly():
    """The trapezoidal rule is the implicit midpoint rule on a linear system: it conserves
    the quadratic energy m v^2/2 + k q^2/2 exactly (round-off only), at any h omega."""
    m, k = 2.0, 50.0
    h = 0.5 / math.sqrt(k / m)
    energy = [0.5 * m * s.v[0] ** 2 + 0.5 * k * s.q[0] ** 2
              for s in integrate(Oscillator(m, 0.0, k), Scheme.newmark(), [0.3], [1.0], 0.0, 1000 * h, h)]
    assert len(energy) == 1000
    E0 = 0.5 * m * 1.0 + 0.5 * k * 0.09
    assert max(abs(e - E0) for e in energy) < 1e-12 * E0
    rho = max(abs(np.linalg.eigvals(amplification_matrix(Scheme.newmark(), 1000.0))))
    assert rho == pytest.approx(1.0, abs=1e-12)


# -- (d) step reduction and failure -------------------------------------------------------


class HardeningSpring(DisplacementCoordinates):
    """m a + k q0 sinh(q/q0) = 0: stiffness grows 27-fold at q = 1 (q0 = 0.3)."""

    ndof = 1

    def __init__(self, m=1.0, k=(2 * math.pi) ** 2, q0=0.3):
        self.m, self.k, self.q0 = m, k, q0

    def evaluate(self, t, q, v, a, cq, cv, ca, tangent=True):
        r = np.array([self.m * a[0] + self.k * self.q0 * math.sinh(q[0] / self.q0)])
        return r, np.array([[cq * self.k * math.cosh(q[0] / self.q0) + ca * self.m]])


def _reference(model, t_end):
    f = lambda t, y: [y[1], -model.k * model.q0 * np.sinh(y[0] / model.q0) / model.m]
    return solve_ivp(f, (0.0, t_end), [1.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True).sol


def _run(model, h, t_end=2.0, **options):
    states = list(integrate(model, Scheme.newmark(), [1.0], [0.0], 0.0, t_end, h, **options))
    return np.array([s.t for s in states]), np.array([s.q[0] for s in states])


def test_step_reduction_recovers_and_stays_accurate(monkeypatch):
    model, T = HardeningSpring(), 2.0
    exact = _reference(model, T)
    # The trapezoidal error constant of this problem, observed on uniform steps that
    # Newton takes without reductions: error = C h^2 (C = 114.6 at both steps).
    constants = []
    for h in (0.005, 0.0025):
        stats = StepStats()
        t, q = _run(model, h, max_iterations=2, stats=stats)
        assert stats.step_reductions == 0
        constants.append(np.max(np.abs(q - exact(t)[0])) / h**2)
    assert constants[0] == pytest.approx(constants[1], rel=0.01)  # in the asymptotic range
    C = max(constants)

    accepted = []

    def recording_step(*args, **kwargs):
        new, iterations = newton_step(*args, **kwargs)
        accepted.append(args[3])
        return new, iterations

    monkeypatch.setattr(integrator, "newton_step", recording_step)
    stats = StepStats()
    t, q = _run(model, 0.04, max_iterations=2, stats=stats)  # two Newton iterations allowed per step
    assert stats.step_reductions > 0 and len(stats.failures) == stats.step_reductions
    assert len(t) == 50 and t[-1] == pytest.approx(T)
    assert math.fsum(accepted) == pytest.approx(T, rel=1e-12)
    h_max = max(accepted)
    assert h_max < 0.04
    error = np.max(np.abs(q - exact(t)[0]))
    assert error <= C * h_max**2
    # and it matches a fine-step run of the same scheme within both runs' errors
    t_fine, q_fine = _run(model, 0.04 / 32)
    fine_on_coarse = np.interp(t, t_fine, q_fine)
    assert np.max(np.abs(q - fine_on_coarse)) <= C * (h_max**2 + (0.04 / 32) ** 2)
    # without reductions, 10 iterations do converge at h = 0.04, but 50 times less accurately
    monkeypatch.undo()
    t_big, q_big = _run(model, 0.04, max_iterations=10)
    assert np.max(np.abs(q_big - exact(t_big)[0])) > 20 * error


def test_solver_error_names_time_step_and_residuals():
    with pytest.raises(SolverError) as info:
        _run(HardeningSpring(), 0.04, max_iterations=2, max_reductions=0)
    message = str(info.value)
    match = re.search(r"at t = ([0-9.e+-]+) s \(step 0\.04 s\); residual norms: (.*?);", message)
    assert match, message
    t_fail = float(match.group(1))
    assert t_fail > 0 and abs(t_fail / 0.04 - round(t_fail / 0.04)) < 1e-9  # on the nominal grid
    norms = [float(x) for x in match.group(2).split(", ")]
    assert len(norms) == 2 and all(x > 0 for x in norms)
    assert "0 step halvings" in message
