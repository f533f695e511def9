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
MODELS = ("beam", "solid", "reduced", "beam3d")


def model_class(scene, model):
    """The class of the chosen path (imported here, so that run timings exclude imports)."""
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
    if model in ("solid", "reduced", "beam3d") and scene.hub.torque != "prescribed":
        raise SceneError("a torque-driven hub needs the beam path (--model beam)", source=scene.source,
                         key="hub.torque")
    if model == "reduced":
        from .reduced import ReducedModel

        return ReducedModel
    if model == "solid":
        from .solid import SolidModel

        return SolidModel
    if model == "beam3d":
        from .beam3d import Beam3DModel

        return Beam3DModel
    raise SceneError(f"unknown model {model!r}; expected one of {', '.join(MODELS)} or rigid",
                     source=scene.source, key="--model")


#: Keys only the beam3d path reads (until the scene ledger declares each path's keys): refused elsewhere.
BEAM3D_ONLY = (("loads.tip_moment", lambda scene: any(scene.loads.tip_moment)),
               ("body.reference_line", lambda scene: scene.body.reference_line is not None),
               ("section", lambda scene: any(value is not None for value in vars(scene.section).values())))


def build_model(scene, model, motion):
    """The discrete model of a scene on the chosen path; its input errors name the scene file."""
    for key, given in BEAM3D_ONLY:
        if model != "beam3d" and given(scene):
            raise SceneError(f"the {model} path does not read {key}; the beam3d path does (--model beam3d)",
                             source=scene.source, key=key)
    try:
        return model_class(scene, model).from_scene(scene, motion)
    except SceneError as exc:
        if exc.source is not None:
            raise
        raise SceneError(exc.message, source=scene.source, key=exc.key) from exc
