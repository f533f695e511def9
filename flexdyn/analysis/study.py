"""Error against run time over a ladder of refinements: what accuracy each setting buys.

``study(scene, model, ladder)`` runs the levels of a ladder (see
:mod:`flexdyn.analysis.ladders`: time, space, section, element, integrator; default the
scene's ``[study]`` table) in parallel (worker processes, or the ``executor`` given, see
:mod:`flexdyn.analysis.executors`) and measures each
level's error: the largest difference of a probe component's history (default:
the first probe's ``v``) from a reference, on the coarsest level's time base.
The reference is, per series of levels,

- a history the caller gives (``reference``, or the CSV of ``study.reference``),
- else the finest level improved by Richardson extrapolation,
  ``y_3 + (y_3 - y_2) / (r^p - 1)``, with the refinement ratio ``r`` of the
  three finest levels and the order ``p`` observed on them (kept in [1, 8]),
- else (levels not in one constant ratio, or element types) the last level.

Observed orders between neighbouring levels are ``log(e_k / e_k+1) /
log(h_k / h_k+1)`` with ``h`` the step or one over the count.  Outputs:
``study.csv`` (``series,level,dofs,dt,wall_s,newton_iterations,status,error``;
the error empty for the level that is the reference itself, or a level that did
not finish ``ok``), ``study.json`` (orders and reference per series),
``reference.csv`` (the reference history, ``t,PROBE.COMPONENT``, per series; a
later study can take it as ``--reference``) and ``study.png``, error against
wall time (log-log).  Wall times are measured inside the workers, so they
include any contention between them.
"""

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import SceneError, SolverError
from .executors import owned_executor, run_jobs
from .ladders import ladder_levels
from ..io.history import write_json
from ..io.paths import output_folder
from ..io.plots import plot_study, study_figure
from .simulate import run

__all__ = ["StudyResult", "study", "read_reference"]

COLUMNS = ["series", "level", "dofs", "dt", "wall_s", "newton_iterations", "status", "error"]


@dataclass(repr=False)
class StudyResult:
    """One row per level (and its history on the series' time base); per series the observed orders,
    the reference's label and its history ``(t, values)``; ``title`` names the scene, model and ladder."""

    rows: list
    histories: list
    orders: dict
    reference: dict
    targets: dict
    probe: str
    title: str = ""

    def __repr__(self):
        lines = [f"StudyResult({self.title or self.probe}: error in {self.probe})"]
        for series, label in self.reference.items():
            rows = [r for r in self.rows if r["series"] == series]
            errors = [r["error"] for r in rows if r["error"] is not None]
            orders = ", ".join(f"{p:.2f}" for p in self.orders[series] if p is not None) or "none"
            smallest = f"{min(errors):.3g} m" if errors else "none"
            lines.append(f"  {series}: {len(rows)} levels, smallest error {smallest}, observed orders {orders}; "
                         f"reference {label}")
        return "\n".join(lines)

    def plot(self):
        """Error against wall time, log-log (a matplotlib Figure)."""
        return study_figure(self, self.title)


def read_reference(path, probe, component):
    """``(t, values)`` of column ``PROBE.COMPONENT`` (or the second of two columns) of a CSV file.

    Raises
    ------
    SceneError
        When the file cannot be read, lacks the columns, or holds non-finite values.
    """
    column = f"{probe}.{component}"
    try:
        with open(path) as file:
            header = [name.strip() for name in file.readline().split(",")]
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as exc:
        raise SceneError(f"cannot read the reference history: {exc}", source=str(path), key="study.reference")
    if "t" not in header or (column not in header and len(header) != 2):
        raise SceneError(f"expected a header with t and {column} (or t and one column), got {','.join(header)}",
                         source=str(path), key="study.reference")
    t, values = data[:, header.index("t")], data[:, header.index(column) if column in header else 1 - header.index("t")]
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(values)) and np.all(np.diff(t) > 0)):
        raise SceneError("expected finite values and increasing times", source=str(path), key="study.reference")
    return t, values


def _run_level(args):
    scene, model, overrides, probe, component = args
    result = run(scene.replace(*overrides, "output.plot=false"), model=model, progress=False)
    s = result.summary
    return result.t, result.probes[probe][:, component], {
        key: s[key] for key in ("dofs", "wall_s", "newton_iterations", "status")}


def _own_reference(levels, histories):
    """``(target, label, index of the level that is the target or None)`` from the levels themselves."""
    h = [level.h for level in levels]
    if len(levels) >= 3 and None not in h and math.isclose(h[-3] / h[-2], h[-2] / h[-1], rel_tol=1e-9):
        r = h[-2] / h[-1]
        coarse, fine, finer = histories[-3:]
        ratio = np.abs(fine - coarse).max() / max(np.abs(finer - fine).max(), 1e-300)
        p = min(max(math.log(ratio) / math.log(r), 1.0), 8.0) if ratio > 0 else 2.0
        return (finer + (finer - fine) / (r**p - 1.0),
                f"Richardson extrapolation of the three finest levels, observed order {p:.2f}", None)
    return histories[-1], f"the last level ({levels[-1].label})", len(levels) - 1


