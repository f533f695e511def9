"""The solid's ``sliding`` and ``pinned`` supports in any orientation (flexdyn.models.solid.supports).

A strip of length L = 1 m, 0.02 m across the plane of rotation (y) and 0.1 m along the spin axis
(z), nu = 0 (so that the plate is a beam: no anticlastic stiffening), 10 hex2 elements along it, and
the same strip turned by an oblique rotation (its faces' normals and axes along no body axis), where
a sliding support is held in the face's own frame (``u = T q``):

* ``pinned`` at the root, free at the tip: the hinge is the line through the root face's centroid
  along the spin axis, and the first nonzero frequency is the pinned-free beam's,
  ``lambda^2 sqrt(EI / (rho A L^4))`` with ``lambda = 3.9266`` (Euler-Bernoulli), in both orientations;
* ``sliding`` at the root: the tip deflection under a tip force ``P L^3 / (3 EI)`` and the first
  frequency ``1.8751^2 sqrt(EI / (rho A L^4))``, the same in every orientation (the physics is
  rotation-invariant); a bar in tension is exact (``P L / E A`` and the free lateral contraction),
  with ``u . n = 0`` on the face to round-off; the tangent against differences; a time run on kept
  co-rotated factors, the free solid, the reduced model and two-level GMRES on the turned coordinates;
* refusals (exit 2, SceneError naming ``supports``): a spin axis not in a pinned face's plane, a
  pinned support on a motion without a spin axis, a face that is not planar, a round sliding face
  without two perpendicular diameters through nodes, a sliding face with no node on either centre line.
"""

import numpy as np
import pytest
import scipy.sparse.linalg as sla
from skfem import MeshHex

from flexdyn.errors import SceneError
from flexdyn.kinematics.motion import NoMotion
from flexdyn.kinematics.moving_axis import CallableMotion
from flexdyn.kinematics.rotations import rotation
from flexdyn.models.solid import SolidModel

L, DEPTH, WIDTH = 1.0, 0.02, 0.1  #: m: length (x), across the plane of rotation (y), along the spin axis (z)
RHO, E = 2700.0, 7.0e10
EI = E * WIDTH * DEPTH**3 / 12  #: bending across the plane of rotation (displacement along y)
PINNED_FREE = 3.9266023120**2 * np.sqrt(EI / (RHO * DEPTH * WIDTH * L**4))  #: rad/s, Euler-Bernoulli
TURN = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  #: x -> y, y -> -x: along y
OBLIQUE = rotation(np.array([0.3, -0.5, 1.0]))


def strip(R=np.eye(3), elements=10):
    """The strip's mesh turned by ``R`` (body components = ``R`` times those of the strip along x), with
    boundaries ``root`` and ``tip`` at its ends."""
    mesh = MeshHex.init_tensor(np.linspace(0.0, L, elements + 1), np.array([-DEPTH / 2, DEPTH / 2]),
                               np.array([-WIDTH / 2, WIDTH / 2]))
    mesh = MeshHex(R @ mesh.p, mesh.t)
    along = R[:, 0]
    return mesh.with_boundaries({"root": lambda x: np.abs(np.einsum("i...,i->...", x, along)) < 1e-9,
                                 "tip": lambda x: np.abs(np.einsum("i...,i->...", x, along) - L) < 1e-9})


def model(R=np.eye(3), support="pinned", motion=None, poisson=0.0, **kwargs):
    return SolidModel(strip(R), "hex2", RHO, E, poisson, motion or NoMotion(R[:, 2]), {"root": support},
                      strain="linear", **kwargs)


def frequencies(m, count=3):
    z = np.zeros(m.ndof)
    K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)[1]
    M = m.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1]
    start = np.random.default_rng(0).standard_normal(m.ndof)
    w2 = sla.eigsh(K.tocsc(), k=count, M=M.tocsc(), sigma=-1.0, which="LM", tol=1e-12, v0=start)[0]
    return np.sqrt(np.abs(np.sort(w2)))


