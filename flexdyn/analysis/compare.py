"""The 3D solid against the beam reduction on one scene.

``compare(scene)`` runs both paths and puts their probe histories on one time
base.  The beam is given the section the solid is meshed with (for a generated
mesh: the square's or the rectangle's area and density, see
:func:`flexdyn.models.solid.mesh.section`), so that the difference is the reduction's,
not the section's.  Outputs: ``compare.csv`` (both histories), ``compare.json``
(per probe component the largest difference ``max_abs`` in m and ``rel_peak``,
that difference over the beam's peak magnitude; each run's status, wall time and
dofs) and ``compare.png``.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.history import write_json
from ..io.plots import plot_compare
from .simulate import run

__all__ = ["Comparison", "compare"]


@dataclass
class Comparison:
    """Both runs on one time base, and the differences."""

    t: np.ndarray
    beam: dict  # probe -> (n, 3)
    solid: dict
    summary: dict


def beam_scene_for(scene):
    """The scene the beam runs: the solid's generated section when the solid meshes one."""
    if scene.solid.mesh:
        return scene
    from ..models.solid.mesh import section

    depth, width, density = section(scene)
    return scene.replace(body__area=depth * width, material__density=density)


def compare(scene, out=None, progress=None):
    """Run the beam and the solid path on ``scene``; write the comparison into ``out`` if given."""
    out = Path(out) if out is not None else None
    beam_scene = beam_scene_for(scene)
    runs = {}
    for model, sc in (("beam", beam_scene), ("solid", scene)):
        runs[model] = run(sc, model=model, out=out / model if out else None, progress=progress)
    end = min(r.t[-1] for r in runs.values())
    t = runs["beam"].t[runs["beam"].t <= end + 1e-12]
    on_base = {model: {name: np.column_stack([np.interp(t, r.t, d[:, c]) for c in range(3)])
                       for name, d in r.probes.items()} for model, r in runs.items()}
    components = {}
    for name in on_base["beam"]:
        for c, letter in enumerate("uvw"):
            b, s = on_base["beam"][name][:, c], on_base["solid"][name][:, c]
            peak = float(np.abs(b).max())
            gap = float(np.abs(b - s).max())
            components[f"{name}.{letter}"] = {"max_abs": gap, "rel_peak": gap / peak if peak > 0 else None,
                                              "beam_peak": peak}
    summary = {
        "scene": scene.source,
        "t_end": float(t[-1]),
        "components": components,
        "beam_section": {"area": beam_scene.body.area, "density": beam_scene.material.density},
        **{model: {key: r.summary[key] for key in ("status", "message", "wall_s", "dofs", "steps")}
           for model, r in runs.items()},
    }
    result = Comparison(t, on_base["beam"], on_base["solid"], summary)
    if out is not None:
        _write(out, result)
    return result


def _write(out, result):
    columns = ["t"] + [f"{model}.{name}.{c}" for model in ("beam", "solid") for name in result.beam
                       for c in "uvw"]
    data = np.column_stack([result.t] + [getattr(result, model)[name] for model in ("beam", "solid")
                                         for name in result.beam])
    np.savetxt(out / "compare.csv", data, delimiter=",", header=",".join(columns), comments="", fmt="%.12g")
    write_json(out / "compare.json", result.summary)
    plot_compare(out / "compare.png", result)
