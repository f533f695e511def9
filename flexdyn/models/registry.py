"""One registry: the model a scene describes on a chosen path.

``build_model(scene, "beam", motion)`` picks the class from the path and the
scene's ``[hub]`` (a prescribed spin: :class:`~flexdyn.models.beam.BeamModel`; a
torque-driven hub: :class:`~flexdyn.models.hub.HubBeamModel`, free-floating:
:class:`~flexdyn.models.free_beam.FreeBeamModel`), ``"solid"``
(:class:`~flexdyn.models.solid.SolidModel`), ``"reduced"`` (:class:`~flexdyn.models.reduced.ReducedModel`,
the solid on a few modal coordinates) or ``"rigid"``
(:class:`~flexdyn.models.rigid.RigidBody`), and builds it with its ``from_scene``.
The classes are imported when chosen, so that a run can import them before its
clock starts (:func:`model_class`) and time only its own work.
"""

from ..errors import SceneError

__all__ = ["MODELS", "model_class", "build_model"]

#: The paths of a flexible body (``flexdyn run --model``; ``rigid`` is the rigid special case).
MODELS = ("beam", "solid", "reduced")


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
    if model == "beam" and scene.hub.torque != "prescribed":
        if scene.hub.free:
            from .free_beam import FreeBeamModel

            return FreeBeamModel
        from .hub import HubBeamModel

        return HubBeamModel
    if model == "beam":
        from .beam import BeamModel

        return BeamModel
    if model == "rigid":
        from .rigid import RigidBody

        return RigidBody
    if model in ("solid", "reduced") and scene.hub.torque != "prescribed":
        raise SceneError("a torque-driven hub needs the beam path (--model beam)", source=scene.source,
                         key="hub.torque")
    if model == "reduced":
        from .reduced import ReducedModel

        return ReducedModel
    if model == "solid":
        from .solid import SolidModel

        return SolidModel
    raise SceneError(f"unknown model {model!r}; expected one of {', '.join(MODELS)} or rigid",
                     source=scene.source, key="--model")


def build_model(scene, model, motion):
    """The discrete model of a scene on the chosen path; its input errors name the scene file."""
    cls = model_class(scene, model)
    try:
        return cls.from_scene(scene, motion)
    except SceneError as exc:
        if exc.source is not None:
            raise
        raise SceneError(exc.message, source=scene.source, key=exc.key) from exc
