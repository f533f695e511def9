"""The NREL 5MW blade's spin-up (examples/nrel5mw_blade.toml) against its discretization: the shipped one's choice.

    python benchmarks/nrel5mw_spinup_convergence.py [--meshes 4x5,6x5q8,...] [--finest 24x6] [--python-finest]
                                                    [--steps 0.05,0.025,...]

For each ``elements x degree`` (``ExP``, or ``ExPqN`` with ``N`` Gauss points per element, default ``P``) of
``[beam3d]`` (the scene's time step, motion and gravity unchanged):
the peak |tip v| (lag, in the plane of rotation) and |tip w| (flap) over 0-20 s, the first flap and the first
lag frequency at the rated 12.1 rpm (``flexdyn.modes``, the kinds by the modes' kinetic energy), the stepping
time (``wall_s - setup_s``) and the loop.  The last columns are the largest relative difference from the
finest mesh of the peaks and of the two frequencies; the shipped discretization is the coarsest whose
peaks and frequencies are within ``--tolerance`` (default 1e-3) of the finest's.  ``--python-finest`` steps
the finest on the Python loop (LAPACK's LU: faster than the compiled loop's at a thousand unknowns).
``--steps``: then the scene's mesh at those time steps, the peaks' relative difference from the smallest
step's.
"""

import argparse
import time

import numpy as np

import flexdyn

SCENE = "examples/nrel5mw_blade.toml"
MESHES = ("3x5,4x4,4x5,4x6,6x4,6x5,6x6,8x4,8x5,8x6,12x5,12x6,16x6,"
          "3x5q10,3x6q12,4x5q8,4x5q10,5x5q10,4x6q10,4x6q12,5x6q12,6x4q8,6x5q8,6x5q10,8x4q8,8x5q10")


def parse(mesh):
    """``(elements, degree, points)`` of ``ExP`` or ``ExPqN`` (points 0: the default, ``P``)."""
    mesh, _, points = mesh.partition("q")
    elements, degree = (int(x) for x in mesh.split("x"))
    return elements, degree, int(points or 0)


def label(elements, degree, points):
    return f"{elements} x p{degree}" + (f", {points} points" if points else "")


def run(elements, degree, points=0, compiled=True, overrides=()):
    """``(peak |tip v|, peak |tip w|, first flap Hz, first lag Hz, stepping s, dofs, loop)`` of one mesh."""
    mesh = [f"beam3d.elements={elements}", f"beam3d.degree={degree}", "output.plot=false",
            *([f"beam3d.quadrature={points}"] if points else [])]
    scene = flexdyn.load_scene(SCENE, overrides=[*mesh, *overrides])
    r = flexdyn.run(scene, model="beam3d", progress=False, compiled=compiled)
    s = r.summary
    assert s["status"] == "ok", s["message"]
    peak = np.abs(r.probes["tip"]).max(axis=0)
    sweep = flexdyn.modes(flexdyn.load_scene(SCENE, overrides=mesh, needs_time=False), model="beam3d",
                          omegas=[scene.motion.omega], count=6, plot=False, progress=False)
    kinds, hz = list(sweep.kinds[0]), sweep.frequencies[0] / (2 * np.pi)
    return (peak[1], peak[2], hz[kinds.index("flap")], hz[kinds.index("lag")], s["wall_s"] - s["setup_s"],
            s["dofs"], s["loop"].split(":")[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", default=MESHES)
    parser.add_argument("--finest", default="24x6")
    parser.add_argument("--python-finest", action="store_true")
    parser.add_argument("--tolerance", type=float, default=1e-3)
    parser.add_argument("--steps", help="time steps (s) of the scene's mesh, comma-separated, instead of the meshes")
    args = parser.parse_args()
    if args.steps:
        return time_steps([float(h) for h in args.steps.split(",")])
    meshes = [parse(m) for m in args.meshes.split(",")]
    finest = parse(args.finest)
    print(f"# {time.strftime('%Y-%m-%d %H:%M')}; {SCENE}, 0-20 s; the finest mesh {label(*finest)}")
    reference = run(*finest, compiled=not args.python_finest)
    print(f"finest: peak |tip v| {reference[0]:.6f} m, |tip w| {reference[1]:.6f} m, flap {reference[2]:.6f} Hz, "
          f"lag {reference[3]:.6f} Hz, {reference[5]} dofs, {reference[4]:.2f} s of stepping ({reference[6]})\n")
    print("| elements x degree | dofs | peak tip v (m) | peak tip w (m) | flap (Hz) | lag (Hz) | stepping s | loop | "
          "peaks' rel. diff. | frequencies' rel. diff. |\n|---|---|---|---|---|---|---|---|---|---|")
    chosen = None
    for mesh in meshes:
        v, w, flap, lag, stepping, dofs, loop = run(*mesh)
        peaks = max(abs(v / reference[0] - 1), abs(w / reference[1] - 1))
        frequencies = max(abs(flap / reference[2] - 1), abs(lag / reference[3] - 1))
        print(f"| {label(*mesh)} | {dofs} | {v:.6f} | {w:.6f} | {flap:.6f} | {lag:.6f} | {stepping:.3f} | "
              f"{loop} | {peaks:.1e} | {frequencies:.1e} |", flush=True)
        if max(peaks, frequencies) <= args.tolerance and (chosen is None or dofs < chosen[1]):
            chosen = (label(*mesh), dofs)
    print(f"\nthe coarsest within {args.tolerance:g} of the finest on the peaks and the frequencies: "
          f"{chosen[0] + f' ({chosen[1]} dofs)' if chosen else 'none'}")



def time_steps(steps):
    """The scene's own mesh at the time steps ``steps`` (s): the peaks, and their difference from the last's."""
    scene = flexdyn.load_scene(SCENE)
    mesh = (scene.beam3d.elements, scene.beam3d.degree, scene.beam3d.quadrature or 0)
    print(f"# {time.strftime('%Y-%m-%d %H:%M')}; {SCENE}, 0-20 s, {label(*mesh)}, {scene.integrator.kind}\n\n"
          "| time step (s) | peak tip v (m) | peak tip w (m) | stepping s | rel. diff. v, w from the smallest step |\n"
          "|---|---|---|---|---|")
    rows = [(h, run(*mesh, overrides=[f"time.step={h}"])) for h in steps]
    last = rows[-1][1]
    for h, (v, w, _, _, stepping, _, _) in rows:
        print(f"| {h:g} | {v:.6f} | {w:.6f} | {stepping:.3f} | {v / last[0] - 1:+.1e}, {w / last[1] - 1:+.1e} |")


if __name__ == "__main__":
    main()
