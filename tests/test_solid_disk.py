"""A thin annular disk spinning about its axis: the solid path against the plane-stress solution.

A disk of inner radius a, outer radius b (both free) spinning at a constant
rate w about ``z``, in equilibrium in the rotating frame, has (Timoshenko &
Goodier, Theory of Elasticity, Art. 32)

    sigma_r     = (3 + nu)/8 rho w^2 (a^2 + b^2 - a^2 b^2 / r^2 - r^2),
    sigma_theta = (3 + nu)/8 rho w^2 (a^2 + b^2 + a^2 b^2 / r^2 - (1 + 3 nu)/(3 + nu) r^2),
    u_r         = r (sigma_theta - nu sigma_r) / E.

That solution loads the undeformed disk; the model also has the centrifugal
force of the displacement, ``rho w^2 u_r`` (the term ``centrifugal_d``, spin
softening), a relative correction of order ``rho w^2 b^2 / E``.  With it the
plane-stress equation is ``E'(u'' + u'/r - u/r^2) + rho w^2 (r + u) = 0``,
``E' = E/(1 - nu^2)``, solved by ``u = -r + A J1(kr) + B Y1(kr)``, ``k^2 = rho
w^2 / E'`` (:func:`rotating_disk` with ``softening=True``).

Supports.  A free disk has rigid motions; the supports must remove them
without touching the expansion.  The disk is symmetric about the plane
``x = 0``, so ``u_x = 0`` there, and about its mid-plane, so ``u_z = 0`` on it.
A boundary ``cut`` of the interior facets in the plane ``x = 0`` with the
support ``sliding`` fixes exactly that: ``u_x`` on the plane, ``u_z`` on its
mid-plane nodes (``u_y`` only where ``y`` is at the boundary's centre,
``y = 0``, which the hole leaves without nodes).  These are conditions the
free solution satisfies, so they load nothing; they remove the translations
along ``x`` and ``z`` and the three rotations.  The translation along ``y`` is
left, and held by spin softening (stiffness ``-w^2 m``, the disk's centroid
stays on the axis): the linear system is regular, and the mesh's symmetry
about ``y = 0`` keeps the translation at round-off.

What is compared: ``u_r`` averaged over the rim (the surface ``outer``), and
``sigma_theta`` averaged over the hole (``inner``), from the displacement
gradient at the facet quadrature points through the model's own strain and
stress (``model._elastic.strain``, :func:`pk2_stress`).  The averages through
the thickness are what plane stress predicts (the 3D corrections, of order
``(h/b)^2 = 4e-4`` times a small factor, average out).

Mesh refinement (a = 0.2 m, b = 1 m, h = 0.02 m, 27-node hexahedra on curved
geometry, radial elements graded 10:1 towards the hole, 32 around, 1 through;
errors relative to the closed form, w = 10 rad/s, linear strain):

    radial elements     4           8 (disk_hex.msh)   16
    u_r(b)              -1.8e-4     -1.2e-5            -4.1e-6
    sigma_theta(a)      +2.8e-3     +1.6e-3            +5.7e-4

so the committed mesh is held to 4e-5 and 4e-3, and the refinement to errors
that shrink.  (32 around is enough: 64 changes u_r(b) by 4e-6 and sigma_theta
by 3e-6.)  At 10 rad/s spin softening moves u_r(b) by 1e-6 only.
"""

import os

import numpy as np
import pytest
from scipy.special import j1, jvp, y1, yvp
from skfem import Basis, ElementHex2, ElementVector, FacetBasis

from flexdyn.solvers.linalg import solve
from flexdyn.kinematics.motion import ConstantSpin
from flexdyn.models.solid import SolidModel, load_mesh
from flexdyn.models.solid.elasticity import pk2_stress
from flexdyn.models.solid.mesh import disk_mesh

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DISK = os.path.join(ROOT, "meshes", "disk_hex.msh")

RHO, E, NU = 7800.0, 2.0e11, 0.3  # steel
A, B, H = 0.2, 1.0, 0.02  # the disk of meshes/disk_hex.msh (m)