@pytest.mark.parametrize("R", [np.eye(3), OBLIQUE], ids=["along x", "oblique"])
def test_pinned_free_frequency_in_any_orientation(R):
    """The hinge leaves the rigid turn about the spin axis (zero frequency, here 1.6e-5 of the next: the
    eigensolver's floor about its shift); the next is the pinned-free beam's 3.9266^2 sqrt(EI / rho A
    L^4) = 453.25 rad/s: measured 454.43, 0.26 % above (10 hex2 elements against Euler-Bernoulli),
    the same to 1e-9 in both orientations (measured 2e-12; as before, the oblique strip's support left
    it three zero frequencies)."""
    w = frequencies(model(R))
    assert w[0] < 1e-4 * w[1]
    assert abs(w[1] / PINNED_FREE - 1) < 3e-3
    assert w[1] == pytest.approx(frequencies(model())[1], rel=1e-9)


def tip_deflection(R, poisson=0.0):
    """The mean tip displacement along the force, a tip force P = 1 N across the plane of rotation."""
    m = model(R, "sliding", poisson=poisson, tractions={"tip": R @ np.array([0.0, 1.0 / (DEPTH * WIDTH), 0.0])})
    z = np.zeros(m.ndof)
    r, K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
    U = m.field(sla.spsolve(K.tocsc(), -r))
    tip = m.basis.get_dofs(m.mesh.boundaries["tip"]).flatten()
    return float(U[tip].mean(axis=0) @ R[:, 1])


def test_sliding_clamp_tip_deflection_along_x_and_along_y():
    """P L^3 / (3 EI) = 7.1429e-5 m: measured 0.16 % below with the strip along x (10 hex2 elements
    against Euler-Bernoulli), and the same to 1e-9 along y (measured 2.1e-10).  At nu = 0.3, where the
    face contracts, the two orientations agree to 2e-8 (measured 4.6e-9; with the support fixing x
    whatever the face, as before, they differed by 6.4e-3)."""
    exact = L**3 / (3 * EI)
    along_x, along_y = tip_deflection(np.eye(3)), tip_deflection(TURN)
    assert abs(along_x / exact - 1) < 2e-3
    assert along_y == pytest.approx(along_x, rel=1e-9)
    assert tip_deflection(TURN, 0.3) == pytest.approx(tip_deflection(np.eye(3), 0.3), rel=2e-8)


def test_sliding_clamp_tip_deflection_in_any_orientation():
    """The oblique strip (its face's normal and principal axes along no body axis) with the sliding
    root: the support in the face's own frame (flexdyn.models.solid.supports) gives the tip deflection
    of the strip along x to the direct solve's round-off (measured 1.2e-9 at nu = 0, 7.7e-9 at
    nu = 0.3, where the face contracts; the exact turn TURN above measured 4.6e-9), so 0.16 % below
    P L^3 / (3 EI) as there."""
    exact = L**3 / (3 * EI)
    oblique = tip_deflection(OBLIQUE)
    assert abs(oblique / exact - 1) < 2e-3
    assert oblique == pytest.approx(tip_deflection(np.eye(3)), rel=1e-8)
    assert tip_deflection(OBLIQUE, 0.3) == pytest.approx(tip_deflection(np.eye(3), 0.3), rel=2e-8)


