"""One Newton iteration's work on one large level, stage by stage, under a memory watchdog.

    python benchmarks/bench_large_iteration.py LEVEL BACKEND [--memory-limit 14] [--iterations 40]
    python benchmarks/bench_large_iteration.py 400x10x10 gmres-amg     # 1,058,400 unknowns
    python benchmarks/bench_large_iteration.py 320x6x6 pardiso
    python benchmarks/bench_large_iteration.py 160x6x6 gmres-sections  # gmres-pmg: the linear elements' coarse space
    python benchmarks/bench_large_iteration.py 400x10x10 none          # set-up, residual, tangent only

Example 1's beam refined (Hex2, full clamp; the levels of bench_scale.py): the set-up, one
residual, one residual with its tangent, the back end's factorization (or preconditioner build)
and one solve (GMRES-AMG: ``--iterations`` preconditioned GMRES iterations, one cycle; the other
GMRES back ends to a relative residual of 1e-8, with their iterations and refreshes), each
printed as a JSON line with its time and the peak resident memory so far (VmHWM), so that a
level killed by the watchdog still shows how far it came.  The back end ``none`` stops after the
tangent (the set-up's and the evaluations' own memory).  The job runs in a child process
that the parent kills above ``--memory-limit`` GB resident (the machine's memory is shared).
"""

import argparse
import json
import subprocess
import sys
import time

import numpy as np

from bench_scale import STEP, load, peak_gb, rss_gb


def stages(level, name, iterations):
    """The child: print a JSON line after each stage."""
    from scipy.sparse.linalg import LinearOperator, gmres

    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.registry import build_model
    from flexdyn.solvers import linear

    out = {"level": level, "backend": name}

    def stage(key, start):
        out[f"{key}_s"], out[f"{key}_gb"] = time.perf_counter() - start, peak_gb()
        out[f"{key}_rss_gb"] = rss_gb("self")  # resident now: what the stage keeps
        print(json.dumps(out), flush=True)

    start = time.perf_counter()
    scene = load(level)
    model = build_model(scene, "solid", build_motion(scene))
    out["dofs"] = model.ndof
    stage("setup", start)
    z = np.zeros(model.ndof)
    start = time.perf_counter()
    model.evaluate(5.0, z, z, z, STEP * STEP / 4, STEP / 2, 1.0, tangent=False)
    stage("residual", start)
    start = time.perf_counter()
    _, J = model.evaluate(5.0, z, z, z, STEP * STEP / 4, STEP / 2, 1.0)
    out["nnz"] = J.nnz
    stage("tangent", start)
    if name == "none":
        return
    b = np.random.default_rng(0).normal(size=model.ndof)
    solver = {"gmres-amg": linear.AMG, "gmres-pmg": lambda: linear.GMRES(
        direct=linear.TwoLevel("linear"), threshold=linear.TwoLevel.THRESHOLD)}.get(name, lambda: linear.make(name, J))()
    solver.near_nullspace(model.rigid_body_modes())
    solver.coarse_space(model.coarse_prolongation)
    start = time.perf_counter()
    solver.factorize(J)
    stage("build", start)
    start = time.perf_counter()
    if name == "gmres-amg":  # a capped cycle, to see the rate, not GMRES's refresh-and-raise
        count = [0]
        x, _ = gmres(J, b, M=LinearOperator(J.shape, matvec=solver.solve), rtol=1e-8, restart=iterations,
                     maxiter=1, callback=lambda _: count.__setitem__(0, count[0] + 1), callback_type="pr_norm")
        out["iterations"] = count[0]
    elif isinstance(solver, linear.GMRES):  # to 1e-8, refreshed (and raising) past its threshold
        try:
            x = solver.solve(b)
        except np.linalg.LinAlgError:
            x = np.zeros_like(b)
        out.update(iterations=solver.stats.iterations, refreshes=solver.stats.refreshes,
                   coarse_unknowns=solver.direct.summary().get("coarse_unknowns"))
    else:
        x = solver.solve(b)
    out["residual"] = float(np.linalg.norm(J @ x - b) / np.linalg.norm(b))
    stage("solve", start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("level")
    parser.add_argument("backend")
    parser.add_argument("--memory-limit", type=float, default=14.0, metavar="GB")
    parser.add_argument("--iterations", type=int, default=40)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        stages(args.level, args.backend, args.iterations)
        return
    command = [sys.executable, __file__, args.level, args.backend, "--iterations", str(args.iterations), "--child"]
    with subprocess.Popen(command) as job:
        peak = 0.0
        while job.poll() is None:
            peak = max(peak, rss_gb(job.pid))
            if peak > args.memory_limit:
                job.kill()
                print(f"{args.level}: killed at {peak:.1f} GB resident (limit {args.memory_limit} GB)")
                sys.exit(1)
            time.sleep(0.2)
    sys.exit(job.returncode)


if __name__ == "__main__":
    main()