def rotating_disk(r, omega, softening=False, a=A, b=B):
    """Plane-stress ``(sigma_r, sigma_theta, u_r)`` of a free annular disk spinning at ``omega``."""
    r = np.asarray(r, float)
    if not softening:
        c = (3 + NU) / 8 * RHO * omega**2
        sr = c * (a * a + b * b - a * a * b * b / r**2 - r * r)
        st = c * (a * a + b * b + a * a * b * b / r**2 - (1 + 3 * NU) / (3 + NU) * r * r)
        return sr, st, r / E * (st - NU * sr)
    Ep = E / (1 - NU**2)
    k = omega * np.sqrt(RHO / Ep)

    def radial(x):  # sigma_r / E' of J1 and Y1 at r = x
        return [k * jvp(1, k * x) + NU * j1(k * x) / x, k * yvp(1, k * x) + NU * y1(k * x) / x]

    cJ, cY = np.linalg.solve([radial(a), radial(b)], [1 + NU, 1 + NU])  # the particular -r gives -(1+nu)
    u = -r + cJ * j1(k * r) + cY * y1(k * r)
    du = -1 + cJ * k * jvp(1, k * r) + cY * k * yvp(1, k * r)
    return Ep * (du + NU * u / r), Ep * (u / r + NU * du), u


def with_cut(mesh):
    """The disk with the interior facets of the plane x = 0 as boundary ``cut``."""
    return mesh.with_boundaries({"cut": lambda x: np.abs(x[0]) < 1e-9 * B}, boundaries_only=False)


def spinning(mesh, omega, strain="linear"):
    return SolidModel(with_cut(mesh), "hex2", RHO, E, NU, ConstantSpin(omega), {"cut": "sliding"},
                      strain=strain)


def equilibrium(model, rtol=1e-12, iterations=10):
    """Static equilibrium in the rotating frame: Newton on ``evaluate(0, q, 0, 0, 1, 0, 0)``."""
    q = zero = np.zeros(model.ndof)
    r, _ = model.evaluate(0.0, q, zero, zero, 0.0, 0.0, 0.0, tangent=False)
    scale = np.max(np.abs(r))
    for _ in range(iterations):
        r, K = model.evaluate(0.0, q, zero, zero, 1.0, 0.0, 0.0)
        if np.max(np.abs(r)) <= rtol * scale:
            return q
        q = q + solve(K, -r)
    raise AssertionError(f"no equilibrium: residual {np.max(np.abs(r)) / scale:.2e} of the load")


def rim_displacement(model, q):
    """``u_r`` averaged over the boundary ``outer`` (m)."""
    U = model._full(q)
    fb = FacetBasis(model.mesh, ElementHex2(), facets=model.mesh.boundaries["outer"])
    x = np.asarray(fb.global_coordinates())
    ur = (np.asarray(fb.interpolate(U[:, 0])) * x[0] + np.asarray(fb.interpolate(U[:, 1])) * x[1]) \
        / np.hypot(x[0], x[1])
    return np.sum(ur * fb.dx) / np.sum(fb.dx)


def hole_hoop_stress(model, q):
    """``sigma_theta`` at the hole (Pa): its mean over ``inner``, and its values at the points."""
    fb = FacetBasis(model.mesh, ElementVector(ElementHex2()), facets=model.mesh.boundaries["inner"])
    H = fb.interpolate(model._full(q).ravel()).grad.transpose(2, 3, 0, 1)  # (facet, point, i, j)
    S = pk2_stress(model._elastic.strain(H), *model.lame)
    x = np.asarray(fb.global_coordinates())
    r = np.hypot(x[0], x[1])
    e = np.stack([-x[1] / r, x[0] / r, np.zeros_like(r)], axis=-1)
    st = np.einsum("fqi,fqij,fqj->fq", e, S, e)
    return np.sum(st * fb.dx) / np.sum(fb.dx), st


def relative_errors(ur_b, st_a, omega, softening=False):
    """Relative errors of ``u_r(b)`` and ``sigma_theta(a)`` against the plane-stress solution."""
    return ur_b / rotating_disk(B, omega, softening)[2] - 1, st_a / rotating_disk(A, omega, softening)[1] - 1


def test_softening_solution_reduces_to_timoshenko():
    r = np.linspace(A, B, 7)
    slow, fast = rotating_disk(r, 10.0), rotating_disk(r, 10.0, softening=True)
    for exact, softened in zip(slow, fast):
        np.testing.assert_allclose(softened, exact, rtol=1e-5, atol=1e-9 * np.max(np.abs(exact)))
    sr, st, u = rotating_disk(r, 300.0, softening=True)
    assert abs(sr[0]) < 1e-8 * st[0] and abs(sr[-1]) < 1e-8 * st[0]  # free edges
    # the equilibrium it solves, by finite differences
    h = 1e-4
    sr_p, st_p, u_p = rotating_disk(r[1:-1] + h, 300.0, True)
    sr_m, _, _ = rotating_disk(r[1:-1] - h, 300.0, True)
    balance = (sr_p - sr_m) / (2 * h) + (sr[1:-1] - st[1:-1]) / r[1:-1] + RHO * 300.0**2 * (r[1:-1] + u[1:-1])
    assert np.max(np.abs(balance)) < 1e-5 * RHO * 300.0**2 * B


