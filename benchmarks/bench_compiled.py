"""The compiled time loop against the Python loop on Example 1 (0-20 s), beam path: wall time and max tip-v error.

    python benchmarks/bench_compiled.py [--repeat 5]

Errors are measured as in bench_ex1_beam.py: the largest difference in tip v
over the output times against its reference (14 modes, Richardson
extrapolation of dt = 2.5 and 1.25 ms).  Each wall time is ``summary.json``'s
``wall_s`` (set-up plus stepping, no imports), best of ``--repeat`` after a
warm-up; both loops run in this one process, side by side.  The CPU time
(``time.process_time`` around ``flexdyn.run``) is printed too: on a shared
machine it waits less for the other processes than the wall time does.  The first table is
the shipped scene; the second the ladder of discretizations, to find the
cheapest one at or below the goal's error.
"""

import argparse
import os
import platform
import time

import numpy as np

import flexdyn
from bench_ex1_beam import SCENE, reference

GOAL = (3.3e-5, 0.06)  #: issue 14: max tip-v error (m) in at most this wall time (s)
EXUDYN = "Exudyn 1.13: 3.3e-5 m in 0.58-0.80 s (geometrically exact beam, 4 quadratic elements, dt 2.5 ms)"


#: (label, scene, overrides) of the other models and loads the compiled loop takes.
OTHERS = [("examples/hub_torque_spinup.toml: hub, PD torque", "examples/hub_torque_spinup.toml", []),
          ("Example 1 with gravity in the plane of rotation", SCENE, ["loads.gravity=[0.0,-9.81,0.0]"])]


def scene_of(path, overrides):
    return flexdyn.load_scene(path, overrides=["output.plot=false", *overrides])


def timed(overrides, compiled, repeat):
    """Best ``wall_s`` and best CPU time (s) of ``repeat`` runs, and the last run."""
    scene = scene_of(SCENE, overrides)
    walls, cpus = [], []
    for _ in range(repeat):
        cpu = time.process_time()
        r = flexdyn.run(scene, progress=False, compiled=compiled)
        cpus.append(time.process_time() - cpu)
        walls.append(r.summary["wall_s"])
    return min(walls), min(cpus), r


def ladder():
    """(label, overrides) of the discretizations tried; the trapezoidal rule unless the label says otherwise."""
    for modes, steps in ((6, (0.01, 0.005)), (7, (0.01, 0.009, 0.0085, 0.008)), (8, (0.0085, 0.008))):
        for dt in steps:
            yield f"modes {modes}, dt {dt}", [f"beam.modes={modes}", f"time.step={dt}"]
    for kind in ("hht", "generalized-alpha", "energy"):
        yield f"modes 7, dt 0.0085, {kind}", ["beam.modes=7", "time.step=0.0085", f'integrator.kind="{kind}"']


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(f"# {time.strftime('%Y-%m-%d')}, {platform.machine()}, Python {platform.python_version()}, "
          f"numpy {np.__version__}")
    for compiled in (True, False):  # warm-up: numba's cache, first-call costs
        timed(["time.end=0.1"], compiled, 1)
    print(f"load average at start: {os.getloadavg()[0]:.1f} (2 cores)")
    t_ref, v_ref, ref_error = reference()
    print(f"reference: 14 modes, Richardson of dt 2.5/1.25 ms, estimated error {ref_error:.1e} m\n")

    def error(result):
        return float(np.abs(np.interp(result.t, t_ref, v_ref) - result.probes["tip"][:, 1]).max())

    print("| examples/weng1992_ex1.toml (0-20 s) | loop | steps | Newton its | wall_s | CPU s | max tip-v error (m) |")
    print("|---|---|---|---|---|---|---|")
    walls = {}
    for compiled in (True, False):
        wall, cpu, r = timed([], compiled, args.repeat)
        walls[compiled] = wall
        print(f"| shipped scene | {'compiled' if compiled else 'python'} | {r.summary['steps']} | "
              f"{r.summary['newton_iterations']} | {wall:.3f} | {cpu:.3f} | {error(r):.2e} |")
    print(f"\nspeed-up of the compiled loop: {walls[False] / walls[True]:.1f}x\n")

    print("| setting | dofs | steps | compiled wall_s | compiled CPU s | python wall_s | max tip-v error (m) |")
    print("|---|---|---|---|---|---|---|")
    found = []
    for label, overrides in ladder():
        wall_c, cpu_c, r = timed(overrides, True, args.repeat)
        wall_p, _, _ = timed(overrides, False, max(1, args.repeat // 2))
        e = error(r)
        found.append((e, wall_c, label))
        print(f"| {label} | {r.summary['dofs']} | {r.summary['steps']} | {wall_c:.3f} | {cpu_c:.3f} | {wall_p:.3f} "
              f"| {e:.2e} |")
    print("\n| other runs on the compiled loop (0-20 s) | compiled wall_s | python wall_s | speed-up |")
    print("|---|---|---|---|")
    for label, scene, overrides in OTHERS:
        wall_c = min(flexdyn.run(scene_of(scene, overrides), progress=False).summary["wall_s"]
                     for _ in range(args.repeat))
        wall_p = min(flexdyn.run(scene_of(scene, overrides), progress=False, compiled=False).summary["wall_s"]
                     for _ in range(max(1, args.repeat // 2)))
        print(f"| {label} | {wall_c:.3f} | {wall_p:.3f} | {wall_p / wall_c:.1f}x |")
    ok = [f for f in found if f[0] <= GOAL[0]]
    print(f"\ngoal: at most {GOAL[0]:.1e} m in at most {GOAL[1]} s; {EXUDYN}")
    if ok:
        e, wall, label = min(ok, key=lambda f: f[1])
        verdict = "meets" if wall <= GOAL[1] else "misses"
        print(f"cheapest at or below {GOAL[0]:.1e} m: {label}, {e:.2e} m in {wall:.3f} s ({verdict} the time goal)")
    else:
        print(f"no setting reached {GOAL[0]:.1e} m")
    print(f"load average at the end: {os.getloadavg()[0]:.1f} (2 cores)")


if __name__ == "__main__":
    main()
