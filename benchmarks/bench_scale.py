"""Solid runs as the mesh grows: a ladder of Example 1's beam refined (Hex2, full clamp).

    python benchmarks/bench_scale.py [--levels 80x3x3 160x4x4 160x6x6] [--run 160x4x4] [--manoeuvre 20x1x1]
                                     [--backends ...] [--memory-limit 14] [--plot benchmarks/scale.png]
    python benchmarks/bench_scale.py --levels 400x10x10 --backends gmres-amg --run   # the 10^6 level
    python benchmarks/bench_scale.py --summary RUN/summary.json

For each level, in a fresh subprocess (so that its peak memory is its own): the
set-up, one residual, one residual with its tangent (at the undeformed state,
with the coefficients of a dt = 0.01 s Newmark step at t = 5 s of the spin-up),
and each linear back end's factorization (or preconditioner build) and solve,
with the relative residual it reaches; then the peak resident memory (VmHWM).
``--manoeuvre LEVEL`` counts the same a step over the whole 0-20 s run on a
small level and estimates the full run on the ladder's largest level from
those counts (the 20 s run on 150k+ unknowns itself is not run).
``--run`` adds "set-up plus five steps" of Example 1 on that level with each
back end, counting residual evaluations, tangents, solves and factorizations,
and compares the wall time with the cost model
``residuals x residual + tangents x tangent + solves x solve + factorizations x factorization``.
Back ends whose package is missing are left out; SuperLU is left out above
``--superlu-limit`` unknowns (minutes a factorization); a level whose process passes
``--memory-limit`` GB resident is killed and reported so.  400x10x10 has 1,058,400 unknowns.

``--summary RUN/summary.json`` prints a finished (or interrupted) run's own cost model
from the counts and times it records (``evaluations`` and ``linear_solver``) and the
ratio of its time stepping (wall time less set-up) to that model.
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np

SCENE = "examples/weng1992_ex1.toml"
STEP = 0.01
BACKENDS = ("superlu", "superlu-colamd", "superlu-rcm", "pardiso", "gmres-symmetric", "gmres-amg")
# superlu: MMD (the modes' ordering); superlu-colamd: auto's for stepping from linear.LARGE unknowns


def peak_gb():
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmHWM"):
                return int(line.split()[1]) / 1e6
    return float("nan")


def load(level, extra=()):
    import flexdyn

    n, a, b = (int(x) for x in level.split("x"))
    assert a == b, "square sections: elements across x elements across"
    return flexdyn.load_scene(SCENE, overrides=[f"solid.elements={n}", f"solid.section_elements={a}",
                                                'solid.clamp="full"', "output.plot=false", *extra])


def solver(name):
    from flexdyn.solvers import linear

    if name.startswith("superlu"):  # "superlu" is the minimum-degree ordering, whatever the default
        return linear.SuperLU(ordering={"superlu": "MMD_AT_PLUS_A", "superlu-colamd": "COLAMD",
                                        "superlu-rcm": "RCM"}[name])
    return linear.make(name, None)


def installed(name):
    from flexdyn.solvers import linear

    try:
        solver(name)
    except linear.NotInstalled:
        return False
    return True


def timed(f):
    start = time.perf_counter()
    out = f()
    return out, time.perf_counter() - start


def operations(level, superlu_limit, backends=BACKENDS):
    """One level's costs with each of ``backends`` (run in its own process)."""
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.registry import build_model

    scene = load(level)
    model, setup = timed(lambda: build_model(scene, "solid", build_motion(scene)))
    z = np.zeros(model.ndof)
    cq, cv = STEP * STEP / 4, STEP / 2
    (r, J), tangent = timed(lambda: model.evaluate(5.0, z, z, z, cq, cv, 1.0))
    _, residual = timed(lambda: model.evaluate(5.0, z, z, z, cq, cv, 1.0, tangent=False))
    b = np.random.default_rng(0).normal(size=model.ndof)
    out = {"level": level, "dofs": model.ndof, "nnz": J.nnz, "setup_s": setup, "residual_s": residual,
           "tangent_s": tangent, "backends": {}}
    for name in backends:
        if not installed(name) or (name.startswith("superlu") and model.ndof > superlu_limit):
            continue
        s = solver(name)
        s.near_nullspace(model.rigid_body_modes())  # AMG's; the others ignore it
        _, factorize = timed(lambda: s.factorize(J))
        try:
            x, solve = timed(lambda: s.solve(b))
        except np.linalg.LinAlgError:  # GMRES-AMG stalls on the slender meshes: recorded, not hidden
            x, solve = np.full_like(b, np.nan), float("nan")
        out["backends"][name] = {"factorize_s": factorize, "solve_s": solve, "iterations": s.stats.iterations,
                                 "residual": float(np.linalg.norm(J @ x - b) / np.linalg.norm(b))}
        del s
    out["peak_gb"] = peak_gb()
    return out


