"""Example 1 (0-20 s) on the solid path: a mesh ladder against the beam, and per-operation times.

    python benchmarks/bench_ex1_solid.py [--elements 10 20 40] [--clamps full sliding] [--dt 0.01]

The solid runs the square section of the same EI and rho A (solid.section =
"square"); the reference is the beam path on that same section (area and
density of the square: EA is 3.9 times Table 1's, rotary inertia 0.26 times),
converged (12 modes, dt 1.25 ms), so the error column is what the solid adds.
"""

import argparse
import platform
import time
import timeit

import numpy as np

import flexdyn
from flexdyn.solvers.linear import factorize
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
from flexdyn.models.solid.mesh import section

SCENE = "examples/weng1992_ex1.toml"


def peak(result):
    v = result.probes["tip"][:, 1]
    i = int(np.argmin(v))
    return v[i], result.t[i]


def beam_reference():
    scene = flexdyn.load_scene(SCENE)
    depth, width, density = section(scene)
    beam = scene.replace(body__area=depth * width, material__density=density, beam__modes=12,
                         time__step=0.00125, output__plot=False)
    return peak(flexdyn.run(beam, progress=False))


def operations(elements, clamp, repeat=3):
    scene = flexdyn.load_scene(SCENE, overrides=[f"solid.elements={elements}", f'solid.clamp="{clamp}"'])
    model = build_model(scene, "solid", build_motion(scene))
    rng = np.random.default_rng(0)
    q, v, a = rng.normal(size=(3, model.ndof)) * 1e-3
    r, J = model.evaluate(5.0, q, v, a, 2.5e-5, 5e-3, 1.0)
    lu = factorize(J)

    def ms(f, n=5):
        return min(timeit.repeat(f, number=n, repeat=repeat)) / n * 1e3

    return model.ndof, [
        ("residual", ms(lambda: model.evaluate(5.0, q, v, a, 2.5e-5, 5e-3, 1.0, tangent=False))),
        ("residual + tangent", ms(lambda: model.evaluate(5.0, q, v, a, 2.5e-5, 5e-3, 1.0))),
        ("factorization (SuperLU)", ms(lambda: factorize(J))),
        ("solve with the factors", ms(lambda: lu.solve(r), 20)),
    ]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--elements", type=int, nargs="+", default=[10, 20, 40])
    parser.add_argument("--clamps", nargs="+", default=["full", "sliding"])
    parser.add_argument("--dt", type=float, default=0.01)
    args = parser.parse_args()
    print(f"# {time.strftime('%Y-%m-%d')}, {platform.machine()}, Python {platform.python_version()}, "
          f"numpy {np.__version__}")
    ref_v, ref_t = beam_reference()
    print(f"beam reference (square section, 12 modes, dt 1.25 ms): peak tip v {ref_v:.6f} m "
          f"at t = {ref_t:.3f} s\n")
    print("| clamp | elements | dofs | dt (s) | steps | Newton its | factorizations | wall_s | "
          "peak tip v (m) | error vs beam |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for clamp in args.clamps:
        for n in args.elements:
            scene = flexdyn.load_scene(SCENE, overrides=[f"solid.elements={n}", f'solid.clamp="{clamp}"',
                                                         f"time.step={args.dt}", "output.plot=false"])
            r = flexdyn.run(scene, model="solid", progress=False)
            s = r.summary
            v, _ = peak(r)
            print(f"| {clamp} | {n} | {s['dofs']} | {args.dt} | {s['steps']} | {s['newton_iterations']} | "
                  f"{s['factorizations']} | {s['wall_s']:.1f} | {v:.5f} | {v / ref_v - 1:+.2%} |", flush=True)
    for n in args.elements:
        ndof, rows = operations(n, "full")
        print(f"\n| operation ({n} elements, {ndof} dofs) | ms |\n|---|---|")
        for name, t in rows:
            print(f"| {name} | {t:.2f} |")


if __name__ == "__main__":
    main()
