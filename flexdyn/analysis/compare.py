"""Two paths on one scene: the 3D solid against the beam reduction, or any two of them.

``compare(scene, models=("beam", "solid"))`` runs both paths (side by side, in worker processes or on
the ``executor`` given, see :mod:`flexdyn.analysis.executors`) and puts their probe histories on one
time base.  The first path is the reference, the second is measured against it (``--models A,B``:
``A`` the reference; default ``beam,solid``).  A beam path (``beam``, ``beam3d``) compared with a 3D
one (``solid``, ``reduced``) is given the section the solid is meshed with (for a generated mesh: the
square's or the rectangle's area and density, see :func:`flexdyn.models.solid.mesh.section`), so
that the difference is the reduction's, not the section's.  Each path runs on the keys it reads
(:func:`flexdyn.scene.ledger.path_scene`): a key only the other path reads (the beam3d path's ``[section]``
and ``body.reference_line``, the solid's ``[solid]``) is left out of its scene, and ``compare.json`` lists,
per path, the keys of the scene it did not read (``<model>.unused``); a key neither path reads is exit 2
naming it.  Outputs: ``compare.csv`` (both histories), ``compare.json`` and ``compare.png``.

``compare.json`` holds, per probe component (:func:`agreement`), the largest difference
``max_abs`` (m) and ``rel_peak``, that difference over the reference's peak magnitude; and what a
user means by agreement: each path's peak magnitude and its time (``<model>_peak``,
``<model>_peak_t``), ``peak_gap`` (relative difference of the peak magnitudes, second against
first) and ``peak_time_gap`` (s), the free vibration's frequency on each path after the spin-up
(``<model>_frequency``, :func:`free_frequency`, from zero crossings), and which of the two
differences, peak amplitude or phase drift of the free vibration, accounts for ``max_abs``
(``dominant``).  Then ``models`` and each run's status, wall time, dofs and unused keys (under its name).

A system of bodies (``[[bodies]]``, ``[[joints]]``) is compared with one body, ``body``, run on each path and
the others as declared (:func:`system_pair`): two systems that differ only in that body's model (one per
path of ``models``); the probes are all the system's (``<body>.<probe>``),
and ``compare.json`` names the body under ``body``.

A component whose peak is round-off (:func:`flexdyn.analysis.peaks.resolved`: at most 1e-8 of the
probe's largest peak over both paths and the three components; the planar beam's ``w`` is exactly 0,
the solid's ~1e-13 m) has no peak time (null) and no ``peak_time_gap``: the time of the largest of a
few ulps of noise means nothing; and the reference's round-off peak is no scale for ``rel_peak`` and
``peak_gap`` (null).
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.history import write_json
from ..io.paths import output_folder
from ..scene import ledger
from .executors import owned_executor, run_jobs
from .peaks import resolved
from ..io.plots import compare_figure, plot_compare
from .simulate import run

__all__ = ["CompareResult", "compare", "agreement", "free_frequency", "headline", "parse_models", "DEFAULT_MODELS"]

#: What ``compare`` runs without ``--models``: the beam reduction (the reference) and the solid.
DEFAULT_MODELS = ("beam", "solid")
BEAM_PATHS, SOLID_PATHS = ("beam", "beam3d"), ("solid", "reduced")


@dataclass(repr=False)
class CompareResult:
    """Both runs on one time base, and the differences.

    Attributes
    ----------
    t : (n,) array
        The common time base (s): the reference's output times up to the earlier end.
    models : tuple of str
        The two paths, the reference first.
    histories : dict
        Path -> probe name -> (n, 3) array of displacements (m) on ``t``; also ``result.<path>``
        (``result.beam``, ``result.solid``).
    summary : dict
        The contents of ``compare.json``.
    """

    t: np.ndarray
    models: tuple
    histories: dict
    summary: dict

    def __getattr__(self, name):
        histories = self.__dict__.get("histories", {})
        if name in histories:
            return histories[name]
        raise AttributeError(name)

    def __repr__(self):
        s = self.summary
        lines = [f"CompareResult({Path(str(s['scene'])).name}, t_end = {s['t_end']:g} s)"]
        lines += [f"  {path}: {s[path]['status']}, {s[path]['dofs']} dofs, {s[path]['wall_s']:.3g} s"
                  for path in self.models]
        lines += [headline(name, c, models=self.models).splitlines()[0] for name, c in s["components"].items()
                  if c["rel_peak"] is not None]
        return "\n".join(lines)

    def plot(self):
        """Both paths' histories and their difference (a matplotlib Figure)."""
        return compare_figure(self)


