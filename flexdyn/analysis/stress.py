"""The stress suite: named stiff and extreme cases, run on each path and integrator (``flexdyn stress``).

Each :class:`Case` is a small set of scene overrides on top of one of the
shipped paper scenes (``examples/weng1992_ex*.toml``, found by
:func:`example_path`), run on the paths and with the integrators it lists.
A case that sits around a critical speed states its spin as an offset from
that speed, which :func:`critical_speed` computes with :func:`flexdyn.analysis.modes.modes`
when the case is built (once per process): the cases follow the model when it changes.
Material cases state nu (``material.poisson``), not a shear modulus worked out from it.
:func:`stress` runs them side by side (in worker processes, or on the ``executor`` given,
see :mod:`flexdyn.analysis.executors`), writes ``stress.csv`` row by row in the suite's
order as the rows come in (columns :data:`COLUMNS`) and ``stress.json`` (the same rows with
each run's message and evidence), and returns the rows.

Columns: ``status`` is the run's (``ok``, ``diverged``, ``failed``);
``energy_drift`` is ``max |J - J_c| / max(|J_c|, U_c)`` of the Jacobi integral
``J`` (:meth:`jacobi_integral`) over the part of the run at constant spin,
``J_c`` and the strain energy ``U_c`` taken where that part starts (``t_c = 0``
for a constant spin, the end of the spin-up ``motion.spinup_time`` for Eq. 68);
over the largest strain energy of the run when both are zero (a start from
rest), ``0`` when that is zero too, and ``n/a`` when the spin never becomes
constant in the run; ``max_disp`` the largest displacement (m);
``wall_s`` the run's wall time (s).  No field is ever NaN or infinite.

A diverged run is classified by evidence, written into its message: at constant
spin the lowest signed frequency of :func:`flexdyn.analysis.modes.modes` at that speed
(negative: a real growth rate, the divergence is physical); otherwise, or when
the linearization is stable, the same run at half the step (diverging again:
physical; ``ok``: numerical).
"""

import csv
import json
import math
import warnings
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..errors import SceneError, SolverError
from ..io.paths import output_folder
from ..io.plots import stress_figure
from ..scene.scene import load_scene
from ..scene.shipped import scene_path
from .executors import completed_jobs, owned_executor
from .simulate import run

__all__ = ["Case", "CASES", "StressResult", "COLUMNS", "INTEGRATORS", "example_path", "critical_speed", "case_scene",
           "stress", "table_line", "table_widths"]

COLUMNS = ("case", "model", "integrator", "status", "energy_drift", "max_disp", "newton_iterations",
           "step_reductions", "wall_s")
INTEGRATORS = ("hht", "generalized-alpha", "energy")  #: the default three
#: columns of numbers, right-aligned in the printed table
NUMERIC = ("energy_drift", "max_disp", "newton_iterations", "step_reductions", "wall_s")


@dataclass(frozen=True)
class Case:
    """One named stress case.

    Attributes
    ----------
    name : str
    example : str
        File name of the shipped scene it starts from.
    overrides : tuple of str
        ``KEY=VALUE`` scene overrides.
    what : str
        One sentence: what the case exercises; ``{critical}`` and ``{omega}`` stand for the
        example's critical speed and the case's spin (rad/s, see :meth:`describe`).
    models : tuple of str
    integrators : tuple of str
        Values of ``integrator.kind`` (``newmark`` is the trapezoidal rule).
    quick : tuple of str or None
        Extra overrides for ``--quick`` (shorter spans, beam path only); None leaves the case out of it.
    spin_offset : float or None
        ``motion.omega`` is the example's critical speed on the case's path (:func:`critical_speed`)
        plus this (rad/s); None: the overrides give the spin.
    """

    name: str
    example: str
    overrides: tuple
    what: str
    models: tuple = ("beam",)
    integrators: tuple = INTEGRATORS
    quick: tuple = None
    spin_offset: float = None

    def spin(self, model):
        """The ``motion.omega`` override (a tuple of none or one ``KEY=VALUE``) on path ``model``."""
        if self.spin_offset is None:
            return ()
        return (f"motion.omega={critical_speed(self.example, model) + self.spin_offset!r}",)

    def describe(self, model="beam"):
        """:attr:`what` with the critical speed and the spin filled in (computed only when it asks)."""
        if "{" not in self.what:
            return self.what
        critical = critical_speed(self.example, model)
        return self.what.format(critical=critical, omega=critical + (self.spin_offset or 0.0))


