"""One entry point for a time simulation: scene -> model -> integrator -> outputs.

``run(scene, model="beam", out=DIR)`` builds the motion and the model a scene
describes (:func:`_build`), integrates on the compiled loop or the Python loop, each handing
its steps to the one recorder (:class:`flexdyn.analysis.record.Recorder`), and finishes
(:func:`_finish`): with ``out`` it writes ``history.csv``, ``summary.json``, ``history.png``
and, with ``vtk``, ``solution.pvd``.

A run ends with one of these statuses:

``ok``
    reached ``time.end``.
``diverged``
    the largest displacement grew past ``limits.max_displacement``: a physical
    result (buckling past a critical speed), not a crash.
``failed``
    Newton did not converge even after step halving, or (solid path, Green strain) an
    element turned inside out (det F <= 0: Saint Venant-Kirchhoff past its compression
    limit); :class:`SolverError` is raised after the outputs are written.
``interrupted``
    stopped by Ctrl-C (``KeyboardInterrupt`` propagates after the outputs are
    closed).
"""

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..kinematics.motion import spinup_acceleration
from ..kinematics.scene_motion import build_motion
from ..errors import SceneError, SolverError
from ..solvers.blocks import integrate_blocks, unsupported
from ..solvers import linear, newton
from ..solvers.integrator import Scheme, StepStats, integrate
from ..io.history import write_json
from ..io.notebook import inline_view, summary_html
from ..io.paths import output_folder
from ..io.plots import history_figure, plot_history
from ..io.progress import Progress
from ..models.registry import build_model, model_class
from ..scene import ledger
from .frame_output import InertialView
from .peaks import peaks_line
from .record import Recorder, open_outputs

__all__ = ["Result", "run", "build_motion"]


@dataclass(repr=False)
class Result:
    """What a run produced: output times, probe histories and the run facts.

    Attributes
    ----------
    t : (n,) array
        Output times (s), starting at the initial time.
    probes : dict
        Probe name -> (n, 3) array of body-frame displacements ``u, v, w`` (m).
    inertial : dict
        Probe name -> (n, 3) array of inertial positions ``X, Y, Z`` (m); empty when the
        path's frame is not the prescribed motion (hub, rigid).
    summary : dict
        The contents of ``summary.json``.
    out : Path or None
        Output folder.
    """

    t: np.ndarray
    probes: dict
    summary: dict
    out: Path = None
    final_state: object = field(default=None, repr=False)
    positions: object = field(default=None, repr=False)  # (t, displacements) -> inertial positions, or None

    @property
    def status(self):
        return self.summary["status"]

    @property
    def inertial(self):
        """Probe name -> (n, 3) inertial positions (m), computed when asked for (a run does not pay for
        it); empty for a frame that is not the prescribed motion."""
        if self.positions is None:
            return {}
        x = np.array([self.positions(t, np.array([p[i] for p in self.probes.values()]))
                      for i, t in enumerate(self.t)])
        return {name: x[:, k] for k, name in enumerate(self.probes)}

    @property
    def title(self):
        """``scene file (model): status``, the plot's title."""
        s = self.summary
        return f"{Path(str(s['scene'])).name} ({s['model']}): {s['status']}"

    def __repr__(self):
        s = self.summary
        lines = [f"Result({self.title})", f"  {s['message']}",
                 f"  {s['dofs']} dofs, {s['steps']} steps, {s['newton_iterations']} Newton iterations, "
                 f"{s['wall_s']:.3g} s"]
        for name, d in self.probes.items():
            lines.append(f"  {name}: {peaks_line(self.t, d)}")
        if self.out is not None:
            lines.append(f"  out: {self.out}")
        return "\n".join(lines)

    def plot(self):
        """The probe histories (a matplotlib Figure, :func:`flexdyn.io.plots.history_figure`)."""
        return history_figure(self.t, self.probes, self.title)

    def _repr_html_(self):
        """The summary as a small table in a notebook (:func:`flexdyn.io.notebook.summary_html`)."""
        return summary_html(self.title, self.t, self.probes, self.summary)

    def view(self, field="von_mises", frame=-1, scale=None):
        """The run's 3D view, drawn off screen for a notebook to show inline; None, saying why, when the
        run wrote no VTK series or nothing renders off screen here (:func:`flexdyn.io.notebook.inline_view`).

        Parameters
        ----------
        field : str
            Array to colour by (:func:`flexdyn.io.view.view`); stresses in MPa.
        frame : int
            Frame of the series (negative from the end).
        scale : float, optional
            Factor on the displacement; default: the largest drawn as a tenth of the body's size.
        """
        return inline_view(self.out, field=field, frame=frame, scale=scale)


