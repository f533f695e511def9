"""A section by its shape as a scene gives it (``section.shape`` and its dimensions, in m): what the 3D
beam's section (:mod:`flexdyn.models.beam3d.shapes`) and the solid's generated mesh
(:func:`flexdyn.models.solid.mesh.generated_section`) both read, below either.

* ``rectangle``: ``width`` along ``e2`` (lag, in the plane of rotation), ``height`` along ``e3`` (flap);
* ``tube``: ``outer_diameter`` and ``wall``;
* ``I``: flanges ``width`` wide and ``flange`` thick, the web ``web`` thick, ``height`` overall along ``e3``.
"""

import warnings

from ..errors import SceneError

__all__ = ["SHAPES", "DIMENSIONS", "shape_dimensions", "body_section_unread"]

#: The shapes and the dimensions each needs.
DIMENSIONS = {"rectangle": ("width", "height"), "tube": ("outer_diameter", "wall"),
              "I": ("width", "height", "flange", "web")}
SHAPES = tuple(DIMENSIONS)
_ALL = ("width", "height", "outer_diameter", "wall", "flange", "web")


def body_section_unread(scene, by, stacklevel=3):
    """Warn that ``body.area`` and ``body.inertia``, where the user gave them, are not read because ``by`` (a
    phrase: "section.shape", "the [section]") gives the section: a section never replaces them silently."""
    given = [key for key in ("body.area", "body.inertia") if key in scene.given]
    if given:
        warnings.warn(f"{scene.source or 'scene'}: {' and '.join(given)} not read: {by} gives the section",
                      stacklevel=stacklevel)


def shape_dimensions(scene):
    """``(shape, {dimension: m})`` of ``section.shape`` (the beam3d path's section and the solid's generated mesh
    read it alike); SceneError for a dimension missing or not the shape's, or dimensions that make no such shape
    (a wall of half the diameter or more, a web as wide as the flanges, flanges that fill the height)."""
    s = scene.section
    shape = s.shape
    missing = [name for name in DIMENSIONS[shape] if getattr(s, name) is None]
    if missing:
        raise SceneError(f"a {shape} needs {', '.join('section.' + m for m in DIMENSIONS[shape])}; missing "
                         f"{', '.join('section.' + m for m in missing)}", source=scene.source, key="section.shape")
    extra = [name for name in _ALL if name not in DIMENSIONS[shape] and getattr(s, name) is not None]
    if extra:
        raise SceneError(f"section.{extra[0]} is not a dimension of a {shape}", source=scene.source,
                         key=f"section.{extra[0]}")
    d = {name: getattr(s, name) for name in DIMENSIONS[shape]}
    wrong = {"tube": [("wall", d.get("wall", 0.0) >= d.get("outer_diameter", 0.0) / 2, "less than half of "
                                                                                        "section.outer_diameter")],
             "I": [("web", d.get("web", 0.0) >= d.get("width", 0.0), "less than section.width"),
                   ("flange", 2 * d.get("flange", 0.0) >= d.get("height", 0.0), "less than half of section.height")],
             }.get(shape, [])
    for name, bad, expected in wrong:
        if bad:
            raise SceneError(f"a {shape}'s section.{name} = {d[name]:g} m must be {expected}", source=scene.source,
                             key=f"section.{name}")
    return shape, d