EX1, EX2, EX3 = "weng1992_ex1.toml", "weng1992_ex2.toml", "weng1992_ex3.toml"
#: Example 3 below its critical speed (:func:`critical_speed`; tests/test_stress.py checks it): a stable spin.
STABLE = ("motion.omega=3.0",)
OUTWARD = ("body.root_radius=0", "body.pointing=outward")  # a cantilever on the axis: stiffened by spin
COARSE = ("solid.elements=4",)  # keep the solid cases affordable
NU049 = ("material.poisson=0.49",)  # nearly incompressible
BOTH = ("beam", "solid")

CASES = (
    Case("stiff", EX3, (*STABLE, "material.young=7.0e14", "material.shear=2.5e14", "time.step=0.05",
                        "time.end=2", *COARSE),
         "E x 1e4 at h = 0.05 s, three lowest periods (h w1 = 19; the axial mode far beyond)",
         BOTH, quick=("time.end=1",)),
    Case("thin", EX3, (*STABLE, *OUTWARD, "body.inertia=3.333e-9", "solid.section=rectangle", "time.step=0.05",
                       "time.end=2", *COARSE),
         "a section 10 mm deep on the 10 m beam (h/L = 1e-3), root on the axis, at h = 0.05 s",
         BOTH, quick=("time.end=2",)),
    Case("incompressible", EX3, (*STABLE, *NU049, "time.step=0.05",
                                 "time.end=2", *COARSE),
         "nu = 0.49, fully integrated hex2: the run warns of volumetric locking", ("solid",)),
    Case("incompressible_sri", EX3, (*STABLE, *NU049,
                                     "solid.volumetric=reduced", "time.step=0.05", "time.end=2", *COARSE),
         "nu = 0.49 with the remedy, selective reduced integration of the volumetric term", ("solid",)),
    Case("big_step", EX3, (*STABLE, "time.step=10", "time.end=200"),
         "a step of 10 s, 2.3 times the lowest period (4.43 s)", quick=()),
    Case("long_run", EX3, (*STABLE, "time.step=0.05", "time.end=1000"),
         "1000 s (225 periods) at constant spin", quick=("time.end=100",)),
    Case("supercritical", EX3, ("motion.omega=6.0", "time.end=30"),
         "constant spin at 6 rad/s, far above the critical speed {critical:.4f} rad/s", quick=()),
    Case("impulsive", EX1, ("motion.spinup_time=0.01", "time.step=0.0025", "time.end=5"),
         "a step in omega: Example 1 spun up to 6 rad/s in 0.01 s (4 steps)", quick=("time.end=1",)),
    Case("ex2_below", EX2, (),
         "Example 2 spun up to {omega:.4f} rad/s, 22 mrad/s below this model's critical speed {critical:.4f} "
         "rad/s (paper 2.219)", spin_offset=-0.022),
    Case("ex2_above", EX2, (),
         "Example 2 spun up to {omega:.4f} rad/s, 18 mrad/s above it", spin_offset=0.018),
    Case("ex3_below", EX3, (),
         "Example 3 at {omega:.4f} rad/s, 4 mrad/s below this model's critical speed {critical:.4f} rad/s",
         quick=("time.end=20",), spin_offset=-0.004),
    Case("ex3_above", EX3, (),
         "Example 3 at {omega:.4f} rad/s, 11 mrad/s above it", spin_offset=0.011),
    Case("large_rotation", EX1, ("motion.kind=none", "loads.tip_force=[0.0, 300.0]", "time.end=1",
                                 "time.step=0.01", "solid.elements=20"),
         "a suddenly applied tip load of 300 N (static elastica: tip rotation 46.8 degrees, v = 5.13 m) "
         "up to the first peak", BOTH, quick=("time.end=0.5",)),
    Case("trapezoidal", EX3, (*STABLE, *OUTWARD, "initial.amplitude=1.0",
                              "time.step=0.02", "time.end=50", "integrator.line_search=true"),
         "Example 3's beam outward at 3 rad/s from a 1 m deflection at h = 0.02 s: the trapezoidal "
         "rule's energy instability", integrators=("newmark", "energy"), quick=("time.end=40",)),
    Case("zero_span", EX3, ("time.end=0",), "time.end = 0: a trivial run", integrators=("hht",), quick=()),
    Case("zero_spin", EX3, ("motion.omega=0", "time.end=20"), "motion.omega = 0: a free vibration",
         integrators=("hht",), quick=()),
)


