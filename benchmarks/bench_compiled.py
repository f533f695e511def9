"""The compiled time loop against the Python loop on Example 1 (0-20 s), beam path: wall and CPU time, max tip-v error.

    python benchmarks/bench_compiled.py [--repeat 7]

Errors are measured as in bench_ex1_beam.py: the largest difference in tip v
over the output times against its reference (14 modes, Richardson
extrapolation of dt = 2.5 and 1.25 ms).  Each error is split into its two parts,
each found with the other converged: the mode truncation (N modes, Richardson
of dt = 2.5 and 1.25 ms) and the time step's (14 modes at the step).  Each time
is the median of ``--repeat`` runs after a warm-up: the wall time is
``summary.json``'s ``wall_s`` (set-up plus stepping, no imports), the CPU time
``time.process_time`` around ``flexdyn.run``; both loops run in this one
process, side by side, and the load average is printed with each table.
"""

import argparse
import os
import platform
import statistics
import time

import numpy as np

import flexdyn
from bench_ex1_beam import SCENE, reference, simulate

GOAL = (3.3e-5, 0.06)  #: issue 14: max tip-v error (m) in at most this wall time (s)
EXUDYN = "Exudyn 1.13: 3.3e-5 m in 0.58-0.80 s (geometrically exact beam, 4 quadratic elements, dt 2.5 ms)"
TRAPEZOIDAL = "newmark"  #: beta 1/4, gamma 1/2: the trapezoidal rule


#: (label, scene, overrides) of the other models and loads the compiled loop takes.
OTHERS = [("examples/hub_torque_spinup.toml: hub, PD torque", "examples/hub_torque_spinup.toml", []),
          *((f"Example 1 with gravity in the plane of rotation, tangent {tangent}", SCENE,
             ["loads.gravity=[0.0,-9.81,0.0]", f'integrator.tangent="{tangent}"']) for tangent in ("fresh", "kept"))]


def scene_of(path, overrides):
    return flexdyn.load_scene(path, overrides=["output.plot=false", *overrides])


def timed(path, overrides, compiled, repeat):
    """Median ``wall_s`` and median CPU time (s) of ``repeat`` runs, and the last run."""
    scene = scene_of(path, overrides)
    walls, cpus = [], []
    for _ in range(repeat):
        cpu = time.process_time()
        r = flexdyn.run(scene, progress=False, compiled=compiled)
        cpus.append(time.process_time() - cpu)
        walls.append(r.summary["wall_s"])
    return statistics.median(walls), statistics.median(cpus), r


def load():
    return f"load average {os.getloadavg()[0]:.1f} (2 cores)"


def setting(modes, dt, kind=TRAPEZOIDAL, tangent="fresh"):
    return [f"beam.modes={modes}", f"time.step={dt}", f'integrator.kind="{kind}"', f'integrator.tangent="{tangent}"']


def truncation(modes, v_ref):
    """The mode-truncation part of the error: ``modes`` modes with the time step converged (Richardson, Newton
    to round-off)."""
    coarse = simulate([f"beam.modes={modes}", "time.step=0.0025"])
    fine = simulate([f"beam.modes={modes}", "time.step=0.00125"])
    v2 = fine.probes["tip"][::2, 1]
    return float(np.abs(v2 + (v2 - coarse.probes["tip"][:, 1]) / 3.0 - v_ref).max())


