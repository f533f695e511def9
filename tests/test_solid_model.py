"""Verification of the solid model's statics, kernel and tangents (flexdyn.models.solid).

Every check is against a number the model does not produce itself:

* patch test: a homogeneous deformation ``d = G x`` (any G, finite) gives a
  homogeneous stress, whose nodal forces vanish at every interior node of a
  distorted mesh (exactly, for elements that reproduce linear fields);
* frame indifference: a finite rigid rotation ``d = (R - I) X`` has zero Green
  strain, so zero elastic force; the linear strain of the same field is the
  closed form ``(cos t - 1)(I - n n^T)``, whose energy is ``2 (lambda + mu)
  (1 - cos t)^2 V``;
* the vectorized kernel (scattered by ``evaluate``) against the scikit-fem
  forms of :mod:`flexdyn.models.solid.elasticity` and, for the linear theory,
  ``skfem.models.elasticity.linear_elasticity``;
* the tangent of ``evaluate`` against central finite differences in q, v, a
  during a spin-up (Coriolis, Euler and centrifugal terms all active);
* the frame loads on r0 (Eq. 44) against their resultant and moment;
* the static cantilever against Timoshenko's tip deflection, and at large deflection
  against the elastica;
* bending, axial and torsional frequencies against the closed forms of
  Euler-Bernoulli, Love's rod and Coulomb / Saint-Venant torsion.
"""

import math

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.sparse.linalg import eigsh, spsolve
from skfem import Basis, ElementVector, LinearForm, MeshHex, MeshTet, asm
from skfem.models.elasticity import linear_elasticity

import flexdyn
from flexdyn.kinematics.motion import NoMotion, SpinUp
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.solid import SolidModel, internal_force_form, lame, tangent_form
from flexdyn.kinematics.rotations import skew
from flexdyn.models.solid.mesh import ELEMENTS, beam_mesh, section
from helpers import fd_jacobian

EX1 = "examples/weng1992_ex1.toml"
QUADRATIC = ["hex2", "hexs2", "tetp2"]
RHO, E, NU = 2700.0, 7.0e10, 0.3


def box_mesh(element, seed=0, jitter=0.04):
    """A non-uniform 3x3x3 tensor grid of the box [0,1]x[0,0.7]x[0,0.55] whose 8 interior
    vertices are moved at random (the boundary, hence the volume, is unchanged)."""
    x = np.array([0.0, 0.3, 0.62, 1.0])
    y = np.array([0.0, 0.15, 0.45, 0.7])
    z = np.array([0.0, 0.2, 0.3, 0.55])
    cls = MeshTet if ELEMENTS[element][2] == "tet" else MeshHex
    mesh = cls.init_tensor(x, y, z)
    p = mesh.p.copy()
    interior = np.setdiff1d(np.arange(p.shape[1]), np.unique(mesh.facets[:, mesh.boundary_facets()]))
    assert interior.size == 8
    p[:, interior] += np.random.default_rng(seed).uniform(-jitter, jitter, (3, interior.size))
    return cls(p, mesh.t), 1.0 * 0.7 * 0.55


def free_body(element, strain="green", seed=0):
    """A SolidModel on the distorted box with no supports: every node is a coordinate."""
    mesh, volume = box_mesh(element, seed)
    return SolidModel(mesh, element, RHO, E, NU, NoMotion(), {}, strain=strain), volume


def elastic_force(model, U):
    """Nodal elastic forces (nnodes, 3): the residual with v = a = 0 and no base motion."""
    z = np.zeros(U.size)
    return model.residual(0.0, U.ravel(), z, z).reshape(-1, 3)


def rotation(axis, angle):
    n = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K, n


# -- 1. patch test -----------------------------------------------------------------------