def example_path(name):
    """Path of a shipped scene (:func:`flexdyn.scene.shipped.scene_path`)."""
    return Path(scene_path(name))


@lru_cache(maxsize=None)
def critical_speed(example, model="beam"):
    """The critical speed (rad/s) of the shipped scene ``example`` on path ``model``, from
    :func:`flexdyn.analysis.modes.modes` on the scene's default speed grid; cached per process.

    Raises
    ------
    SolverError
        When the grid holds no critical speed.
    """
    from .modes import modes

    found = modes(load_scene(example_path(example)), model=model, count=1, plot=False).critical["critical_omega"]
    if found is None:
        raise SolverError(f"{example}: no critical speed on the {model} path between 0 and 1.5 motion.omega")
    return found


def case_scene(case, model, kind, extra=()):
    """The scene of one row: the example with the case's spin and overrides, ``extra`` and the integrator."""
    return load_scene(example_path(case.example), overrides=[*case.spin(model), *case.overrides, *extra,
                                                             f"integrator.kind={kind}", "output.plot=false"])


def _constant_from(scene):
    """``(t_c, omega)``: from when the spin is constant and at what rate; None when it never is."""
    m = scene.motion
    if scene.base.kind != "none":  # a moving base does work on the body
        return None
    if m.kind in ("constant", "none"):
        return 0.0, (m.omega if m.kind == "constant" else 0.0)
    if m.kind == "spinup" and m.spinup_time <= scene.time.end:
        return m.spinup_time, m.omega
    return None


class _Jacobi:
    """Follows the Jacobi integral over the constant-spin part of a run (a ``run`` monitor)."""

    def __init__(self, scene):
        self.window = _constant_from(scene)
        self.start = self.scale = None
        self.largest_strain = self.deviation = 0.0

    def __call__(self, system, state):
        if self.window is None or state.t < self.window[0] - 1e-12:
            return
        J, U = system.jacobi_integral(state.q, state.v, self.window[1]), system.strain_energy(state.q)
        if self.start is None:
            self.start, self.scale = J, max(abs(J), U)
        self.largest_strain = max(self.largest_strain, U)
        self.deviation = max(self.deviation, abs(J - self.start))

    def drift(self):
        """The ``energy_drift`` field: a number as text, or ``n/a``."""
        if self.window is None or self.start is None:
            return "n/a"
        scale = self.scale or self.largest_strain
        if not (math.isfinite(scale) and math.isfinite(self.deviation)):
            return "n/a"
        return f"{self.deviation / scale:.3g}" if scale > 0 else "0"


def _evidence(scene, model):
    """Why a diverged run diverged: the linearized growth rate, else the same run at half the step."""
    window = _constant_from(scene)
    note = "the spin is not constant" if window is None else "without spin there is no speed to linearize at"
    if window is not None and window[1] != 0.0:
        from .modes import modes

        try:
            sweep = modes(scene, model=model, omegas=[window[1]], count=2, plot=False)
            lowest = float(sweep.frequencies[0, 0])
        except SolverError as exc:
            lowest, note = None, f"no linearization ({exc})"
        if lowest is not None and lowest < 0:
            return f"physical: the linearization at {window[1]:g} rad/s grows at {-lowest:.4g} 1/s"
        if lowest is not None:
            note = f"the linearization at {window[1]:g} rad/s is stable (lowest frequency {lowest:.4g} rad/s)"
    halved = scene.replace(**{"time.step": scene.time.step / 2})
    try:
        again = run(halved, model=model, progress=False).status
    except SolverError:
        again = "failed"
    if again == "diverged":
        return f"physical: {note}, but at half the step the run diverges too (a large response, not the step's)"
    return f"numerical: {note}, and at half the step the run is {again}"


def _run_case(job):
    """One row (dict) of the table, with the run's message and evidence; ``job = (case, model, kind, extra)``."""
    case, model, kind, extra = job
    scene = case_scene(case, model, kind, extra)
    jacobi = _Jacobi(scene)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = run(scene, model=model, progress=False, monitor=jacobi)
        except SolverError as exc:
            result = exc.result
    summary = result.summary
    message = summary["message"]
    if summary["status"] == "diverged":
        message += "; " + _evidence(scene, model)
    notes = sorted({str(w.message) for w in caught})
    return {
        "case": case.name, "model": model, "integrator": kind, "status": summary["status"],
        "energy_drift": jacobi.drift(), "max_disp": f"{summary['max_displacement']:.4g}",
        "newton_iterations": summary["newton_iterations"], "step_reductions": summary["step_reductions"],
        "wall_s": f"{summary['wall_s']:.3f}", "message": message, "warnings": notes, "what": case.describe(model),
    }


