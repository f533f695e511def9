"""Time a Campbell sweep (flexdyn.modes) on the beam and on solid meshes of growing size.

    PYTHONPATH=. python benchmarks/bench_campbell.py [--speeds 50] [--solid 20x1,40x2,80x3] [--count 6]

Beam: Example 3 (8 assumed modes per field), speeds 0 to 1.5 x 3.238 rad/s.  Solid: Example 1's
cantilever (square section, sliding clamp) with solid.elements x solid.section_elements hex2
elements, speeds 0 to 6 rad/s (no critical speed: only the sweep is timed).  Prints one row per
case: speeds, dofs, the model set-up (once per sweep), time per speed in the static Newton and in
the eigen solves (K factorization, stiffness indicator, gyroscopic eigenvalues), the brentq search
for the critical speed (when there is one), total per speed (sweep total / speeds) and the total.
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import scipy.optimize  # noqa: E402,F401  (imported here so that its import time is not timed)

import flexdyn  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def row(name, result, wall):
    n, t = result.omegas.size, result.timings
    wc = result.critical["critical_omega"]
    print(f"{name:<22} {n:>6} {result.dofs:>7} {t['setup_s']:>8.3f} {t['static_s'] / n:>10.4f} "
          f"{t['eigen_s'] / n:>10.4f} {t['critical_s']:>10.3f} {wall / n:>10.4f} {wall:>9.2f}  "
          f"{'-' if wc is None else f'{wc:.7f}'}", flush=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=50)
    parser.add_argument("--count", type=int, default=6)
    parser.add_argument("--solid", default="20x1,40x2,80x3",
                        help="comma-separated ELEMENTSxSECTION_ELEMENTS solid meshes ('' for none)")
    args = parser.parse_args(argv)
    print(f"{'case':<22} {'speeds':>6} {'dofs':>7} {'setup s':>8} {'static/sp':>10} {'eigen/sp':>10} "
          f"{'brentq s':>10} {'total/sp':>10} {'sweep s':>9}  critical rad/s")
    ex3 = flexdyn.load_scene(EXAMPLES / "weng1992_ex3.toml")
    start = time.perf_counter()
    r = flexdyn.modes(ex3, "beam", f"0:{1.5 * 3.238}:{args.speeds}", count=args.count)
    row("beam ex3 (8 modes)", r, time.perf_counter() - start)
    ex1 = flexdyn.load_scene(EXAMPLES / "weng1992_ex1.toml")
    for size in filter(None, args.solid.split(",")):
        ne, se = (int(k) for k in size.split("x"))
        scene = ex1.replace(**{"solid.elements": ne, "solid.section_elements": se, "solid.clamp": "sliding"})
        start = time.perf_counter()
        r = flexdyn.modes(scene, "solid", f"0:6:{args.speeds}", count=args.count)
        row(f"solid ex1 {ne}x{se}", r, time.perf_counter() - start)


if __name__ == "__main__":
    main()
