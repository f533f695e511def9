"""The 3D beam against the solid on one scene (issue 22): frequencies and peak gaps, converging as both refine.

Each scene holds both paths' geometry: ``examples/twisted_blade.toml`` (an aluminium plate 1 m x 0.1 m x
0.01 m twisted 0 -> 30 degrees; the solid on the mesh of ``meshes/make_meshes.py``, beam3d on its
``[section]`` rectangle and twisted ``body.reference_line``) and ``examples/yawing_blade.toml`` (a 20 mm
square steel blade; the solid's generated mesh and beam3d's section of ``body.area`` and ``body.inertia``).
The independent numbers: the Euler-Bernoulli cantilever ``1.8751^2 sqrt(EI / (rho A L^4))``, and the rate
at which the solid's gap to beam3d falls as its mesh refines (beam3d is converged at 4 elements of degree 4:
its first frequencies move by < 1e-7 from 2 to 8 elements).  Table of both scenes at two levels, with the
dynamic peak gaps: ``PYTHONPATH=. python benchmarks/bench_beam3d_solid.py``.
"""

import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest

import flexdyn
from flexdyn.cli import main
from flexdyn.models.solid.mesh import save_gmsh

ROOT = Path(__file__).resolve().parents[1]
TWISTED, YAWING = ROOT / "examples" / "twisted_blade.toml", ROOT / "examples" / "yawing_blade.toml"
BETA1 = 1.8751040687  # first root of cos b cosh b = -1


def twisted_mesh(folder, elements):
    """The twisted plate of meshes/make_meshes.py on ``elements`` (span, chord, thickness) hexahedra."""
    spec = importlib.util.spec_from_file_location("make_meshes", ROOT / "meshes" / "make_meshes.py")
    make = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make)
    path = folder / f"plate_{'x'.join(map(str, elements))}.msh"
    save_gmsh(make.twisted_plate(elements=elements), str(path), volume="plate")
    return str(path)


def first_frequency(scene, model):
    return float(flexdyn.modes(scene, model, omegas=[0.0], count=2, plot=False).frequencies[0, 0])


def observed_order(coarse, medium, fine):
    """The convergence order of three values on meshes halved in size, and the Richardson limit."""
    ratio = (coarse - medium) / (medium - fine)
    return math.log2(ratio), fine - (medium - fine) / (ratio - 1.0)


@pytest.mark.slow  # 5 modes runs: 15 s
def test_twisted_plate_first_flap_frequency(tmp_path):
    scene = flexdyn.load_scene(TWISTED)
    # beam3d's section by sectionproperties, untwisted, against Euler-Bernoulli (EI = E b h^3 / 12): measured
    # 51.6764 against 51.6813 rad/s, -0.010 % (the shear and rotary inertia Euler-Bernoulli leaves out)
    plate = BETA1 ** 2 * math.sqrt(7.0e10 * 0.1 * 0.01 ** 3 / 12.0 / (2700.0 * 0.1 * 0.01))
    straight = first_frequency(scene.replace(**{"body.reference_line": [[0, 0, 0, 0], [1, 0, 0, 0]]}), "beam3d")
    assert abs(straight / plate - 1.0) < 2e-4
    beam = first_frequency(scene, "beam3d")  # 51.8349 rad/s: the twist couples flap with the stiffer lag
    assert 1.001 < beam / plate < 1.005  # measured +0.30 %
    solid = [first_frequency(scene.replace(**{"solid.mesh": twisted_mesh(tmp_path, n)}), "solid")
             for n in ((10, 2, 1), (20, 4, 1), (40, 8, 1))]
    gaps = np.array(solid) / beam - 1.0  # measured +1.870 %, +1.148 % (the shipped mesh), +0.886 %
    assert gaps[0] > gaps[1] > gaps[2] > 0.0 and gaps[2] < 0.0095
    order, limit = observed_order(*solid)
    # measured order 1.46 (a displacement-based mesh converging from above, slowed by the clamped root's
    # corners) and a limit 0.74 % above beam3d: the plate's three-dimensional stiffness that a beam leaves
    # out (of it 0.18 % is the root's restraint of the lateral contraction: solid.clamp = "sliding" on
    # 40 x 8 x 2 hexahedra gives 52.193 rad/s against 52.289 with the full clamp)
    assert 1.2 < order < 1.8
    assert 0.006 < limit / beam - 1.0 < 0.009