def parse_models(text):
    """The two paths of ``--models A,B`` (a tuple), or a ValueError saying what is expected."""
    from ..models.registry import MODELS

    models = tuple(name.strip() for name in text.split(","))
    if len(models) != 2 or models[0] == models[1] or any(m not in MODELS for m in models):
        raise ValueError(f"expected two different paths of {', '.join(MODELS)} as A,B, got {text!r}")
    return models


def beam_scene_for(scene):
    """The scene a beam path runs against a solid: the solid's generated section when the solid meshes one of
    body.area and body.inertia (a section.shape is both paths' own)."""
    if scene.solid.mesh or scene.section.shape is not None:
        return scene
    from ..models.solid.mesh import section

    depth, width, density = section(scene)
    return scene.replace(body__area=depth * width, material__density=density)


def system_pair(scene, body, models=DEFAULT_MODELS):
    """The systems of a system scene that differ only in the body named ``body``, one per path of
    ``models`` (a dict): the body's own scene on a 3D path, and on a beam path the scene
    :func:`beam_scene_for` gives it when the other path is 3D, each without the keys only the other path
    reads (:func:`flexdyn.scene.ledger.path_scene`); a SceneError (exit 2 naming ``--body``)
    when there is no such body or it has no scene of its own."""
    import dataclasses

    from ..errors import SceneError
    from ..scene.system import SystemScene

    specs = {spec.name: spec for spec in scene.bodies}
    if body not in specs or specs[body].scene is None:
        names = [spec.name for spec in scene.bodies if spec.scene is not None]
        raise SceneError(f"expected the name of a body with a scene of its own ({', '.join(names)}), got {body!r}",
                         source=scene.source, key="--body")
    spec = specs[body]
    against_solid = any(m in SOLID_PATHS for m in models)

    def swapped(model):
        body_scene = beam_scene_for(spec.scene) if model in BEAM_PATHS and against_solid else spec.scene
        body_scene = ledger.path_scene(body_scene, model, models)
        bodies = [dataclasses.replace(s, model=model, scene=body_scene) if s is spec else s for s in scene.bodies]
        data = dict(scene._data, bodies=[dict(entry, model=model) if entry.get("name") == body else entry
                                         for entry in scene._data.get("bodies", [])])
        return SystemScene(scene.common, bodies, scene.joints, scene.source, data)

    return {model: swapped(model) for model in models}


FREQUENCY_METHOD = ("zero crossings of the probe component less its mean, after free_from (the end of the "
                    "spin-up), linearly interpolated: 2 pi times the periods spanned by the up-crossings and "
                    "by the down-crossings over the sum of their spans")


def free_from(scene):
    """When the free vibration at constant spin starts (s): the end of the spin-up, 0 for a constant
    spin or none; None for a tabulated spin (no free vibration is measured)."""
    m = scene.motion
    if m.kind == "spinup":
        return float(m.spinup_time)
    return 0.0 if m.kind in ("constant", "none") else None


def free_frequency(t, x, start=0.0):
    """The angular frequency (rad/s) of the oscillation ``x(t)`` after ``start``, from its zero crossings.

    The crossings of ``x - mean(x)`` are located by linear interpolation.  Up-crossings are a period
    apart, and so are down-crossings, whatever the offset of the mean from the oscillation's centre (a
    steady deflection, a window of no whole number of periods): the frequency is ``2 pi`` times the
    number of periods spanned by each kind over the sum of their spans.  None when either kind has
    fewer than two crossings (less than a period).
    """
    keep = t >= start
    t, x = t[keep], x[keep]
    if t.size < 4:
        return None
    x = x - np.mean(x)
    sign = np.signbit(x)
    i = np.flatnonzero(sign[1:] != sign[:-1])
    crossings = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    up, down = crossings[sign[i]], crossings[~sign[i]]
    if up.size < 2 or down.size < 2:
        return None
    return float(2.0 * math.pi * (up.size + down.size - 2) / (up[-1] - up[0] + down[-1] - down[0]))


