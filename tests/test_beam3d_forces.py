"""Section forces and fibre stresses of the 3D beam (flexdyn.models.beam3d.forces) against statics.

* a cantilever (L = 1 m, a 20 mm aluminium square) under a dead tip load P: the free body of the beam
  beyond each node says that the section's force is P itself and its moment the arm from the node's
  deformed position to the tip times P, at every node, whatever the deflection; the root moment is P L
  to the deflection's second order, the extreme fibres' stress P L c / I;
* a uniform line load q: shear q (L - s) and moment q (L - s)^2 / 2 (small deflection);
* flap and torsion: a tip force along z and a tip torque give M_flap = -P (L - s) and T;
* Saint-Venant's torsion of rectangles: the largest shear stress T / (alpha a b^2) of Roark's table
  (a / b = 1, 2, 10: alpha 0.208, 0.246, 0.312), and the stresses of a unit torque carry that torque;
* the solid's recovered stress at mid-span (the corner nodes' von Mises, 16 x 2 x 2 quadratic hexahedra)
  against the beam's fibre stress there;
* a run writes sections.csv, the section forces in VTK and max_von_mises in summary.json.
"""

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from flexdyn.analysis.simulate import run
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.beam3d.forces import QUANTITIES, torsion_stresses
from flexdyn.models.registry import build_model
from flexdyn.scene.scene import scene_from_dict
from flexdyn.solvers.equilibrium import stepped_equilibrium

sys.path.insert(0, str(Path(__file__).parent))
from test_quiet_start import loaded_cantilever  # noqa: E402

E, SIDE, L = 7.0e10, 0.02, 1.0
I = SIDE ** 4 / 12


def cantilever(model="beam3d", loads=None, solid=None):
    data = {"material": {"density": 2700.0, "young": E, "poisson": 0.3}, "time": {"end": 1.0, "step": 0.1},
            "body": {"length": L, "area": SIDE ** 2, "inertia": I}, "motion": {"kind": "none"},
            "loads": loads, "probes": {"tip": {"s": L}}, **({"solid": solid} if solid else {})}
    scene = scene_from_dict(data)
    system = build_model(scene, model, build_motion(scene))
    return system, stepped_equilibrium(system, 4)


def test_free_body_of_every_section_under_a_tip_load():
    """Force P y and moment (x_tip - x) x P y at every node, in body components, for a 50 N load (tip
    deflection 18 mm, rotation 0.027 rad): measured to 2.0e-8 P and 1.8e-8 P L, the carrying of the Gauss
    points' forces (exact there to 2.6e-10) to the nodes; the root moment is P (L + u_tip) to 1.8e-8 and
    P L to 1.9e-4 (the arm's shortening u_tip / L)."""
    P = 50.0
    model, q = cantilever(loads={"tip_force": [0.0, P, 0.0]})
    F = model.section_forces(q)
    frames = Rotation.from_rotvec(model.node_rotations(q)).as_matrix()  # the straight line's frames are I
    x = model.positions(q)
    force = np.einsum("nij,nj->ni", frames, F[:, :3])
    moment = np.einsum("nij,nj->ni", frames, F[:, 3:])
    assert np.abs(force - [0.0, P, 0.0]).max() < 4e-8 * P
    assert np.abs(moment - np.cross(x[-1] - x, [0.0, P, 0.0])).max() < 4e-8 * P * L
    root = dict(zip(QUANTITIES, F[0]))
    assert root["moment_lag"] == pytest.approx(P * x[-1, 0], rel=4e-8)
    assert root["moment_lag"] == pytest.approx(P * L, rel=2.5e-4)
    assert root["moment_flap"] == root["torque"] == root["shear_flap"] == 0.0


def test_line_load_shear_and_moment():
    """q = 10 N/m: shear q (L - s) and moment q (L - s)^2 / 2 at every node to 2e-6 of q L and q L^2 / 2
    (measured 6.1e-7 and 7.2e-7: the deflection's second order, 1.3 mm over 1 m)."""
    q_load = 10.0
    model, q = cantilever(loads={"line_load": [0.0, q_load, 0.0]})
    F, s = model.section_forces(q), model.mesh.s_nodes
    assert np.abs(F[:, 1] - q_load * (L - s)).max() < 2e-6 * q_load * L
    assert np.abs(F[:, 5] - 0.5 * q_load * (L - s) ** 2).max() < 2e-6 * 0.5 * q_load * L ** 2


