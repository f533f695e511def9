"""One entry point for a time simulation: scene -> model -> integrator -> outputs.

``run(scene, model="beam", out=DIR)`` builds the motion and the model a scene
describes, integrates, and (with ``out``) writes ``history.csv``,
``summary.json``, ``history.png`` and, with ``vtk``, ``solution.pvd``.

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
from types import SimpleNamespace

import numpy as np

from ..kinematics.scene_motion import build_motion
from .frame_output import InertialView
from ..errors import SceneError, SolverError
from ..solvers.blocks import integrate_blocks, unsupported
from ..solvers import linear, newton
from ..solvers.integrator import Scheme, StepStats, integrate
from ..io.history import HistoryWriter, history_columns, write_json
from ..io.notebook import inline_view, summary_html
from ..io.plots import history_figure, plot_history
from ..io.progress import Progress
from ..models.registry import build_model, model_class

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
            i = int(abs(d[:, 1]).argmax())
            lines.append(f"  {name}: peak |v| {abs(d[i, 1]):.6g} m at t = {self.t[i]:.6g} s")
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


def _step_warnings(scene):
    """Warn when the step cannot resolve a spin-up (Eq. 68 has omega' = 0 at both ends of it)."""
    m, h = scene.motion, scene.time.step
    if m.kind == "spinup" and m.omega and m.spinup_time < 4 * h:
        return [f"time.step = {h:g} s does not resolve the spin-up of motion.spinup_time = {m.spinup_time:g} s: "
                "a scheme that samples the Euler force only at step ends misses most of the impulse; "
                "take time.step <= spinup_time / 10"]
    return []


class VTKCadence:
    """When a VTK series takes a frame: ``count`` frames evenly spaced in time over ``(0, end]``.

    A step takes a frame when it reaches the next of the times ``k end / count`` (to ``1e-9``
    of the step ``step``), so that a fixed step gives exactly ``count`` frames (every step when
    there are fewer), the last at ``end``; an adaptive step the first step past each time.
    """

    def __init__(self, end, count, step):
        self.end, self.count, self.slack = end, count, 1e-9 * step
        self.next = 1  # the next frame, counted from 1

    def due(self, t):
        """Whether the step that ended at ``t`` takes a frame."""
        if t < self.end * self.next / self.count - self.slack:
            return False
        self.next = math.floor((t + self.slack) / self.end * self.count) + 1
        return True


def _peak_stress(system, summary, t, q):
    """Raise ``max_von_mises`` (Pa) and ``max_von_mises_at`` (t, and the undeformed position in the body
    frame) of ``summary`` to the model's peak stress at ``q``, if it is larger (models with a ``stress_measure``)."""
    peak = system.peak_stress(q) if "max_von_mises" in summary else None
    if peak is not None and peak[0] > summary["max_von_mises"]:
        _raise_peak(summary, t, *peak)


def _peak_stress_rows(system, summary, t, Q):
    """:func:`_peak_stress` for the rows of ``Q`` at the times ``t`` in turn, in one call of the model's
    ``largest_peak_stress`` (:meth:`flexdyn.models.protocol.VectorSpaceDefaults.largest_peak_stress`)."""
    found = system.largest_peak_stress(Q, summary["max_von_mises"]) if "max_von_mises" in summary else None
    if found is not None:
        _raise_peak(summary, t[found[0]], *found[1:])


def _raise_peak(summary, t, value, position):
    summary["max_von_mises"] = value
    summary["max_von_mises_at"] = {"t": float(t), "position": [float(x) for x in position]}


def _python_loop_reason(system, scene, scheme, compiled):
    """Why a run steps on the Python loop (a sentence), or None for the compiled loop."""
    if not compiled:
        return "asked for (compiled=False)"
    return unsupported(system, scheme, scene.integrator.line_search, scene.time.adaptive)


def _follow_blocks(blocks, system, every, bound, summary, records, writers, bar, stats, view, monitor=None,
                   vtk=None):
    """The run loop over the compiled loop's blocks of steps: what the Python loop of :func:`run` does
    per step, with numpy over each block; returns the last state.

    ``writers``: the history and rigid.csv writers (or None); ``view``: the inertial outputs
    (:class:`flexdyn.analysis.frame_output.InertialView`); ``vtk``: ``(series, cadence, every, points)``
    or None (``cadence`` a :class:`VTKCadence`, or None for every ``every``-th step).
    """
    state = None
    for block in blocks:
        largest = system.max_displacement_history(block.q)
        over = np.flatnonzero(largest > bound)
        end = int(over[0]) + 1 if over.size else largest.size
        inadmissible = system.first_inadmissible(block.t[:end], block.q[:end])
        if inadmissible:  # the Python loop's order: the check before the bound, the step left out
            end, over = inadmissible[0], over[:0]
            if end == 0:
                _fail_inadmissible(block, inadmissible, stats)
        numbers = block.first + np.arange(end)
        keep = numbers % every == 0
        keep[-1] |= bool(over.size)
        if monitor:
            for i in range(end):
                monitor(system, block.state(i))
        summary["max_displacement"] = max(summary["max_displacement"], float(largest[:end].max()))
        t, probes = block.t[:end][keep], system.probe_history(block.q[:end][keep])
        records.extend(zip(t.tolist(), probes))
        writer, rigid_writer = writers
        if writer:
            writer.write_rows(t, [view.row(ti, p) for ti, p in zip(t, probes)])
        states = block.states[:end][keep]
        if rigid_writer:
            rigid_writer.write_rows(t, [system.rigid_history(*row) for row in zip(t, states[:, 0], states[:, 1])])
        _peak_stress_rows(system, summary, t, states[:, 0])
        if vtk:
            series, cadence, vtk_every, points = vtk
            for i in range(end):
                ti = float(block.t[i])
                if cadence.due(ti) if cadence else numbers[i] % vtk_every == 0:
                    fields = system.vtk_fields(block.states[i, 0], block.states[i, 1])
                    series.write(ti, *view.vtk_fields(ti, points, fields))
        state = block.state(end - 1)
        bar.update(state.t, int(numbers[-1]))
        if inadmissible:
            _fail_inadmissible(block, inadmissible, stats)
        if over.size:
            block.stop_after(end - 1, stats)
            _diverged(summary, float(largest[end - 1]), state.t, bound)
            break
    return state


def _fail_inadmissible(block, inadmissible, stats):
    """Raise the :class:`SolverError` of the Python loop for the block's inadmissible step ``i``: the counts
    keep that step (it was taken), the error carries its state."""
    i, message = inadmissible
    block.stop_after(i, stats)
    raise InadmissibleState(message, block.state(i))


class InadmissibleState(SolverError):
    """The compiled loop's failed ``check_state``, with the state it failed at (the Python loop's last state)."""

    def __init__(self, message, state):
        super().__init__(message)
        self.state = state


def _diverged(summary, largest, t, bound):
    summary["status"] = "diverged"
    summary["message"] = (f"the displacement reached {largest:.4g} m at t = {t:.6g} s, past the bound "
                          f"{bound:.4g} m (limits.max_displacement): the solution grows")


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
    SolverError
        When Newton fails after all step reductions (outputs are written first).
    """
    for key, value in (("time.end", scene.time.end), ("time.step", scene.time.step)):
        if value is None:  # left out of a scene loaded for the modes (needs_time=False)
            raise SceneError("missing required parameter: a time simulation needs time.end and time.step",
                             source=scene.source, key=key)
    model_class(scene, model)  # imports the path's modules before the clock starts
    solver = linear_solver or linear_backend(scene)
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
        "warnings": list(system.warnings) + _step_warnings(scene),
        "integrator": scheme.describe(),
        "motion": motion.describe(),
        "max_displacement": 0.0,
        **({"reduction": system.reduction} if model == "reduced" else {}),
        **({"max_von_mises": 0.0, "max_von_mises_at": None, "stress_measure": system.stress_measure}
           if system.stress_measure is not None else {}),
        "parameters": scene.to_dict(),
    }
    writer = vtk_series = rigid_writer = None
    vtk_every = 0 if vtk is False else scene.output.vtk_every
    frames = VTKCadence(scene.time.end, scene.output.vtk_frames, scene.time.step) if vtk and not vtk_every else None
    python_loop = _python_loop_reason(system, scene, scheme, compiled)
    summary["loop"] = "compiled" if python_loop is None else f"python: {python_loop}"
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        writer = HistoryWriter(out / "history.csv", system.probe_names,
                               columns=history_columns(system.probe_names) + view.columns)
        if system.rigid_columns:  # hub angle, speed, torque ... of a model with rigid coordinates
            rigid_writer = HistoryWriter(out / "rigid.csv", (), columns=["t", *system.rigid_columns])
        write_json(out / "summary.json", summary)
        if vtk_every or frames:
            from ..io.vtk import VTKSeries

            geometry = system.vtk_geometry()
            vtk_series = VTKSeries(out, *geometry)

    records = [(0.0, system.probe(q0))]  # (t, probe displacements), one append per output time
    if writer:
        writer.write(0.0, view.row(*records[0]))
    if rigid_writer:
        rigid_writer.write(0.0, system.rigid_history(0.0, q0, v0))
    if vtk_series:
        vtk_series.write(0.0, *view.vtk_fields(0.0, geometry[0], system.vtk_fields(q0, v0)))
    if monitor:
        monitor(system, SimpleNamespace(t=0.0, q=q0, v=v0))
    _peak_stress(system, summary, 0.0, q0)
    stats = StepStats()
    bar = Progress(scene.time.end, enabled=progress)
    state = failure = None
    bound = scene.max_displacement or system.size
    options = (scene.integrator.tolerance, scene.integrator.max_iterations, scene.integrator.max_reductions, stats)
    reuse = {"auto": None, "fresh": False, "kept": True}[scene.integrator.tangent]
    try:
        if python_loop is None:
            blocks = integrate_blocks(system, scheme, q0, v0, 0.0, scene.time.end, scene.time.step, *options,
                                      weights=newton.weights(system.coordinate_scales), reuse_tangent=bool(reuse))
            state = _follow_blocks(blocks, system, scene.output.every, bound, summary, records,
                                   (writer, rigid_writer), bar, stats, view, monitor,
                                   (vtk_series, frames, vtk_every, geometry[0]) if vtk_series else None)
        else:
            steps = integrate(system, scheme, q0, v0, 0.0, scene.time.end, scene.time.step, *options,
                              reuse_tangent=reuse, line_search=scene.integrator.line_search,
                              error_tolerance=scene.time.tolerance if scene.time.adaptive else None, linear=solver,
                              corotated=corotated)
            for state in steps:
                largest = system.max_displacement(state.q)
                inadmissible = system.check_state(state.t, state.q)
                if inadmissible:
                    raise SolverError(inadmissible)
                if monitor:
                    monitor(system, state)
                summary["max_displacement"] = max(summary["max_displacement"], largest)
                record = stats.steps % scene.output.every == 0
                if record or largest > bound:
                    records.append((state.t, system.probe(state.q)))
                    if writer:
                        writer.write(state.t, view.row(*records[-1]))
                    if rigid_writer:
                        rigid_writer.write(state.t, system.rigid_history(state.t, state.q, state.v))
                    _peak_stress(system, summary, state.t, state.q)
                if vtk_series and (frames.due(state.t) if frames else stats.steps % vtk_every == 0):
                    fields = system.vtk_fields(state.q, state.v)
                    vtk_series.write(state.t, *view.vtk_fields(state.t, geometry[0], fields))
                bar.update(state.t, stats.steps)
                if largest > bound:
                    _diverged(summary, largest, state.t, bound)
                    break
        if summary["status"] == "running":
            summary["status"] = "ok"
            summary["message"] = f"reached t = {scene.time.end:g} s"
    except SolverError as exc:
        summary["status"], summary["message"], failure = "failed", str(exc), exc
        if isinstance(exc, InadmissibleState):
            state = exc.state
    except KeyboardInterrupt as exc:
        summary["status"], failure = "interrupted", exc
        summary["message"] = f"interrupted at t = {records[-1][0]:.6g} s"
    except Exception as exc:  # an internal error must still leave honest outputs
        summary["status"], failure = "failed", exc
        summary["message"] = f"internal error at t = {records[-1][0]:.6g} s: {type(exc).__name__}: {exc}"
    finally:
        bar.close()
        summary["message"] += "".join(f"; warning: {w}" for w in summary["warnings"])
        summary.update(
            steps=stats.steps,
            t=writer.last_t if writer else records[-1][0],  # what history.csv holds
            wall_s=time.perf_counter() - start,
            newton_iterations=stats.newton_iterations,
            factorizations=stats.factorizations,
            step_reductions=stats.step_reductions,
            linear_solver=stats.linear_solver,
            evaluations=stats.work,
        )
        times = np.array([t for t, _ in records])
        result = Result(times, {name: np.array([p[i] for _, p in records])
                                for i, name in enumerate(system.probe_names)},
                        summary, out, state, view.positions if view.active else None)
        if out is not None:
            writer.close()
            if rigid_writer:
                rigid_writer.close()
            write_json(out / "summary.json", summary)
            if scene.output.plot and times.size > 1:
                plot_history(out / "history.png", result.t, result.probes, title=result.title)
    if failure is not None:
        failure.result = result
        raise failure
    return result