class Counted:
    """A model whose residual and tangent evaluations are counted."""

    def __init__(self, model):
        self.model, self.residuals, self.tangents = model, 0, 0

    def __getattr__(self, name):
        return getattr(self.model, name)

    def evaluate(self, *args, tangent=True):
        self.residuals += 1
        self.tangents += bool(tangent)
        return self.model.evaluate(*args, tangent=tangent)


def five_steps(level, name, end=0.05):
    """Set-up plus five steps of Example 1 from rest (or up to ``end``; run in its own process)."""
    from flexdyn.kinematics.scene_motion import build_motion
    from flexdyn.models.registry import build_model
    from flexdyn.solvers.integrator import Scheme, StepStats, integrate

    start = time.perf_counter()
    scene = load(level, [f"time.end={end}", f"time.step={STEP}"])
    model = Counted(build_model(scene, "solid", build_motion(scene)))
    setup = time.perf_counter() - start
    stats, s = StepStats(), name if name == "auto" else solver(name)  # auto: integrate's make on the mass matrix
    for _ in integrate(model, Scheme.from_scene(scene.integrator), np.zeros(model.ndof), np.zeros(model.ndof),
                       0.0, scene.time.end, scene.time.step, scene.integrator.tolerance,
                       scene.integrator.max_iterations, stats=stats, linear=s):
        pass
    wall = time.perf_counter() - start
    return {"level": level, "solver": name, "dofs": model.ndof, "setup_s": setup, "steps_s": wall - setup, "wall_s": wall,
            "steps": stats.steps, "step_reductions": stats.step_reductions,
            "newton_iterations": stats.newton_iterations, "residuals": model.residuals,
            "tangents": model.tangents, "peak_gb": peak_gb(), **stats.linear_solver}


def rss_gb(pid):
    """Resident memory of process ``pid`` (GB), 0 once it has gone."""
    try:
        with open(f"/proc/{pid}/status") as status:
            return next(int(line.split()[1]) for line in status if line.startswith("VmRSS")) / 1e6
    except (OSError, StopIteration):
        return 0.0


