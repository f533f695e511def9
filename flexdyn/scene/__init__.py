"""Scenes: the declared, validated input of a simulation.

`schema` holds the parameter table, `validation` the checks, `paths` the
files a scene names, `reference` the generated docs and `scene` the `Scene`
itself (see :mod:`flexdyn.scene.scene`).
"""

from .reference import reference_markdown
from .scene import Scene, Section, load_scene, scene_from_dict
from .schema import PARAMETERS, REQUIRED, Parameter, Range

__all__ = ["PARAMETERS", "REQUIRED", "Parameter", "Range", "Scene", "Section", "load_scene", "reference_markdown",
           "scene_from_dict"]
