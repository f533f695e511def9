"""Example 1 (0-20 s) on the reduced solid against the full solid on the same 20-element hex2 mesh.

    python benchmarks/bench_reduced.py [--clamps sliding full] [--modes 2 3 4 6] [--elements 20]

For each clamp the full solid runs once, then the reduced model with ``reduced.modes`` = each of
``--modes`` (``reduced.derivatives = "static"``: modes, frame-load responses and their Krylov vectors, static derivatives)
and, at the largest, with ECSW (``reduced.quadrature = "ecsw"``), and with "loads" and "none" (what the
second-order vectors add).  Columns:
coordinates N, the set-up (full solid assembly, basis, tensors; wall s), the 0-20 s time loop
(wall s, from summary.json: wall_s - setup_s), the CPU seconds of the whole run (less sensitive
to a loaded machine), the peak tip v and its relative error against the full solid, and the cost
of one reduced force + tangent evaluation (us).
"""

import argparse
import platform
import time
import timeit

import numpy as np

import flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

SCENE = "examples/weng1992_ex1.toml"


def run(model, clamp, elements, **overrides):
    scene = flexdyn.load_scene(SCENE, **{"solid.clamp": clamp, "solid.elements": elements, "output.plot": False,
                                         **overrides})
    cpu = time.process_time()
    result = flexdyn.run(scene, model=model, progress=False)
    cpu = time.process_time() - cpu
    v = result.probes["tip"][:, 1]
    i = int(np.argmin(v))
    s = result.summary
    return scene, {"N": s["dofs"], "status": s["status"], "setup_s": s["setup_s"], "loop_s": s["wall_s"] - s["setup_s"],
                   "cpu_s": cpu, "peak": v[i], "t_peak": result.t[i]}


def evaluation_us(scene):
    model = build_model(scene, "reduced", build_motion(scene))
    eta = np.random.default_rng(0).standard_normal(model.ndof) * 1e-3
    return min(timeit.repeat(lambda: model.elastic.force(eta), number=200, repeat=3)) / 200 * 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clamps", nargs="+", default=["sliding", "full"])
    parser.add_argument("--modes", nargs="+", type=int, default=[2, 3, 4, 6])
    parser.add_argument("--elements", type=int, default=20)
    args = parser.parse_args()
    print(f"# {SCENE}, {args.elements} hex2 elements, dt 0.01 s, Newmark (trapezoidal); "
          f"{platform.node()}, {platform.processor() or platform.machine()}")
    top = max(args.modes)
    cases = [(m, "static", "exact") for m in args.modes] + [(top, "static", "ecsw")] + [
        (top, d, "exact") for d in ("loads", "none")]
    for clamp in args.clamps:
        _, full = run("solid", clamp, args.elements)
        print(f"\n## clamp {clamp}: full solid {full['N']} dofs, peak tip v {full['peak']:.7f} m at "
              f"{full['t_peak']:.2f} s, set-up {full['setup_s']:.2f} s, loop {full['loop_s']:.1f} s, "
              f"cpu {full['cpu_s']:.1f} s, {full['status']}")
        print("| modes | derivatives | quadrature | N | set-up s | loop 0-20 s (wall s) | run cpu s | peak tip v (m) "
              "| error | force+tangent us | status |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for modes, derivatives, quadrature in cases:
            scene, r = run("reduced", clamp, args.elements, **{"reduced.modes": modes, "reduced.quadrature": quadrature,
                                                                "reduced.derivatives": derivatives})
            error = r["peak"] / full["peak"] - 1
            print(f"| {modes} | {derivatives} | {quadrature} | {r['N']} | {r['setup_s']:.2f} | {r['loop_s']:.2f} "
                  f"| {r['cpu_s']:.2f} "
                  f"| {r['peak']:.7f} | {error:+.2e} | {evaluation_us(scene):.0f} | {r['status']} |", flush=True)


if __name__ == "__main__":
    main()
