"""Linearized dynamics about the steady spinning state (flexdyn.modes, ``flexdyn modes``).

Every number checked comes from outside the code:

* non-rotating Euler-Bernoulli frequencies, closed form (cantilever beta_n L, pinned-pinned n pi),
  on the beam path and on a solid mesh;
* the rotating cantilever of Hodges & Rutkowski (1981): the planar beam moves in the plane of
  rotation, so an inextensible Euler-Bernoulli beam has omega_in^2 = omega_flap^2 - Omega^2
  exactly (same tension, same shapes); the solid also has the flapwise (z) motion, compared with
  the table directly;
* the critical speeds of Examples 2 and 3 against divergence speeds computed by shooting on the
  Euler-Bernoulli buckling ODE with the centrifugal axial force (scipy, independent of the model),
  the gap to the full Timoshenko model bounded by the shear-flexibility estimate N/kGA.
"""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import flexdyn
from flexdyn.cli import main
from flexdyn.analysis.modes import parse_omegas
from flexdyn.solvers.eigen import eigen_dense, spectrum

from beam_helpers import AREA, E, G, INERTIA, KAPPA, RHO

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EX1, EX2, EX3 = (str(EXAMPLES / f"weng1992_ex{k}.toml") for k in (1, 2, 3))
RHOA, EI, EA, KGA = RHO * AREA, E * INERTIA, E * AREA, KAPPA * G * AREA
EULER_BERNOULLI = {"terms.drop": ["shear", "rotary_inertia"]}
#: E A raised 1e4 times with rho A and E I kept (area x 1e4, density / 1e4): the inextensible limit.
INEXTENSIBLE = {"body.area": AREA * 1e4, "material.density": RHO * 1e-4}
XTOL = 1e-6  # rad/s, the brentq tolerance of the critical speed

#: Hodges & Rutkowski (1981), flapwise frequencies of a uniform rotating cantilever, root on
#: the axis: eta = Omega sqrt(rho A L^4/EI) -> omega sqrt(rho A L^4/EI), modes 1 and 2.
ETA = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0])
FLAP1 = np.array([3.5160, 3.6816, 4.1373, 4.7973, 5.5850, 6.4495, 7.3604, 9.2568, 11.2023, 13.1702])
FLAP2 = np.array([22.0345, 22.1810, 22.6149, 23.3203, 24.2733, 25.4461, 26.8091, 29.9954, 33.6404, 37.6031])
BETA_L = np.array([1.8751040687, 4.6940911330, 7.8547574382])


def scene(path, **overrides):
    return flexdyn.load_scene(path).replace(**overrides)


def nondimensional(length):
    return np.sqrt(RHOA * length**4 / EI)


# -- non-rotating closed forms ------------------------------------------------------------------


@pytest.mark.parametrize("basis,rtol", [({"beam.modes": 12}, 1e-6),
                                        ({"beam.basis": "fe", "beam.elements": 32}, 3e-6)])
def test_beam_cantilever_at_rest_is_euler_bernoulli(basis, rtol):
    """12 assumed modes: converged to 1e-6. 32 cubic Hermite elements: the O(h^4) discretization
    error of the third mode is 2.5e-6 (test_beam_modes checks the rate), hence 3e-6."""
    r = flexdyn.modes(scene(EX1, **EULER_BERNOULLI, **basis), omegas=[0.0], count=3)
    exact = BETA_L**2 / 10.0**2 * np.sqrt(EI / RHOA)
    np.testing.assert_allclose(r.frequencies[0], exact, rtol=rtol)
    assert r.critical["critical_omega"] is None


def test_beam_pinned_pinned_at_rest_is_euler_bernoulli():
    r = flexdyn.modes(scene(EX2, **EULER_BERNOULLI, **{"beam.modes": 12}), omegas=[0.0], count=3)
    exact = (np.arange(1, 4) * np.pi / 20.0) ** 2 * np.sqrt(EI / RHOA)
    np.testing.assert_allclose(r.frequencies[0], exact, rtol=1e-6)


def _solid_cantilever(elements):
    return scene(EX1, **{"solid.elements": elements, "solid.clamp": "sliding"})


