"""The reduced solid on meshes of 10^5 unknowns and more (issue 14: offline <= 5 min, 0-20 s <= 5 s).

    python benchmarks/bench_reduced_large.py [--levels 160x6x6] [--modes 4]

Each level is Example 1's beam refined (Hex2, the scene's sliding clamp): ``N x A x A`` is N elements along and
A x A across the section.  For each level, in a fresh subprocess (so that its peak memory is its
own), the reduced model of Example 1's spin-up (``reduced.derivatives = "static"``; 4 modes give
18 coordinates) is built and saved, with the build split into stages:

- solid: the full solid's set-up (mesh, quadrature, mass);
- LU: the factorization of the tangent K at rest;
- eigen: the vibration modes (ARPACK shift-invert on that factorization);
- K, M, loads + derivatives: the tangent and mass at rest, the frame-load responses, their Krylov
  vectors and the static derivatives (two full tangents per mode, one solve per pair);
- orthonormal: the mass Gram-Schmidt;
- tensors: the exact SVK tensors (:func:`flexdyn.models.reduced.tensors.project`);
- rest: the inertia operators, probes and gradients of the reduced model, and saving.

Each stage is given as wall seconds (CPU seconds of this process, all threads).

Then Example 1 (0-20 s) runs on the saved file (``reduced.file``; the run's set-up rebuilds the solid
to check the fingerprint): the loop's wall time (summary wall_s - setup_s), the whole run's CPU time,
and the peak tip v.  The run leaves out the per-step peak stress (``ReducedModel.stress_measure`` set
to None in this process): ``run`` evaluates it on the expanded full field at every step (quadrature
points and the L2-recovered nodal stresses, one sparse solve), which dominates a reduced run on a
large mesh; its cost per step is timed separately (the best of three ``model.peak_stress`` calls),
and so is the largest nodal displacement on the full field (``model.max_displacement``), which the
loop does evaluate every step.

Outside references: the first bending frequency of the reduced model at rest against
Euler-Bernoulli, ``1.8751^2 sqrt(EI / (rho A L^4))`` (shear and the 3D section make it slightly
softer), and the peak tip v against the beam path (Eq. 67) converged: -0.5753 m (benchmarks/RESULTS.md,
"Example 1 converged").
"""

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

SCENE = "examples/weng1992_ex1.toml"
BEAM_PEAK = -0.5753  #: m, the beam path's converged peak tip v (benchmarks/RESULTS.md, "Example 1 converged")


class Stopwatch:
    """Wraps ``module.name`` so that each call's wall and CPU seconds are added to ``self.seconds[label]``
    and ``self.cpu[label]``."""

    def __init__(self):
        self.seconds, self.cpu = {}, {}

    def wrap(self, module, name, label):
        inner = getattr(module, name)

        def timed(*args, **kwargs):
            start, cpu = time.perf_counter(), time.process_time()
            try:
                return inner(*args, **kwargs)
            finally:
                self.seconds[label] = self.seconds.get(label, 0.0) + time.perf_counter() - start
                self.cpu[label] = self.cpu.get(label, 0.0) + time.process_time() - cpu

        setattr(module, name, timed)


