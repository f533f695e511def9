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

import time
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from ..kinematics import motion as motions
from ..errors import SceneError, SolverError
from ..solvers.blocks import integrate_blocks, unsupported
from ..solvers.integrator import Scheme, StepStats, integrate
from ..io.history import HistoryWriter, plot_history, write_json
from ..io.progress import Progress

__all__ = ["Result", "run", "build_motion", "build_model", "model_class", "MODELS"]

MODELS = ("beam", "solid")
VTK_FRAMES = 200  #: frames of a VTK series when output.vtk_every is not set


@dataclass
class Result:
    """What a run produced: output times, probe histories and the run facts.

    Attributes
    ----------
    t : (n,) array
        Output times (s), starting at the initial time.
    probes : dict
        Probe name -> (n, 3) array of body-frame displacements ``u, v, w`` (m).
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

    @property
    def status(self):
        return self.summary["status"]


def build_motion(scene):
    """The base motion of a scene's ``[motion]`` table."""
    m = scene.motion
    if m.kind == "spinup":
        motion = motions.SpinUp(m.omega, m.spinup_time)
    elif m.kind == "constant":
        motion = motions.ConstantSpin(m.omega)
    elif m.kind == "none":
        motion = motions.NoMotion()
    else:
        try:
            motion = motions.TabulatedSpin.from_csv(m.table)
        except (OSError, ValueError) as exc:
            raise SceneError(f"cannot read the spin table: {exc}", source=scene.source, key="motion.table")
    return motion.with_base_acceleration(m.base_acceleration)


def model_class(scene, model):
    """The class of the chosen path (imported here, so that run timings exclude imports)."""
    if model == "beam" and scene.hub.torque != "prescribed":
        from ..models.hub import FreeBeamModel, HubBeamModel

        return FreeBeamModel if scene.hub.free else HubBeamModel
    if model == "beam":
        from ..models.beam import BeamModel

        return BeamModel
    if model == "rigid":
        from ..models.rigid import RigidBody

        return RigidBody
    if model == "solid" and scene.hub.torque != "prescribed":
        raise SceneError("a torque-driven hub needs the beam path (--model beam)", source=scene.source,
                         key="hub.torque")
    if model == "solid":
        from ..models.solid import SolidModel

        return SolidModel
    raise SceneError(f"unknown model {model!r}; expected one of {', '.join(MODELS)} or rigid",
                     source=scene.source, key="--model")


def build_model(scene, model, motion):
    """The discrete model of a scene on the chosen path; its input errors name the scene file."""
    try:
        return model_class(scene, model).from_scene(scene, motion)
    except SceneError as exc:
        if exc.source is not None:
            raise
        raise SceneError(exc.message, source=scene.source, key=exc.key) from exc


def _step_warnings(scene):
    """Warn when the step cannot resolve a spin-up (Eq. 68 has omega' = 0 at both ends of it)."""
    m, h = scene.motion, scene.time.step
    if m.kind == "spinup" and m.omega and m.spinup_time < 4 * h:
        return [f"time.step = {h:g} s does not resolve the spin-up of motion.spinup_time = {m.spinup_time:g} s: "
                "a scheme that samples the Euler force only at step ends misses most of the impulse; "
                "take time.step <= spinup_time / 10"]
    return []


def _python_loop_reason(system, scene, scheme, compiled):
    """Why a run steps on the Python loop (a sentence), or None for the compiled loop."""
    if not compiled:
        return "asked for (compiled=False)"
    if hasattr(system, "smallest_jacobian"):
        return "elements are checked for inversion every step"
    return unsupported(system, scheme, scene.integrator.line_search, scene.time.adaptive)


