"""Stresses a user can design with, against closed forms: the beam's extreme-fibre stresses and the
solid's recovered nodal stresses (L2 projection of the quadrature-point Cauchy stress).

1. A 2 m steel cantilever, 20 x 20 mm, clamped on the rotation axis and spun up to 20 rad/s in 5 s
   (Eq. 68: ``omega' = omega_s/T (1 - cos 2 pi t/T)``, 8 rad/s^2 at ``t = T/2``).  Its first
   bending frequency, 4.2 Hz, is 21 times the spin-up's 0.2 Hz, so the spin-up is quasi-static:
   the root carries the moment of the Euler force ``rho A omega' s`` alone, ``M(0) = rho A omega'
   L^3/3`` (the centrifugal force points away from the axis through the root: no moment about
   it), and the axial force ``N(0) = rho A omega^2 L^2/2``.  At ``t = T/2``: ``M c/I = 50.24 MPa``,
   ``N/A = 1.57 MPa``, so the root's extreme fibres carry ``+51.81`` and ``-48.67 MPa``.
2. A static Timoshenko cantilever under a tip force P: ``M(0) = P L``, ``V = P``: the shear stress
   ``P/A`` (mean) and ``1.5 P/A`` (the parabolic peak of a rectangle).
3. The spinning annular disk of :mod:`test_solid_disk` (Timoshenko & Goodier, Art. 32): radial and
   hoop stresses over the whole disk from the recovered nodal stresses.
4. Lame's thick-walled cylinder under internal pressure, plane strain:
   ``sigma_r = A - B/r^2``, ``sigma_theta = A + B/r^2``, ``A = p a^2/(b^2 - a^2)``, ``B = A b^2``.
"""

import numpy as np
import pytest
from skfem import FacetBasis, LinearForm

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.kinematics.motion import NoMotion
from flexdyn.models.solid import SolidModel, load_mesh
from flexdyn.models.solid.mesh import disk_mesh
from test_solid_disk import DISK, equilibrium, rotating_disk, spinning

EX1 = "examples/weng1992_ex1.toml"
RHO, E, NU, L, SIDE = 7850.0, 2.1e11, 0.3, 2.0, 0.02  # the steel cantilever
AREA, INERTIA = SIDE**2, SIDE**4 / 12
OMEGA, SPINUP = 20.0, 5.0
CANTILEVER = [f"material.density={RHO}", f"material.young={E}", f"material.shear={E / (2 * (1 + NU))}",
              f"body.length={L}", f"body.area={AREA}", f"body.inertia={INERTIA}", f"motion.omega={OMEGA}",
              f"motion.spinup_time={SPINUP}", "time.end=2.5", "time.step=0.02", f"probes.tip.s={L}",
              "output.plot=false"]


def root_stresses(t):
    """``(M c/I, N/A)`` at the root (Pa) in the quasi-static spin-up, at time ``t``."""
    omega = OMEGA / SPINUP * (t - SPINUP / (2 * np.pi) * np.sin(2 * np.pi * t / SPINUP))
    omega_dot = OMEGA / SPINUP * (1 - np.cos(2 * np.pi * t / SPINUP))
    return RHO * AREA * omega_dot * L**3 / 3 * (SIDE / 2) / INERTIA, RHO * omega**2 * L**2 / 2


def spun_up(model, *overrides):
    """The cantilever run to the peak of the Euler force, ``t = T/2``: the result and its model."""
    scene = flexdyn.load_scene(EX1, overrides=[*CANTILEVER, *overrides])
    result = flexdyn.run(scene, model=model, progress=False)
    assert result.status == "ok" and result.final_state.t == pytest.approx(2.5)
    return result, build_model(scene, model, build_motion(scene))


@pytest.mark.parametrize("basis, rel", [([], 2e-3), (['beam.basis="fe"', "beam.elements=8"], 5e-4)],
                         ids=["modes", "fe"])
def test_beam_root_fibre_stresses(basis, rel):
    """The root's extreme fibres to 1.3e-3 (8 modes) and 5e-5 (8 elements) of the closed form
    (the modes' curvature converges more slowly at the root; the time step's vibration is 1e-4),
    and ``max_von_mises`` is the tension fibre at the root at the end of the run."""
    result, model = spun_up("beam", *basis)
    bending, axial = root_stresses(2.5)
    model.vtk_geometry()
    fields = model.vtk_fields(result.final_state.q, result.final_state.v)[0]
    # the body lags the spin-up (v < 0): the fibre at y = +c is in tension
    assert fields["fibre_stress_top"][0] == pytest.approx(axial + bending, rel=rel)
    assert fields["fibre_stress_bottom"][0] == pytest.approx(axial - bending, rel=rel)
    assert fields["von_mises"][0] == pytest.approx(axial + bending, rel=rel)
    peak = result.summary["max_von_mises"]
    assert peak == pytest.approx(axial + bending, rel=rel)
    at = result.summary["max_von_mises_at"]
    assert at["t"] == 2.5 and at["position"] == pytest.approx([0.0, SIDE / 2, 0.0], abs=1e-12)
    assert "depth 0.02 m from the rectangle of body.area and body.inertia" in result.summary["stress_measure"]