def ladder():
    """(modes, dt, integrator, tangent) of the settings tried."""
    for modes, steps in ((7, (0.01, 0.0085, 0.008, 0.0075)), (8, (0.01, 0.0085, 0.008))):
        for dt in steps:
            for tangent in ("fresh", "kept"):
                yield modes, dt, TRAPEZOIDAL, tangent
    for kind in ("hht", "generalized-alpha", "energy"):
        yield 7, 0.008, kind, "kept"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    print(f"# {time.strftime('%Y-%m-%d %H:%M')}, {platform.machine()}, Python {platform.python_version()}, "
          f"numpy {np.__version__}; medians of {args.repeat} runs")
    for compiled in (True, False):  # warm-up: numba's cache, first-call costs
        timed(SCENE, ["time.end=0.1"], compiled, 1)
    t_ref, v_ref, ref_error = reference()
    print(f"reference: 14 modes, Richardson of dt 2.5/1.25 ms, estimated error {ref_error:.1e} m\n")

    def error(result):
        return float(np.abs(np.interp(result.t, t_ref, v_ref) - result.probes["tip"][:, 1]).max())

    print(f"{load()}\n")
    print("| examples/weng1992_ex1.toml (0-20 s) | loop | steps | Newton its | factorizations | wall_s | CPU s "
          "| max tip-v error (m) |")
    print("|---|---|---|---|---|---|---|---|")
    for compiled in (True, False):
        wall, cpu, r = timed(SCENE, [], compiled, args.repeat)
        s = r.summary
        print(f"| shipped scene | {'compiled' if compiled else 'python'} | {s['steps']} | {s['newton_iterations']} | "
              f"{s['factorizations']} | {wall:.3f} | {cpu:.3f} | {error(r):.2e} |")

    print(f"\nThe error's parts, each with the other converged ({load()}):\n")
    print("| modes | mode truncation (m), dt converged |\n|---|---|")
    for modes in (6, 7, 8, 9):
        print(f"| {modes} | {truncation(modes, v_ref):.2e} |")
    print("\n| integrator | dt (s) | time-step part (m), 14 modes |\n|---|---|---|")
    for kind in (TRAPEZOIDAL, "generalized-alpha", "hht", "energy"):
        for dt in (0.01, 0.0085, 0.008, 0.0075):
            print(f"| {kind} | {dt} | {error(simulate(setting(14, dt, kind))):.2e} |")

    print(f"\nThe ladder ({load()} at its start):\n")
    print("| modes | dt (s) | integrator | tangent | steps | Newton its | factorizations | compiled wall_s "
          "| compiled CPU s | python wall_s | python CPU s | max tip-v error (m) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    found = []
    for modes, dt, kind, tangent in ladder():
        overrides = setting(modes, dt, kind, tangent)
        wall_c, cpu_c, r = timed(SCENE, overrides, True, args.repeat)
        wall_p, cpu_p, _ = timed(SCENE, overrides, False, max(1, args.repeat // 2))
        e, s = error(r), r.summary
        found.append((e, wall_c, cpu_c, f"{modes} modes, dt {dt}, {kind}, tangent {tangent}"))
        print(f"| {modes} | {dt} | {kind} | {tangent} | {s['steps']} | {s['newton_iterations']} | "
              f"{s['factorizations']} | {wall_c:.3f} | {cpu_c:.3f} | {wall_p:.3f} | {cpu_p:.3f} | {e:.2e} |")
    print(f"\n{load()} at the ladder's end")
    print("\n| other runs on the compiled loop (0-20 s) | Newton its | factorizations | step halvings "
          "| compiled wall_s | compiled CPU s | python wall_s | python CPU s |")
    print("|---|---|---|---|---|---|---|---|")
    for label, path, overrides in OTHERS:
        wall_c, cpu_c, r = timed(path, overrides, True, args.repeat)
        wall_p, cpu_p, _ = timed(path, overrides, False, max(1, args.repeat // 2))
        s = r.summary
        print(f"| {label} | {s['newton_iterations']} | {s['factorizations']} | {s['step_reductions']} | "
              f"{wall_c:.3f} | {cpu_c:.3f} | {wall_p:.3f} | {cpu_p:.3f} |")
    ok = [f for f in found if f[0] <= GOAL[0]]
    print(f"\ngoal: at most {GOAL[0]:.1e} m in at most {GOAL[1]} s; {EXUDYN}")
    if ok:
        e, wall, cpu, label = min(ok, key=lambda f: f[1])
        verdict = "meets" if wall <= GOAL[1] else "misses"
        print(f"fastest at or below {GOAL[0]:.1e} m: {label}, {e:.2e} m in {wall:.3f} s wall, {cpu:.3f} s CPU "
              f"({verdict} the time goal)")
    else:
        print(f"no setting reached {GOAL[0]:.1e} m")
    print(f"{load()} at the end")


if __name__ == "__main__":
    main()
