"""One registry: the model a scene describes on a chosen path.

``build_model(scene, "beam", motion)`` picks the class from the path and the
scene's ``[hub]`` (a prescribed spin: :class:`~flexdyn.models.beam.BeamModel`; a
torque-driven hub: :class:`~flexdyn.models.hub.HubBeamModel`, free-floating:
:class:`~flexdyn.models.free_beam.FreeBeamModel`), ``"solid"``
(:class:`~flexdyn.models.solid.SolidModel`), ``"reduced"`` (:class:`~flexdyn.models.reduced.ReducedModel`,
the solid on a few modal coordinates), ``"beam3d"`` (:class:`~flexdyn.models.beam3d.Beam3DModel`, the
geometrically exact 3D beam) or ``"rigid"`` (:class:`~flexdyn.models.rigid.RigidBody`), checks the scene against the
ledger of what that model reads (:mod:`flexdyn.scene.ledger`) and builds it with
its ``from_scene``.  The classes are imported when chosen, so that a run can
import them before its clock starts (:func:`model_class`) and time only its own work.
"""

from importlib import import_module

from ..errors import SceneError
from ..scene import ledger

__all__ = ["MODELS", "model_class", "build_model"]

#: The paths of a flexible body (``flexdyn run --model``; ``rigid`` is the rigid special case).
MODELS = ("beam", "solid", "reduced", "beam3d")

#: The class of each ledger kind (:data:`flexdyn.scene.ledger.KINDS`): module, name.
CLASSES = {
    "beam": (".beam", "BeamModel"),
    "hub": (".hub", "HubBeamModel"),
    "free": (".free_beam", "FreeBeamModel"),
    "solid": (".solid", "SolidModel"),
    "reduced": (".reduced", "ReducedModel"),
    "rigid": (".rigid", "RigidBody"),
    "beam3d": (".beam3d", "Beam3DModel"),
}


def model_class(scene, model):
    """The class of the chosen path (imported here, so that run timings exclude imports); ``"system"``
    for a scene of several bodies (:class:`~flexdyn.models.system.SystemModel`)."""
    from ..scene.system import SystemScene

    if isinstance(scene, SystemScene) != (model == "system"):
        raise SceneError("a scene of several bodies ([[bodies]], [[joints]]) runs as a system (flexdyn run without "
                         "--model); this analysis takes one body" if model != "system" else
                         "the system path needs a scene of several bodies ([[bodies]] and [[joints]])",
                         source=scene.source, key="--model" if model != "system" else "bodies")
    if model == "system":
        from .system import SystemModel

        return SystemModel
    module, name = CLASSES[ledger.kind_of(scene, model)]
    return getattr(import_module(module, __package__), name)


def build_model(scene, model, motion):
    """The discrete model of a scene on the chosen path, after the ledger's checks
    (:func:`flexdyn.scene.ledger.check`; a system's bodies are checked each on its own kind); its input
    errors name the scene file."""
    cls = model_class(scene, model)
    if model != "system":
        ledger.check(scene, model)
    try:
        return cls.from_scene(scene, motion)
    except SceneError as exc:
        if exc.source is not None:
            raise
        raise SceneError(exc.message, source=scene.source, key=exc.key) from exc
