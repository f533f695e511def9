"""The reduced solid on meshes of 10^5 unknowns and more (issue 14: offline <= 5 min, 0-20 s <= 5 s).

    python benchmarks/bench_reduced_large.py [--levels 160x6x6] [--modes 4] [--file F.npz] [--no-stress] [--verify]
        [--against SRC --against-file G.npz]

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

Each stage is given as wall seconds (CPU seconds of this process, all threads).  With ``--file`` (one
level) a file that exists is reused (no build: the stages are not printed) and a new one is kept.

Then Example 1 (0-20 s) runs on the saved file (``reduced.file``; the run's set-up reads the file, its
arrays' hash and what the outputs read of the solid, and builds no solid) twice: as the user gets it (the history, the largest nodal displacement of
the full field and the solid's peak stress, quadrature points and L2-recovered nodes, at every
output step; on these meshes :meth:`flexdyn.models.reduced.outputs.PeakStress._screened`: the states
checked at every node by the recovered strain (``PeakStress._checked``, from a file of format 5 on) or recovered
in full, the solves of the global L2 recovery (``SolidModel.recovered``: none for the state at rest, whose
stresses are zero, none from a file of format 5 on), the patch solves of the watched rows
(``recovery.LocalRows._solve``) and their seconds, and the states whose watched nodes were evaluated are
counted; the seconds of reading the file (``store.load``) and of checking its arrays (``store.changed``; before
format 6 ``store.array_hash``) too), and without the peak stress (``ReducedModel.stress_measure`` set to None; ``--no-stress`` runs only this one).  For each: the loop's wall time (summary wall_s - setup_s) and the run's CPU
time.  Per state, timed apart (the best of three) on the run's states (the compiled loop's, 0-20 s): the
quadrature-point stresses of one state (``PeakStress._qp_stresses``), the nodal recovery of one state
(``PeakStress._nodal``, one sparse solve; the factorization of the scalar mass it solves with, made once
in the run's loop, is timed apart), the largest displacement of all the run's states per state
(``max_displacement_history``), and the same two outputs by the full solid on the expanded field
(``SolidModel.peak_stress``, the node-by-node largest ``|u|``), what the run cost per step before; one
state is the one farthest from rest.

With ``--against SRC --against-file G.npz`` the same level is run, in the same session, by another version
of the code (``SRC``: a source tree, e.g. ``git archive 0c6f66c | tar -x -C SRC``, its own bench script) on
its own saved file, and its row printed first: main's figures beside this version's.

With ``--verify`` the peak stress of the run's states is checked against the solid's own
``SolidModel.peak_stress`` on the expanded field, state by state, on the 81 states around the one found
and every 50th state (about a second a state at 162k).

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
        self.seconds, self.cpu, self.calls = {}, {}, {}

    def wrap(self, module, name, label):
        inner = getattr(module, name)

        def timed(*args, **kwargs):
            start, cpu = time.perf_counter(), time.process_time()
            try:
                return inner(*args, **kwargs)
            finally:
                self.seconds[label] = self.seconds.get(label, 0.0) + time.perf_counter() - start
                self.cpu[label] = self.cpu.get(label, 0.0) + time.process_time() - cpu
                self.calls[label] = self.calls.get(label, 0) + 1

        setattr(module, name, timed)


def build(level, modes, overrides, out):
    """Build and save one level's reduced model to ``out``; returns the stages, the build's wall and CPU
    seconds and its peak RSS (GB)."""
    import flexdyn
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.reduced import basis, model as reduced_model
    from flexdyn.models.reduced.store import save
    from flexdyn.models.registry import build_model

    scene = flexdyn.load_scene(SCENE, overrides=overrides)
    watch = Stopwatch()
    watch.wrap(basis, "factorize", "LU")
    watch.wrap(basis, "lowest_modes", "eigen")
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
    return {"stages": stages, "build_s": watch.seconds["solid"] + watch.seconds["reduced"],
            "build_cpu_s": watch.cpu["solid"] + watch.cpu["reduced"],
            "build_rss_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6}


def best(f, number=1):
    """The best of three timings of ``number`` calls of ``f``, per call (s)."""
    return min(timeit.repeat(f, number=number, repeat=3)) / number


def one(level, modes, file=None, stress=True, verify=False):
    """Build (or reuse ``file``), save and run one level; returns the row as a dict."""
    import flexdyn
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.reduced import model as reduced_model, outputs
    from flexdyn.models.registry import build_model
    from flexdyn.models.solid import SolidModel
    from flexdyn.solvers import newton
    from flexdyn.solvers.blocks import integrate_blocks
    from flexdyn.solvers.integrator import Scheme

    n, a, b = (int(x) for x in level.split("x"))
    assert a == b, "square sections: elements across x elements across"
    out = Path(file) if file else Path(tempfile.mkdtemp(prefix="bench_reduced_large_")) / "model.npz"
    overrides = [f"solid.elements={n}", f"solid.section_elements={a}", "output.plot=false",
                 f"reduced.modes={modes}", 'reduced.derivatives="static"',
                 "reduced.speed=0.0"]  # the speed build() takes the basis at, so that the file's recipe says so
    row = build(level, modes, overrides, out) if not out.is_file() else {"stages": None}
    run_scene = flexdyn.load_scene(SCENE, overrides=overrides + [f'reduced.file="{out}"'])
    model = build_model(run_scene, "reduced", build_motion(run_scene))
    frequency, unknowns = float(model.basis.frequencies[0]), model.solid.ndof
    q0, v0 = model.initial_state()
    states = np.concatenate([b.q for b in integrate_blocks(model, Scheme.from_scene(run_scene.integrator), q0, v0, 0.0,
                                                           run_scene.time.end, run_scene.time.step,
                                                           weights=newton.weights(model.coordinate_scales))])
    eta = states[np.argmax(np.abs(states).sum(axis=1))][None]  # the state farthest from rest
    if hasattr(model.solid, "built_for"):  # a saved model's solid: built here, for the brute force and the timings
        model.solid.solid("the benchmark's brute force")
    start = time.perf_counter()
    model.solid._recovery()  # the recovery's factorization of the scalar mass, which main's run made in its loop
    row["factor_s"] = time.perf_counter() - start
    if verify:  # the screened peak against the solid's, state by state, around it and every 50th state
        k, value, _ = model.largest_peak_stress(states, 0.0)
        checked = sorted(set(range(max(0, k - 40), min(len(states), k + 41))) | set(range(0, len(states), 50)))
        brute = np.array([model.solid.peak_stress(model.expand(states[j]))[0] for j in checked])
        row["verified"] = {"states": len(checked), "first largest": int(checked[int(np.argmax(brute))]), "found": k,
                           "relative difference": float(value / brute.max() - 1.0)}
    sigma = model._stress._qp_stresses(eta)[0]
    block = states
    row.update(qp_s=best(lambda: model._stress._qp_stresses(eta)), recovery_s=best(lambda: model._stress._nodal(sigma)),
               largest_s=best(lambda: model.max_displacement_history(block)) / len(block),
               solid_stress_s=best(lambda: model.solid.peak_stress(model.expand(eta[0]))),
               solid_largest_s=best(lambda: np.linalg.norm(model.solid.field(model.expand(eta[0])), axis=1).max(), 5))
    del model
    runs, counts = {}, {}
    for name, method in (("recovered", outputs.PeakStress._peak), ("watched", outputs._Watch.values),
                         ("checked", getattr(outputs.PeakStress, "_checked", None))):
        if method is None:  # another version's code
            continue

        def counted(self, q, *memo, method=method, name=name):
            counts[name] = counts.get(name, 0) + (1 if q.ndim == 1 else len(q))
            return method(self, q, *memo)
        setattr(outputs._Watch if name == "watched" else outputs.PeakStress, method.__name__, counted)
    seconds = Stopwatch()
    try:
        from flexdyn.models.reduced import recovery, store
        seconds.wrap(recovery.LocalRows, "_solve", "patch_s")
    except ImportError:  # another version's code
        from flexdyn.models.reduced import store
    seconds.wrap(store, "load", "load_s")
    seconds.wrap(store, "changed" if hasattr(store, "changed") else "array_hash", "check_s")  # main's: a hash
    solid_recovered = SolidModel.recovered

    def solved(self, values):  # the L2 recoveries solved for, one state's six stress components each
        counts["solves"] = counts.get("solves", 0) + 1
        return solid_recovered(self, values)
    SolidModel.recovered = solved
    for with_stress in (True, False) if stress else (False,):
        if not with_stress:
            reduced_model.ReducedModel.stress_measure = None  # no peak stress in the run
        cpu = time.process_time()
        result = flexdyn.run(run_scene, model="reduced", progress=False)
        runs[with_stress] = result, time.process_time() - cpu
        if with_stress:
            counts.update(seconds.seconds)
            counts["patches"] = seconds.calls.get("patch_s", 0)
    result = runs[False][0]
    summary = result.summary
    v = result.probes["tip"][:, 1]
    i = int(np.argmin(v))
    body = run_scene.body
    ei, rho_a = run_scene.material.young * body.inertia, run_scene.material.density * body.area
    euler = 1.8751041 ** 2 * np.sqrt(ei / (rho_a * body.length ** 4))
    if not file:
        os.remove(out)
        out.parent.rmdir()
    loops = {k: (r.summary["wall_s"] - r.summary["setup_s"], cpu) for k, (r, cpu) in runs.items()}
    stressed = runs[True][0].summary if stress else {}
    row.update({"level": level, "unknowns": unknowns, "N": summary["dofs"],
                "rss_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6,
                "run_setup_s": summary["setup_s"], "loops": {str(k): v for k, v in loops.items()},
                "status": summary["status"], "steps": len(result.t) - 1,
                "max_von_mises": stressed.get("max_von_mises"), "at": stressed.get("max_von_mises_at"),
                "peak": float(v[i]), "t_peak": float(result.t[i]), "f1": frequency, "f1_euler": euler,
                "counts": counts})
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", nargs="+", default=["160x6x6"])
    parser.add_argument("--modes", type=int, default=4)
    parser.add_argument("--file", help="one level: reuse this saved model, or build and keep it here")
    parser.add_argument("--no-stress", action="store_true", help="only the run without the peak stress")
    parser.add_argument("--verify", action="store_true", help="check the peak stress against the solid's")
    parser.add_argument("--against", help="a source tree of another version of the code, run first on --against-file")
    parser.add_argument("--against-file", help="the other version's saved model (one level)")
    parser.add_argument("--one", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.modes, args.file, not args.no_stress, args.verify)))
        return
    assert not args.file or len(args.levels) == 1, "--file is for one level"
    assert not args.against or (args.against_file and len(args.levels) == 1), "--against: one level, --against-file"
    print(f"# {SCENE} refined (Hex2, sliding clamp), reduced.modes = {args.modes}, derivatives static; "
          f"{platform.node()}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start")
    rows = []
    here = str(Path(__file__).resolve().parents[1])
    versions = ([(args.against, args.against_file, "against")] if args.against else []) + [(here, args.file, "this")]
    for level in args.levels:
        for source, file, code in versions:
            command = [sys.executable, str(Path(source) / "benchmarks" / Path(__file__).name), "--one", level,
                       "--modes", str(args.modes)]
            command += (["--file", file] if file else []) + (["--no-stress"] if args.no_stress else [])
            command += ["--verify"] if args.verify else []
            done = subprocess.run(command, capture_output=True, text=True, check=True, cwd=source,
                                  env={**os.environ, "PYTHONPATH": source})
            rows.append({**json.loads(done.stdout.strip().splitlines()[-1]), "code": code})
            print(f"# {level} ({code}: {source}) done, load average {os.getloadavg()[0]:.1f}", flush=True)
    built = [r for r in rows if r["stages"]]
    if built:
        names = list(built[0]["stages"])
        print("| mesh | unknowns | " + " | ".join(f"{k} s" for k in names) + " | build s | build peak RSS GB |")
        print("|---" * (len(names) + 4) + "|")
        for r in built:
            stages = " | ".join("{:.1f} ({:.1f})".format(*r["stages"][k]) for k in names)
            print(f"| {r['level']} | {r['unknowns']} | {stages} | {r['build_s']:.0f} ({r['build_cpu_s']:.0f}) "
                  f"| {r['build_rss_gb']:.2f} |")
    print("| code | mesh | unknowns | N | run set-up s | loop 0-20 s as run, wall s (run cpu s) | loop without the peak "
          "stress, wall s (cpu s) | per state: qp stresses ms, recovery ms, largest displacement ms | before, per "
          "state: solid peak_stress ms, largest displacement ms | max von Mises (Pa) at t | peak RSS GB "
          "| peak tip v (m) | vs beam | f1 (rad/s) | vs Euler-Bernoulli | status |")
    print("|---" * 16 + "|")
    for r in rows:
        loops = {k: f"{wall:.2f} ({cpu:.1f})" for k, (wall, cpu) in r["loops"].items()}
        at = f"{r['max_von_mises']:.6e} at {r['at']['t']:g} s" if r["max_von_mises"] else "-"
        print(f"| {r['code']} | {r['level']} | {r['unknowns']} | {r['N']} | {r['run_setup_s']:.2f} | {loops.get('True', '-')} "
              f"| {loops['False']} | {1e3 * r['qp_s']:.1f}, {1e3 * r['recovery_s']:.1f}, {1e3 * r['largest_s']:.3f} "
              f"| {1e3 * r['solid_stress_s']:.0f}, {1e3 * r['solid_largest_s']:.2f} | {at} | {r['rss_gb']:.2f} "
              f"| {r['peak']:.5f} | {r['peak'] / BEAM_PEAK - 1:+.2%} "
              f"| {r['f1']:.5f} | {r['f1'] / r['f1_euler'] - 1:+.3%} | {r['status']} |")
    for r in rows:
        c = r["counts"]
        checked = c.get("checked", 0)
        print(f"# {r['level']} ({r['code']}): the peak stress checked {checked} states at every node by the recovered "
              f"strain, recovered {c.get('recovered', 0) - checked} in full ({c.get('solves', 0)} global solves), "
              f"evaluated {c.get('watched', 0)} at the watched nodes, solved {c.get('patches', 0)} patches "
              f"({c.get('patch_s', 0.0):.2f} s); reading the file {c.get('load_s', 0.0):.2f} s, its check "
              f"{c.get('check_s', 0.0):.2f} s; the solid's factorization of the scalar mass (main's run made it in "
              f"the loop) takes {r['factor_s']:.2f} s")
        if "verified" in r:
            print(f"# {r['level']} ({r['code']}): against the solid's peak_stress state by state: {r['verified']}")
    print(f"# load average at the end {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