@pytest.mark.slow  # 4 modes runs: 5 s
def test_yawing_blade_first_frequency():
    scene = flexdyn.load_scene(YAWING)
    square = BETA1 ** 2 * math.sqrt(2.0e11 * 4.0e-4 ** 2 / 12.0 / (7800.0 * 4.0e-4))  # 102.791 rad/s
    beam = first_frequency(scene, "beam3d")
    assert abs(beam / square - 1.0) < 5e-4  # measured 102.7589 rad/s, -0.032 %
    solid = [first_frequency(scene.replace(**{"solid.elements": n, "solid.section_elements": k}), "solid")
             for n, k in ((4, 1), (8, 1), (16, 2))]
    gaps = np.array(solid) / beam - 1.0  # measured +1.445 %, +0.328 % (the shipped 8 elements), +0.050 %
    assert gaps[0] > gaps[1] > gaps[2] > 0.0 and gaps[2] < 7e-4
    order, limit = observed_order(*solid)
    assert 1.7 < order < 2.3  # measured 2.00: the quadratic hexahedra's h^2 in the frequency
    assert abs(limit / beam - 1.0) < 1e-3  # measured -0.043 %: the solid's limit is beam3d's


@pytest.mark.slow  # flexdyn compare (0.6 s of the spin-up) and a coarser solid run: 35 s on 2 shared cores
def test_twisted_plate_spin_up_peaks(tmp_path, capsys):
    sets = ["time.end=0.6", "output.plot=false"]  # the lag and flap peaks come at 0.48 s
    args = [word for key in sets for word in ("--set", key)]
    assert main(["compare", str(TWISTED), "--models", "beam3d,solid", *args, "--out", str(tmp_path)]) == 0
    assert "did not read body.reference_line, section.shape, section.width, section.height" in capsys.readouterr().out
    facts = json.loads((tmp_path / "compare.json").read_text())
    assert facts["beam3d"]["unused"] == ["solid.element", "solid.mesh"]
    entries = [facts["components"][f"tip.{c}"] for c in "uvw"]
    gaps = np.array([e["peak_gap"] for e in entries])
    scene = flexdyn.load_scene(TWISTED, sets + [f"solid.mesh='{twisted_mesh(tmp_path, (10, 2, 1))}'"])
    coarse = flexdyn.run(scene, model="solid", progress=False).probes["tip"]
    coarse = np.abs(coarse).max(axis=0) / np.array([e["beam3d_peak"] for e in entries]) - 1.0
    # measured, u v w: -3.58 %, -1.44 %, -0.71 % on 10 x 2 x 1 hexahedra; -1.74 %, -0.60 %, -0.26 % on the
    # shipped 20 x 4 x 1; and v, w -0.37 %, -0.19 % on 40 x 8 x 1 (bench_beam3d_solid.py, the whole 1.5 s):
    # the lag and flap gaps fall at orders 1.9 and 2.7 toward -0.29 % and -0.18 %, the beam's residue
    assert np.all(np.abs(gaps) < np.abs(coarse) / 2.0)
    assert abs(gaps[1]) < 0.007 and abs(gaps[2]) < 0.003 and abs(gaps[0]) < 0.02
    # (the stretch u is of the bar's rho Omega^2 L^3 / 3 E = 11.6 micrometres at 30 rad/s; after the spin-up its
    # peak gap is +2.2 % and does not fall, +2.4 % on 40 x 8 x 1: the pretwisted strip's extension-twist
    # coupling, which beam3d's section from the flat cross-section leaves out; on the untwisted plate it is -0.52 %,
    # and the coupling's axial softening alone, (E k I_p)^2 / ((GJ + E k^2 int r^4 dA) EA) with k = pi / 6 per m
    # (Rosen 1980), is 1.6 %)
