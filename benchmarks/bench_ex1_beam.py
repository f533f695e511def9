"""Work against precision for Example 1 (0-20 s) on the beam path: wall time and max tip-v error.

    python benchmarks/bench_ex1_beam.py [--repeat 3]

The reference is the 14-mode model at dt = 2.5 ms and 1.25 ms with Richardson
extrapolation in dt (second order); its own error is below 1e-7 m.  Every run
takes Newton to round-off (fresh tangents), unless its overrides say otherwise.  Each run is
timed as ``summary.json``'s ``wall_s`` (set-up plus stepping), best of
``--repeat``, after a warm-up run; errors are the largest difference in tip v
over the output times.  A second table splits one step into its operations.
"""

import argparse
import platform
import time
import timeit

import numpy as np

import flexdyn
from flexdyn.solvers.integrator import Scheme, State, newton_step
from flexdyn.solvers.linalg import solve
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model

SCENE = "examples/weng1992_ex1.toml"
# Exudyn (geometrically exact 2D beam, 4 quadratic elements) on this machine, from the issue.
PEERS = [(3.3e-5, 0.58), (8.9e-4, 0.26)]


def simulate(overrides):
    """Example 1 with ``overrides``, Newton to round-off (fresh tangents) unless they say otherwise."""
    scene = flexdyn.load_scene(SCENE, overrides=["output.plot=false", 'integrator.tangent="fresh"', *overrides])
    return flexdyn.run(scene, progress=False)


def reference():
    """14 modes, Richardson of dt 2.5 and 1.25 ms: ``(t, tip v, the fine run's estimated error)``."""
    coarse = simulate(["beam.modes=14", "time.step=0.0025"])
    fine = simulate(["beam.modes=14", "time.step=0.00125"])
    v2 = fine.probes["tip"][::2, 1]
    v = v2 + (v2 - coarse.probes["tip"][:, 1]) / 3.0
    return coarse.t, v, float(np.abs(v2 - coarse.probes["tip"][:, 1]).max() / 3.0)


def ladder():
    """(label, dt, overrides) of each run; trapezoidal rule unless the label says otherwise."""
    for modes in (5, 6, 7, 8):
        for dt in (0.04, 0.02, 0.01, 0.0085, 0.0075, 0.005):
            yield f"modes {modes}", dt, [f"beam.modes={modes}"]
    for elements in (4, 8):
        for dt in (0.02, 0.01):
            yield f"fe {elements}", dt, ['beam.basis="fe"', f"beam.elements={elements}"]
    for kind in ("hht", "generalized-alpha"):
        yield f"modes 8 {kind}", 0.01, ["beam.modes=8", f'integrator.kind="{kind}"']


def operations(repeat):
    """Per-operation times of one Example 1 step (modes 8, dt = 0.01)."""
    scene = flexdyn.load_scene(SCENE)
    model = build_model(scene, "beam", build_motion(scene))
    at_5s = flexdyn.run(scene.replace(time__end=5.0, output__plot=False), progress=False).final_state
    q, v, a = at_5s.q, at_5s.v, at_5s.a
    state = State(5.0, q, v, a, at_5s.x)
    scheme = Scheme.newmark()
    n = 2000

    def per_call(f):
        return min(timeit.repeat(f, number=n, repeat=repeat)) / n * 1e6

    rows = [
        ("evaluate, compiled kernel", per_call(lambda: model.evaluate(5.0, q, v, a, 1e-5, 5e-3, 1.0))),
        ("evaluate, numpy reference", per_call(lambda: model.evaluate_reference(5.0, q, v, a, 1e-5, 5e-3, 1.0))),
    ]
    r, J = model.evaluate(5.0, q, v, a, 1e-5, 5e-3, 1.0)
    rows.append(("dense solve (compiled LU)", per_call(lambda: solve(J.copy(), r))))
    _, iterations = newton_step(model, scheme, state, 0.01)
    rows.append((f"Newton step ({iterations} iterations)",
                 per_call(lambda: newton_step(model, scheme, state, 0.01))))
    return model.ndof, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"# {time.strftime('%Y-%m-%d')}, {platform.machine()}, Python {platform.python_version()}, "
          f"numpy {np.__version__}")
    simulate(["time.end=0.1"])  # warm-up: imports, numba cache
    t_ref, v_ref, ref_error = reference()
    print(f"reference: 14 modes, Richardson of dt 2.5/1.25 ms, estimated error {ref_error:.1e} m; "
          f"peak tip v {v_ref.min():.6f} m at t = {t_ref[v_ref.argmin()]:.4f} s\n")
    print("| setting | dt (s) | dofs | steps | Newton its | wall_s | max tip-v error (m) |")
    print("|---|---|---|---|---|---|---|")
    best = []
    for label, dt, overrides in ladder():
        runs = [simulate([*overrides, f"time.step={dt}"]) for _ in range(args.repeat)]
        r = runs[0]
        wall = min(x.summary["wall_s"] for x in runs)
        error = float(np.abs(np.interp(r.t, t_ref, v_ref) - r.probes["tip"][:, 1]).max())
        best.append((error, wall, label, r.summary["dofs"]))
        print(f"| {label} | {dt} | "
              f"{r.summary['dofs']} | {r.summary['steps']} | {r.summary['newton_iterations']} | "
              f"{wall:.3f} | {error:.2e} |")
    print("\n| peer error (m) | peer wall_s | flexdyn: fastest run at or below that error | wall_s | ratio |")
    print("|---|---|---|---|---|")
    for peer_error, peer_wall in PEERS:
        ok = [b for b in best if b[0] <= peer_error]
        if ok:
            e, w, label, _ = min(ok, key=lambda b: b[1])
            print(f"| {peer_error:.1e} | {peer_wall} | {label}, error {e:.2e} | {w:.3f} | "
                  f"{peer_wall / w:.1f}x faster |")
        else:
            print(f"| {peer_error:.1e} | {peer_wall} | none reached it | | |")
    ndof, rows = operations(args.repeat)
    print(f"\n| operation ({ndof} dofs) | time per call (us) |\n|---|---|")
    for name, us in rows:
        print(f"| {name} | {us:.1f} |")


if __name__ == "__main__":
    main()