def test_beam_shear_stress_of_a_tip_force():
    """Static cantilever, tip force 100 N: ``P/A``, ``1.5 P/A`` and ``P L c/I`` at the root, to 1e-9
    (the Timoshenko fields represent a constant shear force and a linear moment exactly)."""
    P = 100.0
    scene = flexdyn.load_scene(EX1, overrides=[*CANTILEVER, 'motion.kind="none"', f"loads.tip_force=[0.0, {P}]",
                                               'terms.strain="linear"', 'beam.basis="fe"', "beam.elements=4"])
    model = build_model(scene, "beam", build_motion(scene))
    q = equilibrium(model)
    model.vtk_geometry()
    f = model.vtk_fields(q, q)[0]
    np.testing.assert_allclose(f["shear_stress_mean"], P / AREA, rtol=1e-9)
    np.testing.assert_allclose(f["shear_stress_peak"], 1.5 * P / AREA, rtol=1e-9)
    assert f["fibre_stress_top"][0] == pytest.approx(-P * L * SIDE / 2 / INERTIA, rel=1e-9)
    assert f["fibre_stress_bottom"][0] == pytest.approx(P * L * SIDE / 2 / INERTIA, rel=1e-9)
    # at the tip no moment: von Mises is that of the shear peak on the neutral axis
    assert f["von_mises"][-1] == pytest.approx(np.sqrt(3) * 1.5 * P / AREA, rel=1e-9)


def test_beam_peak_stress_where_the_shear_dominates():
    """A stub 5 mm long (a quarter of its depth) under a tip force P: the shear stress's von Mises
    ``sqrt(3) 1.5 P/A`` on the neutral axis exceeds the root fibres' ``P L c/I`` (1.73 times), and is
    the same along the span.  Over a history of loads 0.5 P, P, 0.8 P, ``largest_peak_stress`` (which
    evaluates across the depth only where a bound says the peak may be) finds it to 1e-9 at the load
    P, on the neutral axis (the span's points tie to round-off), as ``peak_stress`` row by row does."""
    P, length = 100.0, 0.005
    scene = flexdyn.load_scene(EX1, overrides=[*CANTILEVER, 'motion.kind="none"', f"loads.tip_force=[0.0, {P}]",
                                               'terms.strain="linear"', 'beam.basis="fe"', "beam.elements=4",
                                               f"body.length={length}", f"probes.tip.s={length}"])
    model = build_model(scene, "beam", build_motion(scene))
    q = equilibrium(model)
    shear, fibre = np.sqrt(3) * 1.5 * P / AREA, P * length * SIDE / 2 / INERTIA
    assert shear > 1.7 * fibre
    row, value, position = model.largest_peak_stress(np.array([0.5 * q, q, 0.8 * q]), 0.0)
    assert row == 1 and value == pytest.approx(shear, rel=1e-9)
    assert position[1:] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert model.peak_stress(q)[0] == pytest.approx(value, rel=1e-12)


def fibre_profile(model, q, y):
    """``(x, sigma_xx)`` along the fibre ``y`` (vertex planes) of the recovered nodal Cauchy stress."""
    model.vtk_geometry()
    X = model.X[model._vertices]
    sigma = model.vtk_fields(q, q)[0]["cauchy_stress"][:, 0]
    on = np.abs(X[:, 1] - y) < 1e-9
    xs = np.unique(X[on, 0])
    return xs, np.array([sigma[on & (np.abs(X[:, 0] - x) < 1e-9)].mean() for x in xs])


def test_solid_root_stresses():
    """20 hex2 graded 5:1 towards the root, one across the section (1092 coordinates).

    The root section's resultants, integrated from the recovered nodal stress, give the root's
    extreme-fibre stress ``M c/I + N/A`` to 0.4 % of the closed form (1 % asked).  The recovered
    fibre value at the root itself is 6.4 % above it: the sliding clamp holds ``v = 0`` on the
    face's centre line, which restrains the section's anticlastic (Poisson) curvature and puts
    +-6 MPa of lateral stress into the root corners -- a local effect of that support that decays
    within a few depths (St Venant): at 2 depths from the root the solid is 1.3 % above the beam;
    from 4 depths to mid-span the two differ by 0.37 % of the root stress at most (0.5 % asked), the
    beam being checked against the closed form above.
    ``max_von_mises`` (where lateral and axial stresses combine) is at the root, 0.4 % above the
    closed form's fibre stress (2 % asked).
    """
    result, model = spun_up("solid", "solid.elements=20", "solid.grading=5")
    bending, axial = root_stresses(2.5)
    q = result.final_state.q
    sigma = model._qp_fields(model._full(q))[1]
    nodal = model.recovered(sigma.reshape(*sigma.shape[:2], 9))
    fb = FacetBasis(model.mesh, model.basis.elem, facets=model.mesh.boundaries["root"])
    sxx = np.asarray(fb.interpolate(nodal[:, 0]))
    y = np.asarray(fb.global_coordinates())[1]
    moment, force = -np.sum(sxx * y * fb.dx), np.sum(sxx * fb.dx)
    assert -moment * (SIDE / 2) / INERTIA + force / AREA == pytest.approx(bending + axial, rel=1e-2)
    assert force / AREA == pytest.approx(axial, rel=3e-2)
    # away from the root: against the beam (8 assumed modes, checked above to 1.3e-3 at the root)
    beam_result, beam = spun_up("beam")
    xs, solid_top = fibre_profile(model, q, SIDE / 2)
    far = (xs >= 4 * SIDE) & (xs < 0.5 * L)
    fields = {(f, k): beam._field_at(f, xs[far], k) for f, k in (("u", 1), ("vb", 1), ("vs", 1), ("vb", 2))}
    beam_top = beam.section_stresses(*beam._centre_line_strains(beam_result.final_state.q, fields))[0]
    np.testing.assert_allclose(solid_top[far], beam_top, rtol=0, atol=5e-3 * (bending + axial))
    assert result.summary["max_von_mises"] == pytest.approx(bending + axial, rel=2e-2)
    assert result.summary["max_von_mises_at"]["t"] == 2.5
    assert result.summary["max_von_mises_at"]["position"][:2] == pytest.approx([0.0, SIDE / 2], abs=1e-12)
    assert result.summary["stress_measure"].startswith("Cauchy")


