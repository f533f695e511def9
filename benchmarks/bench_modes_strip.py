"""A Campbell sweep of a thin strip whose modes nearly cross, with and without a swept tip (issue 20).

    PYTHONPATH=. python benchmarks/bench_modes_strip.py [--sweep-deg 30] [--omega 0:78.54:4] [--count 12]
        [--elements 50x13x1] [--attempts 1e-12:1:40]

An aluminium strip 1 m long, 28 mm wide in the plane of rotation and 1.5 mm thick (hex2, 50 x 13 x 1
elements: 24,300 unknowns), clamped at the root on the axis; with ``--sweep-deg`` its outer 40 %
turns that many degrees in the plane of rotation.  Its second flap and first lag modes nearly cross
in the sweep (149.6 and 154.5 rad/s at 78.54 rad/s).  On 3107703 (ARPACK at tolerance 1e-12, no cap
on its restarts) the sweep of the swept strip did not leave the eigen solve of its first speed in
ten minutes.  ``--attempts TOL:NCV_FACTOR:RESTARTS,...`` replaces ``ATTEMPTS["quadratic"]``
(``1e-12:1:40``: the old tolerance, capped; on 25x13x1 elements it fails at 78.54 rad/s).  Each speed's steady-state and eigen seconds go to stderr
as it finishes; then the sweep's wall and CPU seconds, and one row per speed: its frequencies (rad/s)
and any fallback taken.
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

import flexdyn  # noqa: E402
from flexdyn.models.solid.mesh import hex_grid, save_gmsh  # noqa: E402
from flexdyn.solvers import eigen  # noqa: E402

SCENE = """title = "aluminium strip, 1 m x 28 mm x 1.5 mm, tip swept {deg:g} deg"
[material]
density = 2700.0
young = 7.0e10
poisson = 0.33
[supports]
root = "clamped"
tip = "free"
[solid]
mesh = "{mesh}"
element = "hex2"
[motion]
kind = "constant"
omega = 52.36
[probes.tip]
point = [{tip[0]!r}, {tip[1]!r}, 0.0]
"""


def strip(sweep_deg, elements, length=1.0, chord=0.028, thickness=0.0015, start=0.6):
    """The strip's hexahedra (boundaries ``root``, ``tip``) and its tip's centre; the centreline turns
    linearly from 0 at ``start * length`` to ``sweep_deg`` at the tip."""
    s = np.linspace(0.0, length, elements[0] + 1)
    phi = np.radians(sweep_deg) * np.clip((s - start * length) / ((1 - start) * length), 0, 1)
    ds = np.diff(s)
    cx = np.r_[0.0, np.cumsum(ds * 0.5 * (np.cos(phi[1:]) + np.cos(phi[:-1])))]
    cy = np.r_[0.0, np.cumsum(ds * 0.5 * (np.sin(phi[1:]) + np.sin(phi[:-1])))]
    y = np.linspace(-chord / 2, chord / 2, elements[1] + 1)
    z = np.linspace(-thickness / 2, thickness / 2, elements[2] + 1)
    points = np.zeros((s.size, y.size, z.size, 3))
    points[..., 0] = (cx[:, None] - np.sin(phi)[:, None] * y[None, :])[:, :, None]
    points[..., 1] = (cy[:, None] + np.cos(phi)[:, None] * y[None, :])[:, :, None]
    points[..., 2] = z[None, None, :]
    normal, tol = np.array([np.cos(phi[-1]), np.sin(phi[-1])]), 1e-9 * length
    mesh = hex_grid(points).with_boundaries({
        "root": lambda p: np.abs(p[0]) < tol,
        "tip": lambda p: np.abs((p[0] - cx[-1]) * normal[0] + (p[1] - cy[-1]) * normal[1]) < tol})
    return mesh, (float(cx[-1]), float(cy[-1]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweep-deg", type=float, default=30.0)
    parser.add_argument("--omega", default="0:78.54:4")
    parser.add_argument("--count", type=int, default=12)
    parser.add_argument("--elements", default="50x13x1")
    parser.add_argument("--attempts", help="TOL:NCV_FACTOR:RESTARTS,... for ATTEMPTS['quadratic']")
    args = parser.parse_args(argv)
    if args.attempts:
        eigen.ATTEMPTS["quadratic"] = tuple((float(a), float(b), int(c)) for a, b, c in
                                            (part.split(":") for part in args.attempts.split(",")))
    elements = tuple(int(n) for n in args.elements.split("x"))
    with tempfile.TemporaryDirectory() as folder:
        mesh, tip = strip(args.sweep_deg, elements)
        save_gmsh(mesh, Path(folder) / "strip.msh", volume="strip")
        path = Path(folder) / "strip.toml"
        path.write_text(SCENE.format(deg=args.sweep_deg, mesh="strip.msh", tip=tip))
        scene = flexdyn.load_scene(path, needs_time=False)
        print(f"attempts {eigen.ATTEMPTS['quadratic']}, sweep {args.sweep_deg:g} deg, {args.elements} hex2")
        wall, cpu = time.perf_counter(), time.process_time()
        try:
            result = flexdyn.modes(scene, model="solid", omegas=args.omega, count=args.count, progress=True)
        except flexdyn.SolverError as exc:
            print(f"failed after {time.perf_counter() - wall:.1f} s wall, {time.process_time() - cpu:.1f} s CPU: {exc}")
            return
        notes = {f["omega"]: f["note"] for f in result.critical["eigen_fallbacks"]}
        print(f"{result.dofs} dofs; {time.perf_counter() - wall:.1f} s wall, {time.process_time() - cpu:.1f} s CPU "
              f"(eigen {result.timings['eigen_s']:.1f} s, steady states {result.timings['static_s']:.1f} s)")
        print(f"{'omega':>8}  frequencies (rad/s)  [fallback]")
        for w, row in zip(result.omegas, result.frequencies):
            print(f"{w:>8g}  " + " ".join(f"{x:.6g}" for x in row) + (f"  [{notes[w]}]" if w in notes else ""))


if __name__ == "__main__":
    main()
