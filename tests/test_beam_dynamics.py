"""Dynamic verification of the beam path: energy, spatial convergence, the paper's examples.

* the signs of the Euler, Coriolis and centrifugal terms from rigid-body kinematics;
* the Jacobi integral T2 - T0 + U at constant spin under the trapezoidal rule;
* Example 1 converging to one answer on both assumed-mode families;
* the linear theory diverging on the 6 rad/s spin-up while the full model stays bounded;
* Example 1's steady stretch against the centrifugally stretched bar;
* Example 3 bounded below and diverging above the critical speed, 3.2338 rad/s for an
  inextensible Euler-Bernoulli beam by an independent computation (test_beam_modes).
"""

from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.models.beam.model import BeamModel
from flexdyn.solvers.integrator import Scheme, initial_acceleration, integrate
from flexdyn.kinematics.motion import CallableSpin, ConstantSpin

from beam_helpers import E, RHO, gyroscopic_frequencies, linearization, span, static_solve, table1_section

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1, EX3 = str(EXAMPLES / "weng1992_ex1.toml"), str(EXAMPLES / "weng1992_ex3.toml")
L = 10.0
SEC = table1_section()


def run(path, *overrides):
    return flexdyn.run(flexdyn.load_scene(path, overrides=list(overrides)), progress=False)


@pytest.mark.parametrize("basis,n", [("fe", 4), ("modes", 6)])
def test_euler_term_is_a_rigid_counter_rotation(basis, n):
    """A beam pinned on the axis, at rest, when the frame starts to turn (omega = 0,
    omega' = 1.5 rad/s^2): nothing acts on it in inertial space, so in the body frame it
    rotates rigidly backwards, v'' = -omega' s (the section rotation too, so rotary inertia
    and shear do nothing)."""
    m = BeamModel(span(basis, n, L, "pinned", "free"), SEC, CallableSpin(lambda t: 1.5 * t, lambda t: 1.5),
                  probes={"tip": L})
    assert {"euler_r0", "rotary_inertia", "shear"} <= set(m.terms)
    zero = np.zeros(m.ndof)
    np.testing.assert_allclose(m.probe(initial_acceleration(m, 0.0, zero, zero))[0], [0.0, -1.5 * L, 0.0],
                               atol=1e-9)


@pytest.mark.parametrize("basis,n", [("fe", 4), ("modes", 6)])
def test_coriolis_and_centrifugal_accelerations(basis, n):
    """Pinned on the axis, undeformed, spinning at omega = 2 rad/s: a particle moving with
    relative velocity (u', v') accelerates (relative to the frame) by
    (omega^2 s + 2 omega v', -2 omega u') (centrifugal and Coriolis, -omega x (omega x r) -
    2 omega x r'); the initial velocity fields c s are representable, so the tip values are
    exact.  (No rotary inertia: a rotating section would need a moment.)"""
    omega, c = 2.0, 0.3
    m = BeamModel(span(basis, n, L, "pinned", "free", fields=("u", "vb")), SEC, ConstantSpin(omega),
                  drop=("rotary_inertia",), probes={"tip": L})
    zero = np.zeros(m.ndof)
    for field, expected in (("u", [omega**2 * L, -2 * omega * c * L, 0.0]),
                            ("vb", [omega**2 * L + 2 * omega * c * L, 0.0, 0.0])):
        v0 = zero.copy()
        v0[m.slices[field]] = m.span.project(field, c * m.span.s)
        np.testing.assert_allclose(m.probe(initial_acceleration(m, 0.0, zero, v0))[0], expected, atol=1e-9)