def agreement(t, beam, solid, t_free=0.0, scale=None, models=DEFAULT_MODELS):
    """How two histories of one probe component (m, on the time base ``t``) agree: the compare.json entry.

    ``beam`` is the reference path's history and ``solid`` the other's; ``models`` names them (the
    keys below are the default's, ``beam`` and ``solid``).  ``max_abs`` (m) and ``rel_peak`` (over the
    beam's peak magnitude); ``beam_peak``/``solid_peak`` (m) and their times
    ``beam_peak_t``/``solid_peak_t`` (s); ``peak_gap``, the relative difference of the peak magnitudes
    (solid - beam over beam); ``peak_time_gap`` (s, solid - beam); with ``t_free`` the free vibration's
    frequency on each path (rad/s, :func:`free_frequency`, None when it does not oscillate),
    ``frequency_gap`` (relative) and ``phase_drift`` (rad, the frequency difference over the free
    vibration's span).  ``dominant`` names the difference that accounts for ``max_abs``: a phase drift
    ``phi`` of a free vibration of amplitude ``A`` explains a difference of up to ``2 A sin(phi / 2)``, a
    peak gap ``|peak_gap| beam_peak``; the larger wins.

    ``scale`` (m): the largest peak of the probe (default: this component's on either path); a peak
    that is round-off next to it (:func:`resolved`) has no time, and when it is the beam's, the
    relative figures and the rest are null.
    """
    a, b = models
    i, j = int(np.abs(beam).argmax()), int(np.abs(solid).argmax())
    peak, solid_peak = float(abs(beam[i])), float(abs(solid[j]))
    scale = max(peak, solid_peak) if scale is None else scale
    beam_real, solid_real = resolved(peak, scale), resolved(solid_peak, scale)
    gap = float(np.abs(beam - solid).max())
    entry = {"max_abs": gap, "rel_peak": gap / peak if beam_real else None,
             f"{a}_peak": peak, f"{a}_peak_t": float(t[i]) if beam_real else None,
             f"{b}_peak": solid_peak, f"{b}_peak_t": float(t[j]) if solid_real else None,
             "peak_gap": (solid_peak - peak) / peak if beam_real else None,
             "peak_time_gap": float(t[j] - t[i]) if beam_real and solid_real else None,
             f"{a}_frequency": None, f"{b}_frequency": None, "frequency_gap": None, "phase_drift": None,
             "dominant": None}
    if not beam_real:
        return entry
    by_amplitude = abs(solid_peak - peak)
    by_phase = 0.0
    if t_free is not None:
        wb, ws = free_frequency(t, beam, t_free), free_frequency(t, solid, t_free)
        entry.update({f"{a}_frequency": wb, f"{b}_frequency": ws})
        if wb and ws:
            free = t >= t_free
            drift = abs(ws - wb) * float(t[-1] - t_free)
            amplitude = 0.5 * float(beam[free].max() - beam[free].min())
            by_phase = 2.0 * amplitude * math.sin(min(drift, math.pi) / 2.0)
            entry.update(frequency_gap=(ws - wb) / wb, phase_drift=drift)
    entry["dominant"] = "phase drift of the free vibration" if by_phase > by_amplitude else "peak amplitude"
    return entry


def headline(name, entry, t_free=None, models=DEFAULT_MODELS):
    """The printed lines of one probe component: the largest difference and what dominates it, the
    peaks with their times, and the free vibration's frequencies (after ``t_free``, s); ``models``: the
    reference path and the other, as in :func:`agreement`."""
    a, b = models
    lines = [f"  {name}: max |{b} - {a}| {entry['max_abs']:.4g} m ({entry['rel_peak']:.3%} of the {a}'s peak), "
             f"mostly {entry['dominant']}",
             f"    peaks {entry[f'{a}_peak']:.6g} m ({a}, t = {entry[f'{a}_peak_t']:.5g} s) and "
             + (f"{entry[f'{b}_peak']:.6g} m ({b}, t = {entry[f'{b}_peak_t']:.5g} s): "
                f"gap {entry['peak_gap']:+.3%}, {entry['peak_time_gap']:+.3g} s"
                if entry[f"{b}_peak_t"] is not None else
                f"{entry[f'{b}_peak']:.3g} m ({b}, round-off): gap {entry['peak_gap']:+.3%}")]
    if entry["frequency_gap"] is not None:
        after = "" if t_free is None else f" after t = {t_free:g} s"
        lines.append(f"    free vibration{after}: {entry[f'{a}_frequency']:.6g} rad/s ({a}) and "
                     f"{entry[f'{b}_frequency']:.6g} rad/s ({b}), {entry['frequency_gap']:+.3%}: "
                     f"phase drift {entry['phase_drift']:.3g} rad by the end")
    return "\n".join(lines)


