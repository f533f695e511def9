"""What a coarser time step and a looser Newton tolerance cost in accuracy on Example 1's solid.

    python benchmarks/bench_step_accuracy.py [--meshes 20x1 40x2] [--out DIR] [--cases 0.02,1e-10 0.04,1e-8]

For each mesh (``ELEMENTSxSECTION``: Hex2 elements along and across, full clamp), runs
Example 1 (0-20 s, trapezoidal rule) at each ``(time.step, integrator.tolerance)`` of
``CASES`` (or ``--cases``) and prints the peak tip v, its difference to the reference run (dt = 0.01 s,
tol = 1e-10 m), the largest difference of the tip v history at the common times (every
0.04 s) and the number of steps (the Newton counts are bench_scale.py's).  Runs whose ``DIR/eNsA_dtH_tolT/summary.json`` says ``ok``
are read back instead of run again.  The 162k-unknown run's step and tolerance are chosen
from this table (benchmarks/RESULTS.md).
"""

import argparse
import json
from pathlib import Path

import numpy as np

SCENE = "examples/weng1992_ex1.toml"
REFERENCE = (0.01, 1e-10)
CASES = (REFERENCE, (0.02, 1e-10), (0.01, 1e-8), (0.02, 1e-8), (0.04, 1e-8))
COMMON = 0.04  #: s, the coarsest step: its times are on every run's grid


def run_case(mesh, dt, tol, out):
    """The tip v history ``(t, v)`` and the summary of one run (run, or read back from ``out``)."""
    n, a = (int(x) for x in mesh.split("x"))
    folder = out / f"e{n}s{a}_dt{dt:g}_tol{tol:g}"
    summary = folder / "summary.json"
    if not (summary.exists() and json.loads(summary.read_text())["status"] == "ok"):
        import flexdyn
        from flexdyn.analysis.simulate import run

        scene = flexdyn.load_scene(SCENE, overrides=[
            f"solid.elements={n}", f"solid.section_elements={a}", 'solid.clamp="full"', f"time.step={dt}",
            f"integrator.tolerance={tol}", "output.plot=false"])
        run(scene, "solid", out=folder, progress=False)
    history = np.genfromtxt(folder / "history.csv", delimiter=",", names=True)
    return history["t"], history["tipv"], json.loads(summary.read_text())


def on_common_times(t, v):
    """``v`` at the multiples of :data:`COMMON` (every run's grid holds them)."""
    k = np.round(t / COMMON)
    keep = np.abs(t - k * COMMON) < 1e-9
    return dict(zip(k[keep].astype(int), v[keep]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", nargs="+", default=["20x1", "40x2"])
    parser.add_argument("--out", default="/tmp/flexdyn_step_accuracy")
    parser.add_argument("--cases", nargs="+", metavar="DT,TOL", help="(time.step, integrator.tolerance) pairs")
    args = parser.parse_args()
    cases = [tuple(float(x) for x in case.split(",")) for case in args.cases] if args.cases else CASES
    out = Path(args.out)
    print("| mesh | dt s | tol m | peak tip v m | peak - reference m | max over t of v - reference m | steps |")
    print("|---|---|---|---|---|---|---|")
    for mesh in args.meshes:
        t_ref, v_ref, _ = run_case(mesh, *REFERENCE, out)
        reference = on_common_times(t_ref, v_ref)
        peak_ref = np.abs(v_ref).max()
        for dt, tol in (REFERENCE, *[case for case in cases if case != REFERENCE]):
            t, v, s = run_case(mesh, dt, tol, out)
            common = on_common_times(t, v)
            worst = max(abs(common[k] - reference[k]) for k in common)
            peak = np.abs(v).max()
            print(f"| {mesh} | {dt:g} | {tol:g} | {peak:.6f} | {peak - peak_ref:+.1e} | {worst:.1e} | {s['steps']} |",
                  flush=True)


if __name__ == "__main__":
    main()
