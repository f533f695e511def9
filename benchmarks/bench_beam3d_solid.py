"""The 3D beam against the solid on one scene, as both refine: peak gaps, frequency gaps and times.

    PYTHONPATH=. python benchmarks/bench_beam3d_solid.py [--levels 2] [--scene twisted|yawing]

For each scene (``flexdyn compare SCENE --models beam3d,solid``: the beam3d path the reference) and each
refinement level, both paths refine together:

* ``examples/twisted_blade.toml``: an aluminium plate 1 m x 0.1 m x 0.01 m twisted 0 -> 30 degrees, spun up
  to 30 rad/s; the solid on the twisted plate meshed by ``meshes/make_meshes.py`` (``twisted_plate``:
  20 x 4 x 1 hexahedra, the shipped mesh, then 40 x 8 x 1), beam3d on its ``[section]`` (the rectangle,
  sectionproperties) and its twisted reference line, 4 then 8 elements of degree 4;
* ``examples/yawing_blade.toml``: a 20 mm square steel blade spinning at 5 rad/s while its rotor yaws; the
  solid on 8 then 16 x 2 x 2 quadratic hexahedra (generated), beam3d on 4 then 8 elements.

Columns: the peak gaps of the tip's u, v, w (``compare.json``'s ``peak_gap``: solid against beam3d), the gap
of the free vibration's frequency in flap (``tip.w``'s ``frequency_gap``, after the spin-up), the first
frequency at rest of each path (``flexdyn modes --omega 0:0:1``) and its gap, and each run's ``wall_s``.
The independent number for the frequencies is the Euler-Bernoulli cantilever ``1.8751^2 sqrt(EI / (rho A
L^4))``: for the square section exact in both directions; for the twisted plate that of the untwisted
plate's flap (its twist couples flap and lag and raises it).

Measured (2 shared cores): on the twisted plate the lag and flap peak gaps fall from -0.60 %, -0.26 % to
-0.37 %, -0.19 % and the first frequency's from +1.15 % to +0.89 %; the stretch u's gap does not fall
(+2.2 %, +2.4 %): the pretwisted strip's extension-twist coupling, absent from beam3d's section of the flat
rectangle (-0.52 % on the same plate untwisted).  On the yawing blade every gap falls about 6-fold.
"""

import argparse
import importlib.util
import math
import tempfile
import time
from pathlib import Path

import flexdyn
from flexdyn.models.solid.mesh import save_gmsh

ROOT = Path(__file__).resolve().parents[1]
BETA1 = 1.8751040687  # the cantilever's first root of cos b cosh b = -1


def twisted_mesh(folder, elements):
    """The twisted plate of meshes/make_meshes.py on ``elements`` (span, chord, thickness) hexahedra: its path."""
    spec = importlib.util.spec_from_file_location("make_meshes", ROOT / "meshes" / "make_meshes.py")
    make = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make)
    path = Path(folder) / f"twisted_plate_{'x'.join(map(str, elements))}.msh"
    save_gmsh(make.twisted_plate(elements=elements), str(path), volume="plate")
    return path


def levels(name, folder):
    """``[(label, overrides)]``: both paths refined together."""
    if name == "twisted":
        return [(f"{n[0]}x{n[1]}x{n[2]} hex2, beam3d {e}x4", {"solid.mesh": str(twisted_mesh(folder, n)),
                                                             "beam3d.elements": e})
                for n, e in (((20, 4, 1), 4), ((40, 8, 1), 8))]
    return [("8 hex2, beam3d 4x4", {}),
            ("16x2x2 hex2, beam3d 8x4", {"solid.elements": 16, "solid.section_elements": 2, "beam3d.elements": 8})]


def euler_bernoulli(name):
    """The first cantilever frequency (rad/s) of the scene's section, untwisted."""
    if name == "twisted":
        E, rho, b, h, L = 7.0e10, 2700.0, 0.1, 0.01, 1.0
        return BETA1 ** 2 * math.sqrt(E * b * h ** 3 / 12.0 / (rho * b * h * L ** 4))
    E, rho, A, I, L = 2.0e11, 7800.0, 4.0e-4, 4.0e-4 ** 2 / 12.0, 1.0
    return BETA1 ** 2 * math.sqrt(E * I / (rho * A * L ** 4))


def row(name, label, scene):
    started = time.perf_counter()
    result = flexdyn.compare(scene, models=("beam3d", "solid"))
    compare_s = time.perf_counter() - started
    s = result.summary
    gaps = [s["components"][f"tip.{c}"]["peak_gap"] for c in "uvw"]
    flap = s["components"]["tip.w"]["frequency_gap"]
    first = {}
    for model in ("beam3d", "solid"):
        started = time.perf_counter()
        first[model] = (float(flexdyn.modes(scene, model, omegas=[0.0], count=2, plot=False).frequencies[0, 0]),
                        time.perf_counter() - started)
    gap = first["solid"][0] / first["beam3d"][0] - 1.0
    return (f"| {name} | {label} | {s['beam3d']['dofs']}, {s['solid']['dofs']} | "
            + " | ".join(f"{g:+.3%}" for g in gaps)
            + f" | {'-' if flap is None else format(flap, '+.3%')} | {first['beam3d'][0]:.5g}, {first['solid'][0]:.5g}"
              f" | {gap:+.3%} | {s['beam3d']['wall_s']:.3g}, {s['solid']['wall_s']:.3g} ({compare_s:.3g})"
              f" | {first['beam3d'][1]:.3g}, {first['solid'][1]:.3g} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", choices=("twisted", "yawing"), action="append")
    parser.add_argument("--levels", type=int, default=2, help="refinement levels per scene (1 or 2)")
    args = parser.parse_args()
    print("| scene | refinement | dofs beam3d, solid | peak gap u | v | w | flap frequency gap (spinning) "
          "| first frequency at rest beam3d, solid (rad/s) | gap | run wall_s beam3d, solid (compare) "
          "| modes s beam3d, solid |")
    print("|" + "---|" * 11)
    with tempfile.TemporaryDirectory() as folder:
        for name in args.scene or ("twisted", "yawing"):
            base = flexdyn.load_scene(ROOT / "examples" / f"{name}_blade.toml", ["output.plot=false"])
            for label, overrides in levels(name, folder)[:args.levels]:
                print(row(name, label, base.replace(**overrides)), flush=True)
            print(f"| {name} | Euler-Bernoulli, untwisted | | | | | | {euler_bernoulli(name):.5g} | | | |", flush=True)


if __name__ == "__main__":
    main()
