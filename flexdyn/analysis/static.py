"""Static runs (``flexdyn static``): the equilibrium of a model at rest in its frame, in load steps.

The equilibrium ``R(0, q, 0, 0) = 0`` of Eq. (50) at the scene's motion at ``t = 0``: the static one
under the loads for a motion that starts at rest (a spin-up, a slew, none), the steady spinning one
(centrifugal load against the elastic force) for ``motion.kind = "constant"``.  The loads are applied in
``static.steps`` steps of the homotopy of :func:`flexdyn.solvers.equilibrium.stepped_equilibrium`, each
solved by Newton from the last, with the model's ``accept`` between them.

A system of bodies (``model = "system"``) starts from its initial state (its joints' initial angles and
positions) with its rigid-body coordinates held there (:mod:`flexdyn.analysis.system_states`); its probes
are ``<body>.<probe>`` in each body's frame, and ``summary.json`` adds ``bodies``, each body's
``max_displacement``.

Outputs in ``out``: ``static.json`` (``probes.<name>.u, v, w`` in m, body frame, and, for a model whose
probes carry a section, ``probes.<name>.rotation``, the section's rotation vector in rad),
``summary.json`` (model, coordinates, steps, wall time), the model's tables at equilibrium, one row at
``t = 0`` (the 3D beam's ``sections.csv``: its section forces, :mod:`flexdyn.models.beam3d.forces`), and the
equilibrium as a one-frame VTK series (``solution.pvd``, ``vtk/frame_00000.vtu``, body frame: the model's
``vtk_fields`` at rest; a system's static run writes none).
"""

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.history import write_json
from ..io.vtk import VTKSeries
from ..kinematics.scene_motion import build_motion
from ..models.registry import build_model, model_class
from ..solvers.equilibrium import stepped_equilibrium
from .system_states import check_held, held_rigid

__all__ = ["StaticResult", "static"]


@dataclass
class StaticResult:
    """A static run: the coordinates ``q`` at equilibrium, the probes' displacements (n, 3, m) and
    rotations ((n, 3) rad, or None), and ``summary`` (the contents of ``summary.json``)."""

    q: np.ndarray
    probes: dict
    rotations: dict
    summary: dict


def static(scene, model="beam", out=None, steps=None, progress=None):
    """The static (or steady spinning) equilibrium of ``scene`` on the path ``model``.

    Parameters
    ----------
    scene : Scene
    model : str
        A path of :data:`flexdyn.models.registry.MODELS`, or ``"system"`` for a scene of several bodies.
    out : path, optional
        Folder for ``static.json`` and ``summary.json``.
    steps : int, optional
        Load steps; default ``static.steps``.
    progress : callable, optional
        ``progress(k, steps)`` after each step.

    Raises
    ------
    SolverError
        When Newton fails on a step (exit 3 on the command line).
    """
    model_class(scene, model)  # imports the path's modules before the clock starts
    start = time.perf_counter()
    system = build_model(scene, model, build_motion(scene))
    steps = int(steps or scene.static.steps)
    if model == "system":
        q0, _ = system.initial_state()
        held, _ = held_rigid(system, 0.0, q0)
        u = stepped_equilibrium(held, steps, 0.0, q=q0[held.free], progress=progress)
        check_held(held, 0.0, u, "static equilibrium")
        q = held.full(0.0, u)
    else:
        q = stepped_equilibrium(system, steps, 0.0, progress=progress)
    displacements = system.probe(q)
    turned = system.probe_rotations(q)
    probes = dict(zip(system.probe_names, displacements))
    rotations = None if turned is None else dict(zip(system.probe_names, turned))
    wall = time.perf_counter() - start
    summary = {"scene": scene.source, "model": model, "dofs": int(system.ndof), "steps": steps,
               "terms": list(system.terms), "warnings": list(system.warnings), "wall_s": wall,
               "max_displacement": system.max_displacement(q)}
    if model == "system":
        summary["bodies"] = {f.name: {"max_displacement": float(f.body.max_displacement(q[f.coordinates]))}
                             for f in system.body_frames(0.0, q)}
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        table = {}
        for name, (u, v, w) in probes.items():
            table[name] = {"u": float(u), "v": float(v), "w": float(w)}
            if rotations is not None:
                table[name]["rotation"] = [float(x) for x in rotations[name]]
        write_json(out / "static.json", {"model": model, "steps": steps, "probes": table})
        write_json(out / "summary.json", summary)
        rest = np.zeros(system.ndof)
        for name, columns in system.tables:
            row = [0.0, *system.table_row(name, 0.0, q, rest)]
            np.savetxt(out / name, [row], delimiter=",", header=",".join(["t", *columns]), comments="", fmt="%.12g")
        if model != "system":
            VTKSeries(out, *system.vtk_geometry()).write(0.0, *system.vtk_fields(q, rest))
    return StaticResult(q, probes, rotations, summary)
