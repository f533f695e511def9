"""The reduced solid against the full solid on real manoeuvres: error against the number of coordinates.

    python benchmarks/bench_reduced_accuracy.py [--modes 2 3 4 6 8] [--scenes yawing_blade satellite_slew]

A precession (``examples/yawing_blade.toml``: a steel blade spun up to 5 rad/s while the rotor yaws at
0.5 rad/s, 0-3.5 s) and a slew (``examples/satellite_slew.toml``: a 5 m aluminium boom slewed by 0.6 rad
in 5 s and left to ring, 0-12 s), each on its shipped mesh and step.  The full solid runs once; the
reduced model with the basis at the scene's speed (the default ``reduced.speed``: 5 rad/s, and the
slew's peak rate 0.24 rad/s) for each ``reduced.modes``.  Columns: modes, coordinates N, the largest
error of each tip component (u, v, w body frame) over the run relative to that component's peak on the
full solid, their max over the components whose peak is at least 1 % of the largest, the run's error
estimate (``reduction.estimate.error``) and the wall time of the whole run (set-up included).  BLAS
on one thread.
"""

import argparse
import os
import platform
import time

for _name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import numpy as np  # noqa: E402

import flexdyn  # noqa: E402

SCENES = {"yawing_blade": "examples/yawing_blade.toml", "satellite_slew": "examples/satellite_slew.toml"}


def run(path, model, overrides=()):
    scene = flexdyn.load_scene(path, overrides=["output.plot=false", *overrides])
    start = time.perf_counter()
    result = flexdyn.run(scene, model=model, progress=False)
    return result, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", nargs="+", type=int, default=[2, 3, 4, 6, 8])
    parser.add_argument("--scenes", nargs="+", default=list(SCENES), choices=list(SCENES))
    args = parser.parse_args()
    print(f"# {platform.node()}, {platform.processor() or platform.machine()}")
    for name in args.scenes:
        full, wall = run(SCENES[name], "solid")
        a = full.probes["tip"]
        peaks = np.abs(a).max(axis=0)
        counted = peaks >= 0.01 * peaks.max()
        print(f"\n## {name}: full solid {full.summary['dofs']} unknowns, {wall:.2f} s wall, tip peaks (u, v, w) "
              f"{', '.join(f'{p:.3e}' for p in peaks)} m")
        print("| modes | N | speed rad/s | error u | error v | error w | max | estimate | wall s |")
        print("|---|---|---|---|---|---|---|---|---|")
        for modes in args.modes:
            reduced, wall = run(SCENES[name], "reduced", [f"reduced.modes={modes}"])
            e = np.abs(reduced.probes["tip"] - a).max(axis=0) / peaks
            r = reduced.summary["reduction"]
            print(f"| {modes} | {r['coordinates']} | {r['speed']:.3g} | {e[0]:.2e} | {e[1]:.2e} | {e[2]:.2e} | "
                  f"{e[counted].max():.2e} | {r['estimate']['error']:.2e} | {wall:.2f} |", flush=True)


if __name__ == "__main__":
    main()