def test_flap_and_torsion():
    """A tip force along z and a tip torque about x: M_flap = -P (L - s), the torque T and the shear P along
    the span, to 1e-5 (measured 2.0e-6, 3.6e-6 and 9.0e-6: the coupling of the twist and the bending)."""
    P, T = 5.0, 2.0
    model, q = cantilever(loads={"tip_force": [0.0, 0.0, P], "tip_moment": [T, 0.0, 0.0]})
    F, s = model.section_forces(q), model.mesh.s_nodes
    assert np.abs(F[:, 4] + P * (L - s)).max() < 1e-5 * P * L
    assert np.abs(F[:, 3] - T).max() < 1e-5 * T
    assert np.abs(F[:, 2] - P).max() < 1e-5 * P


@pytest.mark.parametrize("ratio, alpha", [(1.0, 0.208), (2.0, 0.246), (10.0, 0.312)])
def test_saint_venant_torsion_of_rectangles(ratio, alpha):
    """Roark's (Table 10.7) alpha to its three digits (measured -0.08 %, +0.05 %, -0.10 %), for either side
    along e2; the unit torque's stresses integrate to 1 on a 401 x 401 grid (measured 1.5e-5 to 3.3e-4)."""
    a, b = ratio * 0.01, 0.01
    for depth, width in ((a, b), (b, a)):
        y, z = np.array([0.5 * depth, 0.0]), np.array([0.0, 0.5 * width])  # mid-sides
        t12, t13 = torsion_stresses(depth, width, y, z)
        largest = max(np.hypot(t12, t13))
        assert largest == pytest.approx(1.0 / (alpha * a * b * b), rel=1.5e-3)
    n = 401
    yy, zz = np.meshgrid(np.linspace(-a / 2, a / 2, n), np.linspace(-b / 2, b / 2, n), indexing="ij")
    t12, t13 = torsion_stresses(a, b, yy.ravel(), zz.ravel())
    torque = np.trapezoid(np.trapezoid((yy.ravel() * t13 - zz.ravel() * t12).reshape(n, n), dx=b / (n - 1)), dx=a / (n - 1))
    assert torque == pytest.approx(1.0, rel=5e-4)


@pytest.mark.slow  # a solid of 16 x 2 x 2 hexahedra
def test_against_the_solid_at_mid_span():
    """The solid's von Mises at its mid-span corner nodes (L2-projected) and the beam's fibre stress there,
    P (L / 2) c / I = 1.875 MPa: within 0.1 % (measured +0.02 % and -0.006 % at the four corners)."""
    P = 5.0
    beam, qb = cantilever(loads={"tip_force": [0.0, P, 0.0]})
    middle = int(np.argmin(np.abs(beam.mesh.s_nodes - 0.5 * L)))
    expected = beam.section_fields(qb)["von_mises"][middle]
    assert expected == pytest.approx(P * 0.5 * L * 0.5 * SIDE / I, rel=2e-5)  # +1.0e-5: N / A, N = P sin(theta)
    solid, qs = cantilever("solid", {"tip_force": [0.0, P]}, {"elements": 16, "section_elements": 2,
                                                              "section": "rectangle"})
    points = solid.vtk_geometry()[0]
    corners = ((np.abs(points[:, 0] - 0.5 * L) < 1e-9) & (np.abs(np.abs(points[:, 1]) - 0.5 * SIDE) < 1e-9)
               & (np.abs(np.abs(points[:, 2]) - 0.5 * SIDE) < 1e-9))
    recovered = solid.vtk_fields(qs, 0.0 * qs)[0]["von_mises"][corners]
    assert corners.sum() == 4 and np.abs(recovered / expected - 1.0).max() < 1e-3


def test_run_writes_sections_vtk_and_max_von_mises(tmp_path):
    """A run started static under a 5 N tip load: sections.csv's root moment_lag is P L (to 2e-6, the
    deflection's second order), the VTK carries the six section forces, summary.json's max_von_mises is
    P L c / I = 3.75 MPa (to 1e-5) at a root fibre."""
    out = tmp_path / "run"
    run(loaded_cantilever("beam3d", "static"), model="beam3d", out=out, vtk=True, progress=False)
    sections = np.genfromtxt(out / "sections.csv", delimiter=",", names=True)
    assert sections["moment_lag0"] == pytest.approx(np.full(sections.size, 5.0 * L), rel=2e-6)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["max_von_mises"] == pytest.approx(5.0 * L * 0.5 * SIDE / I, rel=1e-5)
    assert summary["max_von_mises_at"]["position"][0] == 0.0 and "rectangle" in summary["stress_measure"]
    frame = sorted((out / "vtk").iterdir())[-1].read_text(errors="ignore")
    assert all(f'Name="{quantity}"' in frame for quantity in QUANTITIES) and 'Name="von_mises"' in frame
