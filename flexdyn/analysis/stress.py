"""The stress suite: named stiff and extreme cases, run on each path and integrator (``flexdyn stress``).

Each :class:`Case` is a small set of scene overrides on top of one of the
shipped paper scenes (``examples/weng1992_ex*.toml``, found by
:func:`example_path`), run on the paths and with the integrators it lists.
:func:`stress` runs them one after the other, writes ``stress.csv`` row by row
(columns :data:`COLUMNS`) and ``stress.json`` (the same rows with each run's
message and evidence), and returns the rows.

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
import sys
import sysconfig
import warnings
from dataclasses import dataclass
from pathlib import Path

from ..errors import SceneError, SolverError
from ..scene.scene import load_scene
from .simulate import run

__all__ = ["Case", "CASES", "COLUMNS", "INTEGRATORS", "example_path", "stress"]

COLUMNS = ("case", "model", "integrator", "status", "energy_drift", "max_disp", "newton_iterations",
           "step_reductions", "wall_s")
INTEGRATORS = ("hht", "generalized-alpha", "energy")  #: the default three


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
        One sentence: what the case exercises.
    models : tuple of str
    integrators : tuple of str
        Values of ``integrator.kind`` (``newmark`` is the trapezoidal rule).
    quick : tuple of str or None
        Extra overrides for ``--quick`` (shorter spans, beam path only); None leaves the case out of it.
    """

    name: str
    example: str
    overrides: tuple
    what: str
    models: tuple = ("beam",)
    integrators: tuple = INTEGRATORS
    quick: tuple = None


EX1, EX2, EX3 = "weng1992_ex1.toml", "weng1992_ex2.toml", "weng1992_ex3.toml"
#: Example 3 below its critical speed (3.234 rad/s for this model): a stable constant spin.
STABLE = ("motion.omega=3.0",)
OUTWARD = ("body.root_radius=0", "body.pointing=outward")  # a cantilever on the axis: stiffened by spin
COARSE = ("solid.elements=4",)  # keep the solid cases affordable
NU049 = ("material.shear=2.348993288590604e10",)  # E / (2 (1 + 0.49)): nu = 0.49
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
         "constant spin at 6 rad/s, far above the critical speed 3.234 rad/s", quick=()),
    Case("impulsive", EX1, ("motion.spinup_time=0.01", "time.end=5"),
         "a step in omega: Example 1 spun up to 6 rad/s in 0.01 s", quick=("time.end=1",)),
    Case("ex2_below", EX2, ("motion.omega=2.16",),
         "Example 2 spun up to 2.16 rad/s, just below this model's critical speed 2.1818 rad/s (paper 2.219)"),
    Case("ex2_above", EX2, ("motion.omega=2.20",),
         "Example 2 spun up to 2.20 rad/s, just above it"),
    Case("ex3_below", EX3, ("motion.omega=3.230",),
         "Example 3 at 3.230 rad/s, 4 mrad/s below this model's critical speed", quick=("time.end=20",)),
    Case("ex3_above", EX3, ("motion.omega=3.245",),
         "Example 3 at 3.245 rad/s, 11 mrad/s above it"),
    Case("large_rotation", EX1, ("motion.kind=none", "loads.tip_force=[0.0, 300.0]", "time.end=1",
                                 "time.step=0.01", "solid.elements=20"),
         "a suddenly applied tip load of 300 N (static elastica: tip rotation 46.8 degrees, v = 5.13 m) "
         "up to the first peak", BOTH, quick=("time.end=0.5",)),
    Case("trapezoidal", EX3, (*STABLE, *OUTWARD, "initial.amplitude=1.0",
                              "time.step=0.02", "time.end=50", "integrator.line_search=true"),
         "Example 3's beam outward at 3 rad/s from a 1 m deflection at h = 0.02 s: the trapezoidal "
         "rule's energy instability", integrators=("newmark", "energy"), quick=("time.end=30",)),
    Case("zero_span", EX3, ("time.end=0",), "time.end = 0: a trivial run", integrators=("hht",), quick=()),
    Case("zero_spin", EX3, ("motion.omega=0", "time.end=20"), "motion.omega = 0: a free vibration",
         integrators=("hht",), quick=()),
)


def example_path(name):
    """Path of a shipped scene: the source tree's ``examples/``, or ``share/flexdyn/examples`` when installed."""
    for folder in (Path(__file__).resolve().parents[2] / "examples",
                   Path(sysconfig.get_path("data")) / "share" / "flexdyn" / "examples",
                   Path(sys.prefix) / "share" / "flexdyn" / "examples"):
        if (folder / name).is_file():
            return folder / name
    raise SceneError(f"the shipped scene {name} is not installed (looked beside the package and in "
                     f"{sys.prefix}/share/flexdyn/examples)")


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


def _run_case(case, model, kind, extra=()):
    """One row (dict) of the table, with the run's message and evidence."""
    scene = load_scene(example_path(case.example), overrides=[*case.overrides, *extra,
                                                               f"integrator.kind={kind}", "output.plot=false"])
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
        "wall_s": f"{summary['wall_s']:.3f}", "message": message, "warnings": notes, "what": case.what,
    }


def _select(names, quick):
    if not names:
        return [c for c in CASES if not quick or c.quick is not None]
    by_name = {c.name: c for c in CASES}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise SceneError(f"unknown stress case {', '.join(map(repr, unknown))}; the cases are "
                         f"{', '.join(by_name)}", key="--case")
    return [by_name[n] for n in names]


def stress(out=None, quick=False, cases=None, report=None):
    """Run the stress cases; return the rows (dicts with :data:`COLUMNS` and ``message``).

    Parameters
    ----------
    out : path, optional
        Folder for ``stress.csv`` (written row by row) and ``stress.json``.
    quick : bool
        Only the cases with a quick variant, on their shorter spans and on the beam path (under a minute).
    cases : list of str, optional
        Case names; default all.
    report : callable, optional
        ``report(row)`` after each row (the command line prints it).
    """
    selected = _select(cases or [], quick)
    rows = []
    writer = file = None
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        file = open(out / "stress.csv", "w", newline="\n", encoding="ascii")
        writer = csv.DictWriter(file, COLUMNS, extrasaction="ignore", lineterminator="\n")
        writer.writeheader()
    try:
        for case in selected:
            for model in [m for m in case.models if m == "beam" or not quick]:
                for kind in case.integrators:
                    row = _run_case(case, model, kind, case.quick if quick else ())
                    rows.append(row)
                    if writer:
                        writer.writerow(row)
                        file.flush()
                    if report:
                        report(row)
    finally:
        if file:
            file.close()
            (out / "stress.json").write_text(json.dumps(rows, indent=1) + "\n")
    return rows

