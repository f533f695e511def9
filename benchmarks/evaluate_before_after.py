"""The hot-path evaluations of two checkouts, interleaved in one run: Example 1's beam and the hub.

    python benchmarks/evaluate_before_after.py BEFORE_TREE AFTER_TREE [--rounds 8]

Each round times, in a fresh process per checkout (its own code on PYTHONPATH), one
``model.evaluate`` of the Example 1 beam (``BeamModel``, the z-spin kernel) and of the
``hub_torque_spinup`` hub (``HubBeamModel``) at a random state, best of 15 x 2000 calls;
the table gives the best over the rounds (the machine is shared: the best is the least
disturbed), so that a refactor can show it kept the hot path.
"""

import argparse
import json
import subprocess
import sys

SNIPPET = r'''
import json, timeit, numpy as np, flexdyn
try:
    from flexdyn.models.registry import build_model
except ImportError:  # before the registry
    from flexdyn.analysis.simulate import build_model
try:
    from flexdyn.kinematics.scene_motion import build_motion
except ImportError:  # before the 3D motions
    from flexdyn.analysis.simulate import build_motion
out, rng = {}, np.random.default_rng(0)
for label, scene in (("beam evaluate (Example 1)", "examples/weng1992_ex1.toml"),
                     ("hub evaluate (hub_torque_spinup)", "examples/hub_torque_spinup.toml")):
    s = flexdyn.load_scene(scene)
    m = build_model(s, "beam", build_motion(s))
    x = [0.01 * rng.normal(size=m.ndof) for _ in range(3)]
    x[1][-1] = 3.0
    out[f"{label}, {m.ndof} dofs"] = min(timeit.repeat(lambda: m.evaluate(2.0, *x, 1e-5, 5e-3, 1.0),
                                                       number=2000, repeat=15)) / 2000 * 1e6
print(json.dumps(out))
'''


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--rounds", type=int, default=8)
    args = parser.parse_args()
    best = {}
    for _ in range(args.rounds):
        for tree in (args.before, args.after):
            done = subprocess.run([sys.executable, "-c", SNIPPET], cwd=tree, env={"PYTHONPATH": tree},
                                  capture_output=True, text=True, check=True)
            for key, us in json.loads(done.stdout.strip().splitlines()[-1]).items():
                best[tree, key] = min(best.get((tree, key), us), us)
    print(f"| operation | {args.before} (us) | {args.after} (us) |\n|---|---|---|")
    for key in dict.fromkeys(k for _, k in best):
        print(f"| {key} | {best[args.before, key]:.1f} | {best[args.after, key]:.1f} |")


if __name__ == "__main__":
    main()