@pytest.mark.parametrize("strain", ["green", "linear"])
@pytest.mark.parametrize("element", QUADRATIC)
def test_patch_homogeneous_deformation(element, strain):
    """d = G x with a finite, non-symmetric G: the interior nodal forces of a distorted mesh
    vanish (a homogeneous P is divergence-free and each interior N_a vanishes on the boundary).

    Measured: 3e-15 to 1.5e-14 of the largest boundary force; the bound 1e-10 leaves room
    for round-off only.  A quadratic field, whose stress is not homogeneous, gives interior
    forces of 0.2 to 0.44 of the boundary ones, so the check discriminates.
    """
    model, _ = free_body(element, strain)
    G = np.random.default_rng(1).normal(size=(3, 3)) * 0.2
    boundary = model.basis.get_dofs().flatten()
    interior = np.setdiff1d(np.arange(model.nodes), boundary)
    assert interior.size >= 8

    f = elastic_force(model, model.X @ G.T)
    scale = np.abs(f[boundary]).max()
    assert np.abs(f[interior]).max() <= 1e-10 * scale

    U = np.zeros_like(model.X)
    U[:, 1] = 0.05 * model.X[:, 0] ** 2  # not homogeneous: interior forces must appear
    f = elastic_force(model, U)
    assert np.abs(f[interior]).max() > 1e-2 * np.abs(f[boundary]).max()


# -- 2. frame indifference -------------------------------------------------------------------


@pytest.mark.parametrize("element", QUADRATIC)
def test_rigid_rotation_gives_no_elastic_force(element):
    """d = (R - I) X for a 40 degree rotation about an oblique axis.

    Green strain: E = (R^T R - I)/2 = 0, so force and energy vanish; measured: force 5e-15
    to 1.6e-14 of the linear theory's force for the same field, energy 1e-28 of its energy
    (bound 1e-10: round-off).  Linear strain: sym(R - I) = (cos t - 1)(I - n n^T),
    homogeneous, energy 2 (lambda + mu) (1 - cos t)^2 V on the box volume V; measured to
    2e-15 (bound 1e-12).
    """
    angle = math.radians(40.0)
    R, n = rotation((1.0, -2.0, 0.7), angle)
    green, volume = free_body(element, "green")
    linear, _ = free_body(element, "linear")
    U = green.X @ (R - np.eye(3)).T
    f_green, f_linear = elastic_force(green, U), elastic_force(linear, U)

    assert np.abs(f_linear).max() > 0.0
    assert np.abs(f_green).max() <= 1e-10 * np.abs(f_linear).max()
    assert green.strain_energy(U.ravel()) <= 1e-10 * linear.strain_energy(U.ravel())

    lam, mu = lame(E, NU)
    c = 1.0 - math.cos(angle)
    assert linear.strain_energy(U.ravel()) == pytest.approx(2 * (lam + mu) * c**2 * volume, rel=1e-12)


# -- 3. kernel against the scikit-fem forms ---------------------------------------------


def vector_basis(model, element):
    """The ElementVector basis of the model's mesh and quadrature, and the map from the
    model's node-major ordering (3 node + component) to the vector basis' dofs."""
    cls, order, _ = ELEMENTS[element]
    vb = Basis(model.mesh, ElementVector(cls()), intorder=order)
    split = vb.split_indices()
    for c in range(3):  # the vector basis' component-c dofs sit on the model's nodes, in order
        np.testing.assert_array_equal(vb.doflocs[c, split[c]], model.X[:, c])
    return vb, np.column_stack(split).ravel()


def oracle_body(element, strain):
    """2x2x2 elements of the unit cube, every vertex moved at random (distorted, curved-free)."""
    cls = MeshTet if ELEMENTS[element][2] == "tet" else MeshHex
    mesh = cls.init_tensor(*[np.linspace(0.0, 1.0, 3)] * 3)
    mesh = cls(mesh.p + np.random.default_rng(4).uniform(-0.06, 0.06, mesh.p.shape), mesh.t)
    return SolidModel(mesh, element, RHO, E, NU, NoMotion(), {}, strain=strain)


