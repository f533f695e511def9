"""Example 1 (0-20 s) on the reduced solid: the compiled time loop against the Python loop, side by side.

    OMP_NUM_THREADS=1 python benchmarks/bench_reduced_compiled.py [--clamps sliding full] [--modes 4] [--elements 20]

The shipped scene (Newmark, dt 0.01 s, 2000 steps) on the 20-element hex2 mesh with ``reduced.modes``
(default 4: 18 coordinates with the sliding clamp), each clamp run on the compiled loop
(:mod:`flexdyn.solvers.blocks`) and on the Python loop (``compiled=False``).  Columns: coordinates N,
the loop, the set-up (full solid, basis, tensors; wall s), the 0-20 s time loop (wall s: summary's
wall_s - setup_s), the CPU seconds of that loop (from the first to the last call of the run's
monitor; a loaded machine inflates it less than the wall time), Newton iterations, the peak tip v and the
largest difference of the tip history between the two loops.  The load average is printed first:
the machine is shared.
"""

import argparse
import os
import platform
import time

import numpy as np

import flexdyn

SCENE = "examples/weng1992_ex1.toml"


def run(clamp, elements, modes, compiled):
    """One reduced run of the shipped scene: its result and the CPU seconds of its time loop, from the
    run's monitor (called at t = 0 and after every step, on both loops: a few ms of its own)."""
    scene = flexdyn.load_scene(SCENE, **{"solid.clamp": clamp, "solid.elements": elements, "output.plot": False,
                                         "reduced.modes": modes})
    flexdyn.run(flexdyn.load_scene(SCENE, **{"time.end": 0.05, "output.plot": False}), model="beam",
                progress=False)  # the compiled loop's functions loaded before the clock starts
    clock = []  # CPU time at each call of the monitor
    result = flexdyn.run(scene, model="reduced", progress=False, compiled=compiled,
                         monitor=lambda system, state: clock.append(time.process_time()))
    return result, clock[-1] - clock[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clamps", nargs="+", default=["sliding", "full"])
    parser.add_argument("--modes", type=int, default=4)
    parser.add_argument("--elements", type=int, default=20)
    args = parser.parse_args()
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"# {SCENE}, {args.elements} hex2 elements, reduced.modes = {args.modes}, dt 0.01 s, Newmark; "
          f"{platform.node()}, {os.cpu_count()} cores, load average {load}")
    print("| clamp | N | loop | set-up s | loop 0-20 s (wall s) | loop cpu s | Newton iterations | peak tip v (m) "
          "| max tip difference (m) | status |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for clamp in args.clamps:
        runs = {compiled: run(clamp, args.elements, args.modes, compiled) for compiled in (True, False)}
        reference = runs[False][0].probes["tip"]
        for compiled, (result, cpu) in runs.items():
            s = result.summary
            difference = np.abs(result.probes["tip"] - reference).max()
            print(f"| {clamp} | {s['dofs']} | {s['loop'].split(':')[0]} | {s['setup_s']:.2f} "
                  f"| {s['wall_s'] - s['setup_s']:.3f} | {cpu:.3f} | {s['newton_iterations']} "
                  f"| {result.probes['tip'][:, 1].min():.7f} | {difference:.1e} | {s['status']} |", flush=True)
    print(f"# load average after: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