def _run_path(args):
    """One of the two runs (a job of :func:`compare`)."""
    scene, model, out = args
    return run(scene, model=model, out=out, progress=False)


def compare(scene, out=None, progress=None, executor=None, models=DEFAULT_MODELS, body=None):
    """Run two paths on ``scene`` (``models``: the reference first; default the beam and the solid);
    write the comparison into ``out`` if given.

    ``executor``: where the two runs go (a :class:`concurrent.futures.Executor`; default two local
    worker processes); ``progress``: a counter of finished runs on stderr (default: on a terminal);
    ``body``: for a system scene, the body that takes each path (:func:`system_pair`), required there.
    """
    from ..errors import SceneError
    from ..scene.system import SystemScene

    models = tuple(models)
    system = isinstance(scene, SystemScene)
    if system != (body is not None):
        raise SceneError("a scene of several bodies compares one body on the two paths: name it with --body" if system
                         else "--body names a body of a scene of several bodies; this scene has one",
                         source=scene.source, key="--body")
    out = output_folder(out, "out").resolve() if out is not None else None  # absolute: the runs may write elsewhere
    against_solid = any(m in SOLID_PATHS for m in models)
    if system:
        scenes = system_pair(scene, body, models)
        jobs = [(scenes[m], "system", out / m if out else None) for m in models]
    else:
        beam_scene = beam_scene_for(scene) if against_solid else scene
        scenes = {m: ledger.path_scene(beam_scene if m in BEAM_PATHS else scene, m, models) for m in models}
        jobs = [(scenes[m], m, out / m if out else None) for m in models]
    with owned_executor(executor, len(jobs)) as pool:
        runs = dict(zip(models, run_jobs(pool, _run_path, jobs, "compare", progress)))
    first, second = models
    end = min(r.t[-1] for r in runs.values())
    t = runs[first].t[runs[first].t <= end + 1e-12]
    on_base = {model: {name: np.column_stack([np.interp(t, r.t, d[:, c]) for c in range(3)])
                       for name, d in r.probes.items()} for model, r in runs.items()}
    t_free = free_from(scene)
    scales = {name: max(float(np.abs(on_base[model][name]).max()) for model in on_base) for name in on_base[first]}
    components = {f"{name}.{letter}": agreement(t, on_base[first][name][:, c], on_base[second][name][:, c],
                                                t_free, scales[name], models)
                  for name in on_base[first] for c, letter in enumerate("uvw")}
    own = next(spec.scene for spec in scene.bodies if spec.name == body) if system else scene  # the body's scene
    beam_section = None  # the section a beam path was given, when it runs against a 3D one
    beam_paths = [m for m in models if m in BEAM_PATHS]
    if beam_paths and against_solid:
        section = scenes[beam_paths[0]]
        section = next(spec.scene for spec in section.bodies if spec.name == body) if system else section
        beam_section = {"area": section.body.area, "density": section.material.density}
    summary = {
        "scene": scene.source,
        "models": list(models),
        "t_end": float(t[-1]),
        "free_from": t_free,
        "frequency_method": FREQUENCY_METHOD,
        "components": components,
        **({"body": body} if system else {}),
        "beam_section": beam_section,
        **{model: {**{key: r.summary[key] for key in ("status", "message", "wall_s", "dofs", "steps")},
                   "unused": ledger.unused(own, model)}
           for model, r in runs.items()},
    }
    result = CompareResult(t, models, on_base, summary)
    if out is not None:
        _write(out, result)
    return result


def _write(out, result):
    columns = ["t"] + [f"{model}.{name}.{c}" for model in result.models for name in result.histories[model]
                       for c in "uvw"]
    data = np.column_stack([result.t] + [result.histories[model][name] for model in result.models
                                         for name in result.histories[model]])
    np.savetxt(out / "compare.csv", data, delimiter=",", header=",".join(columns), comments="", fmt="%.12g")
    write_json(out / "compare.json", result.summary)
    plot_compare(out / "compare.png", result)