def study(scene, model="beam", ladder=None, probe=None, component=None, reference=None, workers=None,
          out=None, progress=None, executor=None):
    """Run a ladder of refinements and measure each level's error against a reference.

    Parameters
    ----------
    ladder, probe, component : str, optional
        Default: the scene's ``study.ladder``, ``study.probe`` (else the first
        probe) and ``study.component``.
    reference : (t, values) tuple or path, optional
        A reference history of the probe component (a path: a CSV for
        :func:`read_reference`); default ``study.reference``, else the levels'
        own reference (module docstring).
    workers : int, optional
        Worker processes (default: the machine's cores) when no ``executor`` is given.
    executor : concurrent.futures.Executor, optional
        Where the levels run (e.g. :func:`flexdyn.analysis.executors.dask_executor`); default local
        worker processes.

    Returns
    -------
    StudyResult

    Raises
    ------
    SolverError
        When a level that the reference is made of did not finish ``ok``.
    """
    if out is not None:
        output_folder(out, "out")  # before the ladder runs, not after
    settings = scene.study
    probe = probe or settings.probe or next(iter(scene.probes))
    component = component or settings.component
    if probe not in scene.probes:
        raise SceneError(f"no probe {probe!r}; the scene's probes: {', '.join(scene.probes)}",
                         source=scene.source, key="study.probe")
    reference = reference if reference is not None else (settings.reference or None)
    if isinstance(reference, (str, os.PathLike)):
        reference = read_reference(reference, probe, component)
    levels = ladder_levels(scene, model, ladder)
    jobs = [(scene, model, level.overrides, probe, "uvw".index(component)) for level in levels]
    with owned_executor(executor, workers) as pool:
        results = run_jobs(pool, _run_level, jobs, "study", progress)
    rows, kept, orders, labels, targets = [], [], {}, {}, {}
    for series in dict.fromkeys(level.series for level in levels):
        index = [i for i, level in enumerate(levels) if level.series == series]
        t0 = results[index[0]][0]  # the coarsest time base of the series
        histories = [np.interp(t0, *results[i][:2]) for i in index]
        ok = [results[i][2]["status"] == "ok" for i in index]
        if reference is not None:
            if reference[0][0] > t0[0] + 1e-9 or reference[0][-1] < t0[-1] - 1e-9:
                raise SceneError(f"the reference history spans t = {reference[0][0]:g} to {reference[0][-1]:g} s, "
                                 f"the runs {t0[0]:g} to {t0[-1]:g} s", source=scene.source, key="study.reference")
            target, label, itself = np.interp(t0, *reference), "the given reference history", None
        else:
            if not all(ok[-3:]):
                bad = [levels[i].label for i, good in zip(index, ok) if not good]
                raise SolverError(f"study: no reference for series {series!r}: level(s) {', '.join(bad)} did not "
                                  "finish ok; give a reference history or a gentler ladder")
            target, label, itself = _own_reference([levels[i] for i in index], histories)
        errors = [float(np.abs(y - target).max()) if good and k != itself else None
                  for k, (y, good) in enumerate(zip(histories, ok))]
        kept += histories
        for i, error in zip(index, errors):
            rows.append({"series": series, "level": levels[i].label, "dt": levels[i].dt, **results[i][2],
                         "error": error})
        hs = [levels[i].h for i in index]
        orders[series] = [math.log(a / b) / math.log(ha / hb) if a and b and ha and hb else None
                          for a, b, ha, hb in zip(errors, errors[1:], hs, hs[1:])]
        labels[series], targets[series] = label, (t0, target)
    result = StudyResult(rows, kept, orders, labels, targets, f"{probe}.{component}",
                         f"{Path(scene.source).name} ({model}, {ladder or settings.ladder} ladder)")
    if out is not None:
        _write(Path(out), scene, model, ladder or settings.ladder, result)
    return result


def _write(out, scene, model, ladder, result):
    out.mkdir(parents=True, exist_ok=True)
    lines = [",".join(COLUMNS)] + [",".join("" if r[c] is None else str(r[c]) for c in COLUMNS)
                                   for r in result.rows]
    (out / "study.csv").write_text("\n".join(lines) + "\n")
    write_json(out / "study.json", {"scene": scene.source, "model": model, "ladder": ladder,
                                    "probe": result.probe, "reference": result.reference,
                                    "orders": result.orders, "levels": result.rows})
    for series, (t, values) in result.targets.items():
        name = "reference.csv" if len(result.targets) == 1 else f"reference-{series}.csv"
        np.savetxt(out / name, np.column_stack([t, values]), delimiter=",", header=f"t,{result.probe}",
                   comments="", fmt="%.12g")
    plot_study(out / "study.png", result, result.title)