def child(args, limit_gb=None):
    """Run one job in a subprocess and return its JSON line; above ``limit_gb`` of resident memory
    the job is killed and None returned (the machine's memory is shared)."""
    command = [sys.executable, __file__, "--child", json.dumps(args)]
    with subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ) as job:
        while limit_gb and job.poll() is None:
            if rss_gb(job.pid) > limit_gb:
                job.kill()
                job.wait()
                print(f"{args['level']}: killed above {limit_gb} GB resident", flush=True)
                return None
            time.sleep(0.2)
        stdout, stderr = job.communicate()
    if job.returncode != 0:
        raise RuntimeError(stderr)
    return json.loads(stdout.strip().splitlines()[-1])


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    n = np.array([r["dofs"] for r in rows], float)
    for key, label in (("residual_s", "residual"), ("tangent_s", "residual + tangent"), ("setup_s", "set-up")):
        ax.loglog(n, [r[key] for r in rows], "o-", label=label)
    for name in BACKENDS:
        have = [r for r in rows if name in r["backends"]]
        if have:
            ax.loglog([r["dofs"] for r in have], [r["backends"][name]["factorize_s"] for r in have], "s--",
                      label=f"{name} factorization")
    ax2 = ax.twinx()
    ax2.loglog(n, [r["peak_gb"] for r in rows], "k:", label="peak memory (GB, right)")
    ax2.set_ylabel("peak memory (GB)")
    ax.set_xlabel("unknowns")
    ax.set_ylabel("wall time (s)")
    ax.set_title("Example 1's beam refined, Hex2 (2 shared cores)")
    lines = ax.get_legend_handles_labels()
    extra = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + extra[0], lines[1] + extra[1], fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def manoeuvre(level, solvers, largest):
    """Per-step counts over 0-20 s on a small level, and the full run's estimate on the largest level."""
    print(f"\nExample 1, 0-20 s (dt = {STEP} s) on {level}: counts a step, and the estimate at "
          f"{largest['level']} ({largest['dofs']:,} unknowns) from its per-operation costs above:\n")
    print("| solver | steps | halvings | residuals/step | tangents/step | solves/step | factorizations/step | "
          "GMRES its/solve | estimate at the largest level h |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in solvers:
        if not installed(name):
            continue
        s = child({"kind": "run", "level": level, "solver": name, "end": 20.0})
        n = s["steps"]
        est = float("nan")
        if name in largest["backends"]:
            b = largest["backends"][name]
            per_solve = b["solve_s"] / max(1, b["iterations"]) * max(1, s["iterations"] / max(1, s["solves"]))
            est = ((s["residuals"] - s["tangents"]) * largest["residual_s"] + s["tangents"] * largest["tangent_s"]
                   + s["solves"] * per_solve + s["factorizations"] * b["factorize_s"]) / 3600
        print(f"| {name} | {n} | {s['step_reductions']} | {s['residuals'] / n:.2f} | {s['tangents'] / n:.2f} | "
              f"{s['solves'] / n:.2f} | {s['factorizations'] / n:.3f} | "
              f"{s['iterations'] / max(1, s['solves']):.1f} | {est:.2f} |", flush=True)


def cost_model(path):
    """Print the cost model of a run from its summary.json and the ratio of its stepping time to it."""
    with open(path) as f:
        s = json.load(f)
    work, lin = s["evaluations"], s["linear_solver"]
    rows = [("residuals (no tangent)", work["residuals"], work["residual_s"]),
            ("residuals with tangent", work["tangents"], work["tangent_s"]),
            ("solves", lin["solves"], lin["solve_s"]), ("factorizations", lin["factorizations"], lin["factorize_s"])]
    if work.get("turns"):  # kept factors in co-rotated frames (flexdyn.solvers.corotation)
        rows.append(("frames and turns of kept factors", work["turns"], work["turn_s"]))
    steps = max(1, s["steps"])
    print(f"{path}: {s['dofs']:,} unknowns, {s['steps']} steps to t = {s['t']:g} s ({s['status']}), "
          f"{s['newton_iterations']} Newton iterations, {s['step_reductions']} step reductions\n")
    print("| operation | count | a step | total s | mean s |")
    print("|---|---|---|---|---|")
    for name, count, total in rows:
        print(f"| {name} | {count} | {count / steps:.2f} | {total:.1f} | {total / max(1, count):.3f} |")
    model = sum(total for _, _, total in rows)
    stepping = s["wall_s"] - s["setup_s"]
    print(f"\nwall {s['wall_s']:.1f} s = set-up {s['setup_s']:.1f} s + stepping {stepping:.1f} s "
          f"({stepping / steps:.2f} s a step); cost model {model:.1f} s; stepping / model = {stepping / model:.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", nargs="+", default=["80x3x3", "160x4x4", "160x6x6"])
    parser.add_argument("--run", nargs="*", default=["160x4x4"], help="levels for set-up plus five steps")
    parser.add_argument("--solvers", nargs="+", default=["superlu", "superlu-rcm", "pardiso", "gmres-symmetric"],
                        help="back ends of the five-step runs")
    parser.add_argument("--manoeuvre-solvers", nargs="+", default=["superlu-rcm", "gmres-symmetric"])
    parser.add_argument("--superlu-limit", type=int, default=200_000)
    parser.add_argument("--backends", nargs="+", default=list(BACKENDS), choices=BACKENDS,
                        help="back ends of the ladder (e.g. gmres-amg alone on the 10^6 level 400x10x10)")
    parser.add_argument("--memory-limit", type=float, default=14.0, metavar="GB",
                        help="kill a level's process above this resident memory (the machine is shared)")
    parser.add_argument("--manoeuvre", default=None, metavar="LEVEL",
                        help="count residuals, tangents, solves and factorizations a step over Example 1's "
                             "0-20 s on this (small) level, and estimate the full run on the ladder's largest")
    parser.add_argument("--plot", default=None)
    parser.add_argument("--summary", default=None, metavar="SUMMARY_JSON",
                        help="print a run's cost model and its ratio from its summary.json, and stop")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.summary:
        cost_model(args.summary)
        return
    if args.child:
        job = json.loads(args.child)
        out = operations(job["level"], job["limit"], job["backends"]) if job["kind"] == "ops" else five_steps(
            job["level"], job["solver"], job.get("end", 0.05))
        print(json.dumps(out))
        return
    print(f"# {time.strftime('%Y-%m-%d %H:%M')}, {platform.machine()}, {os.cpu_count()} cores (shared), "
          f"Python {platform.python_version()}, numpy {np.__version__}, load average "
          f"{os.getloadavg()[0]:.1f}")
    rows = []
    print("\n| mesh | unknowns | set-up s | residual s | residual + tangent s | " +
          " | ".join(f"{b} factor s / solve s" for b in BACKENDS) + " | peak GB |")
    print("|---|---|---|---|---|" + "---|" * len(BACKENDS) + "---|")
    for level in args.levels:
        r = child({"kind": "ops", "level": level, "limit": args.superlu_limit, "backends": args.backends},
                  args.memory_limit)
        if r is None:
            continue
        rows.append(r)
        cells = []
        for b in BACKENDS:
            x = r["backends"].get(b)
            cells.append("" if x is None else f"{x['factorize_s']:.2f} / {x['solve_s']:.3f}"
                         + (f" ({x['iterations']} its)" if x["iterations"] else ""))
        print(f"| {level} | {r['dofs']:,} | {r['setup_s']:.2f} | {r['residual_s']:.3f} | {r['tangent_s']:.2f} | "
              + " | ".join(cells) + f" | {r['peak_gb']:.2f} |", flush=True)
    worst = max(x["residual"] for r in rows for x in r["backends"].values())
    print(f"\nlargest relative residual of a solve: {worst:.1e}")
    if args.plot:
        plot(rows, args.plot)
    costs = {r["level"]: r for r in rows}
    if args.manoeuvre:
        manoeuvre(args.manoeuvre, args.manoeuvre_solvers, max(rows, key=lambda r: r["dofs"]))
    for level in args.run:
        print(f"\nSet-up plus five steps of Example 1 (dt = {STEP} s, from rest) at {level}:\n")
        print("| solver | set-up s | five steps s | total s | Newton its | residuals | tangents | solves | "
              "factorizations | GMRES its | cost model s | total / model |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for name in args.solvers:
            if not installed(name):
                continue
            s = child({"kind": "run", "level": level, "solver": name})
            c = costs.get(level)
            model = float("nan")
            if c and name in c["backends"]:
                b = c["backends"][name]
                per_solve = b["solve_s"] / max(1, b["iterations"]) * max(1, s["iterations"] / max(1, s["solves"]))
                model = (s["setup_s"] + (s["residuals"] - s["tangents"]) * c["residual_s"]
                         + s["tangents"] * c["tangent_s"] + s["solves"] * per_solve
                         + s["factorizations"] * b["factorize_s"])
            print(f"| {name} | {s['setup_s']:.1f} | {s['steps_s']:.1f} | {s['wall_s']:.1f} | "
                  f"{s['newton_iterations']} | {s['residuals']} | {s['tangents']} | {s['solves']} | "
                  f"{s['factorizations']} | {s['iterations']} | {model:.1f} | {s['wall_s'] / model:.2f} |",
                  flush=True)


if __name__ == "__main__":
    main()