def linear_backend(scene):
    """The scene's ``solver.linear`` as a name for :func:`flexdyn.solvers.linear.make`, or a back end
    whose package is missing as a :class:`SceneError` naming the key and the install command."""
    name = scene.solver.linear
    if name == "auto":
        return name
    try:
        return linear.make(name, None)
    except linear.NotInstalled as exc:
        raise SceneError(str(exc), source=scene.source, key="solver.linear") from exc


def _near_nullspace(solver, system, model, scene):
    """Hand a model's rigid-body modes and its coarse spaces to the linear solver
    (:class:`flexdyn.solvers.linear.AMG` builds its coarse spaces on the modes,
    :class:`flexdyn.solvers.linear.TwoLevel` its coarse level on the section planes or the linear
    elements; the other back ends ignore them).  The solid is the model with rigid-body modes, and
    it has the coarse spaces too.  ``gmres-sections`` on another model is a :class:`SceneError`: it
    has no coarse space without the solid's."""
    modes = system.rigid_body_modes() if isinstance(solver, linear.LinearSolver) else None
    if modes is not None:
        solver.near_nullspace(modes)
        solver.coarse_space(system.coarse_prolongation)
    elif scene.solver.linear == "gmres-sections":
        raise SceneError(f"'gmres-sections' takes its coarse space from the supported solid "
                         f"(SolidModel); this run's model is {type(system).__name__} (--model {model})",
                         source=scene.source, key="solver.linear")


def sampled_impulse(spinup_time, step):
    """The Euler impulse of a unit spin-up (Eq. 68) as the step ends sample it: the trapezoidal sum of
    ``omega'(t) = (1 - cos 2 pi t / T) / T`` on the grid ``0, h, 2h, ...`` past ``T``; 1 when exact."""
    t = np.arange(math.ceil(spinup_time / step) + 1) * step
    rate = np.array([spinup_acceleration(1.0, spinup_time, ti) for ti in t])
    return float(step * (rate[:-1] + rate[1:]).sum() / 2)


def _step_check(scene):
    """The warnings about ``time.step`` (a list of sentences); a step the run cannot honour is a
    :class:`SceneError` naming ``time.step``.

    - A step longer than a span ``time.end > 0``: the run would take one step of ``time.end``, not the
      step asked for.
    - A spin-up (Eq. 68) of fewer than two steps, ``time.step > motion.spinup_time / 2``.  Its Euler
      force, proportional to ``omega' = (omega / T) (1 - cos 2 pi t / T)``, is zero at both ends of the
      spin-up, and the step ends sample it (:func:`sampled_impulse`): with two steps or more over the
      spin-up they carry the Euler impulse ``omega`` to within 3.8 % (the worst step 0.459 T; exact when
      the step divides T), between ``T / 2`` and ``T`` anything from 96 % to none of it (``h = T``).
    - Fewer than four steps over the spin-up (``time.step > spinup_time / 4``) is a warning quoting the
      impulse the steps carry (off by up to 3.8 %, against 0.45 % at most for ``h <= T / 4``).
    """
    m, h, end = scene.motion, scene.time.step, scene.time.end
    if 0 < end < h:  # (time.end = 0 is a run of no step)
        raise SceneError(f"time.step = {h:g} s is longer than the span time.end = {end:g} s: the run would take "
                         f"one step of {end:g} s, not the step asked for; take time.step <= time.end",
                         source=scene.source, key="time.step")
    if m.kind != "spinup" or not m.omega or h <= m.spinup_time / 4:
        return []
    steps = (f"time.step = {h:g} s takes {m.spinup_time / h:.3g} steps over the spin-up of motion.spinup_time = "
             f"{m.spinup_time:g} s, and its step ends carry {sampled_impulse(m.spinup_time, h):.1%} of the "
             "Euler impulse (Eq. 68: the Euler force is zero at both ends of the spin-up)")
    if h > m.spinup_time / 2:
        raise SceneError(f"{steps}: fewer than two steps cannot resolve it; take time.step <= spinup_time / 4",
                         source=scene.source, key="time.step")
    return [f"{steps}; take time.step <= spinup_time / 4 (then within 0.45 %)"]