@pytest.mark.parametrize("basis,n", [("fe", 4), ("modes", 6)])
def test_frame_accelerations_on_a_deflected_beam(basis, n):
    """At a deflected state u = alpha s, v = beta s (at rest), the frame's rate omega and
    angular acceleration omega' add the relative accelerations
    -omega' z x r - omega z x (z x r) = (omega' v + omega^2 (s + u), -omega' (s + u) + omega^2 v)
    to those of the fixed base (the elastic forces do not depend on the motion): the
    centrifugal and Euler terms on r0 and on d."""
    alpha, beta, omega, omega_dot = 0.02, -0.05, 2.0, 1.5
    probes = {"tip": L}

    def tip_acceleration(rate, acceleration):
        motion = CallableSpin(lambda t: rate, lambda t: acceleration)
        m = BeamModel(span(basis, n, L, "pinned", "free", fields=("u", "vb")), SEC, motion,
                      drop=("rotary_inertia",), probes=probes)
        q = np.zeros(m.ndof)
        q[m.slices["u"]] = m.span.project("u", alpha * m.span.s)
        q[m.slices["vb"]] = m.span.project("vb", beta * m.span.s)
        np.testing.assert_allclose(m.probe(q)[0, :2], [alpha * L, beta * L], rtol=1e-12)
        return m.probe(initial_acceleration(m, 0.0, q, np.zeros(m.ndof)))[0, :2]

    base = tip_acceleration(0.0, 0.0)
    x, y = (1 + alpha) * L, beta * L  # the tip relative to the axis
    np.testing.assert_allclose(tip_acceleration(0.0, omega_dot) - base, [omega_dot * y, -omega_dot * x],
                               rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(tip_acceleration(omega, 0.0) - base, [omega**2 * x, omega**2 * y],
                               rtol=1e-9, atol=1e-9)


@pytest.mark.slow
def test_jacobi_integral_bounded_at_constant_spin():
    """Example 1 beam at omega = 2 rad/s, released from rest from its static shape under a
    tip load that deflects it 0.5 m (so the axial field starts relaxed), integrated with the
    trapezoidal rule over 100 periods of the first in-plane mode.  The Jacobi integral is an
    exact invariant of the motion; the scheme conserves it to O(h^2) without drift."""
    omega, h = 2.0, 0.01
    beam = span("modes", 6, L)
    free = BeamModel(beam, SEC, ConstantSpin(omega))
    P = 0.5 * 3 * SEC.EI / L**3
    for _ in range(4):  # the tip load that gives 0.5 m (the spin stiffens the beam)
        loaded = BeamModel(beam, SEC, ConstantSpin(omega), tip_force=(0.0, P), probes={"tip": L})
        q0 = static_solve(loaded)
        P *= 0.5 / loaded.probe(q0)[0, 1]
    assert loaded.probe(q0)[0, 1] == pytest.approx(0.5, rel=1e-6)
    equilibrium = static_solve(free)
    period = 2 * np.pi / gyroscopic_frequencies(*linearization(free, equilibrium))[0][0]
    zero = np.zeros(free.ndof)
    H0 = free.jacobi_integral(q0, zero, omega)
    oscillation = H0 - free.jacobi_integral(equilibrium, zero, omega)  # 5.57 J
    assert oscillation > 0
    H = np.array([free.jacobi_integral(s.q, s.v, omega)
                  for s in integrate(free, Scheme.newmark(), q0, zero, 0.0, 100 * period, h)])
    assert H.size >= 100 * period / h - 1
    assert np.max(np.abs(H - H0)) < 1e-3 * oscillation  # measured 2.8e-4
    half = H.size // 2
    assert abs(H[half:].mean() - H[:half].mean()) < 1e-3 * oscillation  # measured 1.7e-5


@pytest.fixture(scope="module")
def example1_peaks():
    """Peak (most negative) tip v of Example 1 to t = 10 s at h = 0.02 s, per basis and size."""
    peaks = {}
    for basis, key, sizes in (("fe", "elements", (2, 4, 8, 16)), ("modes", "modes", (4, 5, 6, 8, 10))):
        for n in sizes:
            result = run(EX1, f"beam.basis='{basis}'", f"beam.{key}={n}", "time.step=0.02", "time.end=10")
            assert result.status == "ok"
            peaks[basis, n] = result.probes["tip"][:, 1].min()
    return peaks


@pytest.mark.parametrize("basis,sizes", [("fe", (2, 4, 8, 16)), ("modes", (4, 5, 6, 8, 10))])
def test_example1_spatial_convergence(example1_peaks, basis, sizes):
    finest = example1_peaks[basis, sizes[-1]]
    gaps = [abs(example1_peaks[basis, n] - finest) for n in sizes[:-1]]
    assert all(b < a for a, b in zip(gaps, gaps[1:])), gaps
    assert gaps[-1] < 1e-5


def test_example1_bases_agree(example1_peaks):
    assert abs(example1_peaks["fe", 16] - example1_peaks["modes", 10]) < 1e-5  # measured ~1e-6
    assert abs(example1_peaks["fe", 8] - example1_peaks["modes", 8]) < 1e-4


@pytest.fixture(scope="module")
def example1():
    return run(EX1)


def test_linear_theory_diverges_on_example1():
    """Without geometric stiffening the in-plane stiffness K - omega^2 M loses definiteness
    once omega passes the first bending frequency (3.8 rad/s): the beam flies off."""
    result = run(EX1, "terms.strain='linear'")
    assert result.status == "diverged"
    assert result.summary["max_displacement"] > L
    assert np.abs(result.probes["tip"][:, 1]).max() > L
    assert result.t[-1] < 20.0


def test_full_model_bounded_on_example1(example1):
    assert example1.status == "ok" and example1.t[-1] == pytest.approx(20.0)
    assert np.abs(example1.probes["tip"][:, 1]).max() < 0.6


def test_example1_steady_stretch(example1):
    """After the spin-up the tip u is the centrifugally stretched bar's, rho omega^2 L^3/(3E)
    = 5.143e-4 m.  Corrections: the exact static (Green, softening) value is 6e-5 relative
    away (test_beam_static); the residual vibration, |v| < 4e-3 m, foreshortens the beam by
    about 0.6 v^2/L = 1e-6 m (0.2 %).  Tolerance 0.5 %."""
    omega = 6.0
    bar = RHO * omega**2 * L**3 / (3 * E)
    t, tip = example1.t, example1.probes["tip"]
    steady = t > 15.0
    assert np.abs(tip[steady, 1]).max() < 4e-3
    assert tip[-1, 0] == pytest.approx(bar, rel=5e-3)  # measured +0.04 %
    assert tip[steady, 0].mean() == pytest.approx(bar, rel=5e-3)  # measured -0.08 %


def test_example3_bounded_below_critical_speed():
    result = run(EX3, "motion.omega=3.20", "time.end=30")
    assert result.status == "ok" and result.t[-1] == pytest.approx(30.0)
    assert np.abs(result.probes["tip"][:, 1]).max() < 0.02  # from 0.01 m: it oscillates, no growth


def test_example3_diverges_above_critical_speed():
    result = run(EX3, "motion.omega=3.30", "time.end=30")
    assert result.status == "diverged"
    assert result.t[-1] < 30.0