def table_widths():
    """Width of each column of the printed table: the header, or the widest value the column takes
    (case names, integrators, statuses, ``%.3g``/``%.4g`` numbers such as ``-1.234e-05``, seconds)."""
    values = {"case": [c.name for c in CASES], "model": ["beam", "solid"],
              "integrator": [k for c in CASES for k in c.integrators], "status": ["diverged"],
              "energy_drift": ["-1.23e-05"], "max_disp": ["1.234e-05"], "wall_s": ["1000.000"]}
    return {c: max([len(c), *(len(v) for v in values.get(c, ()))]) for c in COLUMNS}


def table_line(row, widths=None):
    """One line of the printed table: the :data:`COLUMNS` of ``row`` padded to ``widths`` (default
    :func:`table_widths`), text left-aligned, numbers right-aligned; a wider value widens only its line."""
    widths = widths or table_widths()
    return "  ".join(f"{row[c]!s:>{widths[c]}}" if c in NUMERIC else f"{row[c]!s:<{widths[c]}}"
                     for c in COLUMNS).rstrip()


def _select(names, quick):
    if not names:
        return [c for c in CASES if not quick or c.quick is not None]
    by_name = {c.name: c for c in CASES}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise SceneError(f"unknown stress case {', '.join(map(repr, unknown))}; the cases are "
                         f"{', '.join(by_name)}", key="--case")
    return [by_name[n] for n in names]


@dataclass(repr=False)
class StressResult:
    """The rows of a stress run (dicts with :data:`COLUMNS`, ``message``, ``warnings`` and ``what``)
    and the output folder."""

    rows: list
    out: Path = None

    def __iter__(self):  # the rows, as stress() returned them before it returned a result object
        return iter(self.rows)

    def __len__(self):
        return len(self.rows)

    def __getitem__(self, index):
        return self.rows[index]

    def __repr__(self):
        statuses = {}
        for row in self.rows:
            statuses[row["status"]] = statuses.get(row["status"], 0) + 1
        counts = ", ".join(f"{n} {status}" for status, n in statuses.items())
        cases = len(dict.fromkeys(row["case"] for row in self.rows))
        lines = [f"StressResult({len(self.rows)} runs of {cases} cases: {counts})"]
        lines += [f"  {row['case']} {row['model']} {row['integrator']}: {row['status']}, "
                  f"{row['message'].split(';')[0]}" for row in self.rows if row["status"] == "failed"]
        if self.out is not None:
            lines.append(f"  out: {self.out}")
        return "\n".join(lines)

    def plot(self):
        """Energy drift and wall time of each run, coloured by status (a matplotlib Figure)."""
        return stress_figure(self.rows)


def stress(out=None, quick=False, cases=None, report=None, executor=None):
    """Run the stress cases.

    Parameters
    ----------
    out : path, optional
        Folder for ``stress.csv`` (written row by row) and ``stress.json``.
    quick : bool
        Only the cases with a quick variant, on their shorter spans and on the beam path (under a minute).
    cases : list of str, optional
        Case names; default all.
    report : callable, optional
        ``report(row)`` as each row finishes (the command line prints it).
    executor : concurrent.futures.Executor, optional
        Where the rows run; default local worker processes.

    Returns
    -------
    StressResult
    """
    selected = _select(cases or [], quick)
    jobs = [(case, model, kind, case.quick if quick else ()) for case in selected
            for model in case.models if model == "beam" or not quick for kind in case.integrators]
    rows, finished = [], {}
    writer = file = None
    if out is not None:
        out = output_folder(out, "out")
        out.mkdir(parents=True, exist_ok=True)
        file = open(out / "stress.csv", "w", newline="\n", encoding="ascii")
        writer = csv.DictWriter(file, COLUMNS, extrasaction="ignore", lineterminator="\n")
        writer.writeheader()
    try:
        with owned_executor(executor) as pool:
            for index, row in completed_jobs(pool, _run_case, jobs, "stress", progress=False):
                finished[index] = row
                if report:
                    report(row)
                while len(rows) in finished:  # the suite's order: the rows done so far without a gap
                    rows.append(finished.pop(len(rows)))
                    if writer:
                        writer.writerow(rows[-1])
                        file.flush()
    finally:
        if file:
            file.close()
            (out / "stress.json").write_text(json.dumps(rows, indent=1) + "\n")
    return StressResult(rows, out)

