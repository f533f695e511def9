"""Scenes: the declared, validated input of a simulation (see :mod:`flexdyn.scene.scene`)."""

from .scene import PARAMETERS, REQUIRED, Parameter, Range, Scene, Section, load_scene, reference_markdown, scene_from_dict

__all__ = ["PARAMETERS", "REQUIRED", "Parameter", "Range", "Scene", "Section", "load_scene", "reference_markdown",
           "scene_from_dict"]