def test_oblique_sliding_bar_in_tension_is_exact():
    """A bar with a sliding root pulled by a uniform axial traction sigma is in the uniform stress state
    (the face contracts freely): u = sigma / E (x along the axis) - nu sigma / E (lateral offsets from
    the face's centre line), which the elements hold exactly.  On the oblique strip at nu = 0.3:
    the tip's stretch sigma L / E = P L / (E A) to 1e-9 and the whole field to 5e-9 of it (measured
    1e-13 and 5.9e-10, the direct solve's round-off), and u . n = 0 on the root face to round-off
    (measured 1e-17 of the stretch: a fixed direction is no coordinate, T's columns are normal to n)."""
    sigma, nu = 1.0e6, 0.3
    m = model(OBLIQUE, "sliding", poisson=nu, tractions={"tip": OBLIQUE @ np.array([sigma, 0.0, 0.0])})
    z = np.zeros(m.ndof)
    r, K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
    U = m.field(sla.spsolve(K.tocsc(), -r))
    local = m.X @ OBLIQUE  # the strip's own coordinates: x along it, y, z across from the centre line
    exact = (sigma / E) * local * np.array([1.0, -nu, -nu]) @ OBLIQUE.T
    stretch = sigma * L / E
    tip = m.basis.get_dofs(m.mesh.boundaries["tip"]).flatten()
    assert float((U[tip] @ OBLIQUE[:, 0]).mean()) == pytest.approx(stretch, rel=1e-9)
    assert np.abs(U - exact).max() < 5e-9 * stretch
    root = m.basis.get_dofs(m.mesh.boundaries["root"]).flatten()
    assert np.abs(U[root] @ OBLIQUE[:, 0]).max() <= 1e-15 * stretch


CANTILEVER = 1.8751040687**2 * np.sqrt(EI / (RHO * DEPTH * WIDTH * L**4))  #: rad/s, Euler-Bernoulli


def test_sliding_clamp_frequencies_in_any_orientation():
    """The first three frequencies of the sliding-root strip are the same along x and oblique to the
    eigensolver's round-off (measured 1.4e-9), the first 1.8751^2 sqrt(EI / rho A L^4) = 103.36 rad/s
    to 2e-3 (measured 103.48, 0.12 % above: 10 hex2 elements against Euler-Bernoulli)."""
    along_x, oblique = frequencies(model(support="sliding")), frequencies(model(OBLIQUE, "sliding"))
    assert np.allclose(oblique, along_x, rtol=1e-8, atol=0.0)
    assert abs(along_x[0] / CANTILEVER - 1) < 2e-3


def prism(section, quads, R=np.eye(3), elements=4):
    """A bar of length L along x of the section ``section`` (points (y, z)) cut into the ``quads``
    (counterclockwise in (y, z)), one hexahedron each a layer, turned by ``R``; boundaries ``root`` and
    ``tip`` at its ends."""
    n = len(section)
    xs = np.linspace(0.0, L, elements + 1)
    p = np.array([[x, *yz] for x in xs for yz in section]).T
    t = [[n * k + a, n * k + b, n * (k + 1) + a, n * k + d, n * (k + 1) + b, n * k + c, n * (k + 1) + d,
          n * (k + 1) + c] for k in range(elements) for a, b, c, d in quads]
    mesh = MeshHex(R @ p, np.array(t).T)
    return mesh.with_boundaries({"root": lambda x: np.abs(np.einsum("i...,i->...", x, R[:, 0])) < 1e-9,
                                 "tip": lambda x: np.abs(np.einsum("i...,i->...", x, R[:, 0]) - L) < 1e-9})


def triangular_prism(R=np.eye(3), side=0.05):
    """The bar of an equilateral-triangle section (side ``side``, centroid on the axis), three
    hexahedra across (corner, edge midpoints, centroid)."""
    corners = side / np.sqrt(3) * np.array([[np.cos(a), np.sin(a)] for a in np.pi / 2 + 2 * np.pi / 3 * np.arange(3)])
    mids = 0.5 * (corners + np.roll(corners, -1, axis=0))  # mids[i]: between corners i and i + 1
    section = np.vstack([corners, mids, [[0.0, 0.0]]])  # 0-2 corners, 3-5 midpoints, 6 centroid
    return prism(section, [(i, 3 + i, 6, 3 + (i - 1) % 3) for i in range(3)], R)


def hexagonal_prism(R=np.eye(3), radius=0.03):
    """The bar of a regular hexagon section, two hexahedra across (trapezoids): no node at its centre."""
    section = radius * np.array([[np.cos(a), np.sin(a)] for a in np.pi / 3 * np.arange(6)])
    return prism(section, [(0, 1, 2, 3), (3, 4, 5, 0)], R)


