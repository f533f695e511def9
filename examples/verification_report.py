"""Verification report: the paper's figures, the solid against the beam, work-precision, in one folder.

    python examples/verification_report.py [--out verification] [--quick] [--workers 2]
                                           [--scheduler ADDRESS] [--docs docs/verification.md]

runs, into ``OUT/``:

1. ``figures/``: the paper's Figs. 6-12 (``examples/paper_figures.py``);
2. ``compare/``: ``flexdyn.analysis.compare`` on Examples 1, 2 and 3, on Example 1 against the solid's
   refinement (elements along the span, both clamps, section elements) next to what shear,
   the shear coefficient and rotary inertia change on the beam;
3. ``study/``: ``flexdyn.analysis.study`` ladders for both paths on each example: each integrator's
   time ladder (observed orders), and a grid of settings against one converged reference per
   path (the beam: 16 modes, Richardson extrapolation of its three finest steps; the solid:
   Richardson of 10, 20, 40 elements at the scene's step plus that step's error, Richardson in
   dt on 10 elements), from which the cheapest setting that reaches 1e-3 m and 1e-5 m comes;
   ``ex<N>.png`` plots error against wall time;
4. ``verification.json`` with every number, and ``verification.md`` written from it (also to
   ``--docs``, with its figures copied next to it into ``img/verification/``).

``--quick`` shortens every span and ladder (seconds instead of many minutes; the numbers then
verify the machinery, not the physics).  Wall times come from worker processes that share
the machine's cores: they carry that contention.  ``--scheduler ADDRESS`` (or
``FLEXDYN_SCHEDULER``) sends the comparisons and the studies' levels to a dask.distributed
cluster instead (:mod:`flexdyn.analysis.executors`; the output folder must be one the workers share).
"""

import argparse
import datetime
import functools
import importlib.util
import json
import math
import shutil
from pathlib import Path

import numpy as np

import flexdyn
from flexdyn.analysis.compare import compare
from flexdyn.analysis.executors import InProcessExecutor, executor_for, owned_executor, run_jobs
from flexdyn.analysis.study import study

HERE = Path(__file__).resolve().parent
TARGETS = (1e-3, 1e-5)

# Example -> scene, probe, overrides (Examples 2 and 3 below their critical speeds: 2.18 and
# 3.2336 rad/s on the converged beam, so that refinement converges one motion, not a bifurcation).
EXAMPLES = {
    1: ("weng1992_ex1.toml", "tip", []),
    2: ("weng1992_ex2.toml", "mid", ["motion.omega=2.0"]),
    3: ("weng1992_ex3.toml", "tip", ["motion.omega=3.0"]),
}
# Steps per example: Examples 2 and 3 reach the asymptotic order 2 only below dt 5 ms (section 3).
FULL = {
    "figure_scale": 1.0,
    "beam_end": {1: 20.0, 2: 20.0, 3: 10.0}, "solid_end": {1: 8.0, 2: 10.0, 3: 5.0},
    "modes": (4, 6, 8, 12), "reference_modes": 16,
    "steps": {1: (0.04, 0.02, 0.01, 0.005, 0.0025), 2: (0.005, 0.0025, 0.00125, 0.000625),
              3: (0.01, 0.005, 0.0025, 0.00125)},
    "reference_steps": {1: (0.005, 0.0025, 0.00125), 2: (0.00125, 0.000625, 0.0003125),
                        3: (0.000625, 0.0003125, 0.00015625)},
    "elements": (10, 20, 40), "compare_elements": {1: (10, 20, 40), 2: (10, 20), 3: (10, 20)},
    "section_elements": 2,
}
QUICK = {
    "figure_scale": 0.05,
    "beam_end": {1: 2.0, 2: 2.0, 3: 2.0}, "solid_end": {1: 0.4, 2: 0.4, 3: 0.4},
    "modes": (4, 6), "reference_modes": 8,
    "steps": {n: (0.04, 0.02, 0.01) for n in (1, 2, 3)},
    "reference_steps": {n: (0.02, 0.01, 0.005) for n in (1, 2, 3)},
    "elements": (2, 4, 8), "compare_elements": {1: (2, 4), 2: (4,), 3: (4,)},
    "section_elements": 2,
}


def _scene(example, *overrides):
    name, _, fixed = EXAMPLES[example]
    return flexdyn.load_scene(HERE / name, overrides=[*fixed, "output.plot=false", *overrides])


