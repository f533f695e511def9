"""The ladders of ``flexdyn study``: which runs a study makes, coarse to fine.

A ladder is a list of `Level`; each level is one run of the scene with some
overrides.  Levels that share a ``series`` refine one setting together and are
measured against one reference; ``h`` is the level's refinement measure (the
step, or one over the count), from which Richardson extrapolation and the
observed orders follow, None when the levels are no sequence (element types).

``time``
    the step halved ``study.levels - 1`` times from ``2 * time.step``, or the
    steps of ``study.steps``;
``space``
    modes (or elements) doubled on the beam, elements along the span doubled on
    the solid, from half the scene's value, or the counts of ``study.counts``;
``section``
    the solid's ``solid.section_elements`` doubled from the scene's value, or
    ``study.counts``;
``element``
    the solid's element types ``study.elements`` (hex2, hexs2, tetp2, ...);
``integrator``
    one time ladder for each kind of ``study.integrators``, each its own series.
"""

from dataclasses import dataclass

from ..errors import SceneError

__all__ = ["Level", "ladder_levels"]

LADDERS = ("time", "space", "element", "integrator", "section")


@dataclass(frozen=True)
class Level:
    """One run of a ladder."""

    series: str
    label: str
    dt: float
    h: float | None
    overrides: tuple


def _steps(scene):
    """The steps of a time ladder, coarse to fine."""
    settings = scene.study
    if settings.steps:
        return list(settings.steps)
    return [scene.time.step * 2.0 ** (1 - k) for k in range(settings.levels)]


def _counts(scene, base, halve):
    """The counts of a space or section ladder, coarse to fine."""
    settings = scene.study
    if settings.counts:
        return list(settings.counts)
    start = max(1, base // 2) if halve else base
    return [start * 2**k for k in range(settings.levels)]


def _time_ladder(scene, series, extra=()):
    return [Level(series, f"dt {dt:g}", dt, dt, (*extra, f"time.step={dt!r}")) for dt in _steps(scene)]


def _count_ladder(scene, series, key, base, halve):
    name = key.split(".")[1]
    return [Level(series, f"{name} {n}", scene.time.step, 1.0 / n, (f"{key}={n}",))
            for n in _counts(scene, base, halve)]


def _solid_only(model, ladder, source):
    if model != "solid":
        raise SceneError(f"the {ladder} ladder refines the solid path; run it with --model solid",
                         source=source, key="study.ladder")


def ladder_levels(scene, model, ladder=None):
    """The `Level` list of ``ladder`` (default: ``study.ladder``) for ``model``, coarse to fine.

    Raises
    ------
    SceneError
        For an unknown ladder, or a solid-only ladder on the beam.
    """
    ladder = ladder or scene.study.ladder
    if ladder == "time":
        return _time_ladder(scene, "time")
    if ladder == "integrator":
        return [level for kind in scene.study.integrators
                for level in _time_ladder(scene, kind, (f'integrator.kind="{kind}"',))]
    if ladder == "space":
        if model == "solid":
            return _count_ladder(scene, "space", "solid.elements", scene.solid.elements, True)
        if scene.beam.basis == "modes":
            return _count_ladder(scene, "space", "beam.modes", scene.beam.modes, True)
        return _count_ladder(scene, "space", "beam.elements", scene.beam.elements, True)
    if ladder == "section":
        _solid_only(model, ladder, scene.source)
        return _count_ladder(scene, "section", "solid.section_elements", scene.solid.section_elements, False)
    if ladder == "element":
        _solid_only(model, ladder, scene.source)
        return [Level("element", kind, scene.time.step, None, (f'solid.element="{kind}"',))
                for kind in scene.study.elements]
    raise SceneError(f"unknown ladder {ladder!r}; expected one of {', '.join(LADDERS)}",
                     source=scene.source, key="study.ladder")
