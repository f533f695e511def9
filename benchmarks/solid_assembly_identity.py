"""The solid's residual and tangent in two checkouts, compared entry by entry.

    python benchmarks/solid_assembly_identity.py BEFORE_TREE AFTER_TREE

Each checkout, in a fresh process with its own code on PYTHONPATH, evaluates Example 1's beam on
a few meshes (hex2 with the full and the sliding clamp, tetp2, hex1, hexs2 with reduced volumetric
integration) at a random state (q, v, a) and two times and coefficient sets of the spin-up (every
frame term active); the table says, for the residual and the tangent's data, indices and indptr,
whether the two checkouts agree to the bit, else their largest difference relative to the largest
entry.  A change of the assembly's bookkeeping (the pattern, the scatter maps) should leave them
identical.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

CASES = {
    "hex2, full clamp": ['solid.element="hex2"', "solid.elements=6", "solid.section_elements=2", 'solid.clamp="full"'],
    "hex2, sliding clamp": ['solid.element="hex2"', "solid.elements=6", "solid.section_elements=2",
                            'solid.clamp="sliding"'],
    "tetp2": ['solid.element="tetp2"', "solid.elements=5", "solid.section_elements=2"],
    "hex1": ['solid.element="hex1"', "solid.elements=8", "solid.section_elements=3"],
    "hexs2, reduced volumetric": ['solid.element="hexs2"', "solid.elements=4", "solid.section_elements=2",
                                  'solid.volumetric="reduced"'],
}
EVALUATIONS = ((5.0, (0.25e-4, 0.005, 1.0)), (2.0, (1.3, 0.7, 0.2)))  # (t, (cq, cv, ca))

SNIPPET = r'''
import json, sys, warnings, numpy as np, flexdyn
from flexdyn.kinematics.scene_motion import build_motion
from flexdyn.models.registry import build_model
CASES, EVALUATIONS = json.loads(sys.argv[2])
out = {"flexdyn": flexdyn.__file__}
for c, (name, overrides) in enumerate(CASES.items()):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # hex1 warns that it locks
        scene = flexdyn.load_scene("examples/weng1992_ex1.toml", overrides=overrides + ["output.plot=false"])
        model = build_model(scene, "solid", build_motion(scene))
    rng = np.random.default_rng(1)
    q, v, a = (rng.normal(size=model.ndof) * s for s in (1e-3, 1e-2, 1e-1))
    for e, (t, coefficients) in enumerate(EVALUATIONS):
        r, J = model.evaluate(t, q, v, a, *coefficients)
        for part, value in (("residual", r), ("data", J.data), ("indices", J.indices), ("indptr", J.indptr)):
            out[f"{c}|{e}|{part}"] = value
np.savez(sys.argv[1], **out)
'''


def evaluations(tree, path):
    """Run the snippet in ``tree`` with its code (checked); the arrays it saved."""
    subprocess.run([sys.executable, "-c", SNIPPET, path, json.dumps([CASES, EVALUATIONS])], check=True,
                   env={**os.environ, "PYTHONPATH": tree}, cwd=tree)
    saved = np.load(path)
    assert str(saved["flexdyn"]).startswith(tree), f"{tree}: imported {saved['flexdyn']}"
    return saved


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        before = evaluations(os.path.abspath(args.before), os.path.join(folder, "before.npz"))
        after = evaluations(os.path.abspath(args.after), os.path.join(folder, "after.npz"))
        print("| mesh | t (s) | residual | tangent data | indices | indptr |")
        print("|---|---|---|---|---|---|")
        for c, name in enumerate(CASES):
            for e, (t, _) in enumerate(EVALUATIONS):
                cells = []
                for part in ("residual", "data", "indices", "indptr"):
                    x, y = before[f"{c}|{e}|{part}"], after[f"{c}|{e}|{part}"]
                    if x.shape == y.shape and np.array_equal(x, y):
                        cells.append("identical")
                    elif x.shape != y.shape or part in ("indices", "indptr"):
                        cells.append("different pattern")
                    else:
                        cells.append(f"{np.abs(x - y).max() / np.abs(x).max():.1e}")
                print(f"| {name} | {t:g} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
