"""Example 1 (0-20 s) on the reduced solid as the user runs it, side by side with the full solid on the same mesh.

    OMP_NUM_THREADS=1 python benchmarks/bench_reduced_compiled.py [--clamps sliding full] [--modes 4] [--elements 20]
                                                                  [--no-solid]

The shipped scene (Newmark, its time step: 8 ms, 2500 steps) on the 20-element hex2 mesh, in one process, for each
clamp: the full solid (``--model solid``), and the reduced model with ``reduced.modes`` (default 4: 18
coordinates with the sliding clamp) three ways: on the compiled loop with the outputs of
:mod:`flexdyn.models.reduced.outputs` (what ``flexdyn run --model reduced`` does), on the compiled loop
with the outputs as they were taken before (the solid's ``peak_stress`` on the expanded field at every
output step, the largest displacement node by node), and on the Python loop (``compiled=False``).
Every run is the whole run as the user gets it: the history, the largest displacement and the peak
stress of the full field at every output step.  Columns: coordinates N, the run, the set-up (wall s: the
full solid, and for the reduced model the basis and tensors, built once), the 0-20 s run (wall s:
summary's wall_s - setup_s, and the CPU seconds of the same span, from the run's monitor at t = 0 to
the run's return, which on a loaded machine is the steadier figure), Newton iterations, the peak tip v, the
summary's largest von Mises stress (Pa) and its time, the largest displacement, and their differences
from the full solid's (tip v, stress) and from the reduced run's own compiled values (the old outputs
and the Python loop must give the same summary).  The load average is printed first: the machine is shared.
"""

import argparse
import contextlib
import os
import platform
import time

import numpy as np

import flexdyn
from flexdyn.models.reduced import ReducedModel

SCENE = "examples/weng1992_ex1.toml"


@contextlib.contextmanager
def outputs_before():
    """The reduced model's outputs as the run took them before :mod:`flexdyn.models.reduced.outputs`: the
    solid's ``peak_stress`` on ``Phi q`` for each output state, the largest displacement node by node."""
    saved = {name: ReducedModel.__dict__[name] for name in ("peak_stress", "largest_peak_stress",
                                                             "max_displacement_history")}
    ReducedModel.peak_stress = lambda self, q: self.solid.peak_stress(self.expand(q))
    del ReducedModel.largest_peak_stress  # run() then asks peak_stress state by state
    ReducedModel.max_displacement_history = lambda self, Q: np.array(
        [np.linalg.norm((self.fields @ q), axis=1).max() for q in np.asarray(Q)])
    try:
        yield
    finally:
        for name, member in saved.items():
            setattr(ReducedModel, name, member)


def run(scene, model, compiled=True):
    """One run: its result and the CPU seconds of the run after its set-up, from the run's first call of
    its monitor (at t = 0, after the set-up; the monitor is called after every step too, a few ms) to its
    return."""
    clock = []  # CPU time at each call of the monitor
    result = flexdyn.run(scene, model=model, progress=False, compiled=compiled,
                         monitor=lambda system, state: clock.append(time.process_time()))
    return result, time.process_time() - clock[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clamps", nargs="+", default=["sliding", "full"])
    parser.add_argument("--modes", type=int, default=4)
    parser.add_argument("--elements", type=int, default=20)
    parser.add_argument("--no-solid", action="store_true", help="leave out the full solid's run")
    args = parser.parse_args()
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    step = flexdyn.load_scene(SCENE).time.step
    print(f"# {SCENE}, {args.elements} hex2 elements, reduced.modes = {args.modes}, dt {step:g} s, Newmark; "
          f"{platform.node()}, {os.cpu_count()} cores, load average {load}")
    print("| clamp | model | N | run | set-up s | run 0-20 s (wall s) | run cpu s | Newton iterations | peak tip v (m) "
          "| vs solid | max von Mises (Pa) at t (s) | vs solid | max displacement (m) | vs reduced as run | status |")
    print("|---" * 15 + "|")
    flexdyn.run(flexdyn.load_scene(SCENE, **{"time.end": 0.05, "output.plot": False}), model="beam",
                progress=False)  # the compiled loop's functions loaded before the clock starts
    for clamp in args.clamps:
        scene = flexdyn.load_scene(SCENE, **{"solid.clamp": clamp, "solid.elements": args.elements,
                                             "output.plot": False, "reduced.modes": args.modes})
        runs = {}
        if not args.no_solid:
            runs["solid", "as run"] = run(scene, "solid")
        runs["reduced", "as run"] = run(scene, "reduced")
        with outputs_before():
            runs["reduced", "outputs before"] = run(scene, "reduced")
        runs["reduced", "python loop"] = run(scene, "reduced", compiled=False)
        solid = runs.get(("solid", "as run"), (None,))[0]
        mine = runs["reduced", "as run"][0].summary
        for (model, how), (result, cpu) in runs.items():
            s = result.summary
            tip = result.probes["tip"][:, 1].min()
            vs_tip = f"{tip / solid.probes['tip'][:, 1].min() - 1:+.2e}" if solid else "-"
            vs_stress = f"{s['max_von_mises'] / solid.summary['max_von_mises'] - 1:+.2e}" if solid else "-"
            same = (max(abs(s[k] / mine[k] - 1) for k in ("max_displacement", "max_von_mises"))
                    if model == "reduced" else None)
            print(f"| {clamp} | {model} | {s['dofs']} | {s['loop'].split(':')[0]}, {how} | {s['setup_s']:.2f} "
                  f"| {s['wall_s'] - s['setup_s']:.3f} | {cpu:.3f} | {s['newton_iterations']} | {tip:.7f} | {vs_tip} "
                  f"| {s['max_von_mises']:.7e} at {s['max_von_mises_at']['t']:g} | {vs_stress} "
                  f"| {s['max_displacement']:.7f} | {'-' if same is None else f'{same:.1e}'} | {s['status']} |",
                  flush=True)
    print(f"# load average after: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