def test_solid_cantilever_bending_at_rest_is_euler_bernoulli():
    """Square section of the same EI and rho A (side 0.039 m, L/side = 254), sliding clamp.

    The first bending pair (y and z, equal by symmetry) converges to beta_1^2 from above at about
    O(h^2) on hex2 (error 0.13 % on 20 elements, 0.036 % on 40, 0.013 % on 80; shear and rotary
    inertia add (side/L)^2 ~ 2e-5): the tolerance is 0.05 % on 40 elements, and the error must
    fall at least 2.5 times from 20 to 40 elements.  The y and z pair agree only to ~1e-5: the
    stiffness of a slender solid has cond(K) ~ 5e11 (axial EA/h against bending), so the lowest
    eigenvalues carry relative errors up to eps cond(K) whatever the solver."""
    exact = BETA_L[0] ** 2 / 10.0**2 * np.sqrt(EI / RHOA)
    errors = []
    for n in (20, 40):
        w = flexdyn.modes(_solid_cantilever(n), model="solid", omegas=[0.0], count=2).frequencies[0]
        assert w[1] == pytest.approx(w[0], rel=2e-5)  # y and z bending: equal up to the conditioning floor
        errors.append(w[0] / exact - 1)
    assert 0 < errors[1] < 5e-4
    assert errors[0] / errors[1] > 2.5


def _cantilever_shape(x, length=10.0):
    """The first Euler-Bernoulli cantilever mode, |phi_1(x)| / max |phi_1|."""
    b = BETA_L[0]
    k, s = b / length, (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))
    phi = np.cosh(k * x) - np.cos(k * x) - s * (np.sinh(k * x) - np.sin(k * x))
    return np.abs(phi) / np.abs(phi).max()


def test_solid_mode_shapes_as_vtk(tmp_path):
    """``shapes=True`` writes one VTK frame per speed.  At rest the first bending shape (a y-z mix of
    the degenerate pair: its magnitude is the shape) approaches the Euler-Bernoulli phi_1 at about
    O(h^2): measured largest deviation 1.9e-3 on 10 elements, 5.1e-4 on 20.  At 3 rad/s the pair
    splits: mode 1 in the plane of rotation (y, softened), mode 2 flapwise (z)."""
    import meshio

    deviation = []
    for n in (10, 20):
        out = tmp_path / f"n{n}"
        flexdyn.modes(_solid_cantilever(n), model="solid", omegas=[0.0, 3.0], count=2, out=out, shapes=True)
        frames = sorted((out / "shapes" / "vtk").glob("*.vtu"))
        assert len(frames) == 2 and (out / "shapes" / "solution.pvd").exists()
        rest = meshio.read(frames[0])
        size = np.linalg.norm(rest.point_data["mode1"], axis=1)
        assert size.max() == pytest.approx(1.0, abs=1e-6)  # the imaginary part is ~1e-5 at rest
        deviation.append(np.abs(size - _cantilever_shape(rest.points[:, 0])).max())
    assert deviation[0] < 2.5e-3 and deviation[0] / deviation[1] > 3.0
    spun = meshio.read(frames[1]).point_data
    lateral, flap = np.abs(spun["mode1"]).max(axis=0), np.abs(spun["mode2"]).max(axis=0)
    assert lateral[1] > 0.999 and lateral[2] < 1e-4 and flap[2] > 0.999 and flap[1] < 1e-4
    assert np.abs(spun["steady"][:, 0]).max() > 0  # the centrifugal stretch


# -- the rotating cantilever (Hodges & Rutkowski 1981) -------------------------------------------


def test_rotating_cantilever_in_plane_inextensible_table():
    """Inextensible Euler-Bernoulli beam in the plane of rotation, 12 assumed modes: modes 1 and 2
    equal sqrt(table^2 - eta^2) within the rounding of the 4-decimal table, at all ten speeds."""
    scale = nondimensional(10.0)
    r = flexdyn.modes(scene(EX1, **EULER_BERNOULLI, **INEXTENSIBLE, **{"beam.modes": 12}),
                      omegas=ETA / scale, count=2)
    for k, flap in enumerate((FLAP1, FLAP2)):
        expected = np.sqrt(flap**2 - ETA**2)
        rounding = flap * 0.5e-4 / expected  # |d in-plane| from |d flap| <= 0.5e-4
        assert np.all(np.abs(r.frequencies[:, k] * scale - expected) <= rounding + 1e-9), k
    assert r.critical["critical_omega"] is None


