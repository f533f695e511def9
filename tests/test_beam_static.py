"""Static verification of the beam model (Eq. 67 with v = a = 0, no base motion).

Closed forms (Timoshenko beam with the v = v_b + v_s split of the model, whose
bending and shear fields carry EI v_b''^2/2 and kGA v_s'^2/2):

* cantilever, tip load P:        v(L) = P L^3/(3 EI) + P L/(kGA)
* cantilever, line load p:       v(L) = p L^4/(8 EI) + p L^2/(2 kGA)
* pinned-pinned, line load p:    v(L/2) = 5 p L^4/(384 EI) + p L^2/(8 kGA)
* bar, axial tip force F:        u(L) = F L/(EA)  (linear strain)
  and with Green strain eps = u' + u'^2/2 under a dead load:
  EA eps (1 + u') = F, i.e. EA (e + 3/2 e^2 + 1/2 e^3) = F for the uniform u' = e.

Bar spinning at a constant rate omega, root at signed distance R from the axis
(the centrifugal terms on r0 and on d): EA u'' + rho A omega^2 (R + x + u) = 0,
u(0) = 0, u'(L) = 0, so with kappa = omega sqrt(rho/E)
u(L) = A sin(kappa L) + R cos(kappa L) - R - L, A = (1 + R kappa sin kappa L)/(kappa cos kappa L);
with Green strain N = EA eps (1 + u'), N' = -rho A omega^2 (R + x + u), N(L) = 0,
solved here by shooting (scipy), independently of the model.

Green strain with a lateral dead tip load: the axial equation
(EA eps (1 + u'))' = 0 with a free, unloaded tip gives eps = 0 on the whole span,
so the lateral equation is the linear one: the tip deflection is exactly the
linear Timoshenko value at any load (with v' < 1), and the axial field is the
inextensional foreshortening u' = sqrt(1 - v'^2) - 1.  The assumed-mode
solution converges to that continuum answer, which the tests check on refined
bases.
"""

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from flexdyn.models.beam.model import BeamModel
from flexdyn.kinematics.motion import ConstantSpin, NoMotion

from beam_helpers import E, RHO, span, static_solve, table1_section

L = 10.0
SEC = table1_section()

# Bases on which each closed form is exactly representable: the tip-load
# deflection is cubic (v_b) plus linear (v_s), the line-load one quartic plus
# quadratic; Hermite elements are nodally exact for polynomial loads.
BASES = [("fe", 4), ("modes", 4)]


def tip(model, q):
    return model.probe(q)[0]


@pytest.mark.parametrize("basis,n", BASES)
def test_cantilever_tip_load_linear(basis, n):
    P = 100.0
    m = BeamModel(span(basis, n, L), SEC, NoMotion(), strain="linear", tip_force=(0.0, P), probes={"tip": L})
    u, v, _ = tip(m, static_solve(m))
    exact = P * L**3 / (3 * SEC.EI) + P * L / SEC.kGA
    assert v == pytest.approx(exact, rel=1e-10)
    assert abs(u) < 1e-12


@pytest.mark.parametrize("basis,n", BASES)
def test_cantilever_line_load_linear(basis, n):
    p = 2.0
    m = BeamModel(span(basis, n, L), SEC, NoMotion(), strain="linear", line_load=(0.0, p), probes={"tip": L})
    _, v, _ = tip(m, static_solve(m))
    exact = p * L**4 / (8 * SEC.EI) + p * L**2 / (2 * SEC.kGA)
    assert v == pytest.approx(exact, rel=1e-10)


@pytest.mark.parametrize("basis,n", BASES)
def test_pinned_pinned_line_load_linear(basis, n):
    p = 2.0
    m = BeamModel(span(basis, n, L, "pinned", "pinned"), SEC, NoMotion(), strain="linear",
                  line_load=(0.0, p), probes={"mid": L / 2})
    _, v, _ = tip(m, static_solve(m))
    exact = 5 * p * L**4 / (384 * SEC.EI) + p * L**2 / (8 * SEC.kGA)
    assert v == pytest.approx(exact, rel=1e-10)


@pytest.mark.parametrize("basis,n", BASES)
@pytest.mark.parametrize("F", [1e4, -1e4])
def test_axial_tip_force_linear(basis, n, F):
    m = BeamModel(span(basis, n, L), SEC, NoMotion(), strain="linear", tip_force=(F, 0.0), probes={"tip": L})
    u, v, _ = tip(m, static_solve(m))
    assert u == pytest.approx(F * L / SEC.EA, rel=1e-10)
    assert v == 0.0


def _green_bar_strain(F, EA):
    """The root of EA (e + 3/2 e^2 + 1/2 e^3) = F nearest zero (the physical branch)."""
    roots = np.roots([0.5, 1.5, 1.0, -F / EA])
    real = roots[np.abs(roots.imag) < 1e-12].real
    return real[np.argmin(np.abs(real))]