@pytest.mark.parametrize("element", QUADRATIC)
def test_kernel_matches_scikit_fem_forms(element):
    """Residual and tangent of evaluate() at a random finite displacement (strains ~10 %)
    against internal_force_form / tangent_form assembled by scikit-fem (the whole matrix);
    the linear theory against skfem's own linear_elasticity form (its action on random
    vectors, assembled as a linear form: the bilinear assembly costs seconds per element type).

    Measured: 2e-16 to 5e-16 relative (max-norm); the bound 1e-10 is round-off with room.
    The Green tangent of a hyperelastic body is symmetric: measured 1e-16 (bound 1e-12).
    """
    model = oracle_body(element, "green")
    vb, perm = vector_basis(model, element)
    lam, mu = model.lame
    rng = np.random.default_rng(3)
    U = rng.normal(size=(model.nodes, 3)) * 0.02

    def field(V):
        x = np.empty(vb.N)
        x[perm] = V.ravel()
        return vb.interpolate(x)

    d = field(U)
    f_ref = asm(internal_force_form(lam, mu), vb, d=d)[perm]
    K_ref = asm(tangent_form(lam, mu), vb, d=d)[perm][:, perm]
    z = np.zeros(U.size)
    r, K = model.evaluate(0.0, U.ravel(), z, z, 1.0, 0.0, 0.0)
    assert np.abs(r - f_ref).max() <= 1e-10 * np.abs(f_ref).max()
    assert abs(K - K_ref).max() <= 1e-10 * abs(K_ref).max()
    assert abs(K - K.T).max() <= 1e-12 * abs(K).max()

    linear = oracle_body(element, "linear")
    elasticity = linear_elasticity(lam, mu).form
    action = LinearForm(lambda v, w: elasticity(w["du"], v, w))
    _, K0 = linear.evaluate(0.0, U.ravel(), z, z, 1.0, 0.0, 0.0)
    for V in (U, rng.normal(size=U.shape)):
        ref = asm(action, vb, du=field(V))[perm]
        assert np.abs(K0 @ V.ravel() - ref).max() <= 1e-10 * np.abs(ref).max()
    r, _ = linear.evaluate(0.0, U.ravel(), z, z, 0.0, 0.0, 0.0)
    assert np.abs(r - K0 @ U.ravel()).max() <= 1e-10 * np.abs(r).max()  # linear: R = K0 q


# -- 4. tangent against finite differences ------------------------------------------------


def spinning_beam(element, young=None):
    """Example 1's beam, 3 elements, in its spin-up; ``young`` replaces E (constructor)."""
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=3", f"solid.element={element}"])
    motion = build_motion(scene)
    assert isinstance(motion, SpinUp)
    if young is None:
        return build_model(scene, "solid", motion)
    _, _, density = section(scene)
    return SolidModel(beam_mesh(scene), element, density, young, scene.poisson, motion, {"root": "clamped"})


T_MID = 7.5  # mid spin-up of Example 1: omega = 3 rad/s, omega' = 0.8 rad/s^2


def deflected_state(model, seed=0):
    """A smooth bending deflection (tip 0.5 m) plus random nodal noise, random v and a."""
    rng = np.random.default_rng(seed)
    n = model.ndof
    U = np.zeros_like(model.X)
    L = model.X[:, 0].max()
    xi = model.X[:, 0] / L
    U[:, 1] = 0.5 * xi**2 * (3 - xi) / 2
    U[:, 0] = -0.5 * 1.5 * (2 * xi - xi**2) / L * model.X[:, 1]  # sections turn with v'
    q = U.ravel()[model._free] + 1e-4 * rng.normal(size=n)
    return [q, rng.normal(size=n), 10.0 * rng.normal(size=n)]


@pytest.mark.parametrize("which", [0, 1, 2], ids=["q", "v", "a"])
@pytest.mark.parametrize("element", ["hex2", "tetp2"])
def test_tangent_against_finite_differences(element, which):
    """cq dR/dq + cv dR/dv + ca dR/da of evaluate() against central differences.

    In q the residual is a cubic polynomial (SVK), so the difference error is h^2/6 R''':
    with h = 1e-6 m measured 3.4e-9 relative (Frobenius; 3.4e-7 at h = 1e-5, the h^2 law).
    R is affine in v and a, so any step is exact up to round-off eps |R| / h (|R| ~ 2e8 N
    here): with h = 1e3 measured 3e-12 (v) and 3e-11 (a).  Bound 1e-6.
    """
    model = spinning_beam(element)
    assert {"coriolis", "centrifugal_r0", "centrifugal_d", "euler_r0", "euler_d"} <= set(model.terms)
    motion = model.motion
    assert motion.rate(T_MID) == pytest.approx(3.0) and motion.acceleration(T_MID) == pytest.approx(0.8)
    state = deflected_state(model)
    c = [0.0, 0.0, 0.0]
    c[which] = 1.0
    J = model.evaluate(T_MID, *state, *c)[1].toarray()
    D = fd_jacobian(model, T_MID, state, which, 1e-6 if which == 0 else 1e3)
    assert np.linalg.norm(D - J) <= 1e-6 * np.linalg.norm(J)


