"""What the general 3D motion costs a z-spin run: this tree's code against main's, side by side.

    python benchmarks/bench_motion_cost.py [--repeat 5] [--base main]

Main's package is exported with ``git archive BASE flexdyn`` into a temporary folder; each code tree
runs in its own subprocess (PYTHONPATH set to the tree) the same cases, best of ``--repeat`` after a
warm-up:

* ``beam ex1``: Example 1 on the beam path, 0-20 s (``summary.json``'s ``wall_s``), without and with
  the outputs written (``history.csv`` now carries the inertial positions too);
* ``solid ex1``: Example 1 on the solid path, 4 hex2 elements, 0-2 s;
* ``beam eval`` and ``solid eval``: one ``model.evaluate`` (residual and tangent) at t = 7 s, the per-step
  work the motion enters (its ``omega``, ``omega_dot``, ``attitude``, base acceleration).
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CASES = textwrap.dedent("""
    import json, sys, tempfile, timeit
    import numpy as np
    import flexdyn
    from flexdyn.analysis.simulate import build_model, build_motion
    repeat, scene_file = int(sys.argv[1]), sys.argv[2]
    out = {"tree": flexdyn.__file__}
    def best(f, number=1):
        f()
        return min(timeit.repeat(f, number=number, repeat=repeat)) / number
    ex1 = flexdyn.load_scene(scene_file, overrides=["output.plot=false"])
    solid = ex1.replace("time.end=2.0", "solid.elements=4")
    out["beam ex1"] = min(flexdyn.run(ex1, progress=False).summary["wall_s"] for _ in range(repeat + 1))
    with tempfile.TemporaryDirectory() as folder:
        out["beam ex1, history.csv"] = min(flexdyn.run(ex1, out=folder, progress=False).summary["wall_s"]
                                           for _ in range(repeat + 1))
    out["solid ex1"] = min(flexdyn.run(solid, model="solid", progress=False).summary["wall_s"]
                           for _ in range(repeat + 1))
    for name, scene, model in (("beam eval", ex1, "beam"), ("solid eval", solid, "solid")):
        m = build_model(scene, model, build_motion(scene))
        q = np.full(m.ndof, 1e-4)
        out[name] = best(lambda: m.evaluate(7.0, q, q, q, 1.0, 0.5, 0.25), number=200)
    print(json.dumps(out))
""")


def measure(tree, repeat):
    """The cases' best times (s) on the package in ``tree``, run from ``tree`` (so that it is imported)."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    done = subprocess.run([sys.executable, "-c", CASES, str(repeat), str(ROOT / "examples" / "weng1992_ex1.toml")],
                          cwd=tree, env=env, check=True, capture_output=True, text=True)
    out = json.loads(done.stdout.strip().splitlines()[-1])
    if not out.pop("tree").startswith(str(tree)):
        raise RuntimeError(f"the subprocess did not import flexdyn from {tree}")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--base", default="main", help="git revision to compare against (default: main)")
    parser.add_argument("--rounds", type=int, default=2, help="alternations of the two trees (noisy machine)")
    args = parser.parse_args()
    base, here = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "archive", args.base, "flexdyn"], cwd=ROOT, check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        for _ in range(args.rounds):  # alternate, keep the best of each: the load on a shared host drifts
            for best, tree in ((base, tmp), (here, ROOT)):
                for name, value in measure(tree, args.repeat).items():
                    best[name] = min(value, best.get(name, value))
    print(f"python {platform.python_version()}, {os.cpu_count()} cores; best of {args.rounds} x {args.repeat}")
    print(f"| case | {args.base} (s) | this tree (s) | ratio |")
    print("|---|---|---|---|")
    for name in base:
        unit = 1e6 if "eval" in name else 1.0
        label = f"{name} (us)" if "eval" in name else name
        print(f"| {label} | {base[name] * unit:.4g} | {here[name] * unit:.4g} | {here[name] / base[name]:.3f} |")


if __name__ == "__main__":
    main()