@pytest.mark.parametrize("basis,n", BASES)
@pytest.mark.parametrize("F", [1e4, 1e6, -1e6])  # strains 3.6e-4, +3.4 % and -3.8 %
def test_axial_tip_force_green(basis, n, F):
    m = BeamModel(span(basis, n, L), SEC, NoMotion(), strain="green", tip_force=(F, 0.0), probes={"tip": L})
    u, v, _ = tip(m, static_solve(m))
    e = _green_bar_strain(F, SEC.EA)
    assert u == pytest.approx(e * L, rel=1e-10)
    assert v == 0.0
    if abs(F) >= 1e6:  # the nonlinearity is visible: 5 % away from the linear answer
        assert abs(u / (F * L / SEC.EA) - 1) > 0.04


# P = 10 N: tip deflection L/420; P = 100 N: L/42 with v' up to 0.36 at the tip.
@pytest.mark.parametrize("basis,n,P", [("fe", 8, 10.0), ("fe", 16, 100.0), ("modes", 8, 10.0),
                                       ("modes", 8, 100.0), ("modes", 12, 100.0)])
def test_cantilever_tip_load_green(basis, n, P):
    m = BeamModel(span(basis, n, L), SEC, NoMotion(), strain="green", tip_force=(0.0, P), probes={"tip": L})
    u, v, _ = tip(m, static_solve(m))
    linear = P * L**3 / (3 * SEC.EI) + P * L / SEC.kGA
    slope = lambda x: P / SEC.EI * (L * x - x * x / 2) + P / SEC.kGA  # v' of the linear solution
    foreshortening = quad(lambda x: np.sqrt(1.0 - slope(x) ** 2) - 1.0, 0.0, L, epsabs=0, epsrel=1e-13)[0]
    assert v == pytest.approx(linear, rel=1e-8)
    assert u == pytest.approx(foreshortening, rel=1e-8)


def test_green_tip_load_converges_under_refinement():
    """Coarse bases lock (u cannot follow -v'^2/2); the error falls with refinement."""
    P = 100.0
    linear = P * L**3 / (3 * SEC.EI) + P * L / SEC.kGA
    for basis, levels in (("fe", (4, 8, 16)), ("modes", (4, 6, 8))):
        errors = []
        for n in levels:
            m = BeamModel(span(basis, n, L), SEC, NoMotion(), tip_force=(0.0, P), probes={"tip": L})
            errors.append(abs(tip(m, static_solve(m))[1] / linear - 1))
        assert all(b < a for a, b in zip(errors, errors[1:])), (basis, errors)
        assert errors[-1] < 1e-9


# (omega rad/s, R m): the Example 1 spin (strain 5e-5), a fast spin (strain 12 %, tan
# kappa L far from linear), an offset root, and a root 10 m out pointing inward
# (R = -10: compression, as in Example 3).
SPINS = [(6.0, 0.0), (300.0, 0.0), (300.0, 5.0), (100.0, -10.0)]


def _stretch_linear(omega, R):
    k = omega * np.sqrt(RHO / E)
    A = (1 + R * k * np.sin(k * L)) / (k * np.cos(k * L))
    return A * np.sin(k * L) + R * np.cos(k * L) - R - L


def _stretch_green(omega, R):
    def strain(N):  # u' = s - 1 with s^3 - s = 2 N/EA, the root near 1
        s = 1.0
        for _ in range(60):
            s -= (s**3 - s - 2 * N / SEC.EA) / (3 * s * s - 1)
        return s - 1.0

    def rhs(x, y):
        return [strain(y[1]), -SEC.rhoA * omega**2 * (R + x + y[0])]

    def root_miss(tip_u):  # integrate from the free tip (N = 0) to the root
        return solve_ivp(rhs, (L, 0.0), [tip_u, 0.0], method="DOP853", rtol=1e-12, atol=1e-15).y[0, -1]

    guess = _stretch_linear(omega, R)
    return brentq(root_miss, *sorted((0.5 * guess, 1.5 * guess)), xtol=1e-15, rtol=1e-14)


@pytest.mark.parametrize("basis,n", [("fe", 8), ("modes", 12)])
@pytest.mark.parametrize("omega,R", SPINS)
def test_spinning_bar_stretch(basis, n, omega, R):
    out = {}
    for strain in ("linear", "green"):
        m = BeamModel(span(basis, n, L), SEC, ConstantSpin(omega), root_offset=R, strain=strain, probes={"tip": L})
        u, v, _ = tip(m, static_solve(m))
        assert v == 0.0
        out[strain] = u
    assert out["linear"] == pytest.approx(_stretch_linear(omega, R), rel=1e-10)
    assert out["green"] == pytest.approx(_stretch_green(omega, R), rel=1e-8)
