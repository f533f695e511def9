"""The default install's solver against PARDISO on Example 1's solid: set-up plus two steps.

    python benchmarks/bench_default_solver.py [--levels 80x3x3 160x4x4 160x6x6] [--solvers superlu-colamd pardiso auto]
                                              [--repeat 2]

For each level (Example 1's beam refined, Hex2, full clamp; 160 x 4 x 4 is 77,760 unknowns,
160 x 6 x 6 is 162,240) and each ``solver.linear`` value, in a fresh subprocess one after the
other (the machine is shared, so the ratios in a row matter, not the absolute times): the
set-up and two steps of dt = 0.01 s from rest, as :func:`bench_scale.five_steps` runs them.
``--repeat N`` runs the solvers in turn N times (the order reversed every other round, so that a
change in the machine's load falls on each alike) and prints each run and the ratio of the medians.
``superlu-colamd`` is what ``auto`` took before PARDISO became a default dependency (and what it
takes where pypardiso has no wheel); ``auto`` is what it takes now on this machine.
"""

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
STEPS = 2


def child(level, name):
    """One run in its own process: bench_scale's set-up plus steps up to two steps' end."""
    code = ("import json, sys; sys.path[:0] = [{root!r}, {here!r}]; import bench_scale; "
            "r = bench_scale.five_steps({level!r}, {name!r}, end={end!r}); "
            "r['linear'] = r.pop('name', None); print(json.dumps(r, default=str))")
    import bench_scale

    code = code.format(root=str(HERE.parent), here=str(HERE), level=level, name=name,
                       end=STEPS * bench_scale.STEP)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=HERE.parent)
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    sys.path.insert(0, str(HERE))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--levels", nargs="+", default=["160x4x4", "160x6x6"])
    parser.add_argument("--solvers", nargs="+", default=["superlu-colamd", "pardiso", "auto"])
    parser.add_argument("--repeat", type=int, default=1, help="rounds of the solvers, in turn")
    args = parser.parse_args()
    print(f"Set-up plus {STEPS} steps of Example 1 (dt = 0.01 s, from rest), one process a run:\n")
    print("| mesh | unknowns | solver.linear | back end | set-up s | steps s | total s | factorizations | "
          "factorize s | solves | peak GB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for level in args.levels:
        walls = {name: [] for name in args.solvers}
        for turn in range(args.repeat):
            for name in args.solvers[::-1] if turn % 2 else args.solvers:
                r = child(level, name)
                walls[name].append(r["wall_s"])
                print(f"| {level} | {r['dofs']:,} | {name} | {r['linear']} | {r['setup_s']:.1f} | "
                      f"{r['steps_s']:.1f} | {r['wall_s']:.1f} | {r['factorizations']} | {r['factorize_s']:.1f} | "
                      f"{r['solves']} | {r['peak_gb']:.2f} |", flush=True)
        first = statistics.median(walls[args.solvers[0]])
        ratios = ", ".join(f"{name} {statistics.median(w) / first:.2f}" for name, w in walls.items())
        print(f"\n{level}: median total over {args.repeat} / {args.solvers[0]}'s: {ratios}\n", flush=True)


if __name__ == "__main__":
    main()