def test_inertia_tangent_in_q_against_finite_differences():
    """The q-derivative of the frame terms alone, kron(M, omega'~ + omega~^2), which is ~1e-8
    of the elastic stiffness and so invisible in the test above.  With E = 1e-20 Pa the
    elastic tangent is 2e-20 of the inertial one (2e-12 at E = 1e-12, measured), so the
    residual is affine in q and differences are exact: measured 2e-13 (bound 1e-10).
    (terms "elastic" in SolidModel(drop=...) would be the natural way, but evaluate()
    assembles the elastic force whatever the drop list says.)
    """
    model = spinning_beam("hex2", young=1e-20)
    assert "euler_d" in model.terms and "centrifugal_d" in model.terms
    state = deflected_state(model)
    J = model.evaluate(T_MID, *state, 1.0, 0.0, 0.0)[1].toarray()
    assert np.linalg.norm(J) > 0.0
    D = fd_jacobian(model, T_MID, state, 0, 1e-2)
    assert np.linalg.norm(D - J) <= 1e-10 * np.linalg.norm(J)
    # and the blocks are what Eq. (44) says, on the free coordinates: kron(M, omega'~ +
    # omega~^2) in q, kron(M, 2 omega~) in v (Coriolis), kron(M, I) in a; measured 1e-20
    W, Wd = skew(model.motion.omega(T_MID)), skew(model.motion.omega_dot(T_MID))
    free = np.ix_(model._free, model._free)
    for c, block in (((1, 0, 0), Wd + W @ W), ((0, 1, 0), 2 * W), ((0, 0, 1), np.eye(3))):
        J = model.evaluate(T_MID, *state, *c)[1].toarray()
        expected = sp.kron(model.scalar_mass, block).toarray()[free]
        assert np.abs(J - expected).max() <= 1e-12 * np.abs(expected).max()


def test_frame_loads_on_the_undeformed_body():
    """The r0 terms of Eq. (44) on a free (unsupported) Example 1 bar mid spin-up: the nodal
    residuals at d = d' = d'' = 0 sum to int rho (omega~^2 + omega'~) r0 dV =
    m (-omega^2 L/2, omega' L/2, 0), and their moment about the origin to
    omega' int rho (x^2 + y^2) dV = omega' m (L^2/3 + side^2/12) about z (the centrifugal
    moment vanishes by symmetry).  Measured to 1e-16 (bound 1e-12): partition of unity and
    the isoparametric reproduction of r0 make the nodal sums exact.
    """
    scene = flexdyn.load_scene(EX1, overrides=["solid.elements=4"])
    side, _, density = section(scene)
    motion = build_motion(scene)
    model = SolidModel(beam_mesh(scene), "hex2", density, scene.material.young, scene.poisson, motion, {})
    assert model.ndof == 3 * model.nodes
    z = np.zeros(model.ndof)
    R = model.residual(T_MID, z, z, z).reshape(-1, 3)
    L, w, wd = scene.body.length, motion.rate(T_MID), motion.acceleration(T_MID)
    m = density * side**2 * L
    scale = m * w**2 * L
    np.testing.assert_allclose(R.sum(axis=0), [-m * w**2 * L / 2, m * wd * L / 2, 0.0],
                               rtol=1e-12, atol=1e-12 * scale)
    moment = np.cross(model.X, R).sum(axis=0)
    np.testing.assert_allclose(moment, [0.0, 0.0, wd * m * (L**2 / 3 + side**2 / 12)],
                               rtol=1e-12, atol=1e-12 * scale * L)


# -- 5. static cantilever vs Timoshenko -------------------------------------------------


def cantilever_tip(element, n, clamp, P=1.0, extra=()):
    """Linear static tip deflection (section mean) of Example 1's square cantilever under a
    tip shear P (N), and Timoshenko's value P L^3/(3 EI) + P L/(k G A)."""
    scene = flexdyn.load_scene(EX1, overrides=[
        f"solid.elements={n}", f"solid.element={element}", "terms.strain=linear",
        f"solid.clamp={clamp}", f"loads.tip_force=[0.0, {P}]", "motion.kind=none", *extra])
    model = build_model(scene, "solid", build_motion(scene))
    z = np.zeros(model.ndof)
    r, K = model.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)
    tip = model.probe(spsolve(K.tocsc(), -r))[0]
    depth, width, _ = section(scene)
    A, I, L = depth * width, depth**3 * width / 12, scene.body.length
    nu, G = scene.poisson, scene.shear_modulus
    k = 10 * (1 + nu) / (12 + 11 * nu)  # Cowper (1966), rectangular sections
    return tip, P * L**3 / (3 * scene.material.young * I) + P * L / (k * G * A)