def _python_loop_reason(system, scene, scheme, compiled, vtk=False):
    """Why a run steps on the Python loop (a sentence), or None for the compiled loop; ``vtk``: the run
    writes a VTK series."""
    if not compiled:
        return "asked for (compiled=False)"
    return unsupported(system, scheme, scene.integrator.line_search, scene.time.adaptive, vtk)


class InadmissibleState(SolverError):
    """A failed ``check_state``, with the state it failed at (the run's last state)."""

    def __init__(self, message, state):
        super().__init__(message)
        self.state = state


@dataclass
class _Build:
    """What :func:`_build` makes of a scene for one run."""

    system: object
    view: InertialView
    scheme: Scheme
    q0: np.ndarray
    v0: np.ndarray
    solver: object
    corotated: object  # True, False or None (auto)
    python_loop: object  # why the run steps on the Python loop, or None for the compiled loop
    summary: dict


def _build(scene, model, motion, solver, compiled, warnings, vtk=False):
    """The model, its initial state and the run's first ``summary.json`` (status ``running``);
    ``warnings``: the run's own (:func:`_step_check`), after the model's; ``vtk``: the run writes a VTK series."""
    start = time.perf_counter()
    motion = motion or build_motion(scene)
    system = build_model(scene, model, motion)
    _near_nullspace(solver, system, model, scene)
    view = InertialView(scene, system, motion)
    scheme = Scheme.from_scene(scene.integrator)
    q0, v0 = system.initial_state(scene.initial.shape, scene.initial.amplitude)
    corotated = {"auto": None, "on": True, "off": False}[scene.integrator.corotate]
    if corotated and system.nodal_frames(q0) is None:
        raise SceneError(f"integrator.corotate = \"on\" needs a model with nodal frames (the solid); the {model} "
                         "model has none", source=scene.source, key="integrator.corotate")
    if corotated and scene.integrator.kind == "energy":
        raise SceneError("integrator.corotate = \"on\" is for the Newmark-family kinds; the energy step keeps "
                         "plain kept factors (flexdyn.solvers.corotation)", source=scene.source,
                         key="integrator.corotate")
    setup_s = time.perf_counter() - start
    python_loop = _python_loop_reason(system, scene, scheme, compiled, vtk)
    summary = {
        "scene": scene.source,
        "model": model,
        "dofs": system.ndof,
        "steps": 0,
        "t": 0.0,
        "wall_s": None,
        "setup_s": setup_s,
        "newton_iterations": 0,
        "factorizations": 0,
        "step_reductions": 0,
        "status": "running",
        "message": "",
        "terms": list(system.terms),
        "warnings": list(system.warnings) + warnings,
        "integrator": scheme.describe(),
        "motion": motion.describe(),
        "max_displacement": 0.0,
        **system.summary_facts,
        **({"max_von_mises": 0.0, "max_von_mises_at": None, "stress_measure": system.stress_measure}
           if system.stress_measure is not None else {}),
        "parameters": scene.to_dict(),
        "unused": ledger.unused(scene, model),  # keys set that this model does not read (flexdyn.scene.ledger)
        "loop": "compiled" if python_loop is None else f"python: {python_loop}",
    }
    return _Build(system, view, scheme, q0, v0, solver, corotated, python_loop, summary)