def _follow_blocks(blocks, system, every, bound, summary, records, writers, bar, stats, monitor=None, vtk=None):
    """The run loop over the compiled loop's blocks of steps: what the Python loop of :func:`run` does
    per step, with numpy over each block; returns the last state.

    ``writers``: the history and rigid.csv writers (or None); ``vtk``: ``(series, every)`` or None.
    """
    history = getattr(system, "probe_history", lambda Q: np.array([system.probe(q) for q in Q]))
    largest_of = getattr(system, "max_displacement_history",
                         lambda Q: np.array([system.max_displacement(q) for q in Q]))
    state = None
    for block in blocks:
        largest = largest_of(block.q)
        over = np.flatnonzero(largest > bound)
        end = int(over[0]) + 1 if over.size else largest.size
        numbers = block.first + np.arange(end)
        keep = numbers % every == 0
        keep[-1] |= bool(over.size)
        if monitor:
            for i in range(end):
                monitor(system, block.state(i))
        summary["max_displacement"] = max(summary["max_displacement"], float(largest[:end].max()))
        t, probes = block.t[:end][keep], history(block.q[:end][keep])
        records.extend(zip(t.tolist(), probes))
        writer, rigid_writer = writers
        if writer:
            writer.write_rows(t, probes)
        if rigid_writer:
            states = block.states[:end][keep]
            rigid_writer.write_rows(t, [system.rigid_history(*row) for row in zip(t, states[:, 0], states[:, 1])])
        if vtk:
            series, vtk_every = vtk
            for i in np.flatnonzero(numbers % vtk_every == 0):
                series.write(float(block.t[i]), *system.vtk_fields(block.states[i, 0], block.states[i, 1]))
        state = block.state(end - 1)
        bar.update(state.t, int(numbers[-1]))
        if over.size:
            block.stop_after(end - 1, stats)
            _diverged(summary, float(largest[end - 1]), state.t, bound)
            break
    return state


def _diverged(summary, largest, t, bound):
    summary["status"] = "diverged"
    summary["message"] = (f"the displacement reached {largest:.4g} m at t = {t:.6g} s, past the bound "
                          f"{bound:.4g} m (limits.max_displacement): the solution grows")