def two_faces():
    """The strip with a boundary of two faces at a right angle: its root and its side at y = -DEPTH/2
    over the first element (no single normal)."""
    return strip().with_boundaries({"corner": lambda x: (np.abs(x[0]) < 1e-9)
                                    | ((np.abs(x[1] + DEPTH / 2) < 1e-9) & (x[0] < 0.1 + 1e-9))})


@pytest.mark.parametrize("build, match", [
    (lambda: model(motion=NoMotion((1.0, 0.0, 0.0))), "not in the face's plane"),
    (lambda: model(motion=CallableMotion(lambda t: np.zeros(3), lambda t: np.zeros(3), lambda t: np.eye(3))),
     "has none"),
    (lambda: SolidModel(two_faces(), "hex2", RHO, E, 0.0, NoMotion(), {"corner": "sliding"}), "planar face"),
    (lambda: SolidModel(two_faces(), "hex2", RHO, E, 0.0, NoMotion(), {"corner": "pinned"}), "planar face"),
    (lambda: SolidModel(strip().with_boundaries({"ends": lambda x: (np.abs(x[0]) < 1e-9) | (np.abs(x[0] - L) < 1e-9)}),
                        "hex2", RHO, E, 0.0, NoMotion(), {"ends": "sliding"}), "planar face"),
    pytest.param(lambda: SolidModel(hexagonal_prism(OBLIQUE), "hex1", RHO, E, 0.0, NoMotion(), {"root": "sliding"}),
                 "no two perpendicular diameters", marks=pytest.mark.filterwarnings("ignore:solid.element")),
    pytest.param(lambda: SolidModel(strip(OBLIQUE), "hex1", RHO, E, 0.0, NoMotion(), {"root": "sliding"}),
                 "no nodes on either", marks=pytest.mark.filterwarnings("ignore:solid.element")),
])
def test_ambiguous_or_unsupported_supports_are_scene_errors(build, match):
    """Exit 2 (SceneError naming ``supports``): a spin axis not in a pinned face's plane, a pinned
    support on a motion without a spin axis, a face that is not planar (two faces at a right angle,
    two parallel faces: no single normal), a round sliding face (second and fourth moments the same
    about every axis in its plane: a regular hexagon) with no two perpendicular diameters through
    nodes (two linear elements across it, no centre node), and a sliding face with no node on
    either centre line (one linear element across)."""
    with pytest.raises(SceneError, match=match) as error:
        build()
    assert error.value.key == "supports"


def test_oblique_sliding_triangular_bar_in_tension_is_exact():
    """A round face by its moments (an equilateral triangle: its area's second and fourth moments the
    same about every axis in its plane) takes its centre lines through its nodes (the diameter to the
    first corner and the one across it through the centroid node): the oblique triangular bar with a
    sliding root under a uniform axial traction is in the uniform stress state, the whole field to
    5e-9 of the stretch sigma L / E at nu = 0.3 (measured 6.9e-10, the direct solve's round-off)."""
    sigma, nu = 1.0e6, 0.3
    m = SolidModel(triangular_prism(OBLIQUE), "hex2", RHO, E, nu, NoMotion(OBLIQUE[:, 2]), {"root": "sliding"},
                   strain="linear", tractions={"tip": OBLIQUE @ np.array([sigma, 0.0, 0.0])})
    z = np.zeros(m.ndof)
    r, K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
    U = m.field(sla.spsolve(K.tocsc(), -r))
    exact = (sigma / E) * (m.X @ OBLIQUE) * np.array([1.0, -nu, -nu]) @ OBLIQUE.T
    assert m.supports.turned_nodes.size > 0
    assert np.abs(U - exact).max() < 5e-9 * sigma * L / E