def test_rotating_cantilever_in_plane_table1_coriolis():
    """Table 1 beam (Timoshenko, finite EA), mode 1: the Coriolis coupling with axial motion and the
    shear flexibility lower it slightly; tolerance: rounding + 2 rho Omega^2 L^2 / E (coupling,
    test_beam_modes) + 2 (r/L)^2 (1 + E/kG) (shear and rotary inertia, r^2 = I/A)."""
    scale = nondimensional(10.0)
    eta = ETA[:5]
    r = flexdyn.modes(scene(EX1, **{"beam.modes": 12}), omegas=eta / scale, count=1)
    expected = np.sqrt(FLAP1[:5] ** 2 - eta**2)
    Omega = eta / scale
    tol = (FLAP1[:5] * 0.5e-4 / expected + 2 * RHO * Omega**2 * 100.0 / E * expected
           + 2 * INERTIA / AREA / 100.0 * (1 + E / (KAPPA * G)) * expected)
    assert np.all(np.abs(r.frequencies[:, 0] * scale - expected) <= tol)


def test_rotating_cantilever_flapwise_on_the_solid():
    """Solid square-section cantilever, 40 hex2 elements, sliding clamp: the out-of-plane (z) mode
    is the second frequency (the in-plane one is softened by Omega^2). Against the table at eta = 2
    and 4; tolerance 0.05 %, the discretization error of the non-rotating check, plus the rounding."""
    scale = nondimensional(10.0)
    eta = np.array([2.0, 4.0])
    r = flexdyn.modes(_solid_cantilever(40), model="solid", omegas=eta / scale, count=2)
    for i, k in enumerate((2, 4)):
        flap = FLAP1[k]
        assert r.frequencies[i, 1] * scale == pytest.approx(flap, rel=5e-4 + 0.5e-4 / flap)
        in_plane = np.sqrt(flap**2 - eta[i] ** 2)  # plus the Coriolis shift, 1e-4 relative here
        assert r.frequencies[i, 0] * scale == pytest.approx(in_plane, rel=6e-4 + 0.5e-4 / in_plane)


# -- critical speeds --------------------------------------------------------------------------------


def _shooting_critical_speed(N, dN, length, v0s, ends, bracket):
    """Divergence speed of EI v'''' - (N v')' - rho A omega^2 v = 0 (inextensible Euler-Bernoulli, in the
    plane of rotation) by shooting: two starts ``v0s`` at x = 0, the 2x2 determinant of ``ends``."""
    def determinant(omega):
        c = RHOA * omega**2

        def f(x, y):
            return [y[1], y[2], y[3], (dN(x, c) * y[1] + N(x, c) * y[2] + c * y[0]) / EI]

        rows = [ends(solve_ivp(f, (0.0, length), y0, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1], c)
                for y0 in v0s]
        return np.linalg.det(np.array(rows))

    return brentq(determinant, *bracket, xtol=1e-12)


def example2_euler_bernoulli():
    """Pinned-pinned, L = 20 m, root on the axis, both ends held axially: EA u'' = -rho A omega^2 x
    with u(0) = u(L) = 0 gives N = rho A omega^2 (L^2/6 - x^2/2); pinned: v = v'' = 0 at both ends."""
    L = 20.0
    return _shooting_critical_speed(lambda x, c: c * (L * L / 6 - x * x / 2), lambda x, c: -c * x, L,
                                    ([0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]),
                                    lambda y, c: [y[0], y[2]], (1.5, 2.6))


def example3_euler_bernoulli(R=10.0):
    """Clamped at radius R, pointing inward (distance R - x): N = -rho A omega^2 int_x^L (R - s) ds;
    clamped v = v' = 0 at x = 0, free v'' = 0, EI v''' - N v' = 0 at x = L (as test_beam_modes)."""
    L = 10.0

    def N(x, c):
        return -c * ((R * L - L * L / 2) - (R * x - x * x / 2))

    return _shooting_critical_speed(N, lambda x, c: c * (R - x), L,
                                    ([0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]),
                                    lambda y, c: [y[2], EI * y[3] - N(L, c) * y[1]], (3.0, 3.5))


@pytest.fixture(scope="module")
def critical_eb():
    return {2: example2_euler_bernoulli(), 3: example3_euler_bernoulli()}


@pytest.mark.parametrize("example,path,grid", [(2, EX2, "1.5:3:7"), (3, EX3, "2.5:4:7")])
def test_critical_speed_inextensible_euler_bernoulli(example, path, grid, critical_eb):
    """The model reduced to inextensible Euler-Bernoulli (12 modes) buckles where the shooting does."""
    r = flexdyn.modes(scene(path, **EULER_BERNOULLI, **INEXTENSIBLE, **{"beam.modes": 12}), omegas=grid, count=2)
    assert r.critical["critical_omega"] == pytest.approx(critical_eb[example], abs=2 * XTOL)