def run(scene, model="beam", out=None, vtk=None, progress=None, motion=None, monitor=None, compiled=True):
    """Simulate a scene.

    Parameters
    ----------
    scene : Scene
        From :func:`flexdyn.load_scene`.
    model : {"beam", "solid", "rigid"}
        Which path.
    out : path, optional
        Folder for the output files; nothing is written when omitted.
    vtk : bool, optional
        Write a VTK series: every ``output.vtk_every`` steps, or when that is 0
        about ``VTK_FRAMES`` frames evenly over the run; default: only when
        ``output.vtk_every > 0``.
    progress : bool, optional
        Progress line on stderr; default: when stderr is a terminal.
    motion : flexdyn.kinematics.motion.AxisSpin, optional
        Overrides the scene's ``[motion]`` (the Python API's way to pass a
        callable motion).
    monitor : callable, optional
        ``monitor(system, state)`` after the initial state (``state.t = 0``) and
        after every step (how :mod:`flexdyn.analysis.stress` follows the Jacobi integral).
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
    model_class(scene, model)  # imports the path's modules before the clock starts
    start = time.perf_counter()
    motion = motion or build_motion(scene)
    system = build_model(scene, model, motion)
    scheme = Scheme.from_scene(scene.integrator)
    q0 = system.initial_displacement(scene.initial.shape, scene.initial.amplitude)
    v0 = system.initial_velocity() if hasattr(system, "initial_velocity") else np.zeros_like(q0)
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
        "warnings": list(getattr(system, "warnings", [])) + _step_warnings(scene),
        "integrator": scheme.describe(),
        "motion": motion.describe(),
        "max_displacement": 0.0,
        "parameters": scene.to_dict(),
    }
    writer = vtk_series = rigid_writer = None
    steps_planned = max(1, round(scene.time.end / scene.time.step))
    vtk_every = scene.output.vtk_every or (max(1, steps_planned // VTK_FRAMES) if vtk else 0)
    if vtk is False:
        vtk_every = 0
    python_loop = _python_loop_reason(system, scene, scheme, compiled)
    summary["loop"] = "compiled" if python_loop is None else f"python: {python_loop}"
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        writer = HistoryWriter(out / "history.csv", system.probe_names)
        if hasattr(system, "rigid_history"):  # hub angle, speed, torque ... of a model with rigid coordinates
            rigid_writer = HistoryWriter(out / "rigid.csv", (), columns=["t", *system.rigid_columns])
        write_json(out / "summary.json", summary)
        if vtk_every:
            from ..io.vtk import VTKSeries

            vtk_series = VTKSeries(out, *system.vtk_geometry())

    records = [(0.0, system.probe(q0))]  # (t, probe displacements), one append per output time
    if writer:
        writer.write(*records[0])
    if rigid_writer:
        rigid_writer.write(0.0, system.rigid_history(0.0, q0, v0))
    if vtk_series:
        vtk_series.write(0.0, *system.vtk_fields(q0, v0))
    if monitor:
        monitor(system, SimpleNamespace(t=0.0, q=q0, v=v0))
    stats = StepStats()
    bar = Progress(scene.time.end, enabled=progress)
    state = failure = None
    bound = scene.max_displacement or system.size
    inverted = getattr(system, "smallest_jacobian", None)
    options = (scene.integrator.tolerance, scene.integrator.max_iterations, scene.integrator.max_reductions, stats)
    try:
        if python_loop is None:
            blocks = integrate_blocks(system, scheme, q0, v0, 0.0, scene.time.end, scene.time.step, *options)
            state = _follow_blocks(blocks, system, scene.output.every, bound, summary, records,
                                   (writer, rigid_writer), bar, stats, monitor,
                                   (vtk_series, vtk_every) if vtk_series else None)
        else:
            steps = integrate(system, scheme, q0, v0, 0.0, scene.time.end, scene.time.step, *options,
                              line_search=scene.integrator.line_search,
                              error_tolerance=scene.time.tolerance if scene.time.adaptive else None)
            for state in steps:
                largest = system.max_displacement(state.q)
                jacobian = inverted(state.q) if inverted else None
                if jacobian is not None and jacobian <= 0.0:
                    raise SolverError(
                        f"an element turned inside out at t = {state.t:.6g} s (smallest det F = {jacobian:.3g}): "
                        "Saint Venant-Kirchhoff's stress falls past its compression limit (E/(3 sqrt 3) nominal), "
                        "so the solution from here on is not physical; the history ends at the step before")
                if monitor:
                    monitor(system, state)
                summary["max_displacement"] = max(summary["max_displacement"], largest)
                record = stats.steps % scene.output.every == 0
                if record or largest > bound:
                    records.append((state.t, system.probe(state.q)))
                    if writer:
                        writer.write(*records[-1])
                    if rigid_writer:
                        rigid_writer.write(state.t, system.rigid_history(state.t, state.q, state.v))
                if vtk_series and stats.steps % vtk_every == 0:
                    vtk_series.write(state.t, *system.vtk_fields(state.q, state.v))
                bar.update(state.t, stats.steps)
                if largest > bound:
                    _diverged(summary, largest, state.t, bound)
                    break
        if summary["status"] == "running":
            summary["status"] = "ok"
            summary["message"] = f"reached t = {scene.time.end:g} s"
    except SolverError as exc:
        summary["status"], summary["message"], failure = "failed", str(exc), exc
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
        )
        times = np.array([t for t, _ in records])
        result = Result(times, {name: np.array([p[i] for _, p in records])
                                for i, name in enumerate(system.probe_names)},
                        summary, out, state)
        if out is not None:
            writer.close()
            if rigid_writer:
                rigid_writer.close()
            write_json(out / "summary.json", summary)
            if scene.output.plot and times.size > 1:
                plot_history(out / "history.png", result.t, result.probes,
                             title=f"{Path(scene.source).name} ({model}): {summary['status']}")
    if failure is not None:
        failure.result = result
        raise failure
    return result
