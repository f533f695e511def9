"""Example 1 converged: peak tip v and its time, tip u at 15 s and 20 s, under refinement.

    python benchmarks/ex1_convergence.py

Refines the span (polynomial modes, finite elements) at a fine step, then the
step at a converged span, and prints the four numbers for each; the peak is
located between output times by a parabola through the three samples around it.
"""

import numpy as np

import flexdyn

SCENE = "examples/weng1992_ex1.toml"


def numbers(overrides):
    scene = flexdyn.load_scene(SCENE, overrides=["output.plot=false", *overrides])
    r = flexdyn.run(scene, progress=False)
    t, u, v = r.t, r.probes["tip"][:, 0], r.probes["tip"][:, 1]
    i = int(np.argmin(v))
    a, b, c = v[i - 1], v[i], v[i + 1]
    h = t[i + 1] - t[i]
    shift = 0.5 * (a - c) / (a - 2 * b + c)  # vertex of the parabola, in steps
    peak = b - 0.25 * (a - c) * shift
    return peak, t[i] + shift * h, np.interp(15.0, t, u), u[-1], r.summary


def main():
    rows = [(f"modes {n}", [f"beam.modes={n}", "time.step=0.0025"]) for n in (5, 6, 8, 10, 12)]
    rows += [(f"fe {n}", ['beam.basis="fe"', f"beam.elements={n}", "time.step=0.0025"]) for n in (4, 8, 16)]
    rows += [(f"modes 12, dt {dt}", ["beam.modes=12", f"time.step={dt}"]) for dt in (0.01, 0.005, 0.00125)]
    print("| discretization | dt (s) | dofs | peak tip v (m) | at t (s) | tip u at 15 s (m) | tip u at 20 s (m) |")
    print("|---|---|---|---|---|---|---|")
    for label, overrides in rows:
        peak, t_peak, u15, u20, s = numbers(overrides)
        dt = overrides[-1].split("=")[1]
        print(f"| {label} | {dt} | {s['dofs']} | {peak:.7f} | {t_peak:.5f} | {u15:.6e} | {u20:.6e} |")


if __name__ == "__main__":
    main()
