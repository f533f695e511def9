"""The overhead of a reduced run: Example 1 from a saved model against the planar beam, same scene and step.

Builds the saved model (``flexdyn reduce``) of examples/weng1992_ex1.toml in a temporary folder, then runs
``flexdyn run --model beam`` and ``--model reduced`` on it over 0-8 s at dt = 0.02 s (the plot off: it costs
both the same), each once to warm the imports and numba's caches and then REPEATS times (--repeats) in this process,
and prints the best wall time of each whole ``flexdyn run`` (the command, not the summary's ``wall_s``), its
ratio, the same for a run in a fresh process (imports of flexdyn.cli excluded, first calls included: the
lazy imports, numba's cache loads; Python's bytecode cached, as an installed package has it), and the largest
items of a cProfile of one reduced run (cumulative time; the CLI's frames left out).
The CPU time of each (``time.process_time``) is printed beside the wall time: on a machine shared with other
work it is the steadier figure.

On a shared machine run it with OPENBLAS_NUM_THREADS=1: two BLAS threads fighting for busy cores make a
3240 x 16 QR take 0.1-0.7 s instead of a millisecond.

    python benchmarks/bench_reduced_overhead.py [--top 15] [--repeats 3] [--set integrator.tangent=fresh ...]
"""

import argparse
import cProfile
import json
import os
import pstats
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from flexdyn.cli import main  # noqa: E402

REPEATS = 3
SPAN = ["--set", "time.end=8", "--set", "time.step=0.02", "--set", "output.plot=false"]


def run(scene, model, out):
    """Wall time (s) of one whole ``flexdyn run``, its summary and its CPU time (s)."""
    start, cpu = time.perf_counter(), time.process_time()
    code = main(["run", str(scene), "--model", model, "--quiet", "--out", str(out), *SPAN])
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    assert code == 0, f"{model}: exit {code}"
    return wall, json.loads((out / "summary.json").read_text()), cpu


FRESH = """
import sys, time
sys.path.insert(0, {root!r})
from flexdyn.cli import main
start, cpu = time.perf_counter(), time.process_time()
code = main(["run", {scene!r}, "--model", {model!r}, "--quiet", "--out", {out!r}, *{span!r}])
print(time.perf_counter() - start, time.process_time() - cpu) if code == 0 else print("exit %d" % code)
"""


def fresh(scene, model, out, bytecode):
    """Wall and CPU times (s) of ``flexdyn run`` as the first call of a new process (its flexdyn.cli import
    excluded), with Python's bytecode cached in the folder ``bytecode`` (as an installed package has it: without
    it, under PYTHONDONTWRITEBYTECODE, each new process compiles flexdyn's sources again, 0.1 s of the reduced
    run's modules)."""
    code = FRESH.format(root=str(ROOT), scene=str(scene), model=model, out=str(out), span=SPAN)
    env = {**os.environ, "PYTHONPYCACHEPREFIX": str(bytecode)}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    return tuple(float(x) for x in done.stdout.split())


def main_(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--top", type=int, default=15, help="profile items printed")
    parser.add_argument("--repeats", type=int, default=REPEATS, help="runs of each kind, the best kept")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a scene override for the reduction and both runs (integrator.tangent=fresh, ...)")
    args = parser.parse_args(argv)
    overrides = [x for pair in args.set for x in ("--set", pair)]
    SPAN[4:4] = overrides  # before output.plot: the reduction takes SPAN[:4 + len(overrides)]
    folder = Path(tempfile.mkdtemp())
    try:
        scene = folder / "ex1.toml"
        shutil.copy(ROOT / "examples" / "weng1992_ex1.toml", scene)
        assert main(["reduce", str(scene), "--quiet", *SPAN[:4 + len(overrides)]]) == 0
        rows = {}
        for model in ("beam", "reduced"):
            run(scene, model, folder / model)  # warm: imports, numba caches
            runs = [run(scene, model, folder / model) for _ in range(args.repeats)]
            rows[model] = (*min(runs, key=lambda r: r[0])[:2], min(r[2] for r in runs))
        print(f"Example 1, 0-8 s, dt 0.02 s, best of {args.repeats} whole runs (plot off), "
              f"{', '.join(args.set) or 'the scene as shipped'}; reduced: {rows['reduced'][1]['dofs']} coordinates")
        print("newton iterations / factorizations: " + ", ".join(
            f"{model} {summary['newton_iterations']} / {summary['factorizations']}" for model, (_, summary, _) in
            rows.items()))
        print(f"{'model':<8} {'run wall s':>11} {'run cpu s':>10} {'summary wall_s':>15} {'setup_s':>8} {'steps':>6}")
        for model, (wall, summary, cpu) in rows.items():
            print(f"{model:<8} {wall:11.3f} {cpu:10.3f} {summary['wall_s']:15.3f} {summary['setup_s']:8.3f} "
                  f"{summary['steps']:6d}")
        print(f"ratio reduced / beam: wall {rows['reduced'][0] / rows['beam'][0]:.2f}, "
              f"cpu {rows['reduced'][2] / rows['beam'][2]:.2f} (goal <= 2)")
        print(f"the reduced run's full solid: {rows['reduced'][1]['reduction'].get('full_solid', 'built')}")
        for model in rows:  # the bytecode written, numba's caches warm
            fresh(scene, model, folder / model, folder / "bytecode")
        first = {model: [fresh(scene, model, folder / model, folder / "bytecode") for _ in range(args.repeats)]
                 for model in rows}
        first = {model: [min(t[i] for t in times) for i in (0, 1)] for model, times in first.items()}
        print(f"in a fresh process (best of {args.repeats}, wall / cpu s): beam {first['beam'][0]:.3f} / "
              f"{first['beam'][1]:.3f}, reduced {first['reduced'][0]:.3f} / {first['reduced'][1]:.3f}, ratio "
              f"{first['reduced'][0] / first['beam'][0]:.2f} / {first['reduced'][1] / first['beam'][1]:.2f}")
        profile = cProfile.Profile()
        profile.enable()
        run(scene, "reduced", folder / "reduced")
        profile.disable()
        print(f"\nprofile of one reduced run, top {args.top} by cumulative time:")
        stats = pstats.Stats(profile)
        entries = sorted(((v[3], v[2], k) for k, v in stats.stats.items()), reverse=True)
        shown = 0
        for cumulative, own, (path, line, name) in entries:
            if path.endswith(("cli.py", "simulate.py")) or name.startswith("<"):
                continue
            print(f"  {cumulative:7.3f} s  (own {own:6.3f})  {Path(path).parent.name}/{Path(path).name}:{line}({name})")
            shown += 1
            if shown == args.top:
                break
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main_()