def one(level, modes):
    """Build, save and run one level; returns the row as a dict."""
    import flexdyn
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.reduced import basis, model as reduced_model
    from flexdyn.models.reduced.store import save
    from flexdyn.models.registry import build_model

    n, a, b = (int(x) for x in level.split("x"))
    assert a == b, "square sections: elements across x elements across"
    out = Path(tempfile.mkdtemp(prefix="bench_reduced_large_")) / "model.npz"
    overrides = [f"solid.elements={n}", f"solid.section_elements={a}", "output.plot=false",
                 f"reduced.modes={modes}", 'reduced.derivatives="static"']
    scene = flexdyn.load_scene(SCENE, overrides=overrides)
    watch = Stopwatch()
    watch.wrap(basis, "factorize", "LU")
    watch.wrap(basis, "eigsh", "eigen")
    watch.wrap(basis, "_orthonormal", "orthonormal")
    watch.wrap(reduced_model, "build_basis", "basis")
    watch.wrap(reduced_model, "project", "tensors")
    start, cpu = time.perf_counter(), time.process_time()
    solid = build_model(scene, "solid", build_motion(scene))
    watch.seconds["solid"], watch.cpu["solid"] = time.perf_counter() - start, time.process_time() - cpu
    start, cpu = time.perf_counter(), time.process_time()
    model = reduced_model.ReducedModel.build(solid, modes, "static", 0.0)
    save(model, scene, out)
    watch.seconds["reduced"], watch.cpu["reduced"] = time.perf_counter() - start, time.process_time() - cpu
    stages = {}
    for seconds in (watch.seconds, watch.cpu):
        s = dict(seconds)
        first = {"LU": s["LU"], "eigen": s["eigen"], "orthonormal": s["orthonormal"]}
        first["K, M, loads + derivatives"] = s["basis"] - sum(first.values())  # the basis less its named parts
        stage = {"solid": s["solid"], **first, "tensors": s["tensors"],
                 "rest": s["reduced"] - s["basis"] - s["tensors"]}
        for k, value in stage.items():
            stages.setdefault(k, []).append(value)
    build_s = watch.seconds["solid"] + watch.seconds["reduced"]
    build_cpu = watch.cpu["solid"] + watch.cpu["reduced"]
    build_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    frequency, unknowns = float(model.basis.frequencies[0]), solid.ndof
    eta = 0.01 * np.ones(model.ndof)
    stress_s = min(timeit.repeat(lambda: model.peak_stress(eta), number=1, repeat=3))
    largest_s = min(timeit.repeat(lambda: model.max_displacement(eta), number=20, repeat=3)) / 20
    del model, solid
    run_scene = flexdyn.load_scene(SCENE, overrides=overrides + [f'reduced.file="{out}"'])
    reduced_model.ReducedModel.stress_measure = None  # no per-step peak stress in the run (its cost: stress_s)
    cpu = time.process_time()
    result = flexdyn.run(run_scene, model="reduced", progress=False)
    cpu = time.process_time() - cpu
    summary = result.summary
    v = result.probes["tip"][:, 1]
    i = int(np.argmin(v))
    body = scene.body
    ei, rho_a = scene.material.young * body.inertia, scene.material.density * body.area
    euler = 1.8751041 ** 2 * np.sqrt(ei / (rho_a * body.length ** 4))
    os.remove(out)
    out.parent.rmdir()
    return {"level": level, "unknowns": unknowns, "N": summary["dofs"],
            "stages": stages, "build_s": build_s, "build_cpu_s": build_cpu, "build_rss_gb": build_rss,
            "rss_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6,
            "run_setup_s": summary["setup_s"], "loop_s": summary["wall_s"] - summary["setup_s"], "run_cpu_s": cpu,
            "status": summary["status"], "stress_s": stress_s, "largest_s": largest_s, "steps": len(result.t) - 1,
            "peak": float(v[i]), "t_peak": float(result.t[i]),
            "f1": frequency, "f1_euler": euler}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", nargs="+", default=["160x6x6"])
    parser.add_argument("--modes", type=int, default=4)
    parser.add_argument("--one", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.modes)))
        return
    print(f"# {SCENE} refined (Hex2, sliding clamp), reduced.modes = {args.modes}, derivatives static; "
          f"{platform.node()}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start")
    rows = []
    for level in args.levels:
        done = subprocess.run([sys.executable, __file__, "--one", level, "--modes", str(args.modes)],
                              capture_output=True, text=True, check=True)
        rows.append(json.loads(done.stdout.strip().splitlines()[-1]))
        print(f"# {level} done, load average {os.getloadavg()[0]:.1f}", flush=True)
    names = list(rows[0]["stages"])
    print("| mesh | unknowns | N | " + " | ".join(f"{k} s" for k in names) + " | build s | build peak RSS GB "
          "| run set-up s | loop 0-20 s (wall s) | peak stress s/step (steps) | max displacement ms/step "
          "| run cpu s | peak RSS GB | peak tip v (m) | vs beam | f1 (rad/s) | vs Euler-Bernoulli | status |")
    print("|---" * (len(names) + 17) + "|")
    for r in rows:
        stages = " | ".join("{:.1f} ({:.1f})".format(*r["stages"][k]) for k in names)
        print(f"| {r['level']} | {r['unknowns']} | {r['N']} | {stages} | {r['build_s']:.0f} ({r['build_cpu_s']:.0f}) "
              f"| {r['build_rss_gb']:.2f} | {r['run_setup_s']:.1f} | {r['loop_s']:.2f} "
              f"| {r['stress_s']:.3f} ({r['steps']}) | {1e3 * r['largest_s']:.2f} | {r['run_cpu_s']:.1f} "
              f"| {r['rss_gb']:.2f} | {r['peak']:.5f} | {r['peak'] / BEAM_PEAK - 1:+.2%} "
              f"| {r['f1']:.5f} | {r['f1'] / r['f1_euler'] - 1:+.3%} | {r['status']} |")
    print(f"# load average at the end {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