def _options(scene, stats):
    """The step arguments both loops share: tolerance, iterations, step reductions, the counts."""
    return scene.integrator.tolerance, scene.integrator.max_iterations, scene.integrator.max_reductions, stats


def _compiled_loop(scene, build, recorder, stats):
    """Step on the compiled loop (:func:`flexdyn.solvers.blocks.integrate_blocks`), a block of steps to the
    recorder at a time; returns the last state.  The counts of the steps after a stop are taken back
    (:meth:`flexdyn.solvers.blocks.Block.stop_after`), as when the Python loop is not iterated further."""
    system = build.system
    blocks = integrate_blocks(system, build.scheme, build.q0, build.v0, 0.0, scene.time.end, scene.time.step,
                              *_options(scene, stats), weights=newton.weights(system.coordinate_scales),
                              reuse_tangent=scene.integrator.tangent == "kept")
    state = None
    for block in blocks:
        end, stop = recorder.take(block.first, block.t, block.q, block.states[:, 1], block.state)
        if isinstance(stop, tuple):  # the step is counted (it was taken), the error carries its state
            block.stop_after(stop[0], stats)
            raise InadmissibleState(stop[1], block.state(stop[0]))
        state = block.state(end - 1)
        if stop:
            block.stop_after(end - 1, stats)
            return state
    return state


def _python_loop(scene, build, recorder, stats):
    """Step on the Python loop (:func:`flexdyn.solvers.integrator.integrate`), a step to the recorder at a
    time; returns the last state."""
    reuse = {"auto": None, "fresh": False, "kept": True}[scene.integrator.tangent]
    steps = integrate(build.system, build.scheme, build.q0, build.v0, 0.0, scene.time.end, scene.time.step,
                      *_options(scene, stats), reuse_tangent=reuse, line_search=scene.integrator.line_search,
                      error_tolerance=scene.time.tolerance if scene.time.adaptive else None, linear=build.solver,
                      corotated=build.corotated)
    state = None
    for state in steps:
        _, stop = recorder.take(stats.steps, np.array([state.t]), state.q[None], state.v[None], lambda i: state)
        if isinstance(stop, tuple):
            raise InadmissibleState(stop[1], state)
        if stop:
            break
    return state


def _diverged(summary, largest, t, bound):
    summary["status"] = "diverged"
    summary["message"] = (f"the displacement reached {largest:.4g} m at t = {t:.6g} s, past the bound "
                          f"{bound:.4g} m (limits.max_displacement): the solution grows")


def _finish(scene, build, recorder, stats, start, out, state):
    """The run's last ``summary.json`` facts, its :class:`Result`, and (with ``out``) the files closed,
    the summary rewritten and the history plot."""
    summary = build.summary
    recorder.close()
    summary["message"] += "".join(f"; warning: {w}" for w in summary["warnings"])
    summary.update(
        steps=stats.steps,
        t=recorder.last_t,  # what history.csv holds
        wall_s=time.perf_counter() - start,
        newton_iterations=stats.newton_iterations,
        factorizations=stats.factorizations,
        step_reductions=stats.step_reductions,
        linear_solver=stats.linear_solver,
        evaluations=stats.work,
    )
    view = build.view
    result = Result(recorder.t, recorder.probes(), summary, out, state, view.positions if view.active else None)
    if out is not None:
        write_json(out / "summary.json", summary)
        if scene.output.plot and result.t.size > 1:
            plot_history(out / "history.png", result.t, result.probes, title=result.title)
    return result