def _sibling(name):
    """A module of this folder (``paper_figures``, ``verification_text``), imported, not copied."""
    spec = importlib.util.spec_from_file_location(name, HERE / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _compare_job(args):
    example, overrides, out = args
    result = compare(_scene(example, *overrides), out=out, progress=False, executor=InProcessExecutor())
    return result.summary


def _peak(values):
    """The value of largest magnitude."""
    return float(values[np.abs(values).argmax()])


def _beam_effects(cfg):
    """Example 1's beam on the solid's square section with one effect changed: relative change of peak tip v."""
    from flexdyn.analysis.compare import beam_scene_for

    base = beam_scene_for(_scene(1, f"time.end={cfg['solid_end'][1]}", "time.step=0.02"))
    nu = base.poisson
    variants = {
        "as is (k = 5/6)": [],
        "rotary inertia dropped": ["terms.drop=['rotary_inertia']"],
        "shear deformation dropped (Euler-Bernoulli)": ["terms.drop=['shear']"],
        f"Cowper's k for a square, 10(1+nu)/(12+11nu) = {10 * (1 + nu) / (12 + 11 * nu):.4f}":
            [f"body.shear_coefficient={10 * (1 + nu) / (12 + 11 * nu)!r}"],
    }
    peaks = {name: _peak(flexdyn.run(base.replace(*o), progress=False).probes["tip"][:, 1])
             for name, o in variants.items()}
    ref = peaks["as is (k = 5/6)"]
    return {name: {"peak_v": p, "relative_change": p / ref - 1.0} for name, p in peaks.items()}


def _levelled(values, ratio=2.0):
    """Richardson limit of a quantity on three levels refined by ``ratio`` (None without a clean order)."""
    a, b, c = values[-3:]
    if (a - b) * (b - c) <= 0:
        return None, None
    p = math.log(abs(a - b) / abs(b - c)) / math.log(ratio)
    return c + (c - b) / (ratio**p - 1.0), p


def comparisons(out, cfg, workers, executor=None):
    """``flexdyn.analysis.compare`` on the three examples; on Example 1 against the solid's refinement."""
    dt = ["time.step=0.02"]
    jobs = {}
    for clamp in ("sliding", "full"):
        for n in cfg["compare_elements"][1]:
            jobs[f"ex1-{clamp}-{n}"] = (1, [f"solid.clamp={clamp}", f"solid.elements={n}"])
    mid = cfg["compare_elements"][1][-2]
    jobs[f"ex1-sliding-{mid}-section{cfg['section_elements']}"] = (
        1, ["solid.clamp=sliding", f"solid.elements={mid}", f"solid.section_elements={cfg['section_elements']}"])
    for n in cfg["compare_elements"][2]:
        jobs[f"ex2-{n}"] = (2, [f"solid.elements={n}"])
    for clamp in ("full", "sliding"):
        for n in cfg["compare_elements"][3]:
            jobs[f"ex3-{clamp}-{n}"] = (3, [f"solid.clamp={clamp}", f"solid.elements={n}"])
    args = [(ex, [f"time.end={cfg['solid_end'][ex]}", *dt, *o], (out / name).resolve())
            for name, (ex, o) in jobs.items()]
    with owned_executor(executor, workers) as pool:
        summaries = dict(zip(jobs, run_jobs(pool, _compare_job, args, "comparisons")))
    facts = {}
    for name, s in summaries.items():
        example = jobs[name][0]
        probe = EXAMPLES[example][1]
        c = s["components"][f"{probe}.v"]
        facts[name] = {"example": example, "settings": jobs[name][1], "max_abs": c["max_abs"], "rel_peak": c["rel_peak"], "beam_peak": c["beam_peak"],
                       "solid_dofs": s["solid"]["dofs"], "solid_wall_s": s["solid"]["wall_s"],
                       "beam_wall_s": s["beam"]["wall_s"], "t_end": s["t_end"],
                       "peak_gap": _peak_gap(out / name, probe)}
    sliding = [facts[f"ex1-sliding-{n}"]["peak_gap"] for n in cfg["compare_elements"][1]]
    limit, order = _levelled(sliding) if len(sliding) >= 3 else (None, None)
    return {"runs": facts, "sliding_limit": limit, "sliding_order": order, "beam_effects": _beam_effects(cfg),
            "ex3_modes": _slow_swing()}


def _slow_swing():
    """Example 3's lowest frequency at rest and at the compared speed, and the critical speed (beam)."""
    from flexdyn.analysis.modes import modes

    scene = _scene(3)
    speeds = [0.0, scene.motion.omega, 3.2, 3.4]
    result = modes(scene, omegas=np.array(speeds), count=1)
    w0, w = result.frequencies[:2, 0]
    return {"omega": scene.motion.omega, "w_rest": float(w0), "w": float(w),
            "critical": result.critical["critical_omega"], "amplification": float(w0**2 / (2 * w**2))}


def _peak_gap(folder, probe):
    """Solid's peak v over the beam's peak v, minus one, from compare.csv."""
    with open(folder / "compare.csv") as file:
        header = file.readline().strip().split(",")
    data = np.loadtxt(folder / "compare.csv", delimiter=",", skiprows=1, ndmin=2)
    beam, solid = (data[:, header.index(f"{m}.{probe}.v")] for m in ("beam", "solid"))
    return _peak(solid) / _peak(beam) - 1.0


def _grid_rows(result, setting):
    return [{**row, "setting": f"{setting}, {row['level']}"} for row in result.rows]


def studies(out, cfg, workers, executor=None):
    """Per example and path: orders of each integrator, and a grid of settings against one reference."""
    measure = functools.partial(study, workers=workers, executor=executor)
    facts = {}
    for example in EXAMPLES:
        probe = EXAMPLES[example][1]
        beam_end, solid_end = f"time.end={cfg['beam_end'][example]}", f"time.end={cfg['solid_end'][example]}"
        steps = f"study.steps={list(cfg['steps'][example])}"
        folder = out / f"ex{example}"
        # the beam: each integrator's time ladder, then the grid against 16 modes at Richardson-refined dt
        orders = measure(_scene(example, beam_end, "beam.modes=8", steps), "beam", "integrator",
                         out=folder / "beam-integrators")
        ref = measure(_scene(example, beam_end, f"beam.modes={cfg['reference_modes']}",
                             f"study.steps={list(cfg['reference_steps'][example])}"), "beam", "time",
                      out=folder / "beam-reference")
        beam_ref = folder / "beam-reference" / "reference.csv"
        grid = []
        for n in cfg["modes"]:
            result = measure(_scene(example, beam_end, f"beam.modes={n}", steps), "beam", "time", reference=beam_ref,
                             out=folder / f"beam-modes{n}")
            grid += _grid_rows(result, f"modes {n}")
        beam_floor = [r["error"] for r in ref.rows if r["error"] is not None][-1]
        # the solid: Richardson in the element length at the scene's step, plus the step's error measured
        # by Richardson in time on the coarsest mesh; the grid around it against that reference
        step = _scene(example).time.step
        counts = f"study.counts={list(cfg['elements'])}"
        sref = measure(_scene(example, solid_end, f"time.step={step}", counts), "solid", "space",
                       out=folder / "solid-space")
        stime = measure(_scene(example, solid_end, f"solid.elements={cfg['elements'][0]}", "study.levels=3"),
                        "solid", "time", out=folder / "solid-time")
        t, reference = _solid_reference(sref, stime)
        solid_ref = folder / "solid-reference.csv"
        np.savetxt(solid_ref, np.column_stack([t, reference]), delimiter=",", header=f"t,{probe}.v", comments="",
                   fmt="%.12g")
        sgrid = [{**row, "setting": f"dt {step:g}, {row['level']}",
                  "error": float(np.abs(np.interp(t, sref.targets["space"][0], y) - reference).max())}
                 for row, y in zip(sref.rows, sref.histories)]
        coarse = measure(_scene(example, solid_end, f"time.step={2 * step}", counts), "solid", "space",
                         reference=solid_ref, out=folder / "solid-space-2dt")
        sgrid += _grid_rows(coarse, f"dt {2 * step:g}")
        mid = cfg["elements"][1]
        elements = measure(_scene(example, solid_end, f"time.step={2 * step}", f"solid.elements={mid}",
                                  'study.elements=["hexs2", "tetp2"]'), "solid", "element",
                           reference=solid_ref, out=folder / "solid-elements")
        sgrid += _grid_rows(elements, f"elements {mid}, dt {2 * step:g}")
        # what the reference cannot know: how much the step's error changes from the coarsest mesh to the
        # finest, a third of the change of y(2 dt) - y(dt) (second order)
        change = [np.interp(t, sref.targets["space"][0], y) - yc for y, yc in zip(sref.histories, coarse.histories)]
        solid_floor = float(np.abs(change[-1] - change[0]).max() / 3.0)
        if example == 3:  # the released deflection without rotation: the time orders of a linear system
            released = measure(_scene(example, beam_end, "motion.kind=none", "terms.strain=linear",
                                      "beam.modes=2", steps), "beam", "time", out=folder / "beam-released")
        facts[example] = {
            "probe": probe, "beam_end": cfg["beam_end"][example], "solid_end": cfg["solid_end"][example],
            "beam_orders": orders.orders, "beam_reference": ref.reference["time"], "beam_floor": beam_floor,
            "beam_grid": grid, "solid_reference": f"{sref.reference['space']} (elements), plus the step's error from the "
                               f"{stime.reference['time']} (dt) on {cfg['elements'][0]} elements",
            "solid_floor": solid_floor,
            "solid_space_orders": sref.orders["space"], "solid_time_orders": stime.orders["time"],
            "solid_time_rows": stime.rows, "solid_grid": sgrid,
            "cheapest": {path: {str(target): _cheapest(rows, target, floor) for target in TARGETS}
                         for path, rows, floor in (("beam", grid, beam_floor), ("solid", sgrid, solid_floor))},
        }
        if example == 3:
            facts[example]["released"] = released.orders["time"]
        _plot(folder.with_suffix(".png"), example, grid, sgrid, probe)
    return facts


def _solid_reference(space, time):
    """The space ladder's Richardson limit at its step plus the step's error on the coarsest mesh:
    ``R_h(dt) + (R_dt(coarse) - y_coarse(dt))``, on the time ladder's base (every second step)."""
    t, time_limit = time.targets["time"]
    at_step = time.histories[1]  # the coarsest mesh at the space ladder's step
    return t, np.interp(t, *space.targets["space"]) + (time_limit - at_step)


def _cheapest(rows, target, floor):
    """The row of least wall time at or below ``target``; None when none is, or the reference cannot tell."""
    if floor > target / 3:
        return {"setting": None, "why": f"the reference itself is uncertain by {floor:.1e} m"}
    hits = [r for r in rows if r["error"] is not None and r["error"] <= target]
    if not hits:
        best = min((r for r in rows if r["error"] is not None), key=lambda r: r["error"])
        return {"setting": None, "why": f"not reached; smallest error {best['error']:.2e} m ({best['setting']})"}
    row = min(hits, key=lambda r: r["wall_s"])
    return {"setting": row["setting"], "error": row["error"], "wall_s": row["wall_s"], "dofs": row["dofs"]}


def _plot(path, example, grid, sgrid, probe):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for path_name, rows, marker in (("beam", grid, "o-"), ("solid", sgrid, "s--")):
        for series in dict.fromkeys(r["setting"].rsplit(",", 1)[0] for r in rows):
            pts = [r for r in rows if r["setting"].rsplit(",", 1)[0] == series and r["error"]]
            ax.loglog([r["wall_s"] for r in pts], [r["error"] for r in pts], marker, label=f"{path_name} {series}")
    for target in TARGETS:
        ax.axhline(target, color="grey", lw=0.8)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"max error in {probe}.v (m)")
    ax.set_title(f"Example {example}: work-precision, each path against its converged reference", fontsize="medium")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="x-small", ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _int_keys(table):
    """JSON's string keys of a per-example table back to example numbers."""
    return {int(k): v for k, v in table.items()} if all(str(k).isdigit() for k in table) else table


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("verification"))
    parser.add_argument("--quick", action="store_true", help="short spans and ladders (a smoke run)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a dask.distributed scheduler for the runs (default: $FLEXDYN_SCHEDULER, else local)")
    parser.add_argument("--docs", type=Path, help="also write the report here (e.g. docs/verification.md)")
    parser.add_argument("--render", action="store_true",
                        help="only write the report again from OUT/verification.json (no runs)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.render:
        facts = json.loads((args.out / "verification.json").read_text())
        facts["study"] = _int_keys(facts["study"])
        facts["config"] = {k: _int_keys(v) if isinstance(v, dict) else v for k, v in facts["config"].items()}
    else:
        cfg = QUICK if args.quick else FULL
        figures = _sibling("paper_figures").main(["--out", str(args.out / "figures"),
                                                   "--scale", str(cfg["figure_scale"])])
        date = f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC"
        with executor_for(args.scheduler) as executor:
            facts = {"quick": args.quick, "date": date, "config": cfg, "figures": figures,
                     "compare": comparisons(args.out / "compare", cfg, args.workers, executor),
                     "study": studies(args.out / "study", cfg, args.workers, executor)}
        (args.out / "verification.json").write_text(json.dumps(facts, indent=1, default=float) + "\n")
    write_report(facts, args.out, args.docs)
    return facts


def write_report(facts, out, docs=None):
    """``OUT/verification.md``, and ``docs`` with its figures copied into ``img/verification/`` beside it."""
    report = _sibling("verification_text").report
    mid = facts["config"]["compare_elements"][1][-2]
    images = {"fig07": "figures/fig07.png", "compare": f"compare/ex1-sliding-{mid}/compare.png",
              **{f"study{n}": f"study/ex{n}.png" for n in EXAMPLES}}
    (out / "verification.md").write_text(report(facts, images))
    if docs is not None:
        folder = docs.parent / "img" / "verification"
        folder.mkdir(parents=True, exist_ok=True)
        for name in images.values():
            shutil.copy(out / name, folder / name.replace("/", "-"))
        docs.write_text(report(facts, {key: f"img/verification/{name.replace('/', '-')}"
                                       for key, name in images.items()}))


if __name__ == "__main__":
    main()