@pytest.mark.parametrize("element", QUADRATIC)
def test_cantilever_full_clamp_first_order(element):
    """Full clamp (every displacement of the root face fixed): it prevents the lateral Poisson
    contraction there, a stiffening the elements spread over the first element, so the error
    against Timoshenko falls at first order in the element length.

    Timoshenko with Cowper's k = 10 (1 + nu)/(12 + 11 nu) = 0.854 (nu = 0.4, rectangle);
    the shear term is 1.3e-5 of the bending term on this slender beam (L / side = 254), so
    any reasonable k gives the same reference to 2e-6.
    Measured (10, 20, 40 elements): hex2 -3.61 %, -1.76 %, -0.82 % (orders 1.03, 1.11);
    hexs2 -4.70 %, -2.30 %, -1.07 %; tetp2 -5.76 %, -2.90 %, -1.43 % (orders 0.99, 1.02).
    """
    errors = []
    for n in (10, 20, 40):
        tip, exact = cantilever_tip(element, n, "full")
        errors.append(tip[1] / exact - 1)
        # no axial tip motion in the linear theory: measured 1e-12 of v on the y-z symmetric
        # hex meshes, 1.5e-6 on the tetrahedral one (its subdivision is not symmetric)
        assert abs(tip[0]) < (1e-5 if element == "tetp2" else 1e-9) * tip[1]
    errors = np.array(errors)
    assert np.all(errors < 0)  # a displacement-based model is too stiff
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all((orders > 0.8) & (orders < 1.3)), orders


@pytest.mark.parametrize("element", QUADRATIC)
def test_cantilever_sliding_clamp(element):
    """Sliding clamp (axial displacement of the root face fixed, sections free to contract,
    as beam theory assumes): at 40 elements within 0.1 % of Timoshenko.

    Measured at 40 elements: hex2 -0.053 %, hexs2 -0.019 %, tetp2 -0.091 %; at 10, 20:
    hex2 -0.59 %, -0.17 %.  The y-z symmetry of the hex meshes keeps w at 1e-6 of v; the
    tetrahedral subdivision is not symmetric, and couples w at 1e-4 of v.
    """
    tip, exact = cantilever_tip(element, 40, "sliding")
    error = tip[1] / exact - 1
    assert -1e-3 < error < 0
    assert abs(tip[2]) < (1e-4 if element == "tetp2" else 1e-5) * tip[1]


def elastica_tip(P, EI, L):
    """Tip displacements (u, v) of the inextensible elastica under a dead transverse tip load:
    theta'' = -(P/EI) cos(theta), theta(0) = 0, theta'(L) = 0, solved by shooting."""

    def rhs(s, y):
        return [y[1], -P / EI * math.cos(y[0]), math.cos(y[0]) - 1.0, math.sin(y[0])]

    def end(k):
        return solve_ivp(rhs, (0.0, L), [0.0, k, 0.0, 0.0], rtol=1e-12, atol=1e-14).y[:, -1]

    k = brentq(lambda k: end(k)[1], 0.0, 2 * P * L / EI)
    return end(k)[2:]


def test_cantilever_large_deflection_elastica():
    """Green strain, tip load P = 24 N (tip deflection 5.7 % of L, the size of Example 1's
    peak), 40 hex2 elements, sliding clamp, against the elastica (exact finite rotations;
    the axial and shear strains, ~1e-5, neglected).

    The elastica lies 0.334 % below the linear value P L^3 / 3EI; the solid is measured at
    -0.053 % from the elastica in v (its linear discretization error, test above) and
    -0.089 % in u.  Bounds: 0.1 % in v, 0.2 % in u: the geometric nonlinearity is resolved
    to a third of its size.  (The beam path's Eq. 67 keeps the linear value under this load,
    see tests/test_beam_static.py: a moderate-rotation theory.)
    """
    P = 24.0
    scene = flexdyn.load_scene(EX1, overrides=[
        "solid.elements=40", "solid.clamp=sliding", f"loads.tip_force=[0.0, {P}]", "motion.kind=none"])
    model = build_model(scene, "solid", build_motion(scene))
    assert model.strain == "green"
    z = np.zeros(model.ndof)
    q = z.copy()
    for _ in range(20):
        r, K = model.evaluate(0.0, q, z, z, 1.0, 0.0, 0.0)
        dq = spsolve(K.tocsc(), -r)
        q += dq
        if np.abs(dq).max() < 1e-12 * np.abs(q).max():
            break
    else:
        raise AssertionError("static Newton did not converge")
    side, _, _ = section(scene)
    EI, L = scene.material.young * side**4 / 12, scene.body.length
    u, v = elastica_tip(P, EI, L)
    assert v / (P * L**3 / (3 * EI)) - 1 == pytest.approx(-3.34e-3, abs=1e-5)  # the effect's size
    tip = model.probe(q)[0]
    assert abs(tip[1] / v - 1) < 1e-3
    assert abs(tip[0] / u - 1) < 2e-3