def run(scene, model="beam", out=None, vtk=None, progress=None, motion=None, monitor=None, linear_solver=None,
        compiled=True):
    """Simulate a scene.

    Parameters
    ----------
    scene : Scene
        From :func:`flexdyn.load_scene`.
    model : {"beam", "solid", "reduced", "rigid"}
        Which path.
    out : path, optional
        Folder for the output files; nothing is written when omitted.
    vtk : bool, optional
        Write a VTK series: the initial state and then every ``output.vtk_every`` steps, or when
        that is 0 ``output.vtk_frames`` frames evenly spaced in time, the first step at or past
        each ``k time.end / vtk_frames`` (every step when the steps are fewer); default: only
        when ``output.vtk_every > 0``.
    progress : bool, optional
        Progress line on stderr; default: when stderr is a terminal.
    motion : flexdyn.kinematics.motion.RigidMotion, optional
        Overrides the scene's ``[motion]`` and ``[base]`` (the Python API's way to pass a
        callable motion, :class:`flexdyn.kinematics.moving_axis.CallableMotion`; the planar
        beam takes an :class:`~flexdyn.kinematics.motion.AxisSpin` about z).
    monitor : callable, optional
        ``monitor(system, state)`` after the initial state (``state.t = 0``) and
        after every step (how :mod:`flexdyn.analysis.stress` follows the Jacobi integral).
    linear_solver : flexdyn.solvers.linear.LinearSolver, optional
        Overrides the scene's ``solver.linear`` with a solver object (the
        Python API's way to pass one of its own).
    compiled : bool
        Step on the compiled loop (:mod:`flexdyn.solvers.blocks`) when the model and the
        run allow it (``summary.json``'s ``loop`` says which loop ran, and why not the
        compiled one); False for the Python loop.  Both give the same history to round-off.

    Returns
    -------
    Result

    Raises
    ------
    SceneError
        For a scene the run cannot honour (a missing time span, a step longer than the span or than
        the spin-up allows, :func:`_step_check`), before any work.
    SolverError
        When Newton fails after all step reductions (outputs are written first).
    """
    for key, value in (("time.end", scene.time.end), ("time.step", scene.time.step)):
        if value is None:  # left out of a scene loaded for the modes (needs_time=False)
            raise SceneError("missing required parameter: a time simulation needs time.end and time.step",
                             source=scene.source, key=key)
    warnings = _step_check(scene)
    if out is not None:
        out = output_folder(out, "out")  # a file or an uncreatable folder: exit 2 before any work
    model_class(scene, model)  # imports the path's modules before the clock starts
    solver = linear_solver or linear_backend(scene)
    start = time.perf_counter()
    vtk_series = out is not None and bool(vtk or (vtk is not False and scene.output.vtk_every))  # open_outputs'
    build = _build(scene, model, motion, solver, compiled, warnings, vtk_series)
    system, summary = build.system, build.summary
    outputs = []
    if out is not None:
        out = Path(out)
        outputs = open_outputs(out, scene, system, build.view, vtk)
        write_json(out / "summary.json", summary)
    bound = scene.max_displacement or system.size
    recorder = Recorder(system, summary, outputs, scene.output.every, bound,
                        Progress(scene.time.end, enabled=progress), monitor)
    recorder.begin(build.q0, build.v0)
    stats = StepStats()
    state = failure = None
    try:
        loop = _compiled_loop if build.python_loop is None else _python_loop
        state = loop(scene, build, recorder, stats)
        if recorder.largest is not None:
            _diverged(summary, recorder.largest, state.t, bound)
        else:
            summary["status"] = "ok"
            summary["message"] = f"reached t = {scene.time.end:g} s"
    except SolverError as exc:
        summary["status"], summary["message"], failure = "failed", str(exc), exc
        if isinstance(exc, InadmissibleState):
            state = exc.state
    except KeyboardInterrupt as exc:
        summary["status"], failure = "interrupted", exc
        summary["message"] = f"interrupted at t = {recorder.last_t:.6g} s"
    except Exception as exc:  # an internal error must still leave honest outputs
        summary["status"], failure = "failed", exc
        summary["message"] = f"internal error at t = {recorder.last_t:.6g} s: {type(exc).__name__}: {exc}"
    finally:
        result = _finish(scene, build, recorder, stats, start, out, state)
    if failure is not None:
        failure.result = result
        raise failure
    return result
