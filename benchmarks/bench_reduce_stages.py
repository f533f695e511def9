"""The basis of `flexdyn reduce` with ``reduced.solver = "iterative"`` stage by stage (issue 23 item 4):
processor and wall seconds and conjugate-gradient iterations (of each block, summed over the blocks) of the
steady state, the load responses, the lowest modes and the static derivatives, for this tree and for a base
commit side by side in one run (each build in its own process, one at a time, so that its peak RSS is its own).

    python benchmarks/bench_reduce_stages.py [--base COMMIT] [--head COMMIT] [LEVEL ...]   # LEVEL: e.g. 80x4

Default: the base ``main`` against ``HEAD``, the level 80x4 (80 x 4 x 4 elements).  The recipe is the 10^6
build's: Example 1, 4 modes, the basis at 6 rad/s with its static derivatives.  Both commits are checked out
with ``git archive`` into temporary folders (the work tree may change while it runs).  Single-threaded BLAS
in both, so the processor seconds compare.
"""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "examples" / "weng1992_ex1.toml"
#: What the last message of each stage of build_basis says, in order.
STAGES = (("steady", "stiffness at the reference state"), ("loads", "load responses"),
          ("modes", "lowest modes"), ("derivatives", None))


def child(level):
    """In the child: build the basis at ``level`` and print the stages as one JSON line."""
    import resource

    import flexdyn
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.reduced import basis
    from flexdyn.models.registry import build_model

    n, a = level.split("x")
    scene = flexdyn.load_scene(SCENE, **{"solid.elements": int(n), "solid.section_elements": int(a),
                                         "output.plot": False})
    clock = lambda: (time.process_time(), time.perf_counter())  # noqa: E731
    start = clock()
    solid = build_model(scene, "solid", build_motion(scene))
    stages = {"setup": _stage(start, clock())}
    names = iter(STAGES)
    name, last = next(names)
    began, iterations = clock(), 0

    def progress(message):
        nonlocal name, last, began, iterations
        if "by preconditioned CG:" in message:  # a block CG solve: its iterations (the base: the block's)
            iterations += int(message.split(" iterations")[0].rsplit(" ", 1)[1])
        if last is not None and last in message:
            now = clock()
            stages[name] = {**_stage(began, now), "cg": iterations}
            name, last = next(names)
            began, iterations = now, 0

    basis.build_basis(solid, 4, "static", speed=6.0, solver="iterative", progress=progress)
    stages[name] = {**_stage(began, clock()), "cg": iterations}
    stages["total"] = _stage(start, clock())
    print(json.dumps({"ndof": solid.ndof, "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6,
                      "stages": stages}))


def _stage(a, b):
    return {"cpu": b[0] - a[0], "wall": b[1] - a[1]}


def build(tree, level):
    environment = {**os.environ, "PYTHONPATH": str(tree), "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
                   "MKL_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", level],
                         cwd=tree, env=environment, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main(argv):
    if argv[:1] == ["--child"]:
        return child(argv[1])
    base = argv[argv.index("--base") + 1] if "--base" in argv else "main"
    head = argv[argv.index("--head") + 1] if "--head" in argv else "HEAD"
    levels = [a for a in argv if "x" in a and not a.startswith("--") and a not in (base, head)] or ["80x4"]
    names = ["setup"] + [s for s, _ in STAGES] + ["total"]
    print(f"{'level':>6} {'tree':>8} {'unknowns':>9} {'RSS GB':>7} " + " ".join(f"{s + ' cpu/wall s (cg)':>27}"
                                                                            for s in names))
    with tempfile.TemporaryDirectory() as folder:
        trees = []
        for commit in (base, head):
            tree = Path(folder) / commit.replace("/", "_")
            tree.mkdir()
            archive = subprocess.run(["git", "archive", commit], cwd=ROOT, check=True, capture_output=True).stdout
            subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True)
            label = subprocess.run(["git", "rev-parse", "--short", commit], cwd=ROOT, check=True, capture_output=True,
                                   text=True).stdout.strip()
            trees.append((label, tree))
        for level in levels:
            for label, tree in trees:
                result = build(tree, level)
                cells = []
                for s in names:
                    stage = result["stages"][s]
                    cg = f" ({stage['cg']})" if "cg" in stage else ""
                    cells.append(f"{stage['cpu']:.1f}/{stage['wall']:.1f}{cg}".rjust(27))
                print(f"{level:>6} {label:>8} {result['ndof']:9d} {result['rss']:7.2f} " + " ".join(cells), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