# -- 6. frequencies of the non-rotating cantilever ---------------------------------------


def modal_model(n, element="hex2", m=1):
    scene = flexdyn.load_scene(EX1, overrides=[
        f"solid.elements={n}", f"solid.element={element}", f"solid.section_elements={m}",
        "solid.clamp=sliding", "motion.kind=none"])
    model = build_model(scene, "solid", build_motion(scene))
    assert isinstance(model.motion, NoMotion)
    z = np.zeros(model.ndof)
    K = model.evaluate(0.0, z, z, z, 1.0, 0.0, 0.0)[1].tocsc()
    M = model.evaluate(0.0, z, z, z, 0.0, 0.0, 1.0)[1].tocsc()
    return scene, model, K, M


def frequencies(K, M, k, sigma=0.0):
    lam, X = eigsh(K, k=k, M=M, sigma=sigma)
    order = np.argsort(lam)
    return np.sqrt(lam[order]), X[:, order]


def square(scene):
    side, _, rho = section(scene)
    return side, rho, scene.body.length, scene.material.young, scene.shear_modulus, scene.poisson


def test_bending_frequencies():
    """First bending pair (y and z: equal on the square) against Euler-Bernoulli,
    w1 = (1.8751040687)^2 sqrt(EI / (rho A L^4)) = 3.7983 rad/s; Timoshenko's shear and rotary
    inertia lower it by ~1e-5 relative here (radius of gyration / L = 1.1e-3), below what
    is resolved.  Measured errors (10, 20, 40 hex2 elements): +0.443 %, +0.125 %, +0.036 %;
    the pair splits by 1e-6 relative.  The bounds: the FE value lies above (Rayleigh-Ritz),
    error below 0.15 % at 20 elements, observed order 1.82 and 1.81 (bound 1.6 to 2.1).
    The second pair against beta_2 L = 4.6940911330: +0.114 % at 40 elements (bound 0.2 %).
    """
    errors = []
    for n in (10, 20, 40):
        scene, model, K, M = modal_model(n)
        side, rho, L, E_, _, _ = square(scene)
        w1 = 1.8751040687**2 * math.sqrt(E_ * side**4 / 12 / (rho * side**2 * L**4))
        om, X = frequencies(K, M, 4)
        assert abs(om[1] / om[0] - 1) < 1e-5  # a degenerate pair
        # the pair spans y and z bending: the lateral (y, z) kinetic energy of the pair splits evenly
        U = [model._full(X[:, i]) for i in range(2)]
        share = [sum(u[:, c] @ (model.scalar_mass @ u[:, c]) for u in U) for c in range(3)]
        assert share[0] < 1e-3 * sum(share) and share[1] == pytest.approx(share[2], rel=1e-3)
        errors.append(om[:2] / w1 - 1)
    errors = np.array(errors)
    assert np.all(errors > 0)
    assert np.all(errors[1] < 1.5e-3)
    orders = np.log2(errors[:-1, 0] / errors[1:, 0])
    assert np.all((orders > 1.6) & (orders < 2.1)), orders
    w2 = 4.6940911330**2 * math.sqrt(E_ * side**4 / 12 / (rho * side**2 * L**4))
    assert np.all((om[2:4] / w2 - 1 > 0) & (om[2:4] / w2 - 1 < 2e-3))


