"""Natural frequencies of the beam model from its linearization.

K is the tangent evaluate(t, q, 0, 0, 1, 0, 0) at the (steady) state, C the
gyroscopic part evaluate(..., 0, 1, 0) and M the mass; they are compared with

* Euler-Bernoulli cantilever and pinned-pinned beams (closed form);
* the Timoshenko pinned-pinned beam (closed form: the quadratic in w^2 below)
  and the Timoshenko cantilever (shooting on its ODEs with scipy, independent of
  the model);
* the rotating cantilever, in-plane, against the published flapwise values of
  Hodges & Rutkowski (1981) through omega_lag^2 = omega_flap^2 - Omega^2.
"""

import copy

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import eigh
from scipy.optimize import brentq

from flexdyn.models.beam.model import BeamModel, Section
from flexdyn.kinematics.motion import ConstantSpin, NoMotion

from beam_helpers import RHO, E, G, KAPPA, gyroscopic_frequencies, linearization, span, static_solve, table1_section

L = 10.0
SEC = table1_section()
BETA_L = np.array([1.8751040687, 4.6940911330, 7.8547574382])  # cantilever, Euler-Bernoulli
EB_ONLY = dict(drop=("shear", "rotary_inertia"))
EB_FIELDS = ("u", "vb")


def lateral_frequencies(model, fields=("vb", "vs")):
    """Ascending frequencies (rad/s) of the lateral block at q = 0 (decoupled from u there)."""
    K, _, M = linearization(model, np.zeros(model.ndof))
    lat = np.concatenate([np.arange(model.ndof)[model.slices[f]] for f in fields if f in model.span.fields])
    axial = np.setdiff1d(np.arange(model.ndof), lat)
    assert np.all(K[np.ix_(lat, axial)] == 0) and np.all(M[np.ix_(lat, axial)] == 0)
    return np.sqrt(eigh(K[np.ix_(lat, lat)], M[np.ix_(lat, lat)], eigvals_only=True))


def eb_cantilever(section, length):
    return BETA_L**2 / length**2 * np.sqrt(section.EI / section.rhoA)


def eb_pinned(section, length, n=3):
    return (np.arange(1, n + 1) * np.pi / length) ** 2 * np.sqrt(section.EI / section.rhoA)


@pytest.mark.parametrize("basis,n", [("modes", 12), ("fe", 64)])
def test_euler_bernoulli_cantilever(basis, n):
    m = BeamModel(span(basis, n, L, fields=EB_FIELDS), SEC, NoMotion(), **EB_ONLY)
    assert "shear" not in m.terms and "rotary_inertia" not in m.terms
    w = lateral_frequencies(m)[:3]
    np.testing.assert_allclose(w, eb_cantilever(SEC, L), rtol=1e-6)


def test_hermite_frequencies_converge_at_order_four():
    """Cubic Hermite elements: eigenvalue error O(h^4) (observed rate between 8, 16, 32 elements)."""
    exact = eb_cantilever(SEC, L)
    errors = [lateral_frequencies(BeamModel(span("fe", n, L, fields=EB_FIELDS), SEC, NoMotion(), **EB_ONLY))[:3]
              / exact - 1 for n in (8, 16, 32)]
    assert np.all(np.array(errors) > 0)  # Rayleigh-Ritz: from above
    for coarse, fine in zip(errors, errors[1:]):
        np.testing.assert_allclose(np.log2(coarse / fine), 4.0, atol=0.1)


@pytest.mark.parametrize("basis,n", [("modes", 12), ("fe", 64)])
def test_euler_bernoulli_pinned_pinned(basis, n):
    m = BeamModel(span(basis, n, L, "pinned", "pinned", fields=EB_FIELDS), SEC, NoMotion(), **EB_ONLY)
    np.testing.assert_allclose(lateral_frequencies(m)[:3], eb_pinned(SEC, L), rtol=1e-6)