def test_pinned_triangular_bar_is_valid():
    """The equilateral-triangle bar's pinned root (the hinge needs no in-plane axes) has the volume of
    its mesh (sqrt(3)/4 side^2 L) and the one zero frequency of the turn about the hinge."""
    m = SolidModel(triangular_prism(), "hex2", RHO, E, 0.0, NoMotion((0.0, 0.0, 1.0)), {"root": "pinned"},
                   strain="linear")
    assert m.m0.sum() / RHO == pytest.approx(np.sqrt(3) / 4 * 0.05**2 * L, rel=1e-12)
    w = frequencies(m, 2)
    assert w[0] < 1e-4 * w[1]


def coarse(R, support="sliding", poisson=0.3):
    """The strip of 3 elements, Green strain, spinning and nutating about the turned axes."""
    from flexdyn.kinematics.motion import ConstantSpin

    return SolidModel(strip(R, 3), "hex2", RHO, E, poisson, ConstantSpin(2.0, R[:, 2]), {"root": support},
                      tractions={"tip": R @ np.array([1e5, 2e5, -1e5])})


def test_oblique_sliding_tangent_matches_finite_differences():
    """The element tangents and mass entries turned into the face's frame (B^T K B, B_a^T M_ab B_b)
    against differences of the residual T^T R(T q), Green strain and spin: in q (step 1e-7) to 1e-9
    of the largest entry (measured 1.1e-10), in v and a, where the residual is linear, with a unit
    step to 1e-7 (measured 3e-9 and 1.2e-8: the round-off of the stiff rows; along x 5.8e-9, 2.2e-8)."""
    from helpers import fd_jacobian

    m = coarse(OBLIQUE)
    assert m.supports.turned_nodes.size > 0
    rng = np.random.default_rng(3)
    state = [1e-4 * rng.normal(size=m.ndof) for _ in range(3)]
    for which, h, rtol in ((0, 1e-7, 1e-9), (1, 1.0, 1e-7), (2, 1.0, 1e-7)):
        J = m.evaluate(0.0, *state, *np.eye(3)[which])[1].toarray()
        assert np.abs(J - fd_jacobian(m, 0.0, state, which, h)).max() < rtol * np.abs(J).max()


@pytest.mark.slow
def test_free_solid_on_an_oblique_sliding_support():
    """The free solid's rigid rows and columns (solid/free.py) on the turned coordinates, against
    finite differences: to 5e-7 of the largest entry (measured 1.3e-7; the strip along x with the
    same support 1.1e-7, clamped 5e-8: the differences' truncation on this light strip)."""
    from helpers import assert_tangent
    from flexdyn.models.solid.free import FreeSolidModel

    m = FreeSolidModel.build(SolidModel, strip(OBLIQUE, 3), "hex2", RHO, 1e6, 0.3, fixed={"root": "sliding"},
                             tractions={"tip": OBLIQUE @ np.array([30.0, -50.0, 80.0])})
    rng = np.random.default_rng(5)
    state = [1e-3 * rng.normal(size=m.ndof) for _ in range(3)]
    for x in state:
        x[-6:] = rng.normal(size=6)
    assert_tangent(m, 0.0, state, 1e-6, slice(m.ne, None), rtol=5e-7)


def test_a_run_on_the_oblique_sliding_strip_is_the_strip_along_x():
    """Twenty Newmark steps of the coarse strip spinning at 2 rad/s under a suddenly applied tip load,
    Green strain, on kept factors applied in the nodes' co-rotated frames (solvers/corotation.py, which
    turns T^T Q^ T): the oblique strip's displacements, turned back, are the strip's along x at every
    step to 1e-8 of their largest (measured 3e-10 with tip displacements of 4 cm: Newton's tolerance),
    and u . n = 0 on the root face to round-off (measured 2e-19 of the largest displacement)."""
    from flexdyn.solvers.integrator import Scheme, StepStats, integrate

    runs = []
    for R in (np.eye(3), OBLIQUE):
        m, stats = coarse(R), StepStats()
        z = np.zeros(m.ndof)
        fields = [m.field(s.q) @ R for s in integrate(m, Scheme.newmark(), z, z, 0.0, 0.02, 0.001, stats=stats)]
        runs.append((m, np.array(fields), stats))
    (_, along_x, _), (m, oblique, stats) = runs
    assert stats.work["turns"] > 0  # 98 corrections with turned kept factors (29 factorizations, 28 along x)
    scale = np.abs(along_x).max()
    assert np.abs(oblique - along_x).max() < 1e-8 * scale
    root = m.basis.get_dofs(m.mesh.boundaries["root"]).flatten()
    assert np.abs(oblique[:, root, 0]).max() < 1e-15 * scale