def test_axial_frequency():
    """First axial mode against the elementary rod, pi/(2L) sqrt(E/rho) = 1493.25 rad/s,
    and against Love's rod (lateral inertia of the Poisson contraction),
    w = w0 / sqrt(1 + nu^2 r_p^2 (pi/2L)^2), r_p^2 = side^2/6 (polar radius of gyration),
    a -5.10e-7 correction.  Measured at 20 hex2 elements: -4.83e-7 against the elementary
    rod, +2.6e-8 against Love (at 10 elements +4.2e-7: the quadratic elements' O(h^4)).
    Bounds: 1e-6 and 1e-7.
    """
    scene, model, K, M = modal_model(20)
    side, rho, L, E_, _, nu = square(scene)
    w0 = math.pi / (2 * L) * math.sqrt(E_ / rho)
    love = w0 / math.sqrt(1 + nu**2 * side**2 / 6 * (math.pi / (2 * L)) ** 2)
    om, X = frequencies(K, M, 6, sigma=w0**2)
    axial = [np.sum(model._full(X[:, i])[:, 0] ** 2) / np.sum(X[:, i] ** 2) for i in range(6)]
    i = int(np.argmax(axial))
    assert axial[i] > 0.99
    assert abs(om[i] / w0 - 1) < 1e-6
    assert abs(om[i] / love - 1) < 1e-7


def saint_venant_square():
    """Torsion constant J / a^4 of a square (Saint-Venant's series): 0.140577."""
    n = np.arange(1, 200, 2)
    return (1 - 192 / math.pi**5 * np.sum(np.tanh(n * math.pi / 2) / n**5)) / 3


def torsion_frequency(n, m):
    scene, model, K, M = modal_model(n, m=m)
    side, rho, L, _, G, _ = square(scene)
    w_sv = math.pi / (2 * L) * math.sqrt(G * saint_venant_square() * 6 / rho)  # J / I_p = 6 k1
    om, X = frequencies(K, M, 6, sigma=w_sv**2)
    Y, Z = model.X[:, 1], model.X[:, 2]
    r = np.hypot(Y, Z)
    on = r > 0

    def circumferential(x):  # share of the motion that turns the section about x
        U = model._full(x)
        return np.sum(((-U[on, 1] * Z[on] + U[on, 2] * Y[on]) / r[on]) ** 2) / np.sum(U**2)

    share = [circumferential(X[:, i]) for i in range(6)]
    i = int(np.argmax(share))
    assert share[i] > 0.99 and sorted(share)[-2] < 0.6  # one torsion mode; bending ones ~0.45
    return om[i], w_sv, math.pi / (2 * L) * math.sqrt(G / rho)


def test_torsion_frequency():
    """First torsion mode.  One quadratic element across the square has no warping mode
    (the lowest warping polynomial, yz(y^2 - z^2), is quartic), so it is Coulomb's torsion,
    J = I_p: w = pi/(2L) sqrt(G/rho) = 892.4 rad/s, measured -1.3e-5 from it (bound 1e-4),
    i.e. +8.9 % above Saint-Venant's (k1 = 0.140577).  With 2 and 3 elements across, the
    warping appears: measured +0.91 % and +0.36 % above Saint-Venant; what remains is the
    section discretization and the warping restrained by the sliding clamp's fixed axial
    displacement.  Bounds: positive, decreasing, below 0.5 % at 3 elements.
    """
    om, w_sv, w_coulomb = torsion_frequency(10, 1)
    assert abs(om / w_coulomb - 1) < 1e-4
    errors = [torsion_frequency(10, m)[0] / w_sv - 1 for m in (2, 3)]
    assert 0 < errors[1] < errors[0]
    assert errors[1] < 5e-3


def test_a_mesh_graded_towards_the_full_clamp_converges_faster():
    """Full clamp, linear strain, tip load, 20 hex2: uniform -1.76 %, graded 20:1 -0.62 % (measured).

    The error of the fully clamped face lives in a boundary layer about one element long
    (the Poisson contraction the clamp prevents), so a shorter first element cuts it.
    Bounds: graded error below half the uniform one, and of the same (negative) sign.
    """
    errors = []
    for grading in (1.0, 20.0):
        tip, reference = cantilever_tip("hex2", 20, "full", extra=[f"solid.grading={grading}"])
        errors.append(tip[1] / reference - 1)
    assert errors[0] < errors[1] < 0 and abs(errors[1]) < 0.5 * abs(errors[0]), errors
