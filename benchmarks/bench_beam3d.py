"""The 3D beam (--model beam3d) on Example 1 (0-20 s): work against precision, and the peers' figures.

    python benchmarks/bench_beam3d.py [--repeat 1] [--quick]

Table 1's cantilever (the isotropic rectangle section of body.area and body.inertia that beam3d
builds, flexdyn.models.beam3d.BeamSection.from_scene) clamped to a base that spins up by Eq. (68),
on the trapezoidal rule with a kept tangent (the scene's integrator).  The reference is beam3d at 6
elements of degree 5 with Richardson extrapolation of dt 2 and 1 ms (second order).  Errors are the
largest difference in tip v over the output times (every 10 ms); wall times are ``summary.json``'s
``wall_s`` (set-up plus stepping), best of ``--repeat``.

The peer rows are the figures of Exudyn's geometrically exact 2D beam (4 quadratic elements) on this
machine from issue 13 (as benchmarks/bench_ex1_beam.py): Exudyn's 3D ObjectBeamGeometricallyExact
with the root's rotation prescribed did not run here (SolveDynamic stops at the first step for a
rotation drive on NodeRigidBodyRotVecLG nodes, through ObjectJointGeneric or CoordinateConstraint
offsets, with or without numerical Jacobians), so no 3D peer runs in this script.
"""

import argparse
import platform
import time

import numpy as np

import flexdyn

SCENE = "examples/weng1992_ex1.toml"
#: (error of tip v (m), wall_s, label): Exudyn's GE beam 2D, 4 quadratic elements, from issue 13 (this machine).
PEERS = [(3.3e-5, 0.58, "Exudyn GE beam 2D, 4 quadratic elements"),
         (8.9e-4, 0.26, "Exudyn GE beam 2D, issue 13 second setting")]
OUTPUT = 0.01  # s between compared outputs


def beam3d(elements, degree, dt, end=20.0):
    """``(t, tip v, wall_s, dofs, Newton iterations)`` of Example 1 on beam3d (trapezoidal rule, kept tangent)."""
    every = max(1, int(round(OUTPUT / dt)))
    scene = flexdyn.load_scene(SCENE, overrides=["output.plot=false", f"beam3d.elements={elements}",
                                                 f"beam3d.degree={degree}", f"time.step={dt}", f"time.end={end}",
                                                 f"output.every={every}"])
    r = flexdyn.run(scene, model="beam3d", progress=False)
    return r.t, r.probes["tip"][:, 1], r.summary["wall_s"], r.summary["dofs"], r.summary["newton_iterations"]


def reference(end):
    """beam3d 6 x p5, Richardson of dt 2 and 1 ms: ``(t, tip v, estimated error of the fine run)``."""
    t, coarse = beam3d(6, 5, 0.002, end)[:2]
    _, fine = beam3d(6, 5, 0.001, end)[:2]
    return t, fine + (fine - coarse) / 3.0, float(np.abs(fine - coarse).max() / 3.0)


def error(t, v, t_ref, v_ref):
    return float(np.abs(np.interp(t_ref, t, v) - v_ref).max())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="0-8 s (the peak of tip v is at 6.8 s; no peer rows)")
    args = parser.parse_args()
    end = 8.0 if args.quick else 20.0
    print(f"# {time.strftime('%Y-%m-%d')}, {platform.machine()}, Python {platform.python_version()}, "
          f"numpy {np.__version__}; Example 1, 0-{end:g} s")
    beam3d(2, 4, 0.01, 0.1)  # warm-up: imports, numba cache
    t_ref, v_ref, ref_error = reference(end)
    print(f"reference: beam3d 6 elements p5, Richardson of dt 2/1 ms, estimated error {ref_error:.1e} m; "
          f"peak |tip v| {np.abs(v_ref).max():.6f} m\n")
    ours = []
    print("| flexdyn beam3d | dt (s) | dofs | Newton its | wall_s | max tip-v error (m) |\n|---|---|---|---|---|---|")
    for elements, degree in ((2, 4), (4, 4)):
        for dt in ((0.01, 0.008, 0.004) if not args.quick else (0.008, 0.004)):
            runs = [beam3d(elements, degree, dt, end) for _ in range(args.repeat)]
            t, v, _, dofs, its = runs[0]
            wall = min(r[2] for r in runs)
            e = error(t, v, t_ref, v_ref)
            ours.append((e, wall, f"{elements} x p{degree}, dt {dt}"))
            print(f"| {elements} x p{degree} | {dt} | {dofs} | {its} | {wall:.2f} | {e:.2e} |")
    print("\n| peer run (0-20 s) | its error (m) | wall_s | fastest beam3d run at or below it | wall_s | ratio |\n"
          "|---|---|---|---|---|---|")
    for e, wall, label in (() if args.quick else PEERS):
        ok = [o for o in ours if o[0] <= e]
        if not ok:
            print(f"| {label} | {e:.2e} | {wall:.2f} | none reached it | | |")
            continue
        oe, ow, olabel = min(ok, key=lambda o: o[1])
        print(f"| {label} | {e:.2e} | {wall:.2f} | {olabel}, error {oe:.2e} | {ow:.2f} | "
              f"{wall / ow:.2f} (peer time / beam3d time) |")


if __name__ == "__main__":
    main()
