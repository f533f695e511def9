"""The geometrically exact 3D beam (flexdyn.models.beam3d) against numbers from outside the code.

* the roll-up of a cantilever into a full circle by a tip moment 2 pi EI / L (Simo & Vu-Quoc 1986;
  BeamDyn's ``bd_isotropic_rollup``): the closed form is the circle of radius L / 2 pi;
* the 45-degree curved cantilever of Bathe & Bolourchi (1979) under a tip load normal to its plane:
  their published tip displacements and BeamDyn's (Wang et al. 2015), with BeamDyn's section deck;
* shear locking: a slender tip-loaded cantilever against Timoshenko's closed form
  ``P L^3 / 3 EI + P L / GA``, reduced against full integration;
* the rotating cantilever of Hodges & Rutkowski (1981): flapwise frequencies from their table, and
  in the plane of rotation, with the same EI, ``w_lag^2 = w_flap^2 - Omega^2`` (inextensible);
* frame indifference: a rigid rotation of the undeformed (curved, twisted) beam strains nothing;
* the tangent is the derivative of the residual (central differences), in a spinning, accelerating
  and translating frame, after the sections' reference attitudes have moved (accept).
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from flexdyn.analysis.modes import FrozenSpin, linearize, steady_state
from flexdyn.kinematics.motion import ConstantSpin, FrameState, NoMotion
from flexdyn.models.beam3d import Beam3DModel, BeamSection, ReferenceLine, kernels
from flexdyn.solvers.eigen import eigen, spectrum
from flexdyn.solvers.equilibrium import stepped_equilibrium
from flexdyn.solvers.newton import State


def static(model, steps):
    """The equilibrium of ``model`` under its loads, applied in ``steps`` increments."""
    return stepped_equilibrium(model, steps)


def arc(radius, degrees, points):
    """Key points of a circular arc in the x-y plane, tangent to x at the origin, turning toward +y."""
    a = np.radians(np.linspace(0.0, degrees, points))
    return np.column_stack([radius * np.sin(a), radius * (1.0 - np.cos(a)), np.zeros_like(a)])


# -- roll-up --------------------------------------------------------------------------------------

ROLLUP = BeamSection.diagonal(1e4, 1e4, 1e4, 200.0, 100.0, 100.0, 1.0, 0.02, 0.01, 0.01)  # EA GA GA GJ EI EI


def rollup(elements, degree):
    L, EI = 10.0, 100.0
    model = Beam3DModel(ReferenceLine.straight(L), ROLLUP, NoMotion(), elements, degree, probes={"tip": L},
                        tip_moment=(0.0, -2.0 * np.pi * EI / L, 0.0))
    q = static(model, 10)
    x = model.positions(q)
    centre = np.array([0.0, 0.0, L / (2.0 * np.pi)])  # the moment about -y bends the beam toward +z
    return model, q, x, np.abs(np.linalg.norm(x - centre, axis=1) - L / (2.0 * np.pi)).max()


def test_rollup_full_circle():
    """Every node on the circle of radius L / 2 pi to 1.5e-5 m with 4 elements of degree 4 (measured
    1.48e-5 m; 9.4e-4 m with 2 elements: the distance converges as h^6), the tip back at the root
    (measured 1e-12 m) with its section turned a full turn, the mid-span's by pi."""
    model, q, x, off = rollup(4, 4)
    coarse = rollup(2, 4)[3]
    assert off < 1.5e-5
    assert np.log2(coarse / off) > 5.8  # measured 5.99
    assert np.abs(x[-1]).max() < 1e-9
    assert np.abs(model.probe_rotations(q)).max() < 1e-9  # exp(2 pi e_y) = I
    middle = model.node_rotations(q)[model.mesh.nodes // 2]
    assert np.linalg.norm(middle) == pytest.approx(np.pi, abs=1e-6)


# -- the curved cantilever -------------------------------------------------------------------------

#: BeamDyn's bd_curved_beam deck (OpenFAST r-test): kGA, kGA, EA, EI, EI, GJ of the 1 x 1 in section.
CURVED = BeamSection.diagonal(1e7, 41.6667e5, 41.6667e5, 8.333e5, 8.333e5, 8.333e5, 1.0, 1.0, 0.5, 0.5)


def curved_tip(elements, degree):
    line = ReferenceLine(arc(100.0, 45.0, 46))
    model = Beam3DModel(line, CURVED, NoMotion(), elements, degree, probes={"tip": line.length},
                        tip_force=(0.0, 0.0, 600.0))
    return model.probe(static(model, 10))[0]


def test_curved_cantilever_bathe_bolourchi():
    """Tip displacement (in): in the plane along the root tangent and toward the centre, out of the plane.
    Measured (-23.561, -13.605, 53.476) with 2 elements of degree 4: within 0.21 in of Bathe & Bolourchi
    (23.5, 13.4, 53.4) and 0.14 in of BeamDyn (23.7, 13.5, 53.4), converged to 3e-5 in (one element of
    degree 8 differs by that)."""
    tip = curved_tip(2, 4)
    measured = np.array([-tip[0], -tip[1], tip[2]])
    assert np.abs(measured - [23.5, 13.4, 53.4]).max() < 0.21
    assert np.abs(measured - [23.7, 13.5, 53.4]).max() < 0.14
    assert np.abs(curved_tip(1, 8) - tip).max() < 5e-5


# -- shear locking -----------------------------------------------------------------------------------


@pytest.mark.parametrize("degree", [2, 3])
def test_slender_cantilever_reduced_integration_does_not_lock(degree):
    """GA L^2 / EI = 1e6: with p Gauss points the tip deflection is Timoshenko's to 1e-12 (measured 1.1e-13
    relative); with p + 1 at p = 2 it locks: 25 % short on one element, 1.6 % on four (measured)."""
    L, EI, GA, P = 1.0, 1.0, 1e6, 1e-6
    section = BeamSection.diagonal(1e6, GA, GA, 1.0, EI, EI, 1.0, 1e-3, 1e-3, 1e-3)
    exact = P * L ** 3 / (3 * EI) + P * L / GA
    for elements in (1, 4):
        reduced = Beam3DModel(ReferenceLine.straight(L), section, NoMotion(), elements, degree,
                              probes={"tip": L}, tip_force=(0.0, P, 0.0))
        assert reduced.probe(static(reduced, 1))[0, 1] == pytest.approx(exact, rel=1e-12)
    if degree == 2:
        full = Beam3DModel(ReferenceLine.straight(L), section, NoMotion(), 4, 2, 3, probes={"tip": L},
                           tip_force=(0.0, P, 0.0))
        assert full.probe(static(full, 1))[0, 1] / exact - 1 < -0.015


# -- the rotating cantilever --------------------------------------------------------------------------

ETA = np.array([0.0, 4.0, 8.0, 12.0])
FLAP1 = np.array([3.5160, 5.5850, 9.2568, 13.1702])  # Hodges & Rutkowski (1981), as tests/test_modes.py
FLAP2 = np.array([22.0345, 24.2733, 29.9954, 37.6031])


def test_rotating_cantilever_flap_and_lag():
    """rho A = EI = L = 1, EA = GA = 1e7 (inextensible, no shear), rotary inertia 1e-9: the two flapwise and
    the two lag frequencies at each speed through the modes' linearization about the steady state. Flap
    within the table's rounding (5e-5) plus 2e-5 relative; lag against sqrt(flap^2 - eta^2) within 2e-5
    relative plus the rounding (measured 1.3e-5 at eta = 12: the Coriolis coupling with the extension)."""
    section = BeamSection.diagonal(1e7, 1e7, 1e7, 1.0, 1.0, 1.0, 1.0, 2e-9, 1e-9, 1e-9)
    model = Beam3DModel(ReferenceLine.straight(1.0), section, ConstantSpin(1.0), 4, 5)
    for k, eta in enumerate(ETA):
        frozen = FrozenSpin(model, ConstantSpin(eta))
        K, C, M = linearize(frozen, steady_state(frozen))
        frequencies = spectrum(eigen(K, C, M, 4)[0], 4)[0]
        lag, flap = frequencies[[0, 2]], frequencies[[1, 3]]  # ascending: lag is softened by Omega^2
        table = np.array([FLAP1[k], FLAP2[k]])
        assert np.all(np.abs(flap - table) <= 2e-5 * table + 5e-5)
        expected = np.sqrt(table ** 2 - eta ** 2)
        assert np.all(np.abs(lag - expected) <= 2e-5 * expected + 5e-5 * table / expected)


# -- frame indifference and the tangent ---------------------------------------------------------------

def twisted_arc_model(motion=None, **loads):
    """A prebent, swept and twisted line (30 degrees of arc, 40 degrees of twist, 5 degrees of precone)."""
    points = arc(5.0, 30.0, 16)
    points[:, 2] = np.tan(np.radians(5.0)) * points[:, 0]
    twist = np.radians(np.linspace(0.0, 40.0, 16))
    section = BeamSection.diagonal(3e6, 1e6, 8e5, 2e3, 5e3, 2e4, 7.0, 0.3, 0.1, 0.2)
    return Beam3DModel(ReferenceLine(points, twist), section, motion or NoMotion(), 3, 4, probes={"tip": 2.0},
                       **loads)


def test_rigid_rotation_strains_nothing():
    """Every node turned by one rotation Q about the root, sections and all: the elastic forces of every
    element vanish to round-off (1e-9 of EA |Q - I|), as Reissner's strains are frame indifferent."""
    model = twisted_arc_model()
    Q = Rotation.from_rotvec([0.7, -1.1, 2.3]).as_matrix()
    full = np.zeros((model.mesh.nodes, 6))
    full[:, :3] = (model.X - model.X[0]) @ (Q.T - np.eye(3))
    full[:, 3:] = Rotation.from_matrix(Q).as_rotvec()
    conn = model.mesh.connectivity
    zero = FrameState(0.0, np.zeros(3), np.zeros(3), np.eye(3), np.zeros(3))
    forces = model.element_residuals(full[conn], np.zeros_like(full[conn]), np.zeros_like(full[conn]),
                                     model.frame_factors(zero))
    assert np.abs(forces).max() < 1e-9 * 3e6 * np.linalg.norm(Q - np.eye(3))


def test_tangent_is_the_derivative_of_the_residual():
    """cq dR/dq + cv dR/dv + ca dR/da against central differences (step 1e-6) at a random state of the
    twisted line in a frame that spins, accelerates and translates, with every load, after one accept."""
    from flexdyn.kinematics.moving_axis import Precession

    motion = Precession(1.3, (0.2, 0.1, 1.0), (1.0, 0.0, 0.3), 0.4, spinup_time=2.0).with_base_acceleration(
        (0.5, -0.2, 1.0))
    model = twisted_arc_model(motion, tip_force=(10.0, -20.0, 30.0), line_load=(1.0, 2.0, -3.0),
                              tip_moment=(5.0, 6.0, -7.0), gravity=(0.0, 0.0, -9.81))
    rng = np.random.default_rng(3)
    n = model.ndof
    model.accept(State(0.0, 0.05 * rng.normal(size=n), np.zeros(n), np.zeros(n), np.zeros(n)))
    q, v, a = 0.05 * rng.normal(size=n), rng.normal(size=n), rng.normal(size=n)
    c = (1.0, 2.0, 3.0)
    J = model.evaluate(0.7, q, v, a, *c)[1]
    step, numeric = 1e-6, np.zeros((n, n))
    for k in range(n):
        d = np.zeros(n)
        d[k] = step
        plus = model.residual(0.7, q + c[0] * d, v + c[1] * d, a + c[2] * d)
        minus = model.residual(0.7, q - c[0] * d, v - c[1] * d, a - c[2] * d)
        numeric[:, k] = (plus - minus) / (2 * step)
    assert np.abs(J - numeric).max() < 1e-7 * np.abs(J).max()


@pytest.mark.skipif(not kernels.available, reason="numba is not installed")
def test_compiled_kernels_equal_the_numpy_form():
    """The compiled element, nodal and accept kernels give the numpy form's residual, tangent and
    reference attitudes to round-off (1e-14 relative)."""
    motion = ConstantSpin(1.3, (0.2, 0.1, 1.0)).with_base_acceleration((0.5, -0.2, 1.0))
    models = [twisted_arc_model(motion, tip_force=(10.0, -20.0, 30.0), tip_moment=(5.0, 6.0, -7.0))
              for _ in range(2)]
    models[1].compiled = False
    rng = np.random.default_rng(5)
    n = models[0].ndof
    step, (q, v, a) = 0.3 * rng.normal(size=n), 0.05 * rng.normal(size=(3, n))
    for model in models:
        model.accept(State(0.0, step.copy(), np.zeros(n), np.zeros(n), np.zeros(n)))
    (r0, J0), (r1, J1) = (model.evaluate(0.4, q, v, a, 1.0, 2.0, 3.0) for model in models)
    assert np.abs(r0 - r1).max() < 1e-14 * np.abs(r1).max()
    assert np.abs(J0 - J1).max() < 1e-14 * np.abs(J1).max()
    assert np.abs(models[0].probe_rotations(q) - models[1].probe_rotations(q)).max() < 1e-14
    assert np.abs(models[0].node_rotations(q) - models[1].node_rotations(q)).max() < 1e-13