@pytest.mark.parametrize("example,path,grid,model_value",
                         [(2, EX2, "0:3.3285:16", 2.18177), (3, EX3, None, 3.23365)])
def test_example_critical_speeds(example, path, grid, model_value, critical_eb):
    """The shipped scenes (8 modes, Timoshenko, Green strain): shear flexibility lowers the speed by about
    N/(2 kGA) relative, N the largest axial compression (Example 2: rho A w^2 L^2/3 at the tip; Example 3:
    rho A w^2 (R L - L^2/2) at the root); tolerance twice N/kGA against the shooting value. The lowest
    frequency falls through zero at the bracketed root: positive below it, a growth rate (< 0) above."""
    r = flexdyn.modes(flexdyn.load_scene(path), omegas=grid, count=3)
    c = r.critical
    wc = c["critical_omega"]
    assert c["model"] == "beam" and c["tolerance"] == XTOL
    lo, hi = c["bracket"]
    assert lo < wc < hi and (wc - lo) > 1e-3 and (hi - wc) > 1e-3  # found by brentq, not read off the grid
    L, R = (20.0, 0.0) if example == 2 else (10.0, 10.0)
    N = RHOA * wc**2 * (L * L / 3 if example == 2 else R * L - L * L / 2)
    assert wc < critical_eb[example]
    assert wc == pytest.approx(critical_eb[example], rel=2 * N / KGA)
    assert wc == pytest.approx(model_value, abs=1e-5)
    below, above = r.omegas < wc, r.omegas > wc
    assert np.all(r.frequencies[below, 0] > 0) and np.all(r.frequencies[above, 0] < 0)
    assert np.all(np.diff(r.frequencies, axis=1) >= 0)


def test_solid_example3_critical_speed(critical_eb):
    """Example 3 on the solid (20 hex2 elements, square section, sliding clamp), the shift-invert
    indicator: 3.2380 rad/s, against the Euler-Bernoulli shooting 3.2338; the solid converges from
    above (10 elements: +0.47 %, 20: +0.13 %), so the tolerance is 0.2 % on 20 elements."""
    r = flexdyn.modes(scene(EX3, **{"solid.elements": 20, "solid.clamp": "sliding"}), model="solid",
                      omegas="3:3.5:2", count=2)
    wc = r.critical["critical_omega"]
    assert r.critical["model"] == "solid" and r.critical["bracket"] == [3.0, 3.5]
    assert 0 < wc / critical_eb[3] - 1 < 2e-3
    assert r.frequencies[0, 0] > 0 > r.frequencies[1, 0]


@pytest.mark.parametrize("model,path,overrides", [("beam", EX3, {}), ("solid", EX1, {"solid.elements": 6}),
                                                   ("reduced", EX1, {"solid.elements": 6, "reduced.speed": 0.0})])
def test_one_model_per_sweep_equals_a_fresh_model_per_speed(model, path, overrides):
    """The sweep builds one model and evaluates it in each speed's frame; building it anew at each speed
    (the scene with motion.kind = "constant", motion.omega = w) gives the same numbers (the solid
    up to its conditioning floor, ~eps cond(K) ~ 1e-5, see the sparse/dense test)."""
    sc = scene(path, **overrides)
    a = flexdyn.modes(sc, model=model, omegas="0:4:3", count=4)
    b = flexdyn.modes(sc, model=model, omegas="0:4:3", count=4, fresh=True)
    rtol = 1e-9 if model == "beam" else 2e-5  # the reduced model's basis: from the solid's eigsh (at rest
    # for both: by default each fresh model's basis would be at its own speed)
    np.testing.assert_allclose(a.frequencies, b.frequencies, rtol=rtol)
    np.testing.assert_allclose(a.indicator, b.indicator, rtol=rtol, atol=1e-9)