def polar(model, sigma):
    """``(r, sigma_r, sigma_theta)`` at the nodes from nodal stresses (nnodes, 9)."""
    x, sigma = model.X, sigma.reshape(-1, 3, 3)
    r = np.hypot(x[:, 0], x[:, 1])
    er = np.column_stack([x[:, 0] / r, x[:, 1] / r, np.zeros_like(r)])
    et = np.column_stack([-er[:, 1], er[:, 0], np.zeros_like(r)])
    return r, np.einsum("ni,nij,nj->n", er, sigma, er), np.einsum("ni,nij,nj->n", et, sigma, et)


def nodal_stress(model, q):
    """The recovered nodal Cauchy stress at every node (nnodes, 9), Pa."""
    sigma = model._qp_fields(model._full(q))[1]
    return model.recovered(sigma.reshape(*sigma.shape[:2], 9))


def test_spinning_disk_recovered_stresses():
    """The committed disk at 10 rad/s: the recovered sigma_r and sigma_theta at every node within
    6.3e-3 and 2.0e-3 of the peak hoop stress (1e-2 and 4e-3 asked; the facet-point hoop stress at
    the hole of test_solid_disk is 1.6e-3 off)."""
    omega = 10.0
    model = spinning(load_mesh(DISK), omega)
    r, sr, st = polar(model, nodal_stress(model, equilibrium(model)))
    exact_r, exact_t, _ = rotating_disk(r, omega)
    scale = np.max(np.abs(exact_t))
    assert np.max(np.abs(sr - exact_r)) < 1e-2 * scale
    assert np.max(np.abs(st - exact_t)) < 4e-3 * scale


def lame_cylinder(radial, a=0.1, b=0.2, p=1.0e7):
    """Largest nodal errors of sigma_r and sigma_theta (over p) of a ring under internal pressure p."""
    mesh = disk_mesh(a, b, 0.02, radial=radial, circumferential=16).with_boundaries(
        {"cut_x": lambda x: np.abs(x[0]) < 1e-9, "cut_y": lambda x: np.abs(x[1]) < 1e-9}, boundaries_only=False)
    # plane strain (u_z = 0 on both faces) and the symmetry planes x = 0, y = 0: no rigid motion left
    model = SolidModel(mesh, "hex2", RHO, E, NU, NoMotion(),
                       {"top": "z", "bottom": "z", "cut_x": "x", "cut_y": "y"}, strain="linear")
    fb = FacetBasis(mesh, model.basis.elem, facets=mesh.boundaries["inner"])
    # the pressure as nodal forces: the traction p e_r on the hole
    radial_load = [LinearForm(lambda v, w, i=i: p * w.x[i] / np.hypot(w.x[0], w.x[1]) * v).assemble(fb)
                   for i in range(2)]
    model.load = np.column_stack([*radial_load, np.zeros(model.nodes)])
    r, sr, st = polar(model, nodal_stress(model, equilibrium(model)))
    A = p * a * a / (b * b - a * a)
    return np.max(np.abs(sr - (A - A * b * b / r**2))) / p, np.max(np.abs(st - (A + A * b * b / r**2))) / p


def test_lame_cylinder():
    """4 and 8 quadratic elements through the wall, 16 around: the largest nodal errors of sigma_r
    4.8e-2 and 1.5e-2 of p, of sigma_theta 2.0e-2 and 8.6e-3 (at the hole, where the projection
    reaches the boundary); they shrink by 3.2 and 2.3 on halving the element (16 through: 4.1e-3
    and 1.8e-3, with 32 around)."""
    coarse, fine = lame_cylinder(4), lame_cylinder(8)
    assert fine[0] < 2e-2 and fine[1] < 1e-2, fine
    assert np.all(np.array(coarse) > 2 * np.array(fine)), (coarse, fine)
