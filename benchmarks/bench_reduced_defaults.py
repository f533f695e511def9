"""The reduced solid's defaults on a user's first scenes: reduced against the full solid, side by side.

    python benchmarks/bench_reduced_defaults.py [--scenes NAME ...]

For each blade scene (the shipped Example 1 over 0-8 s at dt 0.02 s, the yawing blade, the twisted
blade, and ``benchmarks/scenes/steel_blade_gravity.toml``, a steel blade a new user wrote, spun up
with gravity along the axis) the full solid runs once, then the reduced model with every
``[reduced]`` key at its default (the modes chosen by ``reduced.tolerance``, the basis at the
scene's own speed) and with the former defaults (4 modes about rest: ``reduced.modes = 4``,
``reduced.speed = 0``).  Columns: the reduced coordinates (modes), the wall time of the whole run
(set-up included; the basis is built in the run, no saved file), the largest error of each tip
component over the run relative to that component's peak on the full solid (u, v, w: radial,
in-plane, flap; a component whose peak is below 1 % of the largest is not counted in ``max``),
the run's estimate (``summary.json`` ``reduction.estimate``: ``error``, the larger of its
a-posteriori ``residual`` and its a-priori ``dynamic`` part over ``DYNAMIC_SHARE``) and whether the
run warned.  BLAS runs on one thread (unless the environment says otherwise).
"""

import argparse
import os
import platform
import time

for _name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):  # one thread each side: on a
    os.environ.setdefault(_name, "1")  # shared machine the BLAS threads of a 30-coordinate tensor contend

import numpy as np

import flexdyn

SCENES = {
    "weng1992_ex1": ("examples/weng1992_ex1.toml", ["time.end=8.0", "time.step=0.02"]),
    "yawing_blade": ("examples/yawing_blade.toml", []),
    "twisted_blade": ("examples/twisted_blade.toml", []),
    "steel_blade_gravity": ("benchmarks/scenes/steel_blade_gravity.toml", []),
}
FORMER = ["reduced.modes=4", "reduced.speed=0.0"]  #: the defaults before issue 23


def run(path, model, overrides):
    scene = flexdyn.load_scene(path, overrides=["output.plot=false", *overrides])
    start = time.perf_counter()
    result = flexdyn.run(scene, model=model, progress=False)
    return result, time.perf_counter() - start


def errors(reduced, full):
    """Largest error of each tip component relative to its peak on the full solid, and their max."""
    a, b = full.probes["tip"], reduced.probes["tip"]
    peaks = np.abs(a).max(axis=0)
    e = np.abs(b - a).max(axis=0) / np.where(peaks > 0, peaks, 1.0)
    return e, float(e[peaks >= 0.01 * peaks.max()].max())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", nargs="+", default=list(SCENES), choices=list(SCENES))
    args = parser.parse_args()
    print(f"# {platform.node()}, {platform.processor() or platform.machine()}")
    print("| scene | model | coordinates (modes) | wall s | error u | error v | error w | max | estimate | "
          "residual | a priori | warned | loop |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in args.scenes:
        path, overrides = SCENES[name]
        full, wall = run(path, "solid", overrides)
        print(f"| {name} | solid | {full.summary['dofs']} | {wall:.2f} | | | | | | | | | "
              f"{full.summary['loop'][:30]} |", flush=True)
        for label, extra in (("reduced, defaults", []), ("reduced, 4 modes at rest", FORMER)):
            reduced, wall = run(path, "reduced", overrides + extra)
            e, top = errors(reduced, full)
            r = reduced.summary["reduction"]
            estimate = r["estimate"]
            warned = any("may be off" in w for w in reduced.summary["warnings"])
            print(f"| {name} | {label} | {r['coordinates']} ({r['modes']}) | {wall:.2f} | {e[0]:.2e} | {e[1]:.2e} "
                  f"| {e[2]:.2e} | {top:.2e} | {estimate['error']:.2e} | {estimate['residual']:.2e} | "
                  f"{estimate['dynamic']:.2e} | "
                  f"{'yes' if warned else 'no'} | {reduced.summary['loop'][:30]} |", flush=True)


if __name__ == "__main__":
    main()
