"""Kept factors with and without the co-rotated frames (flexdyn.solvers.corotation), side by side.

    python benchmarks/bench_corotation.py [--level 80x3x3] [--end 8] [--step 0.04] [--tolerance 1e-8]
                                          [--linear pardiso]

Example 1's solid on a level of bench_scale.py (Hex2, full clamp), 0-END s, once with
``integrator.corotate = "on"`` and once ``"off"``, alternating in one process: the Newton work
(residuals, tangents, solves, factorizations), the wall time, and each run priced by its own unit
costs (the cost model of bench_scale.py ``--summary``), and both runs' counts priced at the
162k-unknown unit costs measured on the quiet machine (benchmarks/RESULTS.md: residual
0.226 s, tangent 3.07 s, solve 0.198 s, factorization 5.46 s), since the counts, not the times, are
what the frames change.  Also the largest difference of the tip v histories.
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from bench_scale import load

#: Unit costs of the quiet 162k run (s): residual, residual with tangent, solve, factorization.
COST_162K = {"residual": 0.226, "tangent": 3.066, "solve": 0.198, "factorization": 5.464}


def one(level, end, step, tolerance, linear, corotate, out):
    from flexdyn.analysis.simulate import run

    scene = load(level, [f"time.end={end}", f"time.step={step}", f"integrator.tolerance={tolerance}",
                         f'solver.linear="{linear}"', f'integrator.corotate="{corotate}"'])
    start = time.perf_counter()
    result = run(scene, model="solid", out=out, progress=False)
    wall = time.perf_counter() - start
    s = json.loads((Path(out) / "summary.json").read_text())
    work, ls = s["evaluations"], s["linear_solver"]
    counts = {"residual": work["residuals"], "tangent": work["tangents"], "solve": ls["solves"],
              "factorization": ls["factorizations"]}
    own = (work["residual_s"] + work["tangent_s"] + ls["solve_s"] + ls["factorize_s"])
    return counts, wall, own, result.probes["tip"][:, 1], s["steps"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--level", default="80x3x3")
    parser.add_argument("--end", type=float, default=8.0)
    parser.add_argument("--step", type=float, default=0.04)
    parser.add_argument("--tolerance", type=float, default=1e-8)
    parser.add_argument("--linear", default="pardiso")
    args = parser.parse_args()
    rows, tips = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        for corotate in ("on", "off"):
            counts, wall, own, tip, steps = one(args.level, args.end, args.step, args.tolerance, args.linear,
                                                corotate, f"{tmp}/{corotate}")
            tips[corotate] = tip
            priced = sum(COST_162K[k] * n for k, n in counts.items())
            rows.append((corotate, steps, counts, wall, own, priced))
    print(f"Example 1 solid {args.level}, 0-{args.end:g} s, dt {args.step:g} s, tol {args.tolerance:g} m, "
          f"{args.linear}")
    print("| corotate | steps | residuals | tangents | solves | factorizations | wall s | model s | "
          "at 162k costs s | a step at 162k s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for corotate, steps, c, wall, own, priced in rows:
        print(f"| {corotate} | {steps} | {c['residual']} | {c['tangent']} | {c['solve']} | {c['factorization']} | "
              f"{wall:.1f} | {own:.1f} | {priced:.0f} | {priced / steps:.2f} |")
    print(f"largest tip v difference on - off: {np.abs(tips['on'] - tips['off']).max():.2e} m")


if __name__ == "__main__":
    main()