def test_the_reduced_model_on_an_oblique_sliding_support():
    """The reduced model (flexdyn.models.reduced) projects the solid's fields ``T q``, its elastic
    tensors built from the body-component fields independently of the solid's turned assembly: on
    the oblique strip its three modes' Ritz frequencies are the solid's to 1e-8 (measured 2e-9) and the
    reduced strip's along x to 1e-9 (measured 1e-10)."""
    import scipy.linalg as sl

    from flexdyn.models.reduced import ReducedModel

    def reduced_frequencies(solid):
        r = ReducedModel.build(solid, 3, derivatives="none")
        z = np.zeros(r.ndof)
        K, M = (np.asarray(r.evaluate(0.0, z, z, z, *c)[1]) for c in ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)))
        return np.sqrt(np.sort(sl.eigh(K, M, eigvals_only=True)))

    solid = model(OBLIQUE, "sliding")
    oblique = reduced_frequencies(solid)
    assert np.allclose(oblique, frequencies(solid), rtol=1e-8, atol=0.0)
    assert np.allclose(oblique, reduced_frequencies(model(support="sliding")), rtol=1e-9, atol=0.0)


def test_two_level_gmres_on_the_oblique_support():
    """The coarse spaces (coarse_prolongation, on the coordinates' own components) serve the oblique
    support as the aligned one: GMRES on the two-level sections cycle converges in the same 7
    iterations in both orientations (measured) to the direct solution within 1e-7 (measured 1e-9)."""
    from flexdyn.solvers import linear

    iterations = []
    for R in (np.eye(3), OBLIQUE):
        m = model(R, "sliding", poisson=0.3, tractions={"tip": R @ np.array([0.0, 1.0 / (DEPTH * WIDTH), 0.0])})
        z = np.zeros(m.ndof)
        r, K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
        solver = linear.make("gmres-sections", None)
        solver.near_nullspace(m.rigid_body_modes())
        solver.coarse_space(m.coarse_prolongation)
        solver.factorize(K)
        exact = sla.spsolve(K.tocsc(), -r)
        assert np.abs(solver.solve(-r) - exact).max() < 1e-7 * np.abs(exact).max()
        iterations.append(solver.stats.iterations)
    assert iterations[1] == iterations[0] > 0


def test_the_prolongation_is_the_map_of_the_coordinates():
    """``Supports.full`` and ``restrict`` (in place, the turned nodes' frames applied) are the sparse
    ``T`` and ``T^T`` that the co-rotated frames and the free solid take, T's columns are orthonormal,
    and T^T n = 0 on the root face's nodes to round-off (no coordinate moves a node along a fixed
    direction)."""
    m = model(OBLIQUE, "sliding", poisson=0.3)
    S, T = m.supports, m.supports.prolongation
    rng = np.random.default_rng(11)
    q, x = rng.normal(size=m.ndof), rng.normal(size=(m.nodes, 3))
    assert np.abs(S.full(q).ravel() - T @ q).max() < 1e-15 * np.abs(q).max()
    assert np.abs(S.restrict(x) - T.T @ x.ravel()).max() < 1e-14 * np.abs(x).max()
    assert np.abs((T.T @ T).toarray() - np.eye(m.ndof)).max() < 1e-15
    root = m.basis.get_dofs(m.mesh.boundaries["root"]).flatten()
    normal = np.zeros((m.nodes, 3))
    normal[root] = OBLIQUE[:, 0]
    assert np.abs(S.restrict(normal)).max() < 1e-14  # measured 3.1e-15: the face's fitted normal against OBLIQUE's