@pytest.mark.parametrize("model,path,overrides", [("beam", EX3, {}), ("solid", EX1, {"solid.elements": 4})])
def test_the_sweep_never_changes_its_model(model, path, overrides):
    """Issue 11: an analysis never mutates the model it analyses.  The sweep's one model keeps its
    motion (the object and its rate) through steady states and spectra at three other speeds; each
    speed is a frame state handed to evaluate_in_frame, and gives what a model built at that speed
    gives (the test above)."""
    from flexdyn.analysis.modes import _Sweep

    sweep = _Sweep(scene(path, **overrides), model, 4.0)
    motion = sweep.system.motion
    for w in (0.5, 2.0, 3.0):
        sweep.analyse(w, None, 2)
    assert sweep.system.motion is motion and motion.rate(0.0) == 4.0


def test_critical_speed_is_grid_independent():
    coarse = flexdyn.modes(flexdyn.load_scene(EX3), omegas="0:5:6", count=1).critical["critical_omega"]
    fine = flexdyn.modes(flexdyn.load_scene(EX3), omegas="3.2:3.3:3", count=1).critical["critical_omega"]
    assert coarse == pytest.approx(fine, abs=2 * XTOL)


# -- pieces ---------------------------------------------------------------------------------------


def test_spectrum_signed_frequencies():
    lam = np.array([2j, -2j, 1.5, -1.5, 5j, -5j, 7j, -7j])
    w, g, index = spectrum(lam)
    np.testing.assert_allclose(w, [-1.5, 2.0, 5.0, 7.0])
    np.testing.assert_allclose(g, [1.5, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(lam[index], [1.5, 2j, 5j, 7j])
    w6, g6, index6 = spectrum(lam, 6)
    np.testing.assert_allclose(w6[:4], w)
    assert np.isnan(w6[4:]).all() and np.isnan(g6[4:]).all() and list(index6[4:]) == [-1, -1]


def _gyroscopic_pair(a, b, g):
    """M = I, C = g [[0, -1], [1, 0]], K = -diag(a, b): lambda^4 + (g^2 - a - b) lambda^2 + a b = 0."""
    return -np.diag([a, b]), g * np.array([[0.0, -1.0], [1.0, 0.0]]), np.eye(2)


def test_spectrum_flutter_of_a_gyroscopic_pair():
    """Gyroscopic stabilization of two negative stiffnesses (a, b) = (1, 4): stable for g > sqrt(a) + sqrt(b)
    = 3, flutter below.  Closed form: lambda^2 = (-p +- sqrt(p^2 - 4ab)) / 2, p = g^2 - a - b; in flutter
    (p^2 < 4ab) lambda = (ab)^(1/4) exp(i theta / 2), theta = arg(lambda^2), a growing root mu + i w."""
    a, b = 1.0, 4.0
    g = 3.5  # stable: two neutral frequencies
    p = g * g - a - b
    exact = np.sqrt([(p - np.sqrt(p * p - 4 * a * b)) / 2, (p + np.sqrt(p * p - 4 * a * b)) / 2])
    w, growth, _ = spectrum(eigen_dense(*_gyroscopic_pair(a, b, g))[0])
    np.testing.assert_allclose(w, exact, rtol=1e-12)
    assert np.all(growth == 0.0)
    g = 2.8  # flutter: one growing oscillation (its decaying mirror dropped)
    p = g * g - a - b
    lam2 = complex(-p, np.sqrt(4 * a * b - p * p)) / 2
    root = (a * b) ** 0.25 * np.exp(0.5j * np.angle(lam2))
    w, growth, _ = spectrum(eigen_dense(*_gyroscopic_pair(a, b, g))[0])
    assert w.size == 1 and root.real > 0.1
    assert w[0] == pytest.approx(root.imag, rel=1e-12) and growth[0] == pytest.approx(root.real, rel=1e-12)


@pytest.mark.parametrize("text", ["1:2", "a:2:3", "2:1:4", "0:1:0", "0:1:1.5", "0:inf:3", ""])
def test_parse_omegas_rejects(text):
    with pytest.raises(ValueError):
        parse_omegas(text)


def test_parse_omegas():
    np.testing.assert_allclose(parse_omegas("0:3:4"), [0.0, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(parse_omegas("2:2:1"), [2.0])


def test_sparse_and_dense_eigen_solvers_agree():
    """The solid's shift-invert Arnoldi against a dense eig of the same (small) pencil, at speed.

    Tolerance 2e-5 relative: cond(K) ~ 5e11 on this slender mesh, so the low eigenvalues of either
    solver are determined only to about eps cond(K) (the dense QZ is the less accurate of the two)."""
    import scipy.sparse as sp
    from flexdyn.analysis.modes import _system, linearize, steady_state
    from flexdyn.solvers.eigen import eigen_sparse

    system = _system(_solid_cantilever(6), "solid", 3.0)
    K, C, M = linearize(system, steady_state(system))
    assert sp.issparse(K)
    dense = spectrum(eigen_dense(K.toarray(), C.toarray(), M.toarray())[0], 6)[0]
    sparse = spectrum(eigen_sparse(K, C, M, 6)[0], 6)[0]
    np.testing.assert_allclose(sparse, dense, rtol=2e-5)


# -- command line ---------------------------------------------------------------------------------


def test_cli_modes_writes_files(tmp_path, capsys):
    assert main(["modes", EX3, "--omega", "2:4:5", "--count", "3", "--out", str(tmp_path)]) == 0
    with open(tmp_path / "modes.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["omega", "w1", "w2", "w3", "g1", "g2", "g3"]
    data = np.array(rows[1:], float)
    np.testing.assert_allclose(data[:, 0], [2.0, 2.5, 3.0, 3.5, 4.0])
    assert np.all(np.diff(data[:, 1:4], axis=1) >= 0)
    # below the critical speed all modes are neutral; above it mode 1 diverges at rate -w1
    np.testing.assert_array_equal(data[:3, 4:], 0.0)
    np.testing.assert_allclose(data[3:, 4], -data[3:, 1], rtol=1e-12)
    np.testing.assert_array_equal(data[3:, 5:], 0.0)
    critical = json.loads((tmp_path / "critical.json").read_text())
    assert {"critical_omega", "model", "tolerance", "method", "bracket"} <= set(critical)
    assert critical["model"] == "beam" and critical["bracket"] == [3.0, 3.5]
    assert critical["critical_omega"] == pytest.approx(3.23365, abs=1e-5)
    assert critical["flutter"]["first_omega"] is None
    assert (tmp_path / "campbell.png").stat().st_size > 0
    assert "3.2336" in capsys.readouterr().out


def test_cli_modes_without_critical_speed(tmp_path):
    assert main(["modes", EX3, "--omega", "0:2:3", "--out", str(tmp_path), "--quiet",
                 "--set", "beam.modes=4"]) == 0
    assert json.loads((tmp_path / "critical.json").read_text())["critical_omega"] is None


@pytest.mark.parametrize("bad", ["1:2", "x:2:3", "3:1:5", "0:1:0"])
def test_cli_modes_bad_omega_exits_2(tmp_path, capsys, bad):
    assert main(["modes", EX3, "--omega", bad, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--omega" in err and bad in err
    assert not (tmp_path / "modes.csv").exists()


def test_cli_modes_unknown_key_exits_2(tmp_path, capsys):
    assert main(["modes", EX3, "--omega", "0:1:2", "--set", "motion.nope=1", "--out", str(tmp_path)]) == 2
    assert "motion.nope" in capsys.readouterr().err


def test_time_domain_agrees_with_the_linear_critical_speed():
    """Example 3 on the beam path, 60 s from a 1 cm deflection: 4 mrad/s below the critical
    speed that modes() brackets (3.2336478) the tip stays within its start (measured 0.0100 m
    at 3.2296), 4 mrad/s above it grows (measured: past the 10 m bound at 30.9 s at 3.2376)."""
    scene = flexdyn.load_scene("examples/weng1992_ex3.toml", overrides=["output.plot=false"])
    critical = flexdyn.modes(scene, omegas=np.linspace(3.2, 3.27, 3), count=2, plot=False).critical
    wc = critical["critical_omega"]
    below = flexdyn.run(scene.replace(motion__omega=wc - 0.004), progress=False)
    above = flexdyn.run(scene.replace(motion__omega=wc + 0.004), progress=False)
    assert below.status == "ok" and np.abs(below.probes["tip"][:, 1]).max() < 0.0101
    assert np.abs(above.probes["tip"][:, 1]).max() > 1.0


def test_time_domain_grows_at_the_linearized_rate():
    """Example 3 at 3.239 rad/s from a 0.1 mm deflection at rest: the tip grows like exp(mu t) with the
    growth rate ``modes`` gives (g1 = 0.21871 1/s).  Fit of log|v| over 16-24 s, where the tip is still
    below 1 cm (linear): the decaying twin exp(-mu t) is down to 1e-3 of the growing part by 16 s and
    the oscillatory modes wobble the fit by a few 1e-4; measured 0.21862, tolerance 2e-3 relative."""
    speed = 3.239
    mu = flexdyn.modes(flexdyn.load_scene(EX3), omegas=[speed], count=1).growth[0, 0]
    r = flexdyn.run(flexdyn.load_scene(EX3, **{"motion.omega": speed, "initial.amplitude": 1e-4, "time.end": 24.0}))
    window = r.t >= 16.0
    v = np.abs(r.probes["tip"][window, 1])
    assert v.max() < 0.01
    rate = np.polyfit(r.t[window], np.log(v), 1)[0]
    assert rate == pytest.approx(mu, rel=2e-3)


@pytest.mark.slow
def test_frozen_modes_explain_the_strip_buckling():
    """Example 1 on the literal strip (10 hex2 elements) buckles out of plane during the spin-up.  The
    linearization about the run's own state at t = 5.1 s (``frozen_modes``) has one fast-growing mode,
    root-heavy like the run's growing motion (w / w_tip at L/4 below -5 in both; measured -7.7 and
    -6.8 at 5.0 s), and its growth rate is the run's: measured 10.0 against the slope 9.2 1/s of
    ln|w_tip| over 5.0-5.1 s.  Tolerance 15 %: the rate itself rises by 37 % over 4.5-5.5 s
    (8.4 -> 11.5 1/s on 20 elements), which the frozen coefficients leave out."""
    from flexdyn.analysis.modes import frozen_modes
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.registry import build_model

    scene = flexdyn.load_scene(EXAMPLES / "weng1992_ex1_strip.toml", **{"time.end": 5.1, "solid.elements": 10})
    r = flexdyn.run(scene, model="solid")
    system = build_model(scene, "solid", build_motion(scene))
    freqs, growth, shapes = frozen_modes(system, r.final_state, 3)
    assert freqs[0] == -growth[0] and growth[0] > 2 * growth[1] > 0  # one dominant divergent mode
    window = r.t >= 5.0
    observed = np.polyfit(r.t[window], np.log(np.abs(r.probes["tip"][window, 2])), 1)[0]
    assert growth[0] == pytest.approx(observed, rel=0.15)
    mode = system.probe(shapes[0].real)[:, 2]  # probes quarter, mid, three_quarter, tip
    run = np.array([r.probes[name][-1, 2] for name in ("quarter", "mid", "three_quarter", "tip")])
    assert mode[0] / mode[-1] < -5 and run[0] / run[-1] < -5
    assert np.all(np.sign(mode / mode[-1]) == np.sign(run / run[-1]))


def test_example2_buckles_supercritically():
    """Past Example 2's critical speed the straight beam diverges, but a buckled equilibrium takes over,
    held by the membrane stretch of the pinned ends (why the runs just above it stay bounded, and the
    paper's residual lateral displacement at 6 rad/s).  Near the bifurcation its amplitude follows the
    pitchfork's square-root law, v ~ sqrt(omega^2 - omega_c^2): the ratio between 2.25 and 2.20 rad/s
    is sqrt(0.302/0.0797) = 1.947, measured 1.946.  Far past it, one-term Galerkin (sine mode, the
    stretch tension EA A^2 k^2 / 4 against the excess centrifugal load (5/4) rho A (w^2 - w_c^2) / k^2)
    gives A = 0.1049 m at 6 rad/s; the model 0.1008 m (-3.9 %, the one-term shape's error)."""
    from flexdyn.solvers.equilibrium import static_equilibrium
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.registry import build_model

    wc = flexdyn.modes(flexdyn.load_scene(EX2), omegas="2.1:2.3:3", count=1).critical["critical_omega"]
    amplitude = {}
    for w in (2.20, 2.25, 6.0):
        s = flexdyn.load_scene(EX2, **{"motion.kind": "constant", "motion.omega": w})
        m = build_model(s, "beam", build_motion(s))
        q = static_equilibrium(m, 0.0, m.initial_displacement("half-sine", 0.02))
        amplitude[w] = abs(m.probe(q)[0, 1])
    ratio = np.sqrt((2.25**2 - wc**2) / (2.20**2 - wc**2))
    assert amplitude[2.25] / amplitude[2.20] == pytest.approx(ratio, rel=5e-3)
    k = np.pi / 20.0
    galerkin = np.sqrt(4 * 1.25 * RHOA * (6.0**2 - wc**2) / (EA * k**4))
    assert amplitude[6.0] == pytest.approx(galerkin, rel=0.06)