# A stubby beam: L = 1 m, radius of gyration r = sqrt(I/A) = 0.1 m, L/r = 10.
STUB_L, STUB_A, STUB_I = 1.0, 0.04, 4e-4
STUB = Section(RHO, E, G, STUB_A, STUB_I, KAPPA)


def timoshenko_pinned(section, length, n):
    """Lower root of (rho I)(rho A/kGA) w^4 - (rho A + rho I a^2 + rho A EI a^2/kGA) w^2 + EI a^4 = 0.

    From w = W sin(a x), psi = Psi cos(a x), a = n pi/L in
    rho A w_tt = kGA (w'' - psi'),  rho I psi_tt = EI psi'' + kGA (w' - psi).
    """
    s, a = section, n * np.pi / length
    c4 = s.rhoI * s.rhoA / s.kGA
    c2 = s.rhoA + s.rhoI * a * a + s.rhoA * s.EI * a * a / s.kGA
    c0 = s.EI * a**4
    return np.sqrt((c2 - np.sqrt(c2 * c2 - 4 * c4 * c0)) / (2 * c4))


def timoshenko_cantilever_first(section, length):
    """First root of the clamped-free Timoshenko frequency determinant, by shooting."""
    s = section

    def ode(w):
        def f(x, y):
            W, dW, P, dP = y
            return [dW, dP - s.rhoA * w * w * W / s.kGA, dP, (-s.rhoI * w * w * P - s.kGA * (dW - P)) / s.EI]
        return f

    def determinant(w):
        rows = []
        for y0 in ([0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]):  # W(0) = Psi(0) = 0
            W, dW, P, dP = solve_ivp(ode(w), (0.0, length), y0, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
            rows.append([dP, dW - P])  # free end: moment EI psi' = 0, shear kGA (w' - psi) = 0
        return np.linalg.det(np.array(rows))

    eb = eb_cantilever(s, length)[0]
    grid = np.linspace(0.5 * eb, eb, 60)
    d = [determinant(w) for w in grid]
    k = next(i for i in range(len(grid) - 1) if np.sign(d[i]) != np.sign(d[i + 1]))
    return brentq(determinant, grid[k], grid[k + 1], xtol=1e-10, rtol=1e-13)


@pytest.mark.parametrize("basis,n", [("modes", 14), ("fe", 32)])
def test_timoshenko_pinned_pinned(basis, n):
    m = BeamModel(span(basis, n, STUB_L, "pinned", "pinned"), STUB, NoMotion())
    assert {"shear", "rotary_inertia"} <= set(m.terms)
    w = lateral_frequencies(m)[:3]
    exact = np.array([timoshenko_pinned(STUB, STUB_L, k) for k in (1, 2, 3)])
    assert np.all(exact < 0.85 * eb_pinned(STUB, STUB_L))  # the effect is large at L/r = 10
    np.testing.assert_allclose(w, exact, rtol=1e-5)


@pytest.fixture(scope="module")
def stub_cantilever_exact():
    return timoshenko_cantilever_first(STUB, STUB_L)


@pytest.mark.parametrize("basis,n", [("modes", 10), ("fe", 32)])
def test_timoshenko_cantilever(basis, n, stub_cantilever_exact):
    m = BeamModel(span(basis, n, STUB_L), STUB, NoMotion())
    w1 = lateral_frequencies(m)[0]
    eb = eb_cantilever(STUB, STUB_L)[0]
    assert w1 < 0.92 * eb  # shear and rotary inertia lower it by 8.6 % at L/r = 10
    assert w1 == pytest.approx(stub_cantilever_exact, rel=1e-6)


# Hodges & Rutkowski (1981), first flapwise mode of a uniform rotating cantilever,
# eta = Omega sqrt(rho A L^4/EI) -> omega sqrt(rho A L^4/EI); eta = 0 is beta_1^2 = 3.5160.
HODGES_RUTKOWSKI = {0.0: 3.5160, 1.0: 3.6816, 2.0: 4.1373, 4.0: 5.5850}


def rotating_lag_frequency(section, eta, modes=12):
    scale = np.sqrt(section.rhoA * L**4 / section.EI)
    m = BeamModel(span("modes", modes, L, fields=EB_FIELDS), section, ConstantSpin(eta / scale), **EB_ONLY)
    q = static_solve(m)
    w, growth = gyroscopic_frequencies(*linearization(m, q))
    assert growth < 1e-8, growth  # stable: imaginary eigenvalues, up to round-off of the spectrum
    return w[0] * scale


@pytest.mark.parametrize("eta", sorted(HODGES_RUTKOWSKI))
def test_rotating_cantilever_in_plane_inextensible_limit(eta):
    """With the axial stiffness raised 1e4 times, the Coriolis coupling to stretching
    vanishes and omega_lag^2 = omega_flap^2 - Omega^2 holds exactly (same tension, same
    shapes); the only tolerance is the rounding of the published 4-decimal values."""
    stiff = copy.copy(SEC)
    stiff.EA = 1e4 * SEC.EA
    flap = HODGES_RUTKOWSKI[eta]
    expected = np.sqrt(flap**2 - eta**2)
    rounding = flap * 0.5e-4 / expected  # |d lag| from |d flap| <= 0.5e-4
    assert abs(rotating_lag_frequency(stiff, eta) - expected) <= rounding


@pytest.mark.parametrize("eta", sorted(HODGES_RUTKOWSKI))
def test_rotating_cantilever_in_plane_table1(eta):
    """Table 1 beam: the Coriolis coupling with the (stiff) axial motion lowers the lag
    frequency by O(rho Omega^2 L^2/E) relative (8e-5 at eta = 4); tolerance: the rounding
    of the published value plus twice that estimate."""
    flap = HODGES_RUTKOWSKI[eta]
    expected = np.sqrt(flap**2 - eta**2)
    Omega = eta / np.sqrt(SEC.rhoA * L**4 / SEC.EI)
    coupling = RHO * Omega**2 * L**2 / E
    lag = rotating_lag_frequency(SEC, eta)
    assert abs(lag - expected) <= flap * 0.5e-4 / expected + 2 * coupling * expected


def _coriolis_extension_shift(eta):
    """First-order estimate of d(omega_lag)/omega_lag from the Coriolis coupling with
    quasi-static stretching: U = -2 i omega Omega (rho A/EA) Psi with Psi'' = V,
    Psi(0) = Psi'(L) = 0, fed back through 2 rho A Omega u' into the lateral equation:
    omega^2 (int V^2 + 4 Omega^2 (rho/E) int Psi'^2) = omega_0^2 int V^2, so
    d omega/omega = -2 (rho Omega^2 L^2/E) c, c = int Psi'^2/(L^2 int V^2), with V the
    (non-rotating) Euler-Bernoulli cantilever mode; exact as eta -> 0."""
    from scipy.integrate import quad

    b = BETA_L[0] / L
    sigma = (np.cosh(b * L) + np.cos(b * L)) / (np.sinh(b * L) + np.sin(b * L))
    V = lambda x: np.cosh(b * x) - np.cos(b * x) - sigma * (np.sinh(b * x) - np.sin(b * x))
    iV = lambda x: (np.sinh(b * x) - np.sin(b * x) - sigma * (np.cosh(b * x) + np.cos(b * x))) / b
    dPsi = lambda x: iV(x) - iV(L)  # -int_x^L V
    c = quad(lambda x: dPsi(x) ** 2, 0, L, epsrel=1e-12)[0] / (L**2 * quad(lambda x: V(x) ** 2, 0, L, epsrel=1e-12)[0])
    Omega = eta / np.sqrt(SEC.rhoA * L**4 / SEC.EI)
    return -2 * RHO * Omega**2 * L**2 / E * c


@pytest.mark.parametrize("eta", [0.5, 1.0])
def test_coriolis_extension_coupling_shift(eta):
    """The Table 1 lag frequency against the inextensible limit: the small shift is the
    Coriolis term's doing and matches its perturbation estimate (error O(eta^2))."""
    stiff = copy.copy(SEC)
    stiff.EA = 1e4 * SEC.EA
    shift = rotating_lag_frequency(SEC, eta) / rotating_lag_frequency(stiff, eta) - 1
    assert shift == pytest.approx(_coriolis_extension_shift(eta), rel=1e-2)


# -- Example 3: the critical speed of a beam pointing inward from the rim of a wheel ---------


def _inward_critical_speed_euler_bernoulli(R=10.0):
    """Divergence speed of an inextensible Euler-Bernoulli cantilever clamped at radius R
    and pointing inward (distance to the axis R - x), by shooting on
    EI v'''' - (N v')' - rho A omega^2 v = 0, N(x) = -rho A omega^2 int_x^L (R - s) ds,
    clamped at x = 0, free (v'' = 0, EI v''' - N v' = 0) at x = L."""
    def determinant(omega):
        c = SEC.rhoA * omega**2
        N = lambda x: -c * ((R * L - L * L / 2) - (R * x - x * x / 2))
        dN = lambda x: c * (R - x)

        def f(x, y):
            return [y[1], y[2], y[3], (dN(x) * y[1] + N(x) * y[2] + c * y[0]) / SEC.EI]

        rows = []
        for y0 in ([0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]):
            y = solve_ivp(f, (0.0, L), y0, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
            rows.append([y[2], SEC.EI * y[3] - N(L) * y[1]])
        return np.linalg.det(np.array(rows))

    return brentq(determinant, 3.0, 3.5, xtol=1e-13)


def _model_critical_speed(section, fields=("u", "vb", "vs"), drop=(), R=10.0):
    """Speed at which the tangent K about the steady (compressed) state loses definiteness."""
    def smallest(omega):
        m = BeamModel(span("modes", 12, L, fields=fields), section, ConstantSpin(omega), root_offset=-R, drop=drop)
        K, _, _ = linearization(m, static_solve(m))
        return np.linalg.eigvalsh(0.5 * (K + K.T))[0]

    # xtol 1e-9: the smallest eigenvalue's round-off (~3e-9 against a slope of ~10 per rad/s) makes
    # its sign random within ~3e-10 rad/s of the root, and there K is singular; a tighter xtol walks
    # brentq into that band (the assertion below asks for 3e-8 rad/s)
    return brentq(smallest, 3.0, 3.5, xtol=1e-9)


@pytest.fixture(scope="module")
def inward_critical_eb():
    return _inward_critical_speed_euler_bernoulli()


def test_example3_critical_speed_inextensible_euler_bernoulli(inward_critical_eb):
    stiff = copy.copy(SEC)
    stiff.EA = 1e4 * SEC.EA
    omega = _model_critical_speed(stiff, fields=EB_FIELDS, drop=("shear", "rotary_inertia"))
    assert omega == pytest.approx(inward_critical_eb, rel=1e-8)


def test_example3_critical_speed_full_model(inward_critical_eb):
    """Table 1 Timoshenko beam, Green strain: shear flexibility lowers the buckling speed by
    about N/(2 kGA) relative (N = rho A omega^2 (R L - L^2/2) = 627 N, the root compression)
    and the prestrain a little more; tolerance twice N/kGA.  (3.2336 rad/s: 0.14 % below
    the paper's 3.238-3.239.)"""
    omega = _model_critical_speed(SEC)
    N = SEC.rhoA * omega**2 * (10.0 * L - L * L / 2)
    assert omega < inward_critical_eb
    assert omega == pytest.approx(inward_critical_eb, rel=2 * N / SEC.kGA)
