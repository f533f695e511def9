"""Error against run time over a ladder of refinements: what accuracy each setting buys.

``study(scene, model, ladder="time")`` runs the scene at a sequence of
refinements, in parallel worker processes:

``time``
    the step halved three times from ``2 * time.step`` (the integrator's order);
``space``
    the span refined: modes (or elements) doubled on the beam, elements along
    the span doubled on the solid, from half the scene's value.

The error of each level is the largest difference of a probe component's
history (default: the first probe's ``v``) from a reference: the finest level
improved by Richardson extrapolation with the order observed on the two finest
steps of the ladder (kept between 1 and 8), or a reference history the caller
gives.  ``study.csv`` has the columns ``level,dofs,dt,wall_s,newton_iterations,
error``; ``study.png`` plots error against wall time (log-log); ``study.json``
records the observed orders and the reference.
"""

import math
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .output import write_json
from .simulation import run

__all__ = ["StudyResult", "study", "ladder_levels"]


@dataclass
class StudyResult:
    """One row per level, and the observed orders of convergence."""

    rows: list
    orders: list
    reference: str


def ladder_levels(scene, model, ladder):
    """``(label, dt, overrides)`` for each level, coarse to fine."""
    dt = scene.time.step
    if ladder == "time":
        return [(f"dt {dt * 2.0 ** (1 - k):g}", dt * 2.0 ** (1 - k), [f"time.step={dt * 2.0 ** (1 - k)!r}"])
                for k in range(4)]
    if ladder != "space":
        raise ValueError(f"unknown ladder {ladder!r}; expected 'time' or 'space'")
    if model == "solid":
        key, base = "solid.elements", scene.solid.elements
    elif scene.beam.basis == "modes":
        key, base = "beam.modes", scene.beam.modes
    else:
        key, base = "beam.elements", scene.beam.elements
    counts = [max(1, base // 2) * 2**k for k in range(4)]
    return [(f"{key.split('.')[1]} {n}", dt, [f"{key}={n}"]) for n in counts]


def _run_level(args):
    scene, model, overrides, probe, component = args
    result = run(scene.replace(*overrides, "output.plot=false"), model=model, progress=False)
    s = result.summary
    return result.t, result.probes[probe][:, component], {
        key: s[key] for key in ("dofs", "wall_s", "newton_iterations", "status")}


def study(scene, model="beam", ladder="time", probe=None, component="v", reference=None, workers=None,
          out=None, progress=None):
    """Run a ladder of refinements and measure each level's error against a reference.

    Parameters
    ----------
    reference : (t, values) tuple, optional
        A reference history of the probe component; default: Richardson
        extrapolation of the two finest levels.
    workers : int, optional
        Worker processes (default: the machine's cores).

    Returns
    -------
    StudyResult
    """
    probe = probe or next(iter(scene.probes))
    c = "uvw".index(component)
    levels = ladder_levels(scene, model, ladder)
    jobs = [(scene, model, overrides, probe, c) for _, _, overrides in levels]
    show = sys.stderr.isatty() if progress is None else progress
    results = []
    with ProcessPoolExecutor(max_workers=workers or os.cpu_count()) as pool:
        for i, item in enumerate(pool.map(_run_level, jobs), 1):
            results.append(item)
            if show:
                print(f"\rstudy: {i}/{len(jobs)} runs done", end="", file=sys.stderr, flush=True)
    if show:
        print(file=sys.stderr)
    t0 = results[0][0]  # the coarsest time base

    def on_base(i):
        return np.interp(t0, results[i][0], results[i][1])

    if reference is None:
        fine, finer = on_base(-2), on_base(-1)
        coarse = on_base(-3)
        ratio = np.abs(fine - coarse).max() / max(np.abs(finer - fine).max(), 1e-300)
        p = min(max(math.log2(ratio), 1.0), 8.0) if ratio > 0 else 2.0
        target = finer + (finer - fine) / (2.0**p - 1.0)  # every level refines its predecessor by 2
        label = f"Richardson extrapolation of the two finest levels, observed order {p:.2f}"
    else:
        target = np.interp(t0, *reference)
        label = "the given reference history"
    rows = [{"level": name, "dt": dt, **facts, "error": float(np.abs(on_base(i) - target).max())}
            for i, ((name, dt, _), (_, _, facts)) in enumerate(zip(levels, results))]
    errors = [r["error"] for r in rows]
    orders = [math.log2(a / b) if a > 0 and b > 0 else None for a, b in zip(errors, errors[1:])]
    result = StudyResult(rows, orders, label)
    if out is not None:
        _write(Path(out), scene, model, ladder, probe, component, result)
    return result


def _write(out, scene, model, ladder, probe, component, result):
    out.mkdir(parents=True, exist_ok=True)
    columns = ["level", "dofs", "dt", "wall_s", "newton_iterations", "error"]
    lines = [",".join(columns)] + [",".join(str(r[c]) for c in columns) for r in result.rows]
    (out / "study.csv").write_text("\n".join(lines) + "\n")
    write_json(out / "study.json", {"scene": scene.source, "model": model, "ladder": ladder,
                                    "probe": f"{probe}.{component}", "reference": result.reference,
                                    "orders": result.orders, "levels": result.rows})
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.2))
    wall = [r["wall_s"] for r in result.rows]
    err = [max(r["error"], 1e-300) for r in result.rows]
    ax.loglog(wall, err, "o-")
    for r, x, y in zip(result.rows, wall, err):
        ax.annotate(r["level"], (x, y), textcoords="offset points", xytext=(4, 4), fontsize="small")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"max error in {probe}.{component} (m)")
    ax.set_title(f"{Path(scene.source).name} ({model}, {ladder} ladder)", fontsize="medium")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "study.png", dpi=110)
    plt.close(fig)