def test_disk_file():
    mesh = load_mesh(DISK)
    assert {"inner", "outer", "top", "bottom"} <= set(mesh.boundaries)
    assert "root" not in mesh.boundaries and "tip" not in mesh.boundaries
    volume = Basis(mesh, ElementHex2()).dx.sum()
    assert volume == pytest.approx(np.pi * (B**2 - A**2) * H, rel=1e-5)  # curved, not a polygon
    for name, radius in (("inner", A), ("outer", B)):
        fb = FacetBasis(mesh, ElementHex2(), facets=mesh.boundaries[name])
        assert fb.dx.sum() == pytest.approx(2 * np.pi * radius * H, rel=1e-5)
        x = np.asarray(fb.global_coordinates())
        np.testing.assert_allclose(np.hypot(x[0], x[1]), radius, rtol=1e-4)
    np.testing.assert_allclose(mesh.p[:2].mean(axis=1), 0.0, atol=1e-14)


def test_spinning_disk_against_timoshenko():
    """The committed disk at 10 rad/s (strain 4e-6): u_r(b) to 4e-5, sigma_theta(a) to 4e-3."""
    omega = 10.0
    model = spinning(load_mesh(DISK), omega)
    q = equilibrium(model)
    ur_b, (st_a, st) = rim_displacement(model, q), hole_hoop_stress(model, q)
    err_u, err_s = relative_errors(ur_b, st_a, omega)
    assert abs(err_u) < 4e-5, err_u
    assert abs(err_s) < 4e-3, err_s
    # the supports load nothing: the hoop stress is the same all around the hole (to the
    # variation through the thickness), and the disk stays on the axis (to round-off: only
    # spin softening, -w^2 m = -5e4 N/m, holds it along y)
    assert np.ptp(st) < 2e-3 * np.mean(st)
    U = model._full(q)
    assert np.max(np.abs(U[:, :2].mean(axis=0))) < 1e-7 * np.max(np.abs(U))
    # and the spin softening is below the discretization error at this speed
    soft_u, soft_s = relative_errors(ur_b, st_a, omega, softening=True)
    assert abs(soft_u - err_u) < 2e-6 and abs(soft_s - err_s) < 2e-6


def test_spin_softening_and_green_strain():
    """At 300 rad/s the centrifugal force of the displacement softens the disk by 9.5e-4.

    The model's softening (its u_r(b) at 300 rad/s over the 10 rad/s one, scaled by
    the speed ratio squared) matches the Bessel solution's (to 4e-4 of the effect
    measured, 5e-3 asked); the discretization error cancels in the ratio, so a
    coarse mesh does.  Green
    strain (Newton) differs from the linear theory by the order of the largest
    strain, the hoop strain at the hole (2.9e-3; -1.7e-3 measured).
    """
    mesh = disk_mesh(A, B, H, radial=4, circumferential=16, grading=10.0)
    slow, fast, green = (spinning(mesh, w, strain) for w, strain in
                         ((10.0, "linear"), (300.0, "linear"), (300.0, "green")))
    u_slow, u_fast, u_green = (rim_displacement(m, equilibrium(m)) for m in (slow, fast, green))
    exact = rotating_disk(B, 300.0, softening=True)[2] / rotating_disk(B, 10.0, softening=True)[2] / 900.0
    assert exact - 1 == pytest.approx(9.5e-4, rel=0.05)  # the effect is there
    assert abs(u_fast / u_slow / 900.0 - exact) < 5e-3 * (exact - 1)
    strain = rotating_disk(A, 300.0)[1] / E
    assert 0 < abs(u_green / u_fast - 1) < strain


@pytest.mark.slow
def test_disk_refinement():
    """Radial refinement 4 -> 8 -> 16 (graded 10:1, 32 around): both errors shrink, to 1e-5 and 1e-3."""
    omega = 10.0
    found = []
    for radial in (4, 8, 16):
        model = spinning(disk_mesh(A, B, H, radial=radial, circumferential=32, grading=10.0), omega)
        q = equilibrium(model)
        ur_b, st_a = rim_displacement(model, q), hole_hoop_stress(model, q)[0]
        found.append(np.abs(relative_errors(ur_b, st_a, omega)))
    found = np.array(found)
    assert np.all(np.diff(found, axis=0) < 0), found
    assert found[-1, 0] < 1e-5 and found[-1, 1] < 1e-3, found
