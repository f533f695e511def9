"""What Newton's sound stop costs: today's rule (flexdyn.solvers.newton.stop) against the one before it.

    python benchmarks/bench_newton_stop.py [--cases beam solid 162k] [--old 3107703]

The rule before (main at ``--old``) stopped on a correction below the tolerance with a contraction
rate of at most 1/2 (PricedTangent: ``c max(1, rho/(1 - rho))``), the first correction of a step
taken with rate 0 (or, on priced kept factors, with the last rate scaled by their age), the rate
the last ratio.  The sound rule needs a measured rate, the largest on kept factors.  Each case runs
in a fresh process per rule, the old rule from a ``git archive`` of ``--old``, after a two-step
warm-up (numba's compilation is not timed).  Cases:

- ``beam``: Example 1 as shipped (examples/weng1992_ex1.toml): 8 modes a field, 8 ms steps, 2500
  steps, kept factors on the compiled loop;
- ``solid``: the same with ``--model solid`` (20 Hex2, sliding clamp, 1092 unknowns): kept
  factors in co-rotated frames, priced refreshes;
- ``162k``: Example 1's beam refined to 160 x 6 x 6 Hex2 (full clamp, 162,240 unknowns, the scale
  ladder's largest level, benchmarks/bench_scale.py), its first 20 steps of 40 ms (the step of
  the full 162k run in benchmarks/RESULTS.md); ``78k`` (160 x 4 x 4) is the smaller stand-in.

Prints one table: Newton iterations, factorizations, wall time of the time stepping (set-up
excluded) and the peak tip v, old and new, and the load average (the machine is shared).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENE = "examples/weng1992_ex1.toml"
CASES = {
    "beam": ("beam", []),
    "solid": ("solid", []),
    "78k": ("solid", ["solid.elements=160", "solid.section_elements=4", 'solid.clamp="full"', "time.step=0.04",
                      "time.end=0.8"]),
    "162k": ("solid", ["solid.elements=160", "solid.section_elements=6", 'solid.clamp="full"', "time.step=0.04",
                       "time.end=0.8"]),
}

RUN = """
import json, os, sys
import numpy as np
import flexdyn

model, overrides = sys.argv[1], json.loads(sys.argv[2])
base = ["output.plot=false", *overrides]
warm = flexdyn.load_scene({scene!r}, overrides=[*base, "time.end=" + repr(2 * flexdyn.load_scene(
    {scene!r}, overrides=base).time.step)])
flexdyn.run(warm, model=model, progress=False)  # numba compiles here, not in the timed run
result = flexdyn.run(flexdyn.load_scene({scene!r}, overrides=base), model=model, progress=False)
s = result.summary
print(json.dumps({{"dofs": s["dofs"], "steps": s["steps"], "status": s["status"],
                  "iterations": s["newton_iterations"], "factorizations": s["factorizations"],
                  "stepping_s": s["wall_s"] - s["setup_s"], "peak_v": float(np.abs(result.probes["tip"][:, 1]).max()),
                  "load": os.getloadavg()[0]}}))
""".format(scene=SCENE)


def export(commit, folder):
    """The package as of ``commit`` in ``folder`` (git archive), for the old rule's runs."""
    archive = subprocess.run(["git", "archive", commit, "flexdyn"], cwd=ROOT, capture_output=True, check=True)
    subprocess.run(["tar", "-x", "-C", folder], input=archive.stdout, check=True)
    return folder


def measure(tree, case):
    model, overrides = CASES[case]
    done = subprocess.run([sys.executable, "-c", RUN, model, json.dumps(overrides)], cwd=ROOT, capture_output=True,
                          text=True, env={**os.environ, "PYTHONPATH": str(tree)})
    if done.returncode != 0:
        raise RuntimeError(f"{case} on {tree}: {done.stderr.strip().splitlines()[-1]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs="+", default=["beam", "solid", "162k"], choices=list(CASES))
    parser.add_argument("--old", default="3107703", help="commit of the rule before (default: main before it)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        old_tree = export(args.old, folder)
        rows = []
        for case in args.cases:
            old, new = measure(old_tree, case), measure(ROOT, case)
            rows.append((case, old, new))
            print(f"# {case}: old {json.dumps(old)}", file=sys.stderr)
            print(f"# {case}: new {json.dumps(new)}", file=sys.stderr)
    print("| case | unknowns | steps | iterations old | new | ratio | factorizations old | new | stepping s old | new "
          "| peak tip v old (m) | new (m) | change (m) | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for case, old, new in rows:
        print(f"| {case} | {new['dofs']:,} | {new['steps']} | {old['iterations']} | {new['iterations']} | "
              f"{new['iterations'] / old['iterations']:.3f} | {old['factorizations']} | {new['factorizations']} | "
              f"{old['stepping_s']:.1f} | {new['stepping_s']:.1f} | {old['peak_v']:.7g} | {new['peak_v']:.7g} | "
              f"{new['peak_v'] - old['peak_v']:.2e} | {old['load']:.1f}/{new['load']:.1f} |")
        if old["status"] != "ok" or new["status"] != "ok":
            print(f"  ({case}: status old {old['status']}, new {new['status']})")


if __name__ == "__main__":
    main()