def test_oblique_sliding_on_tetrahedra():
    """The same on 10-node tetrahedra (triangular facets; a 10 x 1 x 2 box split into tetrahedra),
    nu = 0.3: the oblique strip's tip deflection is the strip's along x to 2e-8 (measured 6.7e-10);
    1.5 % below P L^3 / (3 EI) (measured: one tetrahedron layer across the thin side)."""
    from skfem import MeshTet

    def deflection(R):
        mesh = MeshTet.init_tensor(np.linspace(0.0, L, 11), np.array([-DEPTH / 2, DEPTH / 2]),
                                   np.array([-WIDTH / 2, 0.0, WIDTH / 2]))
        along = R[:, 0]
        mesh = MeshTet(R @ mesh.p, mesh.t).with_boundaries({
            "root": lambda x: np.abs(np.einsum("i...,i->...", x, along)) < 1e-9,
            "tip": lambda x: np.abs(np.einsum("i...,i->...", x, along) - L) < 1e-9})
        m = SolidModel(mesh, "tetp2", RHO, E, 0.3, NoMotion(R[:, 2]), {"root": "sliding"}, strain="linear",
                       tractions={"tip": R @ np.array([0.0, 1.0 / (DEPTH * WIDTH), 0.0])})
        z = np.zeros(m.ndof)
        r, K = m.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
        U = m.field(sla.spsolve(K.tocsc(), -r))
        tip = m.basis.get_dofs(m.mesh.boundaries["tip"]).flatten()
        return float(U[tip].mean(axis=0) @ R[:, 1]), m.supports.turned_nodes.size

    (along_x, plain), (oblique, turned) = deflection(np.eye(3)), deflection(OBLIQUE)
    assert plain == 0 < turned
    assert oblique == pytest.approx(along_x, rel=2e-8)
    assert abs(along_x / (L**3 / (3 * EI)) - 1) < 2e-2


SCENE = """title = "strip on a mesh file"
[material]
density = 2700.0
young = 7.0e10
poisson = 0.0
[motion]
kind = "none"
axis = {axis}
[supports]
root = "clamped"
tip = "free"
[solid]
mesh = "{mesh}"
clamp = "sliding"
[terms]
strain = "linear"
[loads]
tip_force = {force}
[probes.tip]
point = {tip}
[static]
steps = 1
"""


def test_flexdyn_static_on_an_oblique_mesh_file_with_the_sliding_clamp(tmp_path):
    """End to end: the strip's mesh written turned (scikit-fem's .vtu with its boundaries), a scene with
    ``solid.clamp = "sliding"`` and a 1 N tip force across the strip, ``flexdyn static``: the tip's
    deflection, turned back, is the strip's along x to 1e-8 (measured 6e-15) and P L^3 / (3 EI) to
    2e-3 (measured 0.16 % below; before the supports' frames the oblique scene was exit 2)."""
    import json

    from flexdyn.cli import main

    tips = []
    for name, R in (("along_x", np.eye(3)), ("oblique", OBLIQUE)):
        strip(R).save(str(tmp_path / f"{name}.vtu"))
        listed = {k: [float(x) for x in v] for k, v in
                  (("axis", R[:, 2]), ("force", R[:, 1]), ("tip", L * R[:, 0]))}
        (tmp_path / f"{name}.toml").write_text(SCENE.format(mesh=f"{name}.vtu", **listed))
        out = tmp_path / f"out-{name}"
        assert main(["static", str(tmp_path / f"{name}.toml"), "--model", "solid", "--out", str(out), "--quiet"]) == 0
        tip = json.loads((out / "static.json").read_text())["probes"]["tip"]
        tips.append(np.array([tip["u"], tip["v"], tip["w"]]) @ R)
    assert tips[1][1] == pytest.approx(tips[0][1], rel=1e-8)
    assert abs(tips[0][1] / (L**3 / (3 * EI)) - 1) < 2e-3
